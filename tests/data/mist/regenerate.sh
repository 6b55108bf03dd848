#!/usr/bin/env bash
# Rebuilds the goldens of tests/mist.rs with real Radiance 6:
#   rays.py writes the ray files;
#   real oconv makes each octree of octrees.txt (in a temporary folder);
#   for each case of cases.txt real rtrace writes expected/NAME.real (kinds
#   exact and near, one run with the case's -u-) or expected/NAME.real1 and
#   NAME.real2 (kind mc: two runs with -u+, which seeds real rtrace's random
#   numbers with the time, so the runs are a second apart);
#   for each of the faulty mists (bad_args, many_sources, unknown_source:
#   boxes.rad and that file, one ray down through the mist) real rtrace's
#   messages and exit code, in expected/NAME.err.
#
# Usage: tests/data/mist/regenerate.sh   (RADIANCE_ORACLE_BIN=dir to choose)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
# shellcheck source=../../oracle/oracle-bin.sh
source "$repo/tests/oracle/oracle-bin.sh"
cd "$here"
python3 rays.py
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
grep -v '^#' octrees.txt | while read -r name files; do
  # shellcheck disable=SC2086
  "$bin/oconv" $files > "$tmp/$name.oct"
done
mkdir -p expected
grep -v '^#' cases.txt | while read -r name oct rays kind opts; do
  if [ "$kind" != mc ]; then
    # shellcheck disable=SC2086
    "$bin/rtrace" -h $opts "$tmp/$oct.oct" < "$rays" > "expected/$name.real"
  else
    for run in 1 2; do
      sleep 1.1
      # shellcheck disable=SC2086
      "$bin/rtrace" -h $opts "$tmp/$oct.oct" < "$rays" > "expected/$name.real$run"
    done
  fi
  echo "mist: $name ($kind) $(wc -l < "$rays") rays"
done
for name in bad_args many_sources unknown_source; do
  "$bin/oconv" boxes.rad "$name.rad" > "$tmp/$name.oct"
  status=0
  echo "0 0 3 0 0 -1" | "$bin/rtrace" -h "$tmp/$name.oct" > /dev/null 2> "$tmp/$name.err" || status=$?
  { cat "$tmp/$name.err"; echo "exit $status"; } > "expected/$name.err"
  echo "mist: $name: exit $status"
done
