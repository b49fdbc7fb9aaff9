"""Shared fixtures. Tests that need the C++ binaries are marked `binaries` and skip when the
commands they need are not built yet (PRTGRADE_BUILD or /tmp/build-grade)."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def repo() -> Path:
    return REPO


def built_binary(name: str) -> Path | None:
    for d in (os.environ.get("PRTGRADE_BUILD"), str(REPO / ".cache/prtgrade/ref/build"),
              os.environ.get("PRTLAB_BUILD"), str(REPO / "build")):
        if d and (Path(d) / "bin" / name).is_file():
            return Path(d) / "bin" / name
    return None


def has_command(binary: Path | None, command: str) -> bool:
    if binary is None:
        return False
    r = subprocess.run([str(binary), "--help"], capture_output=True, text=True, timeout=30)
    return any(line.strip().startswith(command) for line in (r.stdout + r.stderr).splitlines())


@pytest.fixture
def sandbox_dir():
    """A directory the sandbox user can enter and write (pytest's tmp_path sits under a
    0700 /tmp/pytest-of-root when the tests run as root)."""
    import shutil
    import tempfile

    from prtgrade import sandbox

    d = Path(tempfile.mkdtemp(prefix="prtgrade-test-"))
    os.chmod(d, 0o755)
    sandbox.give_to_sandbox(d)
    yield d
    shutil.rmtree(d, ignore_errors=True)
