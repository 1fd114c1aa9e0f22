/*
 * test_stripes.c -- issue 20's tooling: the seeded mesh jitter
 * (src/perturb.c), the wall-resolution check, the stripe measure across
 * several lines (src/analysis.c) and the stripe-count ladder (`lce
 * stripes`).
 */
#include "test.h"
#include "test_util.h"

#include "lce/perturb.h"
#include "lce/analysis.h"
#include "lce/frank.h"
#include "lce/scene.h"
#include "lce/stripes.h"
#include "lce/mode.h"
#include "lce/branch.h"
#include "lce/checkpoint.h"
#include "lce/sim.h"

#include <stdlib.h>
#include <string.h>

static lce_mesh st_mesh, st_mesh2;

/* --- the generator --- */

/* The stream is uniform on [-1, 1) (mean 0, variance 1/3), its successive
 * numbers uncorrelated, and the streams of two seeds independent; seed s
 * and s + golden (splitmix64's increment) are not shifted copies. */
static void prng_uniform(void)
{
    const int n = 200000;
    double s1 = 0, s2 = 0, lag = 0, cross = 0, lo = 1, hi = -1, prev = 0;
    int k;
    for (k = 0; k < n; k++) {
        double u = lce_perturb_uniform(7, (uint64_t)k);
        double v = lce_perturb_uniform(8, (uint64_t)k);
        s1 += u;
        s2 += u * u;
        lag += u * prev;
        cross += u * v;
        prev = u;
        if (u < lo) lo = u;
        if (u > hi) hi = u;
    }
    ENSURE(lo >= -1.0 && hi < 1.0);
    ENSURE(lo < -0.9999 && hi > 0.9999);
    /* 5 standard errors: sqrt(1/3 / n) = 1.3e-3 for the mean; the
     * variance of u^2 is 4/45, of u v and u prev 1/9 */
    ENSURE_NEAR(s1 / n, 0.0, 5 * sqrt(1.0 / 3 / n));
    ENSURE_NEAR(s2 / n, 1.0 / 3, 5 * sqrt(4.0 / 45 / n));
    ENSURE_NEAR(lag / n, 0.0, 5 * sqrt(1.0 / 9 / n));
    ENSURE_NEAR(cross / n, 0.0, 5 * sqrt(1.0 / 9 / n));
    for (k = 0; k < 100; k++)
        ENSURE(lce_perturb_bits(5, (uint64_t)k + 1) !=
               lce_perturb_bits(5 + UINT64_C(0x9E3779B97F4A7C15),
                                (uint64_t)k));
    /* a pure function of (seed, k) */
    ENSURE(lce_perturb_bits(3, 12345) == lce_perturb_bits(3, 12345));
    ENSURE(lce_perturb_bits(3, 12345) != lce_perturb_bits(4, 12345));
}

/* --- the jitter --- */

/* A 4 x 3 x 1 box of 100 x 75 x 50 um cells (40 nodes, 72 tets: fits the
 * tiny build), unjittered, so that its faces are exactly plane. */
#define BOX_NX 4
#define BOX_NY 3
#define BOX_L 400e-6
#define BOX_W 225e-6
static int st_box(lce_mesh *m)
{
    memset(m, 0, sizeof *m);   /* what lies beyond the counts, too */
    return lce_test_box(m, BOX_NX, BOX_NY, 1, BOX_L, BOX_W, 50e-6, 0.0);
}

/* perturb_amp = 0 leaves the mesh untouched to the bit; a seed gives the
 * same mesh twice and another seed another one; every move is in the
 * plane, within the amplitude, and only the nodes off the lateral faces
 * (0 < X < L, 0 < Y < W, top and bottom alike) move. */
static void perturb_mesh_tiny(void)
{
    const double amp = 10e-6;   /* a tenth of a cell */
    lce_diag d;
    int32_t i;
    int moved = 0, differ = 0;
    double mx = 0, my = 0, s2 = 0;
    ENSURE(st_box(&st_mesh) == 0);
    ENSURE(st_box(&st_mesh2) == 0);
    ENSURE(lce_perturb_mesh(&st_mesh, 0.0, 99, &d) == LCE_OK);
    ENSURE(memcmp(&st_mesh, &st_mesh2, sizeof st_mesh) == 0);
    ENSURE(lce_perturb_mesh(&st_mesh, amp, 1, &d) == LCE_OK);
    for (i = 0; i < st_mesh.n_nodes; i++) {
        const double X = st_mesh2.x[i], Y = st_mesh2.y[i];
        const double dx = st_mesh.x[i] - X, dy = st_mesh.y[i] - Y;
        const int inner = X > 1e-9 && X < BOX_L - 1e-9 && Y > 1e-9 &&
                          Y < BOX_W - 1e-9;
        ENSURE(st_mesh.z[i] == st_mesh2.z[i]);
        ENSURE(lce_perturb_pinned(i) == !inner);
        if (!inner) {
            ENSURE(dx == 0.0 && dy == 0.0);
            continue;
        }
        ENSURE(fabs(dx) <= amp && fabs(dy) <= amp);
        ENSURE(dx != 0.0 && dy != 0.0);
        /* exactly amp times the documented number */
        ENSURE_NEAR(dx, amp * lce_perturb_uniform(1, 2 * (uint64_t)i),
                    1e-12 * amp);
        ENSURE_NEAR(dy, amp * lce_perturb_uniform(1, 2 * (uint64_t)i + 1),
                    1e-12 * amp);
        if (fabs(dx) > mx) mx = fabs(dx);
        if (fabs(dy) > my) my = fabs(dy);
        s2 += dx * dx + dy * dy;
        moved++;
    }
    /* (BOX_NX - 1)(BOX_NY - 1) columns of 2 nodes */
    ENSURE(moved == (BOX_NX - 1) * (BOX_NY - 1) * 2);
    /* the largest of 12 uniform moves on each axis is near amp (measured
     * 0.90 and 0.97 amp), their RMS near amp / sqrt 3 (0.577 amp; 0.60
     * measured) */
    ENSURE(mx > 0.7 * amp && my > 0.7 * amp);
    ENSURE_REL(sqrt(s2 / (2 * moved)), amp / sqrt(3.0), 0.35);
    /* the same seed again: the same mesh to the bit; another: another */
    ENSURE(st_box(&st_mesh2) == 0);
    ENSURE(lce_perturb_mesh(&st_mesh2, amp, 1, &d) == LCE_OK);
    ENSURE(memcmp(&st_mesh, &st_mesh2, sizeof st_mesh) == 0);
    ENSURE(st_box(&st_mesh2) == 0);
    ENSURE(lce_perturb_mesh(&st_mesh2, amp, 2, &d) == LCE_OK);
    for (i = 0; i < st_mesh.n_nodes; i++)
        differ += st_mesh.x[i] != st_mesh2.x[i];
    ENSURE(differ == moved);
    ENSURE(lce_mesh_validate(&st_mesh2, "jittered", &d) == LCE_OK);
    /* refusals: a move of 60% of a cell flattens a tet; a negative or
     * non-finite amplitude */
    ENSURE(st_box(&st_mesh2) == 0);
    ENSURE(lce_perturb_mesh(&st_mesh2, 60e-6, 1, &d) == LCE_ERR_GEOMETRY);
    ENSURE(strncmp(d.msg, "perturb_amp 6e-05 m takes tet ", 30) == 0);
    ENSURE(strstr(d.msg, "(to half or less): use a smaller amplitude") !=
           NULL);
    ENSURE(lce_perturb_mesh(&st_mesh2, -1e-6, 1, &d) == LCE_ERR_RANGE);
    ENSURE(strcmp(d.msg, "perturb_amp -1e-06 m must be a finite length "
                  ">= 0") == 0);
    ENSURE(lce_perturb_mesh(&st_mesh2, HUGE_VAL, 1, &d) == LCE_ERR_RANGE);
}

/* Writes st_mesh as TAG.lcem with a scene TAG.scene pulling it
 * quasi-statically to 3% (a few increments); returns the scene path. */
static const char *st_scene(const char *tag, const char *extra)
{
    char keys[1024];
    snprintf(keys, sizeof keys, "load = film\n"
             "solver = fire\nvol_mode = j\nstrain_end = 0.03\n"
             "sample_every = 0.01\nqs_strain_step = 0.01\n"
             "images_at = none\nvtk_at = none\n%s", extra);
    return lce_test_mesh_scene(&st_mesh, tag, keys);
}

/* Runs scene into lce_test_tmp/DIR with extra keys and reads its
 * series.csv and analysis.csv into b (one after the other). */
static int st_run(const char *scene, const char *dir, const char *extra,
                  char *b, size_t cap)
{
    char args[1600], path[800];
    long n;
    int rc;
    snprintf(args, sizeof args, "run %s --quiet --force --out %s/%s %s",
             scene, lce_test_tmp, dir, extra);
    rc = lce_test_cli(args, "st");
    if (rc != 0) {
        fprintf(stderr, "  exit %d: %s", rc, lce_test_err);
        return -1;
    }
    snprintf(path, sizeof path, "%s/%s/series.csv", lce_test_tmp, dir);
    n = lce_test_read(path, b, cap / 2);
    snprintf(path, sizeof path, "%s/%s/analysis.csv", lce_test_tmp, dir);
    return n < 0 || lce_test_read(path, b + n, cap - (size_t)n) < 0 ? -1 : 0;
}

/* Through lce run: perturb_amp = 0 (with any seed) writes byte for byte
 * the files of a run without the keys; a seed gives the same files twice,
 * another seed others; a refused amplitude is one line, exit 2, naming
 * the mesh. */
