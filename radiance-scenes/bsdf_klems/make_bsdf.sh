#!/bin/sh
# The window's BSDF (window_q.xml) made by real Radiance's bsdf2klems from a
# function: a light-diffusing, slightly redirecting glazing, quarter Klems
# basis, front data only. Needs $RADIANCE_BIN and $RADIANCE_LIB.
set -e
cd "$(dirname "$0")"
PATH=$RADIANCE_BIN:$PATH RAYPATH=.:$RADIANCE_LIB
export PATH RAYPATH
bsdf2klems -q -p0 -n 64 \
	-e 'lobe(ix,iy,iz,ox,oy,oz,s)=exp(-((ix+ox)^2+(iy+oy-0.2)^2)/s)/(PI*s)' \
	-e 'f(ix,iy,iz,ox,oy,oz)=if(iz*oz, 0.07/PI+0.1*lobe(ix,-iy,iz,ox,-oy,oz,0.02), 0.12/PI+0.45*lobe(ix,iy,iz,ox,oy,oz,0.02))' \
	f > window_q.xml 2>/dev/null
