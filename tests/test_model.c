/*
 * test_model.c -- the physics of issue 3, each test against analysis or an
 * independent computation.
 */
#include "test.h"
#include "test_util.h"

#include "lce/director.h"
#include "lce/homog.h"
#include "lce/hotloop.h"
#include "lce/quasistatic.h"
#include "lce/scene.h"
#include "lce/sim.h"
#include "lce/tet.h"

#include <string.h>

static lce_mesh mesh;
static lce_world world;

#define PI 3.14159265358979323846

/* ENSURE(expr == 0) that prints the diagnostic d when it fails. */
#define ENSURE_OK(expr)                                                    \
    do {                                                                   \
        int rc_ = (expr);                                                  \
        if (rc_ != 0)                                                      \
            fprintf(stderr, "  rc %d: %s\n", rc_, d.msg);                 \
        ENSURE(rc_ == 0);                                                  \
    } while (0)

/* A jittered 200 x 100 x 50 um box. */
static int small_box(int nx, int ny, int nz)
{
    return lce_test_box(&mesh, nx, ny, nz, 200e-6, 100e-6, 50e-6, 0.25);
}

static void rotation(double ax, double ay, double az, double ang, double R[9])
{
    double s = sqrt(ax * ax + ay * ay + az * az), c = cos(ang), sn = sin(ang);
    double u[3] = {ax / s, ay / s, az / s};
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            R[3 * i + j] = (i == j ? c : 0.0) + (1.0 - c) * u[i] * u[j];
    R[1] -= sn * u[2]; R[2] += sn * u[1];
    R[3] += sn * u[2]; R[5] -= sn * u[0];
    R[6] -= sn * u[1]; R[7] += sn * u[0];
}

/* Puts every node at x = A X + c. */
static void apply_affine(lce_world *w, const double A[9], const double c[3])
{
    int32_t i;
    for (i = 0; i < w->n_nodes; i++) {
        double X = mesh.x[i], Y = mesh.y[i], Z = mesh.z[i];
        w->x[i] = (lce_coord)(A[0] * X + A[1] * Y + A[2] * Z + c[0]);
        w->y[i] = (lce_coord)(A[3] * X + A[4] * Y + A[5] * Z + c[1]);
        w->z[i] = (lce_coord)(A[6] * X + A[7] * Y + A[8] * Z + c[2]);
    }
}

static int is_boundary_node(int32_t i)
{
    double e = 1e-12;
    return mesh.x[i] < e || mesh.x[i] > 200e-6 - e || mesh.y[i] < e ||
           mesh.y[i] > 100e-6 - e || mesh.z[i] < e || mesh.z[i] > 50e-6 - e;
}

/* ---- director minimiser ---------------------------------------------- */

/* The solver's director against a brute-force search over the sphere. */
static void test_director_bruteforce(void)
{
    unsigned seed = 7u;
    int trial;
    for (trial = 0; trial < 40; trial++) {
        double A[9], n[3], prev[3] = {0.0, 1.0, 0.0}, best = -1e300, val;
        int i, j, a, b;
        for (i = 0; i < 3; i++)
            for (j = 0; j <= i; j++)
                A[3 * i + j] = A[3 * j + i] = lce_test_rand(&seed);
        if (trial % 4 == 1) /* near-degenerate top pair */
            A[0] = A[4] + 1e-9, A[1] = A[3] = 0.0;
        lce_director_solve(A, prev, n);
        ENSURE_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-12);
        for (a = 0; a <= 400; a++) {
            double th = PI * a / 400.0;
            for (b = 0; b < 800; b++) {
                double ph = 2.0 * PI * b / 800.0, u[3], q = 0.0;
                u[0] = sin(th) * cos(ph);
                u[1] = sin(th) * sin(ph);
                u[2] = cos(th);
                for (i = 0; i < 3; i++)
                    for (j = 0; j < 3; j++)
                        q += u[i] * A[3 * i + j] * u[j];
                if (q > best)
                    best = q;
            }
        }
        val = 0.0;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                val += n[i] * A[3 * i + j] * n[j];
        /* the exact maximum is >= the grid's, and the grid (spacing
         * ~0.008 rad) is within ~1e-4 |A| of it */
        ENSURE(val >= best - 1e-12);
        ENSURE(val <= best + 2e-4 * 3.0);
    }
}

/* Exactly degenerate: director at 90 degrees to a stretch that balances the
 * memory term; the solver keeps the previous director's projection. */
static void test_director_degenerate(void)
{
    double A[9] = {2, 0, 0, 0, 2, 0, 0, 0, -1}, n[3];
    double prev[3] = {0.6, 0.8, 0.0}, prev2[3] = {0.0, 0.0, 1.0};
    lce_director_solve(A, prev, n);
    ENSURE_NEAR(n[0], 0.6, 1e-12);
    ENSURE_NEAR(n[1], 0.8, 1e-12);
    ENSURE_NEAR(n[2], 0.0, 1e-12);
    /* prev along the lowest eigenvector: any unit vector in the top plane */
    lce_director_solve(A, prev2, n);
    ENSURE_NEAR(n[2], 0.0, 1e-12);
    ENSURE_NEAR(n[0] * n[0] + n[1] * n[1], 1.0, 1e-12);
}

/* Closed-form eigenvalues against the invariants. */
static void test_eigenvalues(void)
{
    double A[9] = {4, 1, -2, 1, 3, 0.5, -2, 0.5, 1}, l[3], det;
    lce_sym3_eigenvalues(A, l);
    det = lce_mat3_det(A);
    ENSURE_NEAR(l[0] + l[1] + l[2], 8.0, 1e-12);
    ENSURE_NEAR(l[0] * l[1] * l[2], det, 1e-11);
    ENSURE(l[0] >= l[1] && l[1] >= l[2]);
}

/* ---- element kernel --------------------------------------------------- */

/* Stress equals dW/dE: finite differences of the energy density. */
static void test_stress_is_energy_derivative(void)
{
    lce_mat m;
    double F[9] = {1.1, 0.05, -0.02, 0.03, 0.95, 0.04, -0.01, 0.02, 1.02};
    double n[3] = {0.28, 0.96, 0.0}, n0[3] = {0, 1, 0};
    int mode;
    for (mode = 0; mode < 2; mode++) {
        double E[9], S[9];
        int k;
        m.lambda = 2.8e7 - 2.0 * 5.7e5 / 3.0;
        m.mu = 5.7e5;
        m.bulk = 2.8e7;
        m.alpha = 5.7e5;
        m.beta = 0.3 * 5.7e5;
        m.S = 0.8;
        m.eta = 0.0;
        m.vol_mode = mode;
        lce_q_tensor(m.S, n0, m.Q0);
        lce_tet_green(F, E);
        lce_tet_elastic(&m, F, E, S);
        lce_tet_nematic(&m, E, n, S);
        /* dW/dF_ij = (F S)_ij */
        for (k = 0; k < 9; k++) {
            double Fp[9], Fm[9], Ep[9], Em[9], Sd[9], wp, wm, P[9], hs = 1e-7;
            memcpy(Fp, F, sizeof Fp);
            memcpy(Fm, F, sizeof Fm);
            Fp[k] += hs;
            Fm[k] -= hs;
            lce_tet_green(Fp, Ep);
            lce_tet_green(Fm, Em);
            wp = lce_tet_elastic(&m, Fp, Ep, Sd) + lce_tet_nematic(&m, Ep, n, Sd);
            wm = lce_tet_elastic(&m, Fm, Em, Sd) + lce_tet_nematic(&m, Em, n, Sd);
            lce_mat3_mul(F, S, P);
            ENSURE_NEAR((wp - wm) / (2 * hs), P[k], 1e-6 * 2.8e7);
        }
    }
}

/* ---- world-level tests ------------------------------------------------ */

/* The element formulation the tests below run with: the paper's plain
 * tet, or, in the *_anp variants registered at the end, the averaged nodal
 * pressure (element = anp, src/anp.c), which must pass the same checks. */
static int test_element = LCE_ELEMENT_PLAIN;

static void params_free(lce_params *p)
{
    lce_params_default(p);
    p->load = LCE_LOAD_NONE;
    p->element = test_element;
}

/* test_NAME_SUFFIX: test_NAME with element = el. */
#define ELEMENT_VARIANT(name, suffix, el)                                  \
    static void test_##name##_##suffix(void)                               \
    {                                                                      \
        test_element = el;                                                 \
        test_##name();                                                     \
        test_element = LCE_ELEMENT_PLAIN;                                  \
    }
/* element = anp; element = anpf (the same as anp where no node is fully
 * driven; the clamped checks are in tests/test_anp.c). */
#define ANP_VARIANT(name) ELEMENT_VARIANT(name, anp, LCE_ELEMENT_ANP)
#define ANPF_VARIANT(name) ELEMENT_VARIANT(name, anpf, LCE_ELEMENT_ANPF)

/* Patch test: any homogeneous deformation of an unstructured mesh gives the
 * exact uniform stress (every element) and zero force on interior nodes. */
static void test_patch(void)
{
    lce_params p;
    lce_diag d;
    double F[9] = {1.08, 0.03, -0.02, 0.01, 0.97, 0.05, 0.02, -0.04, 1.01};
    double c[3] = {1e-5, -2e-5, 3e-6}, fscale, Sref[9], E[9];
    lce_mat m;
    int32_t i, t;
    int k;
    ENSURE(small_box(6, 3, 2) == 0);
    params_free(&p);
    p.eta = 0.0;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    apply_affine(&world, F, c);
    lce_world_forces(&world);
    /* the exact stress from the kernel at this F and the uniform n0 */
    m.lambda = lce_params_lambda(&p);
    m.mu = p.mu;
    m.bulk = p.bulk;
    m.alpha = p.alpha;
    m.beta = p.beta;
    m.S = p.S;
    m.eta = 0.0;
    m.vol_mode = p.vol_mode;
    lce_q_tensor(p.S, world.n0, m.Q0);
    lce_tet_green(F, E);
    lce_tet_elastic(&m, F, E, Sref);
    {
        double n0[3];
        memcpy(n0, world.n0, sizeof n0);
        lce_tet_nematic(&m, E, n0, Sref);
    }
    for (t = 0; t < world.n_tets; t++) {
        lce_tet_fields f;
        lce_world_tet_fields(&world, t, &f);
        for (k = 0; k < 9; k++)
            ENSURE_NEAR(f.Spk[k], Sref[k], PREC(1e-8, 1e-6) * p.bulk);
    }
    fscale = p.mu * 0.05 * (200e-6 / 6) * (200e-6 / 6);
    /* float: stress errors ~1.4 Pa of 1.9e6 (3 ulps), interior forces up
     * to 2.1e-9 N (1e-6 of the stress times a cell's face area, 2e-3 N) */
    for (i = 0; i < world.n_nodes; i++)
        if (!is_boundary_node(i)) {
            ENSURE_NEAR(world.fx[i], 0.0, PREC(1e-9, 1e-5) * fscale * 50);
            ENSURE_NEAR(world.fy[i], 0.0, PREC(1e-9, 1e-5) * fscale * 50);
            ENSURE_NEAR(world.fz[i], 0.0, PREC(1e-9, 1e-5) * fscale * 50);
        }
}

