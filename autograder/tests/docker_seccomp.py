"""Docker's default seccomp profile, simulated: the syscalls it refuses a container that lacks
CAP_SYS_ADMIN (and the other capabilities Docker does not grant by default), as a filter for
seccomp.assemble().

Read from moby/profiles seccomp/default.json (its rules evaluated for x86_64 and Docker's
default capability set, test_sandbox.DOCKER_CAPS; the syscall numbers are Debian 12's
asm/unistd_64.h): EPERM for namespaces and mounts (unshare, setns, mount, umount2,
pivot_root, the new mount API), keys, bpf, perf_event_open, io_uring, userfaultfd, kcmp,
pidfd_getfd and the rest below; clone() with any namespace flag EPERM, clone3() ENOSYS (the
profile's own answer, so that glibc falls back to clone()). What is not simulated: the
profile's EPERM for syscalls newer than it knows (all allowed here), socket(AF_VSOCK) and the
personality() arguments it refuses. Under it bwrap cannot make a namespace, so the grader runs
the fallback (mechanism "unshare", without even unshare's namespaces): the path a Gradescope
grade takes in a container with Docker's defaults.
"""
from __future__ import annotations

import errno
import platform

from prtgrade import seccomp

# x86_64 numbers of the syscalls the profile refuses outright with Docker's default caps.
REFUSED_X86_64 = {
    "syslog": 103, "uselib": 134, "ustat": 136, "sysfs": 139, "vhangup": 153, "pivot_root": 155,
    "_sysctl": 156, "acct": 163, "settimeofday": 164, "mount": 165, "umount2": 166,
    "swapon": 167, "swapoff": 168, "reboot": 169, "sethostname": 170, "setdomainname": 171,
    "iopl": 172, "ioperm": 173, "create_module": 174, "init_module": 175, "delete_module": 176,
    "get_kernel_syms": 177, "query_module": 178, "quotactl": 179, "nfsservctl": 180,
    "getpmsg": 181, "putpmsg": 182, "afs_syscall": 183, "tuxcall": 184, "security": 185,
    "lookup_dcookie": 212, "clock_settime": 227, "vserver": 236, "mbind": 237,
    "set_mempolicy": 238, "get_mempolicy": 239, "kexec_load": 246, "add_key": 248,
    "request_key": 249, "keyctl": 250, "migrate_pages": 256, "unshare": 272, "move_pages": 279,
    "perf_event_open": 298, "fanotify_init": 300, "open_by_handle_at": 304, "setns": 308,
    "kcmp": 312, "finit_module": 313, "kexec_file_load": 320, "bpf": 321, "userfaultfd": 323,
    "io_uring_setup": 425, "io_uring_enter": 426, "io_uring_register": 427, "open_tree": 428,
    "move_mount": 429, "fsopen": 430, "fsconfig": 431, "fsmount": 432, "fspick": 433,
    "pidfd_getfd": 438, "process_madvise": 440, "mount_setattr": 442, "quotactl_fd": 443,
    "set_mempolicy_home_node": 450,
}
CLONE_X86_64, CLONE3_X86_64 = 56, 435
# CLONE_NEWNS | NEWCGROUP | NEWUTS | NEWIPC | NEWUSER | NEWPID | NEWNET: the profile's mask
# (it allows clone() only where flags & mask == 0).
CLONE_NAMESPACES = 0x7E020000
AUDIT_ARCH_X86_64 = 0xC000003E


def docker_default_filter() -> bytes | None:
    """The simulated profile as a BPF program; None on machines other than x86_64."""
    if platform.machine() != "x86_64":
        return None
    rules = [seccomp.Rule(CLONE3_X86_64, errno.ENOSYS),
             seccomp.Rule(CLONE_X86_64, errno.EPERM, 0, CLONE_NAMESPACES)]
    rules += [seccomp.Rule(nr, errno.EPERM) for nr in sorted(REFUSED_X86_64.values())]
    return seccomp.assemble(AUDIT_ARCH_X86_64, rules, x32_guard=True)


# Installs the filter WITHOUT no_new_privs (as Docker's runtime does, while it still holds
# CAP_SYS_ADMIN: a container's processes may still gain privileges by exec), then execs the
# rest of argv (setpriv down to Docker's capabilities, then the tests).
_LOADER = r"""import ctypes, os, sys
class Prog(ctypes.Structure):
    _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.c_char_p)]
code = bytes.fromhex(sys.argv[1])
libc = ctypes.CDLL(None, use_errno=True)
prog = Prog(len(code) // 8, code)
if libc.prctl(22, 2, ctypes.byref(prog), 0, 0) != 0:
    sys.exit(f"docker_seccomp: filter refused: {os.strerror(ctypes.get_errno())}")
os.execvp(sys.argv[2], sys.argv[2:])
"""


def loader_prefix(python: str) -> list[str] | None:
    """The command prefix that runs the rest of argv under the simulated profile (as root with
    CAP_SYS_ADMIN: before the capabilities are dropped); None where it cannot be built."""
    filt = docker_default_filter()
    return None if filt is None else [python, "-I", "-c", _LOADER, filt.hex()]
