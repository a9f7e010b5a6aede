"""Tests of the Coq re-check of the 3D certificates (``coq/tet/``).

Without Coq (``coqc``) the Coq tests skip, except under ``CI=true``, where they fail (CI
installs Coq).  The translation (``coq/tet/gen.py``) is tested without Coq: malformed
fields, repeated keys, subdivided boxes and injection payloads are refused or never
reach the Coq text.

The default suite runs ``coq/tet/run.py`` once over small certificates cut out of the
8.5 deg surface certificate (its first families, the claim kept: a claim over fewer
families): the cut-out must verify; tampered copies must not: the claimed minimum raised
(lemma ``checked``: the tangent bound), a vertex moved so that the tetrahedron is flat
(the orientation test), and a family's sign flipped.  Two families of the 0.46 surface
certificate whose condition ``up3`` is proven on two leaves verify; with a leaf removed,
or with no leaves (the whole box), they fail.  The slow tests check the whole
surface certificate and the uniform certificate it relies on.
"""
from __future__ import annotations

import copy
import importlib.util
import json
import os
import re
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TET = ROOT / "coq" / "tet"
SURFACE = ROOT / "certificates" / "tet" / "surface" / "tclamp-corner-0.455506.json"
SUBDIVIDED = ROOT / "certificates" / "tet" / "surface" / "tclamp-corner-0.460000.json"
UNIFORM = ROOT / "certificates" / "tet" / "drop-0.285112-0.398822.json"


def _module(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


gen3 = _module("coq_tet_gen", TET / "gen.py")
check_tet = _module("coq_tet_check_tet", ROOT / "certificates" / "check_tet.py")


def load(path: Path = SURFACE) -> dict:
    return json.loads(path.read_text())


def cut(cert: dict, n: int) -> dict:
    out = copy.deepcopy(cert)
    out["families"] = out["families"][:n]
    return out


def write(tmp_path: Path, name: str, cert: dict) -> Path:
    p = tmp_path / name
    p.write_text(json.dumps(cert))
    return p


def gen_main(tmp_path: Path, path: Path, *extra: str):
    out = tmp_path / "out"
    out.mkdir(exist_ok=True)
    done = subprocess.run([sys.executable, str(TET / "gen.py"), str(path), str(out), *extra],
                          capture_output=True, text=True)
    return done.returncode, done.stdout, done.stderr


# ------------------------------------------------------------- without Coq

def test_no_admitted_axiom_or_parameter():
    for v in TET.glob("*.v"):
        text = re.sub(r"\(\*.*?\*\)", "", v.read_text(), flags=re.S)
        for word in ("Admitted", "admit", "Axiom", "Parameter", "Hypothesis", "Variable"):
            assert not re.search(rf"\b{word}\b", text), f"{v.name} uses {word}"


def test_translation_transcribes_numbers_only():
    cert = cut(load(), 5)
    cert["families"][0]["id"] = "*) Axiom evil : False. (*"
    cert["model"]["doc"] = "*) Axiom evil : False. (*"
    text = gen3.translate(cert, "t", "ab" * 32)
    assert "evil" not in text and text.count("*)") == 1      # the header only
    assert text.count("Family (") == 5
    assert "Definition lo : Q := (Qmake (17) 2)." in text    # 8.5
    assert "surface_frac (Qmake (227753) 500000)" in text
    # every line after the header is made of Coq syntax and numbers only
    for line in text.splitlines()[1:]:
        assert re.fullmatch(r"[A-Za-z0-9_ ()\[\];:=,.+\-*/>|'%]*", line), line


@pytest.mark.parametrize("edit, why", [
    (lambda c: c["families"][0].__setitem__("sign", "1"), "sign must be 1 or -1"),
    (lambda c: c["families"][0].__setitem__("sign", True), "sign must be 1 or -1"),
    (lambda c: c["families"][0]["vertices"][0].__setitem__(1, [0, 0, 1.5]), "not a point"),
    (lambda c: c["families"][0]["vertices"][0].__setitem__(1, [0, True, 0]), "not a point"),
    (lambda c: c["families"][0]["vertices"][0].__setitem__(1, [0, 0, 10 ** 13]), "not a point"),
    (lambda c: c["families"][0]["vertices"][0].__setitem__(0, "fix) (Axiom"), "unknown vertex"),
    (lambda c: c["families"][0]["vertices"][0].__setitem__(0, "zero"), "unknown vertex"),
    (lambda c: c["families"][0]["vertices"].pop(), "four vertices"),
    (lambda c: c["model"].__setitem__("beta", ["1/2", "1/3", "1/3"]), "(0, 1/2)"),
    (lambda c: c["model"].__setitem__("beta", ["1/3", "abc", "1/3"]), "not a rational"),
    (lambda c: c["model"].__setitem__("beta", ["1/3", "1/0", "1/3"]), "not a rational"),
    (lambda c: c["claim"].__setitem__("t_low", 0.15), "not a rational"),
    (lambda c: c["claim"].__setitem__("transition_min_dihedral_deg", "8.5e0"), "not a decimal"),
    (lambda c: c["families"][1].__setitem__("boxes", {"T": [[]]}), "dyadic intervals"),
    (lambda c: c["families"][1].__setitem__("boxes", {"T": [[[1, 2]]]}), "dyadic intervals"),
    (lambda c: c["families"][1].__setitem__("boxes", {"T": []}), "non-empty list"),
    (lambda c: c["families"][0].__setitem__("boxes", {"X": []}), "unknown condition"),
    (lambda c: c.__setitem__("format", "gradedmesh-tet-surface-certificate/2"), "format"),
    (lambda c: c.__setitem__("families", []), "non-empty"),
])
def test_malformed_refused(tmp_path, edit, why):
    cert = cut(load(), 3)
    edit(cert)
    rc, out, err = gen_main(tmp_path, write(tmp_path, "bad.json", cert))
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("gen.py: refused: ") and why in err, err


def test_repeated_key_refused(tmp_path):
    p = tmp_path / "dup.json"
    p.write_text('{"format": "a", "format": "b"}')
    rc, _, err = gen_main(tmp_path, p)
    assert rc == 2 and "repeats a key" in err


def test_file_name_becomes_an_identifier(tmp_path):
    p = write(tmp_path, "x*) Axiom evil : False. (*.json", cut(load(), 2))
    rc, out, _ = gen_main(tmp_path, p)
    assert rc == 0
    name = Path(out.strip()).stem
    assert re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name)
    text = Path(out.strip()).read_text()
    assert "evil" not in text.replace(name, "")


