#!/bin/bash
# Rebuild the source-drawing goldens with real Radiance 6 (the oracle):
#   lamps.oct, sun.oct   real oconv -f of lamps.rad and sun.rad (sun.rad's
#                        !gensky runs real gensky)
#   NAME.hdr             real rpict of each case in cases.txt, at
#                        -ab 0 -pj 0 -dj 0 -dt 0 and the case's options,
#                        which draws the sources smaller than -ps pixels
#   NAME.dv-.hdr         the same with -dv- (nothing drawn): where the two
#                        differ is what rpict drew
#   NAME.z               the depth file, for cases marked z
# tests/rpict_golden.rs compares our rpict with these.
set -e
cd "$(dirname "$0")"
BIN=${RADIANCE_BIN:-/root/.cache/radiance-oracle/1.3.1/pyradiance/bin}
export RAYPATH=.:${RADIANCE_LIB:-/root/.cache/radiance-oracle/1.3.1/pyradiance/lib}
export PATH=$BIN:$PATH
oconv -f lamps.rad > lamps.oct
oconv -f sun.rad > sun.oct
grep -v '^#' cases.txt | while IFS='|' read -r name oct z opts; do
    common="-ab 0 -pj 0 -dj 0 -dt 0 $opts"
    rm -f "$name.z"
    if [ "$z" = z ]; then
        rpict $common -z "$name.z" "$oct" > "$name.hdr"
    else
        rpict $common "$oct" > "$name.hdr"
    fi
    rpict $common -dv- "$oct" > "$name.dv-.hdr"
done
