// film_base.geo -- the paper's film, 1.5 mm (x) x 0.5 mm (y) x 50 um (z),
// centred at the origin, coordinates in metres.  Included by film_*.geo,
// which set lc (the maximum element size, m) first.
SetFactory("OpenCASCADE");
Lx = 1.5e-3; Ly = 0.5e-3; Lz = 50e-6;
Box(1) = {-Lx/2, -Ly/2, -Lz/2, Lx, Ly, Lz};
eps = Lz/10;  // OCC pads bounding boxes; any margin below Lz works
left() = Surface In BoundingBox{-Lx/2-eps, -Ly/2-eps, -Lz/2-eps, -Lx/2+eps, Ly/2+eps, Lz/2+eps};
right() = Surface In BoundingBox{Lx/2-eps, -Ly/2-eps, -Lz/2-eps, Lx/2+eps, Ly/2+eps, Lz/2+eps};
Physical Surface("clamp_left") = {left()};
Physical Surface("clamp_right") = {right()};
Physical Volume("film") = {1};
Mesh.CharacteristicLengthMax = lc;
Mesh.CharacteristicLengthMin = 0;
