#!/usr/bin/env bash
# Rebuilds the goldens of tests/bsdf.rs with real Radiance 6:
#   *.xml               make_bsdfs.sh (real bsdf2klems, bsdf2ttree, wrapBSDF)
#   view.rays, points.rays  make_rays.py
#   SCENE.oct           real `oconv room.rad SCENE.rad`
#   expected/NAME.txt   real `rtrace -h OPTIONS SCENE.oct < RAYS.rays` for
#                       each line of cases.txt (D below); cases with -ab > 0
#                       also get expected/NAME_rev.txt from the rays in
#                       reverse order and NAME_alt.txt after a first pass of
#                       them (real rtrace's own noise: other random sequences)
#   expected/errors.txt real rtrace's messages for the scenes in errors/
# Run from anywhere: tests/data/bsdf/regenerate.sh (with $RADIANCE_BIN and
# $RADIANCE_LIB from ../shared/tools/radiance-oracle --env).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
: "${RADIANCE_BIN:?set RADIANCE_BIN}"
: "${RADIANCE_LIB:?set RADIANCE_LIB}"
bin=$RADIANCE_BIN
D="-ab 0 -dj 0 -ds 0 -dt 0 -ss 0 -u- -av .05 .05 .05"
cd "$here"
./make_bsdfs.sh
python3 make_rays.py
export RAYPATH=.:$RADIANCE_LIB
for s in klems redirect diffuse_args proxy absdf ttree3 ttree4 absdf_t3; do
  [ -f "$s.rad" ] && "$bin/oconv" room.rad "$s.rad" > "$s.oct"
done
mkdir -p expected
grep -v '^#' cases.txt | while read -r name scene rays opts; do
  opts="${opts/#D/$D}"
  # shellcheck disable=SC2086
  "$bin/rtrace" -h $opts "$scene.oct" < "$rays.rays" > "expected/$name.txt"
  case "$name" in
  *_ab[12])
    # shellcheck disable=SC2086
    tac "$rays.rays" | "$bin/rtrace" -h $opts "$scene.oct" | tac > "expected/${name}_rev.txt"
    # and again after a first pass of the same rays (a third sequence)
    n=$(wc -l < "$rays.rays")
    # shellcheck disable=SC2086
    cat "$rays.rays" "$rays.rays" | "$bin/rtrace" -h $opts "$scene.oct" | tail -n "$n" > "expected/${name}_alt.txt"
    ;;
  esac
  echo "$name: $(wc -l < "expected/$name.txt") rows"
done
: > expected/errors.txt
for f in errors/*.rad; do
  name="$(basename "$f" .rad)"
  oct="$(mktemp)"
  set +e
  "$bin/oconv" room.rad "$f" > "$oct" 2>/dev/null
  msg="$(echo "1 0 1.5 -1 0 0" | "$bin/rtrace" -h "$oct" 2>&1 >/dev/null | tr '\n' '|')"
  rc=$?
  set -e
  rc=$(echo "1 0 1.5 -1 0 0" | "$bin/rtrace" -h "$oct" >/dev/null 2>&1; echo $?)
  rm -f "$oct"
  printf '%s\t%s\t%s\n' "$name" "$rc" "$msg" >> expected/errors.txt
done
