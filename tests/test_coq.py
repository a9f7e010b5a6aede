"""Tests of the Coq re-check of the certificates (``coq/``).

Without Coq (``coqc``) the Coq tests skip, except under ``CI=true``, where they fail: CI
installs Coq first (``.ci/run``).  The translation
(``coq/gen.py``) and the axiom filter of ``coq/run.py`` are tested without Coq.

The default suite checks the default certificate (corner, drop, alpha = 0.309017) in Coq,
and the Coq stencil against the exact checker's.  The slow tests check every committed
certificate, and tampered copies of a *sub-certificate* (a few configurations, the
limiting ones among them: its theorem is the same statement for fewer configurations, and
takes seconds), each of which Coq must reject.
"""
from __future__ import annotations

import copy
import importlib.util
import json
import math
import os
import re
import subprocess
import sys
from fractions import Fraction as F
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "coq"))
import gen  # noqa: E402
import run  # noqa: E402

_spec = importlib.util.spec_from_file_location("certificate_check_coq",
                                               ROOT / "certificates" / "check.py")
check = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = check
_spec.loader.exec_module(check)

DEFAULT = ROOT / "certificates" / "corner-drop-alpha-0.309017.json"


@pytest.fixture(scope="module")
def coq():
    """Skip without Coq, except under CI, where a missing Coq is a failure."""
    if not run.coq_available():
        if os.environ.get("CI"):
            pytest.fail(f"CI: {run.MISSING}")
        pytest.skip(run.MISSING)


@pytest.fixture(scope="module")
def build(tmp_path_factory, coq):
    """One build directory per module, with Spec.v and Check.v compiled."""
    d = tmp_path_factory.mktemp("coq")
    assert run.compile_library(d) is None
    return d


