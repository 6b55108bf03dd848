genprism m p prism_l.txt -r .2 -l 0 0 1.5
