"""The write quota of a step where no budget tmpfs holds its writes (the grader may not mount).

A step's writable directories and its private /tmp together may hold at most CASE_INODES
entries and CASE_BUDGET bytes, and no folder nested deeper than MAX_DEPTH (or past
MAX_REL_PATH characters). Where the grader may mount (sandbox.budget) a tmpfs of that size and
inode count enforces the first two in the kernel; elsewhere run_step counts them while the step
runs (wait_watched: tree_usage over the directories, one statvfs of the private /tmp, every
WATCH_S) and kills it once over, and runner.run_untrusted counts once more after it.
What a step can write past a limit is what it writes in one WATCH_S.
"""
from __future__ import annotations

import errno
import os
import subprocess
import time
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
# Without a budget tmpfs (no mount rights) a step's writes are counted while it runs (Quota),
# every WATCH_S: what it can write past a limit is what it writes in that time (a compiled loop
# made ~17 000 empty files a second on disk, ~70 000 in a tmpfs /tmp, before it was counted).
WATCH_S = 0.2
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



def tree_usage(dirs: list[Path], max_files: int) -> tuple[int, int]:
    """(entries, bytes of regular files) under dirs, links not followed; stops counting once
    past max_files entries (a flood costs one bounded walk). A folder nested deeper than
    MAX_DEPTH, or too long a path to read, counts as max_files + 1 (what lies below could not
    be counted)."""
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
                    elif entry.is_file(follow_symlinks=False):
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


def quota_exceeded(quota: Quota, pid: int | None) -> str:
    """The refusal when the step's directories and private /tmp hold more than the quota."""
    files, nbytes = tree_usage(quota.dirs, quota.files)
    if pid is not None:
        tf, tb = private_tmp_usage(pid)
        files, nbytes = files + tf, nbytes + tb
    if files > quota.files:
        return (f"created more than {quota.files} files (its directory and /tmp together), "
                f"or folders nested more than {MAX_DEPTH} levels deep: the limit for one step: "
                "killed and refused")
    if nbytes > quota.nbytes:
        return (f"wrote more than {quota.nbytes >> 20} MiB, the limit for everything one step "
                "writes (its directory and /tmp together): killed and refused")
    return ""


def wait_watched(proc: subprocess.Popen, deadline: float, quota: Quota | None,
                  pid: int | None) -> tuple[bool, str]:
    """Wait for proc until the deadline, counting its writes every WATCH_S against quota.
    Returns (timed out, the quota's refusal or "")."""
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            return True, ""
        try:
            proc.wait(timeout=min(left, WATCH_S) if quota is not None else left)
            return False, ""
        except subprocess.TimeoutExpired:
            pass
        if quota is not None:
            over = quota_exceeded(quota, pid)
            if over:
                return False, over