static void perturb_run_tiny(void)
{
    static char a[2][16384], b[16384];
    const char *scn;
    ENSURE(st_box(&st_mesh) == 0);
    scn = st_scene("pert", "");
    ENSURE(scn != NULL);
    ENSURE(st_run(scn, "pert0", "", a[0], sizeof a[0]) == 0);
    ENSURE(st_run(scn, "pert0b", "perturb_amp=0 perturb_seed=12", b,
                  sizeof b) == 0);
    ENSURE(strcmp(a[0], b) == 0);
    ENSURE(st_run(scn, "pert1", "perturb_amp=5e-6 perturb_seed=1", a[1],
                  sizeof a[1]) == 0);
    ENSURE(strcmp(a[0], a[1]) != 0);
    ENSURE(st_run(scn, "pert1b", "perturb_amp=5e-6 perturb_seed=1", b,
                  sizeof b) == 0);
    ENSURE(strcmp(a[1], b) == 0);
    ENSURE(st_run(scn, "pert2", "perturb_amp=5e-6 perturb_seed=2", b,
                  sizeof b) == 0);
    ENSURE(strcmp(a[1], b) != 0);
    {
        char args[1024];
        snprintf(args, sizeof args, "run %s --quiet --force --out "
                 "%s/pert3 perturb_amp=1e-4", scn, lce_test_tmp);
        ENSURE(lce_test_cli(args, "st") == 2);
        ENSURE(strstr(lce_test_err, "pert.lcem: perturb_amp 0.0001 m "
                      "takes tet ") != NULL);
        ENSURE(strchr(lce_test_err, '\n') ==
               lce_test_err + strlen(lce_test_err) - 1);
        snprintf(args, sizeof args, "run %s --quiet --force --out "
                 "%s/pert3 perturb_amp=-1", scn, lce_test_tmp);
        ENSURE(lce_test_cli(args, "st") == 2);
        ENSURE(strstr(lce_test_err, "perturb_amp") != NULL);
        snprintf(args, sizeof args, "run %s --quiet --force --out "
                 "%s/pert3 perturb_seed=1.5", scn, lce_test_tmp);
        ENSURE(lce_test_cli(args, "st") == 2);
        ENSURE(strstr(lce_test_err, "perturb_seed") != NULL);
        /* refused before the output directory is made */
        ENSURE(!lce_test_exists(lce_test_tmp, "pert3"));
        /* lce bench writes no run: the keys would be ignored there */
        snprintf(args, sizeof args, "bench %s/pert.lcem perturb_amp=1e-6",
                 lce_test_tmp);
        ENSURE(lce_test_cli(args, "st") == 2);
        ENSURE(strstr(lce_test_err, "key not used by lce bench") != NULL);
    }
}

/* --- the wall-resolution check --- */

/* The in-plane size of Kuhn-split boxes, against a count by hand: each of
 * a cell's 6 tets is a path 0 -> a -> b -> 7 through the cube adding one
 * axis at a time, so its edges are the three axis steps, two two-axis
 * diagonals (the first two steps, the last two) and the body diagonal.
 * Cubic cells of side c: the flat edges (within 30 degrees of xy) are the
 * x and y steps (12 per cell, length c) and the x+y diagonals (4: the two
 * paths with z first, the two with z last; projected c sqrt 2), so h =
 * c (12 + 4 sqrt 2) / 16.  Cells c x c x c/2: every edge but the z step
 * is flat, the x+z, y+z diagonals (8) projecting to c, the x+y (4) and
 * the body diagonals (6) to c sqrt 2: h = c (20 + 10 sqrt 2) / 30. */
static void walls_inplane_size_tiny(void)
{
    const double c = 50e-6, r2 = sqrt(2.0);
    lce_params p;
    lce_walls wl;
    ENSURE(lce_test_box(&st_mesh, 3, 3, 2, 3 * c, 3 * c, 2 * c, 0.0) == 0);
    ENSURE_REL(lce_analysis_inplane_h(&st_mesh), c * (12 + 4 * r2) / 16,
               1e-12);
    ENSURE(lce_test_box(&st_mesh, 3, 3, 2, 3 * c, 3 * c, c, 0.0) == 0);
    ENSURE_REL(lce_analysis_inplane_h(&st_mesh), c * (20 + 10 * r2) / 30,
               1e-12);
    /* xi = sqrt(K / mu): K = 2.85e-4 N, mu = 5.7e5 Pa give 22.36 um;
     * h = 56.9 um: h/xi = 2.55, unresolved */
    lce_params_default(&p);
    p.frank_K = 2.85e-4;
    lce_analysis_walls(&st_mesh, &p, &wl);
    ENSURE(wl.applies);
    ENSURE_REL(wl.xi, sqrt(5e-10), 1e-12);
    ENSURE_REL(wl.h, c * (20 + 10 * r2) / 30, 1e-12);
    ENSURE_REL(wl.ratio, wl.h / wl.xi, 1e-12);
    ENSURE(!wl.resolved);
    /* K = mu (h / 1.5)^2 puts it just on the threshold */
    p.frank_K = p.mu * (wl.h / 1.5) * (wl.h / 1.5) * (1 + 1e-9);
    lce_analysis_walls(&st_mesh, &p, &wl);
    ENSURE(wl.resolved && wl.ratio <= 1.5 && wl.ratio > 1.4999);
    /* no mesh-independent wall width: nothing to say */
    p.frank_mode = LCE_FRANK_PAIR;
    lce_analysis_walls(&st_mesh, &p, &wl);
    ENSURE(!wl.applies && wl.xi == 0 && wl.h == 0);
    p.frank_mode = LCE_FRANK_AREA;
    p.nematic = 0;
    lce_analysis_walls(&st_mesh, &p, &wl);
    ENSURE(!wl.applies);
}

/* lce run prints xi and h before the run, and the warning with the
 * numbers when h > 1.5 xi; not with a large frank_K. */
static void walls_run_tiny(void)
{
    char args[1024];
    const char *scn;
    ENSURE(lce_test_box(&st_mesh, 3, 3, 2, 150e-6, 150e-6, 50e-6, 0.0) ==
           0);
    scn = st_scene("walls", "");
    ENSURE(scn != NULL);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s/walls "
             "strain_end=0.01", scn, lce_test_tmp);
    ENSURE(lce_test_cli(args, "st") == 0);
    /* K = 1e-7 N: xi = 0.419 um; h = 56.9 um: 136; the K for 1.5:
     * mu (h / 1.5)^2 = 8.2e-4 N */
    ENSURE(strstr(lce_test_out, "walls: walls: xi = sqrt(frank_K/mu) = "
                  "4.19e-07 m, in-plane element size h = 5.69e-05 m (mean "
                  "in-plane edge), h/xi = 136\n") != NULL);
    ENSURE(strstr(lce_test_out, "walls: warning: domain walls unresolved: "
                  "h/xi = 136 > 1.5, so stripe widths and counts are set "
                  "by the mesh") != NULL);
    ENSURE(strstr(lce_test_out, "use elements of at most 6.28e-07 m in the "
                  "film plane or frank_K >= 0.00082 N\n") != NULL);
    ENSURE(strstr(lce_test_out, "walls: strain 0.01 in ") != NULL);
    ENSURE(strstr(lce_test_out, "final walls") == NULL);   /* unrotated */
    {
        /* the Frank tensor's line, and its warning: this box's layers
         * are half as thick as its cells are wide */
        double M[3][3];
        char want[256];
        lce_frank_tensor(&st_mesh, M);
        ENSURE(lce_frank_tensor_off(M));
        snprintf(want, sizeof want, "walls: neighbour term: effective K "
                 "along x, y, z = %.3g, %.3g, %.3g x frank_K", M[0][0],
                 M[1][1], M[2][2]);
        ENSURE(strstr(lce_test_out, want) != NULL);
        snprintf(want, sizeof want, "walls: warning: the neighbour term's "
                 "in-plane Frank constant is %.3g (x) and %.3g (y) x "
                 "frank_K on this mesh, off by more than 0.15", M[0][0],
                 M[1][1]);
        ENSURE(strstr(lce_test_out, want) != NULL);
    }
    snprintf(args, sizeof args, "run %s --quiet --force --out %s/walls "
             "strain_end=0.01 frank_K=1e-3", scn, lce_test_tmp);
    ENSURE(lce_test_cli(args, "st") == 0);
    ENSURE(strstr(lce_test_out, "h/xi = 1.36\n") != NULL);
    ENSURE(strstr(lce_test_out, "warning: domain walls") == NULL);
    ENSURE(strstr(lce_test_out, "walls: neighbour term: ") != NULL);
    ENSURE(strstr(lce_test_out, "much taller than wide") == NULL);
    {
        /* tall elements: one layer of cells 50 um wide and 300 um high;
         * the warning names M_zz (measured 4.87), above LCE_FRANK_TALL_ZZ */
        double M[3][3];
        char want[256];
        ENSURE(lce_test_box(&st_mesh, 3, 3, 1, 150e-6, 150e-6, 300e-6,
                            0.0) == 0);
        lce_frank_tensor(&st_mesh, M);
        ENSURE(M[2][2] > LCE_FRANK_TALL_ZZ);
        scn = st_scene("walls_tall", "");
        ENSURE(scn != NULL);
        snprintf(args, sizeof args, "run %s --quiet --force --out "
                 "%s/walls_tall strain_end=0.01 frank_K=1e-3", scn,
                 lce_test_tmp);
        ENSURE(lce_test_cli(args, "st") == 0);
        snprintf(want, sizeof want, "walls_tall: warning: the elements are "
                 "much taller than wide (the neighbour term's K through the "
                 "thickness is %.3g x frank_K, above 3)", M[2][2]);
        ENSURE(strstr(lce_test_out, want) != NULL);
    }
}

