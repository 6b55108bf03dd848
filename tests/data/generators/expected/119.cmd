xform -t 1 0 0 < comment_only.rad
