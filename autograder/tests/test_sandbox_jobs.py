"""Cases running at the same time (`--jobs`) under the fallback (unshare), which shows a step
every folder its user may enter: one case's steps must not reach another's directory."""
import os
import shutil
import stat
import tempfile
import threading
import time
from pathlib import Path

import pytest

from prtgrade import sandbox
from prtgrade.runner import Binary

# A "student binary": `hold` writes its output and stays running, `peek DIR` tries to read,
# list and write another case's directory while that one runs.
STUDENT = """#!/bin/sh
case "$1" in
  hold) echo mine > out.npy; sleep 3 ;;
  peek) cat "$2/secret.npy" && echo READ-SECRET; cat "$2/out.npy" && echo READ-OUTPUT
        ls "$2" >/dev/null && echo LISTED; echo x > "$2/planted" && echo WROTE ;;
esac
exit 0
"""


@pytest.fixture
def run_dir(monkeypatch):
    """A grader's run: a 0755 scratch directory (as grader.py makes it) holding a student
    binary under bin/ and, later, the case directories; the fallback forced."""
    if os.geteuid() != 0 or sandbox.sandbox_user() is None:
        pytest.skip("cases are apart only when the grader is root and drops privileges")
    monkeypatch.setattr(sandbox, "mechanism", lambda: "unshare")
    d = Path(tempfile.mkdtemp(prefix="prtgrade-jobs-"))
    os.chmod(d, 0o755)
    (d / "bin").mkdir()
    exe = d / "bin" / "prtlab"
    exe.write_text(STUDENT)
    exe.chmod(0o755)
    yield d
    shutil.rmtree(d, ignore_errors=True)


def test_cases_running_at_once_cannot_reach_each_other(run_dir):
    """Before: every fallback step ran as nobody and a case directory was nobody's 0755, so
    with --jobs 2 case 2 read case 1's hidden input and output and wrote into its directory
    while case 1 ran (READ-SECRET, READ-OUTPUT, LISTED, WROTE). A finished case's directory
    became root's 0700 (sandbox.take_back) but a running one stayed open."""
    student = Binary(run_dir / "bin" / "prtlab", trusted=False, lesson="student")
    one, two = run_dir / "1-one", run_dir / "2-two"
    for d in (one, two):
        d.mkdir()
    (one / "secret.npy").write_text("the hidden case's input")  # prepare(), as root
    held: dict[str, object] = {}
    t = threading.Thread(target=lambda: held.update(r=student.run("hold", [], one,
                                                                  timeout_s=20)))
    t.start()
    try:
        for _ in range(100):  # until case 1's step has written its output
            if (one / "out.npy").exists():
                break
            time.sleep(0.05)
        r = student.run("peek", [str(one)], two, timeout_s=20)
    finally:
        t.join()
    assert r.ok, r.describe() + r.tail()
    for word in ("READ-SECRET", "READ-OUTPUT", "LISTED", "WROTE"):
        assert word not in r.stdout, r.stdout + r.stderr
    assert not (one / "planted").exists()
    assert held["r"].ok and (one / "out.npy").read_text() == "mine\n"  # type: ignore[attr-defined]
    for d in (one, two):
        sandbox.take_back(d)
        st = d.stat()
        assert st.st_uid == os.getuid() and stat.S_IMODE(st.st_mode) == 0o700


@pytest.mark.skipif(os.geteuid() != 0, reason="the claims' locks live in /run (root)")
def test_identities_are_apart_across_graders_and_free_again(tmp_path, monkeypatch):
    """Two graders (two Identities, as two processes would hold) never hand out one uid at
    once; a claimed directory's subfolders share its uid; a released uid serves again; a range
    that is all held says so."""
    from prtgrade.sandbox_identity import Identities

    monkeypatch.setenv("PRTGRADE_CASE_UIDS", "64990-64991")
    a, b = Identities(), Identities()
    one, two, three = (tmp_path / n for n in ("1", "2", "3"))
    for d in (one, two, three):
        d.mkdir()
    u1, u2 = a.claim(one), b.claim(two)
    assert u1 != u2 and {u1[0], u2[0]} == {64990, 64991}
    assert a.claim(one) == u1 and a.lookup(one / "out" / "x.npy") == u1 and a.lookup(two) is None
    with pytest.raises(RuntimeError, match="no free uid"):
        a.claim(three)
    b.release(two)
    assert a.claim(three) == u2
    a.release(tmp_path)  # every claim below it
    assert a.lookup(one) is None and a.lookup(three) is None
    monkeypatch.setenv("PRTGRADE_CASE_UIDS", "nonsense")
    with pytest.raises(RuntimeError, match="PRTGRADE_CASE_UIDS"):
        a.claim(one)
