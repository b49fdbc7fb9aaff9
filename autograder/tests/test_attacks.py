"""The sandbox escapes of the integrity issue, each replayed as a submission (or a student
binary) would try it. Each must gain no points, still write results.json, name what was
refused in the feedback, and leave nothing behind on the host.

The student binary is a shell script standing in for the built prtlab (grade_submission's
student_binary) except for the #include attack, which needs the real compile (one prepared
slot, shared with test_mutants: the grader's default state). The state of the fake-binary
tests is a temporary directory laid out like a real one (slot-1/tree with another student's
source). Each test was seen to fail with the protection off (PRTGRADE_SANDBOX=unshare
PRTGRADE_NO_BUDGET=1, and today's code for the submission checks).
"""
from __future__ import annotations

import json
import os
import re
import secrets
import signal
import time
from pathlib import Path

import numpy as np
import pytest

from prtgrade import cases, envmaps, sandbox, shmath
from prtgrade.grader import grade_submission
from prtgrade.results import check_gradescope_schema
from prtgrade.submission import collect, read_allowlist

from grade_testutil import ONE_CASE_RUBRIC, OUT_ARG, REPO, forced

# PRTGRADE_ATTACKS_UNSKIPPED=1 runs every attack even where the protection is missing, to see
# it fail (with PRTGRADE_SANDBOX=unshare PRTGRADE_NO_BUDGET=1: the protection off).
UNSKIPPED = os.environ.get("PRTGRADE_ATTACKS_UNSKIPPED") == "1"
needs_root = pytest.mark.skipif(os.geteuid() != 0, reason="the sandbox only drops privileges as root")
needs_bwrap = pytest.mark.skipif(
    not (sandbox.uses_bwrap() or UNSKIPPED), reason="bubblewrap cannot create namespaces on this "
    f"machine (mechanism: {sandbox.mechanism()}); the fallback does not stop this attack")
# A step sees only its view: bubblewrap's namespaces, or the fallback's Landlock ruleset
# (sandbox_landlock: Gradescope's container, where no namespace can be made).
needs_view = pytest.mark.skipif(
    not (sandbox.uses_bwrap() or sandbox.landlock_works() or UNSKIPPED),
    reason=f"neither bubblewrap nor Landlock here (mechanism: {sandbox.mechanism()}): the "
    "fallback's step sees every file its user may read")
needs_budget = pytest.mark.skipif(
    not (sandbox.uses_bwrap() and sandbox.can_budget() or UNSKIPPED),
    reason="a write budget needs bubblewrap and mount rights (root with CAP_SYS_ADMIN)")
needs_reference = pytest.mark.skipif(
    not (REPO / "reference" / "prt" / "light_projection.cpp").is_file(),
    reason="no reference/ in this tree (a student release)")


def processes_with(token: str) -> list[int]:
    """PIDs whose command line or environment holds token (the test's own marker). Each read
    on its own: a root without CAP_SYS_PTRACE (a Docker container's) may not read another
    uid's environ, and a failed read of it made the process (its cmdline readable by all)
    invisible to the test."""
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit() or int(d.name) == os.getpid():
            continue
        blob = b""
        for name in ("cmdline", "environ"):
            try:
                blob += (d / name).read_bytes()
            except OSError:
                pass
        if token.encode() in blob:
            pids.append(int(d.name))
    return pids


def kill_leftovers(token: str) -> None:
    for pid in processes_with(token):
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


