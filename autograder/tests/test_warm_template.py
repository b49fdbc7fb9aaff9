"""The grading copy's first build reuses `make build`'s compile work, and only the trusted builds
touch a compiler cache (workspace.py, cmake/prtlab_ccache.cmake).

A student's first `make grade` after `make demo` compiled the framework a second time (158
steps, ~13 min on 2 cores) in slot-0/build, whose compile lines named ../tree/framework/...
where build/'s named ../framework/...: nothing to share. The slot's build now sits in
tree/build, so with ccache's base_dir the lines are the same and the template is served from
the repository's cache. The student's own compile must never read or write that cache: on a
grading machine a cache filled by one submission would be compiled into the next.

The compiler tests build a small CMake project (three sources, the repository's own
cmake/prtlab_ccache.cmake) with the real cmake, ninja and ccache: seconds, not a framework build.
"""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from prtgrade import manifest, sandbox, workspace

from grade_testutil import fake_build

REPO = Path(__file__).resolve().parents[2]
needs_tools = pytest.mark.skipif(
    not all(shutil.which(t) for t in ("cmake", "ninja", "ccache", "c++")),
    reason="needs cmake, ninja, ccache and a C++ compiler")

SMALL_CMAKE = """cmake_minimum_required(VERSION 3.25)
project(small LANGUAGES C CXX)
include(cmake/prtlab_ccache.cmake)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_library(fw STATIC framework/a.cpp framework/b.cpp)
target_include_directories(fw PUBLIC framework)
add_executable(prtlab assignments/prt/lesson.cpp)
target_link_libraries(prtlab PRIVATE fw)
if(EXISTS ${CMAKE_SOURCE_DIR}/reference)  # not in the slots' tree
  add_executable(prtlab-ref reference/ref.cpp)
  target_link_libraries(prtlab-ref PRIVATE fw)
endif()
"""
LESSON = "assignments/prt/lesson.cpp"


def small_repo(root: Path) -> Path:
    """A repository with the layout the slot expects: framework/, assignments/ALLOWLIST."""
    files = {
        "CMakeLists.txt": SMALL_CMAKE,
        "framework/fw.h": "int fw_a();\nint fw_b();\n",
        "framework/a.cpp": '#include "fw.h"\nint fw_a() { return 1; }\n',
        "framework/b.cpp": '#include "fw.h"\nint fw_b() { return 2; }\n',
        "assignments/ALLOWLIST": LESSON + "\n",
        LESSON: '#include "fw.h"\nint main() { return fw_a() + fw_b() - 3; }\n',
        "reference/ref.cpp": '#include "fw.h"\nint main() { return fw_b() - 2 * fw_a(); }\n',
    }
    for rel, text in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    (root / "cmake").mkdir()
    shutil.copy2(REPO / "cmake" / "prtlab_ccache.cmake", root / "cmake")
    os.chmod(root, 0o755)
    return root


def compilers() -> list[str]:
    """The real compilers, past a machine-wide ccache wrapper (a developer machine's
    /usr/local/bin/c++): what a student's machine has."""
    return [f"-DCMAKE_{lang}_COMPILER={path}" for lang, path in
            (("CXX", "/usr/bin/c++"), ("C", "/usr/bin/cc")) if Path(path).exists()]


def make_build(root: Path) -> None:
    """The repository's own `make build` (cmake --preset default, in short)."""
    subprocess.run(["cmake", "-S", str(root), "-B", str(root / "build"), "-G", "Ninja",
                    "-DCMAKE_BUILD_TYPE=Release", *compilers()],
                   check=True, capture_output=True, timeout=300)
    subprocess.run(["cmake", "--build", str(root / "build")], check=True, capture_output=True,
                   timeout=300)


def cache_dir(root: Path) -> Path:
    return root / ".cache" / "ccache"


def stats(root: Path) -> dict[str, int]:
    out = subprocess.run(["ccache", "--print-stats"], check=True, capture_output=True, text=True,
                         env={**os.environ, "CCACHE_DIR": str(cache_dir(root))}).stdout
    return {k: int(v) for k, v in (ln.split("\t") for ln in out.splitlines()) if v.isdigit()}


