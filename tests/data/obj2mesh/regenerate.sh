#!/bin/bash
# Re-record real obj2mesh's outputs for cases.txt (needs the Radiance
# oracle: ../../../../shared/tools/radiance-oracle). Inputs are remade by
# make_inputs.py first.
set -e
here=$(cd "$(dirname "$0")" && pwd)
eval "$(bash "$here/../../../../shared/tools/radiance-oracle" --env)"
cd "$here"
python3 make_inputs.py
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp *.obj *.mat "$work"
for g in *.obj.gz; do gunzip -c "$g" > "$work/${g%.gz}"; done
. ./run_cases.sh
run_cases obj2mesh rtm "$work"
