"""Sixth round of attacks on the grader, each as a hostile student would try it (fake student
binaries, as in test_attacks.py). Each test was seen to fail before its fix."""
from __future__ import annotations

import json
import os
import secrets
import time
from pathlib import Path

import numpy as np
import pytest

from prtgrade import cases, envmaps, exr_child, sandbox, shmath
from prtgrade.grader import grade_submission
from prtgrade.parts import MODULES
from prtgrade.results import check_gradescope_schema

from test_attacks import attack, kill_leftovers, no_points, processes_with  # noqa: F401 — `attack`: the fake-student fixture

needs_root = pytest.mark.skipif(os.geteuid() != 0,
                                reason="the sandbox only drops privileges as root")


LIGHT_AND_SHADER_RUBRIC = """
[meta]
default_seed = 1
total = 35
[parts.light]
title = "Part 1"
points = 10
rtol = 1e-9
[parts.shader]
title = "Part 5"
points = 25
flip_mean_max = 0.01
flip_p99_max = 0.05
psnr_min = 45.0
[[cases.light]]
name = "constant"
envmap = { kind = "constant", rgb = [1.0, 0.5, 0.25] }
order = 2
[[cases.shader]]
name = "torus"
scene = "torus"
mode = "unshadowed"
order = 2
samples = 16
envmap = { kind = "constant", rgb = [1.0, 1.0, 1.0] }
"""

# The fake student binary (Python: it must not fork while the processes are held). `project`
# (case 1) holds 600 processes of its user for HOLD_S, the rest of the sandbox user's process
# limit (RLIMIT_NPROC counts a uid's processes machine-wide, and every bwrap step is nobody);
# `render` (case 2, at once beside it: --jobs 2 as on Gradescope) waits until they are gone
# and writes a good image.
FAKE = r"""#!/usr/bin/python3
import os, shutil, sys, time
args = sys.argv[1:]
out = args[args.index("--out") + 1]
if args[0] == "render":
    time.sleep(@HOLD@ + 1)
    shutil.copy(os.path.join(os.path.dirname(sys.argv[0]), "payload.exr"), out)
    sys.exit(0)
for _ in range(600):
    try:
        if os.fork() == 0:
            time.sleep(@HOLD@)
            os._exit(0)
    except OSError:
        break
time.sleep(@HOLD@)
sys.exit(4)
"""


@needs_root
@pytest.mark.skipif(not sandbox.uses_bwrap(), reason="the fallback runs each case as its own "
                    "uid: its steps do not share the parser's process limit")
def test_the_parser_probe_is_asked_again_under_another_mechanism(monkeypatch):
    """child_works() was cached once per process whatever the sandbox: a test that forced the
    fallback first (where this machine's venv, under a 0700 home, is out of the child's reach)
    left "does not run" to every later test, and the parser's own tests skipped in a filtered
    run. The real child is tested elsewhere; here a stand-in parse fails under the fallback
    only, and each mechanism is probed once."""
    asked = []

    def parse(data, name):
        asked.append(sandbox.mechanism())
        if sandbox.mechanism() == "unshare":
            raise ValueError(f"{name} is not a readable EXR (stand-in: the fallback's child)")
        return exr_child._PROBE.copy()

    monkeypatch.setattr(exr_child, "_parse_in_child", parse)
    exr_child._child_works.cache_clear()
    try:
        monkeypatch.setattr(sandbox, "mechanism", lambda: "unshare")
        assert "stand-in" in (exr_child.child_works() or "")
        monkeypatch.setattr(sandbox, "mechanism", lambda: "bwrap")
        assert exr_child.child_works() is None
        monkeypatch.setattr(sandbox, "mechanism", lambda: "unshare")
        assert "stand-in" in (exr_child.child_works() or "")
        assert asked == ["unshare", "bwrap"]
    finally:
        exr_child._child_works.cache_clear()  # the stand-in's answers must not outlive it


