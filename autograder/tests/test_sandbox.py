import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from prtgrade import sandbox
from prtgrade.sandbox import Limits, run_step

from grade_testutil import forced

PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable  # nobody cannot enter /root (pyenv)


def py(code, cwd, **kw):
    return run_step([PY, "-c", code], cwd=cwd, **kw)


@pytest.mark.container
def test_ok_and_output(sandbox_dir):
    r = py("print('hello')", sandbox_dir)
    assert r.ok and r.stdout.strip() == "hello"


def test_timeout_kills_process_group(sandbox_dir):
    r = py("import subprocess,time; subprocess.Popen(['sleep','100']); time.sleep(100)", sandbox_dir,
           limits=Limits(timeout_s=1))
    assert r.timed_out and not r.ok and "timed out" in r.describe()
    assert r.seconds < 10


def test_abort_is_reported(sandbox_dir):
    r = py("import os; os.abort()", sandbox_dir)
    assert r.signal_name == "SIGABRT" and "abort" in r.describe()


@pytest.mark.container
def test_prtlab_exit_statuses_are_described(sandbox_dir):
    """docs/cli.md#exit-status: 3 internal error, 4 a TODO, 5 NaN/Inf produced."""
    said = {code: py(f"raise SystemExit({code})", sandbox_dir).describe()
            for code in (2, 3, 4, 5)}
    assert said[2] == "exit status 2"
    assert "error inside prtlab" in said[3] and "TODO" in said[4] and "NaN or Inf" in said[5]
    # an exit 3 is often the lesson's (a .at() past the end, a write past out): not "a bug"
    assert "the lesson's code" in said[3]


def test_file_size_limit(sandbox_dir):
    # a shell, not Python: Python ignores SIGXFSZ, C++ programs are killed by it
    r = run_step(["sh", "-c", "head -c 8000000 /dev/zero > big"], cwd=sandbox_dir,
                 limits=Limits(file_size=1 << 20))
    assert not r.ok and r.signal_name == "SIGXFSZ"
    assert "output limit" in r.describe()


def test_output_is_truncated(sandbox_dir):
    r = py("print('y'*1000000)", sandbox_dir, limits=Limits(keep_output=1000))
    assert r.ok and len(r.stdout) < 1200 and "truncated" in r.stdout


def test_clean_env(sandbox_dir, monkeypatch):
    monkeypatch.setenv("SECRET_TOKEN", "x")
    r = py("import os; print(sorted(os.environ))", sandbox_dir, env={"PRTLAB_CACHE": "/c"})
    assert "SECRET_TOKEN" not in r.stdout and "PRTLAB_CACHE" in r.stdout


def test_memory_limit(sandbox_dir):
    r = py("x = bytearray(3 << 30)", sandbox_dir, limits=Limits(address_space=1 << 30))
    assert not r.ok


@pytest.mark.skipif(os.geteuid() != 0, reason="privilege drop needs root")
@pytest.mark.container
def test_drops_to_nobody_and_no_network(sandbox_dir):
    tmp_path = sandbox_dir
    r = py("import os, socket\nprint(os.getuid())\n"
           "s = socket.socket()\ns.settimeout(2)\n"
           "try:\n  s.connect(('1.1.1.1', 80)); print('NET')\nexcept OSError as e: print('nonet')",
           tmp_path)
    uid = int(r.stdout.split()[0])
    assert uid == sandbox.sandbox_user()[0] != 0
    if sandbox.unshare_works():
        assert "nonet" in r.stdout


@pytest.mark.skipif(os.geteuid() != 0, reason="privilege drop needs root")
@pytest.mark.container
def test_protected_dir_is_unreadable(sandbox_dir):
    tmp_path = sandbox_dir
    secret = tmp_path / "expected"
    sandbox.protect(secret)
    (secret / "light.npy").write_text("answer")
    work = tmp_path / "work"
    work.mkdir()
    sandbox.give_to_sandbox(work)
    r = py(f"print(open({str(secret / 'light.npy')!r}).read())", work)
    # 0700 refuses it (fallback); under bubblewrap the folder is not even there
    assert not r.ok and ("Permission" in r.stderr or "No such file" in r.stderr)