/* lce run's check of the result (cli.c final_walls_print): on
 * film_coarse at frank_K = 1e-4 N, pulled by L-BFGS to 15% (~1 s), the
 * "final walls" line gives summary.txt's walls_final, wall_width_ref_m and
 * inplane_h_m and their ratio, the walls are those of the runs counted
 * (2 a line for the 3 stripes on every line: 10), and the warning is there
 * exactly when the ratio is below LCE_ANALYSIS_WALL_ELEMS (measured
 * 46.9 um = 1.18 elements of 39.8 um: there).  A film that has not
 * rotated (walls_run_tiny's 1%) prints no such line. */
static void walls_final_film_coarse(void)
{
    char args[1024], sum[8192], *p;
    long nw = -1, n_line = -1;
    double ww = -1, h = -1, ww_line = -1, ratio_line = -1, h_line = -1;
    snprintf(args, sizeof args, "run meshes/scenes/film90.scene "
             "mesh=meshes/film_coarse.lcem solver=lbfgs vol_mode=j "
             "strain_end=0.15 qs_strain_step=0.01 images_at=none "
             "vtk_at=none frank_K=1e-4 --quiet --force --out %s/wfinal",
             lce_test_tmp);
    ENSURE(lce_test_cli(args, "st") == 0);
    snprintf(args, sizeof args, "%s/wfinal/summary.txt", lce_test_tmp);
    ENSURE(lce_test_read(args, sum, sizeof sum) > 0);
    ENSURE((p = strstr(sum, "\nwalls_final: ")) != NULL);
    nw = strtol(p + 14, NULL, 10);
    ENSURE((p = strstr(sum, "\nwall_width_ref_m: ")) != NULL);
    ww = strtod(p + 19, NULL);
    ENSURE((p = strstr(sum, "\ninplane_h_m: ")) != NULL);
    h = strtod(p + 14, NULL);
    ENSURE(nw == 10 && ww > 0 && h > 0);
    ENSURE((p = strstr(lce_test_out, "film90: final walls: ")) != NULL);
    ENSURE(sscanf(p, "film90: final walls: %ld on the 5 reference lines, "
                  "mean width %lf m = %lf in-plane elements (h = %lf m)",
                  &n_line, &ww_line, &ratio_line, &h_line) == 4);
    ENSURE(n_line == nw);
    ENSURE_REL(ww_line, ww, 5e-3);   /* printed to 3 digits */
    ENSURE_REL(h_line, h, 5e-3);
    ENSURE_NEAR(ratio_line, ww / h, 0.006);
    ENSURE((strstr(lce_test_out, "film90: warning: the walls span fewer "
                   "than 2 elements") != NULL) ==
           (ww < LCE_ANALYSIS_WALL_ELEMS * h));
}

/* --- the stripe measure on hand-built director fields --- */

/* The world on the heap (the test binary's static data is near the 2 GB
 * limit of the default code model; tests/test_paper.c). */
static lce_world *st_world;

/* st_world allocated (once): 1, or 0 if it cannot be. */
static int st_world_get(void)
{
    if (st_world == NULL)
        st_world = (lce_world *)calloc(1, sizeof *st_world);
    return st_world != NULL;
}

/* --- the neighbour term's effective Frank tensor (src/frank.c) --- */

/* The neighbour energy of the director turning in plane at the rate g
 * (rad/m) along axis ax (theta = g X), over (K/2) g^2 V: through
 * lce_world_observe, the energy's own path (Q tensors, the weights
 * w->fw), not the tensor's. */
static double frank_ratio_of_field(int ax, double g, int mode)
{
    lce_params p;
    lce_diag d;
    lce_obs o;
    double V = 0.0;
    int32_t t;
    lce_params_default(&p);
    p.load = LCE_LOAD_NONE;
    p.frank_mode = mode;
    if (lce_world_init(st_world, &st_mesh, &p, &d) != 0)
        return -1.0;
    for (t = 0; t < st_world->n_tets; t++) {
        const double *c = ax == 0 ? st_mesh.x : ax == 1 ? st_mesh.y : st_mesh.z;
        double X = 0.0;
        int a;
        for (a = 0; a < 4; a++)
            X += 0.25 * c[st_mesh.tet[t][a]];
        st_world->nx[t] = (lce_real)cos(g * X);
        st_world->ny[t] = (lce_real)sin(g * X);
        st_world->nz[t] = 0;
        V += st_world->vol0[t];
    }
    lce_world_observe(st_world, &o);
    return o.e_frank / (0.5 * p.frank_K * g * g * V);
}

/* lce_frank_tensor's diagonal is the small-rate limit of the neighbour
 * energy of a uniformly turning director along each axis (Richardson from
 * rates g and 2 g: the error O(g^4 h^4), ~1e-7 here), on a jittered box of
 * cubic cells and on one whose layers are twice as thick as its cells are
 * wide (the extruded films' shape): there the in-plane entries fall well
 * below the cubic box's (measured xx, yy, zz 0.753, 0.754, 1.905 against
 * 1.028, 1.026, 1.027), the shape effect the stripe study found
 * (film_thin2 0.79, 0.77, 1.77).  It depends on
 * the shape only: the box scaled by 10 gives the same tensor to 1e-12.
 * frank_mode = calibrated makes the in-plane block the identity on both
 * (to 1e-12 in the tensor, 1e-4 in the energy of the turning field). */
static void frank_tensor(void)
{
    static const int shape[2][3] = {{6, 6, 6}, {6, 6, 3}};
    double M[3][3], M2[3][3], C[3][3], in_plane[2];
    int b, ax, i, j;
    ENSURE(st_world_get());
    for (b = 0; b < 2; b++) {
        const double c = 20e-6;
        ENSURE(lce_test_box(&st_mesh, shape[b][0], shape[b][1], shape[b][2],
                            6 * c, 6 * c, 6 * c, 0.15) == 0);
        lce_frank_tensor(&st_mesh, M);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                ENSURE(M[i][j] == M[j][i]);
        for (ax = 0; ax < 3; ax++) {
            const double g = 0.05 / (6 * c); /* 0.05 rad across the box */
            const double r1 = frank_ratio_of_field(ax, g, LCE_FRANK_AREA);
            const double r2 = frank_ratio_of_field(ax, 2 * g, LCE_FRANK_AREA);
            ENSURE(r1 > 0 && r2 > 0);
            ENSURE_REL((4 * r1 - r2) / 3, M[ax][ax], 1e-4);
        }
        /* calibrated: the in-plane block the identity, zz as it was, and
         * the energy's own path gives 1 along x and y */
        ENSURE(lce_frank_calibration(&st_mesh, C) == 0);
        ENSURE(lce_frank_tensor_calibrated(&st_mesh, M2) == 0);
        ENSURE(fabs(M2[0][0] - 1) < 1e-12 && fabs(M2[1][1] - 1) < 1e-12 &&
               fabs(M2[0][1]) < 1e-12);
        ENSURE(C[2][2] == 1 && C[0][2] == 0 && C[1][2] == 0);
        ENSURE(C[0][0] > 0 && C[1][1] > 0);
        for (ax = 0; ax < 2; ax++) {
            const double g = 0.05 / (6 * c);
            const double r1 = frank_ratio_of_field(ax, g, LCE_FRANK_CALIBRATED);
            const double r2 =
                frank_ratio_of_field(ax, 2 * g, LCE_FRANK_CALIBRATED);
            ENSURE_REL((4 * r1 - r2) / 3, 1.0, 1e-4);
        }
        in_plane[b] = 0.5 * (M[0][0] + M[1][1]);
        /* the warning's test: the cubic cells pass, the thick layers not */
        ENSURE(lce_frank_tensor_off(M) == b);
        /* scale invariance: the same shapes ten times larger */
        for (i = 0; i < st_mesh.n_nodes; i++) {
            st_mesh.x[i] *= 10;
            st_mesh.y[i] *= 10;
            st_mesh.z[i] *= 10;
        }
        lce_frank_tensor(&st_mesh, M2);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                ENSURE(fabs(M2[i][j] - M[i][j]) <= 1e-12);
    }
    ENSURE(in_plane[1] < in_plane[0] - 0.1);
}

/* A 1.5 x 0.5 x 0.05 mm film of 6 x 24 x 1 cells (cells 20.8 um across
 * the width) with the director turned +-30 degrees from y by band:
 * band(X, Y) gives 0 (unturned), +1 or -1 for a tet's reference
 * centroid. */
static int st_film(int (*band)(double X, double Y))
{
    lce_params p;
    lce_diag d;
    int32_t t;
    if (st_world == NULL)
        st_world = (lce_world *)calloc(1, sizeof *st_world);
    if (st_world == NULL ||
        lce_test_box(&st_mesh, 6, 24, 1, 1.5e-3, 0.5e-3, 0.05e-3, 0.0) != 0)
        return -1;
    lce_params_default(&p);
    p.load = LCE_LOAD_FILM;
    p.angle_deg = 90;
    if (lce_world_init(st_world, &st_mesh, &p, &d) != LCE_OK) {
        fprintf(stderr, "  %s\n", d.msg);
        return -1;
    }
    for (t = 0; t < st_world->n_tets; t++) {
        double X = 0, Y = 0;
        int q, b;
        for (q = 0; q < 4; q++) {
            X += 0.25 * st_mesh.x[st_mesh.tet[t][q]];
            Y += 0.25 * st_mesh.y[st_mesh.tet[t][q]];
        }
        b = band(X, Y);
        st_world->nx[t] = (lce_real)(b * 0.5);
        st_world->ny[t] = (lce_real)(b != 0 ? 0.8660254037844386 : 1.0);
        st_world->nz[t] = 0;
    }
    return 0;
}

