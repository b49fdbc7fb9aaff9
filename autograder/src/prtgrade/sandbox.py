"""Run untrusted programs (the student's build and binary) as limited subprocesses.

Every student step (the compile included) runs under one of three mechanisms, chosen once per
grader process (`mechanism()`, recorded in results.json's output and the report's run meta):

  bwrap         bubblewrap run by a root grader: the namespaces are made with root's
                capabilities, then setpriv drops to `nobody` inside (capabilities, bounding
                set and new privileges gone) before the step's own program starts;
  bwrap-userns  bubblewrap in an unprivileged user namespace: as `nobody` (setpriv first) when
                the grader is root without CAP_SYS_ADMIN (a container), as the grader's own
                user otherwise (an instructor's laptop); bwrap then binds as that user, so
                the view must be reachable by it (the state directory is 0755);
  unshare       the fallback where bwrap cannot run: `unshare -n -i -p` (+ a private /tmp,
                /var/tmp, /dev/shm, /run/lock with `-m` as root), setpriv to nobody as
                root, prlimit. The step then sees the whole file system its user may read;
                in its own PID namespace nothing outlives it (a setsid() daemon included),
                where unshare may make one (else a setsid() process escapes the group kill).
                Where no namespace can be made (Docker's default seccomp profile: Gradescope)
                a Landlock ruleset gives it bubblewrap's view instead (sandbox_landlock), and
                seccomp refuses it sockets but AF_UNIX and SysV IPC (no_userns_filter(bare)).

What a step gets under bwrap (docs/instructor-guide.md, "Safety"):
  * its own PID, mount, network, IPC and UTS namespaces (cgroup where the kernel allows);
    bwrap's PID 1 reaps every orphan, and when the step's program exits PID 1 exits and the
    kernel kills everything left in the namespace (a double-forked setsid() daemon included);
    --die-with-parent does the same if the grader dies;
  * a read-only root made of /usr (+ the /bin, /lib… links), a few /etc files (the loader
    cache, alternatives: the compiler and the Vulkan ICD files are under /usr), a fresh /proc
    and a minimal /dev; then only the View: the paths it may read (its slot's tree and build)
    and write (its case directory, or the build for the compile), bound at the SAME absolute
    paths (CMake bakes them into the build). Nothing else exists for it: not the repository,
    not reference/, not the expected data, not another slot, not the reference binary, not
    /run or /run/lock;
  * a total byte budget for everything it writes: where the grader may mount (root with
    CAP_SYS_ADMIN) its writable directory is a tmpfs of that size and of CASE_INODES files
    (`budget()`), and its /tmp
    is a folder inside it (a private tmpfs of Limits.tmp_bytes instead when a view path lies
    under the host's /tmp); without mount rights /tmp is such a private tmpfs, and it and the
    case directory are counted while the step runs (Quota, every WATCH_S: killed once past
    CASE_INODES files or CASE_BUDGET bytes) and once more after it (runner.run_untrusted);
    a grader that cannot see into the step's namespace to count that tmpfs (a Docker root:
    no CAP_SYS_PTRACE, private_tmp_visible) gives it a /tmp inside the case directory
    instead (counted_tmp);
  * a seccomp filter (no_userns_filter, the fallback too): no new user namespace, so no
    mount of its own (a tmpfs of half the RAM outside every budget, before);
  * rlimits (prlimit): RLIMIT_AS, RLIMIT_FSIZE (largest file, stdout/stderr included),
    RLIMIT_NPROC when it runs as nobody (that uid's processes machine-wide), no core files;
  * a clean environment (only what the step lists, plus PATH/HOME/LANG) and a wall-clock
    timeout; on expiry bwrap is killed and the namespace with it.
Captured output is truncated to Limits.keep_output bytes for the report.
"nobody" above: a case's steps run as a uid of that case's own (sandbox_identity), under every
mechanism where the grader drops privileges, and so do the student's compile and each EXR parse
(a uid of their own for as long as they run); nobody only owns a budget tmpfs until a step's
folder is given to its uid.

This module chooses the mechanism and runs a step (run_step); beside it, one concept each:
  sandbox_budget     the budget tmpfs's mount mechanics (mount, find, release);
  sandbox_quota      the write quota counted while a step runs where no budget tmpfs holds it;
  sandbox_leftovers  what a step left, made safe to walk and read (flatten, scrub);
  seccomp            the no-user-namespace filter and the fallback's loader for it;
  sandbox_landlock   the fallback's view as a Landlock ruleset (applied by that loader);
  sandbox_identity   the fallback's per-case uids: cases running at once kept apart.
Their public names are importable from here too.
"""
from __future__ import annotations

import dataclasses
import json
import os
import pwd
import re
import resource
import select
import shutil
import signal
import subprocess
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from . import sandbox_budget, sandbox_landlock, seccomp
from .sandbox_budget import (budget_exhausted as budget_exhausted,
                             budget_mounts as budget_mounts, is_budget as is_budget,
                             release_stale_budgets as release_stale_budgets)
from .sandbox_identity import IDENTITIES
from .sandbox_leftovers import dir_size as dir_size, flatten as flatten, scrub as scrub
from .sandbox_quota import (CASE_BUDGET as CASE_BUDGET, CASE_INODES as CASE_INODES,
                            MAX_DEPTH as MAX_DEPTH, MAX_REL_PATH as MAX_REL_PATH,
                            WATCH_S as WATCH_S, Quota as Quota,
                            private_tmp_usage as private_tmp_usage,
                            quota_exceeded as quota_exceeded, tree_usage as tree_usage,
                            wait_watched)
