xform -a 3 -rz 120 -i 1 -t 2 0 0 volumes.rad
