// film_s.geo -- the film of film_base.geo (1.5 mm x 0.5 mm x 50 um, centred
// at the origin, metres) as a fully structured, uniformly refinable mesh:
// a transfinite in-plane grid of (30 r) x (10 r) squares of 50/r um
// ("Alternate" diagonals), extruded in r layers, each prism split into 3
// tets (6 tets per cube; the same shapes at every r).  The continuum value
// of the locking study (tools/BENCH.md "Locking": r = 1..8, 1,800 to
// 921,600 tets).  Not in `make meshes` (no committed .lcem):
//     gmsh -3 -setnumber r R -format msh41 -o s.msh meshes/film_s.geo
//     build/msh2lce s.msh s.lcem
If (!Exists(r))
  r = 1;
EndIf
// Lx (between the clamps) and Ly (the width) may be set too (default the
// paper's 1.5 mm x 0.5 mm; squares of 50/r um as long as both are
// multiples of 50 um): the width-against-film-size check of tools/BENCH.md
// "Converged widths", e.g. -setnumber r 2 -setnumber Lx 3e-3
If (!Exists(Lx))
  Lx = 1.5e-3;
EndIf
If (!Exists(Ly))
  Ly = 0.5e-3;
EndIf
// nz, the number of layers through the thickness (default r), may be set
// apart from r for the through-thickness check of tools/BENCH.md "Why the
// families differ", e.g. -setnumber r 4 -setnumber nz 2
If (!Exists(nz))
  nz = r;
EndIf
Lz = 50e-6;
nx = Round(Lx / 50e-6) * r; ny = Round(Ly / 50e-6) * r;
Point(1) = {-Lx/2, -Ly/2, -Lz/2};
Point(2) = { Lx/2, -Ly/2, -Lz/2};
Point(3) = { Lx/2,  Ly/2, -Lz/2};
Point(4) = {-Lx/2,  Ly/2, -Lz/2};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Transfinite Line{1, 3} = nx + 1;
Transfinite Line{2, 4} = ny + 1;
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Surface{1} Alternate;
// out[0]: top, out[1]: the volume, out[2..5]: the sides from lines 1..4
out[] = Extrude {0, 0, Lz} { Surface{1}; Layers{nz}; };
Physical Surface("clamp_left") = {out[5]};
Physical Surface("clamp_right") = {out[3]};
Physical Volume("film") = {out[1]};
