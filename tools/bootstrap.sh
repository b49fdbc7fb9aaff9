#!/usr/bin/env bash
# tools/bootstrap.sh — the set-up behind `make setup` on Debian 12.
#  1. installs the Debian packages in tools/debian-packages.txt that are missing
#     (as root, or through sudo), and nothing when all are present; with --dev also those of
#     tools/debian-packages-dev.txt (clang-format/clang-tidy for make format/lint; `make setup`
#     passes it, the Gradescope image does not need them);
#  2. creates .venv and installs tools/requirements.txt (pinned) plus the autograder package,
#     again only when requirements.txt or autograder/pyproject.toml changed (stamp file).
# Idempotent: a second run prints "prtlab: set-up is complete" and changes nothing.
# --no-install (what every make target but `make setup` runs): never apt-get; a missing
# Debian package stops with its name and the command that installs it (exit 1).
# PRTLAB_DEBIAN_PACKAGES overrides the package list (the tests use it).
set -euo pipefail
cd "$(dirname "$0")/.."

install=1 dev=0
for a in "$@"; do
  case "$a" in
    --no-install) install=0 ;;
    --dev) dev=1 ;;
    *) echo "usage: tools/bootstrap.sh [--dev] [--no-install]" >&2; exit 2 ;;
  esac
done
lists=("${PRTLAB_DEBIAN_PACKAGES:-tools/debian-packages.txt}")
((dev)) && lists+=(tools/debian-packages-dev.txt)
mapfile -t wanted < <(cat "${lists[@]}" | grep -v '^\s*#' | sed 's/\s.*//' | grep -v '^$')
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# A package marked `optional` in the list (ccache) is installed like the others, but its
# absence does not stop --no-install: the build works without it.
mapfile -t optional < <(cat "${lists[@]}" | grep -v '^\s*#' | awk '$2 == "optional" {print $1}')
if ((!install)) && ((${#missing[@]})) && ((${#optional[@]})); then
  required=()
  for p in "${missing[@]}"; do
    [[ " ${optional[*]} " == *" $p "* ]] || required+=("$p")
  done
  missing=("${required[@]}")
fi
if ((${#missing[@]})) && ((!install)); then
  echo "prtlab: missing Debian packages: ${missing[*]}" >&2
  echo "  install them with: make setup   (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
fi
if ((${#missing[@]})); then
  echo "prtlab: installing Debian packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "prtlab: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    SUDO="sudo"
  fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

PY=${PYTHON:-python3}
stamp=.venv/.prtlab-stamp
want_stamp=$(cat tools/requirements.txt autograder/pyproject.toml 2>/dev/null | sha256sum | cut -c1-16)
if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want_stamp" ]; then
  n=$(grep -c '^[A-Za-z]' tools/requirements.txt || true)
  echo "prtlab: setting up the Python environment in .venv (first time only: $n packages of"
  echo "  tools/requirements.txt, about 1-4 min; pip names each one as it goes)"
  [ -x .venv/bin/python ] || "$PY" -m venv .venv
  # Not -q: pip's "Collecting NAME" line per package is the progress of a step that takes
  # minutes on a slow machine (230 s of silence after the line above, a fresh release at load 5).
  # pip's errors go to stderr unfiltered; its exit status is what counts, not grep's.
  set +e
  .venv/bin/python -m pip install --disable-pip-version-check --progress-bar off \
    -r tools/requirements.txt | grep --line-buffered -E '^(Collecting|Installing|Successfully)'
  pip_status=${PIPESTATUS[0]}
  set -e
  if [ "$pip_status" != 0 ]; then
    echo "prtlab: pip install -r tools/requirements.txt failed (exit $pip_status); see above" >&2
    exit 1
  fi
  if [ -f autograder/pyproject.toml ]; then
    .venv/bin/python -m pip install -q --disable-pip-version-check --no-deps -e autograder
  fi
  echo "$want_stamp" > "$stamp"
fi
echo "prtlab: set-up is complete"
