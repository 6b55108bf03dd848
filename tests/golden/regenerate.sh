#!/usr/bin/env bash
# Rebuilds tests/golden/ with real Radiance 6 (the oracle), by full path:
#   tests/golden/SCENE/real.oct        real `oconv scene.rad`, run in the
#                                      scene's folder (non-frozen, as default)
#   tests/golden/SCENE/CASE.txt        real `rtrace -h- -ov [-I+] SETTING` on
#                                      it, one "r g b" line per ray
# for every radiance-scenes/SCENE and the Cornell box of ../shared. CASE is
# SETTING.primary / SETTING.irradiance for each line of
# tests/oracle/settings.txt, then FIRSTSETTING+VARIANT for each line of the
# scene's `variants`; the scene's rtrace.opt is added to every run. This must
# stay the same as cases() in tests/oracle/common.rs.
#
# Usage: tests/golden/regenerate.sh     (installs the oracle if needed)
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
golden="$repo/tests/golden"
. "$repo/tests/oracle/oracle-bin.sh"
lib="$(cd "$bin/../lib" && pwd)"
export RAYPATH=".:$lib"

# settings: "name opts..." lines without comments
mapfile -t settings < <(grep -v '^\s*#' "$repo/tests/oracle/settings.txt" | grep -v '^\s*$')
first_name="$(echo "${settings[0]}" | awk '{print $1}')"
first_opts="$(echo "${settings[0]}" | cut -d' ' -f2- | sed 's/^ *//')"

run_scene() { # name dir radfile raysdir
  local name="$1" dir="$2" rad="$3" rays="$4" out="$golden/$1"
  mkdir -p "$out"
  rm -f "$out"/*.txt "$out"/real.oct
  (cd "$dir" && "$bin/oconv" "$rad" > "$out/real.oct")
  local extra=""
  [ -f "$dir/rtrace.opt" ] && extra="$(grep -v '^\s*#' "$dir/rtrace.opt" | tr '\n' ' ')"
  local runs=()
  for s in "${settings[@]}"; do runs+=("$s"); done
  if [ -f "$dir/variants" ]; then
    while read -r vname vopts; do
      case "$vname" in ''|'#'*) continue ;; esac
      runs+=("$first_name$vname $first_opts $vopts")
    done < "$dir/variants"
  fi
  for r in "${runs[@]}"; do
    local rname ropts
    rname="$(echo "$r" | awk '{print $1}')"
    ropts="$(echo "$r" | cut -d' ' -f2-)"
    # shellcheck disable=SC2086
    (cd "$dir" && "$bin/rtrace" -h- -ov $ropts $extra "$out/real.oct" < "$rays/primary.rays" > "$out/$rname.primary.txt")
    # shellcheck disable=SC2086
    (cd "$dir" && "$bin/rtrace" -h- -ov -I+ $ropts $extra "$out/real.oct" < "$rays/irradiance.rays" > "$out/$rname.irradiance.txt")
  done
  echo "regenerated tests/golden/$name: $(ls "$out" | wc -l) files"
}

for d in "$repo"/radiance-scenes/*/; do
  [ -f "$d/scene.rad" ] || continue
  run_scene "$(basename "$d")" "$d" scene.rad "$d"
done
cornell="$repo/../shared/radiance-tests/cornell_box"
if [ -f "$cornell/cornell.rad" ]; then
  run_scene cornell "$cornell" cornell.rad "$repo/tests/oracle/cornell"
else
  echo "regenerate.sh: ../shared/radiance-tests is absent: Cornell box goldens not rebuilt" >&2
fi
