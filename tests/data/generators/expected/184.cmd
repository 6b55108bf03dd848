xform -a 2 -t 0 0 1 -a 2 -mx -i 2 -s 3 volumes.rad
