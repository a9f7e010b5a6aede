"""Images as cut functions.

Convention: pixel ``(row i, column j)`` of an ``H x W`` image is a sample at its
centre ``x = j + 0.5``, ``y = (H - 1 - i) + 0.5``.  Row 0 is the top of the
picture, ``y`` points up, so a mesh plotted with equal axes looks like the image.
The cut function is the bilinear interpolation of ``image - level`` through the
pixel centres, extended as a constant beyond the outermost centres; inside
(``f < 0``) is therefore *darker than* ``level``.
"""

from __future__ import annotations

import os

import numpy as np

from .errors import MeshError

__all__ = ["load_image", "image_function", "ImageFunction"]


def _from_pillow(path) -> np.ndarray:
    try:
        from PIL import Image, UnidentifiedImageError
    except ImportError as exc:  # pragma: no cover - declared dependency
        raise MeshError("reading image files needs Pillow") from exc
    try:
        with Image.open(path) as im:
            im.load()
            if im.mode in ("I;16", "I;16B", "I;16L", "I", "F"):
                return np.asarray(im, dtype=np.float64)
            return np.asarray(im.convert("L"), dtype=np.float64)
    except (OSError, UnidentifiedImageError, ValueError) as exc:
        raise MeshError(f"cannot read image {os.fspath(path)!r}: {exc}") from exc


def load_image(image) -> np.ndarray:
    """A 2-D float64 array of grey values from an array or an image file.

    Accepts bool, integer and float arrays of shape (H, W), or (H, W, 3) and
    (H, W, 4) colour arrays (converted with the ITU-R 601 luma weights, alpha
    ignored).  Raises :class:`MeshError` for unreadable files, empty or
    constant images, non-finite values and unsupported dtypes or shapes.
    """
    if isinstance(image, (str, bytes, os.PathLike)):
        arr = _from_pillow(image)
    else:
        arr = np.asarray(image)
        if arr.dtype == bool:
            arr = arr.astype(np.float64)
        elif np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating):
            arr = arr.astype(np.float64)
        else:
            raise MeshError(f"unsupported image dtype {arr.dtype}; use bool, integer or float")
    if arr.ndim == 3 and arr.shape[2] in (3, 4):
        arr = arr[:, :, 0] * 0.299 + arr[:, :, 1] * 0.587 + arr[:, :, 2] * 0.114
    if arr.ndim != 2:
        raise MeshError(f"unsupported image shape {arr.shape}; use (H, W), (H, W, 3) or (H, W, 4)")
    if arr.size == 0:
        raise MeshError(f"the image is empty (shape {arr.shape})")
    if not np.isfinite(arr).all():
        raise MeshError("the image has non-finite values")
    if arr.min() == arr.max():
        raise MeshError(f"the image is constant ({arr.flat[0]!r}); there is no boundary to mesh")
    return arr


class ImageFunction:
    """Bilinear interpolation of ``image - level`` (see the module notes)."""

    def __init__(self, image: np.ndarray, level: float):
        g = np.asarray(image, dtype=np.float64)[::-1, :] - float(level)  # g[row from bottom, col]
        if g.shape[0] == 1:
            g = np.vstack([g, g])
        if g.shape[1] == 1:
            g = np.hstack([g, g])
        self.g = np.ascontiguousarray(g)
        self.H, self.W = image.shape

    def __call__(self, x, y):
        g = self.g
        nr, nc = g.shape
        cx = np.clip(np.asarray(x, dtype=np.float64) - 0.5, 0.0, nc - 1.0)
        cy = np.clip(np.asarray(y, dtype=np.float64) - 0.5, 0.0, nr - 1.0)
        j0 = np.minimum(cx.astype(np.int64), nc - 2)
        i0 = np.minimum(cy.astype(np.int64), nr - 2)
        fx = cx - j0
        fy = cy - i0
        v00 = g[i0, j0]
        v01 = g[i0, j0 + 1]
        v10 = g[i0 + 1, j0]
        v11 = g[i0 + 1, j0 + 1]
        return (v00 * (1 - fx) + v01 * fx) * (1 - fy) + (v10 * (1 - fx) + v11 * fx) * fy


def image_function(image: np.ndarray, level: float) -> ImageFunction:
    """The cut function of an image at a threshold: negative where darker than ``level``."""
    return ImageFunction(image, level)