#define ST_W 0.5e-3
#define ST_CELL (ST_W / 24)
static int two_domains(double X, double Y) { (void)X; return Y < ST_W / 2 ? 1 : -1; }
static int three_bands(double X, double Y)
{
    (void)X;
    return (int)floor(Y / (ST_W / 3)) % 2 ? -1 : 1;
}
static int six_bands(double X, double Y)
{
    (void)X;
    return (int)floor(Y / (ST_W / 6)) % 2 ? -1 : 1;
}
static int one_sense(double X, double Y) { (void)X; (void)Y; return 1; }
/* two domains up to X = 0.84 mm (the lines at 0.375, 0.5625, 0.75 mm),
 * six bands beyond (the lines at 0.9375, 1.125 mm) */
static int two_then_six(double X, double Y)
{
    return X < 0.84e-3 ? two_domains(X, Y) : six_bands(X, Y);
}

/* Each case: the count on every line, the widths of both senses, the
 * centre and edge widths (never 0 while a run crosses them), the DFT
 * width, all in the reference frame; the deformed-frame width follows a
 * lateral stretch of 0.8.  A run's ends are decided by the nearest tet
 * centroid, a quarter to three quarters of a cell from the cell's edge:
 * widths within a cell. */
static void stripe_lines_two_domains(void)
{
    lce_analysis a;
    lce_diag d;
    int32_t i;
    ENSURE(st_film(two_domains) == 0);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(a.lines_min == 2 && a.lines_med == 2 && a.lines_max == 2);
    ENSURE_NEAR(a.width_ref, ST_W / 2, 1e-12);
    ENSURE_NEAR(a.width_pos_ref, ST_W / 2, ST_CELL);
    ENSURE_NEAR(a.width_neg_ref, ST_W / 2, ST_CELL);
    /* the deformed line's quirk, kept (its meaning does not change): both
     * runs' middles are W/4 from the centre, so no run is central */
    ENSURE(a.n_stripes == 2 && a.stripe_width_centre == 0.0);
    ENSURE_NEAR(a.width_centre_ref, ST_W / 2, ST_CELL);
    ENSURE_NEAR(a.width_edge_ref, ST_W / 2, ST_CELL);
    ENSURE_REL(a.dft_width_ref, ST_W / 2, 0.05);
    ENSURE_NEAR(a.width_def, a.width_ref, 1e-12);   /* undeformed */
    /* a uniform lateral stretch of 0.8 about y = 0: R = I, the senses
     * stay, the reference widths too, the deformed ones scale */
    for (i = 0; i < st_world->n_nodes; i++)
        st_world->y[i] = (lce_coord)(0.8 * st_mesh.y[i]);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(a.lines_med == 2);
    ENSURE_NEAR(a.width_ref, ST_W / 2, 1e-12);
    ENSURE_REL(a.width_def, 0.8 * ST_W / 2, 1e-9);
    ENSURE_REL(a.stripe_width, 0.8 * ST_W / 2, 1e-9);
}

/* n equal bands: n runs on every line, each sense and region W/n within a
 * cell, the sine-transform width within 5%; 1 if so. */
static int bands_read(const lce_analysis *a, int n)
{
    const double w = ST_W / n;
    return a->lines_min == n && a->lines_med == n && a->lines_max == n &&
           fabs(a->width_ref - w) <= ST_CELL / 2 &&
           fabs(a->width_pos_ref - w) <= ST_CELL &&
           fabs(a->width_neg_ref - w) <= ST_CELL &&
           fabs(a->width_centre_ref - w) <= ST_CELL &&
           fabs(a->width_edge_ref - w) <= ST_CELL &&
           fabs(a->dft_width_ref - w) <= 0.05 * w;
}

static void stripe_lines_three_six(void)
{
    lce_analysis a;
    lce_diag d;
    ENSURE(st_film(three_bands) == 0);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(bands_read(&a, 3));
    /* the sine transform reads W/3, where the whole-period DFT of the
     * deformed line cannot */
    ENSURE(fabs(a.dft_stripe_width - ST_W / 3) > 0.2 * ST_W / 3);
    ENSURE(st_film(six_bands) == 0);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(bands_read(&a, 6));
    /* one sense everywhere: one run of the whole width */
    ENSURE(st_film(one_sense) == 0);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(a.lines_min == 1 && a.lines_max == 1);
    ENSURE_NEAR(a.width_ref, ST_W, 1e-12);
    ENSURE(a.width_neg_ref == 0.0);
    ENSURE_NEAR(a.dft_width_ref, ST_W, 1e-12);
    /* the lines see different states: 2, 2, 2, 6, 6 */
    ENSURE(st_film(two_then_six) == 0);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(a.lines_min == 2 && a.lines_med == 2 && a.lines_max == 6);
    /* (3 x 2 runs of W/2 + 2 x 6 of W/6) / 18 runs */
    ENSURE_NEAR(a.width_ref, (3 * ST_W + 2 * ST_W) / 18, ST_CELL / 2);
}

/* The walls' width (analysis.c line_walls): two domains rotated by
 * +-phi_d = 30 degrees about z with a tanh wall of width DELTA between
 * them, phi(Y) = phi_d tanh((Y - W/2) / DELTA), on a box of 5.2 um cells
 * (24 x 96 x 1: cells along x short enough for the lines' band),
 * DELTA = 4 cells.  The measure is the integral of
 * 1 - (t / t_d)^2 over the line between the runs' middles, t = sin(2 phi)/2:
 * computed here independently by the midpoint rule on 20000 points
 * (t_d = t at the run's middle, Y = W/4: the largest |t| of a run).  The
 * line's points take the nearest centroid's director, so the integrand is
 * sampled in steps of the centroids' spacing along Y (1/3 to 2/3 of a
 * cell): measured 35.817 um against 35.814 um (1e-4) on this box,
 * asserted within 1%.  A jump
 * between two neighbouring points (the sharp bands) reads exactly 0, and
 * every line counts its walls: 1 for two domains, 2 for three bands. */
#define WL_NY 96
#define WL_DELTA (4.0 * ST_W / WL_NY)
static double wl_phi(double Y)
{
    return (LCE_PI / 6) * tanh((Y - ST_W / 2) / WL_DELTA);
}
static void stripe_walls_width(void)
{
    lce_params p;
    lce_analysis a;
    lce_diag d;
    double want = 0, td;
    int32_t t;
    int k;
    if (st_world == NULL)
        st_world = (lce_world *)calloc(1, sizeof *st_world);
    ENSURE(st_world != NULL);
    ENSURE(lce_test_box(&st_mesh, 24, WL_NY, 1, 1.5e-3, ST_W, 0.05e-3,
                        0.0) == 0);
    lce_params_default(&p);
    p.load = LCE_LOAD_FILM;
    p.angle_deg = 90;
    ENSURE(lce_world_init(st_world, &st_mesh, &p, &d) == LCE_OK);
    for (t = 0; t < st_world->n_tets; t++) {
        double Y = 0, ph;
        int q;
        for (q = 0; q < 4; q++)
            Y += 0.25 * st_mesh.y[st_mesh.tet[t][q]];
        ph = wl_phi(Y);
        /* n0 = y; sense +1 for (n . n0)(n x n0)_z > 0: n = (-sin, cos) */
        st_world->nx[t] = (lce_real)(-sin(ph));
        st_world->ny[t] = (lce_real)cos(ph);
        st_world->nz[t] = 0;
    }
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(a.lines_min == 2 && a.lines_max == 2);
    ENSURE(a.n_walls == LCE_ANALYSIS_LINES);
    td = 0.5 * sin(2 * wl_phi(ST_W / 4));
    for (k = 0; k < 20000; k++) {
        const double Y = ST_W / 4 + (k + 0.5) * (ST_W / 2) / 20000;
        const double q = 0.5 * sin(2 * wl_phi(Y)) / td;
        want += (1 - q * q) * (ST_W / 2) / 20000;
    }

    ENSURE_REL(a.wall_width_ref, want, 0.01);
    /* a tanh profile in phi, not in t: 0.86 x 2 DELTA here */
    ENSURE_REL(want, 2 * WL_DELTA, 0.2);
    ENSURE(st_film(two_domains) == 0);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    /* 0 up to rounding: n0 at 90 degrees is (6e-17, 1), so the two senses'
     * |t| can differ in the last bit (exactly 0 in the default build; the
     * FAST build's contractions leave a residue of rounding size) */
    ENSURE(a.n_walls == LCE_ANALYSIS_LINES);
    ENSURE_NEAR(a.wall_width_ref, 0.0, 1e-12 * ST_W);
    ENSURE(st_film(three_bands) == 0);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(a.n_walls == 2 * LCE_ANALYSIS_LINES);
    ENSURE_NEAR(a.wall_width_ref, 0.0, 1e-12 * ST_W);
    ENSURE(st_film(one_sense) == 0);
    ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
    ENSURE(a.n_walls == 0 && a.wall_width_ref == 0.0);
}

/* --- the energy ladder (lce stripes; src/stripes.c) --- */

/* The stripe count of w straight from its director field, independent of
 * analysis.c: the tets of the central half (|X - Xc| < L0/4, reference
 * centroids) binned by reference Y into 40 bins, each bin the sign of
 * sum V sign(n_x n_y) over its tets whose lab director is turned by more
 * than 5.7 degrees from y (for n0 = y, n_x n_y > 0 is a turn towards +x);
 * the count is the number of runs of one sign over the bins with a sign. */
