xform -c -mz < stdin_sphere.rad
