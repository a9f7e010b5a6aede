"""Shared test configuration.

Hypothesis profiles: ``CI=true`` selects Hypothesis's built-in ``ci`` profile
(derandomized, no deadline); locally the default profile is used without a
deadline (meshing times vary with the machine's load).

Garbage collection: the tests parse the committed certificates (3.7-7 MB of JSON each,
millions of small lists and strings) and hold some of them; with CPython's default
thresholds (700, 10, 10) each parse triggers collections that walk every object already
held, so a 7 MB certificate parsed next to a few held ones took 1.2-1.5 s of processor
time against 0.1 s with the collector paused.  The first threshold is raised (a young
collection every 100,000 allocations, not 700), and what collection built (the
parametrizations' certificates) is frozen out of later collections.  Reference counting
still frees every object as before; only cycles wait a little longer.
"""

from __future__ import annotations

import gc
import os

import pytest
from hypothesis import settings

gc.set_threshold(100_000, 50, 100)


def pytest_collection_finish(session):
    """Move the objects built while collecting into the permanent generation."""
    gc.collect()
    gc.freeze()


@pytest.fixture(autouse=True, scope="session")
def _bound_cache(tmp_path_factory):
    """``prover.bound_for`` caches bounds certified for other alphas: keep the tests' in a
    temporary directory, not in the user's cache (unless one is set explicitly)."""
    with pytest.MonkeyPatch.context() as mp:
        if "GRADEDMESH_CACHE_DIR" not in os.environ:
            mp.setenv("GRADEDMESH_CACHE_DIR", str(tmp_path_factory.mktemp("bound-cache")))
        yield


if not os.environ.get("CI"):
    settings.register_profile("mesher-dev", deadline=None)
    settings.load_profile("mesher-dev")


class AngleRecord:
    """Smallest angle seen by the property tests at the paper's alpha (reported at the end)."""

    def __init__(self):
        self.smallest = None
        self.where = None
        self.meshes = 0

    def add(self, angle: float, where: str) -> None:
        self.meshes += 1
        if self.smallest is None or angle < self.smallest:
            self.smallest, self.where = angle, where


_RECORD = AngleRecord()


class BoundRecord:
    """Smallest angle seen per setting (alpha, balance, all-zero policy) by the tests that
    check meshes against the certified bound, with that bound (reported at the end)."""

    def __init__(self):
        self.rows = {}

    def add(self, setting: str, angle: float, bound, where: str) -> None:
        n, best, _, _ = self.rows.get(setting, (0, None, None, None))
        if best is None or angle < best:
            self.rows[setting] = (n + 1, angle, bound, where)
        else:
            self.rows[setting] = (n + 1,) + self.rows[setting][1:]

    def lines(self) -> list:
        out = []
        for setting, (n, angle, bound, where) in sorted(self.rows.items()):
            b = "no positive bound" if bound is None else f"bound {bound:.6f} deg"
            out.append(f"{setting}: smallest angle {angle:.6f} deg over {n} meshes ({b}; {where})")
        return out


_BOUNDS = BoundRecord()


@pytest.fixture(scope="session")
def angle_record() -> AngleRecord:
    return _RECORD


@pytest.fixture(scope="session")
def bound_record() -> BoundRecord:
    return _BOUNDS


def pytest_terminal_summary(terminalreporter):
    if _RECORD.smallest is not None:
        terminalreporter.write_line(
            f"mesher: smallest angle at alpha=0.309017 over {_RECORD.meshes} meshes: "
            f"{_RECORD.smallest:.4f} deg ({_RECORD.where})"
        )
    for line in _BOUNDS.lines():
        terminalreporter.write_line(f"mesher vs certified bound, {line}")


#: The longest test files first (``make test``'s ``--durations`` and each file's processor
#: time, measured): pytest-xdist's ``--dist loadfile`` hands whole files to the workers in
#: collection order, the next file to the first worker nearly done, so the longest should
#: not be left for the end.  A file not listed runs after these, in name order.
LONGEST_FIRST = (
    "test_coq.py", "test_cross_coverage.py", "test_checker.py",
    "test_tet_surface_certificate.py", "test_tet_surface_fills.py", "test_prover_proof.py",
    "test_check_tet.py", "test_tet_surface_edgerules.py", "test_tet_surface_transition.py",
    "test_cross_bound.py", "test_check_tet_graded.py", "test_readme.py", "test_tet_prover.py",
    "test_fuzz.py", "test_tet_surface_prover.py", "test_check_tet_surface.py",
)


def pytest_configure(config):
    """Keep the collection order for ``--dist loadfile`` (pytest-xdist otherwise reorders
    the files by their number of tests, which says little about their time)."""
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False


def pytest_collection_modifyitems(config, items):
    """The files of :data:`LONGEST_FIRST` first (the order within a file kept); skip
    ``@pytest.mark.slow`` tests unless ``SLOW=1`` or ``-m`` selects them."""
    rank = {name: n for n, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))
    if os.environ.get("SLOW") == "1" or "slow" in (config.getoption("-m") or ""):
        return
    skip = pytest.mark.skip(reason="slow test: set SLOW=1 to run")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)
