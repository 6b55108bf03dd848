#!/usr/bin/env bash
# Rebuilds the inputs and goldens of tests/volumes.rs with real Radiance 6:
#   mesh/blob.rtm         real `obj2mesh -a blob.mat blob.obj`
#   instance/cube.rtm     real `obj2mesh cube.obj`
#   instance/thing.oct    real `oconv -f thing.rad`
#   instance/nest.oct     real `oconv -f nest.rad`
# and in each case folder (scene.rad, opts):
#   rays.txt              real `vwrays` of the view in the folder's view.vf
#   real.oct              real `oconv scene.rad`
#   golden.txt            real `rtrace -h $(cat opts) real.oct < rays.txt`
#   golden_irradiance.txt the same with -I
#   golden_fields.txt     the same with -oLMmNnu... fields (see FIELDS below)
# The OBJ files are written by make_inputs.py. Run from anywhere:
#   tests/data/volumes/regenerate.sh   (RADIANCE_ORACLE_BIN=dir to choose)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${RADIANCE_ORACLE_BIN:-${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/1.3.1/pyradiance/bin}"
if [ ! -x "$bin/rtrace" ]; then
  echo "regenerate.sh: no oracle in $bin (set RADIANCE_ORACLE_BIN)" >&2
  exit 1
fi
lib="$(cd "$bin/../lib" && pwd)"
export RAYPATH=".:$lib" PATH="$bin:$PATH"
FIELDS=LMmNnp
python3 "$here/make_inputs.py"
(cd "$here/mesh" && "$bin/obj2mesh" -a blob.mat blob.obj blob.rtm)
(cd "$here/instance" && "$bin/obj2mesh" cube.obj cube.rtm && "$bin/oconv" -f thing.rad > thing.oct \
  && "$bin/oconv" -f nest.rad > nest.oct)
for d in "$here"/*/; do
  [ -f "$d/scene.rad" ] || continue
  (
    cd "$d"
    # shellcheck disable=SC2046
    "$bin/vwrays" $(cat view.vf) > rays.txt
    "$bin/oconv" scene.rad > real.oct
    # shellcheck disable=SC2046
    "$bin/rtrace" -h $(cat opts) real.oct < rays.txt > golden.txt
    # shellcheck disable=SC2046
    "$bin/rtrace" -h $(cat opts) -I real.oct < rays.txt > golden_irradiance.txt
    # shellcheck disable=SC2046
    "$bin/rtrace" -h $(cat opts) -o$FIELDS real.oct < rays.txt > golden_fields.txt
  )
  echo "$(basename "$d"): $(wc -l < "$d/rays.txt") rays"
done
