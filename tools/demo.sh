#!/usr/bin/env bash
# tools/demo.sh — what `make demo` runs after the build: precompute the default scene and
# render it headless (unshadowed, shadowed, interreflected and the skybox) into out/default/.
set -euo pipefail
cd "$(dirname "$0")/.."
scene=assignments/scenes/default.json
out=out/default
if [ -x build/bin/prtlab-ref ]; then
  bin=build/bin/prtlab-ref
else
  bin=build/bin/prtlab
  echo "prtlab: no reference solution in this tree: running YOUR code (build/bin/prtlab);"
  echo "        parts you have not written yet print a TODO warning and render black."
fi
mkdir -p "$out"
"$bin" precompute "$scene" --out "$out/prt"
images=()
for mode in unshadowed shadowed interreflected; do
  if [ -f "$out/prt/transfer_$mode.npy" ]; then
    "$bin" render "$scene" --prt "$out/prt" --mode "$mode" --out "$out/$mode.png"
    "$bin" render "$scene" --prt "$out/prt" --mode "$mode" --out "$out/$mode.exr"
    images+=("$out/$mode.png" "$out/$mode.exr")
  fi
done
"$bin" render "$scene" --prt "$out/prt" --background-only --out "$out/skybox.png"
images+=("$out/skybox.png")
echo
echo "prtlab demo: wrote"
for i in "${images[@]}"; do echo "  $(pwd)/$i"; done
echo "  $(pwd)/$out/prt/ (light.npy, transfer_*.npy, meta.json)"