static int ladder_count_direct(const lce_world *w)
{
    enum { NB = 40 };
    const lce_mesh *m = w->mesh;
    double sum[NB], Xlo = HUGE_VAL, Xhi = -HUGE_VAL, Ylo = HUGE_VAL,
                    Yhi = -HUGE_VAL;
    int32_t i, t;
    int b, runs = 0, cur = 0;
    for (b = 0; b < NB; b++)
        sum[b] = 0;
    for (i = 0; i < m->n_nodes; i++) {
        if (m->x[i] < Xlo) Xlo = m->x[i];
        if (m->x[i] > Xhi) Xhi = m->x[i];
        if (m->y[i] < Ylo) Ylo = m->y[i];
        if (m->y[i] > Yhi) Yhi = m->y[i];
    }
    for (t = 0; t < w->n_tets; t++) {
        lce_tet_fields f;
        double X = 0, Y = 0, nn;
        int q;
        for (q = 0; q < 4; q++) {
            X += 0.25 * m->x[m->tet[t][q]];
            Y += 0.25 * m->y[m->tet[t][q]];
        }
        if (fabs(X - 0.5 * (Xlo + Xhi)) >= 0.25 * (Xhi - Xlo))
            continue;
        lce_world_tet_fields(w, t, &f);
        nn = f.n_lab[0] * f.n_lab[0] + f.n_lab[1] * f.n_lab[1] +
             f.n_lab[2] * f.n_lab[2];
        if (!(f.n_lab[0] * f.n_lab[0] > 0.01 * nn))
            continue;
        b = (int)floor(NB * (Y - Ylo) / (Yhi - Ylo));
        b = b < 0 ? 0 : b >= NB ? NB - 1 : b;
        sum[b] += (double)w->vol0[t] *
                  (f.n_lab[0] * f.n_lab[1] > 0 ? 1.0 : -1.0);
    }
    for (b = 0; b < NB; b++) {
        const int s = sum[b] > 0 ? 1 : sum[b] < 0 ? -1 : 0;
        if (s != 0 && s != cur) {
            runs++;
            cur = s;
        }
    }
    return runs;
}

/* film_coarse at 90 degrees, vol_mode = j, frank_K = 1e-5 N, 15% strain
 * (tests/README.md): the seeded states of 2, 3 and 4 stripes relax,
 * balanced, to states of 2, 3 and 4 stripes by analysis.c's measure and
 * by a count straight from the director field, with widths W0 / N in the
 * reference frame, and their energies fall with N: E2 > E3 > E4, each gap
 * more than 1e-3 of E (the same state reached from five different seeds
 * agreed to 3e-6 of E; the gaps were 2.4% and 0.7%).  The unturned seed
 * (N = 0) does not stay a monodomain: past the threshold (~10%) it breaks
 * into stripes. */
/* L-BFGS where the neighbour term is strong (film_coarse at K = 1e-3 N:
 * the face weights 12.6x the memory term, lbfgs.c neighbour_coupling): the
 * seeded 2- and 3-stripe rungs must balance within 5,000 evaluations
 * (measured 756 and 1,409; when each evaluation kept the director of one
 * sweep, the 3-stripe rung stopped unbalanced at 20,000, 17% higher, the
 * line search comparing energies of different director states), the
 * balanced state must be the relaxed minimum (a full relaxation of the
 * director to 1e-9 rad lowers the energy by under 1e-5 of it: measured
 * 3.4e-7, what relax_tol = 1e-3 rad leaves; the one-sweep states were
 * 1-3e-3 off), and the
 * wider stripes are the lower (7.193e-7 against 7.481e-7 J).  Double only
 * (float's balance floor on this mesh is above qs_tol). */
/* film90 on film_coarse at frank_K = 1e-3 N, vol_mode = j, solver =
 * lbfgs, and the overrides a, b (NULL: none) into s, its mesh read into
 * st_mesh, the shared world given the L-BFGS arrays: 1, or 0 on a
 * failure. */
static int coarse_strong_scene(lce_scene *s, const char *a, const char *b)
{
    static const char *const keys[] = {"mesh=meshes/film_coarse.lcem",
                                       "vol_mode=j", "frank_K=1e-3",
                                       "solver=lbfgs"};
    lce_diag d;
    int k, ok;
    if (!st_world_get())
        return 0;
    st_world->lbfgs = lce_cli_lbfgs();
    lce_scene_default(s);
    ok = lce_scene_read(s, "meshes/scenes/film90.scene", &d) == LCE_OK;
    for (k = 0; k < 4 && ok; k++)
        ok = lce_scene_override(s, keys[k], &d) == LCE_OK;
    if (ok && a != NULL)
        ok = lce_scene_override(s, a, &d) == LCE_OK;
    if (ok && b != NULL)
        ok = lce_scene_override(s, b, &d) == LCE_OK;
    return ok && lce_scene_finish(s, &d) == LCE_OK &&
           lce_mesh_read(&st_mesh, s->mesh, &d) == LCE_OK;
}

static void ladder_strong_coupling_lbfgs(void)
{
    static lce_scene s;
    lce_stripes_rung r;
    lce_stripes_seed sd;
    lce_diag d;
    double e[4];
    int n;
    if (sizeof(lce_real) != 8)
        return;
    ENSURE(coarse_strong_scene(&s, "qs_max_iter=5000", NULL));
    sd.phi0 = 30 * LCE_PI / 180;
    sd.shear = 0.3;
    sd.strain = 0.15;
    for (n = 2; n <= 3; n++) {
        double e_pot, dn;
        sd.n = n;
        ENSURE(lce_world_init(st_world, &st_mesh, &s.p, &d) == LCE_OK);
        ENSURE(lce_stripes_rung_relax(st_world, &sd, &r, &d) == LCE_OK);
        ENSURE(r.balanced && r.iters <= 5000);
        ENSURE(r.stable && r.count == n);
        e[n] = r.energy;
        ENSURE(lce_world_relax(st_world, 100000, 1e-9, &d) == LCE_OK);
        (void)lce_world_static_forces(st_world, &e_pot, &dn);
        ENSURE(lce_world_energy(st_world) > e[n] * (1.0 - 1e-5));
    }
    ENSURE(e[2] < e[3] * (1.0 - 1e-2));
    ENSURE(e[3] < 7.6e-7); /* the one-sweep evaluations: 8.78e-7 */
}

static void ladder_film_coarse(void)
{
    static lce_scene s;
    lce_stripes_rung r;
    lce_stripes_seed sd;
    lce_diag d;
    double e[5];
    int n;
    if (st_world == NULL)
        st_world = (lce_world *)calloc(1, sizeof *st_world);
    ENSURE(st_world != NULL);
    if (st_world == NULL)
        return;
    lce_scene_default(&s);
    ENSURE(lce_scene_read(&s, "meshes/scenes/film90_default.scene", &d) ==
           LCE_OK);
    ENSURE(lce_scene_override(&s, "vol_mode=j", &d) == LCE_OK);
    ENSURE(lce_scene_override(&s, "frank_K=1e-5", &d) == LCE_OK);
    ENSURE(lce_scene_override(&s, "solver=fire", &d) == LCE_OK);
    ENSURE(lce_scene_finish(&s, &d) == LCE_OK);
    ENSURE(lce_mesh_read(&st_mesh, s.mesh, &d) == LCE_OK);
    sd.phi0 = 30 * LCE_PI / 180;
    sd.shear = 0.3;
    sd.strain = 0.15;
    for (n = 0; n <= 4; n++) {
        if (n == 1)
            continue;   /* one sense across the width: not a minimum */
        sd.n = n;
        ENSURE(lce_world_init(st_world, &st_mesh, &s.p, &d) == LCE_OK);
        ENSURE(lce_stripes_rung_relax(st_world, &sd, &r, &d) == LCE_OK);
        ENSURE_NEAR(lce_world_strain(st_world), 0.15, 1e-9);
        ENSURE(r.balanced);
        e[n] = r.energy;
        if (n == 0) {
            ENSURE(r.count > 0 && !r.stable);
            continue;
        }
        ENSURE(r.stable && r.count == n);
        ENSURE(ladder_count_direct(st_world) == n);
        ENSURE(r.ana.lines_min == n && r.ana.lines_max == n);
        ENSURE_REL(r.width_ref, 0.5e-3 / n, 0.1);
        /* the stress of the stripe state: below the 0.15 homogeneous
         * response's 4-5x higher stiffness, in the plateau (150-165 kPa
         * on this mesh, tools/BENCH.md) */
        ENSURE(r.stress > 1.4e5 && r.stress < 1.7e5);
    }
    ENSURE(e[2] > e[3] * (1 + 1e-3));
    ENSURE(e[3] > e[4] * (1 + 1e-3));
    /* the same through the command: the same numbers, and the lowest */
    {
        char want[160];
        ENSURE(lce_test_cli("stripes meshes/scenes/film90_default.scene "
                            "vol_mode=j frank_K=1e-5 nmax=4", "st") == 0);
        snprintf(want, sizeof want, "\nstripes 4 energy_J %.6e stable yes "
                 "count_after 4 width_m ", e[4]);
        ENSURE(strstr(lce_test_out, want) != NULL);
        snprintf(want, sizeof want, "\nstripes 2 energy_J %.6e stable yes "
                 "count_after 2 width_m ", e[2]);
        ENSURE(strstr(lce_test_out, want) != NULL);
        ENSURE(strstr(lce_test_out, "\nstripes 0 energy_J ") != NULL);
        ENSURE(strstr(lce_test_out, "\nstripes 1 energy_J ") != NULL);
        ENSURE(strstr(lce_test_out, "\n# least energy of all rungs: N = 4, "
                      "relaxed to 4 stripes, ") != NULL);
        ENSURE(strstr(lce_test_out, "\nlowest: 4\n") != NULL);
        ENSURE(lce_test_err[0] == '\0');
    }
}

