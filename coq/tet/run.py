#!/usr/bin/env python3
"""Check 3D certificates in Coq: translate each (``gen.py``), compile with ``coqc``, and
inspect ``Print Assumptions`` of its theorem.

Usage: ``python3 coq/tet/run.py [--build DIR] [--families N] CERTIFICATE.json ...``

Each run builds in a fresh folder of its own, ``DIR/run-XXXXXXXX/``: ``lib/`` holds the
2D ``Tangent.v`` (library ``GradedMesh``), ``lib3/`` the files of :data:`LIBRARY`
(library ``GradedMesh3``), both compiled in this run, and one fresh subfolder per
certificate, so no ``.vo`` of another run or certificate is read.  Per certificate it
prints ``COQ VERIFIED <file>: theorem <name>, <n> families, dihedrals in [<lo>, <hi>]
deg, in <s> s (cpu <c> s)`` when ``coqc`` accepts the file and its whole output is
``Print Assumptions`` of the theorem listing exactly the four axioms of Coq's classical
reals (read strictly, by ``coq/run.py``'s ``axioms``), else ``COQ FAILED <file>: <why>``.
``--families N`` checks the first N families only (the theorem then speaks of those).
Exit status 0 when all are verified, 1 when any failed, 2 when ``coqc`` is missing or
gen.py refuses a certificate.  Standard library only.
"""
from __future__ import annotations

import argparse
import importlib.util
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _module(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


gen = _module("gen3", HERE / "gen.py")                # this folder's translation
run2d = _module("coq_run", HERE.parent / "run.py")   # coq/run.py: timed, axioms, REALS_AXIOMS

LIBRARY = ("Spec3.v", "Poly3.v", "Geom3.v", "Forms3.v", "Tangent3.v", "Check3.v")


def coqc(build: Path, name: str, lib: Path, lib3: Path):
    """``coqc`` on ``build/name`` with the two libraries; the result carries ``wall``
    and ``cpu`` (seconds)."""
    start = time.monotonic()
    done = run2d.timed(["coqc", "-q", "-Q", str(lib), "GradedMesh", "-Q", str(lib3),
                        "GradedMesh3", name], build)
    done.wall = time.monotonic() - start
    return done


def compile_libraries(lib: Path, lib3: Path) -> str | None:
    """Tangent.v into ``lib``, :data:`LIBRARY` into ``lib3``; an error or None."""
    for folder, names, src in ((lib, ("Tangent.v",), HERE.parent), (lib3, LIBRARY, HERE)):
        folder.mkdir(parents=True)
        for name in names:
            (folder / name).write_text((src / name).read_text(encoding="utf-8"),
                                       encoding="utf-8")
            done = coqc(folder, name, lib, lib3)
            if done.returncode != 0:
                return f"{name} does not compile: {done.stdout.strip()[-2000:]}"
    return None


def check_one(path: Path, run_dir: Path, lib: Path, lib3: Path,
              families: int | None) -> tuple[bool, str]:
    data = path.read_bytes()
    cert, digest = gen.load(data)
    name = gen.theorem_name(path)
    text = gen.translate(cert, name, digest, families)
    build = run_dir / name
    build.mkdir()
    (build / f"{name}.v").write_text(text, encoding="ascii")
    n = text.count("Family (")
    done = coqc(build, f"{name}.v", lib, lib3)
    took = f"in {done.wall:.1f} s (cpu {done.cpu:.1f} s)"
    if done.returncode != 0:
        return False, f"COQ FAILED {path}: coqc rejects {name}.v: {done.stdout.strip()[-600:]}"
    try:
        names = run2d.axioms(done.stdout)
    except ValueError as e:
        return False, f"COQ FAILED {path}: {e}"
    if set(names) != run2d.REALS_AXIOMS or len(names) != len(run2d.REALS_AXIOMS):
        return False, (f"COQ FAILED {path}: Print Assumptions of {name} lists "
                       f"{sorted(names)}, not exactly the four axioms of the reals")
    lo = re.search(r"Definition lo : Q := \(Qmake \((-?[0-9]+)\) ([0-9]+)\)", text)
    hi = re.search(r"Definition hi : Q := \(Qmake \((-?[0-9]+)\) ([0-9]+)\)", text)
    show = lambda m: str(gen.Fraction(int(m.group(1)), int(m.group(2))))  # noqa: E731
    return True, (f"COQ VERIFIED {path}: theorem {name}, {n} families, dihedrals in "
                  f"[{show(lo)}, {show(hi)}] deg, {took}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("certificates", nargs="+")
    ap.add_argument("--build", default=None, help="folder for the run's build folder")
    ap.add_argument("--families", type=int, default=None)
    a = ap.parse_args(argv)
    if shutil.which("coqc") is None:
        print(run2d.MISSING, file=sys.stderr)
        return 2
    base = Path(a.build) if a.build else Path(tempfile.gettempdir())
    base.mkdir(parents=True, exist_ok=True)
    run_dir = Path(tempfile.mkdtemp(prefix="run-", dir=base))
    lib, lib3 = run_dir / "lib", run_dir / "lib3"
    t0 = time.monotonic()
    err = compile_libraries(lib, lib3)
    if err:
        print(f"COQ FAILED: the library: {err}")
        return 1
    print(f"libraries compiled in {time.monotonic() - t0:.1f} s")
    status = 0
    for p in a.certificates:
        try:
            ok, msg = check_one(Path(p), run_dir, lib, lib3, a.families)
        except (gen.Refused, OSError) as e:
            print(f"gen.py: refused: {p}: {e}", file=sys.stderr)
            status = max(status, 2)
            continue
        print(msg, flush=True)
        if not ok:
            status = max(status, 1)
    if not a.build:
        shutil.rmtree(run_dir, ignore_errors=True)
    return status


if __name__ == "__main__":
    raise SystemExit(main())