@pytest.mark.skipif(os.geteuid() != 0, reason="privilege drop needs root")
@pytest.mark.container
def test_cannot_write_trusted_tree(sandbox_dir, tmp_path):
    trusted = sandbox_dir / "tree"
    trusted.mkdir()
    os.chown(trusted, 0, 0)
    r = run_step(["sh", "-c", f"echo x > {trusted}/evil"], cwd=sandbox_dir)
    assert not r.ok and not (trusted / "evil").exists()


def test_no_network_without_root_either(tmp_path, monkeypatch):
    """An ordinary-user grader (an instructor's laptop) still cuts the network where the kernel
    allows user namespaces: the step runs in another network namespace than the grader."""
    monkeypatch.setattr(sandbox, "is_root", lambda: False)
    caches = (sandbox.unshare_works, sandbox.sandbox_user, sandbox.mechanism, sandbox.can_budget)
    for c in caches:
        c.cache_clear()
    try:
        if not sandbox.unshare_works():
            pytest.skip("this kernel refuses unprivileged user namespaces "
                        "(user.max_user_namespaces = 0 or unshare missing)")
        assert sandbox.sandbox_user() is None  # no privilege drop without root
        r = run_step(["readlink", "/proc/self/ns/net"], cwd=tmp_path)
        assert r.ok, r.describe() + r.tail()
        assert r.stdout.strip() != os.readlink("/proc/self/ns/net")
        r = py("import os; print(os.getuid())", tmp_path)
        assert int(r.stdout) == os.getuid()  # mapped to itself, not to root
    finally:
        for c in caches:
            c.cache_clear()


@pytest.fixture
def fallback(monkeypatch):
    """Force the unshare/setpriv/prlimit fallback for one test."""
    monkeypatch.setattr(sandbox, "mechanism", lambda: "unshare")


def test_the_fallbacks_step_is_not_pid_1(sandbox_dir, fallback):
    """In the fallback's PID namespace the step was its PID 1, which the kernel shields from
    the signals it sends itself: abort() came back as a segmentation fault (glibc's last
    resort), an assert() failure reported as a crash. A shell is PID 1 now, the step its
    child; exit statuses pass through."""
    if not sandbox.unshare_works():
        pytest.skip("this machine refuses namespaces to the fallback too")
    r = py("import os; os.abort()", sandbox_dir)
    assert r.signal_name == "SIGABRT" and "abort" in r.describe(), r.describe() + r.tail()
    r = run_step(["sh", "-c", "exit 7"], cwd=sandbox_dir)
    assert r.returncode == 7 and r.signal_name == ""


def test_the_fallbacks_step_dies_of_sigxfsz_and_sigpipe(sandbox_dir, fallback):
    """The fallback's seccomp loader is Python, which ignores SIGPIPE and SIGXFSZ, and an
    ignored signal stays ignored across exec: a file past the size limit gave a write error
    (EFBIG) and the step went on, not "killed: ... output limit"."""
    r = run_step(["sh", "-c", "head -c 8000000 /dev/zero > big"], cwd=sandbox_dir,
                 limits=Limits(file_size=1 << 20))
    assert not r.ok and r.signal_name == "SIGXFSZ", r.describe() + r.tail()
    r = run_step(["sh", "-c", "grep SigIgn /proc/self/status"], cwd=sandbox_dir)
    ignored = int(r.stdout.split()[1], 16)
    assert not ignored & (1 << (13 - 1) | 1 << (25 - 1)), r.stdout  # SIGPIPE, SIGXFSZ