/* Bad input of lce stripes: one line, exit 2, before any mesh is read
 * (so the tiny build runs it). */
static void ladder_errors_tiny(void)
{
    static const struct {
        const char *args, *msg;
    } bad[] = {
        {"stripes", "lce stripes: no scene file given"},
        {"stripes S --out x", "lce stripes: unknown option '--out'"},
        {"stripes S nmax=33", "lce stripes: nmax must be an integer in "
                              "[0, 32], got 'nmax=33'"},
        {"stripes S nmax=2.5", "nmax must be an integer"},
        {"stripes S nmax=3 nmax=4", "lce stripes: duplicate key 'nmax=4'"},
        {"stripes S strain=0", "lce stripes: strain must be a decimal "
                               "number in (0, 1], got 'strain=0'"},
        {"stripes S strain=abc", "strain must be a decimal number"},
        {"stripes S phi0=90", "lce stripes: phi0 must be below 90 "
                              "degrees"},
        {"stripes S shear=-1", "shear must be a decimal number in [0, 2]"},
        {"stripes S no_such_key=1", "no_such_key"},
        {"stripes S frank_K=x", "frank_K"},
        {"stripes S images_at=0.1", "lce stripes: key not used by lce "
                                    "stripes"},
        {"stripes S solver=dynamic", "lce stripes: needs a quasi-static "
                                     "solver"},
        {"stripes D", "lce stripes: needs load = film"},
        {"stripes S S", "more than one scene file"},
        {"stripes S nmin=5 nmax=4", "lce stripes: nmin must not exceed "
                                    "nmax"},
        {"mode", "lce mode: no scene file given"},
        {"mode S modes=9", "lce mode: modes must be an integer in [1, 8], "
                           "got 'modes=9'"},
        {"mode S n=33", "lce mode: n must be an integer in [0, 32]"},
        {"mode S tol=0", "lce mode: tol must be a decimal number in (0, 1]"},
        {"mode S iters=0", "lce mode: iters must be an integer"},
        {"mode S solver=fire", "lce mode: needs solver = lbfgs"},
        {"mode S vtk_at=0.1", "lce mode: key not used by lce mode"},
        {"mode S phi0=90", "lce mode: phi0 must be below 90 degrees"},
        {"mode D", "lce mode: needs load = film"},
    };
    size_t k;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        char args[256], *p;
        const char *a = bad[k].args;
        size_t j = 0;
        for (; *a != '\0' && j + 48 < sizeof args; a++) {
            if (*a == 'S' && (a[1] == ' ' || a[1] == '\0') && a[-1] == ' ')
                j += (size_t)sprintf(args + j,
                                     "meshes/scenes/film90_default.scene");
            else if (*a == 'D' && a[1] == '\0' && a[-1] == ' ')
                j += (size_t)sprintf(args + j, "meshes/scenes/disk.scene");
            else
                args[j++] = *a;
        }
        args[j] = '\0';
        ENSURE(lce_test_cli(args, "st") == 2);
        p = strstr(lce_test_err, bad[k].msg);
        if (p == NULL)
            fprintf(stderr, "  %s: got %s", args, lce_test_err);
        ENSURE(p != NULL);
        ENSURE(strchr(lce_test_err, '\n') ==
               lce_test_err + strlen(lce_test_err) - 1);
        ENSURE(strstr(lce_test_out, "stripes 0") == NULL);
        ENSURE(strstr(lce_test_out, "mode 0") == NULL);
    }
    ENSURE(lce_test_cli("stripes --help", "st") == 0);
    ENSURE(strstr(lce_test_out, "lowest: N") != NULL);
    ENSURE(lce_test_cli("mode --help", "st") == 0);
    ENSURE(strstr(lce_test_out, "stable: yes|no") != NULL);
}

/* The committed job lists of the stripe study are what their generator
 * writes (tools/stripes_jobs.sh, and with `core` the reduced list make
 * stripes runs; make stripes-jobs), every job line names its own
 * directory, no two the same, and skips itself when its result exists,
 * a film_s mesh named film_sR_LxX_LyY is made with r = R, Lx = X mm and
 * Ly = Y mm (until session 25 a loop variable clobbered by mesh_vars grew
 * the names, film_s2_Lx1.5_Ly0.5_Lx0.75_..., on meshes of the base size),
 * and every line of the reduced list is a line of the full one. */
#define JOBS_MAX 2048
static const char *jobs_dir[JOBS_MAX]; /* a job's directory name, in place */
static size_t jobs_dir_len[JOBS_MAX];

/* The job lines of the list in text (one a line, '#' lines skipped),
 * each checked and its directory recorded: *count <- their number. */
static void jobs_check(const char *text, int *count)
{
    static char line[8192];
    const char *p, *e, *q;
    int lines = 0, i;
    *count = -1; /* a failed check leaves no count */
    for (p = text; *p != '\0'; p = e + 1) {
        size_t len;
        e = strchr(p, '\n');
        if (e == NULL)
            e = p + strlen(p);
        len = (size_t)(e - p);
        if (*p != '#' && len > 0) {
            ENSURE(len < sizeof line);
            memcpy(line, p, len);
            line[len] = '\0';
            ENSURE(strncmp(line, "d=${OUT:-out/stripes}/", 22) == 0);
            ENSURE(strstr(line, "[ -s $d/") != NULL);
            ENSURE(lines < JOBS_MAX);
            jobs_dir[lines] = p + 22;
            jobs_dir_len[lines] = strcspn(p + 22, ";");
            for (i = 0; i < lines; i++)
                ENSURE(jobs_dir_len[i] != jobs_dir_len[lines] ||
                       memcmp(jobs_dir[i], jobs_dir[lines], jobs_dir_len[i]) != 0);
            for (q = strstr(line, "/mesh/film_s"); q != NULL;
                 q = strstr(q + 1, "/mesh/film_s")) {
                int r, n = 0;
                const char *end;
                char lx[16], ly[16], want[96];
                if (sscanf(q, "/mesh/film_s%d_Lx%15[0-9.]_Ly%n", &r, lx, &n) != 2 ||
                    n == 0)
                    continue;
                end = strstr(q + n, ".lcem"); /* Ly, then the extension */
                ENSURE(end != NULL && end > q + n && end - (q + n) < 16);
                memcpy(ly, q + n, (size_t)(end - (q + n)));
                ly[end - (q + n)] = '\0';
                ENSURE(strspn(ly, "0123456789.") == strlen(ly));
                snprintf(want, sizeof want,
                         "-setnumber r %d -setnumber Lx %se-3 -setnumber Ly %se-3 ",
                         r, lx, ly);
                ENSURE(strstr(line, want) != NULL);
            }
            lines++;
        }
        if (*e == '\0')
            break;
    }
    *count = lines;
}

/* want <- the committed list at path (read whole), checked equal to
 * what `sh tools/stripes_jobs.sh ARG` writes now; *ok <- 1 then. */
static void jobs_same(const char *arg, const char *path, char *want,
                      size_t cap, int *ok)
{
    static char got[2097152]; /* the full list is ~0.9 MB */
    char cmd[600], tmp[512];
    long n_got, n_want;
    *ok = 0;
    snprintf(tmp, sizeof tmp, "%s/stripes_jobs%s.txt", lce_test_tmp, arg);
    snprintf(cmd, sizeof cmd, "sh tools/stripes_jobs.sh %s > %s", arg, tmp);
    ENSURE(system(cmd) == 0);
    n_got = lce_test_read(tmp, got, sizeof got);
    n_want = lce_test_read(path, want, cap);
    /* read whole (lce_test_read truncates at the buffer) */
    ENSURE(n_got > 1000 && n_got < (long)sizeof got - 1);
    ENSURE(n_want > 1000 && n_want < (long)cap - 1);
    ENSURE(n_got == n_want && strcmp(got, want) == 0);
    *ok = 1;
}

