xform all_types.rad
