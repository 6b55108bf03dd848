genprism m p 3x 0 0 1 0 0 1 -lq 0 0 2 -rr .5 -ee -cc
