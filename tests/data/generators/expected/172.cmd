genprism m p 4 0 0 1 0 1 1 0 0 -r .1 -c
