"""Every angle of every real mesh is at least the certified bound.

For each committed certificate (its ``model.alpha``, ``model.balance``, ``model.all_zero``
and ``bound.degrees``, read as exact rationals) the mesher is run with the same settings
on random domains and trees; for other alphas the bound comes from ``prover.bound_for``.
Angles are computed in floating point and compared with the exact bound within
``ANGLE_TOL_DEG`` (1e-9 degrees).  The smallest angle per setting is reported at the end
of the run and fed to ``hypothesis.target``; the adversarial search puts the boundary at
distance ~ alpha |e| from grid vertices, on both sides of the warping threshold.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings, target
from hypothesis import strategies as st

from mesher.cli import main as mesher_main
from mesher import shapes
from strategies import (
    ANGLE_TOL_DEG,
    BOX,
    Domain,
    MeshCase,
    assert_angles_at_least,
    assert_angles_at_most,
    assert_conforming,
    balances,
    bound_degrees,
    certificates,
    certified_settings,
    circle,
    halfplane,
    mesh_cases,
    threshold_cases,
    upper_degrees,
    upper_single_diagonal_degrees,
    vertex_value_cases,
)

CERTS = certificates()
BOUND = settings(max_examples=40, suppress_health_check=[HealthCheck.too_slow])


def _setting(alpha, bal, keep) -> str:
    return f"alpha={float(alpha):.6f} {bal} {'keep' if keep else 'drop'}"


def _check(case, bound_record, aim=False):
    """Mesh ``case``; assert conformity and the bound; record and return the smallest angle."""
    m = case.run()
    if m is None:
        return None
    bound = bound_degrees(case.alpha, case.balance, case.keep)
    if bound is None:  # no positive bound exists (a triangle can invert): still conforming
        assert_conforming(m, oriented=False)
        smallest = float(m.angles().min())
    else:
        assert_conforming(m)
        smallest = assert_angles_at_least(m, bound)
    upper = upper_degrees(case.alpha, case.balance, case.keep)
    if upper is not None:                  # and no angle above the certified largest
        assert_angles_at_most(m, upper)
    tight = upper_single_diagonal_degrees(case.alpha, case.balance, case.keep)
    if tight is not None:                  # nor above it for the mesher's own diagonal rule
        assert_angles_at_most(m, tight)
    setting = _setting(case.alpha, case.balance, case.keep)
    bound_record.add(setting, smallest, bound, f"{case.dom.label[:160]}, h={case.h}")
    if aim:
        target(-smallest, label=f"negated smallest angle, {setting}")
    return smallest


def test_the_certificates_are_read():
    """Both balance modes and both all-zero policies are certified at the paper's alpha."""
    settings_ = {(c.alpha, c.balance, c.keep) for c in CERTS}
    for bal in ("corner", "edge"):
        for keep in (False, True):
            assert (Fraction(309017, 10**6), bal, keep) in settings_
    for c in CERTS:
        assert 0 < c.alpha < Fraction(1, 2) and 0 < c.degrees < 60
        assert bound_degrees(float(c.alpha), c.balance, c.keep) == float(c.degrees)


def test_the_bound_is_not_vacuous():
    """The check can fail: a bound above the mesh's smallest angle is reported."""
    m = MeshCase(Domain(shapes.disk((0.1, 0.0), 0.5), BOX, None, True, "disk"), 2 / 16,
                 0.309017, "corner", False).run()
    smallest = float(m.angles().min())
    assert assert_angles_at_least(m, smallest) == smallest
    with pytest.raises(AssertionError, match="< certified bound"):
        assert_angles_at_least(m, smallest + 10 * ANGLE_TOL_DEG)


@pytest.mark.parametrize("cert", CERTS, ids=[c.name for c in CERTS])
@BOUND
@given(data=st.data())
def test_certified_bound_holds_on_random_meshes(cert, data, bound_record):
    setting = st.just((float(cert.alpha), cert.balance, cert.keep))
    case = data.draw(mesh_cases(setting), label="case")
    _check(case, bound_record, aim=True)


