xform -s 2 -q all_types.rad
