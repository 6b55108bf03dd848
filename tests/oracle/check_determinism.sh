#!/usr/bin/env bash
# Which real rtrace settings are deterministic? For every scene (and the
# Cornell box of ../shared) and every option set given (default: the
# candidates below), traces the scene's rays with real Radiance three ways —
# as they are, twice; in reverse order; with -n 2 — and prints how many rays
# differ from the first run. A setting whose per-ray values do not depend on
# the random-number stream gives 0 for all three; only such settings can be
# compared tightly with our rtrace, whose random numbers differ.
#
#   tests/oracle/check_determinism.sh ["-ab 0 -dj 0 ..." ...]
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
if [ -n "${RADIANCE_ORACLE_BIN:-}" ]; then bin="$RADIANCE_ORACLE_BIN"
elif [ -f "$repo/../shared/tools/radiance-oracle" ]; then bin="$(bash "$repo/../shared/tools/radiance-oracle")"
else bin="${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/${PYRADIANCE_VERSION:-1.3.1}/pyradiance/bin"; fi
export RAYPATH=".:$(cd "$bin/../lib" && pwd)"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
if [ $# -eq 0 ]; then
  set -- "-ab 0" "-ab 0 -dj 0 -dt 0 -ds 0" "-ab 0 -dj 0 -dt 0 -ds 0 -ss 0" \
         "-ab 0 -dj 0 -dt 0 -ds 0 -ss 0 -lr 8" "-ab 0 -dj 0 -dt 0 -u-" \
         "-ab 0 -dj 0 -dt 0 -lr 8 -u-" "-ab 0 -dj 0 -dt 0 -ss 0 -lr 8 -u-"
fi
scenes=()
for d in "$repo"/radiance-scenes/*/; do [ -f "$d/scene.rad" ] && scenes+=("$(basename "$d")|$d|scene.rad|$d"); done
c="$repo/../shared/radiance-tests/cornell_box"
[ -f "$c/cornell.rad" ] && scenes+=("cornell|$c|cornell.rad|$repo/tests/oracle/cornell")
printf '%-18s %-11s %-40s %6s %9s %5s\n' scene rays options rerun reversed n2
for s in "${scenes[@]}"; do
  IFS='|' read -r name dir rad rays <<< "$s"
  (cd "$dir" && "$bin/oconv" "$rad" > "$work/o.oct")
  extra=""; [ -f "$dir/rtrace.opt" ] && extra="$(cat "$dir/rtrace.opt")"
  for opts in "$@"; do
    for kind in primary irradiance; do
      I=""; [ $kind = irradiance ] && I=-I+
      r() { (cd "$dir" && "$bin/rtrace" -h- $I $opts $extra "$@" "$work/o.oct"); }
      # shellcheck disable=SC2086
      r < "$rays/$kind.rays" > "$work/a"; r < "$rays/$kind.rays" > "$work/b"
      tac "$rays/$kind.rays" | r | tac > "$work/c"
      r -n 2 < "$rays/$kind.rays" > "$work/d"
      n() { diff "$work/a" "$1" | grep -c '^<' || true; }
      printf '%-18s %-11s %-40s %6s %9s %5s\n' "$name" "$kind" "$opts" "$(n "$work/b")" "$(n "$work/c")" "$(n "$work/d")"
    done
  done
done
