#!/usr/bin/env bash
# Rebuilds the data of tests/material_goldens.rs's ashik2 noise test with
# real Radiance 6, in this folder:
#   real.oct    real `oconv scene.rad`
#   rays.txt    what rays.py prints
#   NAME.ref    for each line "NAME factor OPTIONS" of runs.txt, the
#               converged reference: per ray, the mean of REF_PASSES (256)
#               passes of real `rtrace -h OPTIONS real.oct` (each pass has
#               its own samples: real rtrace's -u+ and its sample index)
#   NAME.real   REAL_RUNS (5) sessions of real rtrace at OPTIONS, one after
#               the other, a second apart (real rtrace seeds its random
#               numbers from the clock), whose errors against NAME.ref are
#               real rtrace's own noise
# Usage: tests/data/ashik_noise/regenerate.sh   (RADIANCE_ORACLE_BIN=dir)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
. "$repo/tests/oracle/oracle-bin.sh"
lib="$(cd "$bin/../lib" && pwd)"
export RAYPATH=".:$lib"
cd "$here"
ref_passes="${REF_PASSES:-256}"
real_runs="${REAL_RUNS:-5}"
python3 rays.py > rays.txt
"$bin/oconv" scene.rad > real.oct
n=$(wc -l < rays.txt)
while read -r tag factor opts; do
  case "$tag" in ''|'#'*) continue ;; esac
  for _ in $(seq "$ref_passes"); do cat rays.txt; done |
    # shellcheck disable=SC2086
    "$bin/rtrace" -h $opts real.oct |
    awk -v n="$n" '{ i = (NR - 1) % n; r[i] += $1; g[i] += $2; b[i] += $3; c[i]++ }
      END { for (i = 0; i < n; i++) printf "%.6e\t%.6e\t%.6e\n", r[i]/c[i], g[i]/c[i], b[i]/c[i] }' > "$tag.ref"
  : > "$tag.real"
  for _ in $(seq "$real_runs"); do
    sleep 1
    # shellcheck disable=SC2086
    "$bin/rtrace" -h $opts real.oct < rays.txt >> "$tag.real"
  done
  echo "$tag: $n rays, reference of $ref_passes passes, $real_runs real sessions (factor $factor)"
done < runs.txt
