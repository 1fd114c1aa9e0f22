// film_big.geo -- film at maximum element size 7 um (~6.5x the paper).
lc = 7e-6;
Include "film_base.geo";
