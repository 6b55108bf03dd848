genprism m p - < prism_words.txt
