#!/usr/bin/env bash
# Rebuilds the goldens of tests/virtual_sources.rs with real Radiance 6:
# for every case folder here (scene.rad, rays.txt, irradiance.rays),
#   real.oct          real `oconv scene.rad` (with real gensky on PATH)
#   golden/K.txt      real `rtrace -h <line K of runs.txt> real.oct < rays.txt`
#   golden/K.irr      the same with -I, < irradiance.rays
# The rays are what make_rays.py writes.
#
# Usage: tests/data/virtual/regenerate.sh   (RADIANCE_ORACLE_BIN=dir to choose)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${RADIANCE_ORACLE_BIN:-${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/1.3.1/pyradiance/bin}"
if [ ! -x "$bin/rtrace" ]; then
  echo "regenerate.sh: no oracle in $bin (set RADIANCE_ORACLE_BIN)" >&2
  exit 1
fi
lib="$(cd "$bin/../lib" && pwd)"
python3 "$here/make_rays.py"
for d in "$here"/*/; do
  [ -f "$d/scene.rad" ] || continue
  (
    cd "$d"
    export RAYPATH=".:$lib" PATH="$bin:$PATH"
    "$bin/oconv" scene.rad > real.oct
    rm -rf golden && mkdir golden
    k=0
    while read -r opts; do
      k=$((k + 1))
      # shellcheck disable=SC2086
      "$bin/rtrace" -h $opts real.oct < rays.txt > "golden/$k.txt"
      # shellcheck disable=SC2086
      "$bin/rtrace" -h -I $opts real.oct < irradiance.rays > "golden/$k.irr"
    done < "$here/runs.txt"
  )
  echo "$(basename "$d"): $(wc -l < "$d/rays.txt") rays, $(wc -l < "$d/irradiance.rays") points"
done
