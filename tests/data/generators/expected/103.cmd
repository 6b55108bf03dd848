xform -n x -a 2 -rz 45 -i 2 -t 1 0 0 sub/part.rad
