#!/usr/bin/env bash
# Rebuilds the goldens of tests/pattern_goldens.rs with real Radiance 6:
# for every case folder here (scene.rad, rays.txt, opts, data files),
#   real.oct     real `oconv scene.rad`
#   golden.txt   real `rtrace -h $(cat opts) real.oct < rays.txt`
#   golden.err   its standard error
#   golden_irradiance.txt  real `rtrace -h $(cat opts) -I real.oct < irradiance.rays`
#                when the folder has irradiance.rays
# run in the case folder with RAYPATH=.:tests/data/text:<oracle lib> (the
# test runs ours with RAYPATH=.:tests/data/text so that our own library
# files are the ones used); tests/data/text holds our font, blocky.fnt.
# The text cases' inputs are written by tests/data/text/make_cases.py.
#
# Usage: tests/data/pattern/regenerate.sh   (RADIANCE_ORACLE_BIN=dir to choose)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${RADIANCE_ORACLE_BIN:-${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/1.3.1/pyradiance/bin}"
if [ ! -x "$bin/rtrace" ]; then
  echo "regenerate.sh: no oracle in $bin (set RADIANCE_ORACLE_BIN)" >&2
  exit 1
fi
lib="$(cd "$bin/../lib" && pwd)"
text="$(cd "$here/../text" && pwd)"
for d in "$here"/*/; do
  [ -f "$d/scene.rad" ] || continue
  (
    cd "$d"
    export RAYPATH=".:$text:$lib" PATH="$bin:$PATH"
    "$bin/oconv" scene.rad > real.oct
    # shellcheck disable=SC2046
    "$bin/rtrace" -h $(cat opts) real.oct < rays.txt > golden.txt 2> golden.err || true
    sed -i "s#$lib#LIB#g" golden.err
    if [ -f irradiance.rays ]; then
      # shellcheck disable=SC2046
      "$bin/rtrace" -h $(cat opts) -I real.oct < irradiance.rays > golden_irradiance.txt
    fi
  )
  echo "$(basename "$d"): $(wc -l < "$d/golden.txt") rays"
done
