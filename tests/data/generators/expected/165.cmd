genprism m p 2000000000
