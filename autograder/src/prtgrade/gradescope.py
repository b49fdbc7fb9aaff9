"""`prtgrade gradescope OUT.zip [--hidden] [--seed N]`: the Gradescope autograder bundle.

Gradescope unpacks the zip INTO /autograder/source, runs /autograder/source/setup.sh once when
it builds the image, copies run_autograder to /autograder/run_autograder and runs that once per
submission (the upload in /autograder/submission, results in /autograder/results). So the zip's
root IS the trusted repository (framework, reference, assignments stubs + ALLOWLIST,
autograder) with setup.sh and run_autograder beside its README.

setup.sh first checks the base (check_base below): Debian 12, or at least cmake >= 3.25, python
>= 3.11 and every package of tools/debian-packages.txt installable; anything else stops at once,
naming what is missing and pointing to the Docker image (Dockerfile, the documented route).
Then tools/bootstrap.sh (packages + .venv), `prtgrade warmup` (the reference build, the stub
template, every expected result), and the permissions: reference/, autograder/ and the two
scripts (the hidden seed) become 0700, the source root 0711 (the grader's state under
.cache/prtgrade stays traversable for the sandboxed student step, which under bubblewrap sees
only its slot and case directory anyway).

Paths can be overridden for a local run (the end-to-end test lays out /autograder itself):
  PRTGRADE_SOURCE      (/autograder/source; setup.sh: its own folder)
  PRTGRADE_SUBMISSION  (/autograder/submission)   PRTGRADE_RESULTS (/autograder/results)
  PRTGRADE_PYTHON      ($PRTGRADE_SOURCE/.venv/bin/python)
"""
from __future__ import annotations

import os
import stat
import zipfile
from pathlib import Path

from . import workspace
from .release import _autograder_files

# Shared by setup.sh and the Dockerfile's build (both run setup.sh). Prints every problem,
# then exits 1. PRTGRADE_OS_RELEASE: another os-release file (the tests).
CHECK_BASE = r"""
check_base() {
  local problems=() osr=${PRTGRADE_OS_RELEASE:-/etc/os-release} id="" ver="" name="" v
  if [ -r "$osr" ]; then
    id=$(. "$osr"; echo "${ID:-}"); ver=$(. "$osr"; echo "${VERSION_ID:-}")
    name=$(. "$osr"; echo "${PRETTY_NAME:-$ID $VERSION_ID}")
  fi
  if [ "$id" != debian ] || [ "$ver" != 12 ]; then
    problems+=("the base is ${name:-unknown (no $osr)}, not Debian 12 (bookworm)")
  fi
  if ! command -v apt-cache >/dev/null; then
    problems+=("no apt-cache: not a Debian-based image")
  else
    compgen -G "/var/lib/apt/lists/*_Packages*" >/dev/null || apt-get update -qq >/dev/null 2>&1
    local wanted
    wanted=$(grep -v '^\s*#' tools/debian-packages.txt | sed 's/\s.*//' | grep -v '^$')
    # One apt-cache call; "name<TAB>candidate" per package ("(none)": not installable).
    local table
    table=$(apt-cache policy $wanted 2>/dev/null | awk '/^[^ ].*:$/ {p=substr($0,1,length($0)-1)}
                                                        /Candidate:/ {print p "\t" $2}')
    local missing=() p c
    for p in $wanted; do
      c=$(printf '%s\n' "$table" | awk -F'\t' -v p="$p" '$1==p {print $2}')
      case "$c" in [0-9]*) ;; *) missing+=("$p") ;; esac
    done
    ((${#missing[@]})) && problems+=("packages not available here: ${missing[*]}")
    v=$(printf '%s\n' "$table" | awk -F'\t' '$1=="cmake" {print $2}' | sed 's/^[0-9]*://; s/-.*//')
    if [ -n "$v" ] && [ "$(printf '%s\n3.25\n' "$v" | sort -V | head -n1)" != 3.25 ]; then
      problems+=("cmake $v < 3.25 (the presets and the find_package targets prtlab uses)")
    fi
    v=$(printf '%s\n' "$table" | awk -F'\t' '$1=="python3" {print $2}' | sed 's/^[0-9]*://; s/-.*//')
    if [ -n "$v" ] && [ "$(printf '%s\n3.11\n' "$v" | sort -V | head -n1)" != 3.11 ]; then
      problems+=("python3 $v < 3.11 (tomllib, the numpy pins)")
    fi
  fi
  if ((${#problems[@]})); then
    echo "prtlab setup.sh: this base image cannot build the grader:" >&2
    printf '  - %s\n' "${problems[@]}" >&2
    echo "Use the Docker route instead: build the image from the repository's Dockerfile" >&2
    echo "(FROM debian:12) and give it to Gradescope's manual Docker configuration;" >&2
    echo "see docs/instructor-guide.md, 'Gradescope'." >&2
    exit 1
  fi
}
"""

