xform -t 1 1 1 sub/part.rad all_types.rad sub/part.rad
