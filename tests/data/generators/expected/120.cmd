xform -t 1 0 0 < empty.rad
