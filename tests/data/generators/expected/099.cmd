xform -s 2 generated.rad
