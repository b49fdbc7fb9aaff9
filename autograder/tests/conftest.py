"""Shared fixtures. Tests that need the C++ binaries are marked `binaries` and skip when the
commands they need are not built yet (PRTGRADE_BUILD or /tmp/build-grade)."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from grade_testutil import REPO, built_binary, has_command  # noqa: F401


@pytest.fixture
def repo() -> Path:
    return REPO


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


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "container: rerun as a container's root (Docker's capabilities: no "
        "CAP_SYS_ADMIN, no CAP_SYS_PTRACE; the sandbox is bwrap-userns there) by "
        "test_sandbox.py::test_as_a_containers_root when the tests run as a full root")
