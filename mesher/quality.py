"""Element quality: angles, radius ratios, histograms."""

from __future__ import annotations

import numpy as np

__all__ = ["triangle_angles", "triangle_areas", "radius_ratios", "quality"]


def triangle_areas(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Signed areas (positive for counter-clockwise triangles)."""
    a, b, c = (points[triangles[:, k]] for k in range(3))
    u, v = b - a, c - a
    return 0.5 * (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])


def triangle_angles(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Interior angles in degrees, shape (M, 3); column k is the angle at vertex k.

    Computed as ``atan2(|cross|, dot)`` at each corner, accurate for tiny angles.
    """
    out = np.empty(triangles.shape, dtype=np.float64)
    for k in range(3):
        a = points[triangles[:, k]]
        u = points[triangles[:, (k + 1) % 3]] - a
        v = points[triangles[:, (k + 2) % 3]] - a
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        dot = u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1]
        out[:, k] = np.degrees(np.arctan2(cross, dot))
    return out


def radius_ratios(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """``2 r_in / r_circ`` per triangle: 1 for equilateral, 0 for degenerate."""
    a, b, c = (points[triangles[:, k]] for k in range(3))
    la = np.hypot(*(b - c).T)
    lb = np.hypot(*(c - a).T)
    lc = np.hypot(*(a - b).T)
    area = np.abs(triangle_areas(points, triangles))
    with np.errstate(all="ignore"):
        r = 16.0 * area**2 / ((la + lb + lc) * la * lb * lc)
    return np.nan_to_num(r)


def quality(points: np.ndarray, triangles: np.ndarray, bins=18) -> dict:
    """Summary of the element quality.

    Returns
    -------
    dict
        ``triangles``, ``vertices``, ``min_angle``, ``max_angle`` (degrees),
        ``histogram`` (``{"counts": [...], "edges": [...]}`` of all angles over
        ``[0, 180]``), ``radius_ratio`` (``{"min", "mean"}``).
    """
    ang = triangle_angles(points, triangles)
    counts, edges = np.histogram(ang.ravel(), bins=bins, range=(0.0, 180.0))
    rr = radius_ratios(points, triangles)
    empty = triangles.shape[0] == 0
    return {
        "triangles": int(triangles.shape[0]),
        "vertices": int(points.shape[0]),
        "min_angle": float("nan") if empty else float(ang.min()),
        "max_angle": float("nan") if empty else float(ang.max()),
        "histogram": {"counts": counts.tolist(), "edges": edges.tolist()},
        "radius_ratio": {
            "min": float("nan") if empty else float(rr.min()),
            "mean": float("nan") if empty else float(rr.mean()),
        },
    }
