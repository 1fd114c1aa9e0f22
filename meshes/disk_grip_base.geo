// disk_grip_base.geo -- the disk of disk_base.geo (1 cm across, 100 um
// thick, centred at the origin, axis z, metres) with the rim cut into
// ngrip discrete grips: grip k is the arc of angular width 2 pi/(3 ngrip)
// centred at angle 2 pi k/ngrip (one third of the rim gripped, grip 0 on
// the +x axis); only the grips' side surfaces form the group `rim`, the
// arcs between them are free.  Included by disk_grip*.geo, which set lc
// (maximum element size, m) and ngrip first.  Built-in kernel: the disk's
// outline (2 ngrip arcs) is meshed in the plane and extruded through the
// thickness as one layer of prisms (each split into 3 tets), so every arc
// gets its own side surface; an unstructured 3-D mesh of the 100 um slab at
// this lc had slivers (radius ratio 0.0000), the layer none (min 0.45).
R = 5e-3; H = 100e-6;
w = 2*Pi/(3*ngrip);          // grip width, rad (free arcs 2 w: < pi)
Point(1) = {0, 0, -H/2, lc};
For k In {0:ngrip-1}
  c = 2*Pi*k/ngrip;
  Point(10 + 2*k) = {R*Cos(c - w/2), R*Sin(c - w/2), -H/2, lc};
  Point(11 + 2*k) = {R*Cos(c + w/2), R*Sin(c + w/2), -H/2, lc};
EndFor
For k In {0:ngrip-1}
  kn = (k + 1 < ngrip) ? k + 1 : 0;
  Circle(10 + 2*k) = {10 + 2*k, 1, 11 + 2*k};    // grip k
  Circle(11 + 2*k) = {11 + 2*k, 1, 10 + 2*kn};   // free arc after it
EndFor
Curve Loop(1) = {10:9 + 2*ngrip};
Plane Surface(1) = {1};
out[] = Extrude {0, 0, H} { Surface{1}; Layers{1}; };
// out[0] the top, out[1] the volume, out[2 + i] the side of curve 10 + i
grips[] = {};
For k In {0:ngrip-1}
  grips[] += {out[2 + 2*k]};
EndFor
Physical Surface("rim") = {grips[]};
Physical Volume("disk") = {out[1]};
Mesh.CharacteristicLengthMax = lc;
Mesh.CharacteristicLengthMin = 0;