def hits(s: dict[str, int]) -> int:
    return s.get("direct_cache_hit", 0) + s.get("preprocessed_cache_hit", 0)


def snapshot(d: Path) -> dict[str, tuple[int, int]]:
    out = {}
    for dirpath, _, files in os.walk(d):
        for f in files:
            st = os.stat(os.path.join(dirpath, f))
            out[os.path.relpath(os.path.join(dirpath, f), d)] = (st.st_size, st.st_mtime_ns)
    return out


@pytest.fixture(scope="module")
def warm():
    """A small repository after `make build`, its slot prepared (the template built); the
    tests that build the student's code restore the slot. In a 0755 folder, not pytest's
    (under a 0700 /tmp/pytest-of-root): a container's root binds the view as the step's user."""
    import shutil
    import tempfile

    top = Path(tempfile.mkdtemp(prefix="prtgrade-warm-"))
    os.chmod(top, 0o755)
    root = small_repo(top / "repo")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("PRTGRADE_STATE", str(root / ".cache" / "prtgrade"))
        mp.delenv("PRTGRADE_CCACHE", raising=False)
        mp.delenv("PRTGRADE_REF_BIN", raising=False)
        make_build(root)
        before = stats(root)
        slot = workspace.Slot(root, 0)
        log: list[str] = []
        slot.prepare(log, say=lambda line: None)
        yield root, slot, (before, stats(root)), log
    shutil.rmtree(top, ignore_errors=True)


# --- the template is served from make build's cache ------------------------------------------

@needs_tools
def test_the_first_template_build_hits_make_builds_objects(warm):
    """Each of the three compiles is a hit, none a miss (with the build in slot-<i>/build, as
    before, all three missed)."""
    root, slot, (before, after), log = warm
    assert hits(after) - hits(before) == 3, "\n".join(log)
    assert after.get("cache_miss", 0) == before.get("cache_miss", 0), "\n".join(log)
    assert (slot.template / "bin" / "prtlab").is_file()


@needs_tools
def test_the_slot_build_sits_where_the_repositorys_does(warm):
    """tree/build as build/: the same relative paths on every compile line."""
    root, slot, _, _ = warm
    assert slot.build == slot.tree / "build"
    cache = workspace._cmake_cache(slot.template)
    assert cache["CMAKE_CACHEFILE_DIR"] == str(slot.build)
    assert cache["PRTLAB_CCACHE_DIR"] == str(cache_dir(root))
    assert cache["CMAKE_CXX_COMPILER"] == workspace._cmake_cache(root / "build")["CMAKE_CXX_COMPILER"]


@needs_tools
def test_the_reference_build_hits_make_builds_objects_too(warm):
    """The grader's prtlab-ref (ref/tree/build, a copy of the trusted tree with reference/):
    its three compiles come from the cache (it was built in ref/build, all misses)."""
    root, _, _, _ = warm
    before = stats(root)
    ref = workspace.reference_binary(root)
    after = stats(root)
    assert ref == workspace.reference_build_dir(root) / "bin" / "prtlab-ref" and ref.is_file()
    assert hits(after) - hits(before) == 3 and after["cache_miss"] == before["cache_miss"]
    assert oct((root / ".cache" / "prtgrade" / "ref").stat().st_mode & 0o777) == "0o700"


# --- the student's compile gets no cache -----------------------------------------------------

@needs_tools
def test_the_students_compile_leaves_the_cache_untouched(warm):
    """The student's build recompiles the lesson through the template's launcher: with
    CCACHE_DISABLE=1 it neither stores the object nor reads one (without it, ccache inside the
    sandbox cannot even reach the cache and the compile fails)."""
    root, slot, _, _ = warm
    files_before, stats_before = snapshot(cache_dir(root)), stats(root)
    slot.overlay({LESSON: b'#include "fw.h"\nint main() { return fw_a() * fw_b() - 2; }\n'})
    log: list[str] = []
    try:
        r = slot.build_student(log)
        assert r.ok, "\n".join(log)
        assert "lesson.cpp.o" in "\n".join(log)  # the lesson was compiled, not reused
    finally:
        slot.release_build()
        slot.restore()
    assert snapshot(cache_dir(root)) == files_before
    assert stats(root) == stats_before


