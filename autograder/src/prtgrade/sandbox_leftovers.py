"""What a step left in its directory, made safe for the grader to walk and read.

flatten() moves folders nested deeper than MAX_DEPTH (or past MAX_REL_PATH characters) up to
the top, so os.walk, shutil.rmtree and paths handle them; scrub() removes everything that is not
a regular file or a directory (links, FIFOs, sockets, devices) and files with extra hard links,
so the grader never reads through something a student planted. Neither follows a link.
"""
from __future__ import annotations

import os
import re
import stat
from pathlib import Path

from .sandbox_quota import CASE_INODES, MAX_DEPTH, MAX_REL_PATH

_DIR_FLAGS = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW


def _open_chain(root_fd: int, chain: list[str]) -> int | None:
    """An fd of root/chain[0]/chain[1]/…, each opened relative to the last (no long paths,
    no links followed); None when a step of it is gone or not a folder."""
    fd = os.dup(root_fd)
    try:
        for name in chain:
            nfd = os.open(name, _DIR_FLAGS, dir_fd=fd)
            os.close(fd)
            fd = nfd
    except OSError:
        os.close(fd)
        return None
    return fd


def flatten(root: Path) -> int:
    """Move every folder below root nested deeper than MAX_DEPTH (or past MAX_REL_PATH
    characters) up to root's top level, as .prtgrade-deep-N, so that os.walk, shutil.rmtree
    and paths handle what a step left (2100 nested one-letter folders raised RecursionError
    in both). Iterative, by fds, links not followed. Returns how many folders moved."""
    try:
        root_fd = os.open(root, _DIR_FLAGS)
    except OSError:
        return 0
    moved = serial = 0
    todo: list[list[str]] = [[]]
    try:
        while todo:
            chain = todo.pop()
            fd = _open_chain(root_fd, chain)
            if fd is None:
                continue
            try:
                with os.scandir(fd) as it:
                    subdirs = [e.name for e in it if e.is_dir(follow_symlinks=False)]
                length = sum(len(n) + 1 for n in chain)
                for name in subdirs:
                    if len(chain) < MAX_DEPTH and length + len(name) < MAX_REL_PATH:
                        todo.append(chain + [name])
                        continue
                    new = ""
                    for _ in range(2 * CASE_INODES):  # a free name at the top (the step took some?)
                        new = f".prtgrade-deep-{serial}"
                        serial += 1
                        try:
                            os.rename(name, new, src_dir_fd=fd, dst_dir_fd=root_fd)
                            break
                        except FileNotFoundError:
                            new = ""
                            break
                        except OSError:
                            new = ""
                    if new:
                        moved += 1
                        todo.append([new])
            except OSError:
                pass
            finally:
                os.close(fd)
    finally:
        os.close(root_fd)
    return moved



def scrub(path: Path) -> list[str]:
    """Remove what a step left in its directory that is not a regular file or a directory
    (symbolic links, FIFOs, sockets, devices), without following anything; hard-linked files
    lose their extra names too. Returns the removed paths, relative to `path`: the grader then
    never reads through a link a student planted (say light.npy → the expected data)."""
    removed: list[str] = []
    path = Path(path)
    for root, dirs, files in os.walk(path, followlinks=False):
        for name in list(dirs) + files:
            p = os.path.join(root, name)
            try:
                st = os.lstat(p)
            except FileNotFoundError:
                continue
            if stat.S_ISDIR(st.st_mode):
                continue
            if stat.S_ISREG(st.st_mode) and st.st_nlink == 1:
                continue
            os.unlink(p)
            if name in dirs:
                dirs.remove(name)
            removed.append(os.path.relpath(p, path))
    # Shown in the feedback and on terminals: a name may hold any byte but / and NUL.
    return sorted(_printable(r) for r in removed)


_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f]")


def _printable(name: str) -> str:
    """A file name for display: control characters as U+FFFD, bytes that are not UTF-8 as ?."""
    return _CONTROL.sub("\ufffd", name.encode("utf-8", "replace").decode("utf-8"))


def dir_size(path: Path) -> int:
    total = 0
    for root, _, files in os.walk(path):
        for name in files:
            try:
                total += os.lstat(os.path.join(root, name)).st_size
            except FileNotFoundError:
                pass
    return total
