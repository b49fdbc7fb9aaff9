"""The grading copy's build says what it is doing (issue 13: the first `make grade` was silent
for 4 min 33 s while Slot.prepare built the framework). The configure and the build are
replaced by a three-step ninja file whose steps sleep, so the test needs no compiler."""
from __future__ import annotations

from pathlib import Path

from prtgrade import workspace

from grade_testutil import fake_build

STEP_S = 0.3
FAKE_NINJA = f"""rule slow
  command = sleep {STEP_S} && touch $out
build a.o: slow
build b.o: slow
build bin/prtlab: slow a.o b.o
build prtlab: phony bin/prtlab
"""


def test_first_build_is_announced_with_its_size_and_then_counts(tmp_path, monkeypatch):
    root = tmp_path / "repo"
    (root / "framework").mkdir(parents=True)
    (root / "CMakeLists.txt").write_text("# fake\n")
    (root / "framework" / "x.cpp").write_text("int x;\n")
    monkeypatch.setenv("PRTGRADE_STATE", str(tmp_path / "state"))
    fake_build(monkeypatch, FAKE_NINJA, jobs=1)
    monkeypatch.setattr(workspace, "HEARTBEAT_S", STEP_S / 2)
    lines: list[str] = []
    slot = workspace.Slot(root, 0)
    slot.prepare([], say=lines.append)
    assert "first time only" in lines[0], lines
    assert lines[1] == "  3 build steps, under a minute on this machine", lines
    beats = [ln for ln in lines if "still building prtlab:" in ln]
    assert beats and all("/3 build steps" in ln for ln in beats), lines
    assert lines[-1].startswith("  the grading copy is built ("), lines

    lines.clear()
    slot.prepare([], say=lines.append)  # nothing changed: nothing to build, nothing said
    assert lines == []

    (root / "framework" / "x.cpp").write_text("int x = 1;\n")
    slot = workspace.Slot(root, 0)
    slot.prepare([], say=lines.append)
    assert lines[0].startswith("rebuilding the grading copy"), lines


def test_the_students_own_files_do_not_rebuild_the_template(tmp_path, monkeypatch):
    """In a student's repository the allowlisted files are the student's work, which every
    grade writes over the template anyway. Seen as a student of a release: each grade after an
    edit said 'rebuilding the grading copy of the framework (the framework changed …)'."""
    root = tmp_path / "repo"
    (root / "framework").mkdir(parents=True)
    (root / "assignments" / "prt").mkdir(parents=True)
    (root / "CMakeLists.txt").write_text("# fake\n")
    (root / "framework" / "x.cpp").write_text("int x;\n")
    (root / "assignments" / "ALLOWLIST").write_text("# the student's files\nassignments/prt/a.cpp\n")
    lesson = root / "assignments" / "prt" / "a.cpp"
    lesson.write_text("int a;\n")
    monkeypatch.setenv("PRTGRADE_STATE", str(tmp_path / "state"))
    fake_build(monkeypatch, FAKE_NINJA, jobs=1)
    lines: list[str] = []
    workspace.Slot(root, 0).prepare([], say=lines.append)
    assert "first time only" in lines[0], lines

    lines.clear()
    lesson.write_text("int a = 1;\n")  # the student's edit: the tree follows, no rebuild
    slot = workspace.Slot(root, 0)
    slot.prepare([], say=lines.append)
    assert lines == []
    assert (slot.tree / "assignments" / "prt" / "a.cpp").read_text() == "int a = 1;\n"

    (root / "assignments" / "ALLOWLIST").write_text("assignments/prt/a.cpp\n")  # not the lesson's
    workspace.Slot(root, 0).prepare([], say=lines.append)
    assert lines and lines[0].startswith("rebuilding the grading copy"), lines


def test_estimate_uses_this_machines_build_log(tmp_path):
    build = tmp_path / "build"
    build.mkdir()
    rows = ["# ninja log v5"] + [f"{i * 1000}\t{i * 1000 + 6000}\t0\tobj{i}.o\tabc" for i in range(20)]
    (build / ".ninja_log").write_text("\n".join(rows) + "\n")
    assert workspace.step_seconds(build) == 6.0
    assert workspace.step_seconds(tmp_path / "none") is None
    cores = max(1, __import__("os").cpu_count() or 1)
    minutes = max(1, round(120 * 6.0 / cores / 60))
    assert workspace.estimate(120, tmp_path) in (f"about {minutes} min", "under a minute")


def test_a_real_build_tree_counts_its_real_steps():
    """Regression (seen in `make gradescope-check`: "2 build steps, under a minute", then
    "2/2 build steps (690 s)"): a CONFIGURE_DEPENDS glob in a CMakeLists makes every
    `ninja -n` stop at "Re-checking globbed directories... / Re-running CMake..." — two steps,
    whatever the build holds. The lesson's shaders are named instead; this keeps it so."""
    import re

    repo = Path(__file__).resolve().parents[2]
    globbing = [str(p.relative_to(repo)) for p in repo.rglob("CMakeLists.txt")
                if not {".cache", "build", "build-asan", ".venv"} & set(p.relative_to(repo).parts)
                and re.search(r"^\s*file\s*\(\s*GLOB[^)]*CONFIGURE_DEPENDS", p.read_text(), re.M)]
    assert not globbing, f"CONFIGURE_DEPENDS globs break NinjaWatch's step count: {globbing}"


GENERATOR = """import sys
n = int(open("spec.txt").read())
text = ("rule touch\\n  command = touch $out\\nrule regen\\n  command = python3 gen.py\\n"
        "  generator = 1\\nbuild build.ninja: regen spec.txt\\n")
text += "".join(f"build o{i}: touch\\n" for i in range(n))
text += "build prtlab: touch " + " ".join(f"o{i}" for i in range(n)) + "\\n"
open("build.ninja", "w").write(text)
"""


def test_a_changed_build_file_is_counted_after_it_is_regenerated(tmp_path):
    """After a framework CMakeLists.txt edit, the dry run that sizes the grading copy's build
    saw one step, the generator's ("Re-running CMake"), and said "1 build steps, under a
    minute" for a build of 138 s (seen by the student helper). A trusted watch now brings
    build.ninja up to date first and counts the steps after; an untrusted one never runs the
    generator."""
    import os
    import subprocess
    import time

    from prtgrade.release import NinjaWatch

    b = tmp_path / "build"
    b.mkdir()
    (b / "gen.py").write_text(GENERATOR)
    (b / "spec.txt").write_text("1\n")
    subprocess.run(["python3", "gen.py"], cwd=b, check=True)
    subprocess.run(["ninja", "-C", str(b), "prtlab"], check=True, capture_output=True)
    (b / "spec.txt").write_text("7\n")  # out of date: 6 new objects (o0 is built) + the link
    later = time.time() + 2
    os.utime(b / "spec.txt", (later, later))
    assert NinjaWatch(b, "prtlab").todo == 1  # the generator alone: what was reported
    assert NinjaWatch(b, "prtlab", regenerate=True).todo == 7
