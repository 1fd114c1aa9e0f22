// disk_fine.geo -- disk at maximum element size 100 um.
lc = 100e-6;
Include "disk_base.geo";
