"""Compare a student's array with the expected one: structure first, then numbers.

Order of checks (the first that fails decides the message):
  file missing / unreadable → shape → dtype → NaN/Inf (first index) → all zeros
  ("not implemented yet") → tolerance. The tolerance is scale-aware:
      max |s − e| ≤ rtol · max(max |e|, tiny)
  i.e. relative to the array's largest expected magnitude (entries near zero would make a
  per-entry relative error meaningless). The worst entries are listed for the report.
"""
from __future__ import annotations

import errno
import io
import os
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

MAX_NPY_BYTES = 256 << 20


@dataclass
class Verdict:
    ok: bool
    message: str
    metrics: dict[str, Any] = field(default_factory=dict)
    worst: list[dict[str, Any]] = field(default_factory=list)
    structural: bool = False  # failed before numbers could be compared


class _LinkOnTheWay(Exception):
    def __init__(self, name: str):
        super().__init__(name)
        self.name = name


def _open_without_links(path: Path) -> int:
    """A read-only fd of path, opened folder by folder from / without following a link a
    step could have made: a link owned by another user than root on the way raises
    _LinkOnTheWay when the grader is root (the case directory's folders are the student's; a
    survivor could swap `out/` for a link to a folder of its choosing between two reads).
    root's own links (a system's /home → /usr/home) are followed, and so is every link where
    the grader is not root: its steps then run as its own user, and no link could take it
    anywhere that user cannot already read. The file itself: O_NOFOLLOW (ELOOP on a link)."""
    parts = Path(os.path.abspath(path)).parts
    flags = os.O_PATH | os.O_DIRECTORY | os.O_CLOEXEC
    fd = os.open("/", flags)
    try:
        for i, name in enumerate(parts[1:-1]):
            try:
                nfd = os.open(name, flags | os.O_NOFOLLOW, dir_fd=fd)
            except OSError as e:
                if e.errno not in (errno.ELOOP, errno.ENOTDIR):
                    raise
                st = os.lstat(name, dir_fd=fd)
                if not stat.S_ISLNK(st.st_mode):
                    raise
                if os.geteuid() == 0 and st.st_uid != 0:
                    raise _LinkOnTheWay(name) from None
                nfd = os.open(os.path.realpath(os.path.join(*parts[:i + 2])), flags)
            os.close(fd)
            fd = nfd
        return os.open(parts[-1], os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC,
                       dir_fd=fd)
    finally:
        os.close(fd)


def read_output(path: Path, limit: int) -> tuple[bytes | None, str]:
    """(the bytes of a file a student's step wrote, "") or (None, why). Opened once, not
    following a link on the way or at the end (_open_without_links), and read through that
    descriptor: a step that left a link (or a survivor that swaps the file, or a folder on its
    way, for one after the checks, where the fallback has no PID namespace to end it) does
    not make the grader read a file of its choosing; a FIFO does not block it."""
    path = Path(path)
    try:
        fd = _open_without_links(path)
    except _LinkOnTheWay as e:
        return None, f"{e.name} is a symbolic link, not the folder your code writes {path.name} in"
    except FileNotFoundError:
        return None, f"{path.name} was not written"
    except OSError as e:
        if e.errno == errno.ELOOP:
            return None, f"{path.name} is a symbolic link, not the file your code writes"
        return None, f"{path.name} cannot be read ({e.strerror})"
    with os.fdopen(fd, "rb") as f:
        st = os.fstat(f.fileno())
        if not stat.S_ISREG(st.st_mode):
            return None, f"{path.name} was not written (it is not a regular file)"
        if st.st_size > limit:
            return None, f"{path.name} is {st.st_size >> 20} MiB, larger than any valid result"
        return f.read(limit + 1)[:limit], ""


def load_npy(path: Path) -> tuple[np.ndarray | None, str]:
    """(array, "") or (None, why). Never unpickles; refuses absurd sizes and links
    (read_output), and whatever is not one array (a zip of them, which np.load opens lazily:
    the grader's checks raised on it, a "grader error" for the student's file)."""
    data, err = read_output(path, MAX_NPY_BYTES)
    if data is None:
        return None, err
    name = Path(path).name
    try:
        a = np.load(io.BytesIO(data), allow_pickle=False)
    except Exception as e:  # noqa: BLE001 — any parse failure is the student's file
        return None, f"{name} is not a valid .npy file ({type(e).__name__}: {e})"
    if not isinstance(a, np.ndarray):  # a zip (np.savez) opens as a lazy NpzFile of arrays
        if hasattr(a, "close"):
            a.close()
        return None, (f"{name} is not a valid .npy file (it is a zip of arrays, an .npz: "
                      "save one array with np.save / prtlab's writer)")
    return a, ""


