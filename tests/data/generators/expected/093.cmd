xform -rz 45 -i 3 -t 1 0 0 -i 2 -s 1.5 all_types.rad
