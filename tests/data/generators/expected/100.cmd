xform -c -s 2 -mx generated.rad
