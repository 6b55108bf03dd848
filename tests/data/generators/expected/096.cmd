xform -e -s 3 commands.rad
