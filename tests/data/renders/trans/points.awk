# Irradiance points of trans.rif for `rtrace -I`: "x y z nx ny nz", each
# lifted 0.002 along its normal. The room is x -8..0, y 0..5, z 0..3, with
# its window (the trans pane at x = -8.1, seen through the opening y 1..4,
# z 1..2) at the far end; ballcompare.rad's four balls (radius 0.4) are at
# x -4, y 2 3, z 1 2, their labels in the plane x = -4 below them.
function p(x, y, z, nx, ny, nz) {
  printf "%.6g %.6g %.6g %.6g %.6g %.6g\n", x + .002*nx, y + .002*ny, z + .002*nz, nx, ny, nz
}
BEGIN {
  for (i = 0; i < 4; i++) for (j = 0; j < 3; j++) p(-7.3 + 2.2*i, .6 + 1.9*j, 0, 0, 0, 1)
  split("-6.5 -5 -4 -3 -1.5", xs, " ")
  for (i = 1; i <= 5; i++) { p(xs[i], 0, .6 + .6*(i%3), 0, 1, 0); p(xs[i], 5, 1.8 - .6*(i%3), 0, -1, 0) }
  for (b = 0; b < 4; b++) {
    cy = 2 + (b % 2); cz = 2 - int(b / 2)
    p(-4, cy, cz + .4, 0, 0, 1); p(-3.6, cy, cz, 1, 0, 0); p(-4.4, cy, cz, -1, 0, 0)
  }
  p(-3.9, 1.25, 1.95, 1, 0, 0); p(-3.9, 3.75, 1.95, 1, 0, 0)   # before two labels
  p(0, 1.5, 1.5, -1, 0, 0); p(0, 3.5, 1.5, -1, 0, 0)
  p(-6.5, 1, 3, 0, 0, -1); p(-1.5, 4, 3, 0, 0, -1)
  p(-7.7, .5, 1.5, 1, 0, 0); p(-7.7, 4.5, 1.5, 1, 0, 0); p(-7.7, 2.5, .5, 1, 0, 0); p(-7.7, 2.5, 2.5, 1, 0, 0)
}
