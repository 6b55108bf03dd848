#!/bin/sh
# Make the BSDF files of these tests with real Radiance's own tools
# (bsdf2klems from functions, wrapBSDF around matrices made here): none is
# copied from Radiance's library. Needs $RADIANCE_BIN (see
# ../shared/tools/radiance-oracle --env); bsdf2klems runs wrapBSDF from PATH.
set -e
cd "$(dirname "$0")"
: "${RADIANCE_BIN:?set RADIANCE_BIN (eval \"\$(bash ../../../../shared/tools/radiance-oracle --env)\")}"
PATH=$RADIANCE_BIN:$PATH
RAYPATH=.:${RADIANCE_LIB:?set RADIANCE_LIB too}
export PATH RAYPATH
# Random numbers of bsdf2klems' patch sampling: fixed, for the same files.
B2K="bsdf2klems -p0 -n 64"

# A glazing with a soft specular peak in transmission and reflection over
# a diffuse floor, both sides (quarter Klems basis).
$B2K -q +forward +backward \
	-e 'lobe(ix,iy,iz,ox,oy,oz,s)=exp(-((ix+ox)^2+(iy+oy)^2)/s)/(PI*s)' \
	-e 'f(ix,iy,iz,ox,oy,oz)=if(iz*oz, 0.06/PI+0.25*lobe(ix,iy,iz,ox,oy,oz,0.02), 0.08/PI+0.55*lobe(ix,iy,iz,ox,oy,oz,0.01))' \
	f > glaze_q.xml 2>/dev/null

# A redirecting film: transmission bent upward (toward +y, the up vector),
# so that turning the up vector changes it (half Klems basis, front only).
$B2K -h \
	-e 'lobe(ix,iy,iz,ox,oy,oz,s)=exp(-((ix+ox)^2+(iy+oy-0.35)^2)/s)/(PI*s)' \
	-e 'f(ix,iy,iz,ox,oy,oz)=if(iz*oz, 0.05/PI, 0.05/PI+0.4*lobe(ix,iy,iz,ox,oy,oz,0.03))' \
	f > redirect_h.xml 2>/dev/null

# A diffusing glazing wrapped by wrapBSDF: constant reflection (all of it
# diffuse once Radiance takes out the least value) and a transmission with
# a straight-through diagonal (quarter basis, 41 x 41 matrices).
mtx() {	# value off the diagonal, value added on it
	awk -v a="$1" -v d="$2" 'BEGIN{for(i=0;i<41;i++){s="";for(j=0;j<41;j++)s=s sprintf(" %.6f",a+(i==j?d:0));print s}}'
}
mtx 0.0318 0 > rf.tmp
mtx 0.0239 0 > rb.tmp
mtx 0.0350 2.5 > tf.tmp
mtx 0.0350 2.5 > tb.tmp
wrapBSDF -a kq -f n=diffusing -f m=tests -f t=0.006 -tf tf.tmp -tb tb.tmp -rf rf.tmp -rb rb.tmp > diffusing_q.xml
rm -f rf.tmp rb.tmp tf.tmp tb.tmp

# Tensor trees from the glazing's function (bsdf2ttree): isotropic (-t3,
# both sides) and, from the redirecting film's, anisotropic (-t4, front),
# at low resolution.
bsdf2ttree -t3 -g 4 -p0 -n 16 +forward +backward \
	-e 'lobe(ix,iy,iz,ox,oy,oz,s)=exp(-((ix+ox)^2+(iy+oy)^2)/s)/(PI*s)' \
	-e 'f(ix,iy,iz,ox,oy,oz)=if(iz*oz, 0.06/PI+0.25*lobe(ix,iy,iz,ox,oy,oz,0.02), 0.08/PI+0.55*lobe(ix,iy,iz,ox,oy,oz,0.01))' \
	f > glaze_t3.xml 2>/dev/null
bsdf2ttree -t4 -g 3 -p0 -n 16 \
	-e 'lobe(ix,iy,iz,ox,oy,oz,s)=exp(-((ix+ox)^2+(iy+oy-0.35)^2)/s)/(PI*s)' \
	-e 'f(ix,iy,iz,ox,oy,oz)=if(iz*oz, 0.05/PI, 0.05/PI+0.4*lobe(ix,iy,iz,ox,oy,oz,0.03))' \
	f > redirect_t4.xml 2>/dev/null

# For checkBSDF: an anisotropic tree with data on both sides, so that its
# nested hemisphere sampling runs (tests/data/checkbsdf).
bsdf2ttree -t4 -g 3 -p0 -n 4 +forward +backward \
	-e 'lobe(ix,iy,iz,ox,oy,oz,s)=exp(-((ix+ox)^2+(iy+oy-0.35)^2)/s)/(PI*s)' \
	-e 'f(ix,iy,iz,ox,oy,oz)=if(iz*oz, 0.04/PI+0.2*lobe(ix,iy,iz,ox,oy,oz,0.05), 0.05/PI+0.4*lobe(ix,iy,iz,ox,oy,oz,0.03))' \
	f > aniso_t4.xml 2>/dev/null
