xform -t 1 0 0 < bad_type.rad