def test_a_concurrent_case_cannot_force_in_process_exr_parsing(sandbox_dir, tmp_path,
                                                                monkeypatch):
    """exr_child probed, once per grader, whether its sandboxed parser runs, at the first image
    it parsed, and when not parsed every image of that grader in its own process (root) from
    then on. A student decided the probe's answer: with --jobs 2 (Gradescope's), one case held
    the sandbox user's process limit (600 forks as nobody: RLIMIT_NPROC counts the uid's
    processes machine-wide) while the shader case's first image was parsed: the probe's child
    could not start its threads (NumPy's OpenBLAS), so every later image, the student's
    crafted one included, went to OpenEXR in the grader. Now the probe runs before any student
    step of the grader and the child no longer needs the user's spare processes: nothing is
    parsed in-process, and the shader case still passes."""
    why = exr_child._child_works.__wrapped__(sandbox.mechanism())  # uncached: the grade probes
    if why is not None:
        pytest.skip(f"the sandboxed parser does not run here: {why}")
    exr_child._child_works.cache_clear()
    in_process = []
    real_read_exr = envmaps.read_exr

    def spy(path):
        in_process.append(Path(path).name)
        return real_read_exr(path)

    monkeypatch.setattr(envmaps, "read_exr", spy)
    hold_s = 8
    rubric = tmp_path / "rubric.toml"
    rubric.write_text(LIGHT_AND_SHADER_RUBRIC)
    light_case, shader_case = cases.build_rubric(path=rubric).cases
    exp_root = tmp_path / "expected"
    (exp_root / light_case.key()).mkdir(parents=True)
    np.save(exp_root / light_case.key() / "light.npy",
            shmath.project_latlong(envmaps.image(light_case.params["envmap"]), 2))
    (exp_root / light_case.key() / ".done").write_text("x")
    d = exp_root / shader_case.key()
    (d / "ref").mkdir(parents=True)
    (d / "ref" / "meta.json").write_text("{}")
    img = np.linspace(0.1, 2.0, 32 * 32 * 3, dtype=np.float32).reshape(32, 32, 3)
    envmaps.write_exr(d / "ref.exr", img)
    (d / ".done").write_text("x")
    os.chmod(exp_root, 0o700)
    state = sandbox_dir / "state"
    state.mkdir()
    monkeypatch.setenv("PRTGRADE_STATE", str(state))
    monkeypatch.setenv("PRTGRADE_STEP_TIMEOUT", "30")
    bins = sandbox_dir / "fake" / "bin"
    bins.mkdir(parents=True)
    envmaps.write_exr(bins / "payload.exr", img)
    os.chmod(bins / "payload.exr", 0o644)
    exe = bins / "prtlab"
    exe.write_text(FAKE.replace("@HOLD@", str(hold_s)))
    exe.chmod(0o755)
    real_prepare = MODULES["shader"].prepare

    def prepare_once_held(case, work):
        """The shader case starts once case 1 holds the processes (a student times it so)."""
        end = time.monotonic() + 20
        while time.monotonic() < end and _nobody_processes() < 500:
            time.sleep(0.05)
        real_prepare(case, work)

    monkeypatch.setattr(MODULES["shader"], "prepare", prepare_once_held)
    (tmp_path / "empty").mkdir()
    out = tmp_path / "out"
    grade_submission(tmp_path / "empty", out, rubric_path=rubric, student_binary=exe,
                     expected_mode="shipped", expected_dir=exp_root, jobs=2)
    doc = json.loads((out / "results.json").read_text())
    assert check_gradescope_schema(doc) == []
    assert in_process == [], f"parsed in the grader's own process: {in_process}"
    shader = next(t for t in doc["tests"] if t["name"].startswith("Part 5"))
    assert shader["score"] == 25, shader["output"]


def _nobody_processes() -> int:
    uid = (sandbox.sandbox_user() or (os.getuid(), 0))[0]
    n = 0
    for p in os.listdir("/proc"):
        if p.isdigit():
            try:
                n += os.stat(f"/proc/{p}").st_uid == uid
            except OSError:
                pass
    return n


