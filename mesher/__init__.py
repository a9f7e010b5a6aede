"""Boundary-graded quadtree triangle mesher with warping and stencils."""
from .api import DEFAULT_ALPHA, mesh, mesh_image
from .errors import BudgetError, MeshError
from .mesh import Mesh
__all__ = ["mesh", "mesh_image", "Mesh", "MeshError", "BudgetError", "DEFAULT_ALPHA"]
