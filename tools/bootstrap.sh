#!/usr/bin/env bash
# tools/bootstrap.sh — the set-up behind `make demo` and `make test` on Debian 12.
#  1. installs the Debian packages in tools/debian-packages.txt that are missing
#     (as root, or through sudo), and nothing when all are present;
#  2. creates .venv and installs tools/requirements.txt (pinned) plus the autograder package,
#     again only when requirements.txt or autograder/pyproject.toml changed (stamp file).
# Idempotent: a second run prints "prtlab: set-up is complete" and changes nothing.
set -euo pipefail
cd "$(dirname "$0")/.."

mapfile -t wanted < <(grep -v '^\s*#' tools/debian-packages.txt | sed 's/\s.*//' | grep -v '^$')
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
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
  echo "prtlab: setting up the Python environment in .venv"
  [ -x .venv/bin/python ] || "$PY" -m venv .venv
  .venv/bin/python -m pip install -q --disable-pip-version-check -r tools/requirements.txt
  if [ -f autograder/pyproject.toml ]; then
    .venv/bin/python -m pip install -q --disable-pip-version-check --no-deps -e autograder
  fi
  echo "$want_stamp" > "$stamp"
fi
echo "prtlab: set-up is complete"
