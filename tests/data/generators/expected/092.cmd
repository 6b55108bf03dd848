xform -n a -n b -ry 45 -mz all_types.rad
