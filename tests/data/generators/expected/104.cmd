xform -f args.txt sub/leaf.rad