#: A handful of fixed alphas besides the certificates' (each costs one certification).
FIXED = [(0.05, "edge", False), (0.125, "corner", False), (0.25, "edge", True),
         (0.4, "corner", True), (0.45, "edge", False), (0.49, "corner", False)]


@pytest.mark.parametrize("alpha, bal, keep", FIXED)
@settings(max_examples=8, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_bound_for_fixed_alphas(alpha, bal, keep, data, bound_record):
    case = data.draw(mesh_cases(st.just((alpha, bal, keep))), label="case")
    _check(case, bound_record)


@settings(max_examples=3, suppress_health_check=[HealthCheck.too_slow])
@given(alpha=st.floats(0.01, 0.49, allow_nan=False).map(lambda a: float(f"{a:.4f}")),
       bal=balances, keep=st.booleans(), data=st.data())
def test_bound_for_drawn_alphas(alpha, bal, keep, data, bound_record):
    """A few alphas drawn at random, each with several meshes (certifying costs ~2 s)."""
    for _ in range(6):
        case = data.draw(mesh_cases(st.just((alpha, bal, keep))), label="case")
        _check(case, bound_record)


# --------------------------------------------------------------------------- adversarial


@settings(max_examples=400, suppress_health_check=[HealthCheck.too_slow])
@given(case=threshold_cases(certified_settings()))
@example(case=MeshCase(Domain(halfplane((-1.0 + 0.309017 * 0.125 * (1 - 1e-9), 0.0), (1.0, 0.0)),
                              BOX, None, False, "line just inside the threshold"),
                       2 / 16, 0.309017, "corner", False))
@example(case=MeshCase(Domain(circle((0.25 + 0.309017 * 0.125 + 0.5, 0.0), 0.5),
                              BOX, None, False, "circle at the threshold"),
                       2 / 16, 0.309017, "edge", True, ((0.0, 0.0), (0.9, 0.9))))
def test_adversarial_threshold_search(case, bound_record):
    """``target`` drives the smallest angle down over domains that cut background edges
    at ~ alpha |e| from a vertex (just below, at and just above the warping threshold),
    with mixed leaf sizes; every angle stays at or above the certified bound."""
    _check(case, bound_record, aim=True)


@settings(max_examples=200, suppress_health_check=[HealthCheck.too_slow])
@given(case=vertex_value_cases(certified_settings()))
def test_adversarial_vertex_values(case, bound_record):
    """The same search with piecewise-linear cut functions whose vertex values put cut
    points at alpha (1 + delta) of background edges on graded trees.  Longer runs of it
    (a few thousand examples) come within 1e-5 deg of some certified bounds and stay at
    or above them."""
    _check(case, bound_record, aim=True)


# --------------------------------------------------------------------------- the CLI's bound


def test_cli_mesh_without_a_positive_bound(capsys):
    """``mesher mesh`` prints the certified bound; at an alpha with no positive bound it
    says so instead of failing."""
    assert bound_degrees(0.45, "corner", True) is None
    assert mesher_main(["mesh", "--shape", "disk", "--alpha", "0.45", "--keep-all-zero"]) == 0
    out = capsys.readouterr().out
    assert "bound: none" in out and "min angle" in out


def test_cli_mesh_prints_the_certified_bound(capsys):
    assert mesher_main(["mesh", "--shape", "disk", "--alpha", "0.309017"]) == 0
    out = capsys.readouterr().out
    line = out.strip().splitlines()[-1]
    cert = next(c for c in CERTS if (c.balance, c.keep) == ("corner", False)
                and c.alpha == Fraction(309017, 10**6))
    assert f"certified bound: {float(cert.degrees):.6f}" in line
    smallest = float(line.split("min angle: ")[1].split("°")[0])
    assert smallest >= float(cert.degrees) - 1e-4  # printed to 4 decimals
    assert np.isfinite(smallest)
