xform -s 2 nosuch.rad
