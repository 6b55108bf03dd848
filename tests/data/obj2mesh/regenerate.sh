#!/bin/sh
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
mkdir -p golden
grep -v '^#' cases.txt | while IFS='|' read -r name input args; do
    name=$(echo $name); input=$(echo $input)
    [ -n "$name" ] || continue
    if [ "$input" = "-" ]; then input=/dev/null; else input="$work/$input"; fi
    set +e
    (cd "$work" && RAYPATH=. "$RADIANCE_BIN/obj2mesh" $args < "$input" > out 2> err; echo $? > rc)
    set -e
    if [ "$(wc -c < "$work/out")" -gt 100000 ]; then
        gzip -9nc "$work/out" > "golden/$name.rtm.gz"
    else
        cp "$work/out" "golden/$name.rtm"
    fi
    cp "$work/err" "golden/$name.err"
    cp "$work/rc" "golden/$name.rc"
done
ls golden | wc -l
