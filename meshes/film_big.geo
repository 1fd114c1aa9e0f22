// film_big.geo -- film at maximum element size 7.5 um (~7x the paper).
lc = 7.5e-6;
Include "film_base.geo";
