genprism m p prism_words.txt -l 0 0 2
