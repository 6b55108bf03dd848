genprism m p sub