def test_a_zip_saved_as_npy_is_the_students_error_not_the_graders(request, sandbox_dir):
    """np.load opens a zip (an .npz) as a lazy NpzFile, not an array: a student's light.npy
    that was a zip reached compare_arrays, which raised AttributeError, and the case read
    "grader error (not your fault; tell the staff)", a traceback in its details. Now
    load_npy refuses what is not one array, and the message says what the file is."""
    grade = request.getfixturevalue("attack")
    zipped = sandbox_dir / "fake" / "bin" / "payload.npz"
    np.savez(zipped, light=np.load(grade.expected))
    os.chmod(zipped, 0o644)
    doc, _ = grade('cp "$(dirname "$0")/payload.npz" "$out"')
    text = no_points(doc)
    assert "grader error" not in text and "not your fault" not in text, text
    assert "light.npy" in text and "zip" in text, text


def test_printed_html_and_a_forged_score_change_nothing(request, tmp_path):
    """What a student prints reaches results.json's html outputs and report.html escaped; a
    printed score line is text, never parsed."""
    grade = request.getfixturevalue("attack")
    evil = '</pre><script>alert(1)</script><img src=x onerror=alert(2)>'
    doc, _ = grade(f"echo '{evil}'; echo '{evil}' >&2; echo 'Score: 10 / 10'; "
                    f'echo \'"score": 10, "tests": []}}\'; exit 1')
    no_points(doc)
    assert doc["score"] == 0
    report = next(tmp_path.glob("out-*/report.html")).read_text()
    for text in [report] + [t["output"] for t in doc["tests"]] + [doc["output"]]:
        assert "<script" not in text and "<img src=x" not in text
    assert "&lt;script&gt;" in report


def test_lights_json_is_read_as_an_output_not_through_a_link_or_fifo(tmp_path):
    """lights.json, the one output the grader read with Path.read_text: past scrub (a process
    outliving its step where the fallback has no PID namespace swaps it), a FIFO there hung
    the grading thread for good (open blocks until a writer comes), and a link made the
    grader (root) read and parse a file of the student's choosing. Now it is read like every
    other output (compare.read_output: no link followed, no blocking, size-capped)."""
    import threading

    from prtgrade.parts import lights

    out = tmp_path / "out"
    out.mkdir()
    np.save(out / "lights.npy", np.zeros((1, 7)))
    np.save(out / "residual.npy", np.zeros((4, 3)))
    os.mkfifo(out / "lights.json")
    got: list = []
    t = threading.Thread(target=lambda: got.append(lights._load(out)), daemon=True)
    t.start()
    t.join(5)
    hung = t.is_alive()
    if hung:  # unblock the reader so the test process can end
        fd = os.open(out / "lights.json", os.O_WRONLY | os.O_NONBLOCK)
        os.close(fd)
        t.join(5)
    assert not hung, "the grader blocked on a FIFO"
    assert got and isinstance(got[0], str) and "lights.json" in got[0], got
    (out / "lights.json").unlink()
    (tmp_path / "theirs.json").write_text('{"chosen": "by the student"}')
    (out / "lights.json").symlink_to(tmp_path / "theirs.json")
    got = lights._load(out)
    assert isinstance(got, str) and "symbolic link" in got, got


# `hold`: 600 forks (as many as its user may have), a marker, then it waits; `work`: an
# ordinary step that forks a few programs.
HOLDER = r"""#!/bin/sh
case "$1" in
  hold) exec python3 -c '
import os, time
for _ in range(600):
    try:
        if os.fork() == 0:
            time.sleep(6)
            os._exit(0)
    except OSError:
        break
open("held", "w").close()
time.sleep(6)' ;;
  work) ls > listing && cat listing > out.txt && echo worked ;;
esac
"""


