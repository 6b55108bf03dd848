genprism m p 3 .5 -0 1e-300 1e300 0x1p3 +2.5e1
