genprism m p no_such_file -q
