genprism m p 4 0 0 0 2 2 2 2 0 0 0 -c -e
