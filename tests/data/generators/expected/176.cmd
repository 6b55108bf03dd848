xform -i 3 -t 1 0 0 volumes.rad
