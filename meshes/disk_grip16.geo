// disk_grip16.geo -- the disk with 16 discrete grips (disk_grip_base.geo),
// maximum element size 350 um.
lc = 350e-6;
ngrip = 16;
Include "disk_grip_base.geo";
