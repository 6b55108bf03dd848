#!/usr/bin/env bash
# Rebuilds the goldens of tests/shared_renders.rs with real Radiance 6 from
# Radiance's own test scenes in ../shared/radiance-tests/renders (read
# there, never copied here, nor any octree of them). For trans/ (trans.rif
# without ballcompare.rad, which needs mixtext):
#   real.oct.sha256  the hash of real `oconv -f` of the files scene.txt
#               lists, made in a temporary folder (the test builds the
#               octree with our oconv and checks it has this hash)
#   rays.txt    real vwrays of the rif's two views (inside.vf 16x16,
#               fish.vf 12x12), then 120 rays from three points in the room
#               at a grid over the window opening (the sunset sky is seen
#               through the trans pane)
#   runs.txt    lines "golden-file tolerance rtrace-options"; each golden
#               is real `rtrace -h OPTIONS real.oct < rays.txt` on real
#               oconv's octree, run in the renders folder with
#               RAYPATH=.:<oracle lib> (the test runs ours on its own
#               octree there with RAYPATH=.)
#
# Usage: tests/data/renders/regenerate.sh   (RADIANCE_ORACLE_BIN=dir to choose)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
. "$repo/tests/oracle/oracle-bin.sh"
renders="$repo/../shared/radiance-tests/renders"
if [ ! -f "$renders/trans.rif" ]; then
  echo "regenerate.sh: $renders/trans.rif is absent" >&2
  exit 1
fi
out="$here/trans"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cd "$renders"
# shellcheck disable=SC2046
PATH="$bin:$PATH" "$bin/oconv" -f $(grep -v '^#' "$out/scene.txt") > "$tmp/real.oct"
(cd "$tmp" && sha256sum real.oct) > "$out/real.oct.sha256"
{
  "$bin/vwrays" -fa -x 16 -y 16 -vf inside.vf
  "$bin/vwrays" -fa -x 12 -y 12 -vf fish.vf
  awk 'BEGIN {
    split("-3 2.5 1.5 -6.5 0.6 0.8 -5 4.2 2.6", o, " ")
    for (p = 0; p < 3; p++)
      for (j = 0; j < 5; j++)
        for (i = 0; i < 8; i++) {
          ox = o[3*p+1]; oy = o[3*p+2]; oz = o[3*p+3]
          dx = -8.1 - ox; dy = 1.07 + i*0.41 - oy; dz = 1.06 + j*0.22 - oz
          n = sqrt(dx*dx + dy*dy + dz*dz)
          printf "%.6g %.6g %.6g %.6g %.6g %.6g\n", ox, oy, oz, dx/n, dy/n, dz/n
        }
  }'
} > "$out/rays.txt"
while read -r golden tolerance opts; do
  case "$golden" in ''|'#'*) continue ;; esac
  # shellcheck disable=SC2086
  "$bin/rtrace" -h $opts "$tmp/real.oct" < "$out/rays.txt" > "$out/$golden"
  echo "trans/$golden: $(wc -l < "$out/$golden") rays"
done < "$out/runs.txt"
