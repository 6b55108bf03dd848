genprism wall_mat end_wall 10  -.1 -.1  -.1 5.1  3.1 5.1  3.1 -.1  -.1 -.1 1 1  2 1  2 4  1 4  1 1  -l 0 0 .2 -c
