genprism m p prism_two.txt
