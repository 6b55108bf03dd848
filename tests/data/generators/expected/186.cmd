xform -s 2 bad_volume.rad
