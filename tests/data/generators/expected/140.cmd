genprism m p 3 0 0 0 1 1 0 -r 1.1e-6