def run_coq(build: Path, *paths: Path) -> tuple[int, str]:
    done = subprocess.run([sys.executable, str(ROOT / "coq" / "run.py"), "--build",
                           str(build), *map(str, paths)], capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


def load(path: Path = DEFAULT) -> dict:
    return json.loads(path.read_text())


# ------------------------------------------------------------- without Coq

def test_translation_is_literal():
    """Expanding the named points and edge lists of the generated file gives back every
    configuration of the JSON, in order, each number as its ``p # q`` literal."""
    cert = load()
    text = gen.translate(cert, "default", DEFAULT.name)
    assert "Definition alpha : Q := (309017 # 1000000)." in text
    assert f"Definition theta : Q := {gen.q(cert['threshold']['degrees'])}." in text
    assert f"Definition t : Q := {gen.q(cert['threshold']['tangent'])}." in text
    assert "Definition keep_all_zero : bool := false." in text
    points = dict(re.findall(r"^Definition (P\d+) : qpoint := (.*)\.$", text, re.M))
    lists = {n: [points[x] for x in re.findall(r"P\d+", body)] for n, body in
             re.findall(r"^Definition (E\d+) : list qpoint := \[(.*)\]\.$", text, re.M)}
    assert len(set(points.values())) == len(points)      # each point written once
    body = text.split("Definition configurations : list config := [\n  ", 1)[1]
    body = body.split("].", 1)[0]
    rows = [r.split() for r in body.split(";\n  ")]
    assert len(rows) == len(cert["configurations"])
    for row, c in zip(rows, cert["configurations"]):
        assert row[0] == "Config"
        assert [points[x] for x in row[1:4]] == [gen.pt(p) for p in c["triangle"]]
        assert [lists[x] for x in row[4:]] == [[gen.pt(e) for e in es] for es in c["edges"]]
    assert gen.q("-1/2") == "(-1 # 2)" and gen.q("3") == "(3 # 1)"


def test_removed_case_changes_nothing():
    """Coq derives the cases from the configurations: removing a case from the JSON
    leaves the generated file, so the theorem and its proof obligations, unchanged."""
    cert = load()
    fewer = copy.deepcopy(cert)
    del fewer["cases"][len(fewer["cases"]) // 2]
    assert len(fewer["cases"]) == len(cert["cases"]) - 1
    assert gen.translate(fewer, "x", "x.json") == gen.translate(cert, "x", "x.json")


@pytest.mark.parametrize("change, message", [
    (lambda c: c["model"].update(warp="rounded"), "variant model"),
    (lambda c: c["model"].update(stencil="another rule"), "stencil"),
    (lambda c: c.update(format="gradedmesh-certificate/2"), "format"),
    (lambda c: c["configurations"][0]["triangle"][0].__setitem__(0, "0.5"), "rational"),
])
def test_translation_refuses_other_models(change, message):
    cert = load()
    change(cert)
    with pytest.raises(gen.Refused, match=message):
        gen.translate(cert, "x", "x.json")


def test_axiom_filter():
    """Exactly the reals' four axioms pass: a primitive-integer specification, a named
    assumption or a missing axiom of the reals is reported."""
    out = ("Axioms:\nClassicalDedekindReals.sig_forall_dec\n  : forall P : nat -> Prop,"
           "\n    {n : nat | ~ P n} + {forall n : nat, P n}\nUint63.add_spec : forall x y,"
           " x = y\nmy_completeness : forall c, c = c\n")
    found = run.axioms(out)
    assert found == ["ClassicalDedekindReals.sig_forall_dec", "Uint63.add_spec",
                     "my_completeness"]
    assert run.unexpected(found) == ["Uint63.add_spec", "my_completeness"]
    assert run.missing_reals(found) == sorted(run.REALS_AXIOMS - {found[0]})
    assert run.unexpected(sorted(run.REALS_AXIOMS)) == []
    assert run.missing_reals(sorted(run.REALS_AXIOMS)) == []
    assert run.axioms("Closed under the global context") == []


# ---------------------------------------------------------------- with Coq

def coq_refs(refs) -> str:
    names = {0: "V0", 1: "V1", 2: "V2"}
    return "(" + ", ".join(f"Vert {names[r[1]]}" if r[0] == "v"
                           else f"Cut {names[r[1]]} {names[r[2]]}" for r in refs) + ")"


def test_stencil_is_the_checkers(build):
    """Spec.v's stencil gives, pattern by pattern, the triangles of check.py's."""
    goals = []
    for keep in (False, True):
        rows = [f"[{'; '.join(coq_refs(r) for r in check.stencil(s, keep))}]"
                for s in check.PATTERNS if keep or s != (0, 0, 0)]
        goals.append(f"Goal map (stencil {str(keep).lower()}) "
                     f"(patterns {str(keep).lower()}) = [{'; '.join(rows)}].\n"
                     f"Proof. vm_compute. reflexivity. Qed.\n")
    (build / "StencilAgrees.v").write_text(
        "From Coq Require Import List.\nFrom GradedMesh Require Import Spec.\n"
        "Import ListNotations.\n" + "".join(goals))
    done = run.coqc(build, "StencilAgrees.v")
    assert done.returncode == 0, done.stdout + done.stderr


def test_default_certificate_in_coq(build):
    code, out = run_coq(build, DEFAULT)
    assert code == 0, out
    assert f"COQ VERIFIED {DEFAULT}: theorem corner_drop_alpha_0_309017" in out
    assert "axioms: exactly the reals' ClassicalDedekindReals.sig_forall_dec" in out
    assert "Uint63" not in out and "PrimInt63" not in out


@pytest.mark.slow
def test_all_certificates_in_coq(build):
    paths = sorted((ROOT / "certificates").glob("*.json"))
    code, out = run_coq(build, *paths)
    print(out)
    assert code == 0, out
    assert out.count("COQ VERIFIED") == len(paths) == 8


# --------------------------------------------------------- tampered copies

def sub_certificate() -> dict:
    """The default certificate restricted to six configurations, three of them limiting."""
    cert = load()
    limiting = set(cert["bound"]["limiting_configurations"][:3])
    keep = [c for c in cert["configurations"] if c["id"] in limiting]
    keep += [c for c in cert["configurations"][:3] if c["id"] not in limiting]
    cert["configurations"] = keep
    return cert


def tangent_above(degrees: F) -> F:
    """A rational ``t >= tan(degrees)``, shown by the exact checker's series."""
    t = F(math.tan(float(degrees) * math.pi / 180) * (1 + 1e-12))
    assert check.tangent_covers(t, degrees)
    return t


def raise_bound(cert):
    theta = F(56598938, 10 ** 7)                         # 5.6598938 > the true 5.65989378...
    cert["threshold"].update(degrees=check.fmt(theta), tangent=check.fmt(tangent_above(theta)))


def raise_degrees_only(cert):
    cert["threshold"]["degrees"] = "57/10"               # 5.7 deg, tangent kept


def move_segment_ends(cert):
    cert["model"]["alpha"] = "3/10"                      # every segment end moves


def change_edge(cert):
    """Vertex 1's first edge of a limiting configuration becomes (p2 - p1) / alpha: the
    vertex can warp onto vertex 2, a triangle without area."""
    c = cert["configurations"][0]
    alpha = F(cert["model"]["alpha"])
    p1, p2 = ([F(x) for x in c["triangle"][k]] for k in (1, 2))
    c["edges"][1][0] = [check.fmt((p2[k] - p1[k]) / alpha) for k in range(2)]


@pytest.mark.slow
def test_tampered_certificates_fail_in_coq(build, tmp_path):
    base = sub_certificate()
    paths = {}
    for name, change in [("control", None), ("raised_bound", raise_bound),
                         ("raised_degrees_only", raise_degrees_only),
                         ("moved_segment_ends", move_segment_ends),
                         ("changed_edge", change_edge)]:
        cert = copy.deepcopy(base)
        if change:
            change(cert)
        paths[name] = tmp_path / f"{name}.json"
        paths[name].write_text(json.dumps(cert))
    code, out = run_coq(build, *paths.values())
    print(out)
    assert code == 1, out
    assert f"COQ VERIFIED {paths['control']}" in out
    for name in ("raised_bound", "raised_degrees_only", "moved_segment_ends", "changed_edge"):
        assert f"COQ FAILED {paths[name]}" in out, name
    failed = {name: next(x for x in out.splitlines() if x.startswith(f"COQ FAILED {p}"))
              for name, p in paths.items() if name != "control"}
    assert "in lemma tangent" in failed["raised_degrees_only"]
    for name in ("raised_bound", "moved_segment_ends", "changed_edge"):
        assert "in lemma checked" in failed[name], failed[name]
