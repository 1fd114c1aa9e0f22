// disk_grip8.geo -- the disk with 8 discrete grips (disk_grip_base.geo),
// maximum element size 350 um.
lc = 350e-6;
ngrip = 8;
Include "disk_grip_base.geo";
