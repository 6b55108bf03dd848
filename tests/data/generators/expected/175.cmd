xform -t 1 0 0 volumes.rad
