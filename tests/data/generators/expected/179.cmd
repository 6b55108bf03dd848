xform -my -mz -t 0 1 0 volumes.rad
