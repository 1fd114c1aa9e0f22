// film_thin2f.geo -- film_thin2 at half its in-plane size: 6.75 um
// triangles, 2 extruded layers (film_x2.geo); the finest of the extruded
// family's stripe-width sequence (tools/BENCH.md "Converged widths").
lc = 6.75e-6;
Include "film_x2.geo";
