"""`prtgrade release OUT [--ref REF]`: the student repository, made from a commit.

The release is `git archive` of REF (default HEAD), never the working tree: an untracked file
(a solution copied into assignments/, a scratch note) cannot ship, and the files that are not
in the commit are listed as left out. With REF = HEAD, uncommitted changes under assignments/
are refused (the stubs the students get would not be the ones in the working tree). Steps,
each announced on stderr as `release [i/N] …` (plain lines: readable in CI logs; the case loop
is a tqdm bar on a terminal):

  1. read the commit (and list what is left out of it);
  2. unpack it and check that its stubs are generated from its reference
     (tools/make_assignments.py --check, at the commit's recorded hint level);
  3. select the release files (below), strip the Markdown's instructor-only passages
     (doccheck.py) and the rubric's hidden cases (cases.public_rubric_text: the fixed hidden
     tables and the random ones; the expected data follows the rubric written);
  4. the token check (tokencheck.py): no file may hold a SOLUTION block's code; the stubs'
     comments are read too unless assignments/HINTS says `code`. A leak refuses the release,
     listing file:line and the block;
  5. the reference (prtlab-ref of that commit), the expected data of every public case and
     the reference's images of the default scene in every mode (DEMO_DIR: what the release's
     `make demo` compares the student's images with, tools/demo_compare.py);
  6. the token check over what step 5 added, the Markdown check (a warning per dangling link
     or command), then OUT is replaced in one rename. A refused release leaves OUT as it was.

What is left out of the commit: reference/ (the solution), autograder/mutants/, the shipped
expected data of an older release (autograder/expected/, rebuilt), docs/instructor-guide.md,
CONTRIBUTING.md (adding a part, mutant or hint needs what is left out),
shared/, the grader's reference-dependent tests (TESTS_LEFT_OUT), the instructor-only module
shmath.py (Parts 1 and 6 in NumPy: its hints' arrays ship as data) and every grader test that
imports it at its top (a grader module that does is refused). What is added: autograder/expected/<case-key>/ with the inputs, the reference's
outputs and the hint data of every PUBLIC case, so `make grade` works without the reference
(expected.py "shipped" mode), and autograder/expected/demo/default/<mode>.png, the reference's
images of the default scene, so that `make demo` can show the student how far theirs are.
"""
from __future__ import annotations

import contextlib
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from . import cases as cases_mod
from . import doccheck, manifest, tokencheck, workspace
from .expected import SHIPPED_DIR, Expected

# CONTRIBUTING.md is for the course's own developers: adding a part, a mutant or a hint needs
# reference/ and autograder/mutants/, which a release does not have.
EXCLUDE_PREFIXES = ("reference/", "autograder/mutants/", "autograder/expected/",
                    "docs/instructor-guide.md", "CONTRIBUTING.md", "shared/")
TESTS_LEFT_OUT = {"autograder/tests/test_mutants.py", "autograder/tests/test_hostile.py",
                  "autograder/tests/test_release.py", "autograder/tests/test_gradescope.py",
                  # its test data is Part 1's solution, verbatim and renamed (found by the
                  # token check when main gained it)
                  "autograder/tests/test_similarity.py"}
INSTRUCTOR_MODULES = {"autograder/src/prtgrade/shmath.py": "shmath"}
RUBRIC = "autograder/src/prtgrade/rubric.toml"
# What prtlab-ref is built from: a working tree whose tracked files differ from the commit only
# elsewhere (docs, the grader's Python) builds the same binary as the commit.
BUILD_INPUTS = ("framework/", "reference/", "assignments/", "CMakeLists.txt", "CMakePresets.json")
HINTS = "assignments/HINTS"
STEPS = 6
# The reference images of `make demo` (tools/demo.sh reads them from DEMO_DIR in a release).
DEMO_SCENE = "assignments/scenes/default.json"
DEMO_MODES = ("unshadowed", "shadowed", "interreflected")
DEMO_DIR = SHIPPED_DIR / "demo" / "default"


