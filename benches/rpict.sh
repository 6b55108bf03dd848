#!/usr/bin/env bash
# Times real rpict against ours (release build, all cores) at the same
# settings on radiance-scenes/room, outdoor and office (their view.vf, real
# oconv's frozen octree): rpict's defaults (-ps 4 adaptive sampling) and
# -ps 1 (every pixel), at -ab 0 and, when our renderer accepts it, -ab 1.
# Each case is run REPS times (default 3), real and ours alternating, and
# the best wall time of each kept.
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

run_once() { # command... ; wall time in seconds of one run, or "failed"
  local t0 t1
  t0=$(date +%s.%N)
  if ! "$@" > "$work/out.hdr" 2>"$work/err"; then echo failed; return; fi
  t1=$(date +%s.%N)
  "$bin/getinfo" -d < "$work/out.hdr" | grep -q "^-Y" || { echo failed; return; }
  echo "$t1 - $t0" | bc -l
}

faster() { # a b ; the smaller, "failed" if either failed
  if [ "$1" = failed ] || [ "$2" = failed ]; then echo failed
  elif [ -z "$1" ] || [ "$(echo "$2 < $1" | bc -l)" = 1 ]; then echo "$2"
  else echo "$1"; fi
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
      # Real and ours alternate, so a change in the machine's load between
      # runs reaches both.
      real_t="" ours_t=""
      for _ in $(seq "$reps"); do
        real_t=$(faster "$real_t" "$(cd "$dir" && run_once "$bin/rpict" $opts "$work/$scene.oct")")
        ours_t=$(faster "$ours_t" "$(cd "$dir" && run_once "$ours" $opts "$work/$scene.oct")")
      done
      [ "$real_t" = failed ] || real_t=$(printf '%.3f' "$real_t")
      [ "$ours_t" = failed ] || ours_t=$(printf '%.3f' "$ours_t")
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
  echo "Made by \`benches/rpict.sh $reps $res0 $res1\` on $(nproc) cores ($(date -u +%Y-%m-%d)); best of $reps runs"
  echo "(real and ours alternating), wall time, real rpict (one process) against ours (release, all cores)."
  echo
  echo "$table"
} > "$repo/docs/rpict-benchmark.md"
