#!/usr/bin/env bash
# Times real rpict against ours (release build, all cores) at the same
# settings on radiance-scenes/room, outdoor and office (their view.vf, real
# oconv's frozen octree): rpict's defaults (-ps 4 adaptive sampling) and
# -ps 1 (every pixel), at -ab 0 and, when our renderer accepts it, -ab 1.
# Each case is run REPS times (default 3) and the best wall time kept.
# Writes the table to docs/rpict-benchmark.md (and prints it).
#
#   benches/rpict.sh [REPS] [RESOLUTION] [AB1_RESOLUTION]
#                                   (default 3, 1024, and 512 for -ab 1)
#
# Real Radiance is found by RADIANCE_ORACLE_BIN or in its cache folder.
# Leaves no process running. Needs the machine to itself for honest numbers.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
reps="${1:-3}"
res0="${2:-1024}"
res1="${3:-512}"
bin="${RADIANCE_ORACLE_BIN:-${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/${PYRADIANCE_VERSION:-1.3.1}/pyradiance/bin}"
if [ ! -x "$bin/rpict" ]; then
  echo "rpict.sh: no real rpict (set RADIANCE_ORACLE_BIN)" >&2
  exit 1
fi
export RAYPATH=".:$(cd "$bin/../lib" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$repo" && cargo build --release --quiet --bin rpict)
ours="${CARGO_TARGET_DIR:-$repo/target}/release/rpict"

best() { # command... ; best wall time in seconds of $reps runs, or "failed"
  local b="" t0 t1 t
  for _ in $(seq "$reps"); do
    t0=$(date +%s.%N)
    if ! "$@" > "$work/out.hdr" 2>"$work/err"; then echo failed; return; fi
    t1=$(date +%s.%N)
    "$bin/getinfo" -d < "$work/out.hdr" | grep -q "^-Y" || { echo failed; return; }
    t=$(echo "$t1 - $t0" | bc -l)
    if [ -z "$b" ] || [ "$(echo "$t < $b" | bc -l)" = 1 ]; then b=$t; fi
  done
  printf '%.3f' "$b"
}

table="| scene | settings | real rpict (s) | ours (s) | speed-up |
|---|---|---|---|---|"
for scene in room outdoor office; do
  dir="$repo/radiance-scenes/$scene"
  rad=scene.rad
  [ -f "$dir/$rad" ] || rad="$(cd "$dir" && ls *.rad | head -1)"
  (cd "$dir" && PATH="$bin:$PATH" "$bin/oconv" -f "$rad") > "$work/$scene.oct"
  for ab in 0 1; do
    res=$res0
    [ "$ab" = 1 ] && res=$res1
    for ps in "" "-ps 1 -pj 0"; do
      opts="-vf $dir/view.vf -x $res -y $res -ab $ab $ps"
      if ! "$ours" $opts -x 8 -y 8 "$work/$scene.oct" > /dev/null 2>&1; then
        echo "ours refuses -ab $ab (not on this branch yet): skipped" >&2
        continue
      fi
      real_t=$(cd "$dir" && best "$bin/rpict" $opts "$work/$scene.oct")
      ours_t=$(cd "$dir" && best "$ours" $opts "$work/$scene.oct")
      ratio="-"
      if [ "$real_t" != failed ] && [ "$ours_t" != failed ]; then
        ratio=$(printf '%.2fx' "$(echo "$real_t / $ours_t" | bc -l)")
      fi
      table+="
| $scene | \`-x $res -y $res -ab $ab ${ps:--ps 4}\` | $real_t | $ours_t | $ratio |"
    done
  done
done
echo "$table"
{
  echo "# rpict benchmark"
  echo
  echo "Made by \`benches/rpict.sh $reps $res0 $res1\` on $(nproc) cores ($(date -u +%Y-%m-%d)); best of $reps runs,"
  echo "wall time, real rpict (one process) against ours (release, all cores)."
  echo
  echo "$table"
} > "$repo/docs/rpict-benchmark.md"
