xform volumes.rad
