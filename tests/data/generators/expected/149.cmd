genprism m p - -r .1 < prism_l.txt
