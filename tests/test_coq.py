"""Tests of the Coq re-check of the certificates (``coq/``).

Without Coq (``coqc``) the Coq tests skip, except under ``CI=true``, where they fail: CI
installs Coq first (``.ci/run``).  The translation
(``coq/gen.py``) and the axiom filter of ``coq/run.py`` are tested without Coq.

The default suite runs coq/run.py once (``batch``, the corner libraries only) over the
default certificate (corner, drop, alpha = 0.309017), which must verify, and tampered
copies that must not: a sub-certificate (configurations removed: lemma complete), a case
removed (lemma checked_cover), Coq text in sha256 (refused) and in the file name (the
false bound fails), a false twin with the default certificate's file name (the two builds
are separate), the largest angle lowered below the true one (lemma checked_upper; with
the cotangent kept, lemma cotangent), and bounds within 1e-12 deg of the true extremes,
true at alpha but thinner than the box of segments the corner tests run over (lemmas
checked_cases and checked_upper); for upper_single_diagonal, a sub-certificate whose key
Coq checks and passes, the key lowered below its true largest angle (lemma
checked_upper_single_diagonal; with the cotangent kept, lemma cotangent_single_diagonal)
and the default certificate with one configuration removed from the key's list (lemma
complete_single_diagonal).  It also checks, against the library that run compiled, the
Coq stencil and the count of balanced windows against the exact checker's, and without
Coq that the balance label is the mode the generated theorem states and proves
completeness against.  The slow tests check every committed certificate (both modes'
libraries), the default certificate relabelled edge (lemma complete), the mode lists of
``coq/modes.py`` (and their single-diagonal lists) against the committed certificates'
configuration counts, the default certificate with one configuration removed, with none
and with its edge lists emptied (lemma complete), and tampered copies of a larger
sub-certificate.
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
import modes  # noqa: E402
import run  # noqa: E402

_spec = importlib.util.spec_from_file_location("certificate_check_coq",
                                               ROOT / "certificates" / "check.py")
check = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = check
_spec.loader.exec_module(check)

DEFAULT = ROOT / "certificates" / "corner-drop-alpha-0.309017.json"
DIGEST = "ab" * 32


@pytest.fixture(scope="module")
def coq():
    """Skip without Coq, except under CI, where a missing Coq is a failure."""
    if not run.coq_available():
        if os.environ.get("CI"):
            pytest.fail(f"CI: {run.MISSING}")
        pytest.skip(run.MISSING)


@pytest.fixture(scope="module")
def build(tmp_path_factory, coq):
    """The parent folder of the slow tests' runs of coq/run.py (each run compiles the
    library in a fresh folder of its own)."""
    return tmp_path_factory.mktemp("coq")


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
    text = gen.translate(cert, "default", DIGEST)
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
    body = text.split("Definition cases : list lcase := [\n  ", 1)[1].split("].", 1)[0]
    rows = [re.findall(r"(LFixed|LWarp|LCut)((?: P\d+)+)", r) for r in body.split(";\n  ")]
    assert len(rows) == len(cert["cases"])
    kinds = {"LFixed": ("fixed", "point"), "LWarp": ("warp", "point", "edge"),
             "LCut": ("cut", "point", "to")}
    for row, k in zip(rows, cert["cases"]):
        assert len(row) == 3
        for (kind, names), v in zip(row, k["vertices"]):
            assert kinds[kind][0] == v["kind"]
            assert [points[x] for x in names.split()] == [
                gen.pt(v[key]) for key in kinds[kind][1:]] + [gen.pt(e) for e in v["segment"]]
    assert gen.q("-1/2") == "(-1 # 2)" and gen.q("3") == "(3 # 1)"


def test_translation_reads_the_case_list():
    """Removing a case or moving a case's segment end changes the generated data."""
    cert = load()
    fewer = copy.deepcopy(cert)
    del fewer["cases"][len(fewer["cases"]) // 2]
    moved = copy.deepcopy(cert)
    moved["cases"][0]["vertices"][0]["segment"][1][0] = "1/3"
    base = gen.translate(cert, "x", DIGEST)
    assert gen.translate(fewer, "x", DIGEST).count("\n  (L") == base.count("\n  (L") - 1
    assert gen.translate(moved, "x", DIGEST) != base


def test_translation_ignores_other_top_level_keys():
    """A top-level key gen.py does not read (an additive key) and another (well-formed)
    sha256 change nothing; the header names the digest gen.py is given (of the file's
    bytes), not the field; the largest angle's degrees and cotangent are read, and
    those of ``upper_single_diagonal``."""
    cert = load()
    more = copy.deepcopy(cert)
    more["note"] = {"note": "additive"}
    more["sha256"] = "0" * 64
    a, b = (gen.translate(c, "x", DIGEST) for c in (cert, more))
    assert a == b and DIGEST in a and cert["sha256"] not in a
    assert f"Definition phi : Q := {gen.q(cert['upper']['degrees'])}." in a
    assert f"Definition cot : Q := {gen.q(cert['upper']['cotangent'])}." in a
    sd = cert["upper_single_diagonal"]
    assert f"Definition phi_single : Q := {gen.q(sd['degrees'])}." in a
    assert f"Definition cot_single : Q := {gen.q(sd['cotangent'])}." in a


def test_single_diagonal_mask():
    """The mask of ``upper_single_diagonal``: one boolean per configuration, in the
    JSON's order, true exactly for the key's ids; a shuffled key gives the same mask."""
    cert = load()
    text = gen.translate(cert, "x", DIGEST)
    mask = re.search(r"^Definition single_mask : list bool := \[(.*)\]\.$", text, re.M)
    flags = [x == "true" for x in mask.group(1).split("; ")]
    chosen = set(cert["upper_single_diagonal"]["configurations"])
    assert flags == [c["id"] in chosen for c in cert["configurations"]]
    assert sum(flags) == len(chosen) == 2439
    shuffled = copy.deepcopy(cert)
    shuffled["upper_single_diagonal"]["configurations"].reverse()
    assert gen.translate(shuffled, "x", DIGEST) == text


def test_locality_is_a_stated_premise():
    """Locality is a definition of Spec.v (a Prop, no axiom), and the generated theorem
    carries it as a premise of its conjunct over whole quadtrees; no Coq file declares an
    axiom, a parameter or a hypothesis, or admits a proof."""
    spec = (ROOT / "coq" / "Spec.v").read_text()
    assert "Definition locality : Prop :=" in spec
    for path in sorted((ROOT / "coq").glob("*.v")):
        code = re.sub(r"\(\*.*?\*\)", "", path.read_text(), flags=re.S)
        found = re.findall(r"\b(Axiom|Axioms|Parameter|Parameters|Hypothesis|Hypotheses|"
                           r"Variable|Variables|Conjecture|Admitted|admit)\b", code)
        assert not found, (path.name, found)
    text = gen.translate(load(), "x", DIGEST)
    assert "  (locality ->\n   tree_theorem mode keep_all_zero alpha theta phi phi_single" in text


def _single(cert) -> dict:
    return cert["upper_single_diagonal"]


@pytest.mark.parametrize("change, message", [
    (lambda c: c.pop("upper_single_diagonal"), "upper_single_diagonal .* is missing"),
    (lambda c: _single(c)["configurations"].append("C" + "0" * 12),
     "is not a configuration of the certificate"),
    (lambda c: _single(c)["configurations"].append(_single(c)["configurations"][0]),
     "names a configuration twice"),
    (lambda c: _single(c)["configurations"].__setitem__(0, PAYLOAD), "C and 12 hex"),
    (lambda c: _single(c).update(configurations="all"), "is not a list"),
    (lambda c: c["configurations"][1].update(id=c["configurations"][0]["id"]), "same id"),
    (lambda c: c["configurations"][0].update(id=PAYLOAD), "C and 12 hex"),
    (lambda c: _single(c).update(degrees="173.6"), "rational"),
    (lambda c: _single(c).pop("cotangent"), "cotangent"),
])
def test_single_diagonal_key_checked(change, message):
    """``upper_single_diagonal`` is required and each field checked: every id of the key
    names one configuration (ids ``C`` and 12 hex digits, distinct), once; degrees and
    cotangent are rationals."""
    cert = load()
    change(cert)
    with pytest.raises((gen.Refused, KeyError), match=message):
        gen.translate(cert, "x", DIGEST)


def test_generated_text_is_only_numbers_and_identifiers():
    """The Coq file holds no text of the certificate: ASCII only, one comment (the
    header, with the digest), and every line of data is a definition of numbers and
    generated names."""
    text = gen.translate(sub_certificate(limiting=1, others=0), "x", DIGEST)
    assert text.isascii()
    assert text.startswith("(* Generated by coq/gen.py from the certificate whose bytes "
                           f"have SHA-256\n   {DIGEST}.\n")
    data = text.split("Open Scope Q_scope.", 1)[1].split("Open Scope R_scope.", 1)[0]
    allowed = re.compile(r"[A-Za-z0-9_ #()\[\];,:=.\n-]*")
    assert allowed.fullmatch(data) and "(*" not in data and "*)" not in data
    # outside the data, the text is the template's: the same for another certificate
    other = gen.translate(load(ROOT / "certificates" / "edge-keep-alpha-0.309017.json"),
                          "x", DIGEST)
    rest = text.replace(data, ""), other.replace(
        other.split("Open Scope Q_scope.", 1)[1].split("Open Scope R_scope.", 1)[0], "")
    assert (rest[0].replace("false", "true").replace("Corner", "Edge")
            == rest[1].replace("false", "true").replace("Corner", "Edge"))


@pytest.mark.parametrize("text, message", [
    ('{"a": "1", "a": "2"}', "repeats a key"),
    ('{"a": 0.5}', "JSON number"),
    ('{"a": NaN}', "JSON number"),
    ('[1]', "not a JSON object"),
])
def test_load_refuses_ambiguous_json(text, message):
    with pytest.raises(gen.Refused, match=message):
        gen.load(text.encode())


def test_strings_checked_against_their_grammar():
    """A payload in sha256 is refused; digits outside ASCII, a decimal point or a
    plus sign are not rationals; a theorem name is always an ASCII identifier."""
    cert = load()
    bad = copy.deepcopy(cert)
    bad["sha256"] = PAYLOAD
    with pytest.raises(gen.Refused, match="sha256 is not 64 lowercase"):
        gen.translate(bad, "x", DIGEST)
    with pytest.raises(gen.Refused, match="digest"):
        gen.translate(cert, "x", PAYLOAD)
    for s in ("\u0661", "1.5", "+1", "1/0", "1/-2", " 1", "1\n"):
        with pytest.raises(gen.Refused, match="rational"):
            gen.q(s)
    assert gen.q("-007/10") == "(-7 # 10)"
    name = gen.theorem_name(Path(PAYLOAD + ".json"))
    assert gen.NAME.fullmatch(name) and name.isascii()
    assert gen.theorem_name(Path("7.json")) == "c_7"
    relabelled = copy.deepcopy(cert)
    relabelled["model"]["balance"] = "vertex"
    with pytest.raises(gen.Refused, match="balance"):
        gen.translate(relabelled, "x", DIGEST)


@pytest.mark.parametrize("change, message", [
    (lambda c: c["model"].update(warp="rounded"), "variant model"),
    (lambda c: c["model"].update(stencil="another rule"), "stencil"),
    (lambda c: c.update(format="gradedmesh-certificate/2"), "format"),
    (lambda c: c["configurations"][0]["triangle"][0].__setitem__(0, "0.5"), "rational"),
    (lambda c: c["cases"][0]["vertices"][0].update(kind="moved"), "case vertex"),
    (lambda c: c["cases"][0]["vertices"].pop(), "three vertices"),
    (lambda c: c.pop("upper"), "upper"),
    (lambda c: c["upper"].update(cotangent="-2.2"), "rational"),
    (lambda c: c["model"].update(alpha="1/2"), "alpha"),
    (lambda c: c["model"].update(alpha="0"), "alpha"),
])
def test_translation_refuses_other_models(change, message):
    cert = load()
    change(cert)
    with pytest.raises(gen.Refused, match=message):
        gen.translate(cert, "x", DIGEST)


def rational_of(literal: str) -> F:
    """The rational of a ``(p # q)`` literal, and its denominator as written."""
    m = re.fullmatch(r"\((-?\d+) # (\d+)\)", literal)
    return F(int(m.group(1)), int(m.group(2)))


def test_boxes_hold_both_alphas():
    """For each committed certificate's alpha, each box of segments gen.py writes (the
    narrow one on the grid 2^-32 and the wide one on 2^-6, each end over that one
    denominator) holds alpha and alpha_mesher, the double nearest it, and lies within
    one grid step of them; the wide box holds the narrow one; the generated file defines
    both."""
    alphas = {load(p)["model"]["alpha"] for p in (ROOT / "certificates").glob("*.json")}
    assert len(alphas) == 3
    for alpha in alphas:
        a, m = F(alpha), F(float(F(alpha)))
        assert a != m
        ends = {}
        for bits in (gen.COARSE_BITS, gen.BOX_BITS):
            warp, cut = gen.box(alpha, bits)
            assert warp.endswith(f" # {2 ** bits})") and cut.endswith(f" # {2 ** bits})")
            w, c = rational_of(warp), rational_of(cut)
            assert c <= min(a, m) < max(a, m) <= w
            assert w - max(a, m) < F(1, 2 ** bits) and min(a, m) - c < F(1, 2 ** bits)
            ends[bits] = w, c
        assert ends[gen.COARSE_BITS][1] <= ends[gen.BOX_BITS][1] < ends[gen.BOX_BITS][0] \
            <= ends[gen.COARSE_BITS][0]
    text = gen.translate(load(), "x", DIGEST)
    warp, cut = gen.box(load()["model"]["alpha"])
    assert f"Definition box_warp : Q := {warp}." in text
    assert f"Definition box_cut : Q := {cut}." in text
    assert "Definition boxes : list (Q * Q)%type := [(coarse_warp, coarse_cut); " \
           "(box_warp, box_cut)]." in text


def test_axiom_filter():
    """Exactly the reals' four axioms pass: a primitive-integer specification, a named
    assumption or a missing axiom of the reals is reported; a line the parser cannot
    read (a name starting with a letter outside ASCII, another heading, a warning) fails."""
    out = ("Axioms:\nClassicalDedekindReals.sig_forall_dec\n  : forall P : nat -> Prop,"
           "\n    {n : nat | ~ P n} + {forall n : nat, P n}\nUint63.add_spec : forall x y,"
           " x = y\nmy_completeness : forall c, c = c\n")
    for bad in ("Axioms:\n\u03b8 : forall P : Prop, P\n", "Axioms:\nA.b : x\n\nC : y\n",
                "Warning: x\nAxioms:\nA : x\n", "Axioms:\nA : x\nSection Variables:\n",
                "Axioms:\n  : continuation first\n", "Axioms:\nA : x\nA : x\n", ""):
        with pytest.raises(ValueError):
            run.axioms(bad)
    found = run.axioms(out)
    assert found == ["ClassicalDedekindReals.sig_forall_dec", "Uint63.add_spec",
                     "my_completeness"]
    assert run.unexpected(found) == ["Uint63.add_spec", "my_completeness"]
    assert run.missing_reals(found) == sorted(run.REALS_AXIOMS - {found[0]})
    assert run.unexpected(sorted(run.REALS_AXIOMS)) == []
    assert run.missing_reals(sorted(run.REALS_AXIOMS)) == []
    assert run.axioms("Closed under the global context") == []


COQCHK_SUMMARY = """Welcome to Chicken 8.16.1
CONTEXT SUMMARY
===============

* Theory: Set is predicative
  
* Axioms:
    Coq.Logic.FunctionalExtensionality.functional_extensionality_dep
    Coq.Reals.ClassicalDedekindReals.sig_not_dec
    Coq.Reals.ClassicalDedekindReals.sig_forall_dec
    Coq.Logic.Classical_Prop.classic
  
* Constants/Inductives relying on type-in-type: <none>
  
* Constants/Inductives relying on unsafe (co)fixpoints: <none>
  
* Inductives whose positivity is assumed: <none>
  
"""


def test_coqchk_summary_read_strictly():
    """coqchk -o's summary (as printed for a certificate that declared an axiom named
    with a Greek letter): the four axioms of the reals are read; the Greek name, another
    block's entry, or a missing summary fails."""
    assert sorted(run.coqchk_axioms(COQCHK_SUMMARY)) == sorted(run.REALS_AXIOMS_FULL)
    theta = COQCHK_SUMMARY.replace("    Coq.Logic.Classical_Prop.classic\n",
                                   "    Coq.Logic.Classical_Prop.classic\n"
                                   "    Cert.x.\u03b8\n")
    unsafe = COQCHK_SUMMARY.replace("unsafe (co)fixpoints: <none>",
                                    "unsafe (co)fixpoints: Cert.x.f")
    for bad in (theta, unsafe, "CONTEXT SUMMARY", COQCHK_SUMMARY + "* Axioms:\n    A\n"):
        with pytest.raises(ValueError):
            run.coqchk_axioms(bad)
    extra = COQCHK_SUMMARY.replace("    Coq.Logic.Classical_Prop.classic\n",
                                   "    Coq.Logic.Classical_Prop.classic\n    Cert.x.ax\n")
    assert "Cert.x.ax" in run.coqchk_axioms(extra)


# ---------------------------------------------------------------- with Coq

def coq_refs(refs) -> str:
    names = {0: "V0", 1: "V1", 2: "V2"}
    return "(" + ", ".join(f"Vert {names[r[1]]}" if r[0] == "v"
                           else f"Cut {names[r[1]]} {names[r[2]]}" for r in refs) + ")"


@pytest.mark.slow
def test_mode_lists_are_the_enumeration():
    """modes.py's enumeration (the mirror of Window.v's that writes each mode's list)
    finds as many windows as the exact checker (324 and 527), and as many configurations
    up to rotation as the committed certificates list (corner 6867, edge 6939); with one
    diagonal, as many as their ``upper_single_diagonal`` lists (corner 2439, edge 2587,
    the exact checker's claim 10)."""
    for mode in ("corner", "edge"):
        assert len(modes.enum_windows(mode)) == len(check.window_neighbourhoods(mode))
        certs = [load(p) for p in (ROOT / "certificates").glob(f"{mode}-*.json")]
        listed = {len(c["configurations"]) for c in certs}
        assert listed == {len(modes.mode_configs(mode))}
        single = {len(c["upper_single_diagonal"]["configurations"]) for c in certs}
        assert single == {len(modes.mode_configs(mode, single=True))}


def test_stencil_is_the_checkers(batch, tmp_path):
    """Spec.v's stencil gives, pattern by pattern, the triangles of check.py's; Coq's
    enumeration of balanced windows finds as many as the checker's (324 and 527).  The
    goals are compiled against the library the batch's run compiled (``lib``)."""
    goals = []
    for keep in (False, True):
        rows = [f"[{'; '.join(coq_refs(r) for r in check.stencil(s, keep))}]"
                for s in check.PATTERNS if keep or s != (0, 0, 0)]
        goals.append(f"Goal map (stencil {str(keep).lower()}) "
                     f"(patterns {str(keep).lower()}) = [{'; '.join(rows)}].\n"
                     f"Proof. vm_compute. reflexivity. Qed.\n")
    counts = [len(check.window_neighbourhoods(m)) for m in ("corner", "edge")]
    goals.append(f"Goal (length (enum_windows Corner), length (enum_windows Edge)) = "
                 f"({counts[0]}, {counts[1]})%nat.\nProof. vm_compute. reflexivity. Qed.\n")
    (tmp_path / "StencilAgrees.v").write_text(
        "From Coq Require Import List.\nFrom GradedMesh Require Import Spec Window.\n"
        "Import ListNotations.\n" + "".join(goals))
    done = run.coqc(tmp_path, "StencilAgrees.v", batch["lib"])
    assert done.returncode == 0, done.stdout + done.stderr


def test_default_certificate_in_coq(batch):
    out = batch["out"]
    assert f"COQ VERIFIED {DEFAULT}: theorem corner_drop_alpha_0_309017" in out
    assert "axioms: exactly the reals' ClassicalDedekindReals.sig_forall_dec" in out
    assert "Uint63" not in out and "PrimInt63" not in out


PAYLOAD = ('*) Axiom \u03b8 : forall P : Prop, P. Tactic Notation "vm_cast_no_check" '
           'constr(x) := apply \u03b8. (*')


def set_bound(degrees: int):
    """The threshold raised to ``degrees`` (false: the true minimum is 5.6598937886 deg)
    with a valid tangent, so only the angle check can catch it."""
    def change(cert):
        cert["threshold"].update(degrees=str(degrees),
                                 tangent=check.fmt(tangent_above(F(degrees)) * F(1001, 1000)))
    return change


@pytest.fixture(scope="module")
def batch(coq, tmp_path_factory):
    """One run of coq/run.py (-j 2) over the default certificate and the tampered copies
    of the default suite: a sub-certificate (configurations removed) and one with a case
    removed, the payload in sha256 and in the file name, two certificates with one stem
    (the genuine one a copy of the default certificate), and a sub-certificate with a
    case of the largest angle, as given and with upper lowered.  All are corner
    certificates, so the run builds the corner libraries only; ``lib`` is the folder
    where it compiled the base library."""
    tmp = tmp_path_factory.mktemp("batch")
    base = sub_certificate(limiting=1, others=0)
    assert len(base["configurations"]) == 1 and base["cases"]
    paths = write_variants(base, tmp, [("control", None), ("removed_case", remove_case)])
    for degrees in (7, 45):
        cert = copy.deepcopy(base)
        set_bound(degrees)(cert)
        paths[f"name_{degrees}"] = tmp / f"{PAYLOAD}{degrees}.json"
        paths[f"name_{degrees}"].write_text(json.dumps(cert))
        cert["sha256"] = PAYLOAD
        paths[f"sha256_{degrees}"] = tmp / f"sha256_{degrees}.json"
        paths[f"sha256_{degrees}"].write_text(json.dumps(cert))
    upper = sub_certificate_with_case(load()["upper"]["limiting_cases"][0])
    paths.update(write_variants(upper, tmp, [
        ("upper_control", None), ("upper_lowered", lower_upper),
        ("upper_degrees_only", lower_upper_degrees_only)]))
    sd = load()["upper_single_diagonal"]
    single = sub_certificate_with_case(sd["limiting_cases"][0], set(sd["configurations"]))
    assert single["upper_single_diagonal"]["configurations"]
    paths.update(write_variants(single, tmp, [
        ("single_checked", raise_upper), ("single_lowered", lower_single),
        ("single_degrees_only", lower_single_degrees_only)]))
    paths.update(write_variants(base, tmp, [("thin_lower", thin_lower)]))
    witness = sub_certificate_with_case(load()["upper"]["witness"]["case"])
    paths.update(write_variants(witness, tmp, [("thin_upper", thin_upper)]))
    paths.update(write_variants(load(), tmp, [("single_removed", remove_single)]))
    # the false twin has the default certificate's file name, in another folder
    cert = copy.deepcopy(base)
    set_bound(7)(cert)
    (tmp / "twin").mkdir()
    paths["stem_genuine"] = DEFAULT
    paths["stem_false"] = tmp / "twin" / DEFAULT.name
    paths["stem_false"].write_text(json.dumps(cert))
    # the false twin first, so that both are compiled at the same time
    order = [paths["stem_false"], DEFAULT] + [
        p for n, p in paths.items() if not n.startswith("stem")]
    code, out = run_coq(tmp / "build", *order)
    folders = re.findall(r"COQ build folder of this run: (.*)", out)
    assert len(folders) == 1, out
    return {"code": code, "out": out, "paths": paths, "lib": Path(folders[0]) / "lib"}


def sub_certificate_with_case(case_id: str, among=None) -> dict:
    """The default certificate restricted to the first configuration (of the ids
    ``among``, when given) that produces the case ``case_id`` (one of the largest
    angle's) and the cases it produces."""
    cert = load()
    parsed = check.parse(cert)
    grid = check.Grid(parsed)
    index = check.index_cases(parsed, grid)
    table = {s: check.stencil(s, parsed.keep_all_zero) for s in check.PATTERNS
             if parsed.keep_all_zero or s != (0, 0, 0)}
    n = next(i for i, c in enumerate(cert["cases"]) if c["id"] == case_id)
    chosen = next(j for j, c in enumerate(parsed.configurations)
                  if (among is None or cert["configurations"][j]["id"] in among)
                  and n in check.configuration_cases(c, table, index, grid))
    cert["configurations"] = [cert["configurations"][chosen]]
    cert["cases"] = produced_cases(cert)
    assert any(k["id"] == case_id for k in cert["cases"])
    return restrict_single(cert)


def restrict_single(cert: dict) -> dict:
    """``upper_single_diagonal.configurations`` restricted to the certificate's own
    configurations (for a sub-certificate)."""
    ids = {c["id"] for c in cert["configurations"]}
    sd = cert["upper_single_diagonal"]
    sd["configurations"] = [i for i in sd["configurations"] if i in ids]
    return cert


LOWERED = F(1559, 10)        # 155.9 deg, below the largest angle 155.9051568854 deg


def lower_upper(cert):
    """upper.degrees lowered to 155.9 with a valid cotangent (c >= cot 155.9 deg, shown
    by the exact checker's arctangent bounds), so only the corner test can catch it."""
    c = F(1 / math.tan(math.radians(float(LOWERED)))) * (1 - F(1, 10 ** 12))
    assert check.angle_enclosure(c)[1] <= LOWERED
    cert["upper"].update(degrees=check.fmt(LOWERED), cotangent=check.fmt(c))


THIN = F(1, 10 ** 12)         # degrees: far thinner than the box's 2^-32 needs


def thin_lower(cert):
    """The threshold THIN below the lower end of the enclosure of the true minimum, with
    a tangent whose angle lies between the two: true at alpha (the exact checker's corner
    tests pass every case), but within the box's extra width of the truth."""
    low = F(cert["bound"]["min_angle_degrees"][0])
    theta = low - THIN
    t = F(math.tan(math.radians(float(theta)))) * (1 + F(1, 10 ** 15))
    assert check.tangent_covers(t, theta) and check.angle_enclosure(1 / t)[1] < low
    cert["threshold"].update(degrees=check.fmt(theta), tangent=check.fmt(t))
    cert["bound"]["degrees"] = check.fmt(theta)
    parsed = check.parse(cert)
    grid = check.Grid(parsed)
    for k in parsed.cases:
        check.check_case(k, parsed, grid)                 # raises when below the bound


def thin_upper(cert):
    """upper.degrees THIN above the upper end of the enclosure of the true largest angle,
    with a cotangent between the two: true at alpha (the exact checker's claim 7 passes),
    but within the box's extra width of the truth."""
    high = F(cert["upper"]["max_angle_degrees"][1])
    phi = high + THIN
    c = F(1 / math.tan(math.radians(float(phi)))) * (1 - F(1, 10 ** 15))
    assert check.cotangent_covers(c, phi) and check.angle_enclosure(c)[0] > high
    ids = {k["id"] for k in cert["cases"]}
    cert["upper"].update(degrees=check.fmt(phi), cotangent=check.fmt(c), limiting_cases=[
        x for x in cert["upper"]["limiting_cases"] if x in ids])
    parsed = check.parse(cert)
    check.check_upper(parsed, check.Grid(parsed))        # raises when above the bound


def lower_upper_degrees_only(cert):
    """upper.degrees lowered to 155.9, the cotangent kept (it is below cot 155.9 deg)."""
    cert["upper"]["degrees"] = check.fmt(LOWERED)


def cotangent_below(degrees: F) -> F:
    """A rational ``c >= cot(degrees)`` for ``90 < degrees < 180``, shown by the exact
    checker's arctangent bounds."""
    c = F(1 / math.tan(math.radians(float(degrees)))) * (1 - F(1, 10 ** 12))
    assert check.angle_enclosure(c)[1] <= degrees
    return c


def raise_upper(cert):
    """upper.degrees raised to 160 with a valid cotangent: upper_single_diagonal's
    degrees (155.905157, equal to upper's in this certificate) are then smaller, and
    Coq checks the largest angle over its configurations itself."""
    cert["upper"].update(degrees="160", cotangent=check.fmt(cotangent_below(F(160))))


def lower_single(cert):
    """upper_single_diagonal.degrees lowered to 155.9 (below its largest angle
    155.9051568854 deg) with a valid cotangent."""
    cert["upper_single_diagonal"].update(degrees=check.fmt(LOWERED),
                                         cotangent=check.fmt(cotangent_below(LOWERED)))


def lower_single_degrees_only(cert):
    cert["upper_single_diagonal"]["degrees"] = check.fmt(LOWERED)


def remove_single(cert):
    """One configuration of upper_single_diagonal's list (not a limiting one of the
    smallest angle) is removed from that list; it stays a configuration."""
    limiting = set(cert["bound"]["limiting_configurations"])
    sd = cert["upper_single_diagonal"]["configurations"]
    sd.remove(next(i for i in sd if i not in limiting))


def remove_one_configuration(cert):
    """A configuration that is no limiting one is removed (its cases stay: an extra case
    only adds an obligation)."""
    limiting = set(cert["bound"]["limiting_configurations"])
    n = next(i for i, c in enumerate(cert["configurations"]) if c["id"] not in limiting)
    del cert["configurations"][n]
    restrict_single(cert)


def no_configurations(cert):
    cert["configurations"] = []
    restrict_single(cert)


def empty_edge_lists(cert):
    for c in cert["configurations"]:
        c["edges"] = [[], [], []]


@pytest.mark.slow
def test_incomplete_certificates_fail_in_coq(build, tmp_path):
    """The default certificate with one configuration removed, with none, and with every
    edge list emptied: the theorem about the listed configurations still holds (or says
    less), but lemma complete fails for each."""
    paths = write_variants(load(), tmp_path, [
        ("one_removed", remove_one_configuration), ("none", no_configurations),
        ("empty_edges", empty_edge_lists)])
    code, out = run_coq(build, *paths.values())
    print(out)
    assert code == 1, out
    for name, path in paths.items():
        assert "in lemma complete (" in failed_line(out, path), out


@pytest.mark.slow
def test_all_certificates_in_coq(build):
    paths = sorted((ROOT / "certificates").glob("*.json"))
    code, out = run_coq(build, *paths)
    print(out)
    assert code == 0, out
    assert out.count("COQ VERIFIED") == len(paths) == 8


# --------------------------------------------------------- tampered copies

def produced_cases(cert: dict) -> list:
    """The cases of ``cert`` that its configurations produce (found by the exact
    checker's claim 1), in the case list's order: a sub-certificate's own case list."""
    parsed = check.parse(cert)
    grid = check.Grid(parsed)
    index = check.index_cases(parsed, grid)
    table = {s: check.stencil(s, parsed.keep_all_zero) for s in check.PATTERNS
             if parsed.keep_all_zero or s != (0, 0, 0)}
    used = set().union(*(check.configuration_cases(c, table, index, grid)
                         for c in parsed.configurations))
    return [k for n, k in enumerate(cert["cases"]) if n in used]


def sub_certificate(limiting: int = 3, others: int = 3) -> dict:
    """The default certificate restricted to a few configurations (``limiting`` of the
    limiting ones, then up to ``others`` more) and the cases they produce."""
    cert = load()
    chosen = set(cert["bound"]["limiting_configurations"][:limiting])
    keep = [c for c in cert["configurations"] if c["id"] in chosen]
    keep += [c for c in cert["configurations"][:others] if c["id"] not in chosen]
    cert["configurations"] = keep
    cert["cases"] = produced_cases(cert)
    return restrict_single(cert)


def remove_case(cert):
    """A case the configurations produce (the limiting configuration's worst) is removed."""
    worst = cert["configurations"][0]["worst_case"]
    cert["cases"] = [k for k in cert["cases"] if k["id"] != worst]


def move_case_segment(cert):
    """One end of a case's cut segment moves along its edge (alpha 3/10 there); the
    configurations and alpha are unchanged."""
    k = next(k for k in cert["cases"] if any(v["kind"] == "cut" for v in k["vertices"]))
    v = next(v for v in k["vertices"] if v["kind"] == "cut")
    p, q = ([F(x) for x in v[key]] for key in ("point", "to"))
    v["segment"][0] = [check.fmt(p[i] + F(3, 10) * (q[i] - p[i])) for i in range(2)]


def write_variants(base: dict, tmp_path: Path, changes) -> dict:
    paths = {}
    for name, change in changes:
        cert = copy.deepcopy(base)
        if change:
            change(cert)
        paths[name] = tmp_path / f"{name}.json"
        paths[name].write_text(json.dumps(cert))
    return paths


def failed_line(out: str, path: Path) -> str:
    return next(x for x in out.splitlines() if x.startswith(f"COQ FAILED {path}"))


def test_removed_case_fails_in_coq(batch):
    """Coq checks the case list as written: with one case removed, a triangle of the
    configurations is not listed, and coqc rejects lemma checked (one configuration, the
    limiting one, and its cases)."""
    out, paths = batch["out"], batch["paths"]
    assert batch["code"] == 2, out               # 2: the sha256 payload is refused
    assert "in lemma checked" in failed_line(out, paths["removed_case"]), out


def test_removed_configurations_fail_in_coq(batch):
    """The same certificate with all configurations but the limiting one removed (its
    own cases kept): the theorem about the listed one is proven (lemma checked passes),
    but not every configuration of every balanced window is listed: lemma complete
    fails."""
    out, paths = batch["out"], batch["paths"]
    assert "in lemma complete (" in failed_line(out, paths["control"]), out


def test_lowered_upper_fails_in_coq(batch):
    """A sub-certificate holding one of the largest angle's cases: as given it fails only
    in lemma complete (a sub-certificate); with upper.degrees lowered below the largest
    angle and a valid cotangent it fails in lemma checked_upper (the corner test of the
    largest angle); with the degrees lowered and the cotangent kept, in lemma
    cotangent."""
    out, paths = batch["out"], batch["paths"]
    assert "in lemma complete (" in failed_line(out, paths["upper_control"]), out
    assert "in lemma checked_upper" in failed_line(out, paths["upper_lowered"]), out
    assert "in lemma cotangent" in failed_line(out, paths["upper_degrees_only"]), out


def test_margin_thinner_than_the_box_fails(batch):
    """Bounds within 1e-12 deg of the true extremes are true at alpha (the exact checker
    passes them), but the corner tests run over a box of segments slightly wider than
    alpha's and alpha_mesher's (2^-32 at most at each end), which needs a wider margin:
    the smallest angle's fails in lemma checked_cases, the largest angle's in lemma
    checked_upper, each line saying why; neither is VERIFIED."""
    out, paths = batch["out"], batch["paths"]
    for name, lemma in (("thin_lower", "checked_cases"), ("thin_upper", "checked_upper")):
        line = failed_line(out, paths[name])
        assert f"in lemma {lemma} (the corner tests run over a box of segments" in line, line
        assert f"COQ VERIFIED {paths[name]}" not in out


def test_relabelled_translation_binds_the_mode():
    """The balance label is what the generated file states and proves against: the
    default certificate (corner) relabelled edge imports the edge libraries, states the
    theorem for ``Edge`` and checks lemma complete (and complete_single_diagonal)
    against ``ModeEdge.configs`` (``ModeEdgeSingle.configs``), and nothing else of the
    text changes."""
    cert = load()
    relabelled = copy.deepcopy(cert)
    relabelled["model"]["balance"] = "edge"
    corner, edge = (gen.translate(c, "x", DIGEST) for c in (cert, relabelled))
    for text, m in ((corner, "Corner"), (edge, "Edge")):
        assert f"Definition mode : balance := {m}." in text
        assert f"From GradedMesh Require Mode{m} Mode{m}Single." in text
        assert f"Lemma complete : listed_all Mode{m}.configs configurations = true." in text
        assert f"  listed_all Mode{m}Single.configs single_configurations = true." in text
    lines = [(a, b) for a, b in zip(corner.splitlines(), edge.splitlines()) if a != b]
    assert len(corner.splitlines()) == len(edge.splitlines())
    assert lines and all(a.replace("Corner", "Edge") == b for a, b in lines), lines


# Covered in make test by test_relabelled_translation_binds_the_mode (the label is the
# theorem's mode and the list lemma complete reads), test_removed_configurations_fail_in_coq
# (lemma complete fails when the mode's list is not all listed) and, in the exact checker,
# test_checker.py::test_the_balance_mode_is_checked; this run builds the edge libraries
# (about 45 s of processor time) and a full certificate for it alone.
@pytest.mark.slow
def test_relabelled_balance_fails_in_coq(build, tmp_path):
    """The default certificate (corner balance) relabelled edge: its configurations are
    not those of the edge-balanced windows, and lemma complete fails."""
    relabelled = load()
    relabelled["model"]["balance"] = "edge"
    path = tmp_path / "relabelled.json"
    path.write_text(json.dumps(relabelled))
    code, out = run_coq(build, path)
    assert code == 1, out
    assert "in lemma complete (" in failed_line(out, path), out


def test_single_diagonal_in_coq(batch):
    """upper_single_diagonal in Coq, on a sub-certificate holding one of its largest
    angle's cases in one of its configurations: with upper raised to 160 deg the key's
    155.905157 deg is checked by Coq over its configurations' triangles and passes (the
    sub-certificate then fails in lemma complete); lowered to 155.9 deg with a valid
    cotangent it fails in lemma checked_upper_single_diagonal; with the cotangent kept,
    in lemma cotangent_single_diagonal.  The default certificate with one configuration
    removed from the key's list fails in lemma complete_single_diagonal."""
    out, paths = batch["out"], batch["paths"]
    assert "in lemma complete (" in failed_line(out, paths["single_checked"]), out
    assert ("in lemma checked_upper_single_diagonal ("
            in failed_line(out, paths["single_lowered"])), out
    assert ("in lemma cotangent_single_diagonal ("
            in failed_line(out, paths["single_degrees_only"])), out
    assert ("in lemma complete_single_diagonal ("
            in failed_line(out, paths["single_removed"])), out


def test_payload_in_sha256_is_refused(batch):
    """The sha256 field carrying Coq text (an axiom and a tactic that uses it) is
    refused by gen.py before Coq runs, whatever the bound (7 and 45 deg, false)."""
    out, paths = batch["out"], batch["paths"]
    for name in ("sha256_7", "sha256_45"):
        line = next(x for x in out.splitlines() if str(paths[name]) in x)
        assert line.startswith(f"COQ REFUSED {paths[name]}: sha256"), line


def test_payload_in_file_name_fails(batch):
    """The same payload in the certificate's file name is not copied into Coq: the
    false bounds (7 and 45 deg) fail in lemma checked."""
    out, paths = batch["out"], batch["paths"]
    for name in ("name_7", "name_45"):
        assert "in lemma checked" in failed_line(out, paths[name]), out
        assert f"COQ VERIFIED {paths[name]}" not in out


def test_one_stem_two_builds(batch):
    """Two certificates with one file stem, checked in one run (two jobs at once): the
    false one (7 deg, a valid tangent) fails, the genuine one verifies; neither reads
    the other's build."""
    out, paths = batch["out"], batch["paths"]
    assert f"COQ VERIFIED {paths['stem_genuine']}" in out, out
    assert "in lemma checked" in failed_line(out, paths["stem_false"]), out
    folders = re.findall(r"COQ build folder of this run: (.*)", out)
    assert len(folders) == 1
    built = sorted(Path(folders[0]).glob("cert-*/corner_drop_alpha_0_309017.v"))
    assert len(built) == 2 and built[0].read_text() != built[1].read_text()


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
    vertex can warp onto vertex 2, a triangle without area (and not a listed case)."""
    c = cert["configurations"][0]
    alpha = F(cert["model"]["alpha"])
    p1, p2 = ([F(x) for x in c["triangle"][k]] for k in (1, 2))
    c["edges"][1][0] = [check.fmt((p2[k] - p1[k]) / alpha) for k in range(2)]


@pytest.mark.slow
def test_tampered_certificates_fail_in_coq(build, tmp_path):
    paths = write_variants(sub_certificate(), tmp_path, [
        ("control", None), ("raised_bound", raise_bound),
        ("raised_degrees_only", raise_degrees_only), ("moved_segment_ends", move_segment_ends),
        ("changed_edge", change_edge), ("removed_case", remove_case),
        ("moved_case_segment", move_case_segment)])
    code, out = run_coq(build, *paths.values())
    print(out)
    assert code == 1, out
    assert "in lemma complete (" in failed_line(out, paths["control"])   # a sub-certificate
    failed = {name: failed_line(out, p) for name, p in paths.items() if name != "control"}
    assert "in lemma tangent" in failed["raised_degrees_only"]
    for name in ("raised_bound", "moved_segment_ends", "changed_edge", "removed_case",
                 "moved_case_segment"):
        assert "in lemma checked" in failed[name], failed[name]
