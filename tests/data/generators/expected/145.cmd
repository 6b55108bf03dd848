genprism m p 3 inf 0 1 nan 0 1