@needs_tools
@pytest.mark.skipif(sandbox.sandbox_user() is None,
                    reason="the student's compile runs as the grader's own user (not root)")
def test_the_students_compile_cannot_read_the_cache(warm):
    """A lesson that #includes a file of the cache directory by its absolute path does not
    compile: the cache is outside the sandbox's view (bubblewrap) or not the sandbox user's to
    enter (0700, the grader's)."""
    root, slot, _, _ = warm
    probe = cache_dir(root) / "probe.h"
    probe.write_text("int probe = 1;\n")
    assert oct(cache_dir(root).stat().st_mode & 0o777) == "0o700"
    slot.overlay({LESSON: f'#include "{probe}"\nint main() {{ return probe - 1; }}\n'.encode()})
    log: list[str] = []
    try:
        r = slot.build_student(log)
    finally:
        slot.release_build()
        slot.restore()
    text = "\n".join(log)
    assert not r.ok and "probe.h" in text, text
    assert "No such file" in text or "Permission denied" in text, text


def test_the_student_ninja_runs_with_ccache_disabled(tmp_path, monkeypatch):
    """The environment of the untrusted ninja (workspace.ninja, trusted=False)."""
    seen = {}

    def fake_run_untrusted(argv, cwd, limits, env, ro, check_outputs, quota):
        seen.update(env)
        return sandbox.StepResult(argv, 0, "", "", 0.0)

    monkeypatch.setattr(workspace, "run_untrusted", fake_run_untrusted)
    workspace.ninja(tmp_path, ["prtlab"], [], trusted=False, tree=tmp_path)
    assert seen.get("CCACHE_DISABLE") == "1"
    assert not any(k.startswith("CCACHE_") and k != "CCACHE_DISABLE" for k in seen)


# --- what the template's configure is given --------------------------------------------------

def write_cache(build: Path, **values: str) -> None:
    build.mkdir(parents=True, exist_ok=True)
    (build / "CMakeCache.txt").write_text(
        "# comment\n" + "".join(f"{k}:STRING={v}\n" for k, v in values.items()))


def test_cache_args_take_the_repositorys_compilers_and_cache(tmp_path, monkeypatch):
    monkeypatch.delenv("PRTGRADE_CCACHE", raising=False)
    monkeypatch.setattr(shutil, "which", lambda name: "/usr/bin/" + name)
    root = tmp_path / "repo"
    write_cache(root / "build", CMAKE_CXX_COMPILER="/opt/g++", CMAKE_C_COMPILER="/opt/gcc",
                PRTLAB_CCACHE_DIR="/var/cache/mine")
    args = workspace.trusted_cache_args(root, root / ".cache" / "prtgrade" / "slot-0" / "tree"
                                        / "build")
    assert "-DCMAKE_CXX_COMPILER=/opt/g++" in args and "-DCMAKE_C_COMPILER=/opt/gcc" in args
    assert "-DPRTLAB_CCACHE_DIR=/var/cache/mine" in args
    assert f"-DPRTLAB_CCACHE_BASEDIR={root.resolve()}" in args


def test_cache_base_dir_is_never_the_filesystem_root(tmp_path, monkeypatch):
    """A state directory outside the repository ($PRTGRADE_STATE=/srv/...): base_dir "/" would
    rewrite /usr/include/... relative to the build's depth, a miss on every file."""
    monkeypatch.setattr(shutil, "which", lambda name: "/usr/bin/" + name)
    args = workspace.trusted_cache_args(Path("/work/repo"), Path("/srv/state/slot-0/tree/build"))
    assert "-DPRTLAB_CCACHE_BASEDIR=/work/repo" in args
    assert f"-DPRTLAB_CCACHE_DIR={Path('/work/repo/.cache/ccache')}" in args


