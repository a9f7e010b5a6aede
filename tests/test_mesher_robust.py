"""Failures are one line and a clear exit status, with nothing left behind: signals while
writing, running out of memory, images over the pixel limit."""

from __future__ import annotations

import os
import signal
import struct
import subprocess
import sys
import textwrap
import zlib

import numpy as np
import pytest

import mesher
from mesher.cli import main
from mesher.core.errors import MeshError

# A mesh run whose .msh writer writes half a file, says so on stdout, and hangs.  Ctrl-C
# reaches a program started from a terminal; one started in the background by a
# non-interactive shell inherits SIGINT ignored, so the run restores the terminal's default.
SLOW_WRITER = textwrap.dedent("""
    import signal, sys, time
    signal.signal(signal.SIGINT, signal.default_int_handler)
    import mesher.tri.io as io

    def slow(path, *args):
        with open(path, "w") as fh:
            fh.write("$MeshFormat half")
        print("WRITING", flush=True)
        time.sleep(60)

    io._write_gmsh_file = slow
    from mesher.cli import main
    sys.exit(main(["mesh", "--shape", "disk", "--h-min", "0.2", "-o", sys.argv[1]]))
""")


@pytest.mark.parametrize("sig, code, line", [(signal.SIGTERM, 143, "mesher: terminated"),
                                             (signal.SIGINT, 130, "mesher: interrupted")])
def test_signal_while_writing_leaves_nothing(tmp_path, sig, code, line):
    """SIGTERM left ``.NAME.XXXX.part.msh`` behind, SIGINT printed a traceback."""
    out = tmp_path / "disk.msh"
    p = subprocess.Popen([sys.executable, "-c", SLOW_WRITER, str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "WRITING"
        assert any(n.endswith(".part.msh") for n in os.listdir(tmp_path))  # it was there
        p.send_signal(sig)
        _, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == code
    assert err == line + "\n"
    assert os.listdir(tmp_path) == []


def test_memory_error_is_one_line(monkeypatch, capsys, tmp_path):
    import mesher.cli.common as cc

    def no_memory(*a, **k):
        np.empty(1 << 45)  # numpy's own MemoryError ("Unable to allocate ...")

    monkeypatch.setattr(cc, "build_mesh", no_memory)
    monkeypatch.setattr("mesher.cli.mesh.build_mesh", no_memory)
    assert main(["mesh", "--shape", "disk", "-o", str(tmp_path / "d.vtu")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "out of memory (Unable to allocate" in err
    assert os.listdir(tmp_path) == []


@pytest.mark.slow
def test_memory_error_under_a_limit(tmp_path):
    """A real run past an address-space limit: one line, exit 2, no file."""
    resource = pytest.importorskip("resource")

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

    r = subprocess.run([sys.executable, "-m", "mesher", "mesh", "--shape", "disk", "--h-min", "2e-6",
                        "--max-leaves", "1000000000", "-o", str(tmp_path / "d.vtu")],
                       preexec_fn=limit, capture_output=True, text=True, timeout=600)
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and "out of memory" in r.stderr
    assert os.listdir(tmp_path) == []


def _png_header_only(path, width, height):
    """A PNG whose header claims ``width x height`` grey pixels (its data is one row)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    idat = zlib.compress(b"\0" + b"\0" * width)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b""))


def test_png_over_the_pixel_limit(tmp_path, capsys):
    """Pillow's DecompressionBombError was a traceback; now one line naming the opt-in."""
    p = tmp_path / "huge.png"
    _png_header_only(p, 20000, 10000)  # 2e8 pixels > 178,956,970
    assert main(["mesh", "--image", str(p)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "200,000,000 pixels" in err and "--max-pixels 200000000" in err


@pytest.mark.slow
def test_png_over_the_pixel_limit_opt_in(tmp_path, capsys):
    """With the opt-in the 2e8-pixel picture is read and meshed (Pillow fills the rows its
    data lacks with 0: all dark)."""
    p = tmp_path / "huge.png"
    _png_header_only(p, 20000, 10000)
    assert main(["mesh", "--image", str(p), "--max-pixels", "200000000"]) == 0
    assert "triangles:" in capsys.readouterr().out


def test_max_pixels_parameter(tmp_path):
    from PIL import Image

    img = np.full((30, 40), 255, np.uint8)
    img[10:20, 10:30] = 0
    Image.fromarray(img).save(tmp_path / "a.png")
    with pytest.raises(MeshError, match="1,200 pixels, more than the limit of 1,000"):
        mesher.mesh_image(str(tmp_path / "a.png"), 128, max_pixels=1000)
    m = mesher.mesh_image(str(tmp_path / "a.png"), 128, max_pixels=1200)
    assert m.area() == pytest.approx(200)
    with pytest.raises(MeshError, match="max_pixels must be a positive number"):
        mesher.mesh_image(str(tmp_path / "a.png"), 128, max_pixels=0)


def test_memory_error_in_f_is_not_blamed_on_f():
    """A MemoryError inside f was reported as "f must be vectorized"; it is out of memory."""
    def f(x, y):
        raise MemoryError("Unable to allocate 1 TiB")

    with pytest.raises(MemoryError):
        mesher.mesh(f, (0, 0, 1, 1), 0.1)
