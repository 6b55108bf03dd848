genprism m p 3000000000