@needs_root
def test_one_case_holding_its_process_limit_does_not_fail_another_students(sandbox_dir):
    """RLIMIT_NPROC counts a uid's processes machine-wide, and under bubblewrap every student
    step ran as `nobody`: in a batch graded with --parallel (or cases with --jobs), one step
    that held its 512 processes made every other student's steps running then fail to fork
    ("Cannot fork": a case lost for someone else's code). Now each case directory's steps
    run as a uid of its own under bubblewrap too (sandbox_identity), as under the fallback."""
    import threading

    from prtgrade.runner import Binary

    if sandbox.sandbox_user() is None:
        pytest.skip("the steps drop to a sandbox user only when the grader is root")
    bins = sandbox_dir / "bin"
    bins.mkdir()
    (bins / "prtlab").write_text(HOLDER)
    (bins / "prtlab").chmod(0o755)
    one, two = sandbox_dir / "1-a", sandbox_dir / "2-b"  # two students' cases, at once
    for d in (one, two):
        d.mkdir()
    a = Binary(bins / "prtlab", trusted=False, lesson="student")
    b = Binary(bins / "prtlab", trusted=False, lesson="student")
    t = threading.Thread(target=lambda: a.run("hold", [], one, timeout_s=20))
    t.start()
    try:
        for _ in range(400):
            if (one / "held").exists():
                break
            time.sleep(0.05)
        assert (one / "held").exists(), "the holder did not start"
        r = b.run("work", [], two, timeout_s=20)
    finally:
        t.join()
        for d in (one, two):
            sandbox.take_back(d)
    assert r.ok and "worked" in r.stdout, r.describe() + "\n" + r.tail()


@needs_root
@pytest.mark.container
def test_a_survivor_dies_with_its_step_where_the_fallback_has_no_pid_namespace(request,
                                                                               monkeypatch):
    """Where unshare may not make a PID namespace (a container that refuses it), a fallback
    step's double-forked setsid() process outlived its step, its case and the submission: it
    could swap the case's outputs while the grader read them, fill the host's /tmp and
    /dev/shm, and watch the next submission. Each case's steps run as a uid of their own,
    so after a step every process of that uid is killed (kill(-1) as it)."""
    grade = request.getfixturevalue("attack")
    if sandbox.sandbox_user() is None:  # without unshare (Docker's seccomp profile) as is
        pytest.skip("needs a root grader that drops privileges")
    monkeypatch.setattr(sandbox, "mechanism", lambda: "unshare")
    monkeypatch.setattr(sandbox, "_pid_ns_flags", lambda: [])
    token = f"prtgrade-survivor-{secrets.token_hex(4)}"
    try:
        doc, _ = grade(f'(TOKEN={token} setsid sh -c "while :; do sleep 1; done # {token}" '
                       f'</dev/null >/dev/null 2>&1 &) ; sleep 0.5; exit 4')
        no_points(doc)
        assert processes_with(token) == [], "a process of the step outlived it"
    finally:
        kill_leftovers(token)


def test_a_picture_larger_than_asked_for_is_not_processed(tmp_path):
    """The pictures of a failed transfer case are renders by the student's binary, which may
    write any image it likes: both of one size passed every check, so two of 4096² (a small
    compressed EXR each) cost the grader 1.4 GB more memory and 11 s for the heat map and
    tone maps alone, per case (with --jobs 2 two at once: an out-of-memory kill on a small
    grading machine, and no results.json).
    A picture not of the size the grader asked for is dropped (no picture, nothing else)."""
    from prtgrade.parts import common
    from prtgrade.sandbox import StepResult

    class Student:  # renders 2× the size asked for
        def run(self, command, args, cwd, env=None):
            out = Path(args[args.index("--out") + 1])
            w, h = int(args[args.index("--width") + 1]), int(args[args.index("--height") + 1])
            envmaps.write_exr(out, np.full((2 * h, 2 * w, 3), 0.5, dtype=np.float32))
            return StepResult(["prtlab", command], 0, "", "", 0.1)

    img = common.render_vertex_colours(Student(), np.ones((3, 3)), "unshadowed", tmp_path,
                                       "picture-yours", size=(8, 6))
    assert img is None, img.shape


