"""The write quota of a step where no budget tmpfs holds its writes (the grader may not mount).

A step's writable directories and its private /tmp together may hold at most CASE_INODES
entries and CASE_BUDGET bytes, and no folder nested deeper than MAX_DEPTH (or past
MAX_REL_PATH characters). Where the grader may mount (sandbox.budget) a tmpfs of that size and
inode count enforces the first two in the kernel; elsewhere run_step counts them while the step
runs (wait_watched, Gauge: a statvfs of their file systems and of the private /tmp every
POLL_S, a walk of the directories when that says the step may be over and every WATCH_S) and
kills it once over, and runner.run_untrusted counts once more after it. What a step can write
past a limit is what it writes during one poll and one walk. Each count of sizes adds the
unlinked files its processes still hold open there (held_deleted_bytes).
"""
from __future__ import annotations

import ctypes
import errno
import os
import select
import stat
import subprocess
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

MiB = 1 << 20

# Everything one case step may write (its directory and /tmp together): the per-directory
# limit the parts always had (parts/common.py MAX_WORK_BYTES), now enforced while it writes.
# A tmpfs holds it in memory: at most this much per case running at once (--jobs).
CASE_BUDGET = 512 * MiB
# Files (inodes) that budget may hold: an empty file costs none of its bytes but ~1 KB of kernel
# memory no rlimit counts (60 000 made in 3 s by a shell loop before this limit). A case writes a
# handful of arrays and images, and Mesa's shader cache some dozens.
CASE_INODES = 16384
# Without a budget tmpfs (no mount rights) a step's writes are counted while it runs (Quota,
# Gauge): its entries every WATCH_S, its bytes too every BYTES_S (every WATCH_S while it holds
# few entries), and at once when a cheap gauge read every POLL_S says it may be past its quota.
# What it can write past a limit is what it writes during one poll and one count: a compiled
# loop of empty files (~10 000 a second on this loaded disk) left 16 400-18 500 where it left
# 18 900-24 400 with a count every WATCH_S only; 9 files of 200 MB left 512-515 MiB (512-544).
WATCH_S = 0.2
POLL_S = 0.01
BYTES_S = 1.0
# Folders nested deeper than this below a step's directory (or past MAX_REL_PATH characters)
# are refused while it runs and moved up afterwards (flatten): os.walk and shutil.rmtree
# recurse once per level (RecursionError past ~1000) and paths stop at PATH_MAX (4096).
MAX_DEPTH = 64
MAX_REL_PATH = 1024


@dataclass
class Quota:
    """What a step may write where no budget tmpfs holds it (the grader may not mount): its
    writable directories and its private /tmp together hold at most `files` entries and
    `nbytes` bytes. run_step counts them every WATCH_S while the step runs and kills it once
    over (StepResult.refused says so)."""

    dirs: list[Path]
    files: int = CASE_INODES
    nbytes: int = CASE_BUDGET



def tree_usage(dirs: list[Path], max_files: int, sizes: bool = True) -> tuple[int, int]:
    """(entries, bytes of regular files) under dirs, links not followed; stops counting once
    past max_files entries (a flood costs one bounded walk). A folder nested deeper than
    MAX_DEPTH, or too long a path to read, counts as max_files + 1 (what lies below could not
    be counted). sizes=False: entries only, bytes 0 (no stat per file: 50 ms instead of 290
    for 16 384 files on a loaded machine)."""
    files = nbytes = 0
    stack = [(str(d), 0) for d in dirs]
    while stack and files <= max_files:
        path, depth = stack.pop()
        if depth > MAX_DEPTH:
            return max_files + 1, nbytes
        try:
            it = os.scandir(path)
        except OSError as err:
            if err.errno == errno.ENAMETOOLONG:
                return max_files + 1, nbytes
            continue
        with it:
            for entry in it:
                files += 1
                try:
                    if entry.is_dir(follow_symlinks=False):
                        stack.append((entry.path, depth + 1))
                    elif sizes and entry.is_file(follow_symlinks=False):
                        nbytes += entry.stat(follow_symlinks=False).st_size
                except OSError:
                    pass
                if files > max_files:
                    break
    return files, nbytes



def private_tmp_usage(pid: int) -> tuple[int, int]:
    """(inodes, bytes) used in the /tmp of process pid when that is a file system of its own
    (bwrap's or the fallback's private tmpfs), read with one statvfs through /proc/PID/root;
    (0, 0) when it is the grader's /tmp or the process is gone."""
    tmp = f"/proc/{pid}/root/tmp"
    try:
        if os.stat(tmp).st_dev == os.stat("/tmp").st_dev:
            return 0, 0
        st = os.statvfs(tmp)
    except OSError:
        return 0, 0
    return max(0, st.f_files - st.f_ffree - 1), (st.f_blocks - st.f_bfree) * st.f_frsize


# setresuid and setresgid as raw system calls act on the calling thread alone (glibc's
# wrappers change every thread of the process): (setresuid, setresgid) per machine.
_SETRES = {"x86_64": (117, 119), "aarch64": (147, 149)}


