// disk_base.geo -- disk 1 cm across and 100 um thick, centred at the origin,
// axis along z, coordinates in metres.  Included by disk_*.geo, which set lc
// (the maximum element size, m) first.
SetFactory("OpenCASCADE");
R = 5e-3; H = 100e-6;
Cylinder(1) = {0, 0, -H/2, 0, 0, H, R};
eps = H/10;  // OCC pads bounding boxes; any margin below H works
top() = Surface In BoundingBox{-R-eps, -R-eps, H/2-eps, R+eps, R+eps, H/2+eps};
bot() = Surface In BoundingBox{-R-eps, -R-eps, -H/2-eps, R+eps, R+eps, -H/2+eps};
rim() = Abs(Boundary{ Volume{1}; });
rim() -= {top(), bot()};
Physical Surface("rim") = {rim()};
Physical Volume("disk") = {1};
Mesh.CharacteristicLengthMax = lc;
Mesh.CharacteristicLengthMin = 0;
