#!/usr/bin/env bash
# The project-scale benchmark of issue 11: real oconv and rpict against ours
# on radiance-scenes/project (an open-plan office floor of ~45k objects made
# by genbox, genprism, xform arrays and gendaylit, with glass, dielectric,
# illum, spotlights, 78 light panels and wood, tile and plaster patterns).
#
#   benches/project.sh [REPS] [RES0] [RES1] [RES2]  (default 3, 512, 384, 128)
#
# oconv: `oconv -f project.rad` with each toolchain's own generators first on
# PATH (real genbox/xform/gendaylit for real oconv, ours for ours), and
# `oconv -f` of the scene expanded once into one flat file (oconv alone);
# the two octrees are compared with cmp. rpict (real: one process; ours: its
# default threads) on real oconv's octree from project/office.vf, at -ab 0
# with rpict's defaults at RES0, -ab 0 -ps 1 -pj 0 at RES1, and -ab 1 and
# -ab 2 with an ambient file (made afresh in each run) at RES2. Each case runs
# REPS times, real and ours alternating; the run with the best wall time is
# kept, with its CPU time (user + system, generators included for oconv)
# and peak RSS. On a shared machine the CPU ratio is the steadier figure.
# Agreement: the 16x16-pixel block brightnesses of our picture against real
# rpict's (median and 90th percentile of the relative differences,
# benches/project_compare.py), beside the same figures for real rpict
# against itself with another random sequence (-pj changed by 0.05, which
# also moves the pixel samples by a twentieth of a pixel): real's own noise.
# Writes docs/project-benchmark.md's table to stdout; pictures and the
# octrees stay in $WORK (default: a temporary folder, removed at the end).
# Needs real Radiance (RADIANCE_ORACLE_BIN, or the radiance-oracle tool of
# ../shared) and the machine as quiet as it can be.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
reps="${1:-3}"
res0="${2:-512}"
res1="${3:-384}"
res2="${4:-128}"
if [ -z "${RADIANCE_ORACLE_BIN:-}" ] && [ -f "$repo/../shared/tools/radiance-oracle" ]; then
  eval "$(bash "$repo/../shared/tools/radiance-oracle" --env)"
  RADIANCE_ORACLE_BIN="$RADIANCE_BIN"
fi
bin="${RADIANCE_ORACLE_BIN:?project.sh: set RADIANCE_ORACLE_BIN to the bin folder of real Radiance}"
lib="$(cd "$bin/../lib" && pwd)"
export RAYPATH=".:$lib"
if [ -n "${WORK:-}" ]; then
  work="$WORK"; mkdir -p "$work"
else
  work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fi
(cd "$repo" && cargo build --release --quiet --bin oconv --bin rpict --bin xform \
  --bin genbox --bin genprism --bin gendaylit)
ours="${CARGO_TARGET_DIR:-$repo/target}/release"
scene="$repo/radiance-scenes/project"
cd "$scene"

# run_once OUT CMD... : "WALL RSS_KB CPU" of one run (stdout to OUT; CPU is
# user + system seconds, children included), or "failed".
run_once() {
  local out="$1"; shift
  if ! /usr/bin/time -f "%e %M %U %S" -o "$work/time" "$@" > "$out" 2> "$work/err"; then
    echo failed; return
  fi
  tail -1 "$work/time" | awk '{ printf "%s %s %.2f\n", $1, $2, $3 + $4 }'
}
# best A B : the one of two runs with the smaller wall time.
best() {
  if [ "$1" = failed ] || [ "$2" = failed ]; then echo failed
  elif [ -z "$1" ] || [ "$(echo "${2%% *} < ${1%% *}" | bc -l)" = 1 ]; then echo "$2"
  else echo "$1"; fi
}
# row LABEL REAL OURS : a table row (wall, CPU, RSS of each best run).
row() {
  echo "$2 $3" | awk -v l="$1" '{ printf "| %s | %.2f | %.2f | %.2fx | %.2f | %.2f | %.2fx | %.0f / %.0f |\n",
    l, $1, $4, $1 / $4, $3, $6, $3 / $6, $2 / 1024, $5 / 1024 }'
}

