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
mkdir -p golden
grep -v '^#' cases.txt | while IFS='|' read -r name input args; do
    name=$(echo $name); input=$(echo $input)
    [ -n "$name" ] || continue
    if [ "$input" = "-" ]; then input=/dev/null; else input="$work/$input"; fi
    set +e
    (cd "$work" && bash -c "exec -a obj2rad \"$RADIANCE_BIN/obj2rad\" $args" < "$input" > out 2> err; echo $? > rc)
    set -e
    if [ "$(wc -c < "$work/out")" -gt 100000 ]; then
        gzip -9nc "$work/out" > "golden/$name.rad.gz"
    else
        cp "$work/out" "golden/$name.rad"
    fi
    cp "$work/err" "golden/$name.err"
    cp "$work/rc" "golden/$name.rc"
done
ls golden | wc -l