@pytest.mark.skipif(os.geteuid() != 0, reason="a private /tmp needs root (a mount namespace)")
def test_private_tmp(sandbox_dir, fallback):
    """The fallback: one submission can neither leave files in /tmp for the next nor see the
    grader's; its own folder under /tmp (cwd and absolute argv paths) stays reachable."""
    if not sandbox.private_tmp_works():
        pytest.skip("this machine refuses mount namespaces (no CAP_SYS_ADMIN)")
    import secrets
    import tempfile

    tag = secrets.token_hex(6)
    secret = Path("/tmp") / f"prtgrade-secret-{tag}"
    secret.write_text("the grader's")
    os.chmod(secret, 0o644)
    beside = Path(tempfile.mkdtemp(prefix="prtgrade-arg-", dir="/tmp"))
    (beside / "input.txt").write_text("input")
    os.chmod(beside, 0o755)
    try:
        r = run_step(["sh", "-c", f"cat {secret} 2>/dev/null && echo SEEN; "
                      f"echo left > /tmp/left-{tag}; echo left > /var/tmp/left-{tag}; "
                      f"echo out > \"$PWD/out.txt\"; cat \"$1\"", "sh",
                      str(beside / "input.txt")], cwd=sandbox_dir)
        assert r.ok, r.describe() + r.tail()
        assert "SEEN" not in r.stdout and r.stdout.strip().endswith("input")
        assert not (Path("/tmp") / f"left-{tag}").exists()
        assert not (Path("/var/tmp") / f"left-{tag}").exists()
        assert (sandbox_dir / "out.txt").read_text() == "out\n"
    finally:
        secret.unlink()
        for p in (Path("/tmp") / f"left-{tag}", Path("/var/tmp") / f"left-{tag}"):
            p.unlink(missing_ok=True)
        import shutil
        shutil.rmtree(beside, ignore_errors=True)


def test_tmp_keeps_names_only_what_the_step_uses(tmp_path):
    assert sandbox.tmp_keeps(Path("/tmp/a/b"), ["/usr/bin/x", "--out=/tmp/c/d", "rel",
                                               "/tmp/a/e"]) == ["a", "c"]
    assert sandbox.tmp_keeps(Path("/work/x"), ["/tmp"]) == []


# --- bubblewrap --------------------------------------------------------------------------------

needs_bwrap = pytest.mark.skipif(not sandbox.uses_bwrap(), reason="bubblewrap cannot create "
                                 f"namespaces here (mechanism: {sandbox.mechanism()})")


@needs_bwrap
def test_bwrap_sees_only_its_view_and_the_system(sandbox_dir, repo):
    """The repository, reference/, /run, /root and /home do not exist for a step; its view
    (read-only and writable paths at their own absolute paths) does, also under /tmp."""
    ro = sandbox_dir / "ro"
    ro.mkdir()
    (ro / "in.txt").write_text("input")
    os.chmod(ro, 0o755)
    work = sandbox_dir / "work"
    work.mkdir()
    sandbox.give_to_sandbox(work)
    probe = " ".join(f"[ -e {p} ] && echo SEEN:{p};" for p in
                     (repo, repo / "reference", "/run", "/run/lock", "/root", "/home", "/var"))
    r = run_step(["sh", "-c", f"{probe} cat {ro}/in.txt; echo; echo out > {work}/o; "
                  f"echo x > {ro}/w 2>/dev/null && echo WROTE-RO; echo $$"],
                 cwd=work, view=sandbox.View(ro=[ro], rw=[work]))
    assert r.ok, r.describe() + r.tail()
    assert "SEEN" not in r.stdout and "WROTE-RO" not in r.stdout, r.stdout
    assert "input" in r.stdout and (work / "o").read_text() == "out\n"
    assert r.stdout.split()[-1] == "2"  # PID 1 is bwrap's reaper, the step is PID 2


@needs_bwrap
def test_bwrap_timeout_takes_the_namespace_with_it(sandbox_dir):
    import secrets

    tok = secrets.token_hex(4)
    r = run_step(["sh", "-c", f"TOK={tok} setsid sleep 100 & sleep 100"], cwd=sandbox_dir,
                 limits=Limits(timeout_s=1))
    assert r.timed_out and r.seconds < 10
    left = [p for p in os.listdir("/proc") if p.isdigit() and _has(p, tok)]
    assert left == []


def _has(pid: str, tok: str) -> bool:
    try:
        return tok.encode() in Path(f"/proc/{pid}/environ").read_bytes()
    except OSError:
        return False


@needs_bwrap
@pytest.mark.skipif(not sandbox.can_budget(), reason="mounting a budget tmpfs needs root with "
                    "CAP_SYS_ADMIN")
