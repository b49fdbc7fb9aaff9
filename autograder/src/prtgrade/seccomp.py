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
from dataclasses import dataclass
from functools import lru_cache


# A seccomp filter (classic BPF over struct seccomp_data) for the step: unshare() and clone()
# with CLONE_NEWUSER fail with EPERM, clone3() (whose flags it cannot read) with ENOSYS, so
# glibc falls back to clone() for threads and fork; another ABI's syscalls (i386, x32) fail.
# Without it a step (nobody, no capabilities) made its own user and mount namespace and a tmpfs
# of half the RAM there, outside every budget. (syscall numbers of unshare, clone, clone3,
# socket; then shmget, semget, msgget, mq_open: IPC objects that outlive their maker)
_SYSCALLS = {"x86_64": (0xC000003E, 272, 56, 435, 41, (29, 64, 68, 240)),
             "aarch64": (0xC00000B7, 97, 220, 435, 198, (194, 190, 186, 180))}
_CLONE_NEWUSER = 0x10000000
_AF_UNIX = 1


@dataclass(frozen=True)
class Rule:
    """One syscall's verdict: errno `err` when the test holds, else allowed. Tests read the
    low 32 bits of args[arg] (the kernel's int or flag word on little-endian x86_64/aarch64):
    `any_bit` any bit of k set, `not_equal` a value other than k; no arg: always."""

    nr: int
    err: int
    arg: int | None = None
    any_bit: int = 0
    not_equal: int | None = None


def assemble(arch: int, rules: list[Rule], x32_guard: bool) -> bytes:
    """The classic BPF program of rules for one audit arch: another arch's syscalls (and, with
    x32_guard, x86_64's x32 ABI: numbers from 0x40000000) fail with EPERM; a syscall without a
    rule is allowed."""
    import struct

    ld, jeq, jge, jset, ret = 0x20, 0x15, 0x35, 0x45, 0x06
    allow = 0x7FFF0000
    # (code, jump-if-true label, jump-if-false label, k); labels: next instruction = None
    prog: list[tuple[int, str | None, str | None, int]] = [
            (ld, None, None, 4),  # arch
            (jeq, None, f"e{errno.EPERM}", arch),
            (ld, None, None, 0)]  # syscall number
    if x32_guard:
        prog.append((jge, f"e{errno.EPERM}", None, 0x40000000))
    for i, r in enumerate(rules):
        prog.append((jeq, f"r{i}" if r.arg is not None else f"e{r.err}", None, r.nr))
    prog.append((ret, None, None, allow))
    labels: dict[str, int] = {}
    for i, r in enumerate(rules):
        if r.arg is None:
            continue
        labels[f"r{i}"] = len(prog)
        prog.append((ld, None, None, 16 + 8 * r.arg))
        if r.not_equal is not None:
            prog.append((jeq, "allow", f"e{r.err}", r.not_equal))
        else:
            prog += [(jset, f"e{r.err}", None, r.any_bit), (ret, None, None, allow)]
    labels["allow"] = len(prog)
    prog.append((ret, None, None, allow))
    for err in sorted({errno.EPERM} | {r.err for r in rules}):
        labels[f"e{err}"] = len(prog)
        prog.append((ret, None, None, 0x00050000 | err))
    out = b""
    for i, (code, jt, jf, k) in enumerate(prog):
        rel = [0 if t is None else labels[t] - i - 1 for t in (jt, jf)]
        if max(rel) > 255:
            raise ValueError("seccomp filter too long for an 8-bit jump")
        out += struct.pack("=HBBI", code, rel[0], rel[1], k)
    return out


@lru_cache(maxsize=2)
def no_userns_filter(bare: bool = False) -> bytes | None:
    """The filter program (bwrap --seccomp reads it from an fd), None on other machines.
    bare: the step has no network and IPC namespace of its own (the fallback where unshare may
    not make one: Docker's default seccomp profile refuses it), so socket() of any family but
    AF_UNIX fails with EPERM too (a step reached the network: the hidden cases could be sent
    away), and so do SysV shmget/semget/msgget and mq_open (a 1 GiB segment stayed after its
    step: memory no limit counts, and a channel to the next case)."""
    import platform

    machine = platform.machine()
    if machine not in _SYSCALLS:
        return None
    arch, unshare, clone, clone3, socket, ipc = _SYSCALLS[machine]
    rules = [Rule(clone3, errno.ENOSYS), Rule(unshare, errno.EPERM, 0, _CLONE_NEWUSER),
             Rule(clone, errno.EPERM, 0, _CLONE_NEWUSER)]
    if bare:
        rules.append(Rule(socket, errno.EPERM, 0, not_equal=_AF_UNIX))
        rules += [Rule(nr, errno.EPERM) for nr in ipc]
    return assemble(arch, rules, x32_guard=machine == "x86_64")


# Installs no_userns_filter() (hex in argv[1], after no_new_privs), then the Landlock ruleset
# of argv[2] ("-": none; sandbox_landlock.APPLY) and execs the rest of its argv: a fresh
# single-threaded process of the grader's own Python (still as the grader's user), since a
# preexec_fn is unsafe while the grader runs cases in threads.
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
if sys.argv[2] != "-":
    exec(compile(LANDLOCK, "landlock", "exec"))
os.execvp(sys.argv[3], sys.argv[3:])
"""


def loader_argv(filt: bytes, landlock: str | None = None) -> list[str]:
    """The command prefix that installs filt (no_new_privs first), then the Landlock ruleset
    landlock (sandbox_landlock.rules(); None: none), and execs the rest of argv."""
    from .sandbox_landlock import APPLY

    code = _SECCOMP_LOADER.replace("exec(compile(LANDLOCK,", f"exec(compile({APPLY!r},")
    return [_loader_python(), "-I", "-c", code, filt.hex(), landlock or "-"]
