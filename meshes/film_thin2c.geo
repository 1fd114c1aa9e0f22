// film_thin2c.geo -- film_thin2 at twice its in-plane size: 27 um
// triangles, 2 extruded layers (film_x2.geo); the coarsest of the
// extruded family's stripe-width sequence (tools/BENCH.md "Converged widths").
lc = 27e-6;
Include "film_x2.geo";