def test_budget_counts_the_directory_and_tmp_together(tmp_path):
    """/tmp of a step in a budget directory is part of that budget: 3 MiB in /tmp and 3 MiB in
    the directory do not fit 4 MiB; the runner refuses and names it; nothing stays mounted."""
    from prtgrade.runner import run_untrusted

    base = Path("/var/tmp") if Path("/var/tmp").is_dir() else tmp_path
    work = base / f"prtgrade-budget-test-{os.getpid()}"
    try:
        with sandbox.budget(work, 4 << 20) as mounted:
            assert mounted and sandbox.is_budget(work)
            r = run_untrusted(["sh", "-c", "head -c 3145728 /dev/zero > /tmp/a; "
                               "head -c 3145728 /dev/zero > b; df -k /tmp . >&2"],
                              work, Limits(), {}, ro=[])
            assert not r.ok and "the limit for everything one step writes" in r.describe()
        assert not sandbox.is_budget(work) and not sandbox.budget_mounts(base)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def test_forcing_the_fallback(monkeypatch):
    monkeypatch.setenv("PRTGRADE_SANDBOX", "unshare")
    sandbox.mechanism.cache_clear()
    try:
        assert sandbox.mechanism() == "unshare" and "fallback" in sandbox.describe_mechanism()
        monkeypatch.setenv("PRTGRADE_SANDBOX", "nonsense")
        sandbox.mechanism.cache_clear()
        with pytest.raises(RuntimeError, match="expected one of"):
            sandbox.mechanism()
    finally:
        monkeypatch.delenv("PRTGRADE_SANDBOX")
        sandbox.mechanism.cache_clear()


def test_scrub_removes_links_and_special_files(tmp_path):
    (tmp_path / "ok.npy").write_text("x")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "link").symlink_to("/etc/passwd")
    (tmp_path / "dirlink").symlink_to(tmp_path / "sub")
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "a").write_text("y")
    os.link(tmp_path / "a", tmp_path / "b")
    removed = sandbox.scrub(tmp_path)
    # one of the two names of the hard-linked file goes (which one: directory order)
    assert len([n for n in removed if n in ("a", "b")]) == 1
    assert [n for n in removed if n not in ("a", "b")] == ["dirlink", "fifo", "sub/link"]
    assert (tmp_path / "ok.npy").is_file()


def _sysv_ids(kind: str) -> set[str]:
    """Ids of the host's SysV IPC objects (kind: shm, sem, msg) from /proc/sysvipc."""
    lines = Path(f"/proc/sysvipc/{kind}").read_text().splitlines()[1:]
    return {ln.split()[1] for ln in lines if ln.split()}


@pytest.mark.skipif(not shutil.which("ipcmk"), reason="ipcmk (util-linux) missing")
@pytest.mark.parametrize("mech", ["bwrap", "unshare"])
@pytest.mark.container
def test_sysv_ipc_objects_die_with_the_step(sandbox_dir, monkeypatch, mech):
    """A SysV shared memory segment outlives the process that made it (until IPC_RMID): the
    fallback's step made one of 1 GiB that stayed on the host after the step (memory up to
    kernel.shmall once touched, a channel to the next step). Each step has its own IPC
    namespace now, under the fallback too; where the fallback can make none (Docker's default
    seccomp profile), its seccomp filter refuses them."""
    if mech == "bwrap" and not sandbox.uses_bwrap():
        pytest.skip(f"bubblewrap cannot create namespaces here (mechanism: {sandbox.mechanism()})")
    bare = mech == "unshare" and not sandbox.unshare_works()  # Docker's seccomp profile
    if bare and sandbox.step_filter(bare=True) is None:
        pytest.skip("this machine refuses namespaces to the fallback too, and seccomp")
    monkeypatch.setattr(sandbox, "mechanism", forced(mech))
    before = {k: _sysv_ids(k) for k in ("shm", "sem", "msg")}
    r = run_step(["sh", "-c", "ipcmk -M 1073741824 && ipcmk -S 1 && ipcmk -Q"], cwd=sandbox_dir)
    try:
        # Without an IPC namespace (the bare fallback) making them fails (seccomp): the
        # segment stayed on the host before.
        assert r.ok != bare, r.describe() + r.tail()
        for k in before:
            assert _sysv_ids(k) == before[k], (k, r.stdout)
    finally:
        for k, flag in (("shm", "-m"), ("sem", "-s"), ("msg", "-q")):
            for i in _sysv_ids(k) - before[k]:
                subprocess.run(["ipcrm", flag, i], check=False)