def fmt_pair(expected: float, got: float, min_digits: int = 6) -> tuple[str, str]:
    """expected and got with the fewest significant digits (≥ min_digits, ≤ 17) at which they
    differ, plus one: "expected -1.3990441100, got -1.3990441112" for a 1e-9 difference, where
    9 digits would print the same number twice (trailing zeros kept once digits were added,
    so the two line up). Equal numbers get min_digits."""
    e, g = float(expected), float(got)
    for p in range(min_digits, 18):
        a, b = f"{e:.{p}g}", f"{g:.{p}g}"
        if a != b:
            if p == min_digits:
                return a, b
            q = min(p + 1, 17)
            return f"{e:#.{q}g}", f"{g:#.{q}g}"
    return f"{e:.{min_digits}g}", f"{g:.{min_digits}g}"


def fmt_above(value: float, limit: float) -> str:
    """value in e-notation with ≥ 3 decimals, more where needed to print it unequal to limit:
    "1.0000004e-09" exceeds 1e-09, never "1.000e-09"."""
    for d in range(3, 17):
        a = f"{value:.{d}e}"
        if a != f"{limit:.{d}e}":
            return a
    return f"{value:.16e}"


def _fmt_index(idx: tuple[int, ...], labels: tuple[str, ...]) -> str:
    return ", ".join(f"{lab} {i}" for lab, i in zip(labels, idx))


def worst_entries(got: np.ndarray, exp: np.ndarray, labels: tuple[str, ...], n: int = 8):
    diff = np.abs(got.astype(np.float64) - exp.astype(np.float64))
    flat = np.argsort(diff, axis=None)[::-1][:n]
    rows = []
    for f in flat:
        idx = np.unravel_index(f, diff.shape)
        rows.append({"where": _fmt_index(tuple(int(i) for i in idx), labels),
                     "expected": float(exp[idx]), "got": float(got[idx]),
                     "abs_err": float(diff[idx])})
    return rows


def compare_arrays(got: np.ndarray | None, exp: np.ndarray, *, rtol: float, what: str,
                   dtype: np.dtype | str, labels: tuple[str, ...], load_error: str = "",
                   tiny: float = 1e-30) -> Verdict:
    if got is None:
        return Verdict(False, f"{what}: {load_error}", structural=True)
    if got.shape != exp.shape:
        return Verdict(False, f"{what}: wrong shape {tuple(got.shape)}, expected "
                              f"{tuple(exp.shape)} ({' × '.join(labels)})", structural=True)
    if got.dtype != np.dtype(dtype):
        return Verdict(False, f"{what}: wrong dtype {got.dtype}, expected {np.dtype(dtype)}",
                       structural=True)
    bad = ~np.isfinite(got)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        kind = "NaN" if np.isnan(got[idx]) else "Inf"
        return Verdict(False, f"{what}: your result contains {kind} at {_fmt_index(idx, labels)}"
                              f" ({int(bad.sum())} non-finite entries in all)", structural=True)
    scale = max(float(np.abs(exp).max(initial=0.0)), tiny)
    if not np.any(got) and np.any(exp):
        return Verdict(False, f"{what}: all zeros — not implemented yet?",
                       metrics={"scale": scale}, structural=True)
    err = float(np.abs(got.astype(np.float64) - exp.astype(np.float64)).max(initial=0.0))
    rel = err / scale
    metrics = {"max_abs_err": err, "scale": scale, "rel_err": rel, "rtol": rtol}
    worst = worst_entries(got, exp, labels)
    if rel <= rtol:
        return Verdict(True, f"{what}: matches (max error {rel:.2e} of the largest value, "
                             f"tolerance {rtol:.0e})", metrics, worst)
    return Verdict(False, f"{what}: max error {fmt_above(rel, rtol)} of the largest value "
                          f"exceeds the tolerance {rtol:g}", metrics, worst)
