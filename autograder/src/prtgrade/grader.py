"""Grade one submission: collect → build → run every case → results.json + report.html.

results.json is written whatever happens: a failure before the cases run fails every planned
test with the reason; a failure inside one case fails that case only. A student step that times
out costs its part one timeout: the part's later cases are failed as skipped (PartTimeouts).
"""
from __future__ import annotations

import contextlib
import os
import re
import shutil
import tempfile
import threading
import time
import traceback
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Callable

from . import cases as cases_mod
from . import exr_child, report, sandbox, workspace
from .expected import Expected
from .parts import MODULES
from .parts.common import TIMEOUT_HINT
from .results import RunResult, TestResult, write_failed_everything, write_results
from .runner import Binary, GraderError
from .sandbox import StepResult
from .submission import SubmissionError, collect, read_allowlist


def _planned(rubric) -> list[TestResult]:
    out = []
    for c in rubric.cases:
        part = rubric.parts[c.part]
        tags = [c.part] + (["bonus"] if part.bonus else []) + (["hidden"] if c.hidden else [])
        out.append(TestResult(name=f"{part.title}: {c.name}", max_score=c.points, number=c.number,
                              tags=tags, part=c.part,
                              visibility="after_due_date" if c.hidden else "visible"))
    return out


# How often a case that still runs is told (grade_submission's still_running): a first
# timeout is otherwise up to its step's whole limit of silence.
STILL_RUNNING_S = 20.0

# A case is not started with less than this left of the grade's deadline (deadline_s): its
# steps would be cut at once and it would fail for the clock, not for its code.
DEADLINE_MIN_CASE_S = 5.0


def deadline_message(deadline_s: float, started: bool) -> str:
    """The output of a case the grade's time limit (grade_submission's deadline_s) cut short
    (started) or left no time to run."""
    what = ("was stopped before it finished" if started else "was not run")
    return (f"not graded: this case {what}: the whole grade has {deadline_s:.0f} s "
            "(--deadline; on Gradescope the autograder's time limit, less the time to write "
            "the results) and the build and the cases before it used them. Each case on its "
            "own stays under its step's limit, but together they ran long: look for slow "
            "code (every sample against every texel, a debug build's loops, needless "
            "allocations in a loop) and grade again.")


class PartTimeouts:
    """The first case of each part whose student step timed out, for one student build.

    The cases of a part run the same student code on other inputs, so a loop that never ends
    in one of them hangs in the others too: waiting for each would cost the part's case count
    times the step's limit (STEP_TIMEOUT_S, up to 180 s) in silence. After the first timeout
    the part's cases that have not started are failed as skipped, with the timeout's hint.
    Only a failed case whose student step was killed for its time limit counts: a slow step
    that finishes in time, or a wrong answer, skips nothing. Nor does a timeout once a case
    of its part has finished in time (passed or not): the code then ends on some inputs, and
    a case that times out on a larger one (a hidden case with more samples) must not cost the
    others their points. Other parts are not affected. Thread-safe (cases run in a pool)."""

    def __init__(self) -> None:
        self._first: dict[str, tuple[str, StepResult]] = {}
        self._finished: set[str] = set()
        self._lock = threading.Lock()

    def finished(self, part: str) -> None:
        """A case of `part` ran to its end without a timeout: no later timeout skips."""
        with self._lock:
            self._finished.add(part)

    def record(self, part: str, case_name: str, steps: list[StepResult]) -> StepResult | None:
        """Note a failed case's steps (case_name: the rubric's, without the part's title): the
        step that timed out when it is its part's first timeout, else None."""
        timed = next((r for r in steps if r.timed_out), None)
        if timed is None:
            self.finished(part)
            return None
        with self._lock:
            if part in self._first or part in self._finished:
                return None
            self._first[part] = (case_name, timed)
            return timed

    def skip_message(self, part: str) -> str:
        """The output of a case of `part` skipped after its first timeout; "" if none."""
        with self._lock:
            if part not in self._first:
                return ""
            name, r = self._first[part]
        command = r.argv[1] if len(r.argv) > 1 else "prtlab"
        return (f'skipped: case "{name}" of this part timed out after {r.seconds:.0f} s '
                f"(`prtlab {command}`), so this case was not run: it runs the same code and "
                f"would most likely wait as long. Fix the timeout and grade again.\n"
                f"Hint: {TIMEOUT_HINT}")

    def first(self, part: str) -> str:
        """The name of the part's first timed-out case ("" if none)."""
        with self._lock:
            return self._first[part][0] if part in self._first else ""


def compile_errors(log: str, tree: Path) -> str:
    """The compiler's complaints about the student's files, with paths made relative."""
    text = log.replace(str(tree) + "/", "")
    lines = text.splitlines()
    keep = [ln for ln in lines if re.search(r"(error|Error|undefined reference|fatal)", ln)]
    body = "\n".join(keep[:40]) if keep else "\n".join(lines[-40:])
    return body[:6000]


