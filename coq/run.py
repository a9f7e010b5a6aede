#!/usr/bin/env python3
"""Check certificates in Coq: translate each (``gen.py``), compile with ``coqc``, and
inspect ``Print Assumptions`` of its theorem.

Usage: ``python3 coq/run.py [--build DIR] [-j N] CERTIFICATE.json ...``

Per certificate it prints ``COQ VERIFIED <file>: theorem <name> ... in <s> s`` when
``coqc`` accepts the file and ``Print Assumptions`` of the theorem lists exactly the
standard axioms of Coq's classical real numbers (``REALS_AXIOMS``), nothing more; else
``COQ FAILED <file>: <why>``.  Exit status 0 when all are verified, 1 when any failed,
2 when ``coqc`` is missing or a certificate is refused.
Standard library only.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import gen  # noqa: E402

LIBRARY = ("Spec.v", "Tangent.v", "Check.v")     # in dependency order
# The standard axioms of Coq's real numbers (Reals is built on them): a theorem must rest
# on exactly these.
REALS_AXIOMS = {
    "ClassicalDedekindReals.sig_forall_dec",
    "ClassicalDedekindReals.sig_not_dec",
    "FunctionalExtensionality.functional_extensionality_dep",
    "Classical_Prop.classic",
}
MISSING = ("coqc is missing: run `make coq` (it installs the Debian package coq with "
           "apt-get, as root)")


def coq_available() -> bool:
    """``coqc`` on the path."""
    return shutil.which("coqc") is not None


def coqc(build: Path, name: str) -> subprocess.CompletedProcess:
    """Run ``coqc`` on ``build/name``; the result also carries ``cpu``, the seconds of
    processor time it used (user + system), a figure less sensitive to load than the
    wall-clock time."""
    with tempfile.TemporaryFile("w+") as out:
        proc = subprocess.Popen(["coqc", "-q", "-Q", ".", "GradedMesh", name], cwd=build,
                                stdout=out, stderr=subprocess.STDOUT, text=True)
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        done = subprocess.CompletedProcess(proc.args, proc.returncode, out.read(), "")
    done.cpu = usage.ru_utime + usage.ru_stime
    return done


def compile_library(build: Path) -> str | None:
    """Copy and compile Spec.v and Check.v into ``build`` (when changed); an error or None."""
    build.mkdir(parents=True, exist_ok=True)
    for name in LIBRARY:
        src, dst, vo = HERE / name, build / name, build / (name + "o")
        text = src.read_text(encoding="utf-8")
        if dst.exists() and vo.exists() and dst.read_text(encoding="utf-8") == text:
            continue
        dst.write_text(text, encoding="utf-8")
        done = coqc(build, name)
        if done.returncode != 0:
            return f"{name} does not compile: {(done.stdout + done.stderr).strip()[-2000:]}"
    return None


def axioms(output: str) -> list[str]:
    """The names listed by ``Print Assumptions`` (lines ``Name : type`` after
    ``Axioms:``), or ``[]`` for ``Closed under the global context``."""
    if "Closed under the global context" in output:
        return []
    _, sep, rest = output.partition("Axioms:")
    if not sep:
        raise ValueError("no Print Assumptions output")
    return re.findall(r"^([A-Za-z_][\w.']*)\b", rest, re.M)


def unexpected(names: list[str]) -> list[str]:
    """The listed names that are not axioms of the reals."""
    return [n for n in names if n not in REALS_AXIOMS]


def missing_reals(names: list[str]) -> list[str]:
    """The axioms of the reals that are not listed (a theorem about Coq's reals that does
    not rest on them all is not the statement expected: the listing is incomplete)."""
    return sorted(REALS_AXIOMS - set(names))


def failing_lemma(build: Path, name: str, output: str) -> str:
    """`` in lemma X`` for the last Lemma/Theorem at or before the line coqc reports."""
    m = re.search(r'line (\d+), characters', output)
    if not m:
        return ""
    lines = (build / f"{name}.v").read_text(encoding="utf-8").splitlines()[:int(m.group(1))]
    for line in reversed(lines):
        d = re.match(r"(?:Lemma|Theorem) (\w+)", line)
        if d:
            return f" in lemma {d.group(1)}"
    return ""


def check_one(path: Path, build: Path, show: bool = False) -> tuple[bool, str]:
    """Translate, compile and inspect one certificate; (verified, the line to print)."""
    start = time.monotonic()
    try:
        cert = json.loads(path.read_text(encoding="utf-8"))
        name = gen.theorem_name(path)
        (build / f"{name}.v").write_text(gen.translate(cert, name, path.name),
                                         encoding="utf-8")
    except (OSError, ValueError) as exc:
        return False, f"COQ ERROR {path}: cannot read: {exc}"
    except (gen.Refused, KeyError, TypeError) as exc:
        return False, f"COQ REFUSED {path}: {exc}"
    done = coqc(build, f"{name}.v")
    seconds = time.monotonic() - start
    out = done.stdout + done.stderr
    if done.returncode != 0:
        why = " ".join(out.split())[-400:]
        return False, (f"COQ FAILED {path}: coqc rejects {name}.v{failing_lemma(build, name, out)}"
                       f" ({seconds:.1f} s, cpu {done.cpu:.1f} s): {why}")
    try:
        found = axioms(out)
    except ValueError as exc:
        return False, f"COQ FAILED {path}: {exc}"
    bad = unexpected(found)
    if bad:
        return False, f"COQ FAILED {path}: theorem {name} rests on {', '.join(bad)}"
    if missing_reals(found):
        return False, (f"COQ FAILED {path}: Print Assumptions of {name} does not list "
                       f"{', '.join(missing_reals(found))}")
    listing = ("\n" + out[out.index("Axioms:"):].rstrip()) if show else ""
    return True, (f"COQ VERIFIED {path}: theorem {name}, {len(cert['configurations'])} "
                  f"configurations, angles >= {cert['threshold']['degrees']} deg, in "
                  f"{seconds:.1f} s, cpu {done.cpu:.1f} s (axioms: exactly the reals' "
                  f"{', '.join(sorted(found))})" + listing)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="run.py", description=__doc__.splitlines()[0])
    parser.add_argument("certificates", nargs="+", type=Path, metavar="CERTIFICATE.json")
    parser.add_argument("--build", type=Path, default=Path("build/coq"))
    parser.add_argument("-j", "--jobs", type=int, default=2)
    parser.add_argument("--print-assumptions", action="store_true",
                        help="also print each theorem's Print Assumptions output")
    args = parser.parse_args(argv)
    if not coq_available():
        print(f"COQ ERROR: {MISSING}")
        return 2
    start = time.monotonic()
    error = compile_library(args.build)
    if error:
        print(f"COQ ERROR: {error}")
        return 2
    status = 0
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        jobs = [pool.submit(check_one, p, args.build, args.print_assumptions) for p in args.certificates]
        for job in as_completed(jobs):            # each line as soon as it is known
            ok, line = job.result()
            print(line, flush=True)
            if not ok:
                status = max(status, 2 if line.startswith(("COQ REFUSED", "COQ ERROR")) else 1)
    print(f"COQ {'all verified' if status == 0 else 'FAILED'}: {len(jobs)} "
          f"certificate(s) in {time.monotonic() - start:.1f} s")
    return status


if __name__ == "__main__":
    sys.exit(main())