NEST_TMPFS = ('unshare -Urm sh -c "mount -t tmpfs x /tmp && head -c 104857600 /dev/zero > '
              '/tmp/f && echo MOUNTED-AND-WROTE"; echo "rc=$?"')


@pytest.mark.parametrize("mech", ["bwrap", "unshare"])
@pytest.mark.container
def test_a_step_cannot_make_a_user_namespace(sandbox_dir, monkeypatch, mech):
    """`unshare -Urm` gave a step (as nobody, with a budget) its own user and mount namespace,
    where it mounted a tmpfs of half the machine's RAM and 3 million inodes outside every
    budget and count: 573 MB and 30 000 files written in it, under bubblewrap and the
    fallback alike. A seccomp filter (sandbox.no_userns_filter) now refuses CLONE_NEWUSER;
    threads and fork still work."""
    import platform

    if platform.machine() not in ("x86_64", "aarch64"):
        pytest.skip("no seccomp filter for this architecture")
    if mech == "bwrap" and not sandbox.uses_bwrap():
        pytest.skip(f"bubblewrap cannot create namespaces here (mechanism: {sandbox.mechanism()})")
    monkeypatch.setattr(sandbox, "mechanism", forced(mech))
    r = run_step(["sh", "-c", NEST_TMPFS + "; /usr/bin/python3 -c 'import threading, os; "
                  "t = threading.Thread(target=print, args=(\"thread-ok\",)); t.start(); t.join(); "
                  "os.waitpid(os.fork() or os._exit(0), 0) if False else print(\"fork-ok\" if "
                  "os.fork() == 0 else \"\", end=\"\")'"], cwd=sandbox_dir)
    assert "MOUNTED-AND-WROTE" not in r.stdout, r.stdout + r.stderr
    assert "rc=1" in r.stdout and "thread-ok" in r.stdout and "fork-ok" in r.stdout, r.stdout + r.stderr


def test_the_quota_counts_at_once_when_the_disk_says_it_may_be_over(tmp_path, monkeypatch):
    """Counted every WATCH_S only, a compiled loop of empty files left 18 900-24 400 of them
    for a limit of 16 384 before the kill (a walk of 16 000 files with a stat each took
    290 ms). The gauge (a statvfs every POLL_S) starts a count as soon as the growth of the
    directory's file system could pass the quota: here at once, with WATCH_S and BYTES_S an
    hour away. (With the gauge blind, fs_used None, this check counts nothing: seen to fail.)"""
    from prtgrade import sandbox_quota

    if sandbox_quota.fs_used([tmp_path]) is None:
        pytest.skip("this file system counts no inodes (statvfs f_files = 0)")
    monkeypatch.setattr(sandbox_quota, "WATCH_S", 3600.0)
    monkeypatch.setattr(sandbox_quota, "BYTES_S", 3600.0)
    gauge = sandbox_quota.Gauge(sandbox.Quota([tmp_path], files=100), None)
    assert gauge.check() == ""  # the first poll counts: empty
    for i in range(150):
        (tmp_path / f"f{i}").touch()
    assert "created more than 100 files" in gauge.check()
    gauge = sandbox_quota.Gauge(sandbox.Quota([tmp_path], files=1000), None)
    assert gauge.check() == ""  # 150 files: within the quota, whatever the gauge said


# Docker's default capabilities (moby, oci/caps/defaults.go): a container's root has no
# CAP_SYS_ADMIN (so no mount, no bwrap as root: the sandbox is bwrap-userns) and no
# CAP_SYS_PTRACE (so it cannot look into a step's /proc/PID/root).
DOCKER_CAPS = ("chown", "dac_override", "fowner", "fsetid", "kill", "setgid", "setuid", "setpcap",
               "net_bind_service", "net_raw", "sys_chroot", "mknod", "audit_write", "setfcap")
