xform -a 0 nosuch.rad
