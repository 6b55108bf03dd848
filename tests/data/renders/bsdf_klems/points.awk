# Irradiance points of radiance-scenes/bsdf_klems for `rtrace -I`: a grid
# over the room at 0.8 m (above the desk top at 0.72), the ceiling and the
# north wall.
BEGIN {
  for (i = 0; i < 12; i++) for (j = 0; j < 10; j++) printf "%g %g 0.8 0 0 1\n", 0.25 + 0.5*i, 0.25 + 0.5*j
  for (i = 0; i < 6; i++) for (j = 0; j < 5; j++) printf "%g %g 2.998 0 0 -1\n", 0.5 + i, 0.5 + j
  for (i = 0; i < 6; i++) for (k = 0; k < 3; k++) printf "%g 4.998 %g 0 -1 0\n", 0.5 + i, 0.5 + k
}
