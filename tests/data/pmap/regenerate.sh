#!/bin/sh
# Regenerate the photon-map golden data with REAL Radiance 6 (mkpmap,
# rtrace): eval "$(bash /work/shared/tools/radiance-oracle --env)" first.
# The maps are random; the rtrace outputs at -ab -1 are deterministic for a
# given map (tests/pmap.rs compares ours against them).
set -e
cd "$(dirname "$0")"
: "${RADIANCE_BIN:?set RADIANCE_BIN to real Radiance 6's bin directory}"
export RAYPATH=.:$RADIANCE_LIB
rm -f global.pm global2.pm caustic.pm precomp.pm direct.pm contrib.pm
(export PATH="$RADIANCE_BIN:$PATH"; $RADIANCE_BIN/oconv -f room.rad > room.oct)
$RADIANCE_BIN/mkpmap -apg global.pm 2000 -apc caustic.pm 1000 -apr 11 room.oct
$RADIANCE_BIN/mkpmap -app precomp.pm 4000 40 -apP 0.25 -apr 12 room.oct
$RADIANCE_BIN/mkpmap -apg global2.pm 2000 -apr 13 room.oct
$RADIANCE_BIN/mkpmap -apd direct.pm 2000 -apr 14 room.oct
$RADIANCE_BIN/mkpmap -apC contrib.pm 2000 -apr 15 room.oct
touch global.pm caustic.pm precomp.pm global2.pm direct.pm contrib.pm
run() { out=$1; shift; $RADIANCE_BIN/rtrace -h "$@" room.oct < points.txt > "$out"; }
rm -f det_*.txt seq_*.txt noise_*.txt
# Deterministic for a fixed map (-ab -1: the maps' irradiance at the
# primary hits; -lr 6: no Russian roulette in the glass and mirror paths).
while read -r name opts; do
    run "det_$name.txt" $opts
done <<'CASES'
global_bw50 -ab -1 -lr 6 -ap global.pm 50
global_bw50_am -ab -1 -lr 6 -ap global.pm 50 -am 0.2
global2_bw50 -ab -1 -lr 6 -ap global2.pm 50
global_bw40_irr -ab -1 -lr 6 -I -ap global.pm 40
precomp -ab -1 -lr 6 -ap precomp.pm
caustic -ab -1 -lr 6 -ap caustic.pm 20
global_caustic -ab -1 -lr 6 -ap global.pm 40 -ap caustic.pm 20
direct -ab -1 -lr 6 -ap direct.pm 50
contrib -ab -1 -lr 6 -ap contrib.pm 40
contrib_global -ab -1 -lr 6 -ap contrib.pm 40 -ap global.pm 50
CASES
# Deterministic in one process only (bias compensation draws from the
# map's own generator, in lookup order).
while read -r name opts; do
    run "seq_$name.txt" $opts
done <<'CASES'
global_bias_20_80 -ab -1 -lr 6 -ap global.pm 20 80
global_bias_10_200 -ab -1 -lr 6 -ap global.pm 10 200
CASES
# Random (final gathering through the ambient calculation): recorded
# twice, so the tests measure real's own run-to-run noise (real rtrace -u+
# seeds its generator with the time in seconds: hence the sleeps).
while read -r name opts; do
    run "noise_${name}_r1.txt" $opts
    sleep 1.1
    run "noise_${name}_r2.txt" $opts
    sleep 1.1
done <<'CASES'
global_ab1 -ab 1 -aa 0 -ad 256 -lr 6 -ap global.pm 50
caustic_ab1 -ab 1 -aa 0 -ad 256 -lr 6 -ap caustic.pm 20
global_caustic_ab1 -ab 1 -aa 0 -ad 256 -lr 6 -ap global.pm 50 -ap caustic.pm 20
CASES
# Real mkpmap's maps from two seeds, read by real rtrace at the 300 points
# of many_points.txt (-ab -1: global irradiance plus direct): their
# difference is the maps' own noise, which ours must stay within
# (tests/pmap.rs makes our maps with the same command lines).
for seed in 1 2; do
    rm -f mk_g$seed.pm mk_c$seed.pm mk_p$seed.pm
    $RADIANCE_BIN/mkpmap -apg mk_g$seed.pm 20000 -apc mk_c$seed.pm 10000 -apr $seed room.oct
    $RADIANCE_BIN/mkpmap -app mk_p$seed.pm 20000 40 -apr $seed room.oct
    $RADIANCE_BIN/rtrace -h -ab -1 -lr 6 -ap mk_p$seed.pm room.oct < many_points.txt > mk_precomp_seed$seed.txt
    $RADIANCE_BIN/rtrace -h -ab -1 -lr 6 -ap mk_g$seed.pm 50 room.oct < many_points.txt > mk_global_seed$seed.txt
    $RADIANCE_BIN/rtrace -h -ab -1 -lr 6 -ap mk_c$seed.pm 50 room.oct < many_points.txt > mk_caustic_seed$seed.txt
    $RADIANCE_BIN/getinfo mk_g$seed.pm mk_c$seed.pm | grep -a -E 'NumPhotons|AvgFlux' > mk_header_seed$seed.txt
    rm -f mk_g$seed.pm mk_c$seed.pm mk_p$seed.pm
