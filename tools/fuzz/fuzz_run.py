"""Run fuzz cases against a `prtlab` binary under a memory limit and a per-case timeout, and
hold each to the contract of fuzz_cases.py.

Memory: for a sanitizer build (ASan reserves terabytes of address space, so RLIMIT_AS cannot
be used) through ASAN_OPTIONS — hard_rss_limit_mb stops a process whose resident memory
passes the limit, malloc_limit_mb with allocator_may_return_null=1 makes a larger single
allocation fail (std::bad_alloc, exit 3: a failed case) instead of succeeding lazily. For a
Release build through RLIMIT_AS. Either way a case that needs more memory than the limit is a
failure, not a slow pass.
"""
from __future__ import annotations

import os
import resource
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fuzz_cases import Case

SANITIZER_WORDS = ("AddressSanitizer", "LeakSanitizer", "UndefinedBehaviorSanitizer", "runtime error:")


@dataclass
class Outcome:
    case: Case
    code: int | None  # None: timed out
    seconds: float
    stderr: str
    problem: str  # "" when the case holds

    def line(self) -> str:
        head = f"{self.case.name}: exit {self.code} in {self.seconds:.1f} s"
        return head + (f" — {self.problem}" if self.problem else "")


def is_sanitized(binary: Path) -> bool:
    """Whether the binary links the ASan runtime (its build dir says so, or its symbols)."""
    cache = binary.parent.parent / "CMakeCache.txt"
    if cache.is_file() and "PRTLAB_SANITIZE:BOOL=ON" in cache.read_text(errors="replace"):
        return True
    try:
        return b"__asan_init" in binary.read_bytes()
    except OSError:
        return False


def finite_outputs(paths: list[str]) -> str:
    """"" when every .npy / .exr output (files, or the arrays in a directory) exists and is
    finite; else what is wrong."""
    for p in map(Path, paths):
        files = sorted(p.glob("*.npy")) + sorted(p.glob("*.exr")) if p.is_dir() else [p]
        if not files:
            return f"exit 0 but {p} holds no arrays"
        for f in files:
            if not f.is_file():
                return f"exit 0 but {f} was not written"
            if f.suffix == ".npy":
                a = np.load(f, allow_pickle=False)
                if a.dtype.kind == "f" and not np.isfinite(a).all():
                    i = int(np.flatnonzero(~np.isfinite(a.ravel()))[0])
                    return f"exit 0 but {f} has a non-finite value at flat index {i}"
            elif f.suffix == ".exr":
                import OpenEXR
                for name, ch in OpenEXR.File(str(f)).channels().items():
                    if not np.isfinite(ch.pixels).all():
                        return f"exit 0 but {f} channel {name} has non-finite pixels"
    return ""


def judge(case: Case, code: int | None, seconds: float, stderr: str, timeout: float) -> str:
    if code is None:
        return f"timed out after {timeout:.0f} s"
    for word in SANITIZER_WORDS:
        if word in stderr:
            at = stderr.index(word)
            return "sanitizer report: " + stderr[max(0, at - 100):at + 300].replace("\n", " | ")
    if code < 0:
        return f"killed by signal {-code}"
    wanted = (case.expect_code,) if case.expect_code is not None else case.ok_codes
    if code not in wanted:
        return f"exit {code}, expected {' or '.join(map(str, wanted))}: {stderr.strip()[-400:]}"
    if case.max_seconds is not None and seconds > case.max_seconds:
        return f"took {seconds:.1f} s, the limit is {case.max_seconds:.0f} s"
    for text in case.expect_text:
        if text not in stderr:
            return f"stderr lacks {text!r}: {stderr.strip()[-400:]}"
    if code != 0:
        if not any(p in stderr for p in case.inputs):
            return f"exit {code} but the message names none of {case.inputs}: {stderr.strip()[-300:]}"
    else:
        bad = finite_outputs(case.outputs)
        if bad:
            return bad
    if case.check:
        return case.check(code)
    return ""


def run_case(binary: Path, case: Case, timeout: float, mem_mb: int, sanitized: bool) -> Outcome:
    env = dict(os.environ)
    env["PRTLAB_THREADS"] = "1"  # two cases at a time on two cores
    env.update(case.env)
    preexec = None
    if sanitized:
        env["ASAN_OPTIONS"] = (f"detect_leaks=1:abort_on_error=1:hard_rss_limit_mb={mem_mb}:"
                               f"malloc_limit_mb={mem_mb}:allocator_may_return_null=1")
        env["UBSAN_OPTIONS"] = "print_stacktrace=1:halt_on_error=1"
    else:
        limit = mem_mb << 20

        def preexec():
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    t0 = time.monotonic()
    try:
        p = subprocess.run([str(binary), *case.argv], capture_output=True, text=True, errors="replace",
                           timeout=timeout, env=env, preexec_fn=preexec, stdin=subprocess.DEVNULL)
        code, stderr = p.returncode, p.stderr
        if case.stdout_to:
            Path(case.stdout_to).write_text(p.stdout)
    except subprocess.TimeoutExpired as e:
        code = None
        stderr = (e.stderr.decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or ""))
    seconds = time.monotonic() - t0
    try:
        problem = judge(case, code, seconds, stderr, timeout)
    except Exception as e:  # an unreadable output is the case's failure, not the runner's
        problem = f"checking the outputs failed: {type(e).__name__}: {e}"
    return Outcome(case, code, seconds, stderr, problem)


def run_all(binary: Path, cases: list[Case], jobs: int = 2, timeout: float = 60.0,
            mem_mb: int = 2048) -> list[Outcome]:
    sanitized = is_sanitized(binary)
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        return list(pool.map(lambda c: run_case(binary, c, timeout, mem_mb, sanitized), cases))


def summary(outcomes: list[Outcome]) -> str:
    bad = [o for o in outcomes if o.problem]
    codes: dict = {}
    for o in outcomes:
        codes[o.code] = codes.get(o.code, 0) + 1
    slowest = max(outcomes, key=lambda o: o.seconds) if outcomes else None
    lines = [f"{len(outcomes)} cases, {len(bad)} failed; exit statuses "
             + ", ".join(f"{k}: {v}" for k, v in sorted(codes.items(), key=lambda kv: (kv[0] is None, kv[0] or 0)))
             + (f"; slowest {slowest.case.name} {slowest.seconds:.1f} s" if slowest else "")]
    lines += ["FAIL " + o.line() for o in bad]
    return "\n".join(lines)