/* Large rigid rotations cost no energy and give no force. */
static void test_rigid_rotation(void)
{
    lce_params p;
    lce_diag d;
    double R[9], c[3] = {3e-4, -1e-4, 2e-4};
    double fscale = 5.7e5 * 1e-2 * 1e-10; /* force of a 1% strain on a cell */
    int32_t i;
    int r;
    ENSURE(small_box(6, 3, 2) == 0);
    params_free(&p);
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    for (r = 0; r < 3; r++) {
        double e;
        rotation(1.0 + r, -2.0, 0.5 * r + 0.3, 0.7 + 1.1 * r, R);
        apply_affine(&world, R, c);
        e = lce_world_forces(&world);
        ENSURE_NEAR(e, 0.0, 1e-12 * 5.7e5 * 1e-12);
        /* float: F = R to ~1e-7, so B E ~ 3 Pa of noise stress and
         * forces up to 3.3e-9 N, 6e-3 of fscale */
        for (i = 0; i < world.n_nodes; i++) {
            ENSURE_NEAR(world.fx[i], 0.0, PREC(1e-8, 2e-2) * fscale);
            ENSURE_NEAR(world.fy[i], 0.0, PREC(1e-8, 2e-2) * fscale);
            ENSURE_NEAR(world.fz[i], 0.0, PREC(1e-8, 2e-2) * fscale);
        }
    }
}

/* Nodal forces are minus the gradient of the total energy with the
 * director relaxed (central differences, director re-relaxed each time). */
static void test_forces_gradient(void)
{
    lce_params p;
    lce_diag d;
    unsigned seed = 99u;
    int32_t i;
    int k;
    ENSURE(small_box(4, 2, 2) == 0);
    params_free(&p);
    p.eta = 0.0;
    p.frank_K = 1e-6;  /* make the neighbour term matter */
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    /* a large stretch past the threshold, with noise */
    for (i = 0; i < world.n_nodes; i++) {
        world.x[i] = (lce_coord)(mesh.x[i] * 1.15 + 2e-6 * lce_test_rand(&seed));
        world.y[i] = (lce_coord)(mesh.y[i] * 0.95 + 0.04 * mesh.x[i] +
                                2e-6 * lce_test_rand(&seed));
        world.z[i] = (lce_coord)(mesh.z[i] + 1e-6 * lce_test_rand(&seed));
    }
    ENSURE_OK(lce_world_relax(&world, 20000, 1e-8, &d));
    lce_world_forces(&world);
    for (k = 0; k < 12; k++) {
        int32_t node = (int32_t)((k * 7919) % world.n_nodes);
        int comp = k % 3;
        lce_coord *xs = comp == 0 ? world.x : comp == 1 ? world.y : world.z;
        double f = comp == 0 ? world.fx[node] : comp == 1 ? world.fy[node]
                                                          : world.fz[node];
        double x0 = xs[node], hs = 1e-11, ep, em;
        static lce_real snx[LCE_MAX_TETS], sny[LCE_MAX_TETS], snz[LCE_MAX_TETS];
        size_t nt = sizeof(lce_real) * (size_t)world.n_tets;
        memcpy(snx, world.nx, nt);
        memcpy(sny, world.ny, nt);
        memcpy(snz, world.nz, nt);
        xs[node] = (lce_coord)(x0 + hs);
        ENSURE_OK(lce_world_relax(&world, 20000, 1e-8, &d));
        ep = lce_world_energy(&world);
        memcpy(world.nx, snx, nt);
        memcpy(world.ny, sny, nt);
        memcpy(world.nz, snz, nt);
        xs[node] = (lce_coord)(x0 - hs);
        ENSURE_OK(lce_world_relax(&world, 20000, 1e-8, &d));
        em = lce_world_energy(&world);
        memcpy(world.nx, snx, nt);
        memcpy(world.ny, sny, nt);
        memcpy(world.nz, snz, nt);
        xs[node] = (lce_coord)x0;
        ENSURE_NEAR(-(ep - em) / (2 * hs), f, 1e-5 * fabs(f) + 1e-9);
    }
}

/* Sets a smooth initial velocity field (a twist plus a squeeze) of about
 * vmax m/s; returns nothing. */
static void initial_velocity(lce_world *w, double vmax)
{
    int32_t i;
    for (i = 0; i < w->n_nodes; i++) {
        double X = mesh.x[i] / 200e-6 - 0.5, Y = mesh.y[i] / 100e-6 - 0.5,
               Z = mesh.z[i] / 50e-6 - 0.5;
        w->vx[i] = (lce_real)(vmax * (0.5 * X * Y + 0.3 * Z));
        w->vy[i] = (lce_real)(vmax * (-0.4 * X + 0.2 * Y * Z + 0.1));
        w->vz[i] = (lce_real)(vmax * (0.3 * X * X - 0.2 * Y));
    }
}

/* 1: energy_error holds the box's end faces (film clamps at speed 0), so
 * that anpf's shares (no volume constraint on a driven node) are in play. */
static int energy_clamped;

/* Largest |E(t) - E(0)| over a run of total time T at step dt. */
static double energy_error(double dt, double T, int frozen, double *escale)
{
    lce_params p;
    lce_diag d;
    lce_obs o;
    double e0, worst = 0.0;
    int64_t s, n;
    int32_t i;
    params_free(&p);
    p.eta = 0.0;
    p.dt = dt;
    if (energy_clamped) {
        p.load = LCE_LOAD_FILM;
        p.speed = 0.0;
    }
    if (frozen)
        p.relax_every = 1 << 30;
    if (lce_world_init(&world, &mesh, &p, &d) != 0) {
        fprintf(stderr, "  init: %s\n", d.msg);
        return -1.0;
    }
    initial_velocity(&world, 0.5);
    for (i = 0; i < world.n_nodes; i++) /* held nodes stay still */
        if (!(world.minv[i] > 0))
            world.vx[i] = world.vy[i] = world.vz[i] = 0;
    lce_world_rebase(&world);
    lce_world_observe(&world, &o);
    e0 = o.e_elastic + o.e_nematic + o.e_frank + o.e_kinetic;
    *escale = e0;
    n = (int64_t)(T / dt + 0.5);
    for (s = 0; s < n; s++) {
        double e;
        if (lce_world_step(&world, 1, &d) != 0) {
            fprintf(stderr, "  step: %s\n", d.msg);
            return -1.0;
        }
        lce_world_observe(&world, &o);
        e = o.e_elastic + o.e_nematic + o.e_frank + o.e_kinetic;
        if (fabs(e - e0) > worst)
            worst = fabs(e - e0);
    }
    return worst;
}

/* Velocity Verlet: energy error O(dt^2) with no damping and the director
 * frozen; with relaxation the energy less what relaxation released stays
 * bounded. */
static void test_energy_conservation(void)
{
    lce_params p;
    lce_diag d;
    double lim, e1, e2, sc;
    ENSURE(small_box(4, 2, 2) == 0);
    params_free(&p);
    p.eta = 0.0;
    if (energy_clamped) { /* the same world energy_error makes */
        p.load = LCE_LOAD_FILM;
        p.speed = 0.0;
    }
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    lim = world.dt_limit;
    e1 = energy_error(0.4 * lim, 400 * 0.4 * lim, 1, &sc);
    e2 = energy_error(0.2 * lim, 400 * 0.4 * lim, 1, &sc);
    ENSURE(e1 > 0.0 && e2 > 0.0);
    ENSURE(e1 < 1e-2 * sc);
    /* halving dt divides the error by ~4 */
    ENSURE(e1 / e2 > 3.0 && e1 / e2 < 5.5);
}

/* The same undamped vibration with the end faces held (the film's clamps
 * at speed 0), for element = anpf, whose volume shares differ from anp's
 * only next to driven nodes (18 of the box's 45 nodes are held): the
 * clamps do no work, so the energy is conserved to O(dt^2) (measured:
 * |dE| 1.6e-3 of E at 0.4 dt_limit, 4.25x less at half the step). */
static void test_energy_conservation_clamped_anpf(void)
{
    test_element = LCE_ELEMENT_ANPF;
    energy_clamped = 1;
    test_energy_conservation();
    energy_clamped = 0;
    test_element = LCE_ELEMENT_PLAIN;
}

/* With relaxation on, the consistent order keeps the total energy drift
 * bounded, far below the energy the relaxation moved at fixed positions
 * (in smooth motion that energy is not lost: src/README.md section 7).  The
 * paper's order (forces with Q held, then relax) dissipates: measured, the
 * loss is twice the relaxation gain (the gain itself plus the work of the
 * stale force over the step), so E + 2 w_relax is conserved. */
static void test_energy_relaxed_bounded(void)
{
    lce_params p;
    lce_diag d;
    lce_obs o;
    int order;
    ENSURE(small_box(4, 2, 2) == 0);
    for (order = 0; order < 2; order++) {
        double e0, worst = 0.0, e = 0.0;
        int s;
        params_free(&p);
        p.eta = 0.0;
        p.relax_order = order;
        ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
        initial_velocity(&world, 2.0);
        lce_world_rebase(&world);
        lce_world_observe(&world, &o);
        e0 = o.e_elastic + o.e_nematic + o.e_frank + o.e_kinetic;
        for (s = 0; s < 40; s++) {
            double bal;
            ENSURE_OK(lce_world_step(&world, 50, &d));
            lce_world_observe(&world, &o);
            e = o.e_elastic + o.e_nematic + o.e_frank + o.e_kinetic;
            bal = e + (order == LCE_RELAX_PAPER ? 2.0 * o.w_relax : 0.0);
            if (fabs(bal - e0) > worst)
                worst = fabs(bal - e0);
        }
        /* relaxation did real work; the balance holds far better */
        ENSURE(o.w_relax > 1e-2 * e0);
        if (order == LCE_RELAX_PAPER)
            ENSURE(e0 - e > 1.5 * o.w_relax);
        ENSURE(worst < 0.1 * o.w_relax);
    }
}

/* Linear and angular momentum are conserved with free boundaries (with
 * damping on: it is frame-indifferent). */
