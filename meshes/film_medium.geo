// film_medium.geo -- film at maximum element size 22 um.
lc = 22e-6;
Include "film_base.geo";
