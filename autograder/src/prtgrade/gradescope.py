"""`prtgrade gradescope OUT.zip [--hidden] [--seed N]`: the Gradescope autograder bundle.

Zip root: setup.sh, run_autograder, source/ (the trusted repository: framework, reference,
assignments stubs + ALLOWLIST, autograder). Paths follow Gradescope's layout and can be
overridden for a local end-to-end run:
  PRTGRADE_SOURCE      (/autograder/source)       the unpacked source/
  PRTGRADE_SUBMISSION  (/autograder/submission)   the student's upload
  PRTGRADE_RESULTS     (/autograder/results)      results.json and report.html go here
  PRTGRADE_PYTHON      ($PRTGRADE_SOURCE/.venv/bin/python)
setup.sh installs the Debian packages and the venv (tools/bootstrap.sh), builds the
reference and the stub template and precomputes the expected data (`prtgrade warmup`), then
makes the source 0700 so the sandboxed student process cannot read it.
"""
from __future__ import annotations

import os
import stat
import zipfile
from pathlib import Path

from . import workspace
from .release import _autograder_files

SETUP_SH = r"""#!/usr/bin/env bash
# Gradescope runs this once when the autograder image is built.
set -euo pipefail
SRC=${PRTGRADE_SOURCE:-/autograder/source}
cd "$SRC"
tools/bootstrap.sh
PY=${PRTGRADE_PYTHON:-$SRC/.venv/bin/python}
PRTGRADE_ROOT="$SRC" "$PY" -m prtgrade warmup @HIDDEN@ --seed @SEED@
chmod 700 "$SRC"
"""

RUN_AUTOGRADER = r"""#!/usr/bin/env bash
# Gradescope runs this once per submission; results.json is written whatever happens.
SRC=${PRTGRADE_SOURCE:-/autograder/source}
SUB=${PRTGRADE_SUBMISSION:-/autograder/submission}
RES=${PRTGRADE_RESULTS:-/autograder/results}
PY=${PRTGRADE_PYTHON:-$SRC/.venv/bin/python}
mkdir -p "$RES"
cd "$SRC" || exit 0
PRTGRADE_ROOT="$SRC" timeout 2400 "$PY" -m prtgrade grade "$SUB" --out "$RES" @HIDDEN@ --seed @SEED@ --jobs 2
if [ ! -s "$RES/results.json" ]; then
  printf '{"score": 0, "output": "The grader crashed before writing results; tell the staff.", "tests": []}\n' > "$RES/results.json"
fi
exit 0
"""


def _add(zf: zipfile.ZipFile, arcname: str, data: bytes, executable: bool = False) -> None:
    info = zipfile.ZipInfo(arcname, date_time=(2024, 1, 1, 0, 0, 0))
    info.external_attr = ((0o755 if executable else 0o644) | stat.S_IFREG) << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    zf.writestr(info, data)


def make_gradescope_zip(out: Path, hidden: bool = False, seed: int | None = None,
                        root: Path | None = None) -> Path:
    root = Path(root or workspace.repo_root()).resolve()
    from .cases import build_rubric

    seed = build_rubric().default_seed if seed is None else seed
    subst = {"@HIDDEN@": "--hidden" if hidden else "", "@SEED@": str(seed)}

    def fill(text: str) -> bytes:
        for k, v in subst.items():
            text = text.replace(k, v)
        return text.encode()

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    files = sorted(set(workspace.trusted_files(root)) | set(_autograder_files(root)) |
                   {r for r in _reference_files(root)})
    with zipfile.ZipFile(out, "w") as zf:
        _add(zf, "setup.sh", fill(SETUP_SH), executable=True)
        _add(zf, "run_autograder", fill(RUN_AUTOGRADER), executable=True)
        for rel in files:
            p = root / rel
            if rel.startswith("autograder/expected/"):
                continue
            _add(zf, f"source/{rel}", p.read_bytes(), executable=os.access(p, os.X_OK))
    return out


def _reference_files(root: Path) -> list[str]:
    return [str(p.relative_to(root)) for p in (root / "reference").rglob("*") if p.is_file()]