class ReleaseError(Exception):
    """The release was refused; the message says why and what to do."""


@dataclass
class Selection:
    files: list[str]
    left_out: dict[str, str] = field(default_factory=dict)  # path -> reason


def _imports(text: str, module: str) -> bool:
    """Whether Python source imports prtgrade's module at its top level (an import inside a
    function runs only where that function is called: the reference side)."""
    return bool(re.search(rf"(?m)^(?:from\s+(?:prtgrade|\.+)\s+import\s+[^\n#]*\b{module}\b"
                          rf"|from\s+(?:prtgrade|\.+)\.{module}\b|import\s+prtgrade\.{module}\b)",
                          text))


def select(tree: Path, rels: list[str]) -> Selection:
    """Which of a commit's files ship (module docstring), with the reason for each left out."""
    sel = Selection([])
    for r in sorted(rels):
        if r.startswith(EXCLUDE_PREFIXES):
            sel.left_out[r] = "instructors only"
        elif r in TESTS_LEFT_OUT:
            sel.left_out[r] = "a grader test that needs the reference or holds its code"
        elif r in INSTRUCTOR_MODULES:
            sel.left_out[r] = "instructor-only module (solves graded parts)"
        elif r.endswith(".py") and any(_imports((tree / r).read_text(encoding="utf-8"), m)
                                       for m in INSTRUCTOR_MODULES.values()):
            if r.startswith("autograder/tests/"):
                sel.left_out[r] = "a grader test that imports an instructor-only module"
            else:
                raise ReleaseError(f"{r} imports an instructor-only module "
                                   f"({', '.join(INSTRUCTOR_MODULES.values())}), which a student "
                                   "release leaves out: import it inside the function that "
                                   "needs it, on the reference side only")
        else:
            sel.files.append(r)
    # A test that imports a left-out test (its fixtures: `from test_attacks import attack`)
    # fails to import in the release, and stops the student's `make test` at collection.
    while True:
        gone = {Path(r).stem for r in sel.left_out
                if r.startswith("autograder/tests/") and r.endswith(".py")}
        needs = {r: m for r in sel.files if r.startswith("autograder/tests/") and r.endswith(".py")
                 for m in gone if _imports_test((tree / r).read_text(encoding="utf-8"), m)}
        if not needs:
            return sel
        for r, m in needs.items():
            sel.files.remove(r)
            sel.left_out[r] = f"a grader test that imports a test left out ({m})"


def _imports_test(text: str, module: str) -> bool:
    """Whether Python source imports the test module (a sibling in autograder/tests) at its
    top level."""
    return bool(re.search(rf"(?m)^(?:from\s+{module}\s+import\b|import\s+{module}\b)", text))


def strip_hidden(rubric_text: str) -> str:
    return re.sub(r"(?m)^hidden_cases\s*=\s*\d+", "hidden_cases = 0", rubric_text)


def release_rubric(text: str, name: str = RUBRIC) -> str:
    """The rubric as students get it (cases.public_rubric_text): the instructor's fixed hidden
    cases removed, hidden_cases = 0, and the result validated. The expected data is built from
    this text, so a removed case ships neither its table nor its expected directory."""
    try:
        return cases_mod.public_rubric_text(text, name)
    except cases_mod.RubricError as e:
        raise ReleaseError(f"the rubric cannot be released:\n{e}") from e


# ----------------------------------------------------------------------------------------------
# git


def _git(root: Path, *args: str, text: bool = True) -> str:
    r = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=text,
                       timeout=120)
    if r.returncode != 0:
        raise ReleaseError(f"git {' '.join(args)} failed in {root}: "
                           f"{(r.stderr or '').strip() or r.returncode}")
    return r.stdout


