"""Helpers shared by the autograder's test modules (imported by name: a module called
`conftest` would collide with the other test folders' conftest.py files in one pytest run)."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def built_binary(name: str) -> Path | None:
    for d in (os.environ.get("PRTGRADE_BUILD"), str(REPO / ".cache/prtgrade/ref/tree/build"),
              os.environ.get("PRTLAB_BUILD"), str(REPO / "build")):
        if d and (Path(d) / "bin" / name).is_file():
            return Path(d) / "bin" / name
    return None


def fake_build(monkeypatch, ninja_file: str, jobs: int | None = None) -> None:
    """A slot build without a compiler: workspace.cmake_configure writes ninja_file as the
    build's build.ninja, and workspace.ninja runs the real ninja on it (-j jobs when given)."""
    from prtgrade import sandbox, workspace

    def configure(src: Path, build: Path, log: list[str], extra=None) -> sandbox.StepResult:
        build.mkdir(parents=True, exist_ok=True)
        (build / "build.ninja").write_text(ninja_file)
        return sandbox.StepResult(["cmake"], 0, "", "", 0.0)

    def ninja(build: Path, targets, log, trusted, **kw) -> sandbox.StepResult:
        argv = ["ninja", "-C", str(build)] + ([f"-j{jobs}"] if jobs else []) + list(targets)
        r = subprocess.run(argv, capture_output=True, text=True)
        return sandbox.StepResult(["ninja"], r.returncode, r.stdout, r.stderr, 0.0)

    monkeypatch.setattr(workspace, "cmake_configure", configure)
    monkeypatch.setattr(workspace, "ninja", ninja)


def has_command(binary: Path | None, command: str) -> bool:
    if binary is None:
        return False
    r = subprocess.run([str(binary), "--help"], capture_output=True, text=True, timeout=30)
    return any(line.strip().startswith(command) for line in (r.stdout + r.stderr).splitlines())


# A one-case rubric (Part 1, a constant light at order 2) for tests that grade fake students:
# shell scripts standing in for the built binary (test_hostile.py, test_batch.py).
ONE_CASE_RUBRIC = """
[meta]
default_seed = 1
total = 10
[parts.light]
title = "Part 1"
points = 10
rtol = 1e-9
[[cases.light]]
name = "constant"
envmap = { kind = "constant", rgb = [1.0, 0.5, 0.25] }
order = 2
"""

# The first line of a fake student binary: sets $out to the value of its --out argument.
OUT_ARG = 'while [ $# -gt 0 ]; do [ "$1" = --out ] && out=$2; shift; done\n'


def forced(kind: str):
    """A stand-in for sandbox.mechanism() that a test forces: kind "bwrap" is bubblewrap as it
    runs here (`bwrap`, or `bwrap-userns` for root without CAP_SYS_ADMIN: a container), so
    that a container's grader is tested with the command line it grades with; "unshare" the
    fallback. (A literal "bwrap" there made every such test fail with "bwrap: Creating new
    namespace failed".)"""
    from prtgrade import sandbox

    mech = sandbox.mechanism() if kind == "bwrap" and sandbox.uses_bwrap() else kind
    return lambda: mech
