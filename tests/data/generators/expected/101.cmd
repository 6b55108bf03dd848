xform -a 3 -t 2 0 0 -a 2 -t 0 2 0 sub/leaf.rad
