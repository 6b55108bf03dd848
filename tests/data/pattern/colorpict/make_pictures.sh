#!/usr/bin/env bash
# Makes the pictures of this case with real Radiance's pvalue and getinfo
# (committed; rerun only to change them):
#   p1.hdr  5x3, standard orientation (-Y 3 +X 5), blue above 1
#   p2.hdr  3x4 stored column by column (-X 3 +Y 4), PIXASPECT=0.5,
#           green above 1
#   p3.hdr  24x20 smooth gradients, run-length encoded scanlines
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../../../.." && pwd)"
. "$repo/tests/oracle/oracle-bin.sh"
cd "$here"
awk 'BEGIN { for (i = 0; i < 15; i++) print 0.1*(i%5)+0.05, 0.2*int(i/5)+0.1, 1.5-0.1*i }' \
  | "$bin/pvalue" -r -h -H -d -y 3 +x 5 > p1.hdr
awk 'BEGIN { for (i = 0; i < 12; i++) print 0.3+0.2*(i%3), 2.0*int(i/3)+0.25, 0.05*i }' \
  | "$bin/pvalue" -r -h -H -d -x 3 +y 4 | "$bin/getinfo" -a "PIXASPECT=0.5" > p2.hdr
awk 'BEGIN { for (y = 19; y >= 0; y--) for (x = 0; x < 24; x++) print x/24, y/20, .5+.5*sin(x*y/40) }' \
  | "$bin/pvalue" -r -h -H -d -y 20 +x 24 > p3.hdr
