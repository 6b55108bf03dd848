genprism m s 4 0 0 2 0 2 2 0 2 -r .5 -l 0 0 -3
