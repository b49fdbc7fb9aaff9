#!/usr/bin/env bash
# tools/check_shader_cache.sh [SCENE] — end to end in the build tree (build/, or $PRTLAB_BUILD):
# a shader-only edit keeps every precompute cache entry, a C++ edit invalidates them all
# (transfer/cache.h, core/executable_identity.h). For developers, not part of `make test`: it
# edits source files and relinks the binaries.
#   1. precompute SCENE (default: assignments/scenes/default.json) with each built prtlab
#      binary into a scratch cache;
#   2. append a comment to the lesson shaders (assignments/shaders/prt_diffuse.glsl, and
#      reference/shaders/prt_glossy.glsl where reference/ exists), rebuild, precompute: the
#      same executable key, and the light and every transfer stage "cached";
#   3. add a line of code to transfer_unshadowed in {assignments,reference}/prt/
#      diffuse_transfer.cpp, rebuild, precompute: a new key, and every one of them "computed".
# The edited files are copied first and written back on exit (also on failure or Ctrl-C), and
# the build is then brought up to date again. Exit 0 when all of it holds, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:-assignments/scenes/default.json}
build=${PRTLAB_BUILD:-build}
bins=()
for b in prtlab prtlab-ref; do [ -x "$build/bin/$b" ] && bins+=("$b"); done
[ ${#bins[@]} -gt 0 ] || { echo "check_shader_cache: no $build/bin/prtlab; run make build" >&2; exit 2; }
shaders=(assignments/shaders/prt_diffuse.glsl)
code=(assignments/prt/diffuse_transfer.cpp)
if [ -d reference/shaders ]; then
  shaders+=(reference/shaders/prt_glossy.glsl)
  code+=(reference/prt/diffuse_transfer.cpp)
fi
scratch=$(mktemp -d)
restore() {
  # plain cp: the files come back newer than the objects, so the rebuild undoes the edits
  for f in "${shaders[@]}" "${code[@]}"; do cp "$scratch/keep/$f" "$f"; done
  cmake --build "$build" >/dev/null || echo "check_shader_cache: rebuild after restoring failed" >&2
  rm -rf "$scratch"
}
for f in "${shaders[@]}" "${code[@]}"; do mkdir -p "$scratch/keep/$(dirname "$f")"; cp "$f" "$scratch/keep/$f"; done
trap restore EXIT
export PRTLAB_CACHE=$scratch/cache
failed=0

# precompute_all STEP WANT: each binary precomputes; WANT is "computed" or "cached" for the
# light and transfer stages; the executable key goes to $scratch/<bin>.<step>.key.
precompute_all() {
  local b
  for b in "${bins[@]}"; do
    "$build/bin/$b" precompute "$scene" --out "$scratch/out/$b" >/dev/null 2>"$scratch/err"
    python3 - "$scratch/out/$b/meta.json" "$2" "$b $1" >"$scratch/$b.$1.key" <<'PY' || failed=1
import json, sys
meta, want, what = json.load(open(sys.argv[1])), sys.argv[2], sys.argv[3]
stages = {s["name"]: s["status"] for s in meta["stages"]
          if s["name"] == "light" or s["name"].startswith("transfer_") and s["status"] != "skipped"}
wrong = {n: s for n, s in stages.items() if s != want}
print(meta["keys"]["executable"])
print(f"check_shader_cache: {what}: {len(stages) - len(wrong)}/{len(stages)} stages {want}"
      + (f"; not: {wrong}" if wrong else ""), file=sys.stderr)
sys.exit(1 if wrong or not stages else 0)
PY
  done
}
same_key() {  # same_key STEP_A STEP_B yes|no
  local b
  for b in "${bins[@]}"; do
    if cmp -s "$scratch/$b.$1.key" "$scratch/$b.$2.key"; then got=yes; else got=no; fi
    echo "check_shader_cache: $b: executable key $1 = $2: $got (want $3)" >&2
    [ "$got" = "$3" ] || failed=1
  done
}

precompute_all first computed
for f in "${shaders[@]}"; do echo "// check_shader_cache: a shader-only edit" >>"$f"; done
cmake --build "$build" >/dev/null
precompute_all shader cached
same_key first shader yes
sed -i 's|^void transfer_unshadowed(const TransferVertex& v, const SampleSet& samples, double\* out) {$|&\n  out[0] += 0.0;  // check_shader_cache: a code edit|' "${code[@]}"
grep -q "check_shader_cache: a code edit" "${code[@]}" || { echo "check_shader_cache: the code edit did not apply" >&2; exit 1; }
cmake --build "$build" >/dev/null
precompute_all code computed
same_key shader code no
[ "$failed" = 0 ] && echo "check_shader_cache: all holds" >&2
exit "$failed"