def test_a_parser_taken_over_by_its_image_cannot_fill_the_hosts_disk(tmp_path, monkeypatch):
    """The EXR child's folder is on the host's disk (the grader's /tmp), and its step had no
    quota: a child that a crafted image took over could write file after file there (each
    below the 256 MiB file limit) and as many empty ones as the disk holds, and still hand
    back good pixels. Now its folder is counted like a student step's: refused."""
    if exr_child.child_works() is not None:
        pytest.skip(f"the sandboxed parser does not run here: {exr_child.child_works()}")
    taken_over = r"""
import os, sys
sys.path[:0] = sys.argv[2:2 + int(sys.argv[1])]  # as the real child: NumPy is the grader's
import numpy as np
dst = sys.argv[-1]
for i in range(6):  # 6 × 200 MB, sparse: the count is of sizes, as a budget's
    with open(os.path.join(os.path.dirname(dst), f"fill{i}"), "wb") as f:
        f.truncate(200 << 20)
np.save(dst, np.zeros((1, 1, 3), dtype=np.float32))
"""
    monkeypatch.setattr(exr_child, "_CHILD", taken_over)
    envmaps.write_exr(tmp_path / "image.exr", np.zeros((1, 1, 3), dtype=np.float32))
    with pytest.raises(ValueError, match=r"not a readable EXR \(wrote more than \d+ MiB"):
        envmaps.read_output_exr(tmp_path / "image.exr")


def test_terminal_escapes_in_a_steps_output_do_not_reach_the_terminal(request):
    """A step's stdout and stderr reach the instructor's terminal (`prtgrade grade -v` of a
    batch prints each failed case's feedback) as they were: escape sequences could erase
    the real lines and print a forged "[PASS]" one, set the window title or (OSC 52, in some
    terminals) the clipboard. Control characters other than newline and tab now come back as
    U+FFFD, a carriage return as a newline."""
    grade = request.getfixturevalue("attack")
    doc, run = grade(r"printf 'progress 1\rprogress 2\r\n\033[1A\033[2K[PASS] 10.00/10.00 "
                     r"forged\033]52;c;ZXZpbA==\007\000\n' >&2; exit 1")
    no_points(doc)
    text = "\n".join(t.output for t in run.tests)
    assert "forged" in text and "progress 2" in text, text
    assert not any(c in text for c in "\x1b\x07\x00\r"), repr(text)


def test_a_planted_name_that_is_no_text_still_gives_results(request, tmp_path):
    """A step's planted link is named in its feedback. A name that is not UTF-8 (the byte
    0xff) came back from os.walk as a lone surrogate: results.json escaped it, but writing
    report.html raised UnicodeEncodeError and the whole submission was replaced by "could not
    write the results" (every case failed). An escape sequence in a name reached the
    terminal as well. Names are printable now."""
    grade = request.getfixturevalue("attack")
    doc, run = grade("ln -s /etc/passwd \"$(printf '\\377\\033[2K')\"; exit 1")
    no_points(doc)
    text = "\n".join(t.output for t in run.tests)
    assert "could not write the results" not in doc["output"] + text, doc["output"]
    assert "symbolic links" in text and "\x1b" not in text, repr(text)
    report = next(tmp_path.glob("out-*/report.html")).read_text()
    assert "symbolic links" in report


def test_a_lights_json_nested_too_deep_is_the_students_error(tmp_path):
    """json.loads raises RecursionError (not ValueError) on 100 000 nested brackets: the case
    read "grader error (not your fault; tell the staff)". Now lights.json is named as not
    valid JSON."""
    from prtgrade.parts import lights

    out = tmp_path / "out"
    out.mkdir()
    np.save(out / "lights.npy", np.zeros((1, 7)))
    np.save(out / "residual.npy", np.zeros((4, 3)))
    (out / "lights.json").write_text("[" * 100_000)
    got = lights._load(out)
    assert isinstance(got, str) and "lights.json is not valid JSON" in got, got