from .seccomp import no_userns_filter as no_userns_filter

MiB = 1 << 20
GiB = 1 << 30

MECHANISMS = ("bwrap", "bwrap-userns", "unshare")
# /etc entries a step may need: the dynamic loader's cache, Debian's alternatives (c++ → g++),
# Vulkan and Mesa configuration (lavapipe), and ccache's configuration for the compile.
ETC_ENTRIES = ("ld.so.cache", "ld.so.conf", "ld.so.conf.d", "alternatives", "vulkan", "drirc",
               "ccache.conf", "localtime", "nsswitch.conf", "passwd", "group")
TMP_NAME = ".prtgrade-tmp"
_SYSTEM_TOP = {"usr", "bin", "sbin", "lib", "lib32", "lib64", "libx32", "etc", "sys", "proc", "dev"}  # the step's /tmp inside a budget directory


@dataclass
class Limits:
    timeout_s: float = 120.0
    address_space: int = 8 * GiB  # lavapipe + embree + TBB reserve a lot of virtual memory
    file_size: int = 256 * MiB  # any single file, stdout included
    nproc: int = 512  # threads of the unprivileged user, all its processes together
    keep_output: int = 16 * 1024
    tmp_bytes: int = 256 * MiB  # a private /tmp's size when no budget directory holds it


@dataclass
class View:
    """What a bwrap step sees besides the system: host paths bound at the same absolute paths,
    read-only (`ro`) or writable (`rw`). `tmp`: a host directory (inside a budget, or inside the
    counted directory where the grader cannot count a private tmpfs: counted_tmp()) bound as
    /tmp; None gives a private tmpfs of Limits.tmp_bytes."""

    ro: list[Path] = field(default_factory=list)
    rw: list[Path] = field(default_factory=list)
    tmp: Path | None = None
    tmp_always: bool = False  # bind tmp even where a view path lies under the host's /tmp


@dataclass
class StepResult:
    argv: list[str]
    returncode: int | None  # None: timed out
    stdout: str
    stderr: str
    seconds: float
    timed_out: bool = False
    signal_name: str = ""
    notes: list[str] = field(default_factory=list)
    refused: str = ""  # set by the runner: what the step did that the grader refuses

    @property
    def ok(self) -> bool:
        return self.returncode == 0 and not self.timed_out and not self.refused

    def describe(self) -> str:
        """One line for a student: what happened to the process."""
        if self.refused:
            return self.refused
        if self.timed_out:
            return f"timed out after {self.seconds:.0f} s (killed)"
        if self.signal_name == "SIGXFSZ":
            return "killed: it tried to write a file larger than the output limit (SIGXFSZ)"
        if self.signal_name:
            what = {"SIGABRT": "aborted (abort/assert)", "SIGSEGV": "crashed (segmentation fault)",
                    "SIGKILL": "killed (out of memory?)", "SIGFPE": "crashed (floating point)",
                    "SIGBUS": "crashed (bus error)"}.get(self.signal_name, "killed")
            return f"{what}: {self.signal_name}"
        # prtlab's exit statuses (framework/core/error.h, docs/cli.md#exit-status)
        if self.returncode == 4:
            return "stopped at a TODO that is not implemented yet (exit 4)"
        if self.returncode == 5:
            return ("exit status 5: a stage produced NaN or Inf (the message names the stage and "
                    "the first bad value)")
        if self.returncode == 3:
            return ("exit status 3: an error inside prtlab (a failed assertion, out of memory, or "
                    "the lesson's code: an exception or a write past its output, which the "
                    "output names)")
        return f"exit status {self.returncode}"

    def tail(self, n: int = 1500) -> str:
        text = (self.stderr.strip() + "\n" + self.stdout.strip()).strip()
        return text if len(text) <= n else "…" + text[-n:]


def is_root() -> bool:
    return os.geteuid() == 0


# ---------------------------------------------------------------------------------------------
# Which mechanism
# ---------------------------------------------------------------------------------------------

@lru_cache(maxsize=1)
def sandbox_user() -> tuple[int, int] | None:
    """(uid, gid) to drop to, or None when the grader is not root (then it stays itself)."""
    if not is_root() or os.environ.get("PRTGRADE_NO_DROP") == "1":
        return None
    try:
        pw = pwd.getpwnam(os.environ.get("PRTGRADE_USER", "nobody"))
    except KeyError:
        return None
    return pw.pw_uid, pw.pw_gid


def _drop_prefix(user: tuple[int, int], bounding: bool) -> list[str]:
    """setpriv to user; bounding: also empty the bounding set (needs CAP_SETPCAP)."""
    cmd = ["setpriv", f"--reuid={user[0]}", f"--regid={user[1]}", "--clear-groups",
           "--inh-caps=-all", "--no-new-privs"]
    return cmd + (["--bounding-set=-all"] if bounding else []) + ["--"]


def _system_args() -> list[str]:
    args = ["--ro-bind", "/usr", "/usr"]
    for name in ("bin", "sbin", "lib", "lib32", "lib64", "libx32"):
        p = Path("/") / name
        if p.is_symlink():
            args += ["--symlink", os.readlink(p), str(p)]
        elif p.is_dir():
            args += ["--ro-bind", str(p), str(p)]
    # Folders bwrap makes for a mount point are 0700 (root's): make them traversable first.
    for d in ("/etc", "/sys", "/sys/devices", "/sys/devices/system"):
        args += ["--perms", "0755", "--dir", d]
    for e in ETC_ENTRIES:
        args += ["--ro-bind-try", f"/etc/{e}", f"/etc/{e}"]
    # The CPU list (glibc's get_nprocs, TBB, llvmpipe's thread count), nothing else of /sys.
    args += ["--ro-bind-try", "/sys/devices/system/cpu", "/sys/devices/system/cpu"]
    return args + ["--proc", "/proc", "--dev", "/dev"]


