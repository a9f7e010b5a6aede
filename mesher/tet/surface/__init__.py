"""Surface-graded tetrahedral meshes: an octree graded on the surface itself (refined at
the surface or at selected points, size-controlled, 2:1 balanced), filled with BCC
templates and their graded relatives, then warped and stencilled on every template."""

from .api import DEFAULT_ALPHA, EDGE_CLASSES, mesh_surface_graded
from .conformity import conformity_defects
from .fill import KINDS, Fill, fill
from .octree import BALANCE_MODES, Octree, balance, build_octree, is_balanced, size_rule3
from .accuracy import boundary_accuracy
from .snap import snap_back
from .twarp import warp_transitions

__all__ = ["mesh_surface_graded", "DEFAULT_ALPHA", "EDGE_CLASSES", "BALANCE_MODES", "Octree", "build_octree", "balance", "is_balanced", "size_rule3",
           "Fill", "fill", "KINDS", "conformity_defects", "snap_back", "warp_transitions", "boundary_accuracy"]
