xform -f args.txt -rz 10 sub/leaf.rad