static void test_momentum(void)
{
    lce_params p;
    lce_diag d;
    double P0[3] = {0, 0, 0}, L0[3] = {0, 0, 0}, P1[3] = {0, 0, 0},
           L1[3] = {0, 0, 0}, scaleP = 0.0, scaleL = 0.0;
    int32_t i;
    int pass, k;
    ENSURE(small_box(4, 2, 2) == 0);
    params_free(&p);
    p.eta = 0.05;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    initial_velocity(&world, 1.0);
    lce_world_rebase(&world);
    for (pass = 0; pass < 2; pass++) {
        double *P = pass ? P1 : P0, *L = pass ? L1 : L0;
        if (pass)
            ENSURE_OK(lce_world_step(&world, 500, &d));
        for (i = 0; i < world.n_nodes; i++) {
            double m = 1.0 / (double)world.minv[i];
            double r[3] = {world.x[i], world.y[i], world.z[i]};
            double v[3] = {world.vx[i], world.vy[i], world.vz[i]};
            P[0] += m * v[0];
            P[1] += m * v[1];
            P[2] += m * v[2];
            L[0] += m * (r[1] * v[2] - r[2] * v[1]);
            L[1] += m * (r[2] * v[0] - r[0] * v[2]);
            L[2] += m * (r[0] * v[1] - r[1] * v[0]);
            if (!pass) {
                scaleP += m * sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                scaleL += m * 2e-4 * sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        }
    }
    for (k = 0; k < 3; k++) {
        /* float: forces sum to zero to their rounding, ~1e-7 */
        ENSURE_NEAR(P1[k], P0[k], PREC(1e-10, 1e-5) * scaleP);
        ENSURE_NEAR(L1[k], L0[k], PREC(1e-8, 1e-5) * scaleL);
    }
}

/* A step at 0.9x the stability limit stays stable; 1.5x is refused, and
 * when forced it is caught by the blow-up guard. */
static void test_cfl(void)
{
    lce_params p;
    lce_diag d;
    double lim;
    ENSURE(small_box(4, 2, 2) == 0);
    params_free(&p);
    p.eta = 0.0;
    p.relax_every = 1 << 30;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    lim = world.dt_limit;
    /* the limit is at or below the element-wise bound's 2x (sanity) */
    ENSURE(lim > 0.5 * lce_world_cfl_element(&world, NULL));
    p.dt = 0.9 * lim;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    initial_velocity(&world, 0.5);
    lce_world_rebase(&world);
    ENSURE_OK(lce_world_step(&world, 3000, &d));
    p.dt = 1.5 * lim;
    ENSURE(lce_world_init(&world, &mesh, &p, &d) == LCE_ERR_UNSTABLE);
    ENSURE(strstr(d.msg, "stability limit") != NULL);
    p.allow_unstable = 1;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    initial_velocity(&world, 0.5);
    lce_world_rebase(&world);
    ENSURE(lce_world_step(&world, 3000, &d) == LCE_ERR_UNSTABLE);
    ENSURE(strstr(d.msg, "step") != NULL);
    /* the state was restored to a finite one */
    ENSURE(isfinite(lce_world_energy(&world)));
}

/* The fast fused loop (hotloop.c) computes what the reference kernels
 * compute: one step from the same perturbed, stretched state with all terms
 * on gives the same positions, velocities and directors. */
static lce_world world_ref;

/* svk_pass_inverted (issue 23 item 2).  A box squashed through its
 * thickness, z -> zc + k (z - zc): with k = -0.5 every tet has det F < 0.
 * Default: the first step stops, naming tet 0 (the first in the pass).
 * With the key (SVK): the step goes on, and since the energy depends on F
 * only through C = F^T F, the inverted box moves as the exact mirror image
 * (z -> 2 zc - z) of the one squashed to k = +0.5, forces, director and
 * damping included (to 1e-9 of the box; at -O2 it holds to 1e-12, FMA
 * in the FAST build breaks the mirror symmetry in the last bit); and a
 * box sent through det F = 0 (k = 0.05, moving inwards at up to 5 m/s) comes out on the other side (det F down to
 * -0.82) with its energy conserved (eta 0, 200 steps at cfl 0.05), in
 * both the fast loop and the reference kernels. */
static void squash(lce_world *w, double k, double v0)
{
    int32_t i;
    const double zc = 25e-6;
    for (i = 0; i < w->n_nodes; i++) {
        double z = (double)mesh.z[i] - zc;
        w->z[i] = (lce_coord)(zc + k * z);
        w->vz[i] = (lce_real)(-v0 * z / zc);
    }
}

static void test_svk_pass_inverted(void)
{
    lce_world *const mirror = &world_ref;   /* a world is large: reuse */
    lce_params p;
    lce_diag d;
    lce_obs o;
    int32_t i;
    int ref, s;
    ENSURE(small_box(2, 1, 1) == 0);
    params_free(&p);
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    squash(&world, -0.5, 0.0);
    ENSURE(lce_world_step(&world, 1, &d) == LCE_ERR_UNSTABLE);
    ENSURE(strstr(d.msg, "det F <= 0 in tet 0;") != NULL);
    p.svk_pass_inverted = 1;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    ENSURE_OK(lce_world_init(mirror, &mesh, &p, &d));
    squash(&world, -0.5, 0.0);
    squash(mirror, 0.5, 0.0);
    lce_world_rebase(&world);
    lce_world_rebase(mirror);
    ENSURE_OK(lce_world_step(&world, 200, &d));
    ENSURE_OK(lce_world_step(mirror, 200, &d));
    lce_world_observe(&world, &o);
    ENSURE(o.min_detF < 0);
    for (i = 0; i < world.n_nodes; i++) {
        ENSURE_NEAR(world.x[i], mirror->x[i], PREC(1e-9, 1e-6) * 200e-6);
        ENSURE_NEAR(world.y[i], mirror->y[i], PREC(1e-9, 1e-6) * 200e-6);
        ENSURE_NEAR(world.z[i] - 25e-6, -(mirror->z[i] - 25e-6),
                    PREC(1e-9, 1e-6) * 200e-6);
    }
    /* through det F = 0 and out, energy conserved */
    for (ref = 0; ref < 2; ref++) {
        double e0, worst = 0.0, jmin = 1.0;
        p.eta = 0.0;
        p.cfl_fraction = 0.05;
        p.reference_kernels = ref;
        ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
        squash(&world, 0.05, 5.0);
        lce_world_rebase(&world);
        lce_world_observe(&world, &o);
        e0 = o.e_elastic + o.e_nematic + o.e_frank + o.e_kinetic;
        for (s = 0; s < 200; s++) {
            ENSURE_OK(lce_world_step(&world, 1, &d));
            lce_world_observe(&world, &o);
            if (o.min_detF < jmin)
                jmin = o.min_detF;
            worst = fmax(worst, fabs(o.e_elastic + o.e_nematic + o.e_frank +
                                     o.e_kinetic - e0));
        }
        ENSURE(jmin < -0.2);
        ENSURE(worst < 3e-3 * e0);   /* measured 1.1e-3 at cfl 0.05 */
    }
    /* the J-based volume term is not defined there: refused */
    p.vol_mode = LCE_VOL_J;
    p.reference_kernels = 0;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    squash(&world, -0.5, 0.0);
    ENSURE(lce_world_step(&world, 1, &d) == LCE_ERR_UNSTABLE);
}

/* The same sheared, jittered state with random velocities in world and
 * world_ref. */
static void deform_both(unsigned seed)
{
    int32_t i;
    for (i = 0; i < world.n_nodes; i++) {
        double X = mesh.x[i], Y = mesh.y[i], Z = mesh.z[i];
        world.x[i] = world_ref.x[i] = (lce_coord)(1.12 * X + 0.05 * Y + 1e-6 * lce_test_rand(&seed));
        world.y[i] = world_ref.y[i] = (lce_coord)(0.93 * Y + 0.02 * X + 1e-6 * lce_test_rand(&seed));
        world.z[i] = world_ref.z[i] = (lce_coord)(0.97 * Z + 1e-6 * lce_test_rand(&seed));
        world.vx[i] = world_ref.vx[i] = (lce_real)(0.3 * lce_test_rand(&seed));
        world.vy[i] = world_ref.vy[i] = (lce_real)(0.3 * lce_test_rand(&seed));
        world.vz[i] = world_ref.vz[i] = (lce_real)(0.3 * lce_test_rand(&seed));
    }
}

/* Relaxes a's directors, gives b the same ones, rebases both and checks
 * that their nodal forces agree to tol of the mean nodal force. */
static void share_relaxed(lce_world *a, lce_world *b, double tol)
{
    lce_diag d;
    double fs = 0.0;
    int32_t i, t;
    lce_world_relax(a, 3000, 1e-10, &d);
    for (t = 0; t < a->n_tets; t++) {
        b->nx[t] = a->nx[t];
        b->ny[t] = a->ny[t];
        b->nz[t] = a->nz[t];
    }
    lce_world_rebase(a);
    lce_world_rebase(b);
    for (i = 0; i < a->n_nodes; i++)
        fs += fabs(a->fx[i]) + fabs(a->fy[i]) + fabs(a->fz[i]);
    fs /= a->n_nodes;
    for (i = 0; i < a->n_nodes; i++) {
        ENSURE_NEAR(b->fx[i], a->fx[i], tol * fs);
        ENSURE_NEAR(b->fy[i], a->fy[i], tol * fs);
        ENSURE_NEAR(b->fz[i], a->fz[i], tol * fs);
    }
}

static void hotloop_matches_mode(int vol_mode)
{
    lce_params p;
    lce_diag d;
    unsigned seed = 5u;
    int32_t i, t;
    ENSURE(small_box(6, 3, 2) == 0);
    params_free(&p);
    p.eta = 0.05;
    p.frank_K = 1e-6;
    p.angle_deg = 75.0;
    p.vol_mode = vol_mode;
    p.relax_tol = 1e-9; /* sweep every step to convergence in both paths */
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    p.reference_kernels = 1;
    ENSURE_OK(lce_world_init(&world_ref, &mesh, &p, &d));
    deform_both(seed);
    /* start both from the relaxed director field */
    share_relaxed(&world_ref, &world, PREC(1e-9, 1e-5));
    ENSURE_OK(lce_world_step(&world, 3, &d));
    ENSURE_OK(lce_world_step(&world_ref, 3, &d));
    /* directors agree to the resolution of the relaxation's move rule
     * (moves gaining < 1e-14 |M| are skipped: ~sqrt(1e-14) rad); in float
     * the fast loop's arithmetic against the reference's double: 1.5e-6 */
    for (t = 0; t < world.n_tets; t++) {
        ENSURE_NEAR(world.nx[t], world_ref.nx[t], PREC(1e-6, 1e-5));
        ENSURE_NEAR(world.ny[t], world_ref.ny[t], PREC(1e-6, 1e-5));
        ENSURE_NEAR(world.nz[t], world_ref.nz[t], PREC(1e-6, 1e-5));
    }
    /* float: velocities differ by up to 5e-4 m/s (6e-5 of the largest, 8
     * m/s), set by the directors' 1.5e-6 */
    for (i = 0; i < world.n_nodes; i++) {
        ENSURE_NEAR(world.x[i], world_ref.x[i], PREC(1e-10, 1e-6) * 200e-6);
        ENSURE_NEAR(world.vx[i], world_ref.vx[i],
                    PREC(1e-6, 1e-3) * (1.0 + fabs(world_ref.vx[i])));
        ENSURE_NEAR(world.vy[i], world_ref.vy[i],
                    PREC(1e-6, 1e-3) * (1.0 + fabs(world_ref.vy[i])));
    }
    /* the director moved: the relaxation was exercised */
    ENSURE(fabs(world.nx[0] - cos(75.0 * PI / 180.0)) > 1e-3);
}

static void test_hotloop_matches(void)
{
    int before = lce_test_failures;
    hotloop_matches_mode(LCE_VOL_SVK);
    if (lce_test_failures == before)
        hotloop_matches_mode(LCE_VOL_J);
}

/* The access skeleton of lce bench (skeleton=1) reads what the pass
 * reads: its forces, f_j = G_j (x_j - x_0) + V (v_j - v_0) per component
 * (G_j: row j-1 of Dm^-1) and f_0 = -(f_1 + f_2 + f_3), computed here from
 * the mesh and the world's reference data directly. */
static void test_hotloop_skeleton(void)
{
    static double want[256][3];
    lce_params p;
    lce_diag d;
    int32_t i, t;
    int j, c, part;
    ENSURE(small_box(6, 3, 2) == 0);
    params_free(&p);
    p.threads = 2;   /* the skeleton runs one partition */
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    p.reference_kernels = 1;
    ENSURE_OK(lce_world_init(&world_ref, &mesh, &p, &d));
    ENSURE(world.n_nodes <= 256);
    if (world.n_nodes > 256)
        return;
    /* part 0: positions alone (velocities 0); part 1: velocities alone
     * (positions 0): each term is checked at its own scale */
    for (part = 0; part < 2; part++) {
        double fs = 0.0;
        deform_both(3u + (unsigned)part);
        for (i = 0; i < world.n_nodes; i++) {
            if (part == 0)
                world.vx[i] = world.vy[i] = world.vz[i] = 0;
            else
                world.x[i] = world.y[i] = world.z[i] = 0;
        }
        memset(want, 0, sizeof want[0] * (size_t)world.n_nodes);
        for (t = 0; t < world.n_tets; t++) {
            const int32_t *n = mesh.tet[t];
            const lce_coord *pos[3] = {world.x, world.y, world.z};
            const lce_real *vel[3] = {world.vx, world.vy, world.vz};
            for (c = 0; c < 3; c++) {
                double s0 = 0.0;
                for (j = 1; j < 4; j++) {
                    double f = world.dminv[t][3 * (j - 1) + c] *
                                   (pos[c][n[j]] - pos[c][n[0]]) +
                               world.vol0[t] * (vel[c][n[j]] - vel[c][n[0]]);
                    want[n[j]][c] += f;
                    s0 += f;
                }
                want[n[0]][c] -= s0;
            }
        }
        for (i = 0; i < world.n_nodes; i++)
            fs += fabs(want[i][0]) + fabs(want[i][1]) + fabs(want[i][2]);
        fs /= 3.0 * world.n_nodes;
        ENSURE(fs > 0);
        lce_hotloop_skeleton(&world, 1);
        for (i = 0; i < world.n_nodes; i++) {
            ENSURE_NEAR(world.fx[i], want[i][0], PREC(1e-10, 1e-6) * fs);
            ENSURE_NEAR(world.fy[i], want[i][1], PREC(1e-10, 1e-6) * fs);
            ENSURE_NEAR(world.fz[i], want[i][2], PREC(1e-10, 1e-6) * fs);
        }
    }
    /* it ran one partition; the next pass builds the scene's two again
     * (from the reference state: the skeleton's is meaningless) */
    ENSURE(world.hot_parts == 1);
    for (i = 0; i < world.n_nodes; i++) {
        world.x[i] = (lce_coord)mesh.x[i];
        world.y[i] = (lce_coord)mesh.y[i];
        world.z[i] = (lce_coord)mesh.z[i];
        world.vx[i] = world.vy[i] = world.vz[i] = 0;
    }
    for (t = 0; t < world.n_tets; t++) { /* world_ref's are untouched */
        world.nx[t] = world_ref.nx[t];
        world.ny[t] = world_ref.ny[t];
        world.nz[t] = world_ref.nz[t];
    }
    ENSURE_OK(lce_world_step(&world, 1, &d));
    ENSURE(world.hot_parts == 2);
}

/* The element pass split into partitions (threads = 3, run one after
 * another in this build, in parallel with make OMP=1): a director read
 * across a partition boundary comes from the copy taken at the start of
 * the pass, and each partition sums its own forces.  Against threads = 1
 * the forces differ only by the order of the sums, and after steps the
 * directors by the order of the relaxation. */
static void test_hotloop_threads(void)
{
    lce_params p;
    lce_diag d;
    unsigned seed = 11u;
    int32_t i, t;
    double dn = 0.0, r0, r0_ref;
    ENSURE(small_box(6, 3, 2) == 0);
    params_free(&p);
    p.eta = 0.05;
    p.frank_K = 1e-6;
    p.angle_deg = 75.0;
    p.relax_tol = 1e-9;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    p.threads = 3;
    ENSURE_OK(lce_world_init(&world_ref, &mesh, &p, &d));
    ENSURE(world.hot_parts == 1 && world.n_ghost == 0);
    ENSURE(world_ref.hot_parts == 3 && world_ref.n_ghost > 0);
    /* the partitions are whole blocks covering every tet once */
    ENSURE(world_ref.hot_part_block[0] == 0 &&
           world_ref.hot_part_block[3] == (world_ref.n_tets + 15) / 16);
    deform_both(seed);
    share_relaxed(&world, &world_ref, PREC(1e-12, 1e-6));
    r0 = world.w_relax;
    r0_ref = world_ref.w_relax;
    ENSURE_OK(lce_world_step(&world, 3, &d));
    ENSURE_OK(lce_world_step(&world_ref, 3, &d));
    for (t = 0; t < world.n_tets; t++) {
        double e = fabs(world_ref.nx[t] - world.nx[t]) +
                   fabs(world_ref.ny[t] - world.ny[t]) +
                   fabs(world_ref.nz[t] - world.nz[t]);
        if (e > dn)
            dn = e;
    }
    ENSURE(dn < PREC(1e-6, 1e-5));
    for (i = 0; i < world.n_nodes; i++) {
        /* float: the partitions sum the forces in another order */
        ENSURE_NEAR(world_ref.x[i], world.x[i], PREC(1e-10, 1e-6) * 200e-6);
        ENSURE_NEAR(world_ref.vx[i], world.vx[i],
                    PREC(1e-6, 1e-3) * (1.0 + fabs(world.vx[i])));
    }
    /* the directors moved (the relaxation, and so the ghosts, mattered) */
    ENSURE(fabs(world.nx[0] - cos(75.0 * PI / 180.0)) > 1e-3);
    ENSURE(world.w_relax - r0 > 0.0);
    ENSURE_REL(world_ref.w_relax - r0_ref, world.w_relax - r0, 1e-2);
}

/* More partitions than the ghost capacity holds is a capacity error that
 * names the rebuild (the tiny build has MAX_GHOSTS=4); else it fits. */
static void test_tiny_ghosts(void)
{
    lce_params p;
    lce_diag d;
    int rc;
    ENSURE(lce_test_box(&mesh, 3, 2, 2, 200e-6, 100e-6, 50e-6, 0.25) == 0);
    params_free(&p);
    p.threads = 4;
    rc = lce_world_init(&world, &mesh, &p, &d);
    if (LCE_MAX_GHOSTS < 16) {
        ENSURE(rc == LCE_ERR_CAPACITY);
        ENSURE(strstr(d.msg, "make MAX_GHOSTS=") != NULL);
    } else {
        ENSURE_OK(rc);
        ENSURE(world.hot_parts == 4 && world.n_ghost > 16);
    }
    p.threads = LCE_MAX_THREADS + 1;
    ENSURE(lce_world_init(&world, &mesh, &p, &d) == LCE_ERR_RANGE);
    ENSURE(strstr(d.msg, "MAX_THREADS") != NULL);
}

/* ---- homogeneous oracle ------------------------------------------------ */

static lce_homog_point pts[400];

/* Small strain: the slope of P_xx is Young's modulus 9 B mu / (3B + mu)
 * of the pure elastomer (nematic off), and the lateral stretch gives
 * Poisson's ratio. */
static void test_homog_linear(void)
{
    lce_params p;
    lce_diag d;
    int n;
    double Y, nu;
    lce_params_default(&p);
    p.nematic = 0;
    ENSURE(lce_homog_sweep(&p, 0.001, 0.0005, pts, 400, &n, &d) == 0);
    ENSURE(n == 3);
    Y = 9.0 * p.bulk * p.mu / (3.0 * p.bulk + p.mu);
    nu = (3.0 * p.bulk - 2.0 * p.mu) / (2.0 * (3.0 * p.bulk + p.mu));
    ENSURE_REL(pts[1].stress / 0.0005, Y, 2e-3);
    ENSURE_REL((1.0 - pts[1].F[4]) / 0.0005, nu, 3e-3);
    ENSURE_REL((1.0 - pts[1].F[8]) / 0.0005, nu, 3e-3);
}

/* J and the principal stretches of each point against F itself: J = det F
 * by cofactors (F is not assumed triangular), J = l1 l2 l3, sum l_i^2 =
 * tr F^T F; nematic off at small strain: l1 = 1 + e, l2 = l3 = 1 - nu e.
 * At 90 degrees (S = 1) the path jumps from det F = 0.11 at 34% to the
 * collapsed branch (det F ~ 1e-12 at 35%, shared/NOTES.md: F_yy -> 0):
 * flagged, phi NAN, one stretch 0. */
static void test_homog_stretches_and_collapse(void)
{
    lce_params p;
    lce_diag d;
    int n, k, first = -1;
    double nu;
    lce_params_default(&p);
    p.nematic = 0;
    ENSURE(lce_homog_sweep(&p, 0.002, 0.001, pts, 400, &n, &d) == 0);
    nu = (3.0 * p.bulk - 2.0 * p.mu) / (2.0 * (3.0 * p.bulk + p.mu));
    ENSURE_NEAR(pts[2].stretch[0], 1.002, 1e-12);
    ENSURE_NEAR(pts[2].stretch[1], 1 - nu * 0.002, 2e-5);
    ENSURE_NEAR(pts[2].stretch[2], 1 - nu * 0.002, 2e-5);
    lce_params_default(&p);
    p.angle_deg = 90;
    p.S = 1;
    ENSURE(lce_homog_sweep(&p, 0.4, 0.01, pts, 400, &n, &d) == 0);
    ENSURE(n == 41);
    for (k = 0; k < n; k++) {
        const double *F = pts[k].F, *l = pts[k].stretch;
        double det = F[0] * (F[4] * F[8] - F[5] * F[7]) -
                     F[1] * (F[3] * F[8] - F[5] * F[6]) +
                     F[2] * (F[3] * F[7] - F[4] * F[6]);
        double f2 = 0;
        int i;
        for (i = 0; i < 9; i++)
            f2 += F[i] * F[i];
        ENSURE_NEAR(pts[k].J, det, 1e-12);
        /* the smallest stretch is the square root of C's smallest
         * eigenvalue, resolved to ~sqrt(eps) l0 (1.85e-8 at a collapsed
         * row in the FAST=1 build, where det F is 5.6e-47) */
        ENSURE_NEAR(l[0] * l[1] * l[2], det, 1e-9 + 3e-8 * l[0] * l[0] * l[1]);
        ENSURE_NEAR(l[0] * l[0] + l[1] * l[1] + l[2] * l[2], f2, 1e-9 * f2);
        ENSURE(l[0] >= l[1] - 1e-12 && l[1] >= l[2] - 1e-12 && l[2] >= 0);
        ENSURE(pts[k].collapsed == (det <= LCE_HOMOG_COLLAPSED_J));
        ENSURE(pts[k].collapsed ? isnan(pts[k].phi_deg)
                                : pts[k].phi_deg >= 0);
        if (pts[k].collapsed && first < 0)
            first = k;
    }
    ENSURE(first == 35);   /* 35% strain */
    ENSURE_NEAR(pts[34].J, 0.109, 0.005);
    ENSURE(pts[34].phi_deg > 55);
    ENSURE(pts[first].stretch[2] < 1e-5);
    for (k = first; k < n; k++)
        ENSURE(pts[k].collapsed);
}

/* Strain at which phi first exceeds 1 degree. */
static double threshold(const lce_homog_point *q, int n)
{
    int k;
    for (k = 0; k < n; k++)
        if (q[k].phi_deg > 1.0)
            return q[k].strain;
    return -1.0;
}

/* At 90 degrees the monodomain holds to a threshold, then a soft plateau
 * (slope near beta... far below Young's modulus) with director rotation;
 * at 60 degrees the director rotates from the start. */
static void test_homog_threshold(void)
{
    lce_params p;
    lce_diag d;
    int n, k;
    double e_th, slope_pre, slope_post;
    lce_params_default(&p);
    ENSURE(lce_homog_sweep(&p, 0.2, 0.0025, pts, 400, &n, &d) == 0);
    e_th = threshold(pts, n);
    ENSURE(e_th > 0.05 && e_th < 0.15);
    k = (int)(0.5 * e_th / 0.0025);
    slope_pre = (pts[k + 1].stress - pts[k].stress) / 0.0025;
    k = n - 3;
    slope_post = (pts[k + 1].stress - pts[k].stress) / 0.0025;
    ENSURE(slope_post < 0.2 * slope_pre);
    ENSURE(pts[n - 1].phi_deg > 20.0);
    p.angle_deg = 60.0;
    ENSURE(lce_homog_sweep(&p, 0.1, 0.0025, pts, 400, &n, &d) == 0);
    ENSURE(pts[2].phi_deg > 0.1);  /* rotating at 0.5% strain */
    for (k = 2; k < n; k++)
        ENSURE(pts[k].phi_deg > pts[k - 1].phi_deg);
}

/* The analytic instability bound (NOTES): at zero strain the monodomain is
 * stable iff beta > alpha^2 / (4 mu) (S = 1, incompressible limit); below
 * the bound the director rotates at once at 90 degrees. */
static void test_homog_stability_bound(void)
{
    lce_params p;
    lce_diag d;
    int n;
    lce_params_default(&p);
    p.bulk = 1e3 * p.mu;
    p.beta = 0.2 * p.mu; /* below 0.25 mu */
    ENSURE(lce_homog_sweep(&p, 0.01, 0.0025, pts, 400, &n, &d) == 0);
    ENSURE(pts[1].phi_deg > 5.0);
    p.beta = 0.3 * p.mu;
    ENSURE(lce_homog_sweep(&p, 0.01, 0.0025, pts, 400, &n, &d) == 0);
    ENSURE(pts[n - 1].phi_deg < 1e-3);
}

/* Equibiaxial in-plane stretch (src/README.md section 11b): no torque on
 * an in-plane director at any stretch.  (1) For in-plane n0 at any angle
 * the director stays at n0 and the energy is the same to round-off; with
 * n = n0, Q = Q0 and the stress is St Venant-Kirchhoff's: S_zz = 0 gives
 * E_zz = -2 lambda E / (lambda + 2 mu), P_xx = (1 + e)(lambda (2E + E_zz)
 * + 2 mu E), E = ((1 + e)^2 - 1)/2, up to the collapse E_zz = -1/2
 * (23.3%).  (2) The second variation: at the biaxial F, an in-plane
 * director rotation theta and an in-plane shear E_xy = g change the energy
 * by exactly 2 mu g^2 - 3 S alpha g sin cos + (9/2) S^2 beta sin^2 (W is
 * quadratic in E); no term in E_nn - E_tt, which vanishes -- the
 * uniaxial stretch's torque. */
static void test_homog_biaxial_no_torque(void)
{
    static lce_homog_point ref[32];
    static const double angles[] = {0.0, 17.0, 45.0, 90.0, 137.0};
    lce_params p;
    lce_diag d;
    int n, nr, a, k;
    double lam_l;
    lce_params_default(&p);
    lam_l = p.bulk - 2.0 * p.mu / 3.0;
    p.angle_deg = 0.0;
    ENSURE(lce_homog_sweep_load(&p, LCE_HOMOG_BIAXIAL, 0.22, 0.02, ref, 32,
                                &nr, &d) == 0);
    ENSURE(nr == 12);
    for (k = 0; k < nr; k++) {
        double lam = 1.0 + ref[k].strain, E = 0.5 * (lam * lam - 1.0);
        double Ez = -2.0 * lam_l * E / (lam_l + 2.0 * p.mu);
        double P = lam * (lam_l * (2.0 * E + Ez) + 2.0 * p.mu * E);
        ENSURE(!ref[k].collapsed);
        ENSURE_NEAR(ref[k].stress, P, 1e-7 * p.mu);
        ENSURE_NEAR(ref[k].F[8], sqrt(1.0 + 2.0 * Ez), 1e-9);
        ENSURE_NEAR(ref[k].F[2], 0.0, 1e-12);
        ENSURE_NEAR(ref[k].F[5], 0.0, 1e-12);
    }
    for (a = 0; a < 5; a++) {
        p.angle_deg = angles[a];
        ENSURE(lce_homog_sweep_load(&p, LCE_HOMOG_BIAXIAL, 0.22, 0.02, pts,
                                    400, &n, &d) == 0);
        ENSURE(n == nr);
        for (k = 0; k < n; k++) {
            ENSURE(pts[k].phi_deg < 1e-6);
            ENSURE_NEAR(pts[k].energy, ref[k].energy,
                        1e-12 * (fabs(ref[k].energy) + p.mu * 1e-3));
            ENSURE_NEAR(pts[k].stress, ref[k].stress, 1e-8 * p.mu);
        }
    }
    /* (2) at 6% and 20%, n0 = x */
    p.angle_deg = 0.0;
    for (k = 3; k < nr; k += 7) {
        const double *F = ref[k].F;
        double lam = F[0], W0 = lce_homog_energy(&p, F, ref[k].n);
        int i, j;
        for (i = 1; i <= 3; i++)
            for (j = -2; j <= 2; j++) {
                double th = 0.3 * i, g = 0.02 * j, s = sin(th), c = cos(th);
                double b = 2.0 * g / lam, Fs[9], nt[3], dW;
                memcpy(Fs, F, sizeof Fs);
                Fs[1] = b;                  /* C_xy = 2 g, C_yy kept */
                Fs[4] = sqrt(lam * lam - b * b);
                nt[0] = c;
                nt[1] = s;
                nt[2] = 0.0;
                dW = 2.0 * p.mu * g * g - 3.0 * p.S * p.alpha * g * s * c +
                     4.5 * p.S * p.S * p.beta * s * s;
                ENSURE_NEAR(lce_homog_energy(&p, Fs, nt) - W0, dW,
                            1e-9 * p.mu);
            }
    }
}

/* Homogeneous oracle's strain and sin^2 phi at engineering stress P
 * (linear interpolation in the sweep). */
static void homog_at_stress(const lce_homog_point *q, int n, double P,
                            double *e, double *s2)
{
    int j;
    *e = *s2 = -1.0;
    for (j = 1; j < n; j++)
        if (q[j].stress >= P) {
            double f = (P - q[j - 1].stress) / (q[j].stress - q[j - 1].stress);
            double ph = (q[j - 1].phi_deg + f * (q[j].phi_deg - q[j - 1].phi_deg)) *
                        PI / 180.0;
            *e = q[j - 1].strain + f * (q[j].strain - q[j - 1].strain);
            *s2 = sin(ph) * sin(ph);
            return;
        }
}

/* Steps a force-controlled world until the applied traction reaches P. */
static int step_to_stress(lce_world *w, double P, lce_diag *d)
{
    while (w->p.stress_rate * w->t < P) {
        int rc = lce_world_step(w, 10, d);
        if (rc)
            return rc;
    }
    return 0;
}

/* The FE response of a uniformly stretched sample agrees with the oracle.
 * Force control (load = traction on the end faces, lateral faces free)
 * admits exactly the oracle's homogeneous states (free shear), so the FE
 * must follow its curve: at 60 degrees smooth rotation from the start, at
 * 90 degrees no rotation until the threshold, then the soft plateau.  The
 * exact 90 degree state is a symmetric saddle beyond the threshold that a
 * homogeneous FE state never leaves (no seed); 89.9 degrees is the
 * imperfect bifurcation, the same in both. */
static void test_fe_matches_homog(void)
{
    lce_params p;
    lce_diag d;
    lce_obs o;
    double e, s2, P;
    int n;
    static const double P60[2] = {50e3, 100e3};
    int k;
    ENSURE(lce_test_box(&mesh, 8, 2, 2, 400e-6, 100e-6, 50e-6, 0.25) == 0);
    /* 60 degrees */
    params_free(&p);
    p.load = LCE_LOAD_TRACTION;
    p.stress_rate = 1e8;
    p.angle_deg = 60.0;
    ENSURE(lce_homog_sweep(&p, 0.3, 0.0025, pts, 400, &n, &d) == 0);
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    for (k = 0; k < 2; k++) {
        ENSURE_OK(step_to_stress(&world, P60[k], &d));
        lce_world_observe(&world, &o);
        homog_at_stress(pts, n, o.stress, &e, &s2);
        ENSURE_REL(o.strain, e, 0.02);
        ENSURE_REL(o.sin2phi, s2, 0.03);
        ENSURE(o.sin2phi > 0.02);
    }
    /* 89.9 degrees: the threshold and the plateau */
    p.angle_deg = 89.9;
    p.stress_rate = 5e7; /* slower: the instability needs time to grow */
    ENSURE(lce_homog_sweep(&p, 0.3, 0.0025, pts, 400, &n, &d) == 0);
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    ENSURE_OK(step_to_stress(&world, 100e3, &d));
    lce_world_observe(&world, &o);
    homog_at_stress(pts, n, o.stress, &e, &s2);
    ENSURE_REL(o.strain, e, 0.005);
    ENSURE(o.sin2phi < 1e-3);
    /* onset: the traction at which <sin^2 phi> passes 0.05 */
    for (P = 150e3; P < 230e3; P += 2e3) {
        ENSURE_OK(step_to_stress(&world, P, &d));
        lce_world_observe(&world, &o);
        if (o.sin2phi > 0.05)
            break;
    }
    {
        double Ph = 0.0;
        int j;
        for (j = 0; j < n; j++)
            if (pow(sin(pts[j].phi_deg * PI / 180.0), 2) > 0.05) {
                Ph = pts[j].stress;
                break;
            }
        ENSURE(Ph > 0.0);
        ENSURE_REL(o.stress, Ph, 0.05);
    }
    /* on the plateau: a large strain at little extra stress */
    ENSURE_OK(step_to_stress(&world, 215e3, &d));
    lce_world_observe(&world, &o);
    homog_at_stress(pts, n, o.stress, &e, &s2);
    ENSURE(o.strain > 0.15);
    ENSURE_REL(o.strain, e, 0.1);
}

/* Frank energy of the twist-free bend/splay field n = (cos qx, sin qx, 0)
 * on a jittered box of nx cells along x, with the given neighbour form. */
static double frank_of_field(int nx, int mode, double q, double *vol)
{
    lce_params p;
    lce_diag d;
    lce_obs o;
    int32_t t;
    if (lce_test_box(&mesh, nx, nx / 2, nx / 4, 200e-6, 100e-6, 50e-6, 0.2) != 0)
        return -1.0;
    params_free(&p);
    p.frank_mode = mode;
    p.frank_K = 1e-7;
    p.gamma_pair = 1e-13;
    if (lce_world_init(&world, &mesh, &p, &d) != 0)
        return -1.0;
    *vol = 0.0;
    for (t = 0; t < world.n_tets; t++) {
        double cx = 0.0;
        int a;
        for (a = 0; a < 4; a++)
            cx += 0.25 * mesh.x[mesh.tet[t][a]];
        world.nx[t] = (lce_real)cos(q * cx);
        world.ny[t] = (lce_real)sin(q * cx);
        world.nz[t] = 0;
        *vol += world.vol0[t];
    }
    lce_world_observe(&world, &o);
    return o.e_frank;
}

/* The default neighbour term (face area / centroid distance weights)
 * converges under self-similar refinement (8, 16, 32 cells along x); the
 * paper's constant-per-pair form does not (its energy grows ~1/h).  The
 * limit is not exactly the continuum (K/2) q^2 V: a two-point difference
 * across faces is consistent only where centroid links are normal to the
 * faces, and on this jittered Kuhn mesh it converges to ~1.15 of it
 * (measured; src/README.md section 5).  The O(h) part is the missing half
 * cells at the boundary. */
static void test_frank_converges(void)
{
    double q = 2.0 * PI / 200e-6 * 0.5; /* half a turn over the box */
    double v1, v2, v3, r1, r2, r3, lim, p1, p2, p3, pv;
    r1 = frank_of_field(8, LCE_FRANK_AREA, q, &v1) / (0.5e-7 * q * q * v1);
    r2 = frank_of_field(16, LCE_FRANK_AREA, q, &v2) / (0.5e-7 * q * q * v2);
    r3 = frank_of_field(32, LCE_FRANK_AREA, q, &v3) / (0.5e-7 * q * q * v3);
    ENSURE(r1 > 0.0 && r2 > 0.0 && r3 > 0.0);
    /* successive changes shrink at least ~linearly in h */
    ENSURE(fabs(r3 - r2) < 0.7 * fabs(r2 - r1));
    /* Richardson limit (first order) within 25% of the continuum */
    lim = r3 + (r3 - r2);
    ENSURE(fabs(lim - 1.0) < 0.25);
    p1 = frank_of_field(8, LCE_FRANK_PAIR, q, &pv);
    p2 = frank_of_field(16, LCE_FRANK_PAIR, q, &pv);
    p3 = frank_of_field(32, LCE_FRANK_PAIR, q, &pv);
    /* constant per pair: doubling the resolution multiplies it by ~2 */
    ENSURE(p2 / p1 > 1.6 && p3 / p2 > 1.6);
}

/* ---- quasi-static solver (solver = fire) -------------------------------- */

/* Stress of the oracle curve at strain e (linear interpolation). */
static double homog_stress_at(const lce_homog_point *q, int n, double e)
{
    int j;
    for (j = 0; j + 1 < n; j++)
        if (q[j + 1].strain >= e)
            return q[j].stress + (q[j + 1].stress - q[j].stress) *
                                     (e - q[j].strain) /
                                     (q[j + 1].strain - q[j].strain);
    return NAN;
}

/* Largest force on a free degree of freedom (a roller: y, z), computed
 * here from the world's forces, N. */
static double free_force_max(const lce_world *w)
{
    double r = 0.0;
    int32_t i;
    for (i = 0; i < w->n_nodes; i++) {
        if (!(w->minv[i] > 0))
            continue;
        if (w->drive[i] == LCE_NODE_FREE && fabs((double)w->fx[i]) > r)
            r = fabs((double)w->fx[i]);
        if (fabs((double)w->fy[i]) > r)
            r = fabs((double)w->fy[i]);
        if (fabs((double)w->fz[i]) > r)
            r = fabs((double)w->fz[i]);
    }
    return r;
}

/* With rollers at both ends (free to slide across the pull) the film's
 * equilibrium is the homogeneous uniaxial state, so each balanced
 * increment must give the oracle's stress at its strain: director along
 * the pull (0 deg: no rotation, the coupling and memory terms load the
 * stress) and across it below the threshold (90 deg), and the pure
 * elastomer.  Each increment ends at rest with every free nodal force,
 * recomputed here, below the balance tolerance. */
static void test_qs_matches_homog(void)
{
    static const double ang[3] = {0.0, 90.0, 90.0};
    static const int nem[3] = {1, 1, 0};
    lce_params p;
    lce_diag d;
    lce_obs o;
    int c, k, n;
    ENSURE(lce_test_box(&mesh, 8, 2, 2, 400e-6, 100e-6, 50e-6, 0.25) == 0);
    for (c = 0; c < 3; c++) {
        lce_qs_info info;
        params_free(&p);
        p.load = LCE_LOAD_FILM;
        p.roller = 1;
        p.angle_deg = ang[c];
        p.nematic = nem[c];
        p.solver = LCE_SOLVER_FIRE;
        /* float: the force floor (lce_qs_force_floor) is ~6e-6 mu a^2 */
        p.qs_tol = PREC(1e-6, 3e-5);
        p.relax_tol = 1e-6;
        ENSURE(lce_homog_sweep(&p, 0.07, 0.0025, pts, 400, &n, &d) == 0);
        ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
        for (k = 1; k <= 6; k++) {
            double s_h;
            ENSURE_OK(lce_qs_increment(&world, 0.01, &info, &d));
            ENSURE(info.converged);
            lce_world_observe(&world, &o);
            ENSURE_NEAR(o.strain, 0.01 * k, 1e-12);
            s_h = homog_stress_at(pts, n, o.strain);
            ENSURE_REL(o.stress, s_h, 2e-4);
            ENSURE(o.e_kinetic < 1e-4 * o.e_elastic); /* the rate, slow */
        }
        /* the forces at rest (the velocities hold the quasi-static rate,
         * which the viscous term would see) */
        for (k = 0; k < world.n_nodes; k++)
            world.vx[k] = world.vy[k] = world.vz[k] = 0;
        (void)lce_world_forces(&world);
        ENSURE(free_force_max(&world) < lce_qs_force_tol(&world));
        ENSURE(world.qs_iters > 6 && world.qs_unconverged == 0);
        /* the round-off floor of the balance is far below this test's
         * tolerance in double (~B eps |x| a against qs_tol mu a^2) */
        if (sizeof(lce_real) == 8)
            ENSURE(lce_qs_force_floor(&world) < 1e-3 * lce_qs_force_tol(&world));
        if (c == 0) { /* the director along the pull stays there (float:
                         up to 5.1e-8 measured, an angle of 2e-4 rad, below
                         float's director resolution of 3.5e-4 rad,
                         hotloop.c; FIRE's path decides where in that
                         noise: the plain element 2.3e-9 since the cap
                         rule counts restarts near the cap) */
            ENSURE(o.sin2phi < PREC(1e-9, 2e-7));
        }
    }
}

/* Fully clamped film (inhomogeneous: the clamps stop the lateral
 * contraction at the ends): a slow dynamic pull (strain rate 125 /s, the
 * waves cross the film in ~2 us) passes through near-equilibrium states,
 * so its stress must agree with the quasi-static curve; the clamp work of
 * the increments (trapezoid rule on the reaction) must equal the stored
 * energy: the path of minima of the relaxed energy is conservative. */
static void test_qs_matches_dynamic(void)
{
    lce_params p;
    lce_diag d;
    lce_obs o;
    double s_qs[3], e_at[3] = {0.01, 0.02, 0.03};
    int k;
    ENSURE(lce_test_box(&mesh, 8, 2, 2, 400e-6, 100e-6, 50e-6, 0.25) == 0);
    params_free(&p);
    p.load = LCE_LOAD_FILM;
    p.speed = 0.05;
    p.solver = LCE_SOLVER_FIRE;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    for (k = 0; k < 3; k++) {
        lce_qs_info info;
        ENSURE_OK(lce_qs_increment(&world, 0.01, &info, &d));
        ENSURE(info.converged);
        lce_world_observe(&world, &o);
        s_qs[k] = o.stress;
    }
    ENSURE(s_qs[0] > 1e3 && s_qs[1] > s_qs[0] && s_qs[2] > s_qs[1]);
    ENSURE_REL(o.e_elastic + o.e_nematic + o.e_frank, world.w_clamp, 0.005);
    p.solver = LCE_SOLVER_DYNAMIC;
    p.eta = 0.05; /* viscous stress ~3 eta 125/s ~ 0.1% of the stress */
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    for (k = 0; k < 3; k++) {
        int64_t j;
        double sum = 0.0;
        int cnt = 0;
        /* the stress averaged over +-0.1% strain around e (the ramp leaves
         * a small oscillation) */
        for (j = 0; j < 1000000 && lce_world_strain(&world) < e_at[k] + 1e-3;
             j++) {
            ENSURE_OK(lce_world_step(&world, 1, &d));
            if (lce_world_strain(&world) > e_at[k] - 1e-3) {
                lce_world_observe(&world, &o);
                sum += o.stress;
                cnt++;
            }
        }
        ENSURE(cnt > 10);
        ENSURE_REL(sum / cnt, s_qs[k], 0.003);
    }
}

/* solver = fire needs driven nodes to impose the strain; bad settings are
 * range errors that name the key; an inverted element stops the increment
 * with the state as it was before it. */
static void test_qs_refuses(void)
{
    lce_params p;
    lce_diag d;
    lce_qs_info info;
    static lce_coord x0[LCE_MAX_NODES];
    int32_t i, c = -1;
    ENSURE(lce_test_box(&mesh, 3, 2, 2, 200e-6, 100e-6, 50e-6, 0.25) == 0);
    params_free(&p);
    p.solver = LCE_SOLVER_FIRE;
    ENSURE(lce_world_init(&world, &mesh, &p, &d) == LCE_ERR_RANGE);
    ENSURE(strstr(d.msg, "solver = fire needs load = film or disk") != NULL);
    p.load = LCE_LOAD_FILM;
    p.qs_tol = 0.0;
    ENSURE(lce_world_init(&world, &mesh, &p, &d) == LCE_ERR_RANGE);
    ENSURE(strstr(d.msg, "qs_tol") != NULL);
    p.qs_tol = 1e-4;
    p.qs_branch = 1; /* branch switching needs L-BFGS's factor */
    ENSURE(lce_world_init(&world, &mesh, &p, &d) == LCE_ERR_RANGE);
    ENSURE(strstr(d.msg, "qs_branch = mode needs solver = lbfgs") != NULL);
    p.qs_branch = 0;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    for (i = 0; i < world.n_nodes && c < 0; i++)
        if (world.drive[i] == LCE_NODE_FREE && mesh.x[i] > 50e-6 &&
            mesh.x[i] < 150e-6 && mesh.y[i] > 0 && mesh.y[i] < 100e-6 &&
            mesh.z[i] > 0 && mesh.z[i] < 50e-6)
            c = i; /* an interior node */
    ENSURE(c >= 0);
    world.x[c] += (lce_coord)150e-6; /* through its neighbours */
    for (i = 0; i < world.n_nodes; i++)
        x0[i] = world.x[i];
    ENSURE(lce_qs_increment(&world, 0.01, &info, &d) == LCE_ERR_UNSTABLE);
    ENSURE(strstr(d.msg, "solver fire: increment 1 (strain 0 -> 0.01): det F "
                         "<= 0 in tet") != NULL);
    ENSURE(strstr(d.msg, "even in parts of 1/64; state restored to strain 0 ")
           != NULL);
    ENSURE(world.qs_cuts == 6);
    ENSURE(strstr(d.msg, "try a smaller qs_strain_step") != NULL);
    ENSURE(world.step == 0 && lce_world_strain(&world) == 0.0);
    for (i = 0; i < world.n_nodes; i++)
        ENSURE(world.x[i] == x0[i]);
}

/* solver = lbfgs against FIRE on film_coarse at 90 degrees (clamped,
 * vol_mode = j, 1% increments to 10%, through the stripe threshold at
 * ~8-10%), both balanced to qs_tol = 1e-6.  Below the threshold the
 * balanced state is unique: the energies agree to 1e-6 (measured 3e-7:
 * FIRE's own residual; L-BFGS at 1e-5 and 1e-6 agree to 2e-9) and the
 * stresses to 1e-4 (measured <= 1e-5).  Past it several stripe states are
 * minima: L-BFGS's energy must be no higher than FIRE's at every strain,
 * within 1e-8 of it (30x the two tolerances' measured energy change,
 * <= 3e-10: a balanced state's energy error is second order in its
 * residual), and the director must rotate at the same increment (first
 * <sin^2 phi> > 0.05: no stall on the saddle) and by the same amount to
 * 1e-3 (measured 1e-6).  L-BFGS must take under a fifth of FIRE's force
 * evaluations (measured 1/30: the rest-state stiffness preconditioner).
 * Double only: in float the balance floor is above 1e-6 (BENCH.md). */
static void test_qs_lbfgs_matches_fire(void)
{
    static double e_f[10], s_f[10], q_f[10];
    lce_params p;
    lce_diag d;
    lce_obs o;
    int64_t it_fire = 0;
    int solver, k, th[2] = {-1, -1};
    if (sizeof(lce_real) != 8)
        return;
    world.lbfgs = lce_cli_lbfgs();
    ENSURE_OK(lce_mesh_read(&mesh, "meshes/film_coarse.lcem", &d));
    for (solver = 0; solver < 2; solver++) {
        lce_params_default(&p);
        p.load = LCE_LOAD_FILM;
        p.angle_deg = 90.0;
        p.vol_mode = LCE_VOL_J;
        p.speed = 0.2;
        p.solver = solver == 0 ? LCE_SOLVER_FIRE : LCE_SOLVER_LBFGS;
        p.qs_tol = 1e-6;
        ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
        for (k = 0; k < 10; k++) {
            lce_qs_info info;
            double e;
            ENSURE_OK(lce_qs_increment(&world, 0.01, &info, &d));
            ENSURE(info.converged && info.residual < info.force_tol);
            ENSURE(free_force_max(&world) < lce_qs_force_tol(&world));
            lce_world_observe(&world, &o);
            e = o.e_elastic + o.e_nematic + o.e_frank;
            if (o.sin2phi > 0.05 && th[solver] < 0)
                th[solver] = k;
            if (solver == 0) {
                e_f[k] = e, s_f[k] = o.stress, q_f[k] = o.sin2phi;
                continue;
            }
            if (k < 6) { /* below the threshold: one state */
                ENSURE_REL(e, e_f[k], 1e-6);
                ENSURE_REL(o.stress, s_f[k], 1e-4);
            }
            ENSURE(e <= e_f[k] * (1.0 + 1e-8));
            ENSURE_NEAR(o.sin2phi, q_f[k], 1e-3);
        }
        if (solver == 0)
            it_fire = world.qs_iters;
        ENSURE(world.qs_unconverged == 0);
    }
    ENSURE(th[0] >= 7 && th[1] == th[0]); /* rotated past 8% strain */
    ENSURE(world.qs_iters * 5 < it_fire);
}

/* The tangent preconditioner (lbfgs_tangent, lbfgs.c tangent_rows) on a
 * jittered box (free, every node) at the homogeneous deformation F, the
 * director relaxed exactly (no neighbour term): |K v - K_fd v| / |K_fd v|
 * for a pseudo-random v, K_fd v = -(f(x + h v) - f(x - h v)) / (2 h) with
 * the director relaxed at both points (so the director's response is in
 * it); *vkv_min: the least v.K.v / |v|^2 over 8 random v, N/m. */
static double tangent_fd_error(lce_params *p, const double F[9], double *vkv_min)
{
    static double x0[3 * LCE_MAX_NODES], v[3 * LCE_MAX_NODES], kv[3 * LCE_MAX_NODES],
        fp[3 * LCE_MAX_NODES];
    const double h = 1e-9; /* m */
    unsigned seed = 7;
    double num = 0.0, den = 0.0;
    lce_diag d;
    int32_t i, t;
    int a, b, r, c, k, sgn;
    if (lce_test_box(&mesh, 3, 2, 2, 200e-6, 100e-6, 50e-6, 0.25) != 0)
        return -1.0;
    if (lce_world_init(&world, &mesh, p, &d) != LCE_OK)
        return -1.0;
    for (i = 0; i < world.n_nodes; i++) {
        const double X[3] = {mesh.x[i], mesh.y[i], mesh.z[i]};
        for (c = 0; c < 3; c++)
            x0[3 * i + c] = F[3 * c] * X[0] + F[3 * c + 1] * X[1] + F[3 * c + 2] * X[2];
    }
    *vkv_min = HUGE_VAL;
    for (k = 0; k < 9; k++) {
        double vv = 0.0, vkv = 0.0;
        for (i = 0; i < 3 * world.n_nodes; i++) {
            v[i] = lce_test_rand(&seed);
            kv[i] = 0.0;
            vv += v[i] * v[i];
        }
        for (i = 0; i < world.n_nodes; i++) {
            world.x[i] = (lce_coord)x0[3 * i];
            world.y[i] = (lce_coord)x0[3 * i + 1];
            world.z[i] = (lce_coord)x0[3 * i + 2];
        }
        if (lce_world_relax(&world, 100, 1e-14, &d) != LCE_OK)
            return -1.0;
        for (t = 0; t < world.n_tets; t++)
            for (a = 0; a < 4; a++) {
                double blk[4][9];
                const int32_t na = mesh.tet[t][a];
                lce_qs_tangent_rows(&world, t, a, blk);
                for (b = 0; b < 4; b++)
                    for (r = 0; r < 3; r++)
                        for (c = 0; c < 3; c++)
                            kv[3 * na + r] += blk[b][3 * r + c] * v[3 * mesh.tet[t][b] + c];
            }
        for (i = 0; i < 3 * world.n_nodes; i++)
            vkv += v[i] * kv[i];
        if (vkv / vv < *vkv_min)
            *vkv_min = vkv / vv;
        if (k > 0)
            continue;
        for (sgn = 1; sgn >= -1; sgn -= 2) { /* the difference, k = 0 */
            double e_pot, dn;
            for (i = 0; i < world.n_nodes; i++) {
                world.x[i] = (lce_coord)(x0[3 * i] + sgn * h * v[3 * i]);
                world.y[i] = (lce_coord)(x0[3 * i + 1] + sgn * h * v[3 * i + 1]);
                world.z[i] = (lce_coord)(x0[3 * i + 2] + sgn * h * v[3 * i + 2]);
            }
            if (lce_world_relax(&world, 100, 1e-14, &d) != LCE_OK)
            return -1.0;
            (void)lce_world_static_forces(&world, &e_pot, &dn);
            for (i = 0; i < world.n_nodes; i++) {
                const double f[3] = {world.fx[i], world.fy[i], world.fz[i]};
                for (c = 0; c < 3; c++)
                    fp[3 * i + c] = sgn > 0 ? f[c] : -(fp[3 * i + c] - f[c]) / (2.0 * h);
            }
        }
        for (i = 0; i < 3 * world.n_nodes; i++) {
            num += (kv[i] - fp[i]) * (kv[i] - fp[i]);
            den += fp[i] * fp[i];
        }
    }
    return sqrt(num / den);
}

/* The tangent of the relaxed energy (lbfgs_tangent's preconditioner)
 * against differences of the forces.  SVK under tension (the stress
 * positive definite) it is the exact Hessian: the pure elastomer, and
 * with the director's response (the Schur complement; a sheared state)
 * to 1e-6 (measured 1.2e-8 and 1.1e-8, the difference's own error).
 * vol_mode = j takes B (J - 1) d^2J as the volume stress's geometric
 * term, and the neighbour term holds the neighbours: ~0.5% at J - 1 =
 * 0.004 (a film's: the stress over B), bounded by 2%.  And v.K.v > 0 for
 * every random v, at 25% stretch too. */
static void test_qs_tangent_exact(void)
{
    const double Fs[9] = {1.04, 0.012, 0.0, 0.004, 1.02, 0.0, 0.0, 0.0, 1.015};
    const double Fj[9] = {1.04, 0.012, 0.0, 0.004, 0.985, 0.0, 0.0, 0.0, 0.98};
    const double Fb[9] = {1.25, 0.0, 0.0, 0.0, 0.895, 0.0, 0.0, 0.0, 0.895};
    lce_params p;
    double err, vkv;
    if (sizeof(lce_real) != 8)
        return;
    params_free(&p); /* SVK, the pure elastomer: exact */
    p.nematic = 0;
    err = tangent_fd_error(&p, Fs, &vkv);
    ENSURE(err >= 0.0 && err < 1e-6 && vkv > 0.0);
    params_free(&p); /* SVK with the director's response: exact */
    p.frank_mode = LCE_FRANK_OFF;
    p.angle_deg = 90.0;
    err = tangent_fd_error(&p, Fs, &vkv);
    ENSURE(err >= 0.0 && err < 1e-6 && vkv > 0.0);
    p.vol_mode = LCE_VOL_J; /* J - 1 = 0.004: measured 4.9e-3 */
    err = tangent_fd_error(&p, Fj, &vkv);
    ENSURE(err >= 0.0 && err < 2e-2 && vkv > 0.0);
    p.frank_mode = LCE_FRANK_AREA; /* the neighbours held: 5.8e-3 */
    p.frank_K = 1e-4;
    err = tangent_fd_error(&p, Fj, &vkv);
    ENSURE(err >= 0.0 && err < 2e-2 && vkv > 0.0);
    params_free(&p); /* past the threshold: 6.3e-3 */
    p.vol_mode = LCE_VOL_J;
    err = tangent_fd_error(&p, Fb, &vkv);
    ENSURE(err >= 0.0 && err < 2e-2 && vkv > 0.0);
}

/* solver = lbfgs's bounds and preconditioners on a small clamped box:
 * the pure elastomer at 0.2% strain is nearly linear, and with the
 * tangent (there: the rest-state stiffness) factored (its factor fits),
 * or the rest-state stiffness itself (lbfgs_tangent = 0), L-BFGS balances it in
 * a handful of evaluations (the first step is nearly Newton's); on
 * rollers K0 is singular (rigid slides free), the nodal block-Jacobi
 * preconditioner takes over, and the balance is still reached; a bound of
 * 2 evaluations is reported as unconverged (counted in qs_unconverged),
 * with at most one evaluation over it; and load = none is refused. */
static void test_qs_lbfgs_bounds(void)
{
    lce_params p;
    lce_diag d;
    lce_qs_info info;
    ENSURE(lce_test_box(&mesh, 3, 2, 2, 200e-6, 100e-6, 50e-6, 0.25) == 0);
    params_free(&p);
    p.load = LCE_LOAD_FILM;
    p.solver = LCE_SOLVER_LBFGS;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    world.lbfgs = NULL;
    ENSURE(lce_qs_increment(&world, 0.01, &info, &d) == LCE_ERR_RANGE);
    ENSURE(strstr(d.msg, "solver = lbfgs needs work arrays") != NULL);
    world.lbfgs = lce_cli_lbfgs();
    p.load = LCE_LOAD_NONE;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    ENSURE(lce_qs_increment(&world, 0.01, &info, &d) == LCE_ERR_RANGE);
    ENSURE(strstr(d.msg, "solver = lbfgs needs load = film or disk") != NULL);
    p.load = LCE_LOAD_FILM;
    p.nematic = 0;
    p.qs_tol = PREC(1e-6, 3e-5); /* float: the floor is ~6e-6 mu a^2 */
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    ENSURE_OK(lce_qs_increment(&world, 0.002, &info, &d));
    ENSURE(info.converged && free_force_max(&world) < info.force_tol);
    ENSURE(world.lbfgs->factored == 2 && world.qs_tangents == 1 &&
           world.lbfgs->chol.n_blocks <= LCE_CHOL_BLOCKS);
    ENSURE(info.iters <= 6 && info.fallbacks == 0);
    p.lbfgs_tangent = 0; /* the rest-state stiffness: the same here */
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    ENSURE_OK(lce_qs_increment(&world, 0.002, &info, &d));
    ENSURE(info.converged && free_force_max(&world) < info.force_tol);
    ENSURE(world.lbfgs->factored == 1 && world.qs_tangents == 0);
    ENSURE(info.iters <= 6 && info.fallbacks == 0);
    p.lbfgs_tangent = 0.22;
    p.roller = 1;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    ENSURE_OK(lce_qs_increment(&world, 0.002, &info, &d));
    ENSURE(world.lbfgs->factored == -1);
    ENSURE(info.converged && free_force_max(&world) < info.force_tol);
    p.roller = 0;
    p.nematic = 1;
    p.qs_max_iter = 2;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    ENSURE_OK(lce_qs_increment(&world, 0.01, &info, &d));
    ENSURE(!info.converged && info.iters >= 2 && info.iters <= 3);
    ENSURE(info.residual > info.force_tol && world.qs_unconverged == 1);
}
ANP_VARIANT(patch)
ANP_VARIANT(rigid_rotation)
ANP_VARIANT(forces_gradient)
ANP_VARIANT(energy_conservation)
ANP_VARIANT(energy_relaxed_bounded)
ANP_VARIANT(momentum)
ANP_VARIANT(cfl)
ANP_VARIANT(hotloop_matches)
ANP_VARIANT(hotloop_threads)
ANP_VARIANT(fe_matches_homog)
ANP_VARIANT(qs_matches_homog)
ANPF_VARIANT(patch)
ANPF_VARIANT(forces_gradient)
ANPF_VARIANT(fe_matches_homog)
ANPF_VARIANT(qs_matches_homog)

const lce_test_case lce_suite_model[] = {
    {"director_bruteforce", test_director_bruteforce},
    {"director_degenerate", test_director_degenerate},
    {"eigenvalues", test_eigenvalues},
    {"stress_is_energy_derivative", test_stress_is_energy_derivative},
    {"patch", test_patch},
    {"rigid_rotation", test_rigid_rotation},
    {"forces_gradient", test_forces_gradient},
    {"energy_conservation", test_energy_conservation},
    {"energy_relaxed_bounded", test_energy_relaxed_bounded},
    {"momentum", test_momentum},
    {"cfl", test_cfl},
    {"hotloop_matches", test_hotloop_matches},
    {"hotloop_threads", test_hotloop_threads},
    {"hotloop_skeleton", test_hotloop_skeleton},
    {"tiny_ghosts", test_tiny_ghosts},
    {"frank_converges", test_frank_converges},
    {"homog_linear", test_homog_linear},
    {"homog_stretches_and_collapse", test_homog_stretches_and_collapse},
    {"fe_matches_homog", test_fe_matches_homog},
    {"homog_threshold", test_homog_threshold},
    {"homog_stability_bound", test_homog_stability_bound},
    {"homog_biaxial_no_torque", test_homog_biaxial_no_torque},
    {"svk_pass_inverted", test_svk_pass_inverted},
    {"qs_matches_homog", test_qs_matches_homog},
    {"qs_matches_dynamic", test_qs_matches_dynamic},
    {"qs_refuses", test_qs_refuses},
    {"qs_lbfgs_matches_fire", test_qs_lbfgs_matches_fire},
    {"qs_lbfgs_bounds_tiny", test_qs_lbfgs_bounds},
    {"qs_tangent_exact", test_qs_tangent_exact},
    {"patch_anp", test_patch_anp},
    {"rigid_rotation_anp", test_rigid_rotation_anp},
    {"forces_gradient_anp", test_forces_gradient_anp},
    {"energy_conservation_anp", test_energy_conservation_anp},
    {"energy_conservation_clamped_anpf", test_energy_conservation_clamped_anpf},
    {"energy_relaxed_bounded_anp", test_energy_relaxed_bounded_anp},
    {"momentum_anp", test_momentum_anp},
    {"cfl_anp", test_cfl_anp},
    {"hotloop_matches_anp", test_hotloop_matches_anp},
    {"hotloop_threads_anp", test_hotloop_threads_anp},
    {"fe_matches_homog_anp", test_fe_matches_homog_anp},
    {"qs_matches_homog_anp", test_qs_matches_homog_anp},
    {"patch_anpf", test_patch_anpf},
    {"forces_gradient_anpf", test_forces_gradient_anpf},
    {"fe_matches_homog_anpf", test_fe_matches_homog_anpf},
    {"qs_matches_homog_anpf", test_qs_matches_homog_anpf},
    {NULL, NULL}};