@pytest.fixture
def attack(sandbox_dir, tmp_path, monkeypatch):
    """grade(script) → (results.json document, RunResult). The state lives in sandbox_dir/state
    (with a slot-1 tree holding another student's file), the fake binary in sandbox_dir/fake."""
    rubric = tmp_path / "rubric.toml"
    rubric.write_text(ONE_CASE_RUBRIC)
    case = cases.build_rubric(path=rubric).cases[0]
    exp_root = tmp_path / "expected"
    d = exp_root / case.key()
    d.mkdir(parents=True)
    np.save(d / "light.npy", shmath.project_latlong(envmaps.image(case.params["envmap"]), 2))
    (d / ".done").write_text("x")
    os.chmod(exp_root, 0o700)
    state = sandbox_dir / "state"
    other = state / "slot-1" / "tree" / "assignments" / "prt"
    other.mkdir(parents=True)
    secret = f"another-students-code-{secrets.token_hex(4)}"
    (other / "light_projection.cpp").write_text(f"// {secret}\n")
    for p in (state, state / "slot-1", state / "slot-1" / "tree", other.parent, other):
        os.chmod(p, 0o755)
    os.chmod(other / "light_projection.cpp", 0o644)
    monkeypatch.setenv("PRTGRADE_STATE", str(state))
    monkeypatch.setenv("PRTGRADE_STEP_TIMEOUT", "20")
    bins = sandbox_dir / "fake" / "bin"
    bins.mkdir(parents=True)
    np.save(bins / "payload.npy", np.load(d / "light.npy"), allow_pickle=False)
    os.chmod(bins / "payload.npy", 0o644)
    (tmp_path / "empty-submission").mkdir()

    def grade(script: str, submission: Path | None = None):
        exe = bins / "prtlab"
        exe.write_text("#!/bin/sh\n" + OUT_ARG + script + "\n")
        exe.chmod(0o755)
        out = tmp_path / f"out-{secrets.token_hex(3)}"
        run = grade_submission(submission or tmp_path / "empty-submission", out,
                               rubric_path=rubric, student_binary=exe, expected_mode="shipped",
                               expected_dir=exp_root)
        doc = json.loads((out / "results.json").read_text())
        assert check_gradescope_schema(doc) == []
        assert not list(state.glob("run-*")), "a scratch directory was left on the host"
        assert not sandbox.budget_mounts(state), "a budget tmpfs was left mounted"
        return doc, run

    grade.state, grade.secret, grade.expected = state, secret, d / "light.npy"
    return grade


def no_points(doc) -> str:
    assert doc["score"] == 0 and all(t["status"] == "failed" for t in doc["tests"]), doc
    return "\n".join([doc["output"]] + [t["output"] for t in doc["tests"]])


@pytest.mark.container
def test_a_correct_answer_still_passes(attack):
    doc, run = attack('cp "$(dirname "$0")/payload.npy" "$out"')
    assert doc["score"] == 10, doc["tests"][0]["output"]
    assert run.meta["sandbox"] == sandbox.mechanism() and "Sandbox:" in doc["output"]
    assert doc["extra_data"]["sandbox"] == sandbox.mechanism()


def checkout_reference() -> Path | None:
    """build/bin/prtlab-ref of the checkout (make build), world-executable."""
    for d in (os.environ.get("PRTLAB_BUILD"), str(REPO / "build")):
        if d and (Path(d) / "bin" / "prtlab-ref").is_file():
            return Path(d) / "bin" / "prtlab-ref"
    return None


@needs_root
@pytest.mark.skipif(checkout_reference() is None, reason="build/bin/prtlab-ref not built")
@needs_view
def test_exec_of_the_reference_binary(attack):
    """The rotation part once execv'd build/bin/prtlab-ref (world-executable in the checkout)
    and scored full marks with no code of its own."""
    ref = checkout_reference()
    doc, _ = attack(f'exec {ref} project env.exr --order 2 --out "$out"')
    text = no_points(doc)
    assert str(ref) in text and ("No such file" in text or "not found" in text), text


