xform -i 2 -rx 10 -ry 20 all_types.rad
