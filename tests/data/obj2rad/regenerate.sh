#!/bin/bash
# Re-record real obj2rad's outputs for cases.txt (needs the Radiance
# oracle: ../../../../shared/tools/radiance-oracle). The OBJ inputs are
# ../obj2mesh's (remade there by make_inputs.py).
set -e
here=$(cd "$(dirname "$0")" && pwd)
eval "$(bash "$here/../../../../shared/tools/radiance-oracle" --env)"
cd "$here"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp ../obj2mesh/*.obj map*.txt "$work"
for g in ../obj2mesh/*.obj.gz; do b=$(basename "$g" .gz); gunzip -c "$g" > "$work/$b"; done
. ../obj2mesh/run_cases.sh
run_cases obj2rad rad "$work"
