"""Parse an EXR a student's step wrote in a sandboxed child, never in the grader.

The rendered `image.exr` of the shader part is bytes the student's binary chose: any program
the student compiles can write any file there. OpenEXR is a large C++ decoder (a dozen
compression codecs, tiled and deep layouts) with a history of memory-safety bugs in exactly
that code, and the grader runs as root. Parsed in the grader's own process, one crafted file
would run the student's code as the grader, with the expected data and the results in reach.

So the bytes are copied into a fresh directory and parsed by a short Python program run as an
untrusted step (sandbox.run_step: the same namespaces, user, seccomp filter and limits as the
student's own steps), which writes the pixels as a plain float32 `.npy`. The grader then reads
that with NumPy's `.npy` reader (no pickles, size-capped, no link followed: compare.load_npy)
and checks its shape. A child the file takes over gains nothing: all it can do is write pixels,
which the student's binary could have rendered anyway.

Cost: one step, ~0.3 s (interpreter, NumPy and OpenEXR imports), a few per submission.
"""
from __future__ import annotations

import functools
import importlib.machinery
import inspect
import os
import shutil
import sys
import tempfile
import threading
from pathlib import Path

import numpy as np

from . import sandbox
from .compare import MAX_NPY_BYTES, load_npy

CHILD_TIMEOUT_S = 60.0
# The child needs no process of its user's: one thread (NumPy's OpenBLAS would start one per
# core), and a process limit above any student step's (sandbox.Limits.nproc, 512). RLIMIT_NPROC
# counts a uid's processes machine-wide, and every bwrap step was `nobody`: a case running beside
# (--jobs) that held its 512 made the child fail to start its threads (it runs as a uid of its
# own now, the limit stays as a margin).
CHILD_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
CHILD_NPROC = 4096
# Entries the child's directory may hold: in.exr, out.npy and a few more (a parser taken over
# by a crafted file wrote into a folder on the host's disk that nothing counted).
CHILD_FILES = 64

def exr_rgb(path: str):
    """[H, W, 3] float32: an EXR file's R, G, B (an RGB or RGBA channel, or three planes).
    ValueError naming the missing channels. Self-contained: the sandboxed child runs this very
    function, sent as source (inspect.getsource), since it sees none of the grader's code."""
    import numpy as np
    import OpenEXR

    with OpenEXR.File(path) as f:
        ch = f.channels()
        for packed in ("RGB", "RGBA"):
            if packed in ch:
                return np.asarray(ch[packed].pixels, dtype=np.float32)[..., :3]
        missing = [c for c in ("R", "G", "B") if c not in ch]
        if missing:
            raise ValueError(f"no channel {', '.join(missing)} (it has "
                             f"{', '.join(sorted(ch)) or 'none'})")
        return np.stack([np.asarray(ch[c].pixels, dtype=np.float32) for c in ("R", "G", "B")],
                        axis=-1)


# The child's argv: the count n of module directories, those n directories (the grader's own
# site-packages: the child runs isolated, -I, and finds NumPy and OpenEXR only there), then the
# input and the output path. Each is its own argument: the fallback sandbox keeps what argv
# names under /tmp visible (a release unpacked in /tmp has its .venv there).
_CHILD = inspect.getsource(exr_rgb) + r"""
import sys
n = int(sys.argv[1])
sys.path[:0] = sys.argv[2:2 + n]
src, dst = sys.argv[2 + n], sys.argv[3 + n]
import numpy as np
try:
    a = exr_rgb(src)
except Exception as e:
    print(f"prtgrade-exr: {type(e).__name__}: {e}", file=sys.stderr)
    sys.exit(1)
np.save(dst, np.ascontiguousarray(a, dtype=np.float32), allow_pickle=False)
"""


def _module_dirs() -> list[Path]:
    """The directories NumPy and OpenEXR are imported from in the grader (site-packages)."""
    dirs: list[Path] = []
    for name in ("numpy", "OpenEXR"):
        spec = importlib.machinery.PathFinder.find_spec(name)  # on sys.path, not sys.modules
        if spec is None or spec.origin is None:
            raise RuntimeError(f"the grader's Python lacks {name}")
        origin = Path(spec.origin)
        d = origin.parent.parent if origin.name == "__init__.py" else origin.parent
        if d not in dirs:
            dirs.append(d)
    return dirs


def _interpreter_dirs() -> list[Path]:
    """The interpreter's own installation when it is not the system's (/usr is in every
    step's view): a pyenv or other build elsewhere has its standard library there."""
    base = Path(sys.base_prefix).resolve()
    return [] if base.parts[:2] == ("/", "usr") else [base]


