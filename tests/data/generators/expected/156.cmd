genprism m p