def grade_submission(submission: Path, out_dir: Path, *, hidden: bool = False,
                     seed: int | None = None, jobs: int = 1, root: Path | None = None,
                     rubric_path: Path | None = None, parts: list[str] | None = None,
                     keep: bool = False, expected_mode: str | None = None,
                     expected_dir: Path | None = None,
                     student_binary: Path | None = None, incremental: bool = False,
                     slot_index: int = 0,
                     on_stage: Callable[[str], None] | None = None,
                     on_case: Callable[[TestResult], None] | None = None,
                     deadline_s: float | None = None) -> RunResult:
    """student_binary: grade an already built prtlab instead of building the submission
    (instructor debugging and the grader's own tests); expected_dir: where shipped expected
    data lives (default <root>/autograder/expected); incremental: reuse the previous build
    and tree (trusted submissions only: the mutant tests); slot_index: which build slot
    (batch.py gives each parallel worker its own; a slot in use by another grader is waited
    for, never shared); on_stage(text): told what starts (the build, the cases);
    on_case(test): called once per case as it finishes, one call at a time (from the
    worker threads); deadline_s: seconds the whole grade may take from this call (the build
    included): a student step's limit is cut to what is left, a case with less than
    DEADLINE_MIN_CASE_S left is not run, and both fail with deadline_message, so results.json
    is written before an outer limit (Gradescope's) kills the grader and loses every case."""
    deadline = None if deadline_s is None else time.monotonic() + deadline_s
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    run = RunResult()
    planned: list[TestResult] = []
    scratch = None
    slot = None
    holding = contextlib.ExitStack()
    try:
        root = Path(root or workspace.repo_root()).resolve()
        rubric = cases_mod.build_rubric(hidden=hidden, seed=seed, path=rubric_path, parts=parts)
        planned = _planned(rubric)
        run.meta.update({"submission": str(submission), "hidden": hidden,
                         "seed": seed if seed is not None else rubric.default_seed,
                         "sandbox": sandbox.mechanism(), "sandbox_user": sandbox.sandbox_user(),
                         "network_isolated": sandbox.network_isolated(),
                         "write_budget": sandbox.CASE_BUDGET if sandbox.can_budget() else None})
        exr_child.child_works()  # decided before any student step runs (see its docstring)
        state = workspace.state_dir(root)
        release_dead_runs(state)
        # Canonical (no link on its path): compare.read_output refuses a link on the way to a
        # student's output that root does not own, and an instructor's state directory may
        # lie behind a link of their own.
        scratch = Path(os.path.realpath(tempfile.mkdtemp(prefix=f"run-{os.getpid()}-",
                                                         dir=state)))
        os.chmod(scratch, 0o755)
        try:
            collected = collect(Path(submission), read_allowlist(root), scratch)
        except SubmissionError as e:
            run = _fail_all(planned, "the submission could not be read: " +
                            sandbox.printable(str(e)), run.meta)
            return run
        notes = [sandbox.describe_mechanism()] + list(collected.notes)
        if collected.missing:
            notes.append("not in the submission (the stub is graded instead): " +
                         ", ".join(collected.missing))
        log: list[str] = []
        say = on_stage or (lambda text: None)
        if student_binary is None:
            say("building your code in the grading copy (its first build compiles the "
                "framework: minutes; later builds recompile only your files)")
            slot = workspace.Slot(root, slot_index)
            holding.enter_context(slot.locked())
            t0 = time.monotonic()
            slot.prepare(log)
            if slot.framework_changes:  # a student release graded locally: in the report too
                notes.append("Warning: this grade built your changes to files outside your "
                             "assignment (" + ", ".join(slot.framework_changes[:8]) +
                             (" …" if len(slot.framework_changes) > 8 else "") + "); the "
                             "course's grader uses the original framework.")
            slot.overlay(collected.files, incremental=incremental)
            build = slot.build_student(log, incremental=incremental)
            run.meta["build_seconds"] = round(time.monotonic() - t0, 1)
            binary = slot.student_binary
        else:
            build, binary = None, Path(student_binary)
        if slot is not None and build is not None and not build.ok:  # slot: the build's tree
            reason = ("your code does not compile" if not build.timed_out
                      else f"the build {build.describe()}")
            run = _fail_all(planned, reason + ":\n" + compile_errors("\n".join(log), slot.tree),
                            run.meta)
            run.output = "\n".join(notes + [run.output])
            return run
        student = Binary(binary, trusted=False, lesson="student", deadline=deadline)
        expected = Expected(root, expected_mode, expected_dir)
        run.meta["expected"] = expected.mode

        timeouts = PartTimeouts()
        told_stage = threading.Lock()

        @contextlib.contextmanager
        def still_running(name: str):
            """Says every STILL_RUNNING_S that case `name` still runs: a step may take up to
            its limit (60–180 s), and a loop that never ends was minutes of silence."""
            done, start = threading.Event(), time.monotonic()

            def tell() -> None:
                while not done.wait(STILL_RUNNING_S):
                    with told_stage:
                        say(f"{name}: still running after {time.monotonic() - start:.0f} s "
                            "(a step is stopped at its time limit, 30–180 s)")

            threading.Thread(target=tell, daemon=True).start()
            try:
                yield
            finally:
                done.set()

        def one(i: int) -> None:
            c, t = rubric.cases[i], planned[i]
            if deadline is not None and deadline_s is not None and \
                    time.monotonic() > deadline - DEADLINE_MIN_CASE_S:
                t.score, t.ok, t.output = 0.0, False, deadline_message(deadline_s, False)
                t.details = {"deadline_s": deadline_s}
                return
            skipped = timeouts.skip_message(c.part)
            if skipped:
                t.score, t.ok, t.output = 0.0, False, skipped
                t.details = {"skipped_after": timeouts.first(c.part)}
                return
            work = scratch / f"{c.number}-{c.slug}"
            work.mkdir(parents=True)
            with sandbox.budget(work, sandbox.CASE_BUDGET) as mounted, still_running(t.name):
                grade_case(c, t, work)
                if keep and mounted:  # the tmpfs goes: keep a copy on disk
                    shutil.copytree(work, work.with_name(work.name + ".kept"), symlinks=True)
            if keep and mounted:
                work.rmdir()
                work.with_name(work.name + ".kept").rename(work)
            sandbox.take_back(work)  # no later step enters it (the fallback sees every folder)

        def grade_case(c, t, work: Path) -> None:
            case_student = student.for_case()  # this case's steps alone (cases run in threads)
            try:
                exp_dir = expected.get(c)
                MODULES[c.part].prepare(c, work)
                ok, msg, det = MODULES[c.part].grade(c, rubric.parts[c.part], case_student,
                                                     exp_dir, work)
                t.score, t.ok = (c.points if ok else 0.0), bool(ok)
                t.output, t.details = msg, det
                if not ok and deadline is not None and deadline_s is not None and \
                        time.monotonic() >= deadline - 1.0:  # cut by the grade's clock
                    t.output = deadline_message(deadline_s, True) + "\n\n" + msg
                    t.details = {**(det or {}), "deadline_s": deadline_s}
                    return
                timed = timeouts.record(c.part, c.name, case_student.calls) if not ok else None
                if ok:
                    timeouts.finished(c.part)
                if timed is not None:  # told now: the student waited that long in silence
                    left = sum(1 for o in rubric.cases if o.part == c.part) - 1
                    with told_stage:
                        say(f"{t.name} timed out after {timed.seconds:.0f} s: the part's "
                            f"{left} other case{'s' if left != 1 else ''} (those not started "
                            "yet) are skipped: failed without running; look for a loop that "
                            "never ends")
            except GraderError as e:
                t.score, t.ok, t.output = 0.0, False, f"grader error (not your fault; tell the staff): {e}"
            except Exception as e:  # noqa: BLE001 — one case never takes the others down
                t.score, t.ok = 0.0, False
                t.output = f"grader error (not your fault; tell the staff): {type(e).__name__}: {e}"
                t.details = {"traceback": traceback.format_exc()}

        told = threading.Lock()

        def one_and_tell(i: int) -> None:
            one(i)
            if on_case is not None:
                with told:
                    on_case(planned[i])

        built = f"built in {run.meta['build_seconds']:.0f} s; " if "build_seconds" in run.meta else ""
        say(f"{built}grading {len(planned)} case{'s' if len(planned) != 1 else ''}")
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            list(pool.map(one_and_tell, range(len(planned))))
        run.tests = planned
        run.output = "\n".join(notes + [f"Score: {run.score_line()}"])
        return run
    except Exception as e:  # noqa: BLE001 — whatever happens, results.json is written
        detail = e.log[-4000:] if isinstance(e, workspace.BuildError) else traceback.format_exc(limit=4)
        run = _fail_all(planned, f"internal grader error: {type(e).__name__}: {e}", run.meta)
        run.meta["traceback"] = detail
        return run
    finally:
        try:
            write_results(run, out_dir)
            report.write_report(run, out_dir)
        except Exception as e:  # noqa: BLE001
            write_failed_everything(out_dir, f"could not write the results: {e}")
        if slot is not None and not incremental:
            slot.restore()
            slot.release_build()
        holding.close()  # the slot is free once its tree holds the stubs again
        if scratch is not None and not keep:
            shutil.rmtree(scratch, ignore_errors=True)


def release_dead_runs(state: Path) -> None:
    """Remove the run-<pid>-* scratch directories (and unmount their budgets) of graders that
    died before cleaning up; a live grader's runs are left alone."""
    for d in state.glob("run-*-*"):
        try:
            pid = int(d.name.split("-")[1])
        except (IndexError, ValueError):
            continue
        if pid == os.getpid() or Path(f"/proc/{pid}").exists():
            continue
        sandbox.release_stale_budgets(d)
        shutil.rmtree(d, ignore_errors=True)


def _fail_all(planned: list[TestResult], reason: str, meta: dict | None = None) -> RunResult:
    """Every planned test failed with reason; the run meta so far (which sandbox) is kept."""
    from .results import failed_everything

    run = failed_everything(reason, planned or None)
    run.meta = {**(meta or {}), **run.meta}
    return run