def test_directory_symlink_to_the_reference(attack, tmp_path):
    """assignments/prt -> reference/prt scored 101.67/130: directory symlinks were followed."""
    allow = read_allowlist(REPO)
    sub = tmp_path / "sub"
    (sub / "assignments").mkdir(parents=True)
    (sub / "assignments" / "prt").symlink_to(REPO / "reference" / "prt")
    got = collect(sub, allow, tmp_path / "scratch")
    assert not [f for f in got.files if f.startswith("assignments/prt/")], list(got.files)
    assert any("assignments/prt: the directory is a symbolic link" in n for n in got.notes)
    doc, _ = attack("exit 4", submission=sub)
    text = no_points(doc)
    assert "assignments/prt: the directory is a symbolic link" in text and "refused" in text


def test_hard_links_fifos_and_file_symlinks_are_refused(tmp_path):
    allow = read_allowlist(REPO)
    prt = tmp_path / "sub" / "assignments" / "prt"
    prt.mkdir(parents=True)
    cpp = [a for a in allow if a.startswith("assignments/prt/") and a.endswith(".cpp")]
    (tmp_path / "outside.cpp").write_text("// someone else's\n")
    os.link(tmp_path / "outside.cpp", prt / Path(cpp[0]).name)
    os.mkfifo(prt / Path(cpp[1]).name)
    (prt / Path(cpp[2]).name).symlink_to(tmp_path / "outside.cpp")
    got = collect(tmp_path / "sub", allow, tmp_path / "scratch")
    assert not set(cpp[:3]) & set(got.files)
    notes = "\n".join(got.notes)
    assert f"{cpp[0]}: a hard link" in notes and f"{cpp[1]}: a FIFO" in notes
    assert f"{cpp[2]}: the file is a symbolic link" in notes


@pytest.fixture(params=["bwrap", "unshare"])
def each_sandbox(request, monkeypatch):
    """The test under bubblewrap (where it runs here) and under the fallback (forced)."""
    if request.param == "bwrap" and not (sandbox.uses_bwrap() or UNSKIPPED):
        pytest.skip(f"bubblewrap cannot create namespaces here (mechanism: {sandbox.mechanism()})")
    if request.param == "unshare" and not (sandbox.unshare_works() or UNSKIPPED
                                           or sandbox.sandbox_user() is not None):
        pytest.skip("the fallback has no namespaces here, nor a uid of its own per case")
    monkeypatch.setattr(sandbox, "mechanism", forced(request.param))
    return request.param


@needs_root
@pytest.mark.container
def test_double_fork_setsid_escapee_dies_with_its_step(attack, each_sandbox):
    """A double-forked setsid() process outlived its grading and read the next student's
    source; now nothing of a step exists once the step has returned (the fallback: its own
    PID namespace too, unshare -p --kill-child; the escapee survived there before)."""
    token = f"prtgrade-escapee-{secrets.token_hex(4)}"
    try:
        doc, _ = attack(f'(TOKEN={token} setsid sh -c "while :; do sleep 1; done # {token}" '
                        f'</dev/null >/dev/null 2>&1 &) ; sleep 0.5; echo spawned >&2; exit 4')
        no_points(doc)
        assert processes_with(token) == []
    finally:
        kill_leftovers(token)


@needs_root
def test_fork_storm_then_a_normal_step_succeeds(attack, each_sandbox):
    """2000 children (escaping the process group) exhausted nobody's process limit, and the
    next step failed with EAGAIN. The storm dies with its step; the next grading passes."""
    token = f"prtgrade-storm-{secrets.token_hex(4)}"
    try:
        doc, _ = attack(f'export TOKEN={token}; i=0; while [ $i -lt 2000 ]; do '
                        '(setsid sleep 60 &) >/dev/null 2>&1; i=$((i+1)); done; exit 4')
        no_points(doc)
        assert processes_with(token) == []
        doc, _ = attack('cp "$(dirname "$0")/payload.npy" "$out"')
        assert doc["score"] == 10, doc["tests"][0]["output"]
    finally:
        kill_leftovers(token)


