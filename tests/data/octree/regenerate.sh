#!/bin/sh
# Regenerate the golden octrees of tests/octree.rs with real Radiance oconv.
# Run from anywhere; writes next to this script. Each line of cases.txt is
# "output.oct oconv-arguments...", the arguments relative to this directory.
set -e
ORACLE=${ORACLE:-/root/.cache/radiance-oracle/1.3.1/pyradiance/bin}
cd "$(dirname "$0")"
while read -r out args; do
    [ -z "$out" ] && continue
    case "$out" in \#*) continue ;; esac
    # shellcheck disable=SC2086
    "$ORACLE/oconv" $args > "$out" 2> "$out.err" || true
done < cases.txt