def _status(root: Path) -> list[tuple[str, str]]:
    """(XY code, path) of every change git sees in the working tree (untracked included)."""
    out = _git(root, "status", "--porcelain=v1", "-z", "--untracked-files=all")
    entries = out.split("\0")
    result, i = [], 0
    while i < len(entries):
        e = entries[i]
        if len(e) > 3:
            result.append((e[:2], e[3:]))
            if e[0] in "RC":  # a rename carries its old path as the next entry
                i += 1
        i += 1
    return result


def resolve(root: Path, ref: str, say: Callable[[str], None]) -> str:
    """The commit of ref. When it is HEAD: refuses uncommitted changes under assignments/ and
    lists every other change of the working tree (untracked files, uncommitted edits) as left
    out."""
    if not (root / ".git").exists():
        raise ReleaseError(f"{root} is not a git checkout: a release is made from a commit "
                           "(git archive), so commit the tree first")
    try:
        sha = _git(root, "rev-parse", "--verify", "--quiet", f"{ref}^{{commit}}").strip()
    except ReleaseError:
        raise ReleaseError(f"--ref {ref}: no such commit in {root}") from None
    head = _git(root, "rev-parse", "--verify", "--quiet", "HEAD^{commit}").strip()
    changes = _status(root)
    untracked = [p for code, p in changes if code == "??"]
    modified = [p for code, p in changes if code != "??"]
    if sha == head:
        dirty = [p for p in modified if p.startswith("assignments/")]
        if dirty:
            raise ReleaseError("assignments/ has uncommitted changes, so the release (made from "
                               f"the commit {sha[:12]}) would not contain them:\n  " +
                               "\n  ".join(dirty) + "\ncommit them (or `git checkout` them), "
                               "or name another commit with --ref")
        for p in untracked:
            say(f"left out (untracked, not in {sha[:12]}): {p}")
        for p in modified:
            say(f"left out (uncommitted change; the release has {sha[:12]}'s version): {p}")
    return sha


