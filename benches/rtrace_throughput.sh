#!/usr/bin/env bash
# Times real rtrace (-n 2) against ours (release build, default threads) on
# the same rays: 200k primary rays (a 500 x 400 view grid from vwrays) on
# radiance-scenes/room and on the Cornell box of ../shared, at -ab 0 and
# otherwise default settings, both on real oconv's octree. Prints the times
# and the ratio and, when both tools ran, writes docs/rtrace-benchmark.md.
#
#   benches/rtrace_throughput.sh [REPS]     (default 3 repetitions; best kept)
#
# Uses the oracle by full path (RADIANCE_ORACLE_BIN or ../shared/tools).
# Leaves no process running. Needs the machine to itself for honest numbers.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
reps="${1:-3}"
if [ -n "${RADIANCE_ORACLE_BIN:-}" ]; then
  bin="$RADIANCE_ORACLE_BIN"
elif [ -f "$repo/../shared/tools/radiance-oracle" ]; then
  bin="$(bash "$repo/../shared/tools/radiance-oracle")"
elif [ -x "${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/${PYRADIANCE_VERSION:-1.3.1}/pyradiance/bin/rtrace" ]; then
  bin="${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/${PYRADIANCE_VERSION:-1.3.1}/pyradiance/bin"
else
  echo "rtrace_throughput.sh: no oracle (set RADIANCE_ORACLE_BIN or provide ../shared)" >&2
  exit 1
fi
export RAYPATH=".:$(cd "$bin/../lib" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

ours=""
if (cd "$repo" && cargo build --release --quiet --bin rtrace) 2>"$work/build.log"; then
  ours="${CARGO_TARGET_DIR:-$repo/target}/release/rtrace"
else
  echo "our rtrace did not build (not on this branch yet?): timing real Radiance only" >&2
  sed 's/^/  /' "$work/build.log" | tail -5 >&2
fi

opts="-h- -ab 0"
best() { # command... ; prints the best wall time of $reps runs, in seconds
  local b="" t0 t1 t
  for _ in $(seq "$reps"); do
    t0=$(date +%s.%N)
    "$@" > /dev/null
    t1=$(date +%s.%N)
    t=$(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}')
    if [ -z "$b" ] || awk -v t="$t" -v b="$b" 'BEGIN{exit !(t<b)}'; then b=$t; fi
  done
  printf '%.3f' "$b"
}

rows=()
bench() { # name dir radfile viewfile
  local name="$1" dir="$2" rad="$3" vf="$4"
  (cd "$dir" && "$bin/oconv" "$rad" > "$work/$name.oct")
  "$bin/vwrays" -fa -vf "$vf" -x 500 -y 400 -pa 0 > "$work/$name.rays"
  local n
  n=$(wc -l < "$work/$name.rays")
  # shellcheck disable=SC2086
  local tr; tr=$(cd "$dir" && best sh -c "'$bin/rtrace' -n 2 $opts '$work/$name.oct' < '$work/$name.rays'")
  local line="| $name | $n | $tr |"
  if [ -n "$ours" ]; then
    # shellcheck disable=SC2086
    local to; to=$(cd "$dir" && best sh -c "'$ours' $opts '$work/$name.oct' < '$work/$name.rays'")
    local ratio; ratio=$(awk -v a="$tr" -v b="$to" 'BEGIN{printf "%.2f", a/b}')
    line="$line $to | $ratio |"
  else
    line="$line — | — |"
  fi
  echo "$line"
  rows+=("$line")
}

echo "| scene | rays | real rtrace -n 2 (s) | ours (s) | speed-up (real/ours) |"
echo "|---|---|---|---|---|"
bench room "$repo/radiance-scenes/room" scene.rad "$repo/radiance-scenes/room/view.vf"
cornell="$repo/../shared/radiance-tests/cornell_box"
if [ -f "$cornell/cornell.rad" ]; then
  bench cornell "$cornell" cornell.rad "$cornell/cornell.vf"
else
  echo "(Cornell box skipped: ../shared/radiance-tests is absent)"
fi

if [ -n "$ours" ]; then
  {
    echo "# rtrace throughput: ours against real Radiance"
    echo
    echo "Made by \`benches/rtrace_throughput.sh $reps\` on $(date -u +%Y-%m-%d) ($(nproc) cores,"
    echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'))."
    echo "Rays: a 500 x 400 grid of primary rays from \`vwrays\` of each scene's view;"
    echo "options \`$opts\` (other settings default); both tools read real oconv's"
    echo "octree. Real rtrace runs with \`-n 2\`, ours with its default threads."
    echo "Times are the best wall time of $reps runs, output sent to /dev/null."
    echo
    echo "| scene | rays | real rtrace -n 2 (s) | ours (s) | speed-up (real/ours) |"
    echo "|---|---|---|---|---|"
    printf '%s\n' "${rows[@]}"
  } > "$repo/docs/rtrace-benchmark.md"
  echo "wrote docs/rtrace-benchmark.md"
else
  echo "docs/rtrace-benchmark.md not written: our rtrace is missing"
fi
