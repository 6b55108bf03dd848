genprism m p 3 0 0 1 0 0 1 -l 1 1 0 -q
