xform -I -n pre -m newmat -s .5 all_types.rad