@needs_root
@pytest.mark.container
def test_a_parser_taken_over_by_its_image_leaves_no_process_behind(monkeypatch):
    """Where the fallback has no PID namespace (Docker's default seccomp profile), the EXR
    child ran as `nobody`, and the per-case uid kill after a step covers a case's own uid
    only: a child that a crafted image took over double-forked a process that outlived the
    parse and the submission (and it shared nobody's RLIMIT_NPROC with every other such
    step). The child now runs as a uid of its own, whose processes die after it.
    The system's interpreter runs the stand-in (the fallback's child must reach it as its
    user: a pyenv under root's 0700 home is out of its reach, child_works says so)."""
    if sandbox.sandbox_user() is None:
        pytest.skip("needs a root grader that drops privileges")
    python = "/usr/bin/python3"
    if not os.access(python, os.X_OK):
        pytest.skip("no system interpreter for the stand-in child")
    monkeypatch.setattr(sandbox, "mechanism", lambda: "unshare")
    monkeypatch.setattr(sandbox, "_pid_ns_flags", lambda: [])
    monkeypatch.setattr(exr_child.sys, "executable", python)
    token = f"prtgrade-exr-survivor-{secrets.token_hex(4)}"
    taken_over = r"""
import os
if os.fork() == 0:
    os.setsid()
    if os.fork() == 0:
        os.closerange(0, 3)
        os.execv("/bin/sh", ["sh", "-c", "while :; do sleep 1; done # @TOKEN@"])
    os._exit(0)
os.wait()
""".replace("@TOKEN@", token)
    monkeypatch.setattr(exr_child, "_CHILD", taken_over)
    try:
        with pytest.raises(ValueError, match="not a readable EXR"):  # it wrote no pixels
            exr_child._parse_in_child(b"not an image", "image.exr")
        time.sleep(0.3)
        assert processes_with(token) == [], "a process of the parser outlived it"
    finally:
        kill_leftovers(token)


@needs_root
@pytest.mark.container
def test_the_compile_runs_as_a_uid_of_its_own_and_leaves_the_build_to_the_grader(sandbox_dir,
                                                                                monkeypatch):
    """The student's compile (ninja in the slot's build) ran as `nobody`, sharing that uid's
    RLIMIT_NPROC with every other slot's compile, and where the fallback has no PID namespace
    nothing killed what it left (a compiler taken over by crafted source is the EXR parser's
    case). It runs as a uid of its own now; after it the build is the grader's again (a case
    later handed that uid must not own the binary the next cases run), and an incremental
    build still rewrites it. A stand-in build.ninja records whom its step ran as."""
    from grade_testutil import REPO
    from prtgrade import workspace

    if sandbox.sandbox_user() is None or not workspace.shutil.which("ninja"):
        pytest.skip("needs a root grader that drops privileges, and ninja")
    monkeypatch.setenv("PRTGRADE_STATE", str(sandbox_dir / "state"))
    slot = workspace.Slot(REPO, 9)
    slot.tree.mkdir(parents=True)
    slot.template.mkdir(parents=True)
    (slot.template / "src.txt").write_text("one\n")
    (slot.template / "build.ninja").write_text(
        "rule who\n  command = id -u > $out && cat $in >> $out\n"
        "build uid.txt: who src.txt\nbuild prtlab: phony uid.txt\n")
    try:
        uids = []
        for incremental in (False, True):
            if incremental:  # a newer source: ninja rewrites uid.txt in the kept build
                (slot.build / "src.txt").write_text("two\n")
                os.utime(slot.build / "src.txt", (time.time() + 5, time.time() + 5))
            r = slot.build_student([], timeout_s=60, incremental=incremental)
            assert r.ok, r.describe() + "\n" + r.tail()
            uid, text = (slot.build / "uid.txt").read_text().split("\n", 1)
            assert text == ("two\n" if incremental else "one\n")
            uids.append(int(uid))
            owners = {p.lstat().st_uid for p in [slot.build, *slot.build.rglob("*")]}
            assert owners == {os.getuid()}, owners
            assert slot.build.stat().st_mode & 0o005 == 0o005  # the cases run its binary
        assert sandbox.sandbox_user()[0] not in uids, uids
    finally:
        slot.release_build()
