xform -n grp -m newmat -rx 90 volumes.rad