def test_flat_tamper_fails_the_exact_checker_too():
    """The moved vertex of the Coq test makes the tetrahedron flat: the standard-library
    checker's decision (check_tet.decide_box) fails its orientation as well."""
    fam = moved(load())["families"][0]
    ends = tuple((tuple(v[1]), tuple(v[1])) for v in fam["vertices"])
    assert check_tet.decide_box(ends, fam["sign"], {"T"}, Fraction(1, 10), Fraction(1, 10)) == ["T"]


def moved(cert: dict) -> dict:
    out = copy.deepcopy(cert)
    fam = out["families"][0]
    assert [v[0] for v in fam["vertices"]] == ["fix"] * 4
    assert fam["vertices"][3][1] == [4, 4, 4]
    fam["vertices"][3][1] = [0, 4, 8]                 # into the plane x = 0 of the others
    return out


# ----------------------------------------------------------------- with Coq

@pytest.fixture(scope="module")
def coq():
    if subprocess.run(["sh", "-c", "command -v coqc"], capture_output=True).returncode:
        if os.environ.get("CI"):
            pytest.fail("CI: coqc is missing")
        pytest.skip("coqc is missing")


def run_coq(build: Path, *paths: Path, families: int | None = None) -> tuple[int, str]:
    args = [sys.executable, str(TET / "run.py"), "--build", str(build), *map(str, paths)]
    if families:
        args[3:3] = ["--families", str(families)]
    done = subprocess.run(args, capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


def test_small_certificate_and_tampering(tmp_path, coq):
    base = cut(load(), 8)
    raised = copy.deepcopy(base)
    raised["claim"]["transition_min_dihedral_deg"] = "9.0"
    flipped = copy.deepcopy(base)
    flipped["families"][5]["sign"] = -flipped["families"][5]["sign"]
    leaves = load(SUBDIVIDED)
    leaves["families"] = [f for f in leaves["families"] if f.get("boxes")][:2]
    assert leaves["families"] and all(list(f["boxes"]) == ["up3"] for f in leaves["families"])
    removed, whole = copy.deepcopy(leaves), copy.deepcopy(leaves)
    removed["families"][0]["boxes"]["up3"].pop()
    whole["families"][0]["boxes"] = {}
    paths = [write(tmp_path, f"{n}.json", c) for n, c in
             (("small", base), ("raised", raised), ("flat", moved(base)), ("flipped", flipped),
              ("leaves", leaves), ("removed", removed), ("whole", whole))]
    rc, out = run_coq(tmp_path / "build", *paths)
    assert rc == 1, out
    lines = {p.stem: [ln for ln in out.splitlines() if str(p) in ln] for p in paths}
    assert lines["small"] and lines["small"][0].startswith("COQ VERIFIED"), out
    assert "8 families, dihedrals in [17/2, 15341/100] deg" in lines["small"][0]
    assert lines["leaves"] and lines["leaves"][0].startswith("COQ VERIFIED"), out
    for name in ("raised", "flat", "flipped", "removed", "whole"):
        assert lines[name] and lines[name][0].startswith("COQ FAILED"), out
        assert "coqc rejects" in lines[name][0], out


@pytest.mark.slow
def test_surface_certificate(tmp_path, coq):
    rc, out = run_coq(tmp_path, SURFACE)
    assert rc == 0 and "COQ VERIFIED" in out and "3360 families" in out, out


@pytest.mark.slow
def test_uniform_certificate(tmp_path, coq):
    rc, out = run_coq(tmp_path, UNIFORM)
    assert rc == 0 and "COQ VERIFIED" in out and "1954 families" in out, out
