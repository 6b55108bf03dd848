# Irradiance points of daylight.rad for `rtrace -I`: "x y z nx ny nz", each
# lifted 0.002 along its normal. The sun comes from the south (gensky's
# direction 0.067 -0.617 0.784), so most points are where the sky and the
# sunlit ground light them: north and east faces, the buildings' shadows.
function p(x, y, z, nx, ny, nz) {
  printf "%.6g %.6g %.6g %.6g %.6g %.6g\n", x + .002*nx, y + .002*ny, z + .002*nz, nx, ny, nz
}
BEGIN {
  c = cos(15 * 3.14159265358979 / 180); s = sin(15 * 3.14159265358979 / 180)
  # Sunlit ground, clear of both buildings and the pool.
  split("-22 -14 14 22", gx, " "); split("-20 -12 -6 14", gy, " ")
  for (i = 1; i <= 4; i++) for (j = 1; j <= 4; j++) p(gx[i], gy[j], 0, 0, 0, 1)
  # Ground in the east building's shadow (it reaches 7 m north of y = 2).
  for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) p(5 + 2*i, 3 + 2*j, 0, 0, 0, 1)
  # Ground north of the west building's north face (-11.07,4.74)-(-6.24,6.02).
  for (j = 0; j < 2; j++) for (k = 0; k < 2; k++) {
    t = .3 + .4*j; d = 1.5 + 2*k
    p(-11.07055 + 4.82962*t - s*d, 4.73742 + 1.2941*t + c*d, 0, 0, 0, 1)
  }
  p(-2, 6, .01, 0, 0, 1); p(1, 8, .01, 0, 0, 1)      # the pool
  # East building (x 4..10, y -2..2, z 0..9): north, west, south, east faces, roof.
  for (i = 0; i < 3; i++) for (k = 0; k < 2; k++) p(5 + 2*i, 2, 1 + 4*k, 0, 1, 0)
  for (j = 0; j < 2; j++) for (k = 0; k < 2; k++) p(4, -1 + 2*j, 1 + 5*k, -1, 0, 0)
  p(7, -2, 1, 0, -1, 0); p(7, -2, 6, 0, -1, 0)
  p(10, 0, 1, 1, 0, 0); p(10, 0, 6, 1, 0, 0)
  p(7, 0, 9, 0, 0, 1)
  # West building (5 x 8 x 6, turned 15 degrees, corner at (-9,-3)): its
  # east face (normal (c, s)), north face (normal (-s, c)) and sunlit
  # south-east face (normal (s, -c)).
  for (j = 0; j < 2; j++) for (k = 0; k < 2; k++) {
    t = .25 + .5*j; z = 1 + 3*k
    p(-4.17037 - 8*s*t, -1.70590 + 8*c*t, z, c, s, 0)
    p(-6.24093 - 5*c*t, 6.02152 - 5*s*t, z, -s, c, 0)
  }
  p(-9 + 2.5*c, -3 + 2.5*s, 1, s, -c, 0); p(-9 + 2.5*c, -3 + 2.5*s, 4, s, -c, 0)
}
