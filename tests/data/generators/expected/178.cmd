xform -s -2 volumes.rad
