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
. "$repo/tests/oracle/oracle-bin.sh"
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
best() { # expected-lines command... ; prints the best wall time of $reps runs,
  # in seconds, or "failed" if a run fails or prints the wrong number of lines
  local want="$1" b="" t0 t1 t got
  shift
  for _ in $(seq "$reps"); do
    t0=$(date +%s.%N)
    if ! "$@" > "$work/out" 2> "$work/err"; then
      echo "rtrace failed: $(head -3 "$work/err")" >&2; echo failed; return
    fi
    t1=$(date +%s.%N)
    got=$(wc -l < "$work/out")
    if [ "$got" != "$want" ]; then
      echo "rtrace printed $got lines for $want rays" >&2; echo failed; return
    fi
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
  local tr; tr=$(cd "$dir" && best "$n" sh -c "'$bin/rtrace' -n 2 $opts '$work/$name.oct' < '$work/$name.rays'")
  local line="| $name | $n | $tr |"
  if [ -n "$ours" ]; then
    # shellcheck disable=SC2086
    local to; to=$(cd "$dir" && best "$n" sh -c "'$ours' $opts '$work/$name.oct' < '$work/$name.rays'")
    local ratio=—
    if [ "$tr" != failed ] && [ "$to" != failed ]; then
      ratio=$(awk -v a="$tr" -v b="$to" 'BEGIN{printf "%.2f", a/b}')
    fi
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
    echo "Times are the best wall time of $reps runs (each run's output is checked to"
    echo "have one line per ray; \`failed\` means a run exited non-zero or did not)."
    echo "Load average when the run ended: $(cut -d' ' -f1-3 /proc/loadavg) — the machine is"
    echo "shared, so repeat on an idle one before drawing fine conclusions."
    echo
    echo "| scene | rays | real rtrace -n 2 (s) | ours (s) | speed-up (real/ours) |"
    echo "|---|---|---|---|---|"
    printf '%s\n' "${rows[@]}"
  } > "$repo/docs/rtrace-benchmark.md"
  echo "wrote docs/rtrace-benchmark.md"
else
  echo "docs/rtrace-benchmark.md not written: our rtrace is missing"
fi