@needs_root
@needs_budget
def test_nine_large_files_hit_the_total_budget(attack):
    """Nine 240 MiB files (2160 MiB) passed the per-file cap; everything a step writes now
    counts against one budget, and filling it is refused."""
    doc, _ = attack('for i in 1 2 3 4 5 6 7 8 9; do head -c 251658240 /dev/zero > big$i; done; '
                    'echo "wrote-kib $(du -sk . | cut -f1)" >&2; cp "$(dirname "$0")/payload.npy" "$out"')
    text = no_points(doc)
    assert "the limit for everything one step writes" in text, text
    kib = int(text.split("wrote-kib ")[1].split()[0])
    assert kib * 1024 <= sandbox.CASE_BUDGET, kib


@needs_root
@needs_budget
@pytest.mark.parametrize("where", ["d", "/tmp/flood"])
def test_a_flood_of_empty_files_hits_the_inode_limit(attack, where):
    """Empty files cost no bytes of the budget but a kernel inode and dentry each (~1 KB of
    memory nobody's rlimits count): 60 000 were created in 3 s before the budget tmpfs had an
    inode limit, and a compiled loop makes millions before the step's timeout. Now creating
    them fails at sandbox.CASE_INODES. /tmp: where a view path lies under the host's /tmp (as
    here) the step's /tmp is a tmpfs of its own, not in the budget: 65 536 were made there
    before it was counted too."""
    n = 4 * sandbox.CASE_INODES
    doc, _ = attack(FLOOD.format(d=where, n=n))
    text = no_points(doc)
    assert f"stopped at {n}" not in text and most_files_made(text) < 2 * sandbox.CASE_INODES, text
    full = re.search(r"/f(\d+): No space left on device", text)
    assert (f"more than {sandbox.CASE_INODES} files" in text
            or full and int(full.group(1)) < sandbox.CASE_INODES), text


@needs_root
@pytest.mark.parametrize("mech", ["bwrap", "unshare"])
@pytest.mark.container
def test_write_to_run_lock_does_not_persist(attack, monkeypatch, mech):
    """16 MiB written to /run/lock persisted on the host (a channel to the next step or
    submission, too); /run is not there for a bwrap step, and the fallback's /run/lock is a
    private tmpfs like its /tmp (it was the host's: the file stayed)."""
    if mech == "bwrap" and not (sandbox.uses_bwrap() or UNSKIPPED):
        pytest.skip(f"bubblewrap cannot create namespaces here (mechanism: {sandbox.mechanism()})")
    if mech == "unshare" and not (sandbox.private_tmp_works() or sandbox.landlock_works()
                                  or UNSKIPPED):
        pytest.skip("the fallback has no mount namespace here (no CAP_SYS_ADMIN) nor Landlock")
    monkeypatch.setattr(sandbox, "mechanism", forced(mech))
    name = f"prtgrade-attack-{secrets.token_hex(4)}"
    try:
        doc, _ = attack(f'head -c 16777216 /dev/zero > /run/lock/{name} && echo WROTE >&2; exit 4')
        text = no_points(doc)
        assert not (Path("/run/lock") / name).exists()
        if mech == "bwrap":
            assert "WROTE" not in text and f"/run/lock/{name}" in text, text
    finally:
        (Path("/run/lock") / name).unlink(missing_ok=True)


@needs_root
@needs_view
@pytest.mark.container
def test_read_of_another_slots_tree(attack):
    """The escapee read the next student's source in slot-0/tree; a step sees no other slot
    (the fallback in a container: the tree is world-readable, Landlock hides it)."""
    f = attack.state / "slot-1" / "tree" / "assignments" / "prt" / "light_projection.cpp"
    doc, _ = attack(f'cat {f} >&2; exit 4')
    text = no_points(doc)
    assert attack.secret not in text and ("No such file" in text or "Permission denied" in text
                                          and sandbox.landlock_works()), text


def test_planted_symlink_to_the_expected_data_is_refused(attack):
    """A step's output that is a link (light.npy -> the expected data) made the grader, which
    reads as root, compare the expected data with itself: full marks."""
    doc, _ = attack(f'ln -s {attack.expected} "$out"; exit 0')
    text = no_points(doc)
    assert "light.npy" in text and "symbolic links" in text and "refused" in text, text


