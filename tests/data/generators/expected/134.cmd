genprism m l 6 0 0 0 2 1 2 1 1 2 1 2 0 -r .1
