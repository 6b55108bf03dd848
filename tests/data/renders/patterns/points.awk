# Irradiance points of patterns.rif for `rtrace -I`: "x y z nx ny nz", each
# lifted 0.002 along its normal. The room is x -8..0, y 0..5, z 0..3; the
# nine saucers (spherical caps of radius 0.9 about (cx, cy, 0.25), rim at
# z 1.03, top at 1.15) stand at cx -5.5 -4 -2.5, cy 1 2.5 4.
function p(x, y, z, nx, ny, nz) {
  printf "%.6g %.6g %.6g %.6g %.6g %.6g\n", x + .002*nx, y + .002*ny, z + .002*nz, nx, ny, nz
}
BEGIN {
  a = 20 * 3.14159265358979 / 180
  for (i = 0; i < 4; i++) for (j = 0; j < 3; j++) p(-7.3 + 2.2*i, .6 + 1.9*j, 0, 0, 0, 1)
  for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) {
    cx = -5.5 + 1.5*i; cy = 1 + 1.5*j; f = (i + j) * 2.1
    p(cx, cy, 0, 0, 0, 1)                      # the floor under the saucer
    p(cx, cy, 1.15, 0, 0, 1)                   # its top
    nx = sin(a)*cos(f); ny = sin(a)*sin(f)     # its cap, 20 degrees off the top
    p(cx + .9*nx, cy + .9*ny, .25 + .9*cos(a), nx, ny, cos(a))
  }
  split("-6.5 -5 -4 -3 -1.5", xs, " ")
  for (i = 1; i <= 5; i++) { p(xs[i], 0, .6 + .6*(i%3), 0, 1, 0); p(xs[i], 5, 1.8 - .6*(i%3), 0, -1, 0) }
  for (j = 0; j < 2; j++) for (k = 0; k < 2; k++) p(-8, 1.5 + 2*j, .8 + 1.2*k, 1, 0, 0)
  p(0, 1.5, 1.5, -1, 0, 0); p(0, 3.5, 1.5, -1, 0, 0)
  p(-6.5, 1, 3, 0, 0, -1); p(-1.5, 4, 3, 0, 0, -1)
}
