#!/bin/bash
# Regenerate the golden outputs of real Radiance mgf2rad for the cases in
# cases.txt: NAME.out (standard output), NAME.err (standard error),
# NAME.code (exit status), and NAME.mat for the -m case (OUTDIR stands for
# a scratch directory, and is written back in the outputs). mgf2rad runs in this directory with argv[0]
# "mgf2rad", the name it is called by from a scene or from pkgBSDF.
set -u
here=$(cd "$(dirname "$0")" && pwd)
eval "$(bash "$here/../../../../shared/tools/radiance-oracle" --env)"
cd "$here"
mkdir -p golden
scratch=$(mktemp -d)
grep -v '^#' cases.txt | while IFS='|' read -r name args input; do
    args=${args//OUTDIR/$scratch}
    rm -f "$scratch/materials.rad"
    if [ -n "$input" ]; then
        (exec -a mgf2rad "$RADIANCE_BIN/mgf2rad" $args) < "$input" > "golden/$name.out" 2> "golden/$name.err"
    else
        (exec -a mgf2rad "$RADIANCE_BIN/mgf2rad" $args) < /dev/null > "golden/$name.out" 2> "golden/$name.err"
    fi
    echo $? > "golden/$name.code"
    if [ -f "$scratch/materials.rad" ]; then cp "$scratch/materials.rad" "golden/$name.mat"; fi
    sed -i "s|$scratch|OUTDIR|g" "golden/$name.out" "golden/$name.err"
done
rm -rf "$scratch"
