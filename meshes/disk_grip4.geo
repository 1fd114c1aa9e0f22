// disk_grip4.geo -- the disk with 4 discrete grips (disk_grip_base.geo),
// maximum element size 350 um.
lc = 350e-6;
ngrip = 4;
Include "disk_grip_base.geo";
