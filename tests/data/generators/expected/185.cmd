xform -c -rz 45 volumes.rad