@pytest.mark.parametrize("why", ["env", "not installed", "repo build without"])
def test_no_cache_when_off_or_absent(tmp_path, monkeypatch, why):
    root = tmp_path / "repo"
    write_cache(root / "build", CMAKE_CXX_COMPILER="/usr/bin/c++",
                PRTLAB_CCACHE="OFF" if why == "repo build without" else "ON")
    monkeypatch.setattr(shutil, "which",
                        lambda name: None if why == "not installed" else "/usr/bin/" + name)
    if why == "env":
        monkeypatch.setenv("PRTGRADE_CCACHE", "0")
    args = workspace.trusted_cache_args(root, root / "x" / "build")
    assert "-DPRTLAB_CCACHE=OFF" in args and "-DCMAKE_CXX_COMPILER=/usr/bin/c++" in args
    assert not any(a.startswith("-DPRTLAB_CCACHE_DIR") for a in args)


def test_another_users_cache_is_left_alone(tmp_path, monkeypatch):
    """`sudo prtgrade grade` in an instructor's checkout: root's ccache would make directories
    in the instructor's cache that the instructor's next `make build` cannot write."""
    monkeypatch.delenv("PRTGRADE_CCACHE", raising=False)
    monkeypatch.setattr(shutil, "which", lambda name: "/usr/bin/" + name)
    root = tmp_path / "repo"
    write_cache(root / "build", CMAKE_CXX_COMPILER="/usr/bin/c++")
    cache_dir(root).mkdir(parents=True)
    build = root / ".cache" / "prtgrade" / "slot-0" / "tree" / "build"
    assert "-DPRTLAB_CCACHE=OFF" not in workspace.trusted_cache_args(root, build)
    monkeypatch.setattr(os, "geteuid", lambda: os.stat(cache_dir(root)).st_uid + 1)
    assert "-DPRTLAB_CCACHE=OFF" in workspace.trusted_cache_args(root, build)


@needs_tools
def test_a_compiler_that_is_ccache_gets_no_second_cache(tmp_path):
    """Debian's /usr/lib/ccache/c++ (a link to ccache): its own cache stays the only one."""
    root = small_repo(tmp_path / "repo")
    link = tmp_path / "bin" / "c++"
    link.parent.mkdir()
    link.symlink_to(shutil.which("ccache"))
    subprocess.run(["cmake", "-S", str(root), "-B", str(root / "build"), "-G", "Ninja",
                    f"-DCMAKE_CXX_COMPILER={link}"], check=True, capture_output=True, timeout=300,
                   env={**os.environ, "CCACHE_DIR": str(tmp_path / "own")})
    assert "PRTLAB_CCACHE_PROGRAM" not in workspace._cmake_cache(root / "build")
    assert not cache_dir(root).exists()


# --- the slot's layout -------------------------------------------------------------------------

def test_sync_leaves_the_slots_build_alone(tmp_path):
    root, tree = tmp_path / "repo", tmp_path / "tree"
    (root / "framework").mkdir(parents=True)
    (root / "framework" / "x.cpp").write_text("int x;\n")
    (tree / "build").mkdir(parents=True)
    (tree / "build" / "build.ninja").write_text("# the slot's build\n")
    (tree / "stray.txt").write_text("not in the trusted tree\n")
    workspace.sync_tree(root, tree, ["framework/x.cpp"])
    assert (tree / "build" / "build.ninja").is_file()
    assert not (tree / "stray.txt").exists()
    assert (tree / "framework" / "x.cpp").read_text() == "int x;\n"


# --- a local grade names the framework files the student changed -------------------------------

FAKE_NINJA = """rule touch
  command = touch $out
build bin/prtlab: touch
build prtlab: phony bin/prtlab
"""


@pytest.fixture
def released(tmp_path, monkeypatch):
    """A student release (the small repository with its manifest), no compiler needed."""
    root = small_repo(tmp_path / "release")
    (root / "docs").mkdir()
    (root / "docs" / "handout.md").write_text("# Handout\n")
    manifest.write_release_manifest(root)
    monkeypatch.setenv("PRTGRADE_STATE", str(tmp_path / "state"))
    fake_build(monkeypatch, FAKE_NINJA)
    monkeypatch.setattr(workspace.Slot, "_warned", set())
    return root


