xform -a 2 -rz 90 -a 2 -t 0 0 1 -a 2 -s 2 sub/leaf.rad