@contextmanager
def _fs_identity(owner: tuple[int, int] | None):
    """This thread's effective (and so file-system) uid and gid set to owner's for the block;
    the grader's other threads keep theirs. /proc/PID/fd of another uid's process needs
    CAP_SYS_PTRACE, which a Docker container's root lacks (it may list the folder, DAC
    override, but stat no entry); as the process's own uid it needs nothing, and as the owner
    of a bwrap-userns step's user namespace (setfsuid alone does not make the thread that:
    the kernel asks its euid) it has CAP_SYS_PTRACE there. Where the raw calls are not known
    (another machine), setfsuid/setfsgid: the fallback's steps, not bwrap-userns's.
    Nothing where the grader is not root or owner is None."""
    if owner is None or os.geteuid() != 0:
        yield
        return
    libc = ctypes.CDLL(None, use_errno=True)
    calls = _SETRES.get(os.uname().machine)
    if calls is None:
        libc.setfsgid(owner[1])
        libc.setfsuid(owner[0])
        try:
            yield
        finally:
            libc.setfsuid(0)  # first: root's file-system capabilities come back with fsuid 0
            libc.setfsgid(0)
        return
    setresuid, setresgid = calls
    keep = ctypes.c_long(-1)
    libc.syscall(setresgid, keep, ctypes.c_long(owner[1]), keep)
    libc.syscall(setresuid, keep, ctypes.c_long(owner[0]), keep)
    try:
        yield
    finally:  # the real and saved uid stayed 0: euid 0 first, root's capabilities with it
        libc.syscall(setresuid, keep, ctypes.c_long(0), keep)
        libc.syscall(setresgid, keep, ctypes.c_long(0), keep)
        if os.geteuid() != 0 or os.getegid() != 0:
            raise RuntimeError("the quota's scan could not take back the grader's identity")


def _step_processes(owner: tuple[int, int] | None, sessions: set[int]) -> list[str]:
    """PIDs of a step's processes: every process of owner's uid (a case's own), else (the
    steps run as the grader's user) those of its sessions."""
    pids = []
    for p in os.listdir("/proc"):
        if not p.isdigit():
            continue
        try:
            if owner is not None:
                if os.stat(f"/proc/{p}").st_uid == owner[0]:
                    pids.append(p)
            else:
                with open(f"/proc/{p}/stat") as f:
                    if int(f.read().rsplit(")", 1)[1].split()[3]) in sessions:  # session
                        pids.append(p)
        except (OSError, ValueError, IndexError):
            pass
    return pids


def held_deleted_bytes(dirs: list[Path], owner: tuple[int, int] | None,
                       sessions: set[int]) -> int:
    """Bytes of the regular files on the file systems of dirs that a step's processes hold open
    though no directory names them any more (unlinked: nlink 0), each file once: no walk sees
    them, and four of 200 MiB went 800 MiB past a 512 MiB quota. What it cannot see: a file
    held by a mapping alone (its descriptor closed) or by a descriptor in flight in a unix
    socket (SCM_RIGHTS); both die with the step."""
    devs = set()
    for d in dirs:
        try:
            devs.add(os.stat(d).st_dev)
        except OSError:
            pass
    if not devs:
        return 0
    seen: set[tuple[int, int]] = set()
    total = 0
    with _fs_identity(owner):
        for pid in _step_processes(owner, sessions):
            try:
                fds = os.listdir(f"/proc/{pid}/fd")
            except OSError:
                continue
            for fd in fds:
                try:
                    st = os.stat(f"/proc/{pid}/fd/{fd}")
                except OSError:
                    continue
                key = (st.st_dev, st.st_ino)
                if (st.st_nlink == 0 and stat.S_ISREG(st.st_mode) and st.st_dev in devs
                        and key not in seen):
                    seen.add(key)
                    total += st.st_size
    return total


def quota_usage(quota: Quota, pid: int | None) -> tuple[int, int]:
    """(entries, bytes) in the step's directories (tree_usage, stopping past quota.files) and
    its private /tmp (pid: the process whose /tmp that is)."""
    files, nbytes = tree_usage(quota.dirs, quota.files)
    if pid is not None:
        tf, tb = private_tmp_usage(pid)
        files, nbytes = files + tf, nbytes + tb
    return files, nbytes


def refusal(quota: Quota, files: int, nbytes: int) -> str:
    """The refusal for a usage over the quota, "" within it."""
    if files > quota.files:
        return (f"created more than {quota.files} files (its directory and /tmp together), "
                f"or folders nested more than {MAX_DEPTH} levels deep: the limit for one step: "
                "killed and refused")
    if nbytes > quota.nbytes:
        return (f"wrote more than {quota.nbytes >> 20} MiB, the limit for everything one step "
                "writes (its directory and /tmp together): killed and refused")
    return ""


def quota_exceeded(quota: Quota, pid: int | None) -> str:
    """The refusal when the step's directories and private /tmp hold more than the quota."""
    return refusal(quota, *quota_usage(quota, pid))


