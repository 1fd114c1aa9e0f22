// film_paper.geo -- film at maximum element size 13.5 um (the paper's resolution).
lc = 13.5e-6;
Include "film_base.geo";
