"""Shared by the report and demo tests: the prtlab binary they run.

$PRTLAB_BIN, else $PRTLAB_BUILD/bin/prtlab-ref (or prtlab when there is no reference build),
else <repo>/build/bin/. A missing binary fails the test that needs it (it never skips).
"""
import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def prtlab_exe():
    """Path of the binary; pytest.fail with how to build it when it does not exist."""
    if os.environ.get("PRTLAB_BIN"):
        exe = Path(os.environ["PRTLAB_BIN"])
    else:
        build = Path(os.environ.get("PRTLAB_BUILD", REPO / "build")) / "bin"
        ref = build / "prtlab-ref"
        exe = ref if ref.exists() else build / "prtlab"
    if not exe.exists():
        pytest.fail(f"{exe} not found: build first (make build) or set PRTLAB_BIN")
    return exe