AS_A_CONTAINERS_ROOT = ["setpriv", "--bounding-set=-all," + ",".join("+" + c for c in DOCKER_CAPS),
                        "--inh-caps=-all", "--"]


@pytest.mark.skipif(not shutil.which("setpriv"), reason="setpriv (util-linux) missing")
def _shipped(here: Path, *names: str) -> list[str]:
    """The test files of names that are here: a student release leaves the attack files out
    (they import instructor-only modules), and pytest stops at a path that is not there."""
    return [str(here / n) for n in names if (here / n).is_file()]


def test_as_a_containers_root():
    """The tests marked `container` once more, as a Docker container's root: run as a full
    root (bwrap), they never saw bwrap-userns, the mechanism of a container's grader. As such
    a root, 12 of test_sandbox.py/test_attacks.py failed: each forced a literal "bwrap" (which
    needs CAP_SYS_ADMIN) or gave the step a folder nobody cannot reach; and a flood of empty
    files in the step's /tmp went uncounted (65 536 made: without CAP_SYS_PTRACE the grader
    cannot statvfs the step's private tmpfs; it is a folder of the counted directory now)."""
    if os.geteuid() != 0 or sandbox.mechanism() != "bwrap":
        pytest.skip(f"needs a full root grader to simulate a container's root (mechanism here: "
                    f"{sandbox.mechanism()}; as a container's root these tests run directly)")
    probe = subprocess.run(AS_A_CONTAINERS_ROOT + [sys.executable, "-c", "from prtgrade import "
                           "sandbox; print(sandbox.mechanism(), sandbox.can_budget(), "
                           "sandbox.private_tmp_visible())"],
                           capture_output=True, text=True, timeout=60)
    if probe.stdout.split()[:2] != ["bwrap-userns", "False"]:
        pytest.skip(f"a container's root gets no bwrap-userns here: {probe.stdout}{probe.stderr}"
                    " (user namespaces refused?)")
    assert probe.stdout.split()[2] == "False", probe.stdout  # no CAP_SYS_PTRACE: counted_tmp
    here = Path(__file__).parent
    r = subprocess.run(AS_A_CONTAINERS_ROOT + [
        sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "container",
        "-k", "not unshare", *_shipped(here, "test_sandbox.py", "test_attacks.py",
                                       "test_attacks_docker.py")],
        capture_output=True, text=True, timeout=600, cwd=here.parents[1])
    tail = (r.stdout + r.stderr)[-6000:]
    assert r.returncode == 0 and " passed" in r.stdout and "skipped" not in r.stdout, tail


SIMULATED_PROFILE_PROBE = r"""
import ctypes, errno, os, threading
libc = ctypes.CDLL(None, use_errno=True)
def err(nr, *args):
    r = libc.syscall(nr, *args)
    return 0 if r >= 0 else ctypes.get_errno()
t = threading.Thread(target=lambda: None); t.start(); t.join()
pid = os.fork()
if pid == 0:
    os._exit(7)
print("fork", os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1]))
print("unshare", err(272, ctypes.c_ulong(0x10000000)))  # CLONE_NEWUSER
print("setns", err(308, -1, 0), "keyctl", err(250, 0), "bpf", err(321, 0, None, 0))
print("clone3", err(435, None, ctypes.c_size_t(0)))
print("umount2", err(166, b"/", 0))  # as a full root EBUSY or EINVAL
"""


def test_the_simulated_docker_profile_refuses_what_docker_does():
    """docker_seccomp's filter, against Docker's documented default: threads and fork work;
    unshare, setns, keyctl, bpf and umount2 fail with EPERM, clone3 with ENOSYS (so that glibc
    falls back to clone). Unfiltered, a full root got 0, EBADF, EINVAL... there."""
    from docker_seccomp import loader_prefix

    prefix = loader_prefix(sys.executable)
    if prefix is None or os.geteuid() != 0:
        pytest.skip("the simulated profile is x86_64's, loaded as root")
    r = subprocess.run(prefix + [sys.executable, "-I", "-c", SIMULATED_PROFILE_PROBE],
                       capture_output=True, text=True, timeout=60)
    import errno

    got = dict(zip(r.stdout.split()[::2], map(int, r.stdout.split()[1::2])))
    assert got == {"fork": 7, "unshare": errno.EPERM, "setns": errno.EPERM,
                   "keyctl": errno.EPERM, "bpf": errno.EPERM, "clone3": errno.ENOSYS,
                   "umount2": errno.EPERM}, r.stdout + r.stderr