def prepare(root: Path) -> list[str]:
    lines: list[str] = []
    workspace.Slot(root, 0).prepare([], say=lines.append)
    return [ln for ln in lines if ln.startswith("warning:")]


def test_an_unchanged_release_grades_without_a_warning(released):
    (released / LESSON).write_text("int main() { return 0; }\n")  # the student's own work
    (released / "docs" / "handout.md").write_text("# my notes\n")  # prose: not graded
    assert prepare(released) == []


def test_a_changed_framework_file_is_named_once(released):
    """Seen before: an edit of framework/a.cpp was graded locally without a word, while the
    course's grader builds the original framework."""
    (released / "framework" / "a.cpp").write_text("int fw_a() { return 7; }\n")
    (released / "framework" / "new.cpp").write_text("int added;\n")
    (released / "framework" / "b.cpp").unlink()
    (released / LESSON).write_text("int main() { return 0; }\n")
    warnings = prepare(released)
    assert len(warnings) == 1, warnings
    w = warnings[0]
    assert "framework/a.cpp" in w and "framework/b.cpp" in w and "framework/new.cpp" in w, w
    assert LESSON not in w and "original framework" in w, w
    assert prepare(released) == []  # the same files: said once


def test_the_instructors_tree_has_no_manifest_and_no_warning(released):
    (released / manifest.RELEASE_MANIFEST).unlink()
    (released / "framework" / "a.cpp").write_text("int fw_a() { return 7; }\n")
    assert prepare(released) == []


def test_the_manifest_is_sha256sum_checkable(released):
    r = subprocess.run(["sha256sum", "--quiet", "-c", str(manifest.RELEASE_MANIFEST)],
                       cwd=released, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    listed = (released / manifest.RELEASE_MANIFEST).read_text()
    assert "framework/a.cpp" in listed and LESSON not in listed and "docs/" not in listed


@pytest.mark.skipif(not (REPO / "reference").is_dir() or not (REPO / ".git").exists(),
                    reason="makes a release: needs the instructor's git tree")
def test_a_release_ships_its_manifest(tmp_path):
    from prtgrade.release import make_release

    out = make_release(tmp_path / "student", root=REPO, expected_data=False, say=lambda s: None)
    text = (out / manifest.RELEASE_MANIFEST).read_text()
    assert "  framework/CMakeLists.txt\n" in text and "  cmake/prtlab_ccache.cmake\n" in text
    assert "assignments/prt/light_projection.cpp" not in text  # the student's file
    assert manifest.framework_changes(out, workspace.trusted_files(out), set(
        workspace.read_allowlist(out))) == []


def test_the_framework_warning_is_in_the_results_too(tmp_path, monkeypatch):
    """The warning reached only the terminal (stderr): results.json's output (and so
    report.html) now carries it, where a student looks after the grade."""
    import contextlib
    import json
    from types import SimpleNamespace

    from prtgrade.grader import grade_submission

    class Slot:  # the grading slot, as far as grade_submission uses it: a build that fails
        def __init__(self, root, index=0):
            self.tree = tmp_path / "tree"
            self.student_binary = tmp_path / "prtlab"
            self.framework_changes = ["framework/a.cpp", "framework/new.cpp"]

        def locked(self):
            return contextlib.nullcontext()

        def prepare(self, log):
            pass

        def overlay(self, files, incremental=False):
            pass

        def build_student(self, log, incremental=False):
            return SimpleNamespace(ok=False, timed_out=False)

        def restore(self):
            pass

        def release_build(self):
            pass

    monkeypatch.setattr(workspace, "Slot", Slot)
    (tmp_path / "sub").mkdir()
    grade_submission(tmp_path / "sub", tmp_path / "out", root=REPO, parts=["light"])
    output = json.loads((tmp_path / "out" / "results.json").read_text())["output"]
    assert "framework/a.cpp, framework/new.cpp" in output, output
    assert "the course's grader uses the original framework" in output, output
