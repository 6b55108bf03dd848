genprism m p ""
