xform -t 1 0 0 -s 0 all_types.rad
