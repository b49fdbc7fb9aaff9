"""Trusted trees and builds: compile the framework once, rebuild only the lesson per submission.

Layout under the state directory ($PRTGRADE_STATE, default <repo>/.cache/prtgrade):
  ref/            0700  trusted build of prtlab-ref (student can't exec it): ref/tree, a copy of
                  the trusted tree with reference/, built in ref/tree/build
  expected/       0700  reference outputs, keyed by case and reference binary (expected.py)
  slot-<i>/tree   the trusted tree minus reference/, autograder/, .git and build outputs,
                  with the submission's allowlisted files written over the stubs
  slot-<i>/build.template  the pristine build of `prtlab` from the stubs (root-owned)
  slot-<i>/tree/build  where the template is built and, per submission, a fresh copy of it
                  (same path: CMake caches it), where ninja rebuilds only what the student
                  touched, as a uid of its own (owner of the build while it runs, the grader's
                  after); a tmpfs of the template's size + BUILD_BUDGET
                  where the grader may mount (sandbox.mount_budget), so the compile's writes
                  have a total limit
The student's compile runs sandboxed (runner.run_untrusted): under bubblewrap it sees its
slot's tree (read-only) and build (writable) and the system, nothing else.

Compiler cache (trusted builds only). The build sits in tree/build as the repository's own
sits in build/, so every compile line names the same relative paths (ccache's base_dir
rewrites the absolute ones): the template's compile is served from the objects `make build`
put in the repository's cache (<repo>/.cache/ccache, CMakeLists.txt's PRTLAB_CCACHE_DIR),
seconds instead of a second full framework build. The student's compile never reads or writes
a cache: CCACHE_DISABLE=1 (ninja), and under bubblewrap the cache is not in its view.
$PRTGRADE_CCACHE=0 builds without one.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

from . import sandbox
from .runner import run_untrusted
from .locks import file_lock
from .manifest import framework_changes
from .submission import read_allowlist

EXCLUDE_TOP = {"reference", "autograder", ".git", ".venv", "build", "out", "report", ".cache",
               "shared"}
EXCLUDE_ANY = {"__pycache__", ".pytest_cache"}
BUILD_TIMEOUT_S = 1800  # the first build of the whole framework on 2 cores
STUDENT_BUILD_TIMEOUT_S = 300
BUILD_BUDGET = 512 << 20  # bytes the student's compile may write on top of the template copy
# Address space of each process of the student's compile: a lesson file's compile and the link
# of prtlab peak at ~110 MB resident and pass under 1 GiB; `#include "/dev/zero"` (or
# /proc/self/pagemap) makes cc1plus read until its address space is spent (4.2 GB resident in
# 9.5 s at 8 GiB: at the trusted builds' 64 GiB one line took the machine's memory).
STUDENT_BUILD_ADDRESS_SPACE = 2 << 30
# Bumped when the slot's layout changes: a template of another layout is rebuilt, not reused.
LAYOUT = "tree/build"


def repo_root() -> Path:
    env = os.environ.get("PRTGRADE_ROOT")
    if env:
        return Path(env).resolve()
    here = Path(__file__).resolve()
    for p in here.parents:
        if (p / "framework").is_dir() and (p / "CMakeLists.txt").is_file():
            return p
    raise RuntimeError("cannot find the prtlab repository root; set PRTGRADE_ROOT")


def state_dir(root: Path) -> Path:
    d = Path(os.environ.get("PRTGRADE_STATE", root / ".cache" / "prtgrade"))
    d.mkdir(parents=True, exist_ok=True)
    os.chmod(d, 0o755)
    return d


def trusted_files(root: Path, with_reference: bool = False) -> list[str]:
    """Repo-relative files of the trusted tree that a student build needs (with_reference:
    and reference/, for the reference build's copy)."""
    exclude = EXCLUDE_TOP - {"reference"} if with_reference else EXCLUDE_TOP
    rels: list[str] = []
    if (root / ".git").exists():
        try:
            out = subprocess.run(["git", "-C", str(root), "ls-files", "-co", "--exclude-standard", "-z"],
                                 check=True, capture_output=True, timeout=60).stdout
            rels = [r for r in out.decode().split("\0") if r]
        except (OSError, subprocess.SubprocessError):
            rels = []
    if not rels:
        for dirpath, dirs, files in os.walk(root):
            rel_dir = os.path.relpath(dirpath, root)
            if rel_dir == ".":
                dirs[:] = [d for d in dirs if d not in exclude and not d.startswith("build")]
            dirs[:] = [d for d in dirs if d not in EXCLUDE_ANY]
            for f in files:
                rels.append(os.path.normpath(os.path.join(rel_dir, f)))
    keep = []
    for r in rels:
        top = r.split("/", 1)[0]
        if top in exclude or top.startswith("build") or any(p in EXCLUDE_ANY for p in r.split("/")):
            continue
        if (root / r).is_file():
            keep.append(r)
    return sorted(keep)


def fingerprint(root: Path, rels: list[str]) -> str:
    h = hashlib.sha256()
    for r in rels:
        st = (root / r).stat()
        h.update(f"{r}\0{st.st_size}\0{st.st_mtime_ns}\n".encode())
    return h.hexdigest()[:16]


def _same(a: Path, b: Path) -> bool:
    """Same size and mtime, or same bytes (a trusted tree unpacked from a zip has new mtimes
    but the same content: keeping the old file keeps ninja's view of it unchanged)."""
    try:
        sa, sb = a.stat(), b.stat()
    except FileNotFoundError:
        return False
    if sa.st_size != sb.st_size:
        return False
    return sa.st_mtime_ns == sb.st_mtime_ns or a.read_bytes() == b.read_bytes()


def sync_tree(root: Path, tree: Path, rels: list[str]) -> None:
    """Make tree an exact copy of root's rels (mtimes preserved, so ninja sees no change);
    tree/build (the slot's build, never a trusted file: EXCLUDE_TOP) is left alone."""
    tree.mkdir(parents=True, exist_ok=True)
    wanted = set(rels)
    for r in rels:
        src, dst = root / r, tree / r
        if not _same(src, dst):
            dst.parent.mkdir(parents=True, exist_ok=True)
            if dst.exists() or dst.is_symlink():
                dst.unlink()
            shutil.copy2(src, dst)
    for dirpath, dirs, files in os.walk(tree):
        if dirpath == str(tree):
            dirs[:] = [d for d in dirs if d != "build"]
        for f in files:
            rel = os.path.relpath(os.path.join(dirpath, f), tree)
            if rel not in wanted:
                os.unlink(os.path.join(dirpath, f))


def _cmake_cache(build: Path) -> dict[str, str]:
    """NAME -> value of build/CMakeCache.txt ({} without one)."""
    out: dict[str, str] = {}
    try:
        text = (build / "CMakeCache.txt").read_text(encoding="utf-8", errors="replace")
    except OSError:
        return out
    for line in text.splitlines():
        if line and line[0] not in "#/" and ":" in line and "=" in line:
            key, value = line.split("=", 1)
            out[key.split(":", 1)[0]] = value
    return out


def _compiles_through_cache(build: Path) -> bool:
    """build was configured with the compiler cache, and the cache holds something."""
    c = _cmake_cache(build)
    prog, cache = c.get("PRTLAB_CCACHE_PROGRAM", ""), c.get("PRTLAB_CCACHE_DIR", "")
    on = c.get("PRTLAB_CCACHE", "OFF").upper() in ("ON", "1", "TRUE", "YES")
    try:
        return on and bool(prog) and not prog.endswith("NOTFOUND") and any(Path(cache).iterdir())
    except OSError:
        return False


def trusted_cache_args(root: Path, build: Path) -> list[str]:
    """CMake arguments that give a trusted build of a copy of root (the slot template) the
    repository's compiler cache: root/build's compilers (a compile line that names another
    compiler misses) and cache directory, and a base_dir that holds both trees. No cache
    (PRTLAB_CCACHE=OFF) with $PRTGRADE_CCACHE=0, without ccache, when root/build has none, or
    when the cache is another user's."""
    repo = _cmake_cache(root / "build")
    args = [f"-D{k}={repo[k]}" for k in ("CMAKE_C_COMPILER", "CMAKE_CXX_COMPILER") if repo.get(k)]
    if (os.environ.get("PRTGRADE_CCACHE", "1") == "0" or not shutil.which("ccache") or
            repo.get("PRTLAB_CCACHE", "ON").upper() in ("OFF", "0", "FALSE", "NO")):
        return args + ["-DPRTLAB_CCACHE=OFF"]
    cache = repo.get("PRTLAB_CCACHE_DIR") or str(root / ".cache" / "ccache")
    try:  # another user's cache (`sudo prtgrade grade` in an instructor's checkout): left alone,
        if os.stat(cache).st_uid != os.geteuid():  # the directories root made there would
            return args + ["-DPRTLAB_CCACHE=OFF"]  # stop that user's own builds
    except FileNotFoundError:
        pass
    # base_dir: relative paths for both trees. Never "/": the system headers' -isystem paths
    # would turn relative too, and differ with the build's depth (a miss on every file).
    common = os.path.commonpath([str(root.resolve()), str(build.resolve())])
    base = common if common != "/" else str(root.resolve())
    return args + [f"-DPRTLAB_CCACHE_DIR={cache}", f"-DPRTLAB_CCACHE_BASEDIR={base}"]


def cmake_configure(src: Path, build: Path, log: list[str],
                    extra: list[str] | None = None) -> sandbox.StepResult:
    """cmake -S src -B build (Release, Ninja) + extra (-D arguments), trusted."""
    args = ["cmake", "-S", str(src), "-B", str(build), "-G", "Ninja",
            "-DCMAKE_BUILD_TYPE=Release"] + list(extra or [])
    r = sandbox.run_step(args, cwd=src, trusted=True,
                         limits=sandbox.Limits(timeout_s=600, address_space=sandbox.GiB * 64))
    log.append(f"$ {' '.join(args)}\n{r.tail(3000)}")
    return r


def ninja(build: Path, targets: list[str], log: list[str], trusted: bool,
          timeout_s: float = BUILD_TIMEOUT_S, jobs: int | None = None,
          tree: Path | None = None, quota: sandbox.Quota | None = None) -> sandbox.StepResult:
    """ninja -C build TARGETS. Untrusted (the student's compile): sandboxed, seeing only
    `tree` (read-only) and `build` (writable, its budget when it is a budget tmpfs, else
    counted against `quota`); ccache is off there (its machine-wide cache is neither visible
    nor the student's to fill)."""
    args = ["ninja", "-C", str(build), f"-j{jobs or max(1, os.cpu_count() or 1)}"] + targets
    limits = sandbox.Limits(timeout_s=timeout_s, file_size=sandbox.GiB * 2, nproc=4096,
                            address_space=sandbox.GiB * 64 if trusted else
                            STUDENT_BUILD_ADDRESS_SPACE)
    if trusted:
        r = sandbox.run_step(args, cwd=build, trusted=True, limits=limits)
    else:
        r = run_untrusted(args, build, limits, {"CCACHE_DISABLE": "1"},
                          ro=[tree] if tree else [], check_outputs=False, quota=quota)
    log.append(f"$ {' '.join(args)}\n{r.tail(6000)}")
    return r


HEARTBEAT_S = 15.0
# Seconds one build step of the framework takes on one core when nothing tells us better: the
# mean over the framework's ~135 steps on a loaded 2-core machine (issue 13: 17 min 46 s for a
# first `make demo`, about 8 s a step on each core).
STEP_S_FALLBACK = 8.0


def _say(line: str) -> None:
    print(f"prtgrade: {line}", file=sys.stderr, flush=True)


def step_seconds(build: Path) -> float | None:
    """The mean duration of a compile or link step in build/.ninja_log (the repository's own
    `make build`, which `make grade` runs first: this machine's speed, ccache included), or
    None without one. Entries: start, end (ms), mtime, output, hash; the last one per output."""
    try:
        lines = (build / ".ninja_log").read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return None
    last: dict[str, int] = {}
    for ln in lines:
        f = ln.split("\t")
        if len(f) >= 4 and f[0].isdigit() and f[1].isdigit():
            last[f[3]] = int(f[1]) - int(f[0])
    return sum(last.values()) / len(last) / 1000 if len(last) >= 10 else None


def estimate(steps: int, root: Path) -> str:
    """'about N min' for a build of `steps` steps on all cores (step_seconds, else the fallback)."""
    per_step = step_seconds(root / "build") or STEP_S_FALLBACK
    s = steps * per_step / max(1, os.cpu_count() or 1)
    return "under a minute" if s < 45 else f"about {max(1, round(s / 60))} min"


class BuildError(Exception):
    def __init__(self, message: str, log: str):
        super().__init__(message)
        self.log = log


def reference_build_dir(root: Path) -> Path:
    """Where reference_binary builds: ref/tree/build (ref/ is 0700)."""
    return state_dir(root) / "ref" / "tree" / "build"


def reference_binary(root: Path) -> Path:
    """prtlab-ref built from the trusted repo (or $PRTGRADE_REF_BIN), in a 0700 directory.
    $PRTGRADE_REF_BIN must come from the same tree as the slot's template: a framework that
    differs (e.g. another shadow-ray offset) makes even the reference fail."""
    env = os.environ.get("PRTGRADE_REF_BIN")
    if env:
        return Path(env)
    ref = state_dir(root) / "ref"
    sandbox.protect(ref)
    build = reference_build_dir(root)
    log: list[str] = []
    with file_lock(ref / ".lock", what="the reference build"):
        # A copy of the trusted tree with its build inside, as the slots' (compiler cache).
        sync_tree(root, build.parent, trusted_files(root, with_reference=True))
        if (ref / "build").is_dir():  # where it was built before LAYOUT tree/build
            shutil.rmtree(ref / "build", ignore_errors=True)
        if not (build / "build.ninja").is_file():
            r = cmake_configure(build.parent, build, log, trusted_cache_args(root, build))
            if not r.ok:
                raise BuildError("configuring the reference build failed", "\n".join(log))
        r = ninja(build, ["prtlab-ref"], log, trusted=True)
        if not r.ok:
            raise BuildError("building prtlab-ref failed", "\n".join(log))
    return build / "bin" / "prtlab-ref"


class Slot:
    """One grading slot: a tree + build the student's code is compiled in. One submission at
    a time: hold `locked()` from prepare() until the cases have run and restore() is done
    (the cases execute the binary inside the slot's build). `--parallel P` gives each of P
    workers its own slot; each slot builds its own template once (a full framework build)."""

    def __init__(self, root: Path, index: int = 0):
        self.root = root
        self.dir = state_dir(root) / f"slot-{index}"
        self.tree = self.dir / "tree"
        self.build = self.tree / "build"  # as build/ in the repository: ccache hits (above)
        self.template = self.dir / "build.template"
        self.rels = trusted_files(root)
        # The template is rebuilt when the framework changes, not the lesson's own files:
        # every submission writes those over the template's (overlay: fresh mtimes, so ninja
        # recompiles them anyway). In a student's repository they are the student's work, and
        # counting them made every local grade rebuild the template and say "the framework
        # changed".
        lesson = set(read_allowlist(root)) if (root / "assignments" / "ALLOWLIST").is_file() \
            else set()
        self.lesson = lesson
        self.framework_rels = [r for r in self.rels if r not in lesson]
        self.overlaid: list[str] = []
        self.framework_changes: list[str] = []  # set by prepare() (framework_changes)

    def locked(self, blocking: bool = True):
        """Exclusive use of this slot (context manager; locks.Busy when not blocking)."""
        self.dir.mkdir(parents=True, exist_ok=True)
        return file_lock(self.dir / ".lock", blocking=blocking, what=f"grading {self.dir.name}")

    def prepare(self, log: list[str], say=None) -> None:
        """Sync the tree and (re)build the pristine template when the trusted tree changed.
        A build says so first, with its size and an estimate, then how far it is every
        HEARTBEAT_S (say: one line to show; default stderr): the first one is a full framework
        build, minutes of silence otherwise."""
        say = say or _say
        self.dir.mkdir(parents=True, exist_ok=True)
        sandbox.release_stale_budgets(self.dir)  # a grader killed mid-submission (we hold the lock)
        sync_tree(self.root, self.tree, self.rels)
        self._warn_framework_changes(say)
        fp = f"{fingerprint(self.root, self.framework_rels)} {LAYOUT}"
        stamp = self.template / ".prtgrade-fingerprint"
        if stamp.is_file() and stamp.read_text() == fp:
            return
        from .release import NinjaWatch, Progress  # release imports this module

        t0 = time.monotonic()
        if self.build.exists():
            shutil.rmtree(self.build)
        old = self.dir / "build"  # where the build was before LAYOUT tree/build
        if old.is_dir() and not sandbox.budget_mounts(old):
            shutil.rmtree(old, ignore_errors=True)
        # A template of another layout (its CMakeCache names another directory) starts over.
        made_in = _cmake_cache(self.template).get("CMAKE_CACHEFILE_DIR")
        first = (not (self.template / "build.ninja").is_file() or
                 made_in not in (None, str(self.build)))
        say("building the grading copy of the framework (first time only; later grades rebuild "
            "only your files)" if first else
            "rebuilding the grading copy of the framework (the framework changed since the last grade)")
        if not first:
            shutil.copytree(self.template, self.build, symlinks=True)  # incremental rebuild
        if not (self.build / "build.ninja").is_file():
            r = cmake_configure(self.tree, self.build, log,
                                trusted_cache_args(self.root, self.build))
            if not r.ok:
                raise BuildError("configuring the framework failed", "\n".join(log))
        watch = NinjaWatch(self.build, "prtlab", regenerate=True)  # the trusted template
        if watch.todo:
            est = f"{estimate(watch.todo, self.root)} on this machine"
            say(f"  {watch.todo} build steps: {est}, less for what `make build` already compiled "
                "(compiler cache)" if _compiles_through_cache(self.build) else
                f"  {watch.todo} build steps, {est}")
        with Progress(say).heartbeat(watch.describe, every_s=HEARTBEAT_S):
            r = ninja(self.build, ["prtlab"], log, trusted=True)
        if not r.ok:
            raise BuildError("building the framework with the stubs failed", "\n".join(log))
        say(f"  the grading copy is built ({time.monotonic() - t0:.0f} s)")
        if self.template.exists():
            shutil.rmtree(self.template)
        os.replace(self.build, self.template)
        stamp.write_text(fp)

    _warned: set[tuple[str, ...]] = set()  # what this process has warned about already

    def _warn_framework_changes(self, say) -> None:
        """In a student release, say once (per process and set of files) which framework files
        differ from the release: this grade builds them, the course's grader does not."""
        self.framework_changes = framework_changes(self.root, self.rels, self.lesson)
        key = tuple(self.framework_changes)
        if not key or key in Slot._warned:
            return
        Slot._warned.add(key)
        shown = ", ".join(key[:8]) + (f" and {len(key) - 8} more" if len(key) > 8 else "")
        say(f"warning: you changed files outside your assignment: {shown}. This grade uses "
            "them; the course's grader uses the original framework (only the files listed in "
            "assignments/ALLOWLIST are taken from your submission), so its result may differ.")

    def overlay(self, files: dict[str, bytes], incremental: bool = False) -> None:
        """Write the student's files over the stubs (fresh mtimes ⇒ ninja rebuilds them).
        incremental (trusted submissions only, e.g. the mutant tests): keep the previous
        submission's files where they are identical, so only the changed ones recompile."""
        if not incremental:
            self.restore()
        else:
            for rel in [r for r in self.overlaid if r not in files]:
                self._restore_one(rel)
            self.overlaid = [r for r in self.overlaid if r in files]
        for rel, data in files.items():
            dst = self.tree / rel
            if incremental and dst.is_file() and rel in self.overlaid and dst.read_bytes() == data:
                continue
            dst.parent.mkdir(parents=True, exist_ok=True)
            if dst.exists():
                dst.unlink()
            dst.write_bytes(data)
            if rel not in self.overlaid:
                self.overlaid.append(rel)

    def _restore_one(self, rel: str) -> None:
        src, dst = self.root / rel, self.tree / rel
        if dst.exists():
            dst.unlink()
        if src.is_file():
            shutil.copy2(src, dst)

    def restore(self) -> None:
        for rel in self.overlaid:
            self._restore_one(rel)
        self.overlaid = []

    def build_student(self, log: list[str], timeout_s: float = STUDENT_BUILD_TIMEOUT_S,
                      incremental: bool = False) -> sandbox.StepResult:
        """Fresh copy of the template (or, incremental, the previous build), then ninja
        prtlab as a uid of its own (sandbox_identity: as `nobody` it shared that uid's
        RLIMIT_NPROC with every other slot's compile, and without a PID namespace nothing killed
        what it left). After it the build is the grader's again (return_to_grader), so an
        incremental build gives it to the next compile's uid anew."""
        # What the compile may hold: the template's size and files + what the compile adds (a
        # budget tmpfs where the grader may mount, else counted while it runs).
        files, size = sandbox.tree_usage([self.template], 1 << 40)
        quota = sandbox.Quota([self.build], files + sandbox.CASE_INODES, size + BUILD_BUDGET)
        if not (incremental and (self.build / "build.ninja").is_file()):
            self.release_build()
            if self.build.exists():
                shutil.rmtree(self.build)
            if not incremental:
                sandbox.mount_budget(self.build, quota.nbytes, quota.files)
            shutil.copytree(self.template, self.build, symlinks=True, dirs_exist_ok=True)
        sandbox.give_to_sandbox(self.build, own_identity=True)
        try:
            return ninja(self.build, ["prtlab"], log, trusted=False, timeout_s=timeout_s,
                         jobs=2, tree=self.tree, quota=quota)
        finally:
            sandbox.return_to_grader(self.build)

    def release_build(self) -> None:
        """Unmount the build's budget tmpfs (the student's build is gone with it)."""
        sandbox.unmount_budget(self.build)

    @property
    def student_binary(self) -> Path:
        return self.build / "bin" / "prtlab"
