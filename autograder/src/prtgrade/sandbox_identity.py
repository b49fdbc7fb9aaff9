"""Per-case identities: the steps of each running case run as a uid of their own.

Under bubblewrap a case step sees only its own case directory, but RLIMIT_NPROC counts a uid's
processes machine-wide: while every step was `nobody`, one that held its 512 processes made
the steps of every other case running then (another student's, in a batch with --parallel)
fail to fork, so bubblewrap's steps run as their case's uid too. The fallback (unshare) shows a
step every folder its user may enter, and every step ran as `nobody`: with --jobs, case 2 read
case 1's hidden input and output and wrote into its directory while case 1 ran (a finished
case's directory became root's 0700, a running one stayed open). Here a case directory gets,
for as long as it is claimed, a uid (gid of the same number) that no other claimed directory
holds, and is made 0700 owned by it: the steps of another case, as another uid, can neither
enter nor list it. What the steps may read besides (the build, the slot's tree) stays
world-readable, as for nobody.

The uids come from CASE_UIDS (61184-65519, what systemd keeps for DynamicUser=;
$PRTGRADE_CASE_UIDS=FIRST-LAST overrides), skipping any with a passwd entry or a running
process, or that this user namespace does not map. A claim holds an flock on LOCK_DIR/<uid>
until release(), so two grader processes on one machine never hand out the same uid at once,
and a killed grader's are free again.
Only root graders claim (the steps drop to the uid with setpriv); claims are per process.
"""
from __future__ import annotations

import fcntl
import os
import pwd
import stat
import threading
from pathlib import Path

CASE_UIDS = (61184, 65519)
LOCK_DIR = Path("/run/prtgrade-case-uids")


def uid_range() -> tuple[int, int]:
    """(first, last) uid, from $PRTGRADE_CASE_UIDS=FIRST-LAST or CASE_UIDS."""
    spec = os.environ.get("PRTGRADE_CASE_UIDS", "").strip()
    if not spec:
        return CASE_UIDS
    try:
        first, last = (int(x) for x in spec.split("-", 1))
    except ValueError:
        raise RuntimeError(f"PRTGRADE_CASE_UIDS={spec!r}: expected FIRST-LAST "
                           "(two uids, e.g. 61184-65519)") from None
    if not 0 < first <= last < 2**32 - 1:
        raise RuntimeError(f"PRTGRADE_CASE_UIDS={spec!r}: expected 0 < FIRST <= LAST < 2^32-1")
    return first, last


def _lock_dir() -> Path:
    d = LOCK_DIR if LOCK_DIR.parent.is_dir() else Path("/tmp") / LOCK_DIR.name
    d.mkdir(mode=0o700, exist_ok=True)
    st = d.lstat()  # a folder a step made there first (a /tmp one) is not ours to trust
    if not (stat.S_ISDIR(st.st_mode) and st.st_uid == os.geteuid() and st.st_mode & 0o077 == 0):
        raise RuntimeError(f"{d}: not a 0700 folder of the grader's user: remove it")
    return d


def _uids_running() -> set[int]:
    """Owners of the processes now running (a uid that owns one is not free: a survivor of
    an earlier case where the fallback has no PID namespace)."""
    out = set()
    for p in os.listdir("/proc"):
        if p.isdigit():
            try:
                out.add(os.stat(f"/proc/{p}").st_uid)
            except OSError:
                pass
    return out


class Identities:
    """Claimed directories → (uid, gid); thread-safe (cases run in threads)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._held: dict[Path, tuple[int, int]] = {}  # directory → (uid, lock fd)

    def claim(self, path: Path) -> tuple[int, int]:
        """The identity of directory path, a fresh one if it has none yet."""
        path = Path(os.path.abspath(path))
        with self._lock:
            if path in self._held:
                return self._held[path][0], self._held[path][0]
            self._reclaim_gone()
            first, last = uid_range()
            busy = _uids_running() | {u for u, _ in self._held.values()}
            locks = _lock_dir()
            for uid in range(first, last + 1):
                if uid in busy or _has_passwd_entry(uid) or not _mapped(uid):
                    continue
                fd = os.open(locks / str(uid), os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o600)
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except BlockingIOError:
                    os.close(fd)
                    continue
                self._held[path] = (uid, fd)
                return uid, uid
        raise RuntimeError(f"no free uid for a case in {first}-{last} (PRTGRADE_CASE_UIDS): "
                           "all held by running cases or other graders")

    def lookup(self, path: Path) -> tuple[int, int] | None:
        """The identity of the claimed directory at or above path, None when there is none."""
        path = Path(os.path.abspath(path))
        with self._lock:
            for p in (path, *path.parents):
                if p in self._held:
                    return self._held[p][0], self._held[p][0]
        return None

    def release(self, path: Path) -> None:
        """Give back the identities of path and of the claimed directories below it."""
        path = Path(os.path.abspath(path))
        with self._lock:
            for p in [p for p in self._held if p == path or path in p.parents]:
                os.close(self._held.pop(p)[1])

    def _reclaim_gone(self) -> None:
        """Claims whose directory is gone (a case that ended without release)."""
        for p in [p for p in self._held if not p.exists()]:
            os.close(self._held.pop(p)[1])


def _mapped(uid: int) -> bool:
    """Whether uid exists in this user namespace (/proc/self/uid_map: a container's may map
    only some; setpriv and chown fail with EINVAL for the others)."""
    try:
        lines = Path("/proc/self/uid_map").read_text().splitlines()
    except OSError:
        return True
    for ln in lines:
        inside, _, count = (int(x) for x in ln.split())
        if inside <= uid < inside + count:
            return True
    return False


def _has_passwd_entry(uid: int) -> bool:
    try:
        pwd.getpwuid(uid)
        return True
    except KeyError:
        return False


IDENTITIES = Identities()
