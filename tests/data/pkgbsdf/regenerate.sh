#!/bin/bash
# Regenerate the golden outputs of real Radiance pkgBSDF for the cases in
# cases.txt: golden/NAME.out, .err, .code, and golden/NAME.files/ holding
# the files the run made (scene files without -s, octrees with -i).
# Each case runs in an empty directory with argv[0] "pkgBSDF", RAYPATH set
# to this directory and the shared test scenes, and real Radiance first on
# PATH for pkgBSDF's own mgf2rad and oconv. The temporary MGF file's
# random name (/tmp/rtXXXXXX, in mgf2rad's header and in messages) is
# written as /tmp/rtXXXXXX.
set -u
here=$(cd "$(dirname "$0")" && pwd)
eval "$(bash "$here/../../../../shared/tools/radiance-oracle" --env)"
shared=$(cd "$here/../../../../shared/radiance-tests/renders" && pwd)
cd "$here"
rm -rf golden && mkdir golden
grep -v '^#' cases.txt | while IFS='|' read -r name args; do
    scratch=$(mktemp -d)
    (cd "$scratch" && RAYPATH="$here:$shared" PATH="$RADIANCE_BIN:$PATH" exec -a pkgBSDF "$RADIANCE_BIN/pkgBSDF" $args) \
        < /dev/null > "golden/$name.out" 2> "golden/$name.err"
    echo $? > "golden/$name.code"
    sed -i 's|/tmp/rt[A-Za-z0-9]\{6\}|/tmp/rtXXXXXX|g' "golden/$name.out" "golden/$name.err"
    if [ -n "$(ls -A "$scratch")" ]; then
        mkdir "golden/$name.files" && cp "$scratch"/* "golden/$name.files/"
    fi
    rm -rf "$scratch"
done
# The test scene that runs pkgBSDF: real oconv (and real pkgBSDF, mgf2rad,
# xform) on ../shared/radiance-tests/renders/blinds.rad.
(cd "$shared" && PATH="$RADIANCE_BIN:/usr/bin:/bin" "$RADIANCE_BIN/oconv" blinds.rad) > golden/blinds_scene.oct
