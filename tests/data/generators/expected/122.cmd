xform -n z -s 2 < mist.rad
