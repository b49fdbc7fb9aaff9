"""The student release (release.py): made from a commit, nothing secret in it (the token
check), Markdown that is true in it, and (slow) it builds on its own, self-checks from the
shipped data and runs its README's `make demo` and `make test`.

Fast tests use small synthetic git repositories and the real tree's HEAD without the
expected data (release.assemble); the slow ones make one full release of the real tree."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest

from prtgrade import cases, doccheck, release, tokencheck
from prtgrade.release import ReleaseError, strip_hidden

from grade_testutil import REPO, built_binary, has_command

REF = built_binary("prtlab-ref")
needs_ref = pytest.mark.skipif(not (has_command(REF, "precompute") and has_command(REF, "render")),
                               reason="prtlab-ref with precompute/render not built yet")
# The release as a student gets it, built and run end to end (its own framework build for the
# selfcheck, then its own `make demo` and `make test`: three more builds of the framework, ~40 min
# on 2 cores without a warm ccache, and a make test inside make test). Opt-in, like the other
# soaks: `make release-check` (PRTLAB_RELEASE_E2E=1).
release_e2e = pytest.mark.skipif(os.environ.get("PRTLAB_RELEASE_E2E") != "1",
                                 reason="opt-in: make release-check (the release built and run "
                                        "end to end, ~40 min on 2 cores)")
# What the token check finds in a release of a223db1 (issue 11): solution code outside
# reference/. The lead is moving it under reference/ (or rebuilding it on the student's lesson);
# until then the real release is refused.
def git(root: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(root), "-c", "user.name=t", "-c", "user.email=t@t",
                           *args], check=True, capture_output=True, text=True).stdout


# ----------------------------------------------------------------------------------------------
# A small instructor repository

PART = """\
// part.cpp — docs/handout.md#part-1: the weighted sum.
#include "x.h"

