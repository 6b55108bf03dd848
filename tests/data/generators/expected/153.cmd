genprism m p prism_1024.txt
