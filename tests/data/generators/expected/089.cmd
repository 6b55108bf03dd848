xform -s 2 -rz 90 -t 1 2 3 all_types.rad