void accumulate(const Sample* samples, int n, double* acc) {
  // BEGIN SOLUTION
  // HINT: acc_k = w Σ_i f_i g_ik
  for (int i = 0; i < n; ++i) {
    const Sample& s = samples[i];
    acc[s.bin * 3 + s.channel] += s.weight * s.value * s.basis[s.bin] * s.area;
  }
  // END SOLUTION
}
"""
CORE = "acc[s.bin * 3 + s.channel] += s.weight * s.value * s.basis[s.bin] * s.area;"
MINI = {
    "reference/prt/part.cpp": PART,
    "framework/util.cpp": "// util.cpp\nint util() { return 0; }\n",
    "README.md": "# mini\n\nSee [the handout](docs/handout.md#part-1).\n\n<!-- instructors -->\n"
                 "Instructors: [guide](docs/instructor-guide.md).\n<!-- /instructors -->\n",
    "docs/handout.md": '# Handout\n\n<a id="part-1"></a>\n## Part 1\n\nRun `make demo`.\n',
    "docs/instructor-guide.md": "# Guide\n",
    "Makefile": "demo:\n\ttrue\n",
    "autograder/src/prtgrade/shmath.py": "def project(): ...\n",
    "autograder/src/prtgrade/grader.py": "def grade():\n    from . import shmath  # inside\n",
    "autograder/tests/test_batch.py": "from prtgrade import batch, shmath\n",
    "autograder/tests/test_other.py": "from prtgrade import cases\n",
    "autograder/tests/test_release.py": "# needs the reference\n",
    "autograder/mutants/mutants.toml": "\n",
}


HIDDEN_FIXED_CASE = """
# an instructor's own hidden case: graded only with --hidden, never shipped
[[cases.light]]
name = "secret sky"
envmap = { kind = "lobes", seed = 4242, count = 2 }
order = 3
hidden = true
"""


@pytest.fixture
def mini(tmp_path) -> Path:
    root = tmp_path / "repo"
    for rel, text in MINI.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
    for rel in ("tools/make_assignments.py", "autograder/src/prtgrade/tokencheck.py"):
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO / rel, root / rel)
    rubric = (REPO / release.RUBRIC).read_text(encoding="utf-8")
    (root / release.RUBRIC).write_text(rubric + HIDDEN_FIXED_CASE, encoding="utf-8")
    subprocess.run([sys.executable, str(root / "tools/make_assignments.py"), "--root", str(root)],
                   check=True, capture_output=True)
    git(root, "init", "-q")
    git(root, "add", "-A")
    git(root, "commit", "-qm", "one")
    return root


def make(mini: Path, out: Path, **kw) -> tuple[Path, list[str]]:
    lines: list[str] = []
    release.make_release(out, mini, expected_data=False, say=lines.append, **kw)
    return out, lines


def files_of(tree: Path) -> set[str]:
    return {p.relative_to(tree).as_posix() for p in tree.rglob("*") if p.is_file()}


def test_release_of_a_commit_has_what_it_should(mini, tmp_path):
    out, lines = make(mini, tmp_path / "out")
    got = files_of(out)
    assert "assignments/prt/part.cpp" in got and "assignments/HINTS" in got
    assert not [f for f in got if f.startswith(("reference/", "autograder/mutants/"))]
    assert "docs/instructor-guide.md" not in got
    assert "autograder/src/prtgrade/shmath.py" not in got  # instructor-only module
    assert "autograder/tests/test_batch.py" not in got  # imports it at the top
    assert "autograder/tests/test_release.py" not in got
    assert {"autograder/tests/test_other.py", "autograder/src/prtgrade/grader.py"} <= got
    assert "instructors" not in (out / "README.md").read_text()
    assert doccheck.check_tree(out) == []
    rubric_text = (out / release.RUBRIC).read_text()
    rubric = tomllib.loads(rubric_text)
    assert all(p.get("hidden_cases", 0) == 0 for p in rubric["parts"].values())
    assert "secret sky" not in rubric_text and "4242" not in rubric_text  # issue 17
    assert CORE not in (out / "assignments/prt/part.cpp").read_text()
    assert [ln for ln in lines if "[" in ln and "/6]" in ln][0].startswith("[1/6] reading HEAD")
    assert any("instructor-only module" in ln and "shmath.py" in ln for ln in lines), lines


def test_untracked_files_never_ship_and_are_named(mini, tmp_path):
    """Issue 17: a solution copied into assignments/ (untracked) cannot ship."""
    (mini / "assignments/prt/solution_copy.cpp").write_text(PART)
    (mini / "docs/notes.md").write_text("scratch\n")
    out, lines = make(mini, tmp_path / "out")
    got = files_of(out)
    assert "assignments/prt/solution_copy.cpp" not in got and "docs/notes.md" not in got
    assert any("left out (untracked" in ln and "assignments/prt/solution_copy.cpp" in ln
               for ln in lines), lines
    assert any("docs/notes.md" in ln for ln in lines)


def test_uncommitted_changes_in_assignments_are_refused(mini, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "previous-release").write_text("kept")
    (mini / "assignments/prt/part.cpp").write_text("// edited, not committed\n")
    with pytest.raises(ReleaseError) as e:
        make(mini, out)
    assert "assignments/ has uncommitted changes" in str(e.value)
    assert "assignments/prt/part.cpp" in str(e.value)
    assert files_of(out) == {"previous-release"}  # a refused release leaves OUT as it was
    # elsewhere an uncommitted edit is only reported: the commit's version ships
    git(mini, "checkout", "--", "assignments/prt/part.cpp")
    (mini / "README.md").write_text("# edited\n")
    out, lines = make(mini, out)
    assert (out / "README.md").read_text().startswith("# mini")
    assert any("uncommitted change" in ln and "README.md" in ln for ln in lines)


def test_ref_names_another_commit(mini, tmp_path):
    (mini / "docs/handout.md").write_text('# Handout v2\n\n<a id="part-1"></a>\n')
    git(mini, "commit", "-qam", "two")
    (mini / "assignments/prt/part.cpp").write_text("// dirty, but not HEAD's release\n")
    out, _ = make(mini, tmp_path / "out", ref="HEAD~1")
    assert (out / "docs/handout.md").read_text().startswith("# Handout\n")
    with pytest.raises(ReleaseError, match="no such commit"):
        make(mini, tmp_path / "out2", ref="no-such-branch")


def test_a_leaking_release_is_refused_with_file_line_and_block(mini, tmp_path):
    (mini / "framework/util.cpp").write_text(f"// util.cpp\nvoid f() {{\n  {CORE}\n}}\n")
    git(mini, "commit", "-qam", "leak")
    with pytest.raises(ReleaseError) as e:
        make(mini, tmp_path / "out")
    msg = str(e.value)
    assert "framework/util.cpp:3-4: " in msg and "reference/prt/part.cpp:5 (accumulate)" in msg
    assert not (tmp_path / "out").exists()


def test_stub_comments_are_checked_unless_the_level_is_code(mini, tmp_path):
    """A code-level hint in the stub is a leak, except when the instructor chose --hints code
    (recorded in assignments/HINTS, which the release reads)."""
    ref = mini / "reference/prt/part.cpp"
    ref.write_text(ref.read_text().replace("  // HINT: acc_k", f"  // HINT-CODE: {CORE}\n"
                                                             "  // HINT: acc_k"))
    gen = [sys.executable, str(mini / "tools/make_assignments.py"), "--root", str(mini)]
    subprocess.run(gen + ["--hints", "code"], check=True, capture_output=True)
    git(mini, "commit", "-qam", "code hints")
    out, lines = make(mini, tmp_path / "out")
    assert CORE in (out / "assignments/prt/part.cpp").read_text()
    assert any("stub hints: code" in ln for ln in lines)
    # the same stub with the level file saying equations: refused
    (mini / "assignments/HINTS").write_text("equations\n")
    git(mini, "commit", "-qam", "wrong level")
    with pytest.raises(ReleaseError, match="not what its reference/ generates"):
        make(mini, tmp_path / "out2")


def test_stale_stubs_are_refused(mini, tmp_path):
    ref = mini / "reference/prt/part.cpp"
    ref.write_text(ref.read_text().replace("acc_k = w", "acc_k = w'"))
    git(mini, "commit", "-qam", "reference changed, stubs not regenerated")
    with pytest.raises(ReleaseError, match="make assignments"):
        make(mini, tmp_path / "out")


def test_a_grader_module_importing_shmath_at_the_top_is_refused(mini, tmp_path):
    (mini / "autograder/src/prtgrade/grader.py").write_text("from . import shmath\n")
    git(mini, "commit", "-qam", "top-level import")
    with pytest.raises(ReleaseError, match="grader.py imports an instructor-only module"):
        make(mini, tmp_path / "out")


def test_cli_release_exits_2_with_the_reason(mini, tmp_path):
    (mini / "assignments/prt/part.cpp").write_text("// edited\n")
    env = {**os.environ, "PRTGRADE_ROOT": str(mini)}
    r = subprocess.run([sys.executable, "-m", "prtgrade", "release", str(tmp_path / "out")],
                       env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert "release: [1/6] reading HEAD" in r.stderr and "uncommitted changes" in r.stderr


@needs_ref
def test_demo_images_are_the_references_default_scene(tmp_path):
    """Issue 13: a release ships the reference's image of the default scene in every mode, for
    `make demo` to compare with. Rendered from the release's own scene file at its camera's
    size; the modes differ (shadows, interreflection), none is one flat colour."""
    rel = tmp_path / "release"
    (rel / release.DEMO_SCENE).parent.mkdir(parents=True)
    shutil.copyfile(REPO / release.DEMO_SCENE, rel / release.DEMO_SCENE)
    lines: list[str] = []
    pngs = release.write_demo_images(REF, rel, release.Progress(lines.append))
    assert [p.name for p in pngs] == [f"{m}.png" for m in release.DEMO_MODES]
    assert sorted(p.name for p in (rel / release.DEMO_DIR).iterdir()) == sorted(p.name for p in pngs)
    cam = json.loads((rel / release.DEMO_SCENE).read_text())["camera"]
    from PIL import Image
    import numpy as np
    imgs = []
    for p in pngs:
        with Image.open(p) as im:
            assert im.size == (cam["width"], cam["height"]), p
            imgs.append(np.asarray(im.convert("RGB"), dtype=np.int32))
        assert imgs[-1].std() > 10, f"{p.name} is flat"
    assert np.abs(imgs[0] - imgs[1]).max() > 20 and np.abs(imgs[1] - imgs[2]).max() > 5


def test_progress_heartbeat_and_ninja_count(tmp_path):
    """Issue 13: the release said nothing for minutes. A long step now repeats what it is
    doing; the reference build says how many of its build steps are done."""
    lines: list[str] = []
    progress = release.Progress(lines.append)
    with progress.heartbeat(lambda: "working", every_s=0.05):
        import time
        time.sleep(0.3)
    assert len(lines) >= 3 and lines[0].startswith("      still working (")
    build = tmp_path / "build"
    build.mkdir()
    (build / "build.ninja").write_text(
        "rule touch\n  command = touch $out\n"
        "build a.o: touch\nbuild b.o: touch\nbuild prtlab-ref: touch a.o b.o\n")
    watch = release.NinjaWatch(build)
    assert watch.describe() == "building prtlab-ref: 0/3 build steps"
    subprocess.run(["ninja", "-C", str(build), "a.o"], check=True, capture_output=True)
    assert watch.describe() == "building prtlab-ref: 1/3 build steps"
    assert "first, full build" in release.NinjaWatch(tmp_path / "none").describe()


# ----------------------------------------------------------------------------------------------
# The Markdown check


def test_instructor_passages_are_stripped_and_must_balance():
    text = "a\n<!-- instructors -->\nsecret\n<!-- /instructors -->\nb\n"
    assert doccheck.strip_instructor_blocks("x.md", text) == "a\nb\n"
    for bad, line in (("<!-- instructors -->\nx\n", 1), ("x\n<!-- /instructors -->\n", 2),
                      ("<!-- instructors -->\n<!-- instructors -->\n", 2)):
        with pytest.raises(doccheck.DocError, match=f"x.md:{line}:"):
            doccheck.strip_instructor_blocks("x.md", bad)


def test_doccheck_finds_every_kind_of_dangling_reference(tmp_path):
    files = {
        "Makefile": "demo: build\n\ttrue\nbuild:\n\ttrue\n",
        "assignments/CMakeLists.txt": "prtlab_add_cli(prtlab prtlab_lesson_student)\n",
        "framework/cli/cmd_project.cpp": 'Command command_project() {\n  return {"project", "x",',
        "autograder/src/prtgrade/__main__.py": 'sub.add_parser("grade")\n',
        "docs/a.md": textwrap.dedent("""\
            # Title: the `A` doc

            [ok](b.md#second-part) [ok too](#title-the-a-doc) [web](https://example.org/x)
            [gone](c.md) [no anchor](b.md#nowhere)
            [Sloan 2002]: not a link definition after text

            [def]: ../missing/file.txt

            ```sh
            make demo && make nope      # a target that is missing
            build/bin/prtlab project x && build/bin/prtlab-ref project x
            prtlab render x; python -m prtgrade grade s && prtgrade release o
            ```
            Use `make build` and `prtlab-ref`.
            """),
        "docs/b.md": "# First\n\n## Second part\n",
    }
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    got = doccheck.check_tree(tmp_path)
    assert got == [
        "docs/a.md:4: link to c.md: c.md is not in this tree",
        "docs/a.md:4: link to b.md#nowhere: no anchor #nowhere in docs/b.md",
        "docs/a.md:7: link to ../missing/file.txt: ../missing/file.txt is not in this tree",
        "docs/a.md:10: `make nope`: no such target in the Makefile",
        "docs/a.md:11: `build/bin/prtlab-ref`: this tree builds no such executable",
        "docs/a.md:12: `prtlab render`: no such command",
        "docs/a.md:12: `prtgrade release`: no such command",
        "docs/a.md:14: `prtlab-ref`: this tree builds no such executable",
    ], "\n".join(got)


# ----------------------------------------------------------------------------------------------
# The real tree's HEAD, without the expected data (seconds)


@pytest.fixture(scope="module")
def real(tmp_path_factory):
    """HEAD of this repository unpacked and assembled as a release (steps 1–3)."""
    if not (REPO / ".git").exists():
        pytest.skip("not a git checkout")
    base = tmp_path_factory.mktemp("real-release")
    sha = release._git(REPO, "rev-parse", "HEAD").strip()
    rels = release.unpack(REPO, sha, base / "commit")
    sel = release.assemble(base / "commit", rels, base / "release")
    return base / "commit", base / "release", sel


def test_real_release_has_no_secret_paths(real):
    _, out, sel = real
    files = files_of(out)
    assert not [f for f in files if f.startswith(("reference/", "autograder/mutants/"))]
    assert "docs/instructor-guide.md" not in files
    # its "add a part / a mutant / a hint" needs reference/ and autograder/mutants/
    assert "CONTRIBUTING.md" not in files and (REPO / "CONTRIBUTING.md").exists()
    assert "autograder/src/prtgrade/shmath.py" not in files  # Part 1 and 6 in NumPy
    assert "autograder/tests/test_mutants.py" not in files
    assert "autograder/tests/test_similarity.py" not in files  # Part 1's solution as test data
    assert {"assignments/ALLOWLIST", "assignments/HINTS",
            "autograder/src/prtgrade/rubric.toml"} <= files
    assert all(r.startswith(release.EXCLUDE_PREFIXES) or r in release.TESTS_LEFT_OUT or
               r in release.INSTRUCTOR_MODULES or r.startswith("autograder/tests/")
               for r in sel.left_out), sel.left_out


def test_strip_hidden():
    text = (REPO / "autograder/src/prtgrade/rubric.toml").read_text()
    doc = tomllib.loads(strip_hidden(text))
    assert all(p.get("hidden_cases", 0) == 0 for p in doc["parts"].values())


def test_real_release_markdown_has_no_dangling_link_or_command(real):
    """Issue 13: README and assignments/README linked the instructor guide; cli.md,
    lecture-demos.md and report.md ran build/bin/prtlab-ref — none of which a release has."""
    _, out, _ = real
    assert doccheck.check_tree(out) == []


def test_real_repository_markdown_has_no_dangling_link_either():
    assert doccheck.check_tree(REPO) == []


def test_real_release_grader_imports_without_instructor_modules(real):
    """The release's own prtgrade imports every module it ships (no shmath.py in it)."""
    _, out, _ = real
    src = out / "autograder/src"
    mods = sorted(p.relative_to(src).with_suffix("").as_posix().replace("/", ".")
                  for p in (src / "prtgrade").rglob("*.py") if p.name != "__main__.py")
    code = ("import importlib, sys\n"
            f"for m in {mods!r}:\n"
            "    importlib.import_module(m.removesuffix('.__init__'))\n"
            f"assert sys.modules['prtgrade'].__file__.startswith({str(src)!r})\n"
            "assert 'prtgrade.shmath' not in sys.modules\n")
    env = {**os.environ, "PYTHONPATH": str(src)}
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr[-3000:]


def test_real_release_grader_tests_all_collect(real):
    """Every grader test the release ships imports there: test_attacks_docker.py imported its
    fixtures from test_attacks.py, which the release leaves out, and the student's `make test`
    stopped at collection (release-check on 9578c5f). A test that imports a left-out test is
    left out too (release.select)."""
    _, out, sel = real
    env = {**os.environ, "PYTHONPATH": str(out / "autograder/src")}
    r = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-p",
                        "no:cacheprovider", "autograder/tests"], cwd=out, env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    assert "autograder/tests/test_attacks_docker.py" in sel.left_out


def test_a_test_importing_a_left_out_test_is_left_out(tmp_path):
    tests = tmp_path / "autograder/tests"
    tests.mkdir(parents=True)
    (tests / "test_a.py").write_text("from prtgrade import shmath\n")
    (tests / "test_b.py").write_text("import os\nfrom test_a import fixture  # noqa\n")
    (tests / "test_c.py").write_text("import test_b\n")
    (tests / "test_d.py").write_text("def f():\n    from test_a import g\n")
    rels = [f"autograder/tests/test_{n}.py" for n in "abcd"]
    sel = release.select(tmp_path, rels)
    assert sel.files == ["autograder/tests/test_d.py"], sel.left_out  # inside a function: fine
    assert "(test_a)" in sel.left_out["autograder/tests/test_b.py"]
    assert "(test_b)" in sel.left_out["autograder/tests/test_c.py"]


def test_real_release_has_no_solution_code(real):
    """Issue 11: no file of the release other than the stubs (and their comments neither, at
    the recorded hint level) shares more than MAX_SHARED_TOKENS tokens with a SOLUTION block.
    Failed on a223db1 with 12 passages (the stability suite's lesson, the analysis projection,
    the framework's M·l and glossy matrix loop, a test's bounce, the handout's bounce call)."""
    tree, out, _ = real
    leaks = release.leaks_in(out, tokencheck.reference_blocks(tree), release.hint_level(tree))
    assert leaks == [], tokencheck.report(leaks)


# ----------------------------------------------------------------------------------------------
# One full release of the real tree (slow)


@pytest.fixture(scope="module")
def released(tmp_path_factory):
    out = tmp_path_factory.mktemp("release") / "prtlab"
    release.make_release(out, REPO)
    return out


@needs_ref
@pytest.mark.slow
def test_release_ships_public_expected_data(released):
    for c in cases.build_rubric(path=released / release.RUBRIC).cases:
        d = released / "autograder/expected" / c.key()
        assert (d / ".done").is_file(), c.name
        if c.part in ("light", "rotation"):  # the hints' arrays, computed with the reference
            assert (d / "alternatives.npz").is_file(), c.name
    assert not (released / "reference").exists()


@release_e2e
@needs_ref
@pytest.mark.slow
def test_release_builds_and_selfchecks(released, tmp_path):
    """The release's own build of the stubs, then its selfcheck from the shipped data: one
    full framework build (the expensive part of the suite)."""
    env = {**os.environ, "PRTGRADE_STATE": str(tmp_path / "state"),
           "PRTGRADE_ROOT": str(released), "PRTGRADE_EXPECTED": "shipped",
           "PYTHONPATH": str(released / "autograder/src")}
    env.pop("PRTGRADE_REF_BIN", None)
    r = subprocess.run([str(REPO / ".venv/bin/python"), "-m", "prtgrade", "selfcheck",
                        "--out", str(tmp_path / "grade")], env=env, cwd=released,
                       capture_output=True, text=True, timeout=1500)
    assert (tmp_path / "grade/results.json").is_file(), r.stdout + r.stderr
    doc = json.loads((tmp_path / "grade/results.json").read_text())
    assert doc["tests"] and doc["score"] == 0, r.stdout[-3000:]  # stubs: 0, but graded
    assert not [t for t in doc["tests"] if "grader error" in t["output"]], r.stdout[-3000:]


@release_e2e
@needs_ref
@pytest.mark.slow
def test_release_make_demo_and_make_test(released):
    """The release on its own, as a student gets it: the README's two commands in a clean
    environment (its own .venv, its own build/; the stubs warn and render black)."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PRTLAB_", "PRTGRADE_", "PYTEST", "MAKE", "MFLAGS"))}
    for target, timeout in (("demo", 1800), ("test", 2700)):
        r = subprocess.run(["make", target], cwd=released, env=env, capture_output=True,
                           text=True, timeout=timeout)
        assert r.returncode == 0, f"make {target} in the release:\n" + (r.stdout + r.stderr)[-4000:]
        if target == "demo":
            log = r.stdout + r.stderr
            for m in ("unshadowed", "shadowed", "interreflected", "skybox"):
                assert (released / "out/default" / f"{m}.png").is_file(), m
            assert "TODO not implemented" in log
            # issue 13: one warning per TODO for the whole demo, and the comparison with the
            # shipped reference images
            assert log.count("TODO not implemented: prt_shade_diffuse") == 1, log[-4000:]
            assert (released / "out/default/compare.html").is_file()
            for m in release.DEMO_MODES:
                assert f"{m}.png" in log and "FLIP mean" in log, log[-4000:]
