# Sourced by scripts that call real Radiance: sets `bin` to the oracle's
# bin folder and RAYPATH to ".:" its lib folder, or exits with a message.
# Looks at $RADIANCE_ORACLE_BIN, then ../shared/tools/radiance-oracle (which
# installs it), then the folder that installer uses. Needs `repo` set.
if [ -n "${RADIANCE_ORACLE_BIN:-}" ]; then
  bin="$RADIANCE_ORACLE_BIN"
elif [ -f "$repo/../shared/tools/radiance-oracle" ]; then
  bin="$(bash "$repo/../shared/tools/radiance-oracle")"
elif [ -x "${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/${PYRADIANCE_VERSION:-1.3.1}/pyradiance/bin/rtrace" ]; then
  bin="${XDG_CACHE_HOME:-$HOME/.cache}/radiance-oracle/${PYRADIANCE_VERSION:-1.3.1}/pyradiance/bin"
else
  echo "$(basename "$0"): no oracle (set RADIANCE_ORACLE_BIN or provide ../shared/tools)" >&2
  exit 1
fi
export RAYPATH=".:$(cd "$bin/../lib" && pwd)"
