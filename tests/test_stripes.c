/*
 * test_stripes.c -- issue 20's tooling: the seeded mesh jitter
 * (src/perturb.c), the wall-resolution check, the stripe measure across
 * several lines (src/analysis.c) and the stripe-count ladder (`lce
 * stripes`).
 */
#include "test.h"
#include "test_util.h"

#include "lce/perturb.h"
#include "lce/scene.h"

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
    char path[600], text[1024], name[64];
    lce_diag d;
    snprintf(path, sizeof path, "%s/%s.lcem", lce_test_tmp, tag);
    if (lce_mesh_write(&st_mesh, path, &d) != LCE_OK) {
        fprintf(stderr, "  %s\n", d.msg);
        return NULL;
    }
    snprintf(text, sizeof text, "mesh = %s.lcem\nload = film\n"
             "solver = fire\nvol_mode = j\nstrain_end = 0.03\n"
             "sample_every = 0.01\nqs_strain_step = 0.01\n"
             "images_at = none\nvtk_at = none\n%s", tag, extra);
    snprintf(name, sizeof name, "%s.scene", tag);
    return lce_test_scratch(name, text);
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

const lce_test_case lce_suite_stripes[] = {
    {"prng_uniform", prng_uniform},
    {"perturb_mesh_tiny", perturb_mesh_tiny},
    {"perturb_run_tiny", perturb_run_tiny},
    {NULL, NULL}};
