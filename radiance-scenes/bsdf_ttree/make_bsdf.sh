#!/bin/sh
# The window's BSDF (window_t3.xml) made by real Radiance's bsdf2ttree from a
# function: the glazing of ../bsdf_klems as an isotropic tensor tree (-t3)
# at low resolution (-g 4), front data only. Needs $RADIANCE_BIN and
# $RADIANCE_LIB.
set -e
cd "$(dirname "$0")"
PATH=$RADIANCE_BIN:$PATH RAYPATH=.:$RADIANCE_LIB
export PATH RAYPATH
bsdf2ttree -t3 -g 4 -p0 -n 16 \
	-e 'lobe(ix,iy,iz,ox,oy,oz,s)=exp(-((ix+ox)^2+(iy+oy)^2)/s)/(PI*s)' \
	-e 'f(ix,iy,iz,ox,oy,oz)=if(iz*oz, 0.07/PI+0.1*lobe(ix,iy,iz,ox,oy,oz,0.02), 0.12/PI+0.45*lobe(ix,iy,iz,ox,oy,oz,0.02))' \
	f > window_t3.xml 2>/dev/null
