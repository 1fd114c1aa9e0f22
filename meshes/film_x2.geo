// film_x2.geo -- the extruded 2-layer film of film_thin2.geo (1.5 mm x
// 0.5 mm x 50 um, centred at the origin, metres) with the in-plane size
// lc (m) a parameter: unstructured in-plane triangles of size lc, extruded
// in 2 structured layers through the thickness, each prism split into 3
// tets.  The mesh sequence of the extruded family in the stripe-width
// convergence study (tools/BENCH.md "Converged widths"): film_thin2c.geo
// (lc 27 um), film_thin2.geo (13.5 um, its own copy of these lines) and
// film_thin2f.geo (6.75 um) set lc and include this file; another size:
//     gmsh -3 -setnumber lc 10e-6 -format msh41 -o x.msh meshes/film_x2.geo
If (!Exists(lc))
  lc = 13.5e-6;
EndIf
// Lx (between the clamps) and Ly (the width) are parameters too, for the
// width-against-film-size check (default the paper's 1.5 mm x 0.5 mm):
//     gmsh -3 -setnumber lc 27e-6 -setnumber Lx 3e-3 ... meshes/film_x2.geo
If (!Exists(Lx))
  Lx = 1.5e-3;
EndIf
If (!Exists(Ly))
  Ly = 0.5e-3;
EndIf
// nz, the number of layers through the thickness (default 2), is a
// parameter for the through-thickness check of tools/BENCH.md "Why the
// families differ": -setnumber nz 4 ... meshes/film_x2.geo
If (!Exists(nz))
  nz = 2;
EndIf
Lz = 50e-6;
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
out[] = Extrude {0, 0, Lz} { Surface{1}; Layers{nz}; };
Physical Surface("clamp_left") = {out[5]};
Physical Surface("clamp_right") = {out[3]};
Physical Volume("film") = {out[1]};
