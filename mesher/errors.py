"""Errors raised by the mesher for bad input."""

__all__ = ["MeshError", "BudgetError"]


class MeshError(ValueError):
    """A request the mesher cannot honour; the message names the problem."""


class BudgetError(MeshError):
    """A request whose quadtree would exceed the memory budget (refused before allocating)."""
