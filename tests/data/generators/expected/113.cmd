xform -f
