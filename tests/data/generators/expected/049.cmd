genbox m b 10.5 .001 7 -r .0005
