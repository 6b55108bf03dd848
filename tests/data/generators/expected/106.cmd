xform -n top -f args.txt sub/leaf.rad
