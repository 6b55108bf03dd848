xform -I -n a -n b volumes.rad
