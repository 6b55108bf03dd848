#!/usr/bin/env bash
# Rebuilds the golden of tests/shadow_cache.rs with real Radiance 6:
#   real.oct    real `oconv scene.rad`
#   golden.txt  real `rtrace -h $(cat opts) real.oct < rays.txt` (one process)
# rays.txt is a 15 x 15 grid of rays down onto the floor, in raster order
# (the order matters: each shadow test feeds the shadow cache and the hit
# statistics the later rays use).
#
# opts has -u-: with -u+ (rtrace's default) the flat sources' U axes, and so
# their cache cells, are random, and real rtrace's answers change from run
# to run. The default -dt and -dc are kept: they are what is tested.
#
# Usage: tests/data/shadow_cache/regenerate.sh   (RADIANCE_ORACLE_BIN=dir to choose)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
# shellcheck source=../../oracle/oracle-bin.sh
source "$repo/tests/oracle/oracle-bin.sh"
cd "$here"
python3 -c "
for j in range(15):
    for i in range(15):
        print(f'{-3.5 + i * .5:g} {-3.5 + j * .5:g} 1 0 0 -1')
" > rays.txt
"$bin/oconv" scene.rad > real.oct
# shellcheck disable=SC2046
"$bin/rtrace" -h $(cat opts) real.oct < rays.txt > golden.txt
echo "shadow_cache: $(wc -l < golden.txt) rays"
