"""The two binaries as the grader calls them: the reference (trusted) and the student's
(sandboxed). Every call is one subprocess with a timeout; nothing is imported."""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from . import sandbox

STEP_TIMEOUT_S = {"project": 60, "precompute": 180, "render": 180, "rotate-light": 30}


class GraderError(Exception):
    """The grader itself failed (not the student's fault)."""


@dataclass
class Binary:
    path: Path
    trusted: bool
    lesson: str  # "reference" or "student"
    calls: list[sandbox.StepResult] = field(default_factory=list)

    def run(self, command: str, args: list[str], cwd: Path,
            timeout_s: float | None = None) -> sandbox.StepResult:
        cwd = Path(cwd)
        cache = cwd / ".prtlab-cache"
        cache.mkdir(exist_ok=True)
        if not self.trusted:
            sandbox.give_to_sandbox(cwd)
        timeout = timeout_s or STEP_TIMEOUT_S.get(command, 120)
        if not self.trusted and os.environ.get("PRTGRADE_STEP_TIMEOUT"):
            timeout = float(os.environ["PRTGRADE_STEP_TIMEOUT"])  # tests: hang cases
        limits = sandbox.Limits(timeout_s=timeout)
        env = {"PRTLAB_CACHE": str(cache)}
        if os.environ.get("PRTGRADE_LP_THREADS"):
            env["LP_NUM_THREADS"] = os.environ["PRTGRADE_LP_THREADS"]
        r = sandbox.run_step([str(self.path), command] + [str(a) for a in args], cwd=cwd,
                             limits=limits, env=env, trusted=self.trusted)
        self.calls.append(r)
        if self.trusted and not r.ok:
            raise GraderError(f"reference `{command}` failed: {r.describe()}\n{r.tail(2000)}")
        return r
