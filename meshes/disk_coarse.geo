// disk_coarse.geo -- disk at maximum element size 250 um.
lc = 250e-6;
Include "disk_base.geo";
