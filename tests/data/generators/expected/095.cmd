xform -t 1 0 0 commands.rad
