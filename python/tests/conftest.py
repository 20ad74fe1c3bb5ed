"""Shared fixtures: the repository root and the scanray CLI (for CLI-vs-Python checks)."""

import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def scanray_cli():
    """The `scanray` binary: $SCANRAY_CLI (./test builds it), else target/{release,debug}."""
    env = os.environ.get("SCANRAY_CLI")
    candidates = [env] if env else []
    candidates += [str(ROOT / "target" / p / "scanray") for p in ("release", "debug")]
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    found = shutil.which("scanray")
    if found:
        return found
    pytest.skip("the scanray CLI is not built (./test builds it and sets SCANRAY_CLI)")
