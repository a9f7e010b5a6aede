"""Shared test configuration.

Hypothesis profiles: ``CI=true`` selects Hypothesis's built-in ``ci`` profile
(derandomized, no deadline); locally the default profile is used without a
deadline (meshing times vary with the machine's load).
"""

from __future__ import annotations

import os

import pytest
from hypothesis import settings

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


def pytest_collection_modifyitems(config, items):
    """Skip ``@pytest.mark.slow`` tests unless ``SLOW=1`` or ``-m`` selects them."""
    if os.environ.get("SLOW") == "1" or "slow" in (config.getoption("-m") or ""):
        return
    skip = pytest.mark.skip(reason="slow test: set SLOW=1 to run")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)