def _parse_in_child(data: bytes, name: str) -> np.ndarray:
    dirs = _module_dirs()
    python = os.path.realpath(sys.executable)  # not the venv's link: -I, no env, no user site
    d = Path(tempfile.mkdtemp(prefix="prtgrade-exr-"))
    try:
        os.chmod(d, 0o755)
        (d / "in.exr").write_bytes(data)
        # A uid of its own (sandbox_identity), as a case's: its processes are its alone
        # (RLIMIT_NPROC), and where the fallback has no PID namespace run_step kills them all
        # after it (as `nobody` a process it double-forked outlived the parse). d becomes 0700.
        sandbox.give_to_sandbox(d, own_identity=True)
        argv = [python, "-I", "-c", _CHILD, str(len(dirs)), *map(str, dirs),
                str(d / "in.exr"), str(d / "out.npy")]
        # What the child may write (d lies on the host's disk, outside every budget): the
        # pixels and a little, counted while it runs and after it, as a student's step is.
        quota = sandbox.Quota([d], files=CHILD_FILES, nbytes=len(data) + MAX_NPY_BYTES + (1 << 20))
        r = sandbox.run_step(argv, cwd=d, env=dict(CHILD_ENV),
                             limits=sandbox.Limits(timeout_s=CHILD_TIMEOUT_S,
                                                   file_size=MAX_NPY_BYTES, nproc=CHILD_NPROC),
                             view=sandbox.View(rw=[d], ro=_interpreter_dirs() + dirs),
                             quota=quota)
        r.refused = r.refused or sandbox.quota_exceeded(quota, None).replace(
            "killed and refused", "refused")
        if not r.ok:
            lines = [ln for ln in r.tail(2000).splitlines() if ln.strip()]
            why = r.refused or next((ln.split("prtgrade-exr: ", 1)[1] for ln in reversed(lines)
                                     if "prtgrade-exr: " in ln), None)
            if why is None:
                why = r.describe() + (f": {lines[-1][:300]}" if lines else "")
            raise ValueError(f"{name} is not a readable EXR ({why})")
        pixels, err = load_npy(d / "out.npy")
        if pixels is None:
            raise ValueError(f"{name} is not a readable EXR ({err})")
        if pixels.dtype != np.float32 or pixels.ndim != 3 or pixels.shape[2] != 3:
            raise ValueError(f"{name} is not a readable EXR (pixels of shape {pixels.shape}, "
                             f"dtype {pixels.dtype})")
        return pixels
    finally:
        sandbox.take_back(d)
        shutil.rmtree(d, ignore_errors=True)


_PROBE = np.array([[[0.25, 0.5, 2.0]]], dtype=np.float32)


_PROBE_LOCK = threading.Lock()


def child_works() -> str | None:
    """None when a sandboxed child parses a known 1×1 EXR right, else why not (probed once
    per grader process, under a lock: cases and batch workers run in threads). The fallback
    sandbox runs the child as a uid of its own, which must be able to run the interpreter and
    read NumPy and OpenEXR where they are installed: a checkout or an interpreter under a 0700
    home directory is out of its reach.
    grade_submission asks before any student step of the grader runs: the answer decides for
    the whole process whether images are parsed in it, and a student's step running beside the
    probe (--jobs: one holding the sandbox user's processes, or all the CPU past the child's
    timeout) made it fail, and every later image, a crafted one included, went to OpenEXR in
    the grader (test_attacks6.py). The answer is kept per sandbox mechanism: a grader has one,
    but a test that forces the fallback must not leave its answer to the tests after it."""
    with _PROBE_LOCK:
        return _child_works(sandbox.mechanism())


@functools.cache
def _child_works(mechanism: str) -> str | None:
    """The probe under `mechanism` (only the cache's key: sandbox.mechanism() decides)."""
    from .envmaps import write_exr

    with tempfile.TemporaryDirectory(prefix="prtgrade-exr-probe-") as t:
        path = write_exr(Path(t) / "probe.exr", _PROBE)
        try:
            got = _parse_in_child(path.read_bytes(), "probe.exr")
        except ValueError as e:
            return str(e)
    return None if np.array_equal(got, _PROBE) else f"the probe image came back as {got!r}"


def parse_untrusted_exr(data: bytes, name: str = "image.exr") -> np.ndarray:
    """The [H, W, 3] float32 pixels of EXR bytes a student's step wrote, parsed in a sandboxed
    child. ValueError "<name> is not a readable EXR (why)" for anything else: a file OpenEXR
    refuses, a child that crashed, timed out or ran out of memory, or pixels of another shape.
    Where the child cannot run at all here (child_works), the bytes are parsed in this process,
    as before, with one warning: a grade is never lost to the sandbox's own set-up."""
    why = child_works()
    if why is None:
        return _parse_in_child(data, name)
    _warn_in_process(why)
    from .envmaps import read_exr

    with tempfile.NamedTemporaryFile(suffix=".exr") as tmp:
        tmp.write(data)
        tmp.flush()
        try:
            return read_exr(Path(tmp.name))
        except Exception as e:  # noqa: BLE001 — any parse failure is the student's file
            why = str(e) if isinstance(e, ValueError) else f"{type(e).__name__}: {e}"
            raise ValueError(f"{name} is not a readable EXR ({why})") from e


@functools.cache
def _warn_in_process(why: str) -> None:
    print("prtgrade: warning: students' EXR images are parsed in the grader's own process "
          f"here: the sandboxed parser does not run ({why}). Grade under bubblewrap, or make "
          "the interpreter and the virtual environment readable by the sandbox user.",
          file=sys.stderr, flush=True)