static void jobs_list_in_step_tiny(void)
{
    static char want[2097152], core[2097152];
    const char *p, *e;
    int lines, ok;
    if (system(NULL) == 0) {
        fprintf(stderr, "  (no shell: job list check skipped)\n");
        return;
    }
    jobs_same("", "tools/stripes_jobs.txt", want, sizeof want, &ok);
    ENSURE(ok);
    jobs_check(want, &lines);
    /* 40 ladders, 80 ensemble runs, 8 unjittered, 20 of the jitter's
     * size, 10 angles, 36 convergence ladders (2 families x 3 sizes x 3 K
     * x 2 elements), 8 of the film's size, 2 long 2-stripe rungs, and
     * at frank_K = 1e-7 N 4 pulls, 20 one-rung ladders (rungs 1-4 on 4
     * extruded meshes, the selected count on each) and 2 ladders N = 5-30,
     * the ensembles on the two mesh sequences: 6 meshes x 3 K x (10
     * seeds + 1 unjittered), and the same 18 pulls with branch switching,
     * and 80 of them jittered (2 meshes x 3 K x 10 seeds, 2 more meshes
     * at 1e-4 N), and 3 pulls with checks on other layer counts, 2 with
     * frank_K / M_yy and 3 calibrated, 12 of them calibrated and
     * jittered, 15 calibrated jittered pulls at 1e-5 N and 4 at 1e-7 N,
     * 38 calibrated jittered pulls for the walls' width and 4 with
     * element = anpf, 280 against the film's size (3 meshes x 10 sizes x
     * 2 K x 10, 3 and 1 seeds) and 64 angle runs on them (8 angles x 5 and
     * 3 seeds), and 182 against K: 132 at the base size (film_s r = 2,
     * 3, 4, 6 x 3e-6 ... 1e-3 N: 120 new, 12 more seeds of the base
     * size's ensembles at 1e-4 and 1e-5 N), 42 at 1.5 mm wide (r = 2,
     * 3, 4 x 3 K x 10, 3 and 1 seeds) and 8 on r = 5 at 1.5 mm wide (4 K
     * x 2 seeds), and 2 with checks at 1e-3 N at 1.5 mm wide (r = 3, 4),
     * and the finest pair's seeds at 1.5 mm wide: 2 more on r = 4 at 1e-4 N
     * and 5 on r = 6 (2 K x 2 seeds, 1 at 3e-5 N) (tools/stripes_jobs.sh's
     * header) */
    ENSURE(lines == 1142);
    jobs_same("core", "tools/stripes_core.txt", core, sizeof core, &ok);
    ENSURE(ok);
    /* the reduced list (tools/stripes_jobs.sh's CORE): on film_coarse 10
     * ladders, 20 ensemble runs and 2 unjittered; on film_s2 6 ladders and
     * 8 of the film's size; 200 pulls against the film's size on r = 2 (10
     * sizes x 2 K x 10 seeds, the base size and 1.5 mm wide among them);
     * at 1e-4 and 1e-5 N 20 + 6 and 10 + 2 on r = 3, 4 at the base size and
     * 1.5 mm wide; at 1.5 mm wide 30 + 9 + 3 at 3e-5, 3e-4, 1e-3 N (r = 2,
     * 3, 4) and 2 more seeds on r = 4 at 1e-4 N; 40 + 40 + 20 against K at
     * the base size (r = 2, 3, 4); 40 angle runs */
    jobs_check(core, &lines);
    ENSURE(lines == 468);
    for (p = core; *p != '\0'; p = e + 1) {
        e = strchr(p, '\n');
        if (e == NULL)
            e = p + strlen(p);
        if (*p != '#' && e > p) {
            /* the line, newline included, occurs in the full list */
            char *hit = strstr(want, "\n");
            size_t len = (size_t)(e - p);
            int found = 0;
            while (hit != NULL && !found) {
                found = strncmp(hit + 1, p, len) == 0 && hit[1 + len] == '\n';
                hit = strchr(hit + 1, '\n');
            }
            ENSURE(found);
        }
        if (*e == '\0')
            break;
    }
}

/* --- lce mode: the relaxed energy's lowest eigenpairs --- */

#define MD_N 90 /* DOFs of the box below: 5 x 3 x 2 nodes */
static double md_h[MD_N][MD_N], md_v[MD_N][MD_N], md_e[MD_N], md_x0[MD_N];
static double md_u[MD_N], md_hu[MD_N];

/* The relaxed energy at x0 + a u (u on the free DOFs), the director
 * relaxed to machine precision there, J. */
static double md_energy(lce_world *w, const double *u, double a)
{
    lce_diag d;
    lce_qs_move(w, md_x0, u, a);
    (void)lce_world_relax_exact(w, 20000, 1e-13, &d);
    return lce_world_energy(w);
}

/* On a small clamped box at 90 degrees with the neighbour term on: the
 * two lowest eigenpairs lce mode finds are those of the dense Hessian
 * assembled column by column from the same difference products (its
 * asymmetry, the products' error, below 1e-7 of its largest entry), to
 * 1e-5 in the eigenvalue and 1e-8 in the vector's overlap; the lowest
 * equals the second difference of the relaxed energy along its mode (an
 * independent route: energies, not forces) to 1e-5; the first mode is
 * orthogonal to the second; and the branch check's solver finds the same
 * lowest eigenvalue cold and warm-started from that mode. */
static void mode_matches_dense_tiny(void)
{
    static lce_mode_result r;
    lce_params p;
    lce_diag d;
    lce_mode_opts o;
    int32_t i, j, n3;
    int free_i[MD_N], nf = 0, k;
    double hmax = 0.0, asym = 0.0, e0, ep, em, a, lam2, dot01 = 0.0;
    if (sizeof(lce_real) != 8)
        return;
    ENSURE(st_world_get());
    ENSURE(lce_test_box(&st_mesh, 4, 2, 1, 400e-6, 200e-6, 50e-6, 0.2) == 0);
    n3 = 3 * st_mesh.n_nodes;
    ENSURE(n3 == MD_N);
    lce_params_default(&p);
    p.load = LCE_LOAD_FILM;
    p.angle_deg = 90;
    p.solver = LCE_SOLVER_LBFGS;
    p.frank_K = 1e-4; /* coupling ~1 on 100 um cells */
    p.qs_tol = 1e-7;
    ENSURE(lce_world_init(st_world, &st_mesh, &p, &d) == LCE_OK);
    st_world->lbfgs = lce_cli_lbfgs();
    o.seed.n = 0, o.seed.phi0 = 0, o.seed.shear = 0, o.seed.strain = 0.05;
    o.n_modes = 2;
    o.max_iter = 500;
    o.tol = 1e-5; /* the products' noise: ~3e-7 */
    ENSURE(lce_mode_find(st_world, &o, &r, &d) == LCE_OK);
    ENSURE(r.balanced && r.n_modes == 2);
    ENSURE(r.mode[0].converged && r.mode[1].converged);
    ENSURE(r.mode[0].lambda > 0.0 && r.mode[1].lambda > r.mode[0].lambda);
    lce_qs_positions(st_world, md_x0);
    /* the second difference of the relaxed energy along mode 0 */
    for (i = 0; i < n3; i++)
        md_u[i] = lce_mode_vector(0)[i];
    for (i = 0; i < n3; i++)
        dot01 += md_u[i] * lce_mode_vector(1)[i];
    ENSURE(fabs(dot01) < 1e-6);
    a = 1e-3 * lce_qs_node_spacing(st_world);
    e0 = md_energy(st_world, md_u, 0.0);
    ep = md_energy(st_world, md_u, a);
    em = md_energy(st_world, md_u, -a);
    ENSURE_NEAR((ep - 2.0 * e0 + em) / (a * a), r.mode[0].lambda,
                1e-5 * r.mode[0].lambda); /* measured 2.2e-7 */
    /* the dense Hessian on the free DOFs */
    for (i = 0; i < st_world->n_nodes; i++)
        for (k = 0; k < 3; k++)
            if (lce_qs_dof_free(st_world, i, k))
                free_i[nf++] = 3 * i + k;
    ENSURE(nf > 10 && nf < n3);
    for (j = 0; j < nf; j++) {
        for (i = 0; i < n3; i++)
            md_u[i] = 0.0;
        md_u[free_i[j]] = 1.0;
        lce_mode_hessian(st_world, md_u, md_hu);
        for (i = 0; i < nf; i++)
            md_h[i][j] = md_hu[free_i[i]];
    }
    for (i = 0; i < nf; i++)
        for (j = 0; j < nf; j++) {
            hmax = fmax(hmax, fabs(md_h[i][j]));
            asym = fmax(asym, fabs(md_h[i][j] - md_h[j][i]));
        }
    ENSURE(asym < 1e-7 * hmax); /* measured 2.2e-9 */
    for (i = 0; i < nf; i++)
        for (j = 0; j < i; j++)
            md_h[i][j] = md_h[j][i] = 0.5 * (md_h[i][j] + md_h[j][i]);
    lce_mode_jacobi(&md_h[0][0], nf, MD_N, md_e, &md_v[0][0]);
    {   /* the two smallest, and mode 0 against its dense vector */
        int m0 = 0, m1 = -1;
        double ov = 0.0;
        for (i = 1; i < nf; i++)
            if (md_e[i] < md_e[m0])
                m0 = (int)i;
        for (i = 0; i < nf; i++)
            if (i != m0 && (m1 < 0 || md_e[i] < md_e[m1]))
                m1 = (int)i;
        lam2 = md_e[m1];
        /* measured 7.8e-7 and 3.0e-7 */
        ENSURE_NEAR(r.mode[0].lambda, md_e[m0], 1e-5 * fabs(md_e[m0]));
        ENSURE_NEAR(r.mode[1].lambda, lam2, 1e-5 * fabs(lam2));
        for (i = 0; i < nf; i++)
            ov += md_v[i][m0] * lce_mode_vector(0)[free_i[i]];
        ENSURE(fabs(ov) > 1.0 - 1e-8); /* measured 1 - 5e-14 */
        {   /* the branch check's solver (lce_mode_lowest) at the same
             * state: cold (the block of two) and warm from mode 0 (one
             * vector, P kept across the refreshes of H x), each to the
             * dense eigenvalue; measured 8 and 8 iterations, 7.8e-7 */
            lce_mode_one ec, ew;
            lce_qs_move(st_world, md_x0, md_u, 0.0);
            ENSURE(lce_mode_lowest(st_world, NULL, 500, 1e-5, 1e-12, &ec) ==
                   0);
            for (i = 0; i < n3; i++)
                md_u[i] = lce_mode_vector(0)[i];
            ENSURE(lce_mode_lowest(st_world, md_u, 500, 1e-5, 1e-12, &ew) ==
                   0);
            ENSURE(ec.converged && ew.converged);
            ENSURE_NEAR(ec.lambda, md_e[m0], 1e-5 * fabs(md_e[m0]));
            ENSURE_NEAR(ew.lambda, md_e[m0], 1e-5 * fabs(md_e[m0]));
            ENSURE(ew.iters <= 20 && ec.iters <= 40);
        }
    }
}


