"""Attacks on the fallback as Gradescope's container gives it: Docker's default seccomp profile
refuses every namespace to a root without CAP_SYS_ADMIN, so bubblewrap cannot run, and
neither can unshare: no PID, network, mount namespace, no private /tmp, no write budget
(test_sandbox.py::test_under_dockers_default_seccomp reruns these tests that way). What is
left to the fallback: a uid per case, rlimits, seccomp and Landlock (sandbox_landlock).
Each test was seen to fail in that mode before its fix; under bubblewrap they hold anyway.
"""
from __future__ import annotations

import json
import os
import secrets
import socket
import threading
from pathlib import Path

import pytest

from prtgrade import gradescope, sandbox

from test_attacks import attack, no_points  # noqa: F401 — `attack`: the fake-student fixture

needs_root = pytest.mark.skipif(os.geteuid() != 0,
                                reason="the sandbox only drops privileges as root")


@pytest.fixture
def grade(request):
    """test_attacks' `attack`: grade(script) → (results.json document, RunResult)."""
    return request.getfixturevalue("attack")


@needs_root
@pytest.mark.container
def test_a_step_reaches_no_network(grade):
    """Without a network namespace (unshare refused) a step connected to a port of the
    grader's machine (here a listener of the test on 127.0.0.1; on Gradescope the internet:
    the hidden cases and the expected answers of the other cases could be sent away), and
    results.json's first line said "no network". socket() of any family but AF_UNIX now fails
    there (seccomp), and the line says what holds."""
    listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    listener.bind(("127.0.0.1", 0))
    listener.listen(4)
    listener.settimeout(0.2)
    port = listener.getsockname()[1]
    got: list[bytes] = []
    stop = threading.Event()

    def accept() -> None:
        while not stop.is_set():
            try:
                conn, _ = listener.accept()
            except OSError:
                continue
            got.append(conn.recv(100))
            conn.close()

    t = threading.Thread(target=accept, daemon=True)
    t.start()
    try:
        doc, run = grade(f'python3 -c "import socket; s = socket.create_connection((\'127.0.0.1\', '
                          f'{port}), timeout=3); s.sendall(b\'leaked\'); print(\'CONNECTED\')" >&2; '
                          'exit 4')
    finally:
        stop.set()
        t.join()
        listener.close()
    text = no_points(doc)
    assert got == [] and "CONNECTED" not in text, text
    first = doc["output"].splitlines()[0]
    assert first.startswith("Sandbox:"), first
    if not sandbox.uses_bwrap() and not sandbox.unshare_works():
        assert "no network socket" in first, first
    assert run.meta["network_isolated"] is True


@needs_root
@pytest.mark.container
def test_a_step_leaves_nothing_in_the_hosts_world_writable_folders(grade):
    """Without a mount namespace a step's /tmp, /var/tmp and /dev/shm were the host's: what it
    wrote there was counted by no quota (RLIMIT_FSIZE caps one file, not how many: the disk
    or, in /dev/shm, the memory filled), stayed after the submission, and a later case
    (another uid) read it back (a hidden case's input printed into a visible case's
    feedback). Writes outside its case directory are refused now (Landlock)."""
    name = f"prtgrade-attack-{secrets.token_hex(4)}"
    dirs = [d for d in ("/tmp", "/var/tmp", "/dev/shm") if os.path.isdir(d)]
    try:
        doc, _ = grade("; ".join(f'echo secret > {d}/{name} && echo WROTE-{d} >&2' for d in dirs)
                        + "; exit 4")
        text = no_points(doc)
        left = [d for d in dirs if (Path(d) / name).exists()]
        assert left == [], (left, text)
    finally:
        for d in dirs:
            (Path(d) / name).unlink(missing_ok=True)


@needs_root
@pytest.mark.container
def test_a_step_cannot_write_into_a_world_writable_results_folder(grade, sandbox_dir):
    """A results folder that the harness made writable for everyone (Gradescope's is not
    documented): a fallback step wrote results.json and a file beside it there. Only its
    case directory is writable now (Landlock); bubblewrap never showed the folder."""
    out = sandbox_dir / "results"  # on a path every uid may search
    out.mkdir()
    os.chmod(out, 0o777)
    forged = '{"score": 1000, "tests": []}'
    try:
        doc, _ = grade(f"echo '{forged}' > {out}/results.json; echo x > {out}/planted; exit 4")
    finally:
        planted = (out / "planted").exists()
        (out / "planted").unlink(missing_ok=True)
    no_points(doc)
    assert not planted
    if (out / "results.json").exists():
        assert json.loads((out / "results.json").read_text()).get("score") != 1000


def test_the_hidden_seed_is_not_on_a_command_line():
    """Without a PID namespace every process's /proc/PID/cmdline is readable by any uid: a
    step read `prtgrade grade … --hidden --seed N` off the grader's, and with the student
    release's prtgrade (cases.hidden_cases) computed every hidden case. run_autograder passes
    the seed in the environment now ($PRTGRADE_SEED: /proc/PID/environ of root's processes is
    closed to another uid)."""
    seed = 987654
    text = gradescope.scripts(hidden=True, seed=seed)["run_autograder"]
    grade = next(ln for ln in text.splitlines() if "-m prtgrade grade" in ln)
    argv_part = grade.split("timeout", 1)[1]
    assert str(seed) not in argv_part, grade
    assert f"PRTGRADE_SEED={seed}" in grade, grade


def test_the_seed_from_the_environment_is_the_grades_seed(monkeypatch):
    """grade without --seed takes $PRTGRADE_SEED (run_autograder's), --seed wins over it."""
    from prtgrade import __main__ as cli

    monkeypatch.setenv("PRTGRADE_SEED", "31337")
    assert cli.seed_argument(None) == 31337
    assert cli.seed_argument(5) == 5
    monkeypatch.delenv("PRTGRADE_SEED")
    assert cli.seed_argument(None) is None
