#!/usr/bin/env bash
# Records real Radiance's pictures for tests/shared_pictures.rs: for each rif
# of scenes.txt, real oconv -f of its inputs (hash in RIF.oct.sha256), then
# for each view of views.txt, in order, the overture and a SIZE x SIZE
# picture with real rpict sharing one ambient file per rif; all of it twice
# (runs a and b: -u+ seeds real rpict from the clock, so the two differ by
# real rpict's own noise): RIF_VIEW_a.hdr, RIF_VIEW_b.hdr.
# Usage: tests/data/pictures/regenerate.sh [RIF]  (RADIANCE_ORACLE_BIN=dir to
# choose; with RIF only that rif's pictures are recorded again)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
renders="$(cd "$here/../../../../shared/radiance-tests/renders" && pwd)"
bin="${RADIANCE_ORACLE_BIN:-${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/1.3.1/pyradiance/bin}"
[ -x "$bin/rpict" ] || { echo "regenerate.sh: no oracle in $bin" >&2; exit 1; }
lib="$(cd "$bin/../lib" && pwd)"
SIZE=96
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
export RAYPATH="$renders:$lib" PATH="$bin:$PATH"
only="${1:-}"
grep -v '^#' "$here/scenes.txt" | while read -r rif inputs; do
  [ -z "$only" ] || [ "$rif" = "$only" ] || continue
  (cd "$renders" && eval "\"$bin/oconv\" -f $inputs" > "$scratch/$rif.oct")
  sha256sum < "$scratch/$rif.oct" | cut -d' ' -f1 > "$here/$rif.oct.sha256"
  for run in a b; do
    rm -f "$scratch/$rif.amb"
    grep -v '^#' "$here/views.txt" | while read -r r view opts; do
      [ "$r" = "$rif" ] || continue
      # shellcheck disable=SC2086
      (cd "$renders" && "$bin/rpict" $opts -af "$scratch/$rif.amb" -x 64 -y 64 -ps 1 "$scratch/$rif.oct" > /dev/null \
        && "$bin/rpict" $opts -af "$scratch/$rif.amb" -x $SIZE -y $SIZE "$scratch/$rif.oct" > "$here/${rif}_${view}_$run.hdr")
      echo "$rif $view $run"
    done
  done
done
