xform -n "q r" -m "new mod" -t 1 1 1 < quoted.rad