done
# Photon ports: the window room lit through its glass (real mkpmap -apo,
# -ds 0.05 to keep the port's partitions few), two seeds, read by real
# rtrace at window_points.txt.
(export PATH="$RADIANCE_BIN:$PATH"; $RADIANCE_BIN/oconv -f window.rad > window.oct)
for seed in 1 2; do
    rm -f win_g$seed.pm
    $RADIANCE_BIN/mkpmap -ds 0.05 -apg win_g$seed.pm 20000 -apo winglass -apr $seed window.oct
    $RADIANCE_BIN/rtrace -h -ab -1 -lr 6 -ap win_g$seed.pm 50 window.oct < window_points.txt > win_global_seed$seed.txt
    $RADIANCE_BIN/getinfo win_g$seed.pm | grep -a -E 'NumPhotons|AvgFlux' > win_header_seed$seed.txt
    rm -f win_g$seed.pm
done
# Dielectric: the caustic map's stored flux of real mkpmap, two seeds.
$RADIANCE_BIN/oconv -f dielectric.rad > dielectric.oct
for seed in 1 2; do
    rm -f diel_c$seed.pm
    $RADIANCE_BIN/mkpmap -apc diel_c$seed.pm 5000 -apr $seed dielectric.oct
    $RADIANCE_BIN/getinfo diel_c$seed.pm | grep -a -E 'NumPhotons|AvgFlux' > diel_header_seed$seed.txt
    rm -f diel_c$seed.pm
done
# Antimatter: direct and global maps, and a direct map with the antimatter
# as a sensor, stored flux of real mkpmap, two seeds.
$RADIANCE_BIN/oconv -f clip.rad > clip.oct
for seed in 1 2; do
    rm -f clip_d$seed.pm clip_g$seed.pm clip_s$seed.pm
    $RADIANCE_BIN/mkpmap -apd clip_d$seed.pm 5000 -apg clip_g$seed.pm 5000 -apr $seed clip.oct
    $RADIANCE_BIN/mkpmap -apd clip_s$seed.pm 5000 -aps am -apr $seed clip.oct
    $RADIANCE_BIN/getinfo clip_g$seed.pm clip_d$seed.pm clip_s$seed.pm | grep -a -E 'NumPhotons|AvgFlux' > clip_header_seed$seed.txt
    rm -f clip_d$seed.pm clip_g$seed.pm clip_s$seed.pm
done
# A cylinder source: direct and global maps' stored flux, two seeds.
$RADIANCE_BIN/oconv -f tube.rad > tube.oct
for seed in 1 2; do
    rm -f tube_d$seed.pm tube_g$seed.pm
    $RADIANCE_BIN/mkpmap -apd tube_d$seed.pm 5000 -apg tube_g$seed.pm 5000 -apr $seed tube.oct
    $RADIANCE_BIN/getinfo tube_g$seed.pm tube_d$seed.pm | grep -a -E 'NumPhotons|AvgFlux' > tube_header_seed$seed.txt
    rm -f tube_d$seed.pm tube_g$seed.pm
done
# A mixture: the global map's stored flux, two seeds.
$RADIANCE_BIN/oconv -f mixture.rad > mixture.oct
for seed in 1 2; do
    rm -f mix_g$seed.pm
    $RADIANCE_BIN/mkpmap -apg mix_g$seed.pm 5000 -apr $seed mixture.oct
    $RADIANCE_BIN/getinfo mix_g$seed.pm | grep -a -E 'NumPhotons|AvgFlux' > mixture_header_seed$seed.txt
    rm -f mix_g$seed.pm
done
# Anisotropic (metal2) caustics: caustic and global maps' stored flux.
$RADIANCE_BIN/oconv -f aniso.rad > aniso.oct
for seed in 1 2; do
    rm -f an_c$seed.pm an_g$seed.pm
    $RADIANCE_BIN/mkpmap -apc an_c$seed.pm 5000 -apg an_g$seed.pm 5000 -apr $seed aniso.oct
    $RADIANCE_BIN/getinfo an_g$seed.pm an_c$seed.pm | grep -a -E 'NumPhotons|AvgFlux' > aniso_header_seed$seed.txt
    rm -f an_c$seed.pm an_g$seed.pm
done
