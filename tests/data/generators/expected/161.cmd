genprism m p 3 0 0 1 0 0 1 ""