SETUP_SH = r"""#!/usr/bin/env bash
# Gradescope runs this once when it builds the autograder image. The zip was unpacked into
# /autograder/source: this script's folder is the repository.
SRC=${PRTGRADE_SOURCE:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)}
cd "$SRC" || exit 1
@CHECK_BASE@
check_base
set -euo pipefail
tools/bootstrap.sh
PY=${PRTGRADE_PYTHON:-$SRC/.venv/bin/python}
PRTGRADE_ROOT="$SRC" "$PY" -m prtgrade warmup @HIDDEN@ --seed @SEED@
# The sandboxed student steps run as unprivileged uids: they must reach the grader's state
# (slot trees and builds) through $SRC, never the solution, the grader's code or the hidden seed.
chmod 711 "$SRC"
chmod 700 "$SRC/reference" "$SRC/autograder"
chmod 700 "$SRC/setup.sh" "$SRC/run_autograder"
[ -f /autograder/run_autograder ] && chmod 700 /autograder/run_autograder || true
echo "prtlab setup.sh: ready ($SRC)"
"""

RUN_AUTOGRADER = r"""#!/usr/bin/env bash
# Gradescope runs this (its copy /autograder/run_autograder) once per submission; results.json
# is written whatever happens.
SRC=${PRTGRADE_SOURCE:-/autograder/source}
SUB=${PRTGRADE_SUBMISSION:-/autograder/submission}
RES=${PRTGRADE_RESULTS:-/autograder/results}
PY=${PRTGRADE_PYTHON:-$SRC/.venv/bin/python}
mkdir -p "$RES"
fail() {  # no Python needed: a valid results.json naming the grader's fault
  printf '{"score": 0, "output": "The grader failed (not your fault; tell the staff): %s", "tests": []}\n' "$1" > "$RES/results.json"
  exit 0
}
[ -f "$SRC/assignments/ALLOWLIST" ] || fail "no prtlab repository in $SRC (was the zip unpacked there?)"
[ -x "$PY" ] || fail "no Python at $PY (did setup.sh run?)"
cd "$SRC" || fail "cannot enter $SRC"
# @LIMIT@ s: the assignment's time limit on Gradescope (prtgrade gradescope --time-limit).
# --deadline ends the grade and writes results.json TIME_MARGIN_S before it; `timeout` is
# the backstop (Gradescope's kill would lose every case, the ones that passed included).
# The seed in the environment, not on the command line: without a PID namespace (Docker's
# default seccomp profile) every student step can read every command line in /proc.
PRTGRADE_ROOT="$SRC" PRTGRADE_SEED=@SEED@ timeout @LIMIT@ "$PY" -m prtgrade grade "$SUB" --out "$RES" @HIDDEN@ --jobs 2 --deadline @DEADLINE@
[ -s "$RES/results.json" ] || fail "the grader crashed before writing results"
exit 0
"""


def _add(zf: zipfile.ZipFile, arcname: str, data: bytes, executable: bool = False) -> None:
    info = zipfile.ZipInfo(arcname, date_time=(2024, 1, 1, 0, 0, 0))
    info.external_attr = ((0o755 if executable else 0o644) | stat.S_IFREG) << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    zf.writestr(info, data)


# Gradescope's default time limit for an autograder run (the assignment's settings raise it),
# and what run_autograder keeps of it for writing the results once the grade's deadline is
# reached (a step cut at the deadline ends within a second; the report takes a few).
TIME_LIMIT_S = 600
TIME_MARGIN_S = 60


def scripts(hidden: bool, seed: int, time_limit_s: int = TIME_LIMIT_S) -> dict[str, str]:
    """setup.sh and run_autograder for these grading options; time_limit_s: the assignment's
    time limit on Gradescope (more than TIME_MARGIN_S)."""
    if time_limit_s <= TIME_MARGIN_S:
        raise ValueError(f"a time limit of {time_limit_s} s leaves nothing to grade in: give "
                         f"more than {TIME_MARGIN_S} s (the assignment's setting on Gradescope)")
    subst = {"@CHECK_BASE@": CHECK_BASE.strip(), "@HIDDEN@": "--hidden" if hidden else "",
             "@SEED@": str(seed), "@LIMIT@": str(time_limit_s),
             "@DEADLINE@": str(time_limit_s - TIME_MARGIN_S)}
    out = {}
    for name, text in (("setup.sh", SETUP_SH), ("run_autograder", RUN_AUTOGRADER)):
        for k, v in subst.items():
            text = text.replace(k, v)
        out[name] = text
    return out


def zip_files(root: Path) -> list[str]:
    """Repository-relative files of the bundle: the trusted tree, the autograder (without
    shipped expected data: setup computes it) and reference/."""
    files = set(workspace.trusted_files(root)) | set(_autograder_files(root)) | set(_reference_files(root))
    return sorted(r for r in files if not r.startswith("autograder/expected/"))


def make_gradescope_zip(out: Path, hidden: bool = False, seed: int | None = None,
                        root: Path | None = None, time_limit_s: int = TIME_LIMIT_S) -> Path:
    root = Path(root or workspace.repo_root()).resolve()
    from .cases import build_rubric

    seed = build_rubric().default_seed if seed is None else seed
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(out, "w") as zf:
        for name, text in scripts(hidden, seed, time_limit_s).items():
            _add(zf, name, text.encode(), executable=True)
        for rel in zip_files(root):
            if rel in ("setup.sh", "run_autograder"):
                continue
            p = root / rel
            _add(zf, rel, p.read_bytes(), executable=os.access(p, os.X_OK))
    return out


def _reference_files(root: Path) -> list[str]:
    return [str(p.relative_to(root)) for p in (root / "reference").rglob("*") if p.is_file()]
