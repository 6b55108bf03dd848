xform -mx -s 2 -rz 15 volumes.rad
