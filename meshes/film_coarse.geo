// film_coarse.geo -- film at maximum element size 40 um (a few thousand tets).
lc = 40e-6;
Include "film_base.geo";
