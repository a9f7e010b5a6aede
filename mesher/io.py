"""Reading and writing meshes.

``.vtu`` and ``.msh`` (and anything else meshio knows) go through meshio;
``.xdmf`` is written here with inline XML data (meshio's XDMF writer needs h5py)
and read by :func:`read_xdmf`.  Triangle's ``.node``/``.ele`` pair is written here: meshio 5.3.5 writes
``.ele`` for tetrahedra only and silently drops triangles.  Indices in
``.node``/``.ele`` files written here start at 1; the reader accepts 0 or 1.
"""

from __future__ import annotations

import os

import numpy as np

from .errors import MeshError

__all__ = ["write", "read", "write_triangle", "read_triangle", "write_xdmf", "read_xdmf"]

_TRIANGLE_EXT = (".node", ".ele")


def _stem(path: str) -> str:
    root, ext = os.path.splitext(os.fspath(path))
    return root if ext.lower() in _TRIANGLE_EXT else os.fspath(path)


def write_triangle(path, points: np.ndarray, triangles: np.ndarray) -> tuple[str, str]:
    """Write ``STEM.node`` and ``STEM.ele`` (``path`` may end in either); returns both paths."""
    stem = _stem(path)
    node, ele = stem + ".node", stem + ".ele"
    n, m = points.shape[0], triangles.shape[0]
    with open(node, "w", encoding="ascii") as fh:
        fh.write(f"{n} 2 0 0\n")
        np.savetxt(fh, np.column_stack([np.arange(1, n + 1), points]), fmt=["%d", "%.17g", "%.17g"])
    with open(ele, "w", encoding="ascii") as fh:
        fh.write(f"{m} 3 0\n")
        rows = np.column_stack([np.arange(1, m + 1), triangles + 1])
        np.savetxt(fh, rows, fmt="%d")
    return node, ele


def _data_lines(path):
    with open(path, encoding="ascii") as fh:
        for line in fh:
            line = line.split("#", 1)[0].strip()
            if line:
                yield line.split()


def read_triangle(path) -> tuple[np.ndarray, np.ndarray]:
    """Read a ``.node``/``.ele`` pair (``path`` may name either file or the stem)."""
    stem = _stem(path)
    lines = list(_data_lines(stem + ".node"))
    n = int(lines[0][0])
    rows = lines[1 : n + 1]
    ids = np.array([int(r[0]) for r in rows], dtype=np.int64)
    pts = np.array([[float(r[1]), float(r[2])] for r in rows], dtype=np.float64).reshape(-1, 2)
    base = int(ids.min()) if n else 0
    lines = list(_data_lines(stem + ".ele"))
    m = int(lines[0][0])
    tri = np.array([[int(v) for v in r[1:4]] for r in lines[1 : m + 1]], dtype=np.int64)
    return pts, tri.reshape(-1, 3) - base


def write_xdmf(path, points: np.ndarray, triangles: np.ndarray) -> None:
    """XDMF 3 with the data inline (XML), so no HDF5 library is needed."""
    import io as _stdio

    n, m = points.shape[0], triangles.shape[0]
    pts, tri = _stdio.StringIO(), _stdio.StringIO()
    np.savetxt(pts, points, fmt="%.17g")
    np.savetxt(tri, triangles, fmt="%d")
    with open(path, "w", encoding="ascii") as fh:
        fh.write(
            '<?xml version="1.0"?>\n<Xdmf Version="3.0">\n<Domain>\n<Grid Name="mesh" GridType="Uniform">\n'
            f'<Topology TopologyType="Triangle" NumberOfElements="{m}">\n'
            f'<DataItem Dimensions="{m} 3" NumberType="Int" Precision="8" Format="XML">\n'
            f"{tri.getvalue()}</DataItem>\n</Topology>\n"
            '<Geometry GeometryType="XY">\n'
            f'<DataItem Dimensions="{n} 2" NumberType="Float" Precision="8" Format="XML">\n'
            f"{pts.getvalue()}</DataItem>\n</Geometry>\n</Grid>\n</Domain>\n</Xdmf>\n"
        )


def read_xdmf(path) -> tuple[np.ndarray, np.ndarray]:
    """Read an XDMF file with inline XML data items (as :func:`write_xdmf` writes)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    topo = root.find(".//Topology/DataItem")
    geo = root.find(".//Geometry/DataItem")
    if topo is None or geo is None or topo.get("Format", "XML") != "XML":
        raise MeshError(f"{os.fspath(path)!r}: only XDMF files with inline XML data are read here")
    tri = np.array(topo.text.split(), dtype=np.int64).reshape(-1, 3)
    pts = np.array(geo.text.split(), dtype=np.float64).reshape(-1, 2)
    return pts, tri


def write(path, points: np.ndarray, triangles: np.ndarray) -> None:
    """Write a triangle mesh; the format follows the file extension."""
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext in _TRIANGLE_EXT:
        write_triangle(path, points, triangles)
        return
    import meshio

    pts3 = np.column_stack([points, np.zeros(points.shape[0])])  # meshio pads anyway, noisily
    mesh = meshio.Mesh(pts3, [("triangle", np.asarray(triangles, dtype=np.int64))])
    try:
        if ext == ".xdmf":
            write_xdmf(path, points, triangles)
        else:
            meshio.write(path, mesh)
    except meshio.WriteError as exc:
        raise MeshError(f"cannot write {path!r}: {exc}") from exc
    except KeyError as exc:
        raise MeshError(f"cannot write {path!r}: unknown file extension {ext!r}") from exc


def read(path) -> tuple[np.ndarray, np.ndarray]:
    """Read a triangle mesh written by :func:`write`: ``(points (N, 2), triangles (M, 3))``."""
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext in _TRIANGLE_EXT:
        return read_triangle(path)
    if ext == ".xdmf":
        return read_xdmf(path)
    import meshio

    m = meshio.read(path)
    tri = np.concatenate([c.data for c in m.cells if c.type == "triangle"]).astype(np.int64)
    return np.asarray(m.points[:, :2], dtype=np.float64), tri