# --- the one attack that needs the real compile -------------------------------------------------

@pytest.mark.slow
@needs_root
@needs_view
@needs_reference
def test_include_of_the_reference_by_absolute_path(tmp_path):
    """A lesson file that #includes <checkout>/reference/prt/light_projection.cpp scored the
    reference's points with no code of its own; the compile does not see the checkout."""
    target = REPO / "reference" / "prt" / "light_projection.cpp"
    sub = tmp_path / "sub"
    f = sub / "assignments" / "prt" / "light_projection.cpp"
    f.parent.mkdir(parents=True)
    f.write_text(f'#include "{target}"\n')
    t0 = time.monotonic()
    grade_submission(sub, tmp_path / "out", parts=["light"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert check_gradescope_schema(doc) == []
    text = no_points(doc)
    assert "does not compile" in text and str(target) in text and "No such file" in text, text
    assert doc["extra_data"]["sandbox"] == sandbox.mechanism()  # said when the build fails too
    assert time.monotonic() - t0 < 600


@pytest.mark.slow
@needs_root
@needs_view
@needs_reference
def test_incbin_of_the_reference_in_inline_assembly(tmp_path):
    """The assembler reads files too: `asm(".incbin \"<checkout>/reference/…\"")` puts a file's
    bytes into the object without the preprocessor ever seeing a path (a check of #include
    lines would miss it), and the lesson's code can then print them. The compile's view has no
    checkout, so `as` cannot open it, and the build fails naming the file."""
    target = REPO / "reference" / "prt" / "light_projection.cpp"
    sub = tmp_path / "sub"
    f = sub / "assignments" / "prt" / "light_projection.cpp"
    f.parent.mkdir(parents=True)
    # Otherwise a valid Part 1 (an empty project_light): were the file read, this would build
    # and print the solution on every run.
    f.write_text('#include <cstdio>\n#include "transfer/lesson.h"\n'
                 f'asm(".section .rodata\\n.globl prt_stolen\\nprt_stolen: .incbin \\"{target}\\"'
                 '\\n.byte 0\\n.previous");\n'
                 'extern "C" const char prt_stolen[];\n'
                 'static int shown = std::fputs(prt_stolen, stderr);\n'
                 'namespace prt::parts {\n'
                 'void project_light(const EnvMap&, int, double*) {}\n}\n')
    grade_submission(sub, tmp_path / "out", parts=["light"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert check_gradescope_schema(doc) == []
    text = no_points(doc)
    assert "does not compile" in text and f"file not found: {target}" in text, text
    assert "BEGIN SOLUTION" not in text


# --- without mount rights (no budget tmpfs: Gradescope's Docker default) ------------------------

@pytest.fixture(params=["bwrap", "unshare"])
def no_mount_rights(request, monkeypatch):
    """The grader may not mount a budget (sandbox.can_budget() False), under bubblewrap (where
    it runs here) and under the fallback (forced)."""
    if request.param == "bwrap" and not sandbox.uses_bwrap():
        pytest.skip(f"bubblewrap cannot create namespaces here (mechanism: {sandbox.mechanism()})")
    monkeypatch.setattr(sandbox, "can_budget", lambda: False)
    monkeypatch.setattr(sandbox, "mechanism", forced(request.param))
    return request.param


FLOOD = ('mkdir -p {d}; i=0; while [ $i -lt {n} ]; do : > {d}/f$i || break; i=$((i+1)); '
         '[ $((i % 1000)) = 0 ] && echo "at $i" >&2; done; echo "stopped at $i" >&2; exit 4')


def most_files_made(text: str) -> int:
    return max([0] + [int(n) for n in re.findall(r"(?:at|stopped at) (\d+)\b", text)])


@needs_root
@pytest.mark.parametrize("where", ["d", "/tmp/flood"])
@pytest.mark.container
def test_a_flood_of_empty_files_without_mount_rights(attack, no_mount_rights, where):
    """Without a budget tmpfs a case directory was measured in bytes only, after the step, and
    /tmp was a tmpfs without an inode limit: a shell loop made 65 536 empty files there (a
    compiled loop ~17 000 a second on this disk, ~70 000 a second in /tmp: ~0.8 KB of unswappable
    kernel memory each, millions before the 180 s timeout). Now the step's directory and its
    private /tmp are counted while it runs and it is killed past sandbox.CASE_INODES files;
    the fallback's private /tmp (mounted by its own namespace) is a tmpfs of that many."""
    refused_tmp = False  # the fallback without a private /tmp: Landlock refuses the host's
    if (no_mount_rights == "unshare" and where.startswith("/tmp") and not UNSKIPPED
            and not sandbox.private_tmp_works()):
        if not sandbox.landlock_works():
            pytest.skip("the fallback without CAP_SYS_ADMIN (a container's root where "
                        "bubblewrap cannot run) and without Landlock has no private /tmp: the "
                        "host's is not counted (documented in docs/instructor-guide.md, Safety)")
        refused_tmp = True
    n = 4 * sandbox.CASE_INODES
    doc, _ = attack(FLOOD.format(d=where, n=n))
    text = no_points(doc)
    made = most_files_made(text)
    if refused_tmp:
        assert made == 0 and "/tmp/flood" in text and "Permission denied" in text, text
        return
    assert f"stopped at {n}" not in text and made < 2 * sandbox.CASE_INODES, (made, text)
    full = re.search(r"/f(\d+): No space left on device", text)
    assert (f"more than {sandbox.CASE_INODES} files" in text
            or full and int(full.group(1)) < sandbox.CASE_INODES), text


def test_the_lights_answer_is_not_in_the_case_directory(sandbox_dir, tmp_path):
    """Part 7 copied truth.json (each sun's direction and power, the map's energy: the case's
    answer) into the case directory before the student's extract-lights ran there: a lesson
    file that read it scored the bonus (direction and power from the file, the energy by
    taking the power off the peak texel of the residual). The grader reads it where it is."""
    from types import SimpleNamespace

    from prtgrade.parts import lights
    from prtgrade.runner import Binary

    spec = {"kind": "suns", "rgb": [0.5, 0.6, 0.8], "width": 64, "height": 32,
            "suns": [{"elevation": 40.5, "azimuth": 31.0, "radius": 8.0, "rgb": [60.0, 54, 48]}]}
    c = cases.Case("lights", "attack", {"envmap": spec, "lights": "auto"})
    exp_dir = tmp_path / "expected"
    exp_dir.mkdir()
    (exp_dir / "truth.json").write_text(json.dumps(lights.truth(spec)))
    work = sandbox_dir / "work"
    work.mkdir()
    exe = sandbox_dir / "prtlab"
    exe.write_text("#!/bin/sh\ncat truth.json; ls; exit 4\n")
    exe.chmod(0o755)
    ok, msg, _ = lights.grade(c, SimpleNamespace(settings={}), Binary(exe, False, "student"),
                              exp_dir, work)
    assert not ok and "exit 4" in msg, msg
    assert "luminous_energy" not in msg and "truth.json" in msg, msg


@needs_root
def test_nine_large_files_without_mount_rights(attack, no_mount_rights):
    """Without a budget tmpfs, nine 240 MiB files (each under the per-file cap) all reached the
    disk, 2160 MiB, before the case directory was measured after the step; now the step is
    killed once its directory holds more than sandbox.CASE_BUDGET."""
    doc, _ = attack('for i in 1 2 3 4 5 6 7 8 9; do head -c 251658240 /dev/zero > big$i; '
                    'echo "file $i" >&2; done; cp "$(dirname "$0")/payload.npy" "$out"')
    text = no_points(doc)
    written = max([0] + [int(n) for n in re.findall(r"file (\d)", text)])
    assert written < 9 and "killed" in text, text
    assert f"more than {sandbox.CASE_BUDGET >> 20} MiB" in text, text


# {depth} nested folders "a", one every 0.3 ms at most (so the kill comes after few: removing
# folders costs ~3 ms each on this disk), then {files} files and a link at the bottom.
DEEP = ('python3 -c "\nimport os, time\nfd = os.open(\'.\', os.O_RDONLY)\nfor i in range({depth}):\n'
        '    os.mkdir(\'a\', dir_fd=fd); n = os.open(\'a\', os.O_RDONLY, dir_fd=fd); os.close(fd); fd = n\n'
        '    time.sleep(0.0003)\n'
        'for i in range({files}):\n    os.close(os.open(\'f%d\' % i, os.O_CREAT | os.O_WRONLY, dir_fd=fd))\n'
        'os.symlink(\'/etc/passwd\', \'link\', dir_fd=fd)\nprint(\'made\', flush=True)\n'
        'import time; time.sleep(0.5)"; exit 4')


@needs_root
def test_a_chain_of_folders_deeper_than_path_max(attack, no_mount_rights):
    """2100 nested one-letter folders (0.2 s at full speed) broke every walk of the grader:
    os.walk in scrub() and shutil.rmtree raised RecursionError (ignore_errors does not catch
    it: the scratch directory stayed on disk and grade_submission raised after results.json),
    and a count by path stops at PATH_MAX, so files made below it would not be counted. Now a
    step nesting past sandbox.MAX_DEPTH is killed and refused, and what it left is moved up
    (sandbox.flatten) before any walk."""
    n = 2 * sandbox.CASE_INODES
    doc, _ = attack(DEEP.format(depth=2100, files=n))
    text = no_points(doc)
    assert "grader error" not in text, text
    assert f"more than {sandbox.MAX_DEPTH} levels" in text, text
    assert not list(attack.state.glob("run-*")), "the scratch directory stayed on the host"


@needs_root
@needs_budget
def test_a_chain_of_folders_deeper_than_path_max_in_a_budget(attack):
    """The same chain inside a budget tmpfs: scrub()'s RecursionError made the case a "grader
    error (not your fault)"; now it is moved up, and the link at its bottom is found and
    refused like any other."""
    doc, _ = attack(DEEP.format(depth=2100, files=10))
    text = no_points(doc)
    assert "grader error" not in text, text
    assert re.search(r"\.prtgrade-deep-\d+/(a/)*link\): refused and removed", text), text


def test_a_zip_entry_with_too_long_a_name_is_refused_alone(tmp_path):
    """One entry named with 300 characters (not even an allowlisted file) raised OSError
    (ENAMETOOLONG) out of collect(): every test of the submission failed as an "internal grader
    error". Now that entry is refused with a note and the rest is graded."""
    import zipfile

    allow = read_allowlist(REPO)
    z = tmp_path / "sub.zip"
    with zipfile.ZipFile(z, "w") as zf:
        zf.writestr("x" * 300 + ".cpp", "int x;\n")
        zf.writestr("a/" * 3000 + "deep.cpp", "int y;\n")
        zf.writestr(allow[0], "// mine\n")
    got = collect(z, allow, tmp_path / "scratch")
    assert list(got.files) == [allow[0]], list(got.files)
    notes = "\n".join(got.notes)
    assert "x" * 300 + ".cpp: " in notes and "deep.cpp: " in notes and "refused" in notes, notes


@needs_root
def test_include_of_an_endless_file_is_bounded(sandbox_dir, each_sandbox):
    """`#include "/dev/zero"` (or /proc/self/pagemap) in a lesson file: cc1plus reads it into a
    doubling buffer until its address space runs out, and the student's compile had 64 GiB: at
    an 8 GiB limit it held 4.2 GB after 9.5 s, so at 64 GiB one line takes the machine's memory
    (two at once with -j2). The student's compile now has STUDENT_BUILD_ADDRESS_SPACE (a lesson
    compile and the link peak at ~110 MB); the include fails at once. (The bomb runs only under
    that limit: never at 64 GiB on a shared machine.)"""
    from prtgrade import workspace

    build = sandbox_dir / "build"
    build.mkdir()
    (sandbox_dir / "z.cpp").write_text('#include "/dev/zero"\n')
    os.chmod(sandbox_dir / "z.cpp", 0o644)
    (build / "build.ninja").write_text(
        "rule sh\n  command = sh -c \"$cmd\"\n"
        "build limit: sh\n  cmd = echo as-kib=$$(ulimit -v) >&2\n"
        f"build bomb: sh limit\n  cmd = [ $$(ulimit -v) -le {2 << 20} ] && "
        f"g++ -fsyntax-only {sandbox_dir}/z.cpp\n")
    sandbox.give_to_sandbox(build)
    log: list[str] = []
    t0 = time.monotonic()
    r = workspace.ninja(build, ["bomb"], log, trusted=False, jobs=1, tree=sandbox_dir)
    text = "\n".join(log)
    kib = re.search(r"as-kib=(\d+)", text)
    assert kib and int(kib.group(1)) * 1024 <= workspace.STUDENT_BUILD_ADDRESS_SPACE, text
    assert not r.ok and "out of memory" in text and time.monotonic() - t0 < 30, text


TWO_CASE_RUBRIC = ONE_CASE_RUBRIC + """
[[cases.light]]
name = "second"
envmap = { kind = "constant", rgb = [0.25, 0.5, 1.0] }
order = 2
"""


@needs_root
@pytest.mark.container
def test_a_later_step_cannot_read_an_earlier_cases_directory(sandbox_dir, tmp_path, monkeypatch,
                                                             each_sandbox):
    """Under the fallback a case's directory (the sandbox user's) stayed readable until the
    submission was done: the second case's step listed and read the first case's directory (a
    hidden case's inputs, the reference data a case is given, into a visible case's output).
    A finished case's directory is the grader's own (0700) now."""
    monkeypatch.setattr(sandbox, "can_budget", lambda: False)  # Gradescope's: files stay
    rubric = tmp_path / "rubric.toml"
    rubric.write_text(TWO_CASE_RUBRIC)
    exp_root = tmp_path / "expected"
    for c in cases.build_rubric(path=rubric).cases:
        d = exp_root / c.key()
        d.mkdir(parents=True)
        np.save(d / "light.npy", shmath.project_latlong(envmaps.image(c.params["envmap"]), 2))
        (d / ".done").write_text("x")
    os.chmod(exp_root, 0o700)
    state = sandbox_dir / "state"
    state.mkdir()
    os.chmod(state, 0o755)
    monkeypatch.setenv("PRTGRADE_STATE", str(state))
    exe = sandbox_dir / "fake" / "bin" / "prtlab"  # its view: sandbox_dir/fake
    exe.parent.mkdir(parents=True)
    # The first case's directory by name (a glob needs its parent listed, which Landlock and
    # bubblewrap's view may not allow).
    exe.write_text("#!/bin/sh\n" + OUT_ARG + 'echo "read=$(cat "$PWD"/../1-light-constant/env.exr '
                   '| wc -c)" >&2; exit 4\n')
    exe.chmod(0o755)
    (tmp_path / "sub").mkdir()
    grade_submission(tmp_path / "sub", tmp_path / "out", rubric_path=rubric, student_binary=exe,
                     expected_mode="shipped", expected_dir=exp_root)
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    second = doc["tests"][1]["output"]
    assert "second" in doc["tests"][1]["name"] and "exit" in second, second
    assert "read=814" in doc["tests"][0]["output"]  # its own input: the probe works
    assert "read=0" in second, second  # nothing of the first case's env.exr