@lru_cache(maxsize=2)
def step_filter(bare: bool = False) -> bytes | None:
    """no_userns_filter(bare) where this kernel installs it (probed once: a filter that
    cannot be loaded would fail every step), else None."""
    filt = no_userns_filter(bare)
    if filt is None or not _probe(seccomp.loader_argv(filt) + ["true"]):
        return None
    return filt


@lru_cache(maxsize=1)
def landlock_works() -> bool:
    """Whether the fallback can give a step its view with Landlock (sandbox_landlock): a
    kernel with Landlock, the loader able to apply a ruleset (probed once, with a step that
    writes in its one writable folder). PRTGRADE_NO_LANDLOCK=1 turns it off (the attack
    tests' "protection off")."""
    if os.environ.get("PRTGRADE_NO_LANDLOCK") == "1" or sandbox_landlock.abi() < 1:
        return False
    filt = step_filter()
    if filt is None:
        return False
    d = Path(tempfile.mkdtemp(prefix="prtgrade-probe-"))
    try:
        rules = sandbox_landlock.rules([], [d], ETC_ENTRIES)
        return _probe(seccomp.loader_argv(filt, rules) + ["/bin/sh", "-c", f": > {d}/ok"]
                      ) and (d / "ok").is_file()
    finally:
        shutil.rmtree(d, ignore_errors=True)


class ViewUnreachable(ValueError):
    """A view path that a bwrap-userns step's user cannot reach: the grader's set-up, never the
    student's fault (bwrap failed with "Can't find source path …: Permission denied", read as
    the student's exit status 1 in every step)."""


def _unreachable(path: Path, user: tuple[int, int]) -> str:
    """The first folder on the way to path that user may not search (mode bits; a folder with
    an ACL is taken as searchable), or ""."""
    for d in reversed(Path(os.path.realpath(path)).parents):
        try:
            st = os.stat(d)
        except OSError:
            return str(d)
        try:
            if "system.posix_acl_access" in os.listxattr(d):
                continue
        except OSError:
            pass  # no extended attributes here: the mode bits say it
        bit = (0o100 if st.st_uid == user[0] else 0o010 if st.st_gid == user[1] else 0o001)
        if not st.st_mode & bit:
            return f"{d} (mode {st.st_mode & 0o7777:04o}, owner uid {st.st_uid})"
    return ""


def check_view(view: View, cwd: Path, user: tuple[int, int]) -> None:
    """ViewUnreachable unless user (a bwrap-userns step's, who binds the view itself) may
    reach every view path and cwd."""
    for p in [cwd, *view.ro, *view.rw] + ([view.tmp] if view.tmp is not None else []):
        bad = _unreachable(Path(p), user)
        if bad:
            raise ViewUnreachable(
                f"the sandbox user (uid {user[0]}) cannot reach {p}: {bad} is not searchable "
                "by it. Under bwrap-userns (root without CAP_SYS_ADMIN: a container) the step "
                "binds its view as that user: make the folders on the way traversable "
                "(chmod o+x) or put the state elsewhere ($PRTGRADE_STATE)")


def bwrap_command(argv: list[str], cwd: Path, view: View, limits: Limits, mech: str,
                  info_fd: int | None = None, seccomp_fd: int | None = None) -> list[str]:
    """The full command line of a step under mech ("bwrap" or "bwrap-userns"); seccomp_fd:
    an fd holding no_userns_filter()."""
    user = step_user(cwd)
    cmd: list[str] = []
    if mech == "bwrap-userns" and user is not None:
        cmd += _drop_prefix(user, bounding=False)  # root without CAP_SYS_ADMIN: drop first
    cmd += ["bwrap", "--unshare-pid", "--unshare-net", "--unshare-ipc", "--unshare-uts",
            "--unshare-cgroup-try", "--hostname", "prtgrade", "--die-with-parent", "--new-session"]
    if mech == "bwrap-userns":
        cmd += ["--unshare-user", "--disable-userns"]
    if info_fd is not None:
        cmd += ["--info-fd", str(info_fd)]
    if seccomp_fd is not None:
        cmd += ["--seccomp", str(seccomp_fd)]
    cmd += _system_args()
    paths = [Path(p) for p in view.ro + view.rw]
    # /tmp first. A view path under the host's /tmp (tests, a state dir in /tmp) is bound
    # inside a private tmpfs; otherwise the step's /tmp is view.tmp, inside its budget.
    if view.tmp is not None and (view.tmp_always
                                 or not any(p.parts[:2] == ("/", "tmp") for p in paths)):
        cmd += ["--bind", str(view.tmp), "/tmp"]
    else:
        cmd += ["--perms", "1777", "--size", str(limits.tmp_bytes), "--tmpfs", "/tmp"]
    # The folders leading to a view path, traversable (bwrap would make them 0700, root's).
    made: set[Path] = set()
    for p in sorted(paths, key=lambda q: len(q.parts)):
        for a in list(reversed(p.parents))[1:]:
            if a not in made and a.parts[1] not in _SYSTEM_TOP:
                cmd += ["--perms", "0755", "--dir", str(a)]
                made.add(a)
    # Parents before children: a writable case directory may sit under a read-only path.
    binds = [(p, "--ro-bind") for p in view.ro] + [(p, "--bind") for p in view.rw]
    for p, how in sorted(binds, key=lambda b: len(Path(b[0]).parts)):
        cmd += [how, str(p), str(p)]
    cmd += ["--remount-ro", "/", "--chdir", str(cwd)]
    if mech == "bwrap" and user is not None:
        cmd += ["--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID", "--cap-add", "CAP_SETPCAP",
                "--"] + _drop_prefix(user, bounding=True)
    else:
        cmd += ["--"]
    return cmd + _prlimit(limits, nproc=user is not None) + list(argv)


