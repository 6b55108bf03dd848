xform -mx -rx 30 all_types.rad
