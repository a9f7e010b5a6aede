"""Benchmark ``make prove``: each phase's median over repeated runs, for one or more trees.

Each run is ``make prove``'s work into a temporary copy of the tree's ``certificates/``
(the committed certificates are not touched): ``python -m prover prove --quiet --check``
with the ``--warp`` of the tree's ``make prove`` where the tree's prover has ``--check``,
else ``prove`` and then the exact checker over what it wrote, one process per balance
mode, as older trees' ``make prove`` did.  Wall times
depend on the machine's load; the CPU total (every process) much less so.  Printed per tree: the median of
every phase the prover reports, of the check, of the whole run, and the ratio to the
first tree.  Give several trees (for example an unpacked ``git archive`` of an older
commit, run with this same interpreter) to compare them side by side; runs alternate
between the trees so that a change in the machine's load affects them alike.

Usage: python scripts/bench_prove.py [--repeats N] [--warp W] [--no-check] [TREE ...]   (default: this checkout)
"""
from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
PHASES = re.compile(r"^phase times: (.*)$", re.M)
ITEM = re.compile(r"\s*(.+?) (\d+(?:\.\d+)?) s(?:,|$)")


def check_wall(tree: Path, outdir: Path, variant: bool) -> float:
    """The checker over ``outdir``, one process per balance mode, as ``make prove``
    (with ``variant``, the paper-long-edge certificates too)."""
    t0 = time.perf_counter()
    procs = [subprocess.Popen([sys.executable, str(tree / "certificates" / "check.py"),
                               *sorted(str(p) for p in outdir.glob(f"{mode}-*.json")),
                               *(sorted(str(p) for p in
                                        outdir.glob(f"paper-long-edge/{mode}-*.json"))
                                 if variant else [])],
                              stdout=subprocess.PIPE, text=True)
             for mode in ("corner", "edge")]
    outs = [p.communicate()[0] for p in procs]
    if any(p.returncode for p in procs):
        raise SystemExit(f"check failed in {tree}:\n" + "".join(outs))
    return time.perf_counter() - t0


def cpu() -> float:
    """User + system seconds of every finished child process (and theirs)."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def make_prove_warp(tree: Path) -> str:
    """The ``--warp`` of the tree's ``make prove`` (``all`` where it gives none)."""
    recipe = (tree / "Makefile").read_text().split("\nprove:", 1)[-1].split("\n\n", 1)[0]
    m = re.search(r"--warp (\S+)", recipe)
    return m.group(1) if m else "all"


def one_run(tree: Path, check: bool = True, warp: str | None = None) -> dict:
    """Phase times (seconds) of one prove and check in ``tree``, as its ``make prove``
    does them: ``prove --check`` (the checker overlapping the run) where the tree's
    prover has that option, else ``prove`` and then the checker; without ``check``,
    the prover and the report only.  ``warp``: the rules proved (default: those of the
    tree's ``make prove``).  The output folder starts as a copy of the tree's
    ``certificates/`` (its figures, the variant's summary, ``readings.json``), as
    ``make prove`` finds it."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    overlap = check and "--check" in (tree / "prover" / "cli.py").read_text()
    warp = warp or make_prove_warp(tree)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "certificates"
        shutil.copytree(tree / "certificates", out)
        c0, t0 = cpu(), time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "prover", "prove", "--quiet",
                               "--outdir", str(out), *(["--check"] if overlap else []),
                               *(["--warp", warp] if warp != "all" else [])],
                              cwd=tree, env=env, capture_output=True, text=True)
        prove = time.perf_counter() - t0
        if proc.returncode:
            raise SystemExit(f"prove failed in {tree}:\n{proc.stdout}\n{proc.stderr}")
        m = PHASES.search(proc.stdout)
        phases = {}
        for name, value in ITEM.findall(m.group(1) if m else ""):
            phases[name] = float(value)
        phases["prove, process wall"] = prove
        phases["check after prove (2 processes)"] = (check_wall(tree, out, warp == "all")
                                                     if check and not overlap else 0.0)
        phases["total wall (make prove)"] = prove + phases["check after prove (2 processes)"]
        phases["total CPU, all processes"] = cpu() - c0
        return phases


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("trees", nargs="*", type=Path, default=[HERE])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--warp", choices=("all", "standard", "paper-long-edge"),
                   help="the rules to prove in every tree (default: each tree's make prove's)")
    p.add_argument("--no-check", action="store_true",
                   help="time the prover and the report only (no checker)")
    args = p.parse_args(argv)
    trees = [t.resolve() for t in args.trees]
    runs = {t: [] for t in trees}
    for r in range(args.repeats):
        for t in trees:
            runs[t].append(one_run(t, check=not args.no_check, warp=args.warp))
            print(f"run {r + 1}/{args.repeats} {t.name}: "
                  f"{runs[t][-1]['total wall (make prove)']:.1f} s", file=sys.stderr)
    names = []
    for t in trees:
        for run in runs[t]:
            names += [n for n in run if n not in names]
    med = {t: {n: statistics.median([r[n] for r in runs[t] if n in r] or [float("nan")])
               for n in names} for t in trees}
    width = max(len(n) for n in names)
    cols = [t.name or str(t) for t in trees]
    print(f"median of {args.repeats} runs, seconds (os.cpu_count() = {os.cpu_count()}, "
          f"load average {os.getloadavg()[0]:.2f})")
    head = f"{'phase':<{width}}  " + "  ".join(f"{c:>12}" for c in cols)
    if len(trees) > 1:
        head += "  " + "  ".join(f"{'ratio ' + c:>14}" for c in cols[1:])
    print(head)
    for n in names:
        row = f"{n:<{width}}  " + "  ".join(f"{med[t][n]:12.2f}" for t in trees)
        base = med[trees[0]][n]
        if len(trees) > 1:
            row += "  " + "  ".join(f"{(med[t][n] / base if base else float('nan')):14.2f}"
                                    for t in trees[1:])
        print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
