#!/usr/bin/env bash
# tools/fetch_blender_envmaps.sh — `make envmaps`: real HDR environment maps, from Debian.
#
# Debian's blender-data package ships CC0 studio-light HDRs (1024x512 lat-long float EXR:
# city, courtyard, forest, interior, night, studio, sunrise, sunset; peaks up to ~3e4 against a
# mean of ~1 — hard suns, good stiff cases). We download the .deb with apt (no install, no root
# needed beyond apt's cache), unpack only those files into assets/envmaps/, and leave the system
# untouched. Idempotent: does nothing when the files are already there.
set -euo pipefail
cd "$(dirname "$0")/.."
dest=assets/envmaps
if ls "$dest"/*.exr >/dev/null 2>&1; then
  echo "prtlab: real envmaps already in $dest/"; exit 0
fi
tmp=$(mktemp -d); chmod 755 "$tmp"; trap 'rm -rf "$tmp"' EXIT
( cd "$tmp" && apt-get download blender-data >/dev/null )
dpkg-deb -x "$tmp"/blender-data_*.deb "$tmp/x"
src="$tmp/x/usr/share/blender/datafiles/studiolights/world"
mkdir -p "$dest"
cp "$src"/*.exr "$dest/"
echo "prtlab: unpacked $(ls "$dest"/*.exr | wc -l) HDR envmaps into $dest/ (CC0, from Debian's blender-data)"
ls -1 "$dest"