echo "| step | real wall (s) | ours wall (s) | real/ours wall | real CPU (s) | ours CPU (s) | real/ours CPU | peak RSS real / ours (MB) |"
echo "|---|---|---|---|---|---|---|---|"

# ---- oconv
PATH="$bin:$PATH" "$bin/xform" project.rad > "$work/flat.rad"
nobj=$(grep -cE '^[^#!][^ ]* +[a-z]+ +[^ ]+ *$' "$work/flat.rad" || true)
for case in project.rad flat; do
  input=project.rad
  [ "$case" = flat ] && input="$work/flat.rad"
  real_t="" ours_t=""
  for _ in $(seq "$reps"); do
    real_t=$(best "$real_t" "$(PATH="$bin:$PATH" run_once "$work/real.oct" "$bin/oconv" -f "$input")")
    ours_t=$(best "$ours_t" "$(PATH="$ours:$PATH" run_once "$work/ours.oct" "$ours/oconv" -f "$input")")
  done
  same="identical"
  cmp -s "$work/real.oct" "$work/ours.oct" || same="DIFFERENT"
  label="oconv -f project.rad (with generators)"
  [ "$case" = flat ] && label="oconv -f of the expanded scene"
  row "$label, octrees $same" "$real_t" "$ours_t"
done
oct="$work/real.oct"
PATH="$bin:$PATH" "$bin/oconv" -f project.rad > "$oct"

# ---- rpict
agree() { # ours.hdr real.hdr
  python3 "$repo/benches/project_compare.py" "$bin/pvalue" "$1" 16 "$2" 16
}
cases=(
  "$res0|-ab 0|0.67"
  "$res1|-ab 0 -ps 1 -pj 0|0"
  "$res2|-ab 1 -ad 128 -as 32 -aa .2 -ar 16|0.67"
  "$res2|-ab 2 -ad 64 -as 16 -aa .25 -ar 8|0.67"
)
agreement=""
for c in "${cases[@]}"; do
  IFS='|' read -r res opts pj <<< "$c"
  amb=""
  case "$opts" in *-ab\ 0*) ;; *) amb="-af $work/run.amb" ;; esac
  # shellcheck disable=SC2086
  args=(-vf office.vf -x "$res" -y "$res" $opts $amb)
  real_t="" ours_t=""
  for _ in $(seq "$reps"); do
    rm -f "$work/run.amb"
    real_t=$(best "$real_t" "$(run_once "$work/real.hdr" "$bin/rpict" "${args[@]}" "$oct")")
    rm -f "$work/run.amb"
    ours_t=$(best "$ours_t" "$(run_once "$work/ours.hdr" "$ours/rpict" "${args[@]}" "$oct")")
  done
  rm -f "$work/run.amb"
  pj2=$(echo "$pj + 0.05" | bc -l)
  run_once "$work/real2.hdr" "$bin/rpict" "${args[@]}" -pj "$pj2" "$oct" > /dev/null
  rm -f "$work/run.amb"
  a=$(agree "$work/ours.hdr" "$work/real.hdr")
  n=$(agree "$work/real2.hdr" "$work/real.hdr")
  tag=$(echo "$opts" | tr -d ' .-')
  cp "$work/real.hdr" "$work/real-$tag.hdr"; cp "$work/ours.hdr" "$work/ours-$tag.hdr"
  row "rpict \`-x $res -y $res $opts\`" "$real_t" "$ours_t"
  agreement+="| \`-x $res -y $res $opts\` | $(echo "$a" | awk '{printf "%.1f%% / %.1f%% / %.1f%%", 100*$1, 100*$2, 100*$3}') | $(echo "$n" | awk '{printf "%.1f%% / %.1f%% / %.1f%%", 100*$1, 100*$2, 100*$3}') |
"
done
echo
echo "$nobj objects in the expanded scene."
echo
echo "| rpict settings | blocks ours vs real: median / 90th pct / max | real vs real (-pj + 0.05): median / 90th pct / max |"
echo "|---|---|---|"
printf "%s" "$agreement"
