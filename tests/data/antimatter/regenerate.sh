#!/usr/bin/env bash
# Rebuilds the inputs and goldens of tests/antimatter.rs with real Radiance 6:
#   *.rad                 our scenes, written by make_scenes.py
#   rays/*_points.txt     -I points, written by make_points.py
#   rays/NAME.txt         real `vwrays` of each view in views.txt
#   rays/hole_trace.txt   every 16th ray of rays/hole_a.txt
#   thing.oct             real `oconv -f thing.rad` (instanced by instance.rad)
#   SCENE.oct             real `oconv SCENE.rad`
#   expected/NAME.txt     real `rtrace -h OPTIONS SCENE.oct < rays/RAYS.txt`
#                         for each line of cases.txt (D: the deterministic
#                         settings below); cases ending in _ab1 also get
#                         expected/NAME_rev.txt from the rays in reverse order
#   expected/errors.txt   real rtrace's messages for the scenes in errors/
# Run from anywhere:  tests/data/antimatter/regenerate.sh
#   ($RADIANCE_BIN or $RADIANCE_ORACLE_BIN, else the oracle's installer)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
# $RADIANCE_BIN (the oracle's --env name) counts as RADIANCE_ORACLE_BIN.
if [ -n "${RADIANCE_BIN:-}" ] && [ -z "${RADIANCE_ORACLE_BIN:-}" ]; then
  export RADIANCE_ORACLE_BIN="$RADIANCE_BIN"
fi
# shellcheck source=../../oracle/oracle-bin.sh
. "$repo/tests/oracle/oracle-bin.sh"
D="-ab 0 -dj 0 -ds 0 -dt 0 -ss 0 -u- -av .05 .05 .05"
cd "$here"
python3 make_scenes.py
python3 make_points.py
mkdir -p rays expected
grep -v '^#' views.txt | while read -r name scene view; do
  # shellcheck disable=SC2086
  "$bin/vwrays" $view > "rays/$name.txt"
done
awk 'NR % 16 == 0' rays/hole_a.txt > rays/hole_trace.txt
"$bin/oconv" -f thing.rad > thing.oct
for s in hole plate area overlap coincident names instance; do
  "$bin/oconv" "$s.rad" > "$s.oct"
done
grep -v '^#' cases.txt | while read -r name scene rays opts; do
  opts="${opts/#D/$D}"
  # shellcheck disable=SC2086
  "$bin/rtrace" -h $opts "$scene.oct" < "rays/$rays.txt" > "expected/$name.txt"
  case "$name" in
  *_ab1)
    # shellcheck disable=SC2086
    tac "rays/$rays.txt" | "$bin/rtrace" -h $opts "$scene.oct" | tac > "expected/${name}_rev.txt"
    ;;
  esac
  echo "$name: $(wc -l < "expected/$name.txt") rows"
done
# Messages: each errors/*.rad through real oconv and rtrace (stderr, exit code).
: > expected/errors.txt
for f in errors/*.rad; do
  oct="$(mktemp)"
  "$bin/oconv" "$f" > "$oct"
  set +e
  msg="$(echo "0 0 5 0 0 -1" | "$bin/rtrace" -h "$oct" 2>&1 >/dev/null)"
  rc=$?
  set -e
  rm -f "$oct"
  printf '%s\t%s\t%s\n' "$(basename "$f" .rad)" "$rc" "$(echo "$msg" | grep -v 'no light sources' | tr '\n' '|')" >> expected/errors.txt
done
cat expected/errors.txt