@pytest.mark.skipif(not shutil.which("setpriv"), reason="setpriv (util-linux) missing")
def test_under_dockers_default_seccomp():
    """The tests marked `container` once more, as a Docker container's root under Docker's
    default seccomp profile too (docker_seccomp.py: no namespace without CAP_SYS_ADMIN), which
    is what Gradescope's containers most likely run: there bwrap and unshare both fail, the
    fallback grades with none of its namespaces, and test_as_a_containers_root never saw it.
    In that mode a step reached the network, wrote the host's /tmp, /var/tmp and /dev/shm
    (uncounted, kept, read by the next case), read the state's other folders, and
    results.json's first line said "no network" (test_attacks_docker.py). Tests of bubblewrap
    alone skip there; nothing may fail."""
    from docker_seccomp import loader_prefix

    if os.geteuid() != 0 or not sandbox.is_root():
        pytest.skip("needs a root grader to simulate a container's root")
    prefix = loader_prefix(sys.executable)
    if prefix is None:
        pytest.skip("the simulated profile has syscall numbers for x86_64 only")
    docker = prefix + AS_A_CONTAINERS_ROOT
    probe = subprocess.run(docker + [sys.executable, "-c", "from prtgrade import sandbox; "
                           "print(sandbox.mechanism(), sandbox.unshare_works(), "
                           "sandbox.landlock_works()); print(sandbox.describe_mechanism())"],
                           capture_output=True, text=True, timeout=120)
    words = probe.stdout.split()
    if probe.returncode != 0 or words[:2] != ["unshare", "False"]:
        pytest.skip(f"the simulated profile did not leave the bare fallback: {probe.stdout}"
                    f"{probe.stderr}")
    here = Path(__file__).parent
    r = subprocess.run(docker + [
        sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "container", "-rs",
        *_shipped(here, "test_sandbox.py", "test_attacks.py", "test_attacks_docker.py",
                  "test_attacks6.py")],
        capture_output=True, text=True, timeout=600, cwd=here.parents[1])
    tail = (r.stdout + r.stderr)[-6000:]
    assert r.returncode == 0 and " passed" in r.stdout and "failed" not in r.stdout, tail
    if words[2] == "True":  # Landlock: only bubblewrap's own mechanics may skip
        skips = [ln for ln in r.stdout.splitlines() if ln.startswith("SKIPPED")]
        assert all("bubblewrap" in ln or "bwrap-userns" in ln for ln in skips), tail


def test_a_tmp_the_grader_cannot_see_into_is_counted(sandbox_dir, monkeypatch):
    """Where the grader cannot statvfs a step's private tmpfs (no CAP_SYS_ADMIN's budget and
    no CAP_SYS_PTRACE: a Docker root), the step's /tmp is a folder of its counted directory:
    300 files made in /tmp pass a quota of 100 and are refused; the folder is gone after.
    (Uncounted, a shell loop made 65 536 there.)"""
    if not sandbox.uses_bwrap():
        pytest.skip(f"bubblewrap cannot create namespaces here (mechanism: {sandbox.mechanism()})")
    from prtgrade import sandbox_quota

    monkeypatch.setattr(sandbox_quota, "private_tmp_usage", lambda pid: (0, 0))  # blind, as there
    monkeypatch.setattr(sandbox, "private_tmp_visible", lambda: False)
    quota = sandbox.Quota([sandbox_dir], files=100)
    r = run_step(["sh", "-c", "i=0; while [ $i -lt 300 ]; do : > /tmp/f$i; i=$((i+1)); done; "
                  "sleep 2; ls /tmp | wc -l"], cwd=sandbox_dir, quota=quota)
    assert "created more than 100 files" in r.refused, r.describe() + r.tail()
    assert not (sandbox_dir / sandbox.TMP_NAME).exists()
    r = run_step(["sh", "-c", "echo x > /tmp/a && cat /tmp/a"], cwd=sandbox_dir, quota=quota)
    assert r.ok and r.stdout.strip() == "x", r.describe() + r.tail()