def _prlimit(limits: Limits, nproc: bool) -> list[str]:
    cmd = ["prlimit", f"--as={limits.address_space}", f"--fsize={limits.file_size}", "--core=0"]
    return cmd + ([f"--nproc={limits.nproc}"] if nproc else []) + ["--"]


def _probe(cmd: list[str]) -> bool:
    try:
        return subprocess.run(cmd, timeout=20, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


def _bwrap_works(mech: str) -> bool:
    if not (shutil.which("bwrap") and shutil.which("prlimit")):
        return False
    if sandbox_user() is not None and not shutil.which("setpriv"):
        return False
    d = Path(tempfile.mkdtemp(prefix="prtgrade-probe-"))
    try:
        os.chmod(d, 0o777)
        view = View(rw=[d])
        return _probe(bwrap_command(["/bin/sh", "-c", f"echo ok > {d}/ok"], d, view, Limits(), mech)
                      ) and (d / "ok").is_file()
    finally:
        shutil.rmtree(d, ignore_errors=True)


@lru_cache(maxsize=1)
def private_tmp_visible() -> bool:
    """Whether this grader can count a bubblewrap step's private /tmp (a statvfs through
    /proc/PID/root, which needs CAP_SYS_PTRACE over a step of another uid: a Docker
    container's root lacks it). Probed once, with a step that sleeps; False where bubblewrap
    does not run. Where it is False, run_step gives a counted step a /tmp inside its counted
    directory instead (counted_tmp)."""
    if not uses_bwrap():
        return False
    d = Path(tempfile.mkdtemp(prefix="prtgrade-probe-"))
    pipe = os.pipe()
    info_r: int | None = pipe[0]
    info_w: int | None = pipe[1]
    proc = None
    try:
        os.chmod(d, 0o777)
        cmd = bwrap_command(["/bin/sh", "-c", f": > {d}/up; exec sleep 20"], d, View(rw=[d]),
                            Limits(timeout_s=20), mechanism(), info_fd=info_w)
        proc = subprocess.Popen(cmd, cwd=d, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, pass_fds=pipe[1:],
                                start_new_session=True)
        os.close(pipe[1])
        info_w = None
        pid = _read_child_pid(pipe[0], 10.0)
        info_r = None
        end = time.monotonic() + 10.0  # until its mounts are made (the info comes first)
        while pid is not None and not (d / "up").exists() and time.monotonic() < end:
            time.sleep(0.005)
        if pid is None or not (d / "up").exists():
            return False
        try:
            return (os.stat(f"/proc/{pid}/root/tmp").st_dev != os.stat("/tmp").st_dev
                    and os.statvfs(f"/proc/{pid}/root/tmp").f_files > 0)
        except OSError:
            return False
    except OSError:
        return False
    finally:
        for fd in (info_r, info_w):
            if fd is not None:
                os.close(fd)
        if proc is not None:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.wait()
        shutil.rmtree(d, ignore_errors=True)


def counted_tmp(view: View, quota: Quota | None, cwd: Path) -> Path | None:
    """The folder a bubblewrap step gets as /tmp inside its counted directory (quota.dirs[0],
    one of its writable paths), made empty-or-kept and owned by the step's user; None where
    its private tmpfs is counted (private_tmp_visible) or nothing is counted. Without it, a
    Docker root's step made 65 536 empty files in its /tmp, uncounted (no CAP_SYS_PTRACE to
    read that tmpfs's statvfs; bwrap's --tmpfs has no inode limit)."""
    if (view.tmp is not None or quota is None or not quota.dirs
            or Path(quota.dirs[0]) not in [Path(p) for p in view.rw] or private_tmp_visible()):
        return None
    tmp = Path(quota.dirs[0]) / TMP_NAME
    try:
        os.mkdir(tmp, 0o700)
    except FileExistsError:
        if not os.path.isdir(tmp) or os.path.islink(tmp):  # never chown through a link
            os.unlink(tmp)
            os.mkdir(tmp, 0o700)
    user = step_user(cwd)
    if user is not None:
        os.chown(tmp, user[0], user[1], follow_symlinks=False)
    os.chmod(tmp, 0o700)  # a folder, not a link (above); nothing of a step runs now
    return tmp


def _remove_counted_tmp(tmp: Path) -> None:
    """What a step left in its counted /tmp, gone (flattened first: a chain of 2100 folders
    made shutil.rmtree raise RecursionError)."""
    if os.path.islink(tmp):
        os.unlink(tmp)
        return
    flatten(tmp)
    shutil.rmtree(tmp, ignore_errors=True)


@lru_cache(maxsize=1)
def mechanism() -> str:
    """bwrap, bwrap-userns or unshare (probed once). $PRTGRADE_SANDBOX = one of them forces
    it (unshare: the fallback, e.g. to compare; a bwrap mechanism that does not run here is an
    error, never a silent fallback)."""
    forced = os.environ.get("PRTGRADE_SANDBOX", "").strip()
    if forced and forced != "auto":
        if forced not in MECHANISMS:
            raise RuntimeError(f"PRTGRADE_SANDBOX={forced!r}: expected one of {', '.join(MECHANISMS)}")
        if forced != "unshare" and not _bwrap_works(forced):
            raise RuntimeError(f"PRTGRADE_SANDBOX={forced} but that sandbox does not run here "
                               "(bwrap missing, or namespaces refused)")
        return forced
    for mech in (("bwrap", "bwrap-userns") if is_root() else ("bwrap-userns",)):
        if _bwrap_works(mech):
            return mech
    return "unshare"


def uses_bwrap() -> bool:
    return mechanism() != "unshare"


def describe_mechanism() -> str:
    """One line for results.json's output: which sandbox graded and as whom."""
    who = ("as a uid of its own per case (not the grader's)" if sandbox_user() is not None
           else "as the grader's own user")
    userns = ("" if step_filter() is not None else
              " No seccomp filter here: a step may make user namespaces.")
    if uses_bwrap():
        budget = ("a tmpfs budget per step" if can_budget() else
                  "no write budget (no mount rights): the case directory and /tmp are counted "
                  "while it runs")
        return (f"Sandbox: bubblewrap ({mechanism()}), {who}: own PID/mount/network/IPC/UTS "
                f"namespaces, only its slot and case directory visible, {budget}.{userns}")
    net = ("no network" if unshare_works() else
           "no network socket (a seccomp filter: no namespace could be made)")
    if landlock_works():
        return (f"Sandbox: fallback (setpriv/prlimit/Landlock), {who}: {net}; Landlock: only its "
                f"slot and case directory visible, writes only there (bubblewrap could not run "
                f"here: no namespaces, so no write budget).{userns}")
    return (f"Sandbox: fallback (unshare/setpriv/prlimit), {who}: {net}, but the step sees "
            f"the file system its user may read (bubblewrap could not run here).{userns}")


# ---------------------------------------------------------------------------------------------
# Write budgets (the tmpfs mechanics: sandbox_budget): whether and for whom
# ---------------------------------------------------------------------------------------------

@lru_cache(maxsize=1)
def can_budget() -> bool:
    """Whether this grader may mount a tmpfs (root with CAP_SYS_ADMIN); probed once.
    PRTGRADE_NO_BUDGET=1 turns budgets off (the attack tests' "protection off" check)."""
    if not is_root() or os.environ.get("PRTGRADE_NO_BUDGET") == "1":
        return False
    return sandbox_budget.can_mount()


def mount_budget(path: Path, nbytes: int, inodes: int = CASE_INODES) -> bool:
    """Make the empty directory `path` a tmpfs of nbytes and at most `inodes` files owned by
    the sandbox user; False (nothing done) where the grader may not mount."""
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    if not can_budget():
        return False
    uid, gid = sandbox_user() or (os.getuid(), os.getgid())
    sandbox_budget.mount_tmpfs(path, nbytes, uid, gid, inodes)
    return True


def unmount_budget(path: Path) -> None:
    """Unmount a budget at path (its content is gone); nothing when there is none."""
    if is_budget(path):
        sandbox_budget.umount(Path(path))


@contextmanager
def budget(path: Path, nbytes: int):
    """mount_budget() for the duration of the block; yields whether it mounted."""
    mounted = mount_budget(path, nbytes)
    try:
        yield mounted
    finally:
        if mounted:
            sandbox_budget.umount(Path(path))


# ---------------------------------------------------------------------------------------------
# The fallback (unshare/setpriv/prlimit), as before bubblewrap
# ---------------------------------------------------------------------------------------------

def net_prefix() -> list[str]:
    """The command prefix that puts a step in an empty network namespace and an IPC namespace
    of its own (a SysV segment it makes dies with it, not with the host's uptime). Root has
    CAP_SYS_ADMIN (containers often allow it); an ordinary user needs a user namespace
    (kernel.unprivileged_userns_clone / user.max_user_namespaces > 0), mapped to itself so
    the step does not appear as root inside."""
    base = ["unshare", "-n", "-i"] if is_root() else ["unshare", "--map-current-user", "-n", "-i"]
    return base + _pid_ns_flags() + ["--"]


# A PID namespace of its own: the step is its PID 1, and when it exits the kernel kills what is
# left in it (a setsid() daemon included, which escaped the process-group kill before);
# --kill-child: the same when the grader kills unshare (the timeout); --mount-proc: /proc shows
# only the step's processes (not the grader's command line).
PID_NS_FLAGS = ["-p", "--kill-child", "--mount-proc"]


@lru_cache(maxsize=1)
def _pid_ns_flags() -> list[str]:
    """PID_NS_FLAGS where unshare may make a PID namespace here (probed once), else []."""
    if not shutil.which("unshare"):
        return []
    base = ["unshare", "-n", "-i"] if is_root() else ["unshare", "--map-current-user", "-n", "-i"]
    return list(PID_NS_FLAGS) if _probe(base + PID_NS_FLAGS + ["--", "true"]) else []


@lru_cache(maxsize=1)
def unshare_works() -> bool:
    """Whether net_prefix() works here (probed once)."""
    if not shutil.which("unshare"):
        return False
    return _probe(net_prefix() + ["true"])


def network_isolated() -> bool:
    """An empty network namespace (bubblewrap, unshare), or else no socket but AF_UNIX
    (the fallback's seccomp filter)."""
    return uses_bwrap() or unshare_works() or step_filter(bare=True) is not None


def step_user(cwd: Path) -> tuple[int, int] | None:
    """Whom an untrusted step in cwd runs as: the identity of the case directory it lies in
    (sandbox_identity), else sandbox_user(). Under bubblewrap too: RLIMIT_NPROC counts a uid's
    processes machine-wide, and while every step was `nobody` one that held its 512 made the
    steps of every other case running then (another student's, with --parallel) fail to fork."""
    user = sandbox_user()
    if user is not None:
        return IDENTITIES.lookup(cwd) or user
    return user


def give_to_sandbox(path: Path, own_identity: bool = False) -> None:
    """Make path (recursively) owned by the sandbox user, so steps can write there.
    own_identity (a case's directory): path gets a uid of its own until take_back(path) and
    becomes 0700, so that cases running at once cannot reach each other under the fallback,
    nor take each other's processes (RLIMIT_NPROC is per uid) under either mechanism. Inside a
    claimed directory, its uid."""
    user = sandbox_user()
    if user is None:
        return
    if own_identity:
        user = IDENTITIES.claim(path)
        os.chmod(path, 0o700)
    uid, gid = step_user(path) or user
    os.chown(path, uid, gid)
    for root, dirs, files in os.walk(path):
        for name in dirs + files:
            try:
                os.chown(os.path.join(root, name), uid, gid, follow_symlinks=False)
            except FileNotFoundError:
                pass


def take_back(path: Path) -> None:
    """A finished case's directory becomes the grader's own, 0700: a later step of the
    fallback (which sees every folder the sandbox user may enter) cannot read what a case was
    given. Nothing when the steps run as the grader's own user."""
    if sandbox_user() is None:
        return
    try:
        os.chown(path, os.getuid(), os.getgid(), follow_symlinks=False)
        os.chmod(path, 0o700)
    except OSError:
        pass
    IDENTITIES.release(path)  # its uid may serve another case now: the folder is root's


def return_to_grader(path: Path) -> None:
    """A folder that steps wrote (give_to_sandbox, own_identity) and the grader keeps, made the
    grader's again: every entry chowned back (modes kept: the cases read and run what it holds),
    the folder 0755, its identity released. A uid freed while it still owned the folder would
    let the case handed that uid next rewrite it (the slot's build: the binary the next cases
    run). Call it once nothing of its steps runs (run_step killed their processes)."""
    if sandbox_user() is None:
        return
    me = (os.getuid(), os.getgid())
    for root, dirs, files in os.walk(path):
        for name in dirs + files:
            try:
                os.chown(os.path.join(root, name), *me, follow_symlinks=False)
            except FileNotFoundError:
                pass
    os.chown(path, *me, follow_symlinks=False)
    os.chmod(path, 0o755)
    IDENTITIES.release(path)


def protect(path: Path) -> None:
    """Expected data: only the grader (its owner) may enter."""
    path.mkdir(parents=True, exist_ok=True)
    os.chmod(path, 0o700)


def clean_env(extra: dict[str, str] | None = None, home: str = "/tmp") -> dict[str, str]:
    env = {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": home, "LANG": "C.UTF-8",
           "LC_ALL": "C.UTF-8", "TMPDIR": home}
    for key in ("VK_ICD_FILENAMES", "VK_DRIVER_FILES", "LP_NUM_THREADS"):
        if key in os.environ:
            env[key] = os.environ[key]
    env.update(extra or {})
    return env


def _preexec(limits: Limits):
    """Fallback when prlimit(1) is missing (only used without privilege drop)."""
    def fn() -> None:
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        resource.setrlimit(resource.RLIMIT_AS, (limits.address_space, limits.address_space))
        resource.setrlimit(resource.RLIMIT_FSIZE, (limits.file_size, limits.file_size))
    return fn



def wrap_command(argv: list[str], limits: Limits, drop: tuple[int, int] | None,
                 isolate_net: bool, tmp_keep: list[str] | None = None,
                 view: View | None = None, network: bool = False) -> tuple[list[str], bool]:
    """The fallback's command chain  [unshare [--map-current-user] -n -i --]
    [python -c _SECCOMP_LOADER FILTER] [setpriv --reuid U --regid G --clear-groups --]
    prlimit --as --fsize [--nproc] --core=0 -- [PID1_SH] argv.  Done with util-linux tools rather than a preexec_fn: preexec_fn is unsafe while the
    grader runs cases in threads, and the network namespace must be entered while still root.
    tmp_keep (not None: a private /tmp keeping those names) replaces the unshare prefix by
    private_tmp_prefix(), which cuts the network too.
    view: the paths the step may read and write, with Landlock where it works (landlock_works;
    the private /tmp and its siblings writable too). network: it may reach the network (else,
    without isolate_net, socket() of any family but AF_UNIX and SysV IPC fail: seccomp).
    Returns (argv, needs_preexec_fallback)."""
    cmd: list[str] = []
    if tmp_keep is not None:
        cmd += private_tmp_prefix(tmp_keep)
    elif isolate_net:
        cmd += net_prefix()
    filt = step_filter(bare=not (network or isolate_net or tmp_keep is not None))
    if filt is not None:  # after the namespaces (an ordinary user's needs CLONE_NEWUSER)
        rules = None
        if view is not None and landlock_works():
            rw = list(view.rw) + ([view.tmp] if view.tmp is not None else [])
            if tmp_keep is not None:  # its private /tmp, /var/tmp, /dev/shm, /run/lock
                rw += [Path(d) for d in ("/tmp", "/var/tmp", "/dev/shm", "/run/lock")]
            rules = sandbox_landlock.rules(list(view.ro), rw, ETC_ENTRIES)
        cmd += seccomp.loader_argv(filt, rules)
    if drop is not None:
        cmd += ["setpriv", f"--reuid={drop[0]}", f"--regid={drop[1]}", "--clear-groups", "--"]
    init = PID1_SH if (tmp_keep is not None or isolate_net) and _pid_ns_flags() else []
    if shutil.which("prlimit"):
        return cmd + _prlimit(limits, nproc=drop is not None) + init + list(argv), False
    return cmd + init + list(argv), True


# PID 1 of the fallback's PID namespace, the step its child: the kernel shields a namespace's
# PID 1 from the signals it sends itself and from SIGXFSZ, so as PID 1 the step's abort() came
# back as a segmentation fault (glibc's last resort) and a file past RLIMIT_FSIZE as a write
# error. The shell reports the step's death by signal N as 128 + N (run_step reads it back);
# when it exits the namespace and whatever is left in it die (--kill-child).
PID1_SH = ["/bin/sh", "-c", '"$@"; exit $?', "prtgrade-init"]


# Runs as root inside `unshare -n -i -m` (mount propagation private: nothing leaks to the host),
# before the privilege drop. $1 = number of kept names, then the names (top-level entries of
# the old /tmp), then the command. The old /tmp stays reachable through fd 3 only until the
# kept folders are bound back, then fd 3 is closed: the step cannot reach the rest.
_PRIVATE_TMP_SH = r"""set -e
n=$1; shift
exec 3</tmp
mount -t tmpfs -o mode=1777,size=256m,nr_inodes=@INODES@ prtgrade-tmp /tmp
while [ "$n" -gt 0 ]; do
  old="/proc/self/fd/3/$1"  # --no-canonicalize: mount(8) would resolve fd 3 back to "/tmp"
  if [ -d "$old" ]; then mkdir -p "/tmp/$1"; elif [ -e "$old" ]; then : > "/tmp/$1"; fi
  if [ -e "$old" ]; then mount --no-canonicalize --rbind "$old" "/tmp/$1"; fi  # its mounts too (a budget)
  shift; n=$((n - 1))
done
exec 3<&-
for d in /var/tmp /dev/shm /run/lock; do  # the other world-writable folders of Debian
  if [ -d "$d" ]; then mount -t tmpfs -o mode=1777,size=256m,nr_inodes=@INODES@ prtgrade-tmp "$d"; fi
done
exec "$@"
""".replace("@INODES@", str(CASE_INODES))  # each tmpfs at most CASE_INODES files, as a budget


@lru_cache(maxsize=1)
def private_tmp_works() -> bool:
    """A mount namespace with a tmpfs over /tmp: root with CAP_SYS_ADMIN only (an ordinary
    user's namespace loses its capabilities at the next exec)."""
    if not (is_root() and shutil.which("unshare") and os.path.isdir("/tmp")):
        return False
    return _probe(private_tmp_prefix([]) + ["true"])


def tmp_keeps(cwd: Path, argv: list[str]) -> list[str]:
    """Top-level names under /tmp that the step needs: its cwd and absolute argv paths."""
    keep: list[str] = []
    for p in [str(cwd)] + [a.split("=", 1)[-1] for a in argv]:
        if not p.startswith("/"):
            continue
        parts = Path(os.path.realpath(p)).parts
        if len(parts) >= 3 and parts[1] == "tmp" and parts[2] not in keep:
            keep.append(parts[2])
    return keep


def private_tmp_prefix(keep: list[str]) -> list[str]:
    return ["unshare", "-n", "-i", "-m", *_pid_ns_flags(), "--", "/bin/sh", "-c",
            _PRIVATE_TMP_SH, "prtgrade-private-tmp", str(len(keep)), *keep]


# ---------------------------------------------------------------------------------------------
# Running a step
# ---------------------------------------------------------------------------------------------

# C0 and C1 control characters but tab and newline: a step's output reaches terminals (the
# instructor's, `prtgrade grade -v`), where ESC sequences could erase lines and print forged
# ones, set the title or the clipboard (OSC 52).
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")


def printable(text: str) -> str:
    """text with CR LF and lone CR as newlines, other control characters but tab as U+FFFD."""
    return _CONTROL.sub("\ufffd", text.replace("\r\n", "\n").replace("\r", "\n"))


def _read_capped(path: Path, cap: int) -> str:
    size = path.stat().st_size
    with open(path, "rb") as f:
        if size > cap:
            f.seek(size - cap)
        data = f.read(cap)
    text = printable(data.decode("utf-8", errors="replace"))
    return ("[… output truncated …]\n" + text) if size > cap else text


def _gone(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] in ("Z", "X")
    except (OSError, IndexError):
        return True


def _read_child_pid(info_r: int, timeout: float) -> int | None:
    """bwrap's --info-fd ({"child-pid": N}, the namespace's PID 1 as the host sees it), read
    until bwrap closes it (right after it cloned the child) or `timeout` passes."""
    data = b""
    end = time.monotonic() + timeout
    try:
        while time.monotonic() < end:
            ready, _, _ = select.select([info_r], [], [], max(0.0, end - time.monotonic()))
            chunk = os.read(info_r, 4096) if ready else b""
            if not chunk:
                break
            data += chunk
        info = json.loads(data.decode() or "{}")
    except (OSError, ValueError):
        return None
    finally:
        os.close(info_r)
    pid = info.get("child-pid")
    return pid if isinstance(pid, int) else None


def _wait_namespace_gone(pid: int, timeout: float = 10.0) -> None:
    """Wait until bwrap's PID 1 (and with it the whole PID namespace) is gone: after a
    SIGKILL of bwrap the kernel tears the namespace down asynchronously."""
    end = time.monotonic() + timeout
    while not _gone(pid) and time.monotonic() < end:
        time.sleep(0.01)


def kill_uid(user: tuple[int, int]) -> None:
    """SIGKILL every process of a case's uid: kill(-1) as that uid, which the kernel sends to
    all of them in one pass of its task list (a process forking meanwhile included). After
    each fallback step of a case (whose steps never overlap): where unshare may not make a
    PID namespace, a double-forked setsid() process outlived its step and the submission."""
    try:
        subprocess.run(["setpriv", f"--reuid={user[0]}", f"--regid={user[1]}", "--clear-groups",
                        "--", "/bin/sh", "-c", "kill -9 -1 2>/dev/null; exit 0"],
                       timeout=20, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, close_fds=True)
    except (OSError, subprocess.SubprocessError):
        pass


def _memfd(name: str, data: bytes) -> int:
    """A read-only fd at the start of `data` (a memfd: nothing on disk)."""
    fd = os.memfd_create(name, os.MFD_CLOEXEC)
    os.write(fd, data)
    os.lseek(fd, 0, os.SEEK_SET)
    return fd


def run_step(argv: list[str], cwd: Path, limits: Limits | None = None,
             env: dict[str, str] | None = None, network: bool = False,
             trusted: bool = False, view: View | None = None,
             quota: Quota | None = None) -> StepResult:
    """Run argv in cwd under the limits. trusted=True (the reference binary, cmake on the
    trusted tree) keeps the grader's user, view and network but still gets timeout and
    capture. view: what an untrusted step may see under bwrap (default: cwd writable only).
    quota: counted while it runs (no budget tmpfs); a step past it is killed and refused."""
    limits = limits or Limits()
    cwd = Path(cwd)
    full_env = clean_env(env, home=str(cwd))
    info_r = info_w = seccomp_fd = None
    own_tmp: Path | None = None  # counted_tmp(): removed after the step
    fallback = False
    case_uid: tuple[int, int] | None = None  # the fallback's case identity: reaped after it
    owner: tuple[int, int] | None = None  # the step's uid when not the grader's (the quota)
    if trusted:
        cmd = list(argv)
    elif uses_bwrap() and not network:
        view = view or View(rw=[cwd])
        user = owner = step_user(cwd)
        if mechanism() == "bwrap-userns" and user is not None:
            check_view(view, cwd, user)
        own_tmp = counted_tmp(view, quota, cwd)
        if own_tmp is not None:
            view = dataclasses.replace(view, tmp=own_tmp, tmp_always=True)
        info_r, info_w = os.pipe()
        filt = step_filter()
        if filt is not None:
            seccomp_fd = _memfd("prtgrade-seccomp", filt)
        cmd = bwrap_command(argv, cwd, view, limits, mechanism(), info_fd=info_w,
                            seccomp_fd=seccomp_fd)
    else:
        user = owner = step_user(cwd)
        if user is not None and not shutil.which("setpriv"):
            raise RuntimeError("setpriv(1) is needed to drop privileges (util-linux)")
        if user is not None and user != sandbox_user():
            case_uid = user
        isolate = not network and unshare_works()
        keep = tmp_keeps(cwd, argv) if isolate and private_tmp_works() else None
        cmd, fallback = wrap_command(argv, limits, user, isolate, keep,
                                     view=view or View(rw=[cwd]), network=network)
    with tempfile.TemporaryDirectory(prefix="prtgrade-io-") as io_dir:
        out_p, err_p = Path(io_dir) / "stdout", Path(io_dir) / "stderr"
        start = time.monotonic()
        with open(out_p, "wb") as out_f, open(err_p, "wb") as err_f:
            try:
                proc = subprocess.Popen(cmd, cwd=cwd, env=full_env, stdin=subprocess.DEVNULL,
                                        stdout=out_f, stderr=err_f, close_fds=True,
                                        pass_fds=tuple(fd for fd in (info_w, seccomp_fd)
                                                       if fd is not None),
                                        start_new_session=True,  # the timeout kills the group
                                        preexec_fn=_preexec(limits) if fallback else None)
            except OSError as e:
                for fd in (info_r, info_w, seccomp_fd):
                    if fd is not None:
                        os.close(fd)
                if own_tmp is not None:
                    _remove_counted_tmp(own_tmp)
                return StepResult(list(argv), 127, "", f"could not start: {e}", 0.0)
            if seccomp_fd is not None:
                os.close(seccomp_fd)
            ns_pid = None
            if info_w is not None and info_r is not None:
                os.close(info_w)
                ns_pid = _read_child_pid(info_r, min(10.0, limits.timeout_s))
            timed_out, over = wait_watched(proc, start + limits.timeout_s, quota,
                                            ns_pid or proc.pid, owner)
            if timed_out or over:
                try:
                    os.killpg(proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                proc.wait()
            else:
                # Leftover children of a finished step (a fork bomb's survivors) die too.
                try:
                    os.killpg(proc.pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
            if ns_pid is not None:
                _wait_namespace_gone(ns_pid)
            if case_uid is not None:
                kill_uid(case_uid)
            if own_tmp is not None:
                _remove_counted_tmp(own_tmp)
        seconds = time.monotonic() - start
        rc = proc.returncode
        sig = ""
        if rc is not None and rc < 0:
            sig = signal.Signals(-rc).name
        elif rc is not None and 128 < rc < 128 + 32:
            try:  # a shell (or a wrapper) reports its child's death as 128 + N
                sig = signal.Signals(rc - 128).name
            except ValueError:
                pass
        return StepResult(list(argv), None if timed_out else rc,
                          _read_capped(out_p, limits.keep_output),
                          _read_capped(err_p, limits.keep_output), seconds,
                          timed_out=timed_out, signal_name="" if timed_out else sig,
                          refused=over)


