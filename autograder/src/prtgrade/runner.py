"""The two binaries as the grader calls them: the reference (trusted) and the student's
(sandboxed). Every call is one subprocess with a timeout; nothing is imported."""
from __future__ import annotations

import dataclasses
import os
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import sandbox

STEP_TIMEOUT_S = {"project": 60, "precompute": 180, "render": 180, "rotate-light": 30,
                  "extract-lights": 60}
# A shader that never ends: prtlab waits PRTLAB_GPU_TIMEOUT_S for a frame, then names the
# lesson's shader and exits 3 (render/gpu_wait.h) — set well inside the step's own limit, so the
# student reads that message instead of a bare timeout. A grading frame takes the reference
# under a second on lavapipe (256², ≤ 10³ vertices): 30 s is a hang.
GPU_TIMEOUT_S, GPU_TIMEOUT_SHARE = 30.0, 0.5


class GraderError(Exception):
    """The grader itself failed (not the student's fault)."""


def binary_view(binary: Path) -> list[Path]:
    """What a student binary must read besides its case directory: its build directory (the
    parent of bin/) and the source tree that build was configured from (its
    share/prtlab/shaders/<lesson> links into the tree's shader directory): for a slot's build,
    the slot's tree. A binary given with --binary brings its own build and source trees
    (instructor debugging only); one copied out of its build (no CMakeCache.txt beside bin/)
    reads the lesson GLSL embedded in it and needs neither."""
    binary = Path(binary).resolve()
    build = binary.parent.parent if binary.parent.name == "bin" else binary.parent
    view = [build]
    cache = build / "CMakeCache.txt"
    src = None
    if cache.is_file():
        for line in cache.read_text(errors="replace").splitlines():
            if line.startswith("CMAKE_HOME_DIRECTORY:"):
                src = Path(line.split("=", 1)[1].strip())
    if src is not None and src.is_dir() and src not in view:
        view.append(src)
    return view


def run_untrusted(argv: list[str], cwd: Path, limits: sandbox.Limits, env: dict[str, str],
                  ro: list[Path], check_outputs: bool = True,
                  quota: sandbox.Quota | None = None) -> sandbox.StepResult:
    """A student step: sandboxed with cwd writable (its /tmp inside cwd's budget when cwd is
    a budget tmpfs), then checked: a budget it filled is refused, and (check_outputs: a case
    directory the grader reads next) what it left that is not a regular file is removed and
    refused, both named in the feedback. Without a budget (no mount rights) cwd and the step's
    private /tmp are counted against `quota` (default: sandbox.Quota([cwd]), a case's
    budget) while it runs and once more after it: past it the step is killed and refused.
    With a budget only a private /tmp outside it is counted (bwrap's tmpfs when a view path
    lies under the host's /tmp), the budget bounding the rest."""
    budgeted = sandbox.is_budget(cwd)
    tmp = cwd / sandbox.TMP_NAME if budgeted else None
    if tmp is not None:
        tmp.mkdir(exist_ok=True)
        sandbox.give_to_sandbox(tmp)
    quota = quota or sandbox.Quota([cwd])
    if budgeted:
        quota = sandbox.Quota([], quota.files, quota.nbytes)
    view = sandbox.View(ro=list(ro), rw=[cwd], tmp=tmp)
    r = sandbox.run_step(argv, cwd=cwd, limits=limits, env=env, view=view, quota=quota)
    sandbox.flatten(cwd)  # before any walk: what it nested deeper than MAX_DEPTH comes up
    refused = [r.refused] if r.refused else []
    if not budgeted and not refused:  # what it wrote within its last WATCH_S
        over = sandbox.quota_exceeded(quota, None)
        if over:
            refused.append(over.replace("killed and refused", "refused"))
    if budgeted and sandbox.budget_exhausted(cwd):
        size = os.statvfs(cwd).f_blocks * os.statvfs(cwd).f_frsize
        refused.append(f"wrote more than {size >> 20} MiB, the limit for everything one step "
                       "writes (its directory and /tmp together): refused")
    if tmp is not None:
        shutil.rmtree(tmp, ignore_errors=True)
    planted = sandbox.scrub(cwd) if check_outputs else []
    if planted:
        shown = ", ".join(planted[:5]) + (" …" if len(planted) > 5 else "")
        refused.append(f"left symbolic links, hard links or special files ({shown}): refused "
                       "and removed; outputs must be regular files")
    if refused:
        r.refused = "; ".join(refused)
    return r


@dataclass
class Binary:
    path: Path
    trusted: bool
    lesson: str  # "reference" or "student"
    calls: list[sandbox.StepResult] = field(default_factory=list)
    # time.monotonic() by which the whole grade must end (grader.grade_submission's
    # deadline_s): an untrusted step's limit is cut to what is left of it.
    deadline: float | None = None

    def for_case(self) -> Binary:
        """The same program with its own, empty calls list: the steps of one case alone
        (cases run in threads; grader.PartTimeouts reads whether one of them timed out)."""
        return dataclasses.replace(self, calls=[])

    def run(self, command: str, args: list[str], cwd: Path,
            timeout_s: float | None = None,
            env: dict[str, str] | None = None) -> sandbox.StepResult:
        """env: variables added to the step's clean environment (e.g. PRTLAB_SHADER_DIR)."""
        cwd = Path(cwd)
        cache = cwd / ".prtlab-cache"
        cache.mkdir(exist_ok=True)
        if not self.trusted:
            sandbox.give_to_sandbox(cwd, own_identity=True)  # fallback: apart from other cases
        timeout = timeout_s or STEP_TIMEOUT_S.get(command, 120)
        if not self.trusted and os.environ.get("PRTGRADE_STEP_TIMEOUT"):
            timeout = float(os.environ["PRTGRADE_STEP_TIMEOUT"])  # tests: hang cases
        if not self.trusted and self.deadline is not None:
            timeout = max(1.0, min(timeout, self.deadline - time.monotonic()))
        limits = sandbox.Limits(timeout_s=timeout)
        env = {"PRTLAB_GPU_TIMEOUT_S": f"{max(1.0, min(GPU_TIMEOUT_S, GPU_TIMEOUT_SHARE * timeout)):g}",
               **(env or {}), "PRTLAB_CACHE": str(cache)}
        if os.environ.get("PRTGRADE_LP_THREADS"):
            env["LP_NUM_THREADS"] = os.environ["PRTGRADE_LP_THREADS"]
        argv = [str(self.path), command] + [str(a) for a in args]
        if self.trusted:
            r = sandbox.run_step(argv, cwd=cwd, limits=limits, env=env, trusted=True)
        else:
            r = run_untrusted(argv, cwd, limits, env, ro=binary_view(self.path))
        self.calls.append(r)
        if self.trusted and not r.ok:
            raise GraderError(f"reference `{command}` failed: {r.describe()}\n{r.tail(2000)}")
        return r
