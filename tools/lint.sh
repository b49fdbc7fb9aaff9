#!/usr/bin/env bash
# tools/lint.sh — `make lint`: clang-tidy with the checks of .clang-tidy on the C++ that
# build/compile_commands.json compiles (framework/, reference/, assignments/), then ruff and
# mypy (autograder/pyproject.toml's [tool.ruff] and [tool.mypy]) on autograder/.
#   tools/lint.sh              everything (clang-tidy over the whole tree: ~10 min on 2 cores)
#   LINT_FILES="a.cpp b.cpp"   clang-tidy on these files only (ruff and mypy still run)
# Exit 1 when any tool reports something; nothing is installed here: a missing tool is
# named with the command that installs it.
set -uo pipefail
cd "$(dirname "$0")/.."
CLANG_TIDY=${CLANG_TIDY:-clang-tidy-14}
PY=.venv/bin/python
status=0

missing=()
command -v "$CLANG_TIDY" >/dev/null || missing+=("$CLANG_TIDY (sudo apt-get install clang-tidy-14, or make setup)")
[ -f build/compile_commands.json ] || missing+=("build/compile_commands.json (make build)")
"$PY" -m ruff --version >/dev/null 2>&1 || missing+=("ruff in .venv (make setup: tools/requirements.txt)")
"$PY" -m mypy --version >/dev/null 2>&1 || missing+=("mypy in .venv (make setup: tools/requirements.txt)")
if ((${#missing[@]})); then
  echo "prtlab lint: missing:" >&2
  printf '  %s\n' "${missing[@]}" >&2
  exit 2
fi

if [ -n "${LINT_FILES:-}" ]; then
  read -r -a files <<<"$LINT_FILES"
else
  mapfile -t files < <(git ls-files -- 'framework/*.cpp' 'reference/*.cpp' 'assignments/*.cpp')
fi
echo "prtlab lint: clang-tidy on ${#files[@]} files"
log=$(mktemp)
# Tests size their arrays with small literal products (std::vector<double> v(K * 3)), which
# bugprone-implicit-widening-of-multiplication-result flags by the dozen; the check is for the
# library's w*h*4 and V*K sizes, so tests are checked without it.
lib=() tests=()
for f in "${files[@]}"; do
  case "$f" in */tests/*) tests+=("$f") ;; *) lib+=("$f") ;; esac
done
{
  ((${#lib[@]})) && printf '%s\n' "${lib[@]}" |
    xargs -P "$(nproc)" -n 4 "$CLANG_TIDY" -p build --quiet 2>/dev/null
  ((${#tests[@]})) && printf '%s\n' "${tests[@]}" |
    xargs -P "$(nproc)" -n 4 "$CLANG_TIDY" -p build --quiet \
      --checks=-bugprone-implicit-widening-of-multiplication-result 2>/dev/null
} >"$log"
if grep -q ': warning: \|: error: ' "$log"; then
  grep -A3 ': warning: \|: error: ' "$log"
  echo "prtlab lint: clang-tidy: $(grep -c ': warning: \|: error: ' "$log") findings"
  status=1
fi
rm -f "$log"

echo "prtlab lint: ruff (autograder/)"
(cd autograder && "../$PY" -m ruff check src tests) || status=1
echo "prtlab lint: mypy (autograder/src)"
(cd autograder && "../$PY" -m mypy src/prtgrade) || status=1
exit $status
