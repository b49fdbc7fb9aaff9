"""The seccomp filter every student step runs under: no new user namespace.

Without it a step (nobody, no capabilities) made its own user and mount namespace and a tmpfs of
half the RAM there, outside every budget. bwrap loads it from an fd (--seccomp); the fallback
runs the step through loader_argv(), a fresh interpreter that installs it and execs the step.
sandbox.step_filter() says whether this kernel loads it (probed once).
"""
from __future__ import annotations

import errno
import os
import sys
from functools import lru_cache


# A seccomp filter (classic BPF over struct seccomp_data) for the step: unshare() and clone()
# with CLONE_NEWUSER fail with EPERM, clone3() (whose flags it cannot read) with ENOSYS, so
# glibc falls back to clone() for threads and fork; another ABI's syscalls (i386, x32) fail.
# Without it a step (nobody, no capabilities) made its own user and mount namespace and a tmpfs
# of half the RAM there, outside every budget. (syscall numbers of unshare, clone, clone3)
_SYSCALLS = {"x86_64": (0xC000003E, 272, 56, 435), "aarch64": (0xC00000B7, 97, 220, 435)}
_CLONE_NEWUSER = 0x10000000


@lru_cache(maxsize=1)
def no_userns_filter() -> bytes | None:
    """The filter program (bwrap --seccomp reads it from an fd), None on other machines."""
    import platform
    import struct

    machine = platform.machine()
    if machine not in _SYSCALLS:
        return None
    arch, unshare, clone, clone3 = _SYSCALLS[machine]
    ld, jeq, jge, jset, ret = 0x20, 0x15, 0x35, 0x45, 0x06
    allow, eperm, enosys = 0x7FFF0000, 0x00050000 | errno.EPERM, 0x00050000 | errno.ENOSYS
    # (code, jump-if-true label, jump-if-false label, k); labels: next instruction = None
    prog: list[tuple[int, str | None, str | None, int]] = [
            (ld, None, None, 4),  # arch
            (jeq, None, "eperm", arch),
            (ld, None, None, 0)]  # syscall number
    if machine == "x86_64":
        prog.append((jge, "eperm", None, 0x40000000))  # the x32 ABI
    prog += [(jeq, "enosys", None, clone3),
             (jeq, "flags", None, unshare),
             (jeq, "flags", None, clone),
             (ret, None, None, allow)]
    labels = {"flags": len(prog)}
    prog += [(ld, None, None, 16),  # args[0], low 32 bits (little-endian)
             (jset, "eperm", None, _CLONE_NEWUSER),
             (ret, None, None, allow)]
    labels["eperm"] = len(prog)
    prog.append((ret, None, None, eperm))
    labels["enosys"] = len(prog)
    prog.append((ret, None, None, enosys))
    out = b""
    for i, (code, jt, jf, k) in enumerate(prog):
        rel = [0 if t is None else labels[t] - i - 1 for t in (jt, jf)]
        out += struct.pack("=HBBI", code, rel[0], rel[1], k)
    return out


# Installs no_userns_filter() (hex in argv[1], after no_new_privs) and execs the rest of its
# argv: a fresh single-threaded process of the grader's own Python (still as the grader's
# user), since a preexec_fn is unsafe while the grader runs cases in threads.
def _loader_python() -> str:
    """The interpreter that loads the filter, by its real path: the step's private /tmp hides a
    virtual environment under /tmp (a release unpacked there: every fallback step failed with
    '.venv/bin/python: not found'), while the venv's python is a link to the system's. The
    loader needs only the standard library (-I: no site, no PYTHON* variables)."""
    return os.path.realpath(sys.executable)


# Python starts with SIGPIPE and SIGXFSZ ignored, and an ignored signal stays ignored across
# exec: the loader puts both back to their defaults first (a step past RLIMIT_FSIZE got EFBIG
# and went on instead of dying of SIGXFSZ, a writer to a closed pipe EPIPE instead of SIGPIPE).
_SECCOMP_LOADER = r"""import ctypes, os, signal, sys
signal.signal(signal.SIGPIPE, signal.SIG_DFL)
signal.signal(signal.SIGXFSZ, signal.SIG_DFL)
class Prog(ctypes.Structure):
    _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.c_char_p)]
code = bytes.fromhex(sys.argv[1])
libc = ctypes.CDLL(None, use_errno=True)
prog = Prog(len(code) // 8, code)
if libc.prctl(38, 1, 0, 0, 0) != 0 or libc.prctl(22, 2, ctypes.byref(prog), 0, 0) != 0:
    sys.exit(f"prtgrade: seccomp filter refused: {os.strerror(ctypes.get_errno())}")
os.execvp(sys.argv[2], sys.argv[2:])
"""


def loader_argv(filt: bytes) -> list[str]:
    """The command prefix that installs filt (no_new_privs first) and execs the rest of argv."""
    return [_loader_python(), "-I", "-c", _SECCOMP_LOADER, filt.hex()]