@pytest.mark.container
def test_a_view_the_step_cannot_reach_is_the_graders_fault(tmp_path):
    """Under bwrap-userns as root (a container) the step binds its view as its own user: with
    the case under a folder that user may not search (pytest's 0700 /tmp/pytest-of-root, a
    checkout in /root), bwrap said "Can't find source path …: Permission denied" and exited 1:
    read as the student's exit status, every step of every student failed. It is a
    ViewUnreachable (a grader error: not your fault) naming the folder now."""
    if os.geteuid() != 0 or sandbox.mechanism() != "bwrap-userns":
        pytest.skip(f"only bwrap-userns as root binds as the step's user (here: "
                    f"{sandbox.mechanism()}; test_as_a_containers_root runs it as such a root)")
    work = tmp_path / "case"
    work.mkdir()
    sandbox.give_to_sandbox(work)
    locked = next(p for p in reversed(work.parents) if p.stat().st_mode & 0o001 == 0)
    with pytest.raises(sandbox.ViewUnreachable, match=f"cannot reach {work}: {locked} "):
        py("print('hello')", work)


HOLD_DELETED = r"""
import os, time
held = []
for i in range(4):  # 4 × 200 MiB, each below the 256 MiB file limit; sparse: sizes count
    f = open(f"held{i}", "wb")
    f.truncate(200 << 20)
    os.unlink(f"held{i}")
    held.append(f)
print("HELD", flush=True)
time.sleep(4)
"""


@pytest.mark.parametrize("mech", ["bwrap", "unshare"])
@pytest.mark.container
def test_files_a_step_deleted_but_holds_open_count_against_its_quota(sandbox_dir, monkeypatch,
                                                                     mech):
    """Where no budget tmpfs holds a step's writes, the quota walks its directories: a file
    it unlinked while holding it open is in no directory, and four of 200 MiB went 800 MiB
    past the 512 MiB quota in one step (the disk's growth alone never refuses: others write
    there too). The gauge counts the bytes of such files that the step's processes hold open
    on the counted file systems too (/proc/PID/fd, read as the step's uid: a Docker root has
    no CAP_SYS_PTRACE over another uid)."""
    if mech == "bwrap" and not sandbox.uses_bwrap():
        pytest.skip(f"bubblewrap cannot create namespaces here (mechanism: {sandbox.mechanism()})")
    monkeypatch.setattr(sandbox, "mechanism", forced(mech))
    quota = sandbox.Quota([sandbox_dir], nbytes=512 << 20)
    r = run_step(["/usr/bin/python3", "-c", HOLD_DELETED], cwd=sandbox_dir,
                 limits=Limits(timeout_s=30), quota=quota)
    assert "wrote more than 512 MiB" in r.refused, r.describe() + r.tail()
    r = run_step(["/usr/bin/python3", "-c", HOLD_DELETED.replace("range(4)", "range(2)")],
                 cwd=sandbox_dir, limits=Limits(timeout_s=30), quota=quota)
    assert r.ok and "HELD" in r.stdout, r.describe() + r.tail()  # 400 MiB: within it


def test_held_deleted_files_of_a_graders_own_user_step_count_by_its_session(tmp_path):
    """Where the steps run as the grader's own user (no root: an instructor's laptop) the
    gauge cannot tell a step's processes by their uid: it counts those of the step's session
    (run_step starts each in its own), and no other process's files."""
    from prtgrade import sandbox_quota

    code = (f"import os, sys, time; f = open({str(tmp_path / 'x')!r}, 'wb'); "
            "f.truncate(3 << 20); os.unlink(f.name); print('HELD', flush=True); time.sleep(20)")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         start_new_session=True)
    try:
        assert p.stdout is not None and p.stdout.readline().strip() == b"HELD"
        assert sandbox_quota.held_deleted_bytes([tmp_path], None, {p.pid}) == 3 << 20
        assert sandbox_quota.held_deleted_bytes([tmp_path], None, {os.getsid(0)}) == 0
    finally:
        p.kill()
        p.wait()
