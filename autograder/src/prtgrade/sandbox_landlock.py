"""The fallback's view: a Landlock ruleset (Linux >= 5.13, no privilege, no namespace).

Where bubblewrap cannot make namespaces (Docker's default seccomp profile refuses them to a
container without CAP_SYS_ADMIN: Gradescope's likely case) a fallback step saw the whole file
system its user may read and wrote wherever its user may write: /tmp, /var/tmp and /dev/shm
uncounted and kept after it (read back by the next case), the state's other folders. Landlock
restricts a process and everything it execs to the paths of a ruleset, whatever its uid, and
Docker's profile allows its three syscalls. So the fallback step gets the same view as under
bubblewrap: read and execute beneath the system folders and View.ro, read and write beneath
View.rw (and View.tmp), read and write of /dev/null & co; nothing else. From ABI 6 also no
abstract unix socket and no signal outside the step's own domain.

The rules are given to the seccomp loader (seccomp.loader_argv), which applies them after the
filter, in the fresh process that then execs the step (setpriv, prlimit, the step).
"""
from __future__ import annotations

import ctypes
import json
import os
from functools import lru_cache
from pathlib import Path

# landlock_create_ruleset, landlock_add_rule, landlock_restrict_self: the same number on every
# architecture (syscalls added after 5.1 are numbered alike).
_CREATE, _ADD, _RESTRICT = 444, 445, 446
_VERSION = 1  # LANDLOCK_CREATE_RULESET_VERSION

# Read-only folders of the system (as bubblewrap's view: sandbox._system_args), the /etc
# entries are added by the caller; /proc whole (a step reads /proc/self; another uid's
# /proc/PID shows its command line, as without namespaces anyway).
SYSTEM_RO = ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32",
             "/sys/devices/system/cpu", "/proc", "/dev")
# Devices a step may write (a shell's `> /dev/null`, a program's /dev/tty probe).
DEVICES_RW = ("/dev/null", "/dev/zero", "/dev/full", "/dev/random", "/dev/urandom", "/dev/tty")


@lru_cache(maxsize=1)
def abi() -> int:
    """The kernel's Landlock ABI version, 0 where it has none (or Landlock is off)."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        v = libc.syscall(_CREATE, None, ctypes.c_size_t(0), ctypes.c_uint32(_VERSION))
    except (OSError, AttributeError):
        return 0
    return max(0, int(v))


def rules(ro: list[Path], rw: list[Path], etc: tuple[str, ...]) -> str:
    """The ruleset for one step (JSON, read by _APPLY in the loader): ro and the system
    read-only, rw writable. Paths that do not exist are left out (the loader would fail)."""
    def existing(paths) -> list[str]:
        return [str(p) for p in paths if os.path.exists(p)]
    return json.dumps({"abi": abi(), "ro": existing(list(SYSTEM_RO) + [f"/etc/{e}" for e in etc]
                                                   + [str(p) for p in ro]),
                       "rw": existing([str(p) for p in rw] + list(DEVICES_RW))})


# Runs inside the loader (after no_new_privs and the seccomp filter), argv[2] = rules().
# Access bits of <linux/landlock.h>: EXECUTE 1, WRITE_FILE 2, READ_FILE 4, READ_DIR 8,
# REMOVE_DIR 16, REMOVE_FILE 32, MAKE_CHAR 64, MAKE_DIR 128, MAKE_REG 256, MAKE_SOCK 512,
# MAKE_FIFO 1024, MAKE_BLOCK 2048, MAKE_SYM 4096 (ABI 1), REFER 8192 (2), TRUNCATE 16384 (3).
# A rule on a file may hold only the file rights (EXECUTE, WRITE_FILE, READ_FILE, TRUNCATE).
APPLY = r"""
import json
spec = json.loads(sys.argv[2])
v = spec["abi"]
handled = (1 << 13) - 1 | (8192 if v >= 2 else 0) | (16384 if v >= 3 else 0)
file_rights = 1 | 2 | 4 | (16384 if v >= 3 else 0)
class Ruleset(ctypes.Structure):
    _fields_ = [("fs", ctypes.c_uint64), ("net", ctypes.c_uint64), ("scoped", ctypes.c_uint64)]
class Beneath(ctypes.Structure):
    _pack_ = 1
    _fields_ = [("allowed", ctypes.c_uint64), ("fd", ctypes.c_int32)]
attr = Ruleset(handled, 0, 3 if v >= 6 else 0)  # scoped: abstract unix sockets, signals
size = 24 if v >= 6 else 16 if v >= 4 else 8
rs = libc.syscall(444, ctypes.byref(attr), ctypes.c_size_t(size), ctypes.c_uint32(0))
if rs < 0:
    sys.exit(f"prtgrade: landlock ruleset refused: {os.strerror(ctypes.get_errno())}")
for kind, rights in (("ro", 1 | 4 | 8), ("rw", handled)):
    for p in spec[kind]:
        try:  # one that is gone (or hidden by a mount namespace) is simply not granted
            fd = os.open(p, os.O_PATH | os.O_CLOEXEC)
        except FileNotFoundError:
            continue
        allowed = rights if os.path.isdir(p) else rights & file_rights
        b = Beneath(allowed, fd)
        if libc.syscall(445, ctypes.c_int(rs), ctypes.c_int(1), ctypes.byref(b),
                        ctypes.c_uint32(0)) != 0:
            sys.exit(f"prtgrade: landlock rule for {p} refused: "
                     f"{os.strerror(ctypes.get_errno())}")
        os.close(fd)
if libc.syscall(446, ctypes.c_int(rs), ctypes.c_uint32(0)) != 0:
    sys.exit(f"prtgrade: landlock refused: {os.strerror(ctypes.get_errno())}")
os.close(rs)
"""
