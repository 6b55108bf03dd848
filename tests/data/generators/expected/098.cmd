xform -c -I -n z commands.rad