/* Branch switching (src/branch.c) on film_coarse at frank_K = 1e-3 N, the
 * unrotated film balanced from rest (rung 0; L-BFGS meets its balance test
 * there: the minimiser alone stays on the symmetric state).  At 6% strain
 * (a cold start: the block of two)
 * the check finds the lowest eigenvalue positive (lce mode: 1.40e-2 N/m)
 * and leaves positions and director bitwise as they were.  At 12% (lce
 * mode: -0.188 N/m; warm-started from the 6% mode: one vector) it finds a negative eigenvalue, which the second
 * difference of the relaxed energy along the mode it returns (energies, not
 * the forces LOBPCG differenced) confirms to 2%, and steps off: a new
 * balance below the saddle's energy, with the director rotated. */
static double bs_x0[3 * LCE_MAX_NODES], bs_v[3 * LCE_MAX_NODES];
static lce_real bs_n[3][LCE_MAX_TETS];
static unsigned char bs_ck[1 << 20];

static void branch_switch_film_coarse(void)
{
    static lce_scene s;
    lce_stripes_rung r;
    lce_stripes_seed sd;
    lce_diag d;
    lce_branch_info bi;
    lce_analysis a;
    int32_t i, n3;
    int k, same = 1;
    if (sizeof(lce_real) != 8)
        return;
    ENSURE(coarse_strong_scene(&s, "qs_branch=mode", "qs_branch_iters=200"));
    sd.n = 0, sd.phi0 = 0, sd.shear = 0;
    for (k = 0; k < 2; k++) {
        sd.strain = k == 0 ? 0.06 : 0.12;
        if (k == 0) /* 6%: a cold start (block LOBPCG); 12%: warm, from
                       the 6% state's mode (one vector) */
            lce_branch_reset();
        ENSURE(lce_world_init(st_world, &st_mesh, &s.p, &d) == LCE_OK);
        ENSURE(lce_stripes_rung_relax(st_world, &sd, &r, &d) == LCE_OK);
        ENSURE(r.balanced && r.ana.rot_frac == 0.0);
        n3 = 3 * st_world->n_nodes;
        lce_qs_positions(st_world, bs_x0);
        for (i = 0; i < st_world->n_tets; i++)
            bs_n[0][i] = st_world->nx[i], bs_n[1][i] = st_world->ny[i],
            bs_n[2][i] = st_world->nz[i];
        ENSURE(lce_branch_check(st_world, &bi, &d) == LCE_OK);
        fprintf(stderr, "  strain %.2f: lambda %.5g N/m, residual %.2g, "
                "%ld iterations, U %.7g -> %.7g J, step %.3g m\n",
                sd.strain, bi.lambda, bi.residual, (long)bi.iters, bi.u0,
                bi.u1, bi.step);
        ENSURE(bi.residual < 1e-2);
        if (k == 0) {
            ENSURE(!bi.unstable && !bi.switched);
            ENSURE(bi.resolved && st_world->qs_unresolved == 0);
            ENSURE_NEAR(bi.lambda, 1.40e-2, 0.02 * 1.40e-2);
            lce_qs_positions(st_world, bs_v);
            for (i = 0; i < n3; i++)
                same &= bs_v[i] == bs_x0[i];
            for (i = 0; i < st_world->n_tets; i++)
                same &= st_world->nx[i] == bs_n[0][i] &&
                        st_world->ny[i] == bs_n[1][i] &&
                        st_world->nz[i] == bs_n[2][i];
            ENSURE(same);
            continue;
        }
        ENSURE(bi.unstable && bi.switched && bi.converged);
        ENSURE(bi.u1 < bi.u0 * (1.0 - 1e-3));
        ENSURE(lce_analysis_measure(st_world, &a, &d) == LCE_OK);
        fprintf(stderr, "  after the switch: rot_frac %.3f, %d stripes\n",
                a.rot_frac, (int)a.lines_med);
        ENSURE(a.rot_frac > 0.02); /* measured 0.046; 0 on the saddle */
        ENSURE(a.lines_med == 2);  /* the critical mode's pattern (lce
                                      mode: 2 stripes, 181 um) */
        {   /* the second difference of U along the mode, at x0 */
            const double h = 1e-3 * lce_qs_node_spacing(st_world);
            double e0, ep, em;
            for (i = 0; i < n3; i++)
                bs_v[i] = lce_mode_vector(0)[i];
            for (i = 0; i < st_world->n_tets; i++)
                st_world->nx[i] = bs_n[0][i], st_world->ny[i] = bs_n[1][i],
                st_world->nz[i] = bs_n[2][i];
            lce_qs_move(st_world, bs_x0, bs_v, 0.0);
            (void)lce_world_relax_exact(st_world, 100000, 1e-13, &d);
            e0 = lce_world_energy(st_world);
            lce_qs_move(st_world, bs_x0, bs_v, h);
            (void)lce_world_relax_exact(st_world, 100000, 1e-13, &d);
            ep = lce_world_energy(st_world);
            lce_qs_move(st_world, bs_x0, bs_v, -h);
            (void)lce_world_relax_exact(st_world, 100000, 1e-13, &d);
            em = lce_world_energy(st_world);
            fprintf(stderr, "  second difference %.5g N/m\n",
                    (ep - 2.0 * e0 + em) / (h * h));
            ENSURE_NEAR((ep - 2.0 * e0 + em) / (h * h), bi.lambda,
                        0.02 * fabs(bi.lambda));
        }
    }
    /* A checkpoint carries the warm start and the counters: the world
     * after the 12% switch written, the warm start forgotten, the file
     * read back: the mode is the one the check left, bit for bit, and the
     * counts and strains are restored; with qs_branch off no mode is
     * written (24 bytes a node fewer). */
    {
        size_t n = 0, n0 = 0;
        const int32_t nn = st_world->n_nodes, checks = st_world->qs_checks;
        const double first = st_world->qs_switch_first;
        ENSURE(checks == 1 && st_world->qs_switches == 1 && first > 0.0);
        for (i = 0; i < 3 * nn; i++)
            bs_v[i] = lce_branch_mode()[i];
        ENSURE(lce_branch_mode_nodes() == nn);
        ENSURE(lce_checkpoint_write_buffer(st_world, NULL, NULL, bs_ck,
                                           sizeof bs_ck, &n, &d) == LCE_OK);
        ENSURE(n == lce_checkpoint_size(st_world, -1));
        lce_branch_reset();
        st_world->qs_checks = st_world->qs_switches = 0;
        st_world->qs_switch_first = -1.0;
        ENSURE(lce_checkpoint_read_buffer(st_world, NULL, NULL, bs_ck, n,
                                          "br.lcec", &d) == LCE_OK);
        ENSURE(lce_branch_mode_nodes() == nn);
        for (i = 0; i < 3 * nn; i++)
            same &= lce_branch_mode()[i] == bs_v[i];
        ENSURE(same);
        ENSURE(st_world->qs_checks == checks && st_world->qs_switches == 1);
        ENSURE(st_world->qs_switch_first == first);
        s.p.qs_branch = 0;
        ENSURE(lce_world_init(st_world, &st_mesh, &s.p, &d) == LCE_OK);
        ENSURE(lce_checkpoint_write_buffer(st_world, NULL, NULL, bs_ck,
                                           sizeof bs_ck, &n0, &d) == LCE_OK);
        ENSURE(n0 == n - 24 * (size_t)nn);
        s.p.qs_branch = 1;
    }
    /* One LOBPCG iteration, cold, at 6%: the Rayleigh quotient is an upper
     * bound on the lowest eigenvalue, so it is above the converged 1.40e-2
     * N/m, not resolved (residual above 1e-2), counted as such, and the
     * state is left as it was. */
    s.p.qs_branch_iters = 1;
    sd.strain = 0.06;
    lce_branch_reset();
    ENSURE(lce_world_init(st_world, &st_mesh, &s.p, &d) == LCE_OK);
    ENSURE(lce_stripes_rung_relax(st_world, &sd, &r, &d) == LCE_OK);
    n3 = 3 * st_world->n_nodes;
    lce_qs_positions(st_world, bs_x0);
    ENSURE(lce_branch_check(st_world, &bi, &d) == LCE_OK);
    fprintf(stderr, "  1 iteration at 6%%: lambda %.5g N/m, residual %.2g\n",
            bi.lambda, bi.residual);
    ENSURE(!bi.unstable && !bi.resolved && !bi.switched);
    ENSURE(bi.residual > 1e-2 && bi.lambda > 0.98 * 1.40e-2);
    ENSURE(st_world->qs_unresolved == 1 && st_world->qs_checks == 1);
    lce_qs_positions(st_world, bs_v);
    for (i = 0; i < n3; i++)
        same &= bs_v[i] == bs_x0[i];
    ENSURE(same);
}

const lce_test_case lce_suite_stripes[] = {
    {"stripe_lines_two_domains", stripe_lines_two_domains},
    {"stripe_lines_three_six", stripe_lines_three_six},
    {"stripe_walls_width", stripe_walls_width},
    {"walls_final_film_coarse", walls_final_film_coarse},
    {"walls_inplane_size_tiny", walls_inplane_size_tiny},
    {"walls_run_tiny", walls_run_tiny},
    {"frank_tensor", frank_tensor},
    {"prng_uniform", prng_uniform},
    {"perturb_mesh_tiny", perturb_mesh_tiny},
    {"perturb_run_tiny", perturb_run_tiny},
    {"ladder_film_coarse", ladder_film_coarse},
    {"ladder_strong_coupling_lbfgs", ladder_strong_coupling_lbfgs},
    {"ladder_errors_tiny", ladder_errors_tiny},
    {"mode_matches_dense_tiny", mode_matches_dense_tiny},
    {"branch_switch_film_coarse", branch_switch_film_coarse},
    {"jobs_list_in_step_tiny", jobs_list_in_step_tiny},
    {NULL, NULL}};
