"""Write budgets: a size-limited tmpfs the grader (root with CAP_SYS_ADMIN) mounts on a step's
writable directory, so everything the step writes there has a total size and a file count the
kernel enforces (ENOSPC past them). The mount mechanics only: whether to budget and for whom
(sandbox.can_budget, sandbox.mount_budget, sandbox.budget) stay with the mechanism choice.
Budgets are found again in /proc/self/mountinfo by their source name, prtgrade-budget, so a
killed grader's are released by the next run.
"""
from __future__ import annotations

import ctypes
import os
import shutil
import tempfile
from pathlib import Path

from .sandbox_quota import CASE_INODES

MiB = 1 << 20

_MS_NOSUID, _MS_NODEV, _MNT_DETACH = 2, 4, 2


def _libc():
    return ctypes.CDLL(None, use_errno=True)


def mount_tmpfs(path: Path, nbytes: int, uid: int, gid: int, inodes: int = CASE_INODES) -> None:
    opts = f"size={nbytes},nr_inodes={inodes},mode=0755,uid={uid},gid={gid}".encode()
    if _libc().mount(b"prtgrade-budget", str(path).encode(), b"tmpfs",
                     _MS_NOSUID | _MS_NODEV, opts) != 0:
        e = ctypes.get_errno()
        raise OSError(e, f"mount tmpfs on {path}: {os.strerror(e)}")


def umount(path: Path) -> None:
    if _libc().umount2(str(path).encode(), _MNT_DETACH) != 0:
        e = ctypes.get_errno()
        raise OSError(e, f"umount {path}: {os.strerror(e)}")


def can_mount() -> bool:
    """Whether this process may mount a tmpfs (one of 1 MiB tried on a fresh folder)."""
    d = Path(tempfile.mkdtemp(prefix="prtgrade-probe-"))
    try:
        mount_tmpfs(d, MiB, 0, 0)
        umount(d)
        return True
    except OSError:
        return False
    finally:
        shutil.rmtree(d, ignore_errors=True)


def budget_mounts(under: Path) -> list[Path]:
    """Budget tmpfs mounted at or below `under` (from /proc/self/mountinfo)."""
    root = str(Path(under).resolve())
    out = []
    try:
        lines = Path("/proc/self/mountinfo").read_text().splitlines()
    except OSError:
        return []
    for ln in lines:
        left, _, right = ln.partition(" - ")
        fields = left.split()
        if len(fields) > 4 and right.startswith("tmpfs prtgrade-budget"):
            mp = fields[4].encode().decode("unicode_escape")
            if mp == root or mp.startswith(root + "/"):
                out.append(Path(mp))
    return sorted(out, key=lambda p: -len(p.parts))


def release_stale_budgets(under: Path) -> None:
    """Unmount budgets a killed grader left under `under` (the state directory)."""
    for mp in budget_mounts(under):
        try:
            umount(mp)
        except OSError:
            pass


def budget_exhausted(path: Path, slack: int = MiB) -> bool:
    """The budget tmpfs at path has less than `slack` bytes left."""
    try:
        st = os.statvfs(path)
    except OSError:
        return False
    return st.f_bavail * st.f_frsize < slack


def is_budget(path: Path) -> bool:
    return Path(path).resolve() in budget_mounts(Path(path))
