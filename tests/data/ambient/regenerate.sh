#!/bin/sh
# Regenerate the ambient-file goldens with real Radiance 6.0a (the oracle).
# Run from anywhere: sh tests/data/ambient/regenerate.sh
# Every file here is made by real oconv/rtrace/lookamb; the tests read them
# offline and compare our reader, writer and lookamb with them.
set -e
O=/root/.cache/radiance-oracle/1.3.1/pyradiance/bin
export RAYPATH=.:/root/.cache/radiance-oracle/1.3.1/pyradiance/lib
cd "$(dirname "$0")"
rm -f tv.amb room.amb room6.amb
# The spec's section 8.1 scene and record (one record, reproducible with -u-).
cat > tvroom.rad <<'RAD'
void plastic grey 0 0 5 .5 .5 .5 0 0
void plastic red 0 0 5 .7 .2 .1 0 0
void light bright 0 0 3 100 100 100
grey polygon floor 0 0 12 0 0 0 4 0 0 4 4 0 0 4 0
grey polygon ceiling 0 0 12 0 0 3 0 4 3 4 4 3 4 0 3
grey polygon wall1 0 0 12 0 0 0 0 0 3 4 0 3 4 0 0
grey polygon wall2 0 0 12 0 4 0 4 4 0 4 4 3 0 4 3
red polygon wall3 0 0 12 0 0 0 0 4 0 0 4 3 0 0 3
grey polygon wall4 0 0 12 4 0 0 4 0 3 4 4 3 4 4 0
bright sphere lamp 0 0 4 2 2 2.5 0.2
RAD
$O/oconv tvroom.rad > tvroom.oct
printf '0.03 0.7 0.001 0 0 1\n' |
  $O/rtrace -u- -h -I -ab 1 -aa 0.2 -ad 128 -as 0 -ar 32 -af tv.amb tvroom.oct > /dev/null
# Many records at two levels: a grid of irradiance queries with -ab 2.
i=0
while [ $i -lt 3 ]; do
  j=0
  while [ $j -lt 3 ]; do
    echo "0.$((i+2))$j 0.$((j+2))$i 0.001 0 0 1"
    echo "3.$((i+2))$j 0.$((j+2))$i 2.999 0 0 -1"
    j=$((j+1))
  done
  i=$((i+1))
done > grid.rays
$O/rtrace -u- -h -I -ab 2 -aa 0.15 -ad 32 -as 8 -ar 16 -af room.amb tvroom.oct < grid.rays > /dev/null
# Six spectral channels (NCOMP=6).
head -4 grid.rays |
  $O/rtrace -u- -h -I -ab 1 -aa 0.2 -ad 64 -as 0 -ar 16 -cs 6 -af room6.amb tvroom.oct > /dev/null
rm -f tvroom.oct
for f in tv room; do
  $O/lookamb $f.amb > $f.look
  $O/lookamb -d $f.amb > $f.look-d
  $O/lookamb -h $f.amb > $f.look-h
  $O/lookamb -h -d $f.amb > $f.look-hd
done
# Inverse conversions: text back to binary, with and without headers.
$O/lookamb -r room.look > room.rev
$O/lookamb -r -d room.look-d > room.rev-d
$O/lookamb -r -h -d room.look-hd > room.rev-hd
printf '1 2 3 0.6 -0.8 0 0.8 0.6 0 2 0.25 0.5 0.75 0.1 0.2 0.3 0.01 -0.02 0.03 -0.04 3221225473\n' > writer.txt
$O/lookamb -r -h -d writer.txt > writer.amb
# Keep the goldens small: the full-header room dumps only differ from the
# -h ones by the header, which tv.look and tv.look-d cover.
rm -f room.look room.look-d room.rev-d
