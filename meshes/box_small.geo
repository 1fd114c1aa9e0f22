// box_small.geo -- a small test box, 200 um (x) x 100 um (y) x 50 um (z),
// centred at the origin, coordinates in metres, maximum element size 40 um.
SetFactory("OpenCASCADE");
Lx = 200e-6; Ly = 100e-6; Lz = 50e-6; lc = 40e-6;
Box(1) = {-Lx/2, -Ly/2, -Lz/2, Lx, Ly, Lz};
eps = Lz/10;  // OCC pads bounding boxes; any margin below Lz works
left() = Surface In BoundingBox{-Lx/2-eps, -Ly/2-eps, -Lz/2-eps, -Lx/2+eps, Ly/2+eps, Lz/2+eps};
right() = Surface In BoundingBox{Lx/2-eps, -Ly/2-eps, -Lz/2-eps, Lx/2+eps, Ly/2+eps, Lz/2+eps};
Physical Surface("clamp_left") = {left()};
Physical Surface("clamp_right") = {right()};
Physical Volume("box") = {1};
Mesh.CharacteristicLengthMax = lc;
Mesh.CharacteristicLengthMin = 0;
