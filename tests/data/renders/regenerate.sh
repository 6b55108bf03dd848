#!/usr/bin/env bash
# Rebuilds the goldens of tests/shared_renders.rs with real Radiance 6.
# Cases: trans and patterns (Radiance's own trans.rif and patterns.rif, read
# in ../shared/radiance-tests/renders, never copied here, nor any octree of
# them), daylight (our radiance-scenes/daylight/daylight.rad, a !gensky
# sky), lightshelf (our radiance-scenes/lightshelf: a mirror light shelf,
# virtual sources at rtrace's default -dr 2) and bsdf_klems (our office
# behind a quarter-Klems BSDF window). In each case folder:
#   scene.txt   the scene files (the arguments of `oconv -f`, in the rif's
#               order: its materials and scene lines), hand-written
#   real.oct.sha256  the hash of real `oconv -f` of them, made in a
#               temporary folder with real Radiance first on PATH (the test
#               builds the octree with our oconv and checks it has this hash)
#   points.awk  hand-written: prints the irradiance points (for -I)
#   rays.txt    real vwrays of the views (see views_* below), a few hundred
#               rays each, and for trans 120 rays at the window
#   points.rays what points.awk prints
#   sparse.rays every fourth ray of the views (the -ab 2 camera rays)
#   runs.txt    hand-written lines "golden tolerance rays options"; each
#               golden is real `rtrace -h OPTIONS real.oct < RAYS`
#   noise.txt   hand-written lines "name rays factor options", run in order
#               in one session sharing a fresh ambient file (-af), as rad
#               shares one between its views; per line:
#     NAME.ref  the converged reference: the mean of REF_PASSES runs of real
#               rtrace with OPTIONS -aa 0 -ad REF_AD -as 0 -lw 1e-9 (no
#               cache; -lw so small because without a cache each sample ray
#               weighs 1/ad of its parent, and -lw 1e-4 would end the second
#               bounce and put -av in its place)
#     NAME.real REAL_RUNS sessions of real rtrace at OPTIONS, one after the
#               other (the test takes the median of their errors)
# Everything runs in the scene's folder with RAYPATH=<tmp>:.:<oracle lib>,
# where <tmp> holds our font tests/data/text/blocky.fnt as helvet.fnt (the
# rifs' text patterns ask for helvet.fnt, which is Radiance's and not ours;
# the test gives our rtrace the same font the same way).
#
# Usage: tests/data/renders/regenerate.sh [CASE...]   (default: all five;
#   RADIANCE_ORACLE_BIN=dir, REF_PASSES (64), REF_AD (1024), REAL_RUNS (5))
# Takes about 15 minutes on 2 cores.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
. "$repo/tests/oracle/oracle-bin.sh"
lib="$(cd "$bin/../lib" && pwd)"
renders="$repo/../shared/radiance-tests/renders"
ref_passes="${REF_PASSES:-64}"
ref_ad="${REF_AD:-1024}"
real_runs="${REAL_RUNS:-5}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cp "$repo/tests/data/text/blocky.fnt" "$tmp/helvet.fnt"
export RAYPATH="$tmp:.:$lib"

folder() {
  case "$1" in
    daylight) echo "$repo/radiance-scenes/daylight" ;;
    lightshelf) echo "$repo/radiance-scenes/lightshelf" ;;
    bsdf_klems) echo "$repo/radiance-scenes/bsdf_klems" ;;
    *) echo "$renders" ;;
  esac
}

