genprism "odd mat" "a b" 3 0 0 1 0 0 1
