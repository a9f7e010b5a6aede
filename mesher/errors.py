"""Errors raised by the mesher for bad input."""

__all__ = ["MeshError", "BudgetError", "InvertedError"]


class MeshError(ValueError):
    """A request the mesher cannot honour; the message names the problem."""


class BudgetError(MeshError):
    """A request whose quadtree would exceed the memory budget (refused before allocating)."""


class InvertedError(MeshError):
    """Warping folded a triangle over (possible only where no positive angle bound is
    certified, e.g. alpha near 1/2); the mesher refuses to return such a mesh."""
