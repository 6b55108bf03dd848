xform -f nosuch.rad