# The rifs' views (trans.rif: inside.vf, fish.vf; patterns.rif: def, plan),
# and three views of the courtyard. Even resolutions: the plan view's centre
# ray would hit the apex of disk5's last cone exactly, where real rtrace's
# normal is NaN (its -ab 0 value 0, and at -ab 1 or more a fatal
# "consistency - bad ray direction in samp_hemi").
views_trans() {
  "$bin/vwrays" -fa -x 16 -y 16 -vf inside.vf
  "$bin/vwrays" -fa -x 16 -y 16 -vf fish.vf
}
views_patterns() {
  "$bin/vwrays" -fa -x 24 -y 24 -vta -vp -0.2 3.07 2.78 -vd -2.64 -0.48 -1.25 -vh 66.6667 -vv 37.5
  "$bin/vwrays" -fa -x 16 -y 16 -vtl -vp -4 2.5 2.5 -vd 0 0 -1 -vu -1 0 0 -vh 5 -vv 5
}
views_daylight() {
  "$bin/vwrays" -fa -x 20 -y 20 -vtv -vp -14 -14 1.7 -vd 1 1 -0.15 -vh 70 -vv 50
  "$bin/vwrays" -fa -x 16 -y 16 -vtv -vp 0 0 40 -vd 0 0 -1 -vu 0 1 0 -vh 60 -vv 60
  "$bin/vwrays" -fa -x 8 -y 8 -vtv -vp -0.5 3 2.5 -vd 0 1 -0.6 -vh 40 -vv 40
}
# trans only: from three points in the room at a grid over the window
# opening (the sunset sky is seen through the trans pane).
extra_trans() {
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
}
# The light shelf: from the back of the office toward the windows, and up
# at the ceiling the shelf lights.
views_lightshelf() {
  "$bin/vwrays" -fa -x 20 -y 16 -vtv -vp 3 4.6 1.5 -vd 0 -1 0.15 -vh 80 -vv 60
  "$bin/vwrays" -fa -x 16 -y 16 -vtv -vp 3 2.5 1.2 -vd 0 -0.3 1 -vh 90 -vv 90
}
extra_lightshelf() { :; }
# The Klems office: its own view (view.vf) and one up at the ceiling.
views_bsdf_klems() {
  "$bin/vwrays" -fa -x 20 -y 16 -vf view.vf
  "$bin/vwrays" -fa -x 12 -y 12 -vtv -vp 3 2.5 1.2 -vd 0 -0.3 1 -vh 90 -vv 90
}
extra_bsdf_klems() { :; }
extra_patterns() { :; }
extra_daylight() { :; }

# Per ray, the mean of the runs of $2 rays each that stdin holds.
average() {
  awk -v n="$1" '{ i = (NR - 1) % n; r[i] += $1; g[i] += $2; b[i] += $3; c[i]++ }
    END { for (i = 0; i < n; i++) printf "%.6e\t%.6e\t%.6e\n", r[i]/c[i], g[i]/c[i], b[i]/c[i] }'
}

regenerate() {
  local name="$1" out="$here/$1" dir
  dir="$(folder "$name")"
  if [ ! -d "$dir" ]; then
    echo "regenerate.sh: $dir is absent" >&2
    exit 1
  fi
  cd "$dir"
  # shellcheck disable=SC2046
  PATH="$bin:$PATH" "$bin/oconv" -f $(grep -v '^#' "$out/scene.txt") > "$tmp/real.oct"
  (cd "$tmp" && sha256sum real.oct) > "$out/real.oct.sha256"
  "views_$name" > "$tmp/views"
  { cat "$tmp/views"; "extra_$name"; } > "$out/rays.txt"
  awk 'NR % 4 == 1' "$tmp/views" > "$out/sparse.rays"
  awk -f "$out/points.awk" > "$out/points.rays"
  echo "$name: $(wc -l < "$out/rays.txt") rays, $(wc -l < "$out/sparse.rays") sparse, $(wc -l < "$out/points.rays") points"
  while read -r golden tolerance rays opts; do
    case "$golden" in ''|'#'*) continue ;; esac
    # shellcheck disable=SC2086
    "$bin/rtrace" -h $opts "$tmp/real.oct" < "$out/$rays" > "$out/$golden"
    echo "$name/$golden: $(wc -l < "$out/$golden") rays"
  done < "$out/runs.txt"
  local lines
  lines="$(grep -v '^#' "$out/noise.txt" | grep -v '^ *$')"
  while read -r tag rays factor opts; do
    local n
    n=$(wc -l < "$out/$rays")
    for _ in $(seq "$ref_passes"); do cat "$out/$rays"; done |
      # shellcheck disable=SC2086
      "$bin/rtrace" -h $opts -aa 0 -ad "$ref_ad" -as 0 -lw 1e-9 "$tmp/real.oct" | average "$n" > "$out/$tag.ref"
    : > "$out/$tag.real"
    echo "$name/$tag.ref: $(wc -l < "$out/$tag.ref") rays, $ref_passes passes (factor $factor)"
  done <<< "$lines"
  for run in $(seq "$real_runs"); do
    rm -f "$tmp/session.amb"
    while read -r tag rays factor opts; do
      # shellcheck disable=SC2086
      "$bin/rtrace" -h $opts -af "$tmp/session.amb" "$tmp/real.oct" < "$out/$rays" >> "$out/$tag.real"
    done <<< "$lines"
    echo "$name: real session $run of $real_runs"
  done
}

cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(trans patterns daylight lightshelf bsdf_klems)
for c in "${cases[@]}"; do
  regenerate "$c"
done
