"""Helpers shared by the autograder's test modules (imported by name: a module called
`conftest` would collide with the other test folders' conftest.py files in one pytest run)."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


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
