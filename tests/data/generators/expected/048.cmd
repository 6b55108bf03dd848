genbox "odd mat" "my box" .5 .25 1e3
