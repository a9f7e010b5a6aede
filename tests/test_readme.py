"""Every python and sh example of README.md runs as written, in order, in one empty
directory.  A block right after ``<!-- readme-test: skip ... -->`` is not run (the
set-up commands); one after ``<!-- readme-test: slow ... -->`` runs with SLOW=1."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path


README = Path(__file__).resolve().parent.parent / "README.md"
_FENCE = re.compile(r"(?:<!-- readme-test: (\w+)[^>]*-->\n)?```(python|sh)\n(.*?)\n```", re.S)


def blocks():
    """``(line, language, code, mark)`` of each fenced python/sh block."""
    text = README.read_text(encoding="utf-8")
    return [(text.count("\n", 0, m.start()) + 1, m.group(2), m.group(3), m.group(1))
            for m in _FENCE.finditer(text)]


def _run(lang, code, cwd):
    env = dict(os.environ)
    env["PATH"] = os.path.dirname(sys.executable) + os.pathsep + env.get("PATH", "")
    env["PYTHONPATH"] = str(README.parent) + os.pathsep + env.get("PYTHONPATH", "")
    env["MPLBACKEND"] = "Agg"
    cmd = [sys.executable, "-c", code] if lang == "python" else ["bash", "-euo", "pipefail", "-c", code]
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def test_readme_has_examples_and_only_known_marks():
    b = blocks()
    assert sum(lang == "python" for _, lang, _, _ in b) >= 4
    assert sum(lang == "sh" for _, lang, _, _ in b) >= 2
    assert {mark for *_, mark in b} <= {None, "skip", "slow"}
    # the only skipped block is the set-up (make), which `make test` itself is
    assert all(code.lstrip().startswith("make ") for _, _, code, mark in b if mark == "skip")


# consecutive python blocks run in one interpreter (one start-up), each in a fresh namespace
_RUNNER = """
import sys
for line, code in BLOCKS:
    try:
        exec(compile(code, f"README.md line {line}", "exec"), {"__name__": "__main__"})
    except BaseException:
        print(f"README.md line {line} failed", file=sys.stderr)
        raise
"""


def _groups():
    slow = bool(os.environ.get("SLOW"))
    out = []
    for line, lang, code, mark in blocks():
        if mark == "skip" or (mark == "slow" and not slow):
            continue
        if lang == "python" and out and out[-1][0] == "python":
            out[-1][1].append((line, code))
        else:
            out.append((lang, [(line, code)]))
    return out


def test_readme_examples_run(tmp_path):
    ran = 0
    for lang, items in _groups():
        if lang == "python":
            r = _run("python", f"BLOCKS = {items!r}\n" + _RUNNER, tmp_path)
        else:
            (line, code), = items
            r = _run("sh", code, tmp_path)
        where = ", ".join(f"line {ln}" for ln, _ in items)
        assert r.returncode == 0, f"README.md {where} ({lang}) failed:\n{r.stdout}\n{r.stderr}"
        assert "Traceback" not in r.stderr, f"README.md {where}:\n{r.stderr}"
        ran += len(items)
    assert ran >= 5
    made = {p.name for p in tmp_path.iterdir()}
    assert {"shape.png", "ellipse.vtu", "ellipse.msh", "ellipse.node", "ellipse.ele", "ellipse.png",
            "shape.msh", "background.msh", "disk.msh", "holes.node", "holes.ele"} <= made
    assert not [n for n in made if ".part" in n]  # no temporary file left behind
