#!/usr/bin/env bash
# -ab 2 at default ambient settings: time and error of real rtrace (-n 2)
# and ours (default threads) on the same irradiance points, against a
# converged reference (real rtrace -ab 2 -aa 0 -ad 2048 -as 0, averaged over
# REF_REPEAT passes). Each timed run is repeated REPS times (default 2)
# and the best kept. Writes docs/ambient-benchmark.md.
#
#   benches/ambient_throughput.sh [SCENE...]   (default: room office)
#
# SCENE is a folder of radiance-scenes/ with irradiance.rays and either
# scene.rad or a single other .rad file (office/office.rad).
#
# Uses the oracle by full path (RADIANCE_ORACLE_BIN or ../shared/tools).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -gt 0 ]; then scenes=("$@"); else scenes=(room office); fi
. "$repo/tests/oracle/oracle-bin.sh"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$repo" && cargo build --release --quiet --bin rtrace --bin oconv)
ours="${CARGO_TARGET_DIR:-$repo/target}/release/rtrace"
rows=""
for scene in "${scenes[@]}"; do
dir="$repo/radiance-scenes/$scene"
rad=scene.rad
[ -f "$dir/$rad" ] || rad="$(cd "$dir" && ls *.rad | head -1)"
(cd "$dir" && PATH="$bin:$PATH" "$bin/oconv" -f "$rad" > "$work/s.oct")
pts="$dir/irradiance.rays"
n=$(wc -l < "$pts")
reps="${REF_REPEAT:-64}"
# The reference is slow (no cache, 2048 divisions): kept between runs in
# target/, keyed by the octree, points and passes.
key=$(cat "$work/s.oct" "$pts" | cksum | cut -d' ' -f1)
ref="$repo/target/ambient-bench/$scene-$key-$reps.ref"
if [ ! -s "$ref" ]; then
  mkdir -p "$repo/target/ambient-bench"
  for _ in $(seq "$reps"); do cat "$pts"; done > "$work/ref.in"
  "$bin/rtrace" -n 2 -h -I -ab 2 -aa 0 -ad 2048 -as 0 "$work/s.oct" < "$work/ref.in" > "$ref.tmp"
  mv "$ref.tmp" "$ref"
fi
cp "$ref" "$work/ref.out"
timed() { # command... ; best wall seconds of REPS runs, output in $work/out
  local t0 t1 t best=""
  for _ in $(seq "${REPS:-2}"); do
    t0=$(date +%s.%N)
    "$@" > "$work/out"
    t1=$(date +%s.%N)
    t=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.2f", b-a}')
    if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN{exit !(a < b)}'; then best=$t; fi
  done
  echo "$best"
}
err() { # RMS of the mean-channel error relative to the mean reference
  python3 - "$work/ref.out" "$work/out" "$n" <<'PY'
import sys
n = int(sys.argv[3])
ref = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
got = [list(map(float, l.split())) for l in open(sys.argv[2]) if l.strip()]
refm = [sum(sum(ref[k * n + i]) / 3 for k in range(len(ref) // n)) / (len(ref) // n) for i in range(n)]
gotm = [sum(g) / 3 for g in got]
mean = sum(refm) / n
rms = (sum((g - r) ** 2 for g, r in zip(gotm, refm)) / n) ** 0.5
print(f"{rms / mean:.4f}")
PY
}
# The reference's own noise: half the RMS difference between the means of
# its odd and even passes, relative to its mean (what it adds to the errors).
e_ref=$(python3 - "$work/ref.out" "$n" <<'PY'
import sys
n = int(sys.argv[2])
v = [sum(map(float, l.split())) / 3 for l in open(sys.argv[1]) if l.strip()]
k = len(v) // n
a = [sum(v[j * n + i] for j in range(0, k, 2)) / len(range(0, k, 2)) for i in range(n)]
b = [sum(v[j * n + i] for j in range(1, k, 2)) / len(range(1, k, 2)) for i in range(n)]
mean = sum(v) / len(v)
print(f"{(sum((x - y) ** 2 for x, y in zip(a, b)) / n) ** 0.5 / 2 / mean:.4f}")
PY
)
t_real=$(timed sh -c "'$bin/rtrace' -n 2 -h -I -ab 2 '$work/s.oct' < '$pts'"); e_real=$(err)
t_ours=$(timed sh -c "'$ours' -h -I -ab 2 '$work/s.oct' < '$pts'"); e_ours=$(err)
ratio=$(awk -v a="$t_real" -v b="$t_ours" 'BEGIN{printf "%.2f", a/b}')
rows+="| $scene | $n | $e_ref | $t_real | $e_real | $t_ours | $e_ours | $ratio |"$'\n'
echo "| $scene | $n | $e_ref | $t_real | $e_real | $t_ours | $e_ours | $ratio |"
done
cat > "$repo/docs/ambient-benchmark.md" <<DOC
# -ab 2 throughput and error: ours against real Radiance

Made by \`benches/ambient_throughput.sh ${scenes[*]}\` on $(date +%Y-%m-%d) (2 cores).
Points: each scene's \`radiance-scenes/SCENE/irradiance.rays\` with \`-I -ab 2\` and
otherwise default settings (\`-aa .1 -ad 1024 -as 512 -ar 256\`), a fresh
cache each run (no \`-af\`), best of ${REPS:-2} runs. Error: RMS over the points of the mean-channel
irradiance error, relative to the mean of a converged reference (real
rtrace \`-ab 2 -aa 0 -ad 2048 -as 0\`, $reps passes averaged; its own noise,
from its odd against its even passes, is the "reference noise" column).
Load average when the run ended: $(cut -d' ' -f1-3 /proc/loadavg).

| scene | points | reference noise | real -n 2 (s) | real error | ours (s) | our error | speed-up |
|---|---|---|---|---|---|---|---|
${rows}
Real rtrace -n 2 runs two processes, each with its own cache (they share
records only through the ambient file, when one exists), so on two cores
it takes nearly as long as one process. Our threads share one cache: the
speed-up is that sharing times our per-ray speed over real rtrace's.
DOC
echo "wrote docs/ambient-benchmark.md"
