genprism m p 3 0 0 1 0 2 0 -r .1