def unpack(root: Path, sha: str, dest: Path) -> list[str]:
    """git archive of sha unpacked into dest; the repository-relative files it holds."""
    dest.mkdir(parents=True, exist_ok=True)
    archive = subprocess.Popen(["git", "-C", str(root), "archive", "--format=tar", sha],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    tar = subprocess.run(["tar", "-x", "-C", str(dest)], stdin=archive.stdout,
                         capture_output=True, timeout=600)
    assert archive.stdout is not None and archive.stderr is not None  # both are PIPE
    archive.stdout.close()
    err = archive.stderr.read().decode(errors="replace")
    if archive.wait(timeout=600) != 0 or tar.returncode != 0:
        raise ReleaseError(f"git archive {sha[:12]} | tar -x failed: {err}"
                           f"{tar.stderr.decode(errors='replace')}")
    names = _git(root, "ls-tree", "-r", "-z", "--name-only", sha).split("\0")
    return [n for n in names if n and (dest / n).is_file()]


# ----------------------------------------------------------------------------------------------
# Steps


class Progress:
    """`release [i/N] what` lines on stderr, and a heartbeat while one step takes long."""

    def __init__(self, say: Callable[[str], None] | None = None):
        self.say = say or (lambda s: print(f"release: {s}", file=sys.stderr, flush=True))
        self.t0 = time.monotonic()

    def step(self, i: int, what: str) -> None:
        self.say(f"[{i}/{STEPS}] {what}")

    def elapsed(self) -> str:
        s = time.monotonic() - self.t0
        return f"{int(s // 60)} min {s % 60:.0f} s" if s >= 60 else f"{s:.1f} s"

    @contextlib.contextmanager
    def heartbeat(self, what: str | Callable[[], str], every_s: float = 30.0):
        """While the block runs: `still <what> (N s)` every every_s seconds (what may be a
        function, called each time, for a count that moves)."""
        stop, t0 = threading.Event(), time.monotonic()

        def beat():
            while not stop.wait(every_s):
                text = what() if callable(what) else what
                self.say(f"      still {text} ({time.monotonic() - t0:.0f} s)")
        thread = threading.Thread(target=beat, daemon=True)
        thread.start()
        try:
            yield
        finally:
            stop.set()
            thread.join()


class NinjaWatch:
    """How far a ninja build is, from outside it: the steps a dry run says are to do, and the
    lines ninja appends to .ninja_log as each one finishes (workspace.ninja captures ninja's
    own output until it exits)."""

    def __init__(self, build: Path | None, target: str = "prtlab-ref",
                 regenerate: bool = False):
        """regenerate (trusted builds only: it runs the build's generator, CMake, outside any
        sandbox): when build.ninja itself is out of date (a CMakeLists.txt changed), a dry
        run can count only that one step, "Re-running CMake" — a framework edit read "1 build
        steps, under a minute" and took 138 s. Then build.ninja is brought up to date first
        (`ninja build.ninja`) and the steps counted after."""
        self.log = build / ".ninja_log" if build else None
        self.target = target
        self.todo: int | None = None
        if build and (build / "build.ninja").is_file():
            if regenerate and "no work to do" not in self._dry_run(build, "build.ninja"):
                subprocess.run(["ninja", "-C", str(build), "build.ninja"], capture_output=True,
                               text=True, timeout=600)
            out = self._dry_run(build, target)
            steps = re.findall(r"(?m)^\[\d+/(\d+)\]", out)
            self.todo = int(steps[-1]) if steps else 0
        self.start = self._lines()

    @staticmethod
    def _dry_run(build: Path, target: str) -> str:
        return subprocess.run(["ninja", "-C", str(build), "-n", target], capture_output=True,
                              text=True, timeout=120).stdout

    def _lines(self) -> int:
        if self.log is None:
            return 0
        try:
            with open(self.log, "rb") as f:  # its first line is a "# ninja log vN" header
                return sum(1 for line in f if not line.startswith(b"#"))
        except OSError:
            return 0

    def describe(self) -> str:
        if self.todo is None:
            return f"building {self.target} (a first, full build of the framework: many minutes)"
        done = max(0, min(self._lines() - self.start, self.todo))  # ninja may compact the log
        return f"building {self.target}: {done}/{self.todo} build steps"


def check_stubs(tree: Path) -> None:
    """The commit's assignments/ is what its reference generates (at its recorded level)."""
    script = tree / "tools" / "make_assignments.py"
    if not script.is_file() or not (tree / "reference" / "prt").is_dir():
        return
    r = subprocess.run([sys.executable, str(script), "--check", "--root", str(tree)],
                       capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        raise ReleaseError("the commit's assignments/ is not what its reference/ generates "
                           "(run `make assignments` and commit):\n" +
                           (r.stdout[-3000:] + r.stderr[-1000:]).strip())


def hint_level(tree: Path) -> str:
    p = tree / HINTS
    if not p.is_file():
        return "equations"
    values = [ln.strip() for ln in p.read_text(encoding="utf-8").splitlines()
              if ln.strip() and not ln.startswith("#")]
    return values[0] if values else "equations"


def leaks_in(out: Path, blocks: list[tokencheck.Block], level: str,
             skip: frozenset[str] = frozenset()) -> list[tokencheck.Leak]:
    """The token check over the release tree out (files in skip were checked already)."""
    leaks = tokencheck.check_tree(out, blocks, skip=skip)
    if level == "code":  # the instructor chose to give the code away in the stubs' comments
        stubs = set(tokencheck.read_allowlist((out / "assignments/ALLOWLIST").read_text())) \
            if (out / "assignments/ALLOWLIST").is_file() else set()
        leaks = [lk for lk in leaks if lk.path not in stubs]
    return leaks


def files_under(tree: Path) -> list[str]:
    return [p.relative_to(tree).as_posix() for p in tree.rglob("*") if p.is_file()]


def refuse_leaks(leaks: list[tokencheck.Leak]) -> None:
    if leaks:
        raise ReleaseError(
            f"refused: {len(leaks)} passage(s) of the release repeat a reference solution "
            f"(more than {tokencheck.MAX_SHARED_TOKENS} tokens in a row, tokencheck.py); move "
            "that code under reference/ or rewrite it:\n  " + tokencheck.report(leaks)
            .replace("\n", "\n  "))


def built_reference(root: Path) -> Path | None:
    """<root>/build/bin/prtlab-ref when `make build` left it up to date with root's sources
    and configured like the grader's own reference build (Release, no sanitizers): the same
    binary, so the release need not build a second one. None otherwise."""
    build = root / "build"
    try:
        cache = (build / "CMakeCache.txt").read_text(encoding="utf-8", errors="replace")
    except OSError:
        return None
    settings = dict(re.findall(r"(?m)^(\w+):\w+=(.*)$", cache))
    if (settings.get("CMAKE_BUILD_TYPE") != "Release" or settings.get("PRTLAB_SANITIZE") == "ON"
            or Path(settings.get("CMAKE_HOME_DIRECTORY", "")).resolve() != root
            or not (build / "bin" / "prtlab-ref").is_file()):
        return None
    r = subprocess.run(["ninja", "-C", str(build), "-n", "prtlab-ref"], capture_output=True,
                       text=True, timeout=120)
    if r.returncode != 0 or re.search(r"(?m)^\[\d+/\d+\]", r.stdout):
        return None  # something to rebuild: not the commit's binary
    return build / "bin" / "prtlab-ref"


def _reference_build_dir(root: Path, sha: str, clean_head: bool) -> Path | None:
    """Where _reference_binary builds (None: nothing is built)."""
    if clean_head:
        if os.environ.get("PRTGRADE_REF_BIN") or built_reference(root):
            return None
        return workspace.reference_build_dir(root)  # workspace.reference_binary's
    return _commit_build_dir(root, sha)


def _commit_build_dir(root: Path, sha: str) -> Path:
    """Where the reference of a commit other than a clean HEAD is built."""
    return workspace.state_dir(root) / "release-ref" / sha[:16] / "build"


def _reference_binary(root: Path, tree: Path, sha: str, clean_head: bool) -> Path:
    """prtlab-ref of the release's commit. When that commit is HEAD and the working tree's
    BUILD_INPUTS are unchanged ("clean"): $PRTGRADE_REF_BIN,
    else an up-to-date build/bin/prtlab-ref (built_reference), else the grader's cached build
    of the working tree; for another commit, a build of the unpacked commit."""
    if clean_head:
        if not os.environ.get("PRTGRADE_REF_BIN") and (built := built_reference(root)):
            return built
        return workspace.reference_binary(root)
    build = _commit_build_dir(root, sha)
    base = build.parent
    src = base / "src"
    if not src.is_dir():  # kept with its build, so a second release of the commit is cached
        shutil.copytree(tree, base / "src.tmp", symlinks=True)
        (base / "src.tmp").rename(src)
    log: list[str] = []
    if not (build / "build.ninja").is_file():
        if not workspace.cmake_configure(src, build, log).ok:
            raise ReleaseError("configuring the reference of the commit failed:\n" +
                               "\n".join(log)[-4000:])
    if not workspace.ninja(build, ["prtlab-ref"], log, trusted=True).ok:
        raise ReleaseError("building prtlab-ref of the commit failed:\n" + "\n".join(log)[-4000:])
    return build / "bin" / "prtlab-ref"


def _bar(total: int):
    """A tqdm bar on a terminal (stderr); None otherwise, for plain lines."""
    if not sys.stderr.isatty() or importlib.util.find_spec("tqdm") is None:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="case", desc="release: expected data", file=sys.stderr)


def write_expected(root: Path, tree: Path, out: Path, sha: str, clean_head: bool,
                   progress: Progress) -> int:
    t0 = time.monotonic()
    build = _reference_build_dir(root, sha, clean_head)
    watch = NinjaWatch(build)
    progress.say(f"      {watch.describe()}" if build and watch.todo != 0 else
                 "      prtlab-ref is up to date")
    with progress.heartbeat(watch.describe):
        ref_bin = _reference_binary(root, tree, sha, clean_head)
    progress.say(f"      prtlab-ref ready ({time.monotonic() - t0:.0f} s): {ref_bin}")
    exp = Expected(root, "live", ref_binary=ref_bin)
    ship = out / SHIPPED_DIR
    ship.mkdir(parents=True, exist_ok=True)
    cases = cases_mod.build_rubric(hidden=False, path=out / RUBRIC).cases
    bar = _bar(len(cases))
    for i, case in enumerate(cases, 1):
        t = time.monotonic()
        cached = (exp.dir / case.key() / ".done").is_file()
        with progress.heartbeat(f"computing {case.part}: {case.name}"):
            src = exp.get(case)
        shutil.copytree(src, ship / case.key())
        how = "cached" if cached else f"{time.monotonic() - t:.1f} s"
        if bar is not None:
            bar.set_postfix_str(f"{case.part}: {case.name[:30]} ({how})")
            bar.update(1)
        else:
            progress.say(f"      case {i}/{len(cases)} {case.part}: {case.name} ({how})")
    if bar is not None:
        bar.close()
    t = time.monotonic()
    progress.say(f"      reference images of the default scene ({', '.join(DEMO_MODES)})")
    images = write_demo_images(ref_bin, out, progress)
    progress.say(f"      {len(images)} images in {DEMO_DIR}/ ({time.monotonic() - t:.0f} s)")
    (ship / "README.md").write_text(
        "Expected results of the public grading cases, computed by the reference solution.\n"
        "`make grade` compares your build with them. Hidden cases are graded on Gradescope.\n"
        "demo/default/: the reference's images of the default scene; `make demo` compares\n"
        "yours with them (out/default/compare.html).\n")
    return len(cases)


def _run_reference(args: list, cwd: Path, what: str) -> None:
    r = subprocess.run([str(a) for a in args], cwd=cwd, capture_output=True, text=True,
                       timeout=1800, env={**os.environ, "PRTLAB_PROGRESS": "off"})
    if r.returncode != 0:
        raise ReleaseError(f"{what} failed (exit {r.returncode}):\n" +
                           (r.stdout[-2000:] + r.stderr[-2000:]).strip())


def write_demo_images(ref_bin: Path, release: Path, progress: Progress) -> list[Path]:
    """The reference's PNG of the default scene in every mode, rendered as tools/demo.sh renders
    the student's (`precompute SCENE`, then `render SCENE --prt DIR --mode M --out M.png`), into
    release/DEMO_DIR. The release's own scene file; no cache (nothing written beside it)."""
    dest = release / DEMO_DIR
    dest.mkdir(parents=True, exist_ok=True)
    scene = release / DEMO_SCENE
    written = []
    with tempfile.TemporaryDirectory(prefix="prtgrade-demo-") as tmp:
        prt = Path(tmp) / "prt"
        with progress.heartbeat("precomputing the default scene with the reference"):
            _run_reference([ref_bin, "precompute", scene, "--out", prt, "--no-cache"], Path(tmp),
                           "prtlab-ref precompute of the default scene")
        for mode in DEMO_MODES:
            png = dest / f"{mode}.png"
            _run_reference([ref_bin, "render", scene, "--prt", prt, "--mode", mode, "--out", png],
                           Path(tmp), f"prtlab-ref render --mode {mode} of the default scene")
            written.append(png)
    return written


def assemble(tree: Path, rels: list[str], new: Path) -> Selection:
    """Copy a commit's release files (rels of the unpacked tree) into new, with the Markdown's
    instructor-only passages and the rubric's hidden cases removed (step 3)."""
    sel = select(tree, rels)
    for rel in sel.files:
        dst = new / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(tree / rel, dst, follow_symlinks=False)
        if rel.endswith(".md") and not dst.is_symlink():
            try:
                dst.write_text(doccheck.strip_instructor_blocks(
                    rel, dst.read_text(encoding="utf-8")), encoding="utf-8")
            except doccheck.DocError as e:
                raise ReleaseError(str(e)) from e
    rubric = new / RUBRIC
    if rubric.is_file():
        rubric.write_text(release_rubric(rubric.read_text(encoding="utf-8")), encoding="utf-8")
    return sel


def make_release(out: Path, root: Path | None = None, ref: str = "HEAD", *,
                 expected_data: bool = True,
                 say: Callable[[str], None] | None = None) -> Path:
    """Write the student release of commit ref into out (replaced only on success).
    expected_data=False skips step 5 (the reference build and the cases): a release that cannot
    self-check, for quick checks of the rest. Raises ReleaseError when refused."""
    progress = Progress(say)
    root = Path(root or workspace.repo_root()).resolve()
    out = Path(out).resolve()
    progress.step(1, f"reading {ref} in {root}")
    sha = resolve(root, ref, progress.say)
    head = _git(root, "rev-parse", "HEAD").strip()
    differs = [p for code, p in _status(root) if code != "??" and p.startswith(BUILD_INPUTS)]
    clean_head = sha == head and not differs  # the working tree builds the commit's prtlab-ref
    if sha == head and differs:
        progress.say(f"      the working tree's build inputs differ from {sha[:12]} "
                     f"({', '.join(differs[:5])}{' …' if len(differs) > 5 else ''}): the "
                     "commit's own prtlab-ref will be built (a full build)")
    progress.say(f"      commit {sha[:12]}" + (" (HEAD)" if sha == head else ""))
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    try:
        tree, new = staging / "commit", staging / "release"
        progress.step(2, f"unpacking {sha[:12]} (git archive) and checking its stubs")
        rels = unpack(root, sha, tree)
        check_stubs(tree)
        level = hint_level(tree)
        progress.step(3, f"copying the release files (stub hints: {level})")
        sel = assemble(tree, rels, new)
        progress.say(f"      {len(sel.files)} files; left out of the commit:")
        for reason in sorted(set(sel.left_out.values())):
            paths = [p for p, r in sel.left_out.items() if r == reason]
            dirs = sorted({p.split("/", 1)[0] + "/" if p.startswith(("reference/", "shared/"))
                           else p for p in paths})
            progress.say(f"        {reason}: {', '.join(dirs)}")
        progress.step(4, "token check: no reference solution in the release files")
        blocks = tokencheck.reference_blocks(tree)
        refuse_leaks(leaks_in(new, blocks, level))
        checked = frozenset(files_under(new))
        progress.say(f"      {len(blocks)} SOLUTION blocks, none found")
        if expected_data:
            progress.step(5, "the reference, the expected data of the public cases and the "
                             "reference images of the default scene")
            n = write_expected(root, tree, new, sha, clean_head, progress)
            progress.say(f"      {n} cases")
        else:
            progress.step(5, "expected data skipped (expected_data=False)")
        progress.step(6, "final checks and writing " + str(out))
        refuse_leaks(leaks_in(new, blocks, level, skip=checked))  # what step 5 added
        manifest.write_release_manifest(new)  # a local grade names the framework edits
        for problem in doccheck.check_tree(new):
            progress.say(f"      warning: {problem}")
        if out.exists():
            shutil.rmtree(out)
        new.rename(out)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    progress.say(f"done in {progress.elapsed()}: {out} (from {sha[:12]})")
    return out


def _autograder_files(root: Path) -> list[str]:
    """Every file under autograder/ of a working tree (the Gradescope zip's source)."""
    out = []
    base = root / "autograder"
    for p in base.rglob("*"):
        if p.is_file() and "__pycache__" not in p.parts and ".egg-info" not in str(p):
            out.append(str(p.relative_to(root)))
    return out
