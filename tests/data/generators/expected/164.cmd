genprism m p 0