def fs_used(dirs: list[Path]) -> tuple[int, int] | None:
    """(inodes, bytes) in use on the file systems holding dirs, each counted once: one statvfs
    each. None where a file system does not count inodes (btrfs says f_files = 0)."""
    seen: set[int] = set()
    files = nbytes = 0
    for d in dirs:
        try:
            dev = os.stat(d).st_dev
            st = os.statvfs(d)
        except OSError:
            continue
        if dev in seen:
            continue
        if st.f_files == 0:
            return None
        seen.add(dev)
        files += st.f_files - st.f_ffree
        nbytes += (st.f_blocks - st.f_bfree) * st.f_frsize
    return files, nbytes


class Gauge:
    """When to count a step's writes. A count walks its directories (tree_usage): cheap for a
    case's dozens of files, but near CASE_INODES 50 ms for the entries alone and 290 ms with a
    stat of each file for the bytes (a loaded 2-core machine), and whatever the step makes
    during a walk gets past it. So every POLL_S the gauge reads what the file systems holding
    the directories have in use (fs_used: what the step made there, plus what anything else
    made or removed meanwhile) and the private /tmp (one statvfs each); when the last count
    plus that growth could pass the quota it counts at once: the entries alone when only the
    files could, everything when the bytes could. Besides, the entries are counted every
    WATCH_S and everything every BYTES_S whatever the gauge says (where a file system counts
    no inodes, or removals elsewhere hide the growth). The kill is always a count's: growth
    elsewhere on the disk costs counts (the baseline is reset by each), never a refusal."""

    def __init__(self, quota: Quota, pid: int | None, owner: tuple[int, int] | None = None,
                 sessions: set[int] | None = None):
        self.quota, self.pid = quota, pid
        # Whose open files count too (held_deleted_bytes): the step's uid where it has one of
        # its own, else its sessions; neither: none.
        self.owner, self.sessions = owner, sessions or set()
        self.files = self.nbytes = 0
        self.base = fs_used(quota.dirs)
        self.files_due = self.bytes_due = time.monotonic()  # the first poll counts

    def _may_be_over(self) -> tuple[bool, bool]:
        """(files, bytes): whether the last count plus the growth since could pass the quota."""
        now = fs_used(self.quota.dirs)
        if now is None or self.base is None:
            return False, False
        files, nbytes = self.files + now[0] - self.base[0], self.nbytes + now[1] - self.base[1]
        if self.pid is not None:
            tf, tb = private_tmp_usage(self.pid)
            files, nbytes = files + tf, nbytes + tb
        return files > self.quota.files, nbytes > self.quota.nbytes

    def check(self) -> str:
        """The quota's refusal, or "" (within it, or not counted this time)."""
        t = time.monotonic()
        files, nbytes = self._may_be_over()
        # Sizes on WATCH_S too while the walk is cheap (few entries: a flood of bytes).
        few = self.files <= self.quota.files // 4
        nbytes = nbytes or t >= self.bytes_due or (few and t >= self.files_due)
        files = files or nbytes or t >= self.files_due
        if not files:
            return ""
        self.base = fs_used(self.quota.dirs)  # before the walk: what it makes meanwhile shows
        self.files, counted = tree_usage(self.quota.dirs, self.quota.files, sizes=nbytes)
        if nbytes and (self.owner is not None or self.sessions):
            counted += held_deleted_bytes(self.quota.dirs, self.owner, self.sessions)
        self.nbytes = counted if nbytes else self.nbytes
        tf, tb = private_tmp_usage(self.pid) if self.pid is not None else (0, 0)
        done = time.monotonic()
        self.files_due = done + WATCH_S
        if nbytes:
            self.bytes_due = done + BYTES_S
        return refusal(self.quota, self.files + tf, self.nbytes + tb)


def wait_watched(proc: subprocess.Popen, deadline: float, quota: Quota | None,
                 pid: int | None, owner: tuple[int, int] | None = None) -> tuple[bool, str]:
    """Wait for proc until the deadline, checking its writes against quota (Gauge: every
    POLL_S cheaply, a count when it may be over and every WATCH_S). owner: the step's own
    (uid, gid), whose processes' unlinked open files count too (else those of proc's and
    pid's sessions). Returns (timed out, the quota's refusal or "")."""
    if quota is None:
        try:
            proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            return False, ""
        except subprocess.TimeoutExpired:
            return True, ""
    gauge = Gauge(quota, pid, owner, None if owner is not None else {proc.pid, pid or proc.pid})
    try:  # one poll(2) a POLL_S (Popen.wait's timeout sleeps and polls ~5 times in 10 ms)
        exited = os.pidfd_open(proc.pid)
    except OSError:
        exited = None
    try:
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return True, ""
            if exited is not None:
                if select.select([exited], [], [], min(left, POLL_S))[0]:
                    proc.wait()
                    return False, ""
            else:
                try:
                    proc.wait(timeout=min(left, POLL_S))
                    return False, ""
                except subprocess.TimeoutExpired:
                    pass
            over = gauge.check()
            if over:
                return False, over
    finally:
        if exited is not None:
            os.close(exited)
