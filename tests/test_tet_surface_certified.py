"""The surface-graded mesher under the transition clamp rule carries its certificate:
``stats["dihedral_bounds"]`` are the committed certificate's, checked exactly on the
returned floats (snap-back included), and an altered certificate certifies nothing."""

import shutil

import numpy as np
import pytest

import certificates.lookup as lookup
from mesher.cli import main
from mesher.core.errors import MeshError
from mesher.tet import shapes
from mesher.tet.bounds import certified_surface_bounds
from mesher.tet.surface import mesh_surface_graded
from mesher.tet.verify import failing_tetrahedra

UA = (0.285112, 0.3, 0.398822)


@pytest.mark.parametrize("beta, balance, split, lo", [
    (0.46, "corner", "x", 8.72), (0.46, "edge", "x", 8.72), (0.398822, "corner", "x", 5.83),
    (0.45, "corner", "centred", 8.615), (0.45, "edge", "centred", 8.615)])
def test_lookup_finds_the_committed_certificate(beta, balance, split, lo):
    b = certified_surface_bounds(UA[0], UA[2], (beta,) * 3, balance, split)
    assert b is not None and float(b.lo) == lo and float(b.hi) == 164.7381
    assert b.source.startswith("surface/tclamp-")


@pytest.mark.parametrize("alpha_axis, alpha_body, beta, balance, split", [
    (0.285112, 0.398822, (0.3,) * 3, "corner", "x"),            # no certificate at this beta
    (0.285112, 0.398822, (0.46, 0.46, 0.45), "corner", "x"),     # one class differs
    (0.24999, 0.41189, (0.46,) * 3, "corner", "x"),              # another uniform alpha
    (0.285112, 0.398822, (0.46,) * 3, "corner", "centred"),      # centred certified at 9/20 only
])
def test_lookup_refuses_other_settings(alpha_axis, alpha_body, beta, balance, split):
    assert certified_surface_bounds(alpha_axis, alpha_body, beta, balance, split) is None


def _copy_certificates(tmp_path, monkeypatch):
    root = tmp_path / "certificates"
    (root / "tet" / "surface").mkdir(parents=True)
    src = lookup.DIR
    shutil.copy(src / "tet" / "SHA256SUMS", root / "tet" / "SHA256SUMS")
    for name in ("tclamp-corner-0.460000.json", "SHA256SUMS"):
        shutil.copy(src / "tet" / "surface" / name, root / "tet" / "surface" / name)
    monkeypatch.setattr(lookup, "DIR", root)
    certified_surface_bounds.cache_clear()
    return root


def test_an_altered_certificate_certifies_nothing(tmp_path, monkeypatch):
    root = _copy_certificates(tmp_path, monkeypatch)
    try:
        assert certified_surface_bounds(UA[0], UA[2], (0.46,) * 3, "corner", "x") is not None
        path = root / "tet" / "surface" / "tclamp-corner-0.460000.json"
        path.write_text(path.read_text().replace('"min_dihedral_deg":"8.7200"', '"min_dihedral_deg":"9.7200"'))
        certified_surface_bounds.cache_clear()
        assert certified_surface_bounds(UA[0], UA[2], (0.46,) * 3, "corner", "x") is None
    finally:
        certified_surface_bounds.cache_clear()


def test_a_changed_uniform_certificate_certifies_nothing(tmp_path, monkeypatch):
    """The BCC part rests on the uniform certificate: its listed hash must be the one the
    surface certificate pins."""
    root = _copy_certificates(tmp_path, monkeypatch)
    try:
        sums = root / "tet" / "SHA256SUMS"
        lines = [("0" * 64 + line[64:]) if "drop-0.285112-0.398822.json" in line else line
                 for line in sums.read_text().splitlines()]
        sums.write_text("\n".join(lines) + "\n")
        certified_surface_bounds.cache_clear()
        assert certified_surface_bounds(UA[0], UA[2], (0.46,) * 3, "corner", "x") is None
    finally:
        certified_surface_bounds.cache_clear()


def test_certified_mesh_and_snap_back_checked_exactly():
    b = shapes.ball()
    kw = dict(alpha=UA, balance="corner", transition_clamp=(0.46,) * 3)
    m0 = mesh_surface_graded(b, b.bbox, 0.1, snap=False, **kw)
    m1 = mesh_surface_graded(b, b.bbox, 0.1, **kw)            # the snap-back is the default
    m2 = mesh_surface_graded(b, b.bbox, 0.1, snap="cuts", **kw)
    for m in (m0, m1, m2):
        assert m.stats["certified"] and m.stats["certificate"] == "surface/tclamp-corner-0.460000.json"
        assert m.stats["dihedral_bounds"] == (8.72, 164.7381)
        assert failing_tetrahedra(m.points, m.tetrahedra, "8.72", "164.7381").size == 0
    assert (m0.stats["snap"], m1.stats["snap"], m2.stats["snap"]) == (None, "all", "cuts")
    assert m1.stats["transition_warps"] > 0 and m2.stats["snapped"] > 0 and m2.stats["transition_warps"] == 0
    off = [int(((m.point_kind > 0) & (np.abs(np.linalg.norm(m.points, axis=1) - 1) > 5e-8)).sum())
           for m in (m0, m1, m2)]
    assert off[1] < off[0] and off[2] < off[0]
    # bounds looser than the certificate's are refused, tighter ones are used
    with pytest.raises(MeshError, match="looser than the certified"):
        mesh_surface_graded(b, b.bbox, 0.1, snap_bounds=(0.0, 180.0), **kw)
    # not certified: no clamp, or a clamp without a certificate (no snap-back by default)
    assert not mesh_surface_graded(b, b.bbox, 0.2, alpha=UA, balance="corner").stats["certified"]
    m3 = mesh_surface_graded(b, b.bbox, 0.2, alpha=UA, balance="corner", transition_clamp=(0.42,) * 3)
    assert not m3.stats["certified"] and m3.stats["dihedral_bounds"] == (0.0, None) and m3.stats["snap"] is None


def test_cli_transition_clamp_and_snap(capsys):
    assert main(["mesh3d", "--shape", "ball", "--surface-graded", "--h", "0.1", "--balance", "corner",
                 "--transition-clamp", "0.46"]) == 0
    out = capsys.readouterr().out
    assert "certified dihedral bounds: [8.720000°, 164.738100°]" in out
    assert "snap-back: warps and cut points" in out and "% off the surface" in out
    assert main(["mesh3d", "--shape", "ball", "--surface-graded", "--h", "0.1", "--balance", "corner",
                 "--transition-clamp", "0.46", "--no-snap"]) == 0
    assert "snap-back: off (0 transition vertices warped, 0 cut points snapped)" in capsys.readouterr().out
    assert main(["mesh3d", "--shape", "ball", "--surface-graded", "--h", "0.1",
                 "--transition-clamp", "0.3", "--snap"]) == 2
    assert "no certificate covers --transition-clamp 0.3" in capsys.readouterr().err
    assert main(["mesh3d", "--shape", "ball", "--h", "0.1", "--transition-clamp", "0.46"]) == 2
    assert "--transition-clamp applies to --surface-graded only" in capsys.readouterr().err
    assert main(["mesh3d", "--shape", "ball", "--h", "0.1", "--snap"]) == 2
    assert "--snap applies to" in capsys.readouterr().err
    assert main(["mesh3d", "--shape", "ball", "--surface-graded", "--h", "0.1", "--no-snap"]) == 2
    assert "--no-snap needs --transition-clamp" in capsys.readouterr().err
