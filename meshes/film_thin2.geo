// film_thin2.geo -- the film of film_base.geo (1.5 mm x 0.5 mm x 50 um,
// centred at the origin, metres) at the paper mesh's in-plane size
// (13.5 um) but with only 2 element layers through the thickness: the
// in-plane triangles are extruded in 2 structured layers and each prism is
// split into 3 tets.  An accelerator of the speed-against-error study
// (tools/BENCH.md): about half the tets of film_paper, the same time step.
Lx = 1.5e-3; Ly = 0.5e-3; Lz = 50e-6; lc = 13.5e-6;
Point(1) = {-Lx/2, -Ly/2, -Lz/2, lc};
Point(2) = { Lx/2, -Ly/2, -Lz/2, lc};
Point(3) = { Lx/2,  Ly/2, -Lz/2, lc};
Point(4) = {-Lx/2,  Ly/2, -Lz/2, lc};
Line(1) = {1, 2};   // y = -Ly/2
Line(2) = {2, 3};   // x = +Lx/2
Line(3) = {3, 4};   // y = +Ly/2
Line(4) = {4, 1};   // x = -Lx/2
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
// out[0]: top, out[1]: the volume, out[2..5]: the sides from lines 1..4
out[] = Extrude {0, 0, Lz} { Surface{1}; Layers{2}; };
Physical Surface("clamp_left") = {out[5]};
Physical Surface("clamp_right") = {out[3]};
Physical Volume("film") = {out[1]};
