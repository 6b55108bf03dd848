#!/bin/bash
# Rebuild the picture goldens with real Radiance 6 (the oracle):
#   scene.oct        real oconv -f of scene.rad
#   view_T.hdr       real rpict, one per view type T of views.txt, at
#                    -ab 0 -ps 1 -pj 0 -dj 0 (tests/rpict_golden.rs)
#   adaptive_v.hdr   real rpict at its default -ps 4 -pt .05 with -pj 0
#   *.pvalue         real pvalue -h -H -d -o of the picture beside it
#   flip_*.hdr, rot.hdr, xyz.hdr, flat.hdr: the same picture as real
#                    pflip/protate/ra_xyze write it, for the reader tests
set -e
cd "$(dirname "$0")"
BIN=${RADIANCE_BIN:-/root/.cache/radiance-oracle/1.3.1/pyradiance/bin}
export RAYPATH=.:${RADIANCE_LIB:-/root/.cache/radiance-oracle/1.3.1/pyradiance/lib}
export PATH=$BIN:$PATH
oconv -f scene.rad > scene.oct
OPTS="-x 32 -y 32 -ab 0 -ps 1 -pj 0 -dj 0"
while read -r t view; do
    rpict $view $OPTS scene.oct > view_$t.hdr
    pvalue -h -H -d -o view_$t.hdr > view_$t.pvalue
done < views.txt
v=$(grep '^v ' views.txt | cut -d' ' -f2-)
rpict $v -x 32 -y 32 -pj 0 scene.oct > adaptive_v.hdr
pflip -h view_v.hdr > flip_h.hdr
pflip -v view_v.hdr > flip_v.hdr
protate view_v.hdr > rot.hdr
ra_xyze view_v.hdr > xyz.hdr
for f in flip_h flip_v rot xyz; do pvalue -h -H -o $f.hdr > $f.pvalue; done
# A narrow picture (13 pixels) is written flat.
rpict $v -x 13 -y 8 -ab 0 -ps 1 -pj 0 -dj 0 scene.oct > flat.hdr
pvalue -h -H -d -o flat.hdr > flat.pvalue
# rpict's -defaults table, and real getinfo's answers (tests/getinfo.rs).
rpict -defaults > rpict.defaults
rpict -vth -x 100 -ps 2 -pj 0 -i -w- -defaults > rpict-options.defaults
getinfo view_v.hdr scene.oct ambient.amb missing.hdr > getinfo.out
getinfo -d view_v.hdr rot.hdr flip_h.hdr scene.oct ambient.amb views.txt missing.hdr > getinfo-d.out
getinfo +d view_v.hdr scene.oct > getinfo+d.out
getinfo < view_v.hdr > getinfo-stdin.out
getinfo -d < scene.oct > getinfo-d-stdin.out
getinfo - < view_v.hdr > getinfo-dash.out
getinfo -d - < view_v.hdr > getinfo-d-dash.out
getinfo -a 'EXTRA= line' 'SECOND=2' < view_v.hdr > getinfo-a.out
getinfo -r CAPDATE GMT 'NEW= value' < view_v.hdr > getinfo-r.out
