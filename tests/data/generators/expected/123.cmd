xform -s 2 < status.rad
