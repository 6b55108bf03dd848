xform -a 3 -t 1 0 0 < stdin_sphere.rad
