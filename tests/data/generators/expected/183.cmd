xform -n ring -s 1.5 -rx 90 -rz -80 -t 1 0 0 -a 4 -rz 40 -i 1 -t -5 2.5 0 volumes.rad
