/*
 * mode.c -- the lowest eigenpairs of a balanced state's relaxed-energy
 * Hessian by LOBPCG (include/lce/mode.h; src/README.md section 14).
 *
 * H v is the central difference of the gradient g = -f (free DOFs) of
 * U(x) = min_n U(x, n):
 *     H v ~ (g(x0 + h v) - g(x0 - h v)) / (2 h),
 * each g with the director relaxed exactly (lce_world_relax_exact, to
 * MODE_RELAX_TOL) at its positions, so that the director's response, the
 * neighbour term's included, is in H; h moves the largest node of v by
 * MODE_FD node spacings (truncation ~h^2; the noise, ~3e-7 of |H v|, is
 * the director solve's rounding over h).  The + point's relaxation starts
 * from x0's director, the - point's from its reflection 2 n0 - n+ through
 * it (O(h^2) from its answer): half the sweeps of starting each from the
 * last point (film_thin2c, 1e-3 N, 10.25%: 85 s against 167 s).
 *
 * LOBPCG for the smallest eigenvalue of H v = lambda v (Knyazev, SIAM J.
 * Sci. Comput. 23, 517 (2001), Algorithm 4.1 with one vector): the
 * Rayleigh-Ritz step on span{x, w, p}, w = P^-1 (H x - rho x) the
 * preconditioned residual (P the tangent factor of solver = lbfgs at x0:
 * the director's softening in, the neighbour term out), p the previous
 * step; one H product a step (H x and H p follow as the same
 * combinations).  Each further mode in the complement of those found
 * (deflation: H y = lambda_y y, so H's action there is known).  Started
 * from P^-1 of a fixed pseudo-random vector (smooth: the low modes
 * dominate it), so a run is reproducible.
 */
#include "lce/mode.h"

#include "lce/director.h"
#include "lce/stripes.h"

#include <math.h>
#include <string.h>

#define MODE_FD 1e-4            /* difference step: largest move, node
                                   spacings */
#define MODE_RELAX_TOL 1e-12    /* director relaxation per point, rad */
#define MODE_RELAX_SWEEPS 20000 /* its bound */
#define MODE_STALL 20          /* iterations without a better residual:
                                   the products' noise reached, stop */
#define MODE_RHO_NOISE 1e-6    /* a Ritz value's fall that is progress */
#define MODE_REFRESH 10        /* H x recomputed every this many
                                   iterations: the combinations carry the
                                   products' noise along.  P and its image
                                   are kept: dropping them restarted the
                                   iteration as steepest descent, and on a
                                   rotated film (film_thin2, 1e-4 N, the
                                   lowest lambda 1.2e-3 N/m, 4 stripes at
                                   12%) one vector then needed 74
                                   iterations against 49 (the eigenvalue
                                   the same to 7 digits); a pull's checks
                                   past its switch: tools/BENCH.md "The
                                   checks on the rotated film" */
#define MODE_WARM_MIX 0.3      /* a warm start's share of the random
                                   vector (lce_mode_lowest) */
#define MODE_SENSE_FRAC 0.1     /* pattern: |dphi| above this of its max */
#define MODE_SENSE_TURN 0.5     /* the pattern's director turn, rad */

/* The vectors (3 per node, node order), and each tet's director angle
 * about z at the + point of the last difference. */
static double m_x[3 * LCE_MAX_NODES], m_hx[3 * LCE_MAX_NODES];
static double m_w[3 * LCE_MAX_NODES], m_hw[3 * LCE_MAX_NODES];
static double m_p[3 * LCE_MAX_NODES], m_hp[3 * LCE_MAX_NODES];
static double m_x0[3 * LCE_MAX_NODES], m_gm[3 * LCE_MAX_NODES];
static double m_best[3 * LCE_MAX_NODES];
static double m_phi[LCE_MAX_TETS];
/* The director relaxed exactly at x0 (each difference starts from it),
 * and the relaxation's tolerance, rad. */
static lce_real m_n0[3][LCE_MAX_TETS];
static double m_relax_tol = MODE_RELAX_TOL;

/* The director at x0 (relaxed exactly there) into m_n0. */
static void director_x0_save(lce_world *w)
{
    lce_diag d;
    const size_t nt = sizeof(lce_real) * (size_t)w->n_tets;
    if (w->p.nematic)
        (void)lce_world_relax_exact(w, MODE_RELAX_SWEEPS, m_relax_tol, &d);
    memcpy(m_n0[0], w->nx, nt);
    memcpy(m_n0[1], w->ny, nt);
    memcpy(m_n0[2], w->nz, nt);
}

/* The director set to x0's (s = 1) or to its reflection 2 n0 - n through
 * it (s = -1: the start for the - point of a difference, within O(h^2) of
 * its answer), each tet's normalised. */
static void director_start(lce_world *w, int s)
{
    int32_t t;
    for (t = 0; t < w->n_tets; t++) {
        double n[3], nn;
        int c;
        lce_real *wn[3];
        wn[0] = w->nx, wn[1] = w->ny, wn[2] = w->nz;
        for (c = 0; c < 3; c++)
            n[c] = s > 0 ? (double)m_n0[c][t]
                         : 2.0 * (double)m_n0[c][t] - (double)wn[c][t];
        nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (c = 0; c < 3; c++)
            wn[c][t] = (lce_real)(nn > 0.0 ? n[c] / nn : m_n0[c][t]);
    }
}

static double vdot(const lce_world *w, const double *a, const double *b)
{
    double s = 0.0;
    int32_t k;
    for (k = 0; k < 3 * w->n_nodes; k++)
        s += a[k] * b[k];
    return s;
}

/* The modes found (unit, 3 per node) and their eigenvalues, N/m. */
static double m_y[LCE_MODE_MAX][3 * LCE_MAX_NODES];
static double m_ly[LCE_MODE_MAX];
static int m_ny;

/* v <- v minus its components along the found modes; hv likewise (H y =
 * lambda_y y). */
static void deflate(const lce_world *w, double *v, double *hv)
{
    int j;
    int32_t k;
    for (j = 0; j < m_ny; j++) {
        const double c = vdot(w, m_y[j], v);
        for (k = 0; k < 3 * w->n_nodes; k++) {
            v[k] -= c * m_y[j][k];
            if (hv != NULL)
                hv[k] -= c * m_ly[j] * m_y[j][k];
        }
    }
}

static void vzero_fixed(const lce_world *w, double *v)
{
    int32_t i;
    int c;
    for (i = 0; i < w->n_nodes; i++)
        for (c = 0; c < 3; c++)
            if (!lce_qs_dof_free(w, i, c))
                v[3 * i + c] = 0.0;
}

/* Tet t's body-frame director angle about z from n0, rad. */
static double tet_angle(const lce_world *w, int32_t t)
{
    const double nx = (double)w->nx[t], ny = (double)w->ny[t];
    return atan2(w->n0[0] * ny - w->n0[1] * nx, w->n0[0] * nx + w->n0[1] * ny);
}

/* g <- -f on the free DOFs at x0 + a v, the director relaxed there; with
 * phi set, each tet's director angle into m_phi. */
static void gradient_at(lce_world *w, const double *v, double a, double *g,
                        int phi)
{
    lce_diag d;
    int32_t i;
    lce_qs_move(w, m_x0, v, a);
    /* the reference sweeps to the tolerance, then the forces at that
     * director (lce_world_relax ends with the pass; velocities are 0) */
    if (w->p.nematic)
        (void)lce_world_relax_exact(w, MODE_RELAX_SWEEPS, m_relax_tol, &d);
    else
        (void)lce_world_forces(w);
    (void)lce_qs_gradient(w, g);
    if (phi)
        for (i = 0; i < w->n_tets; i++)
            m_phi[i] = tet_angle(w, i);
}

/* The step for v: MODE_FD node spacings over its largest entry, m. */
static double fd_step(const lce_world *w, const double *v)
{
    double vmax = 0.0;
    int32_t k;
    for (k = 0; k < 3 * w->n_nodes; k++)
        if (fabs(v[k]) > vmax)
            vmax = fabs(v[k]);
    return vmax > 0.0 ? MODE_FD * lce_qs_node_spacing(w) / vmax : 0.0;
}

/* hv <- H v (central difference); with phi, m_phi <- the director angles'
 * difference quotient d phi / d a (rad per unit of v). */
static void hessian_apply(lce_world *w, const double *v, double *hv, int phi)
{
    const double h = fd_step(w, v);
    int32_t k;
    if (!(h > 0.0)) {
        for (k = 0; k < 3 * w->n_nodes; k++)
            hv[k] = 0.0;
        return;
    }
    director_start(w, 1);
    gradient_at(w, v, h, hv, phi);
    director_start(w, -1);
    gradient_at(w, v, -h, m_gm, 0);
    if (phi) {
        int32_t t;
        for (t = 0; t < w->n_tets; t++)
            m_phi[t] = (m_phi[t] - tet_angle(w, t)) / (2.0 * h);
    }
    for (k = 0; k < 3 * w->n_nodes; k++)
        hv[k] = (hv[k] - m_gm[k]) / (2.0 * h);
}

/* The smallest eigenpair of A c = theta B c (m = 2 or 3, symmetric, B
 * positive definite): B = L L^T, C = L^-1 A L^-T, y the eigenvector of
 * C's smallest eigenvalue (the top one of -C, director.h), c = L^-T y.
 * Returns -1 if B is not numerically positive definite. */
static int ritz_smallest(double A[3][3], double B[3][3], int m,
                         double c[3], double *theta)
{
    double L[3][3] = {{0}}, Li[3][3] = {{0}}, C[9], T[3][3], y[3];
    const double prev[3] = {1.0, 0.0, 0.0};
    int i, j, k;
    for (j = 0; j < m; j++) { /* Cholesky */
        double s = B[j][j];
        for (k = 0; k < j; k++)
            s -= L[j][k] * L[j][k];
        if (!(s > 1e-8 * B[j][j]))
            return -1;
        L[j][j] = sqrt(s);
        for (i = j + 1; i < m; i++) {
            double t = B[i][j];
            for (k = 0; k < j; k++)
                t -= L[i][k] * L[j][k];
            L[i][j] = t / L[j][j];
        }
    }
    for (i = 0; i < m; i++) { /* Li = L^-1 (lower) */
        Li[i][i] = 1.0 / L[i][i];
        for (j = 0; j < i; j++) {
            double s = 0.0;
            for (k = j; k < i; k++)
                s -= L[i][k] * Li[k][j];
            Li[i][j] = s / L[i][i];
        }
    }
    for (i = 0; i < m; i++) /* T = Li A */
        for (j = 0; j < m; j++) {
            T[i][j] = 0.0;
            for (k = 0; k < m; k++)
                T[i][j] += Li[i][k] * A[k][j];
        }
    for (i = 0; i < 9; i++)
        C[i] = 0.0;
    for (i = 0; i < m; i++) /* -C = -T Li^T */
        for (j = 0; j < m; j++) {
            double s = 0.0;
            for (k = 0; k < m; k++)
                s += T[i][k] * Li[j][k];
            C[3 * i + j] = -s;
        }
    if (m == 2) /* a third eigenvalue far above the others */
        C[8] = -(fabs(C[0]) + fabs(C[4]) + fabs(C[1]) + 1.0) * 1e3;
    (void)lce_director_solve(C, prev, y);
    *theta = 0.0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            *theta -= y[i] * C[3 * i + j] * y[j];
    for (i = m - 1; i >= 0; i--) { /* c = L^-T y */
        double s = y[i];
        for (k = i + 1; k < m; k++)
            s -= L[k][i] * c[k];
        c[i] = s / L[i][i];
    }
    for (i = m; i < 3; i++)
        c[i] = 0.0;
    return 0;
}

/* v <- v / |v| and hv likewise; returns |v|. */
static double normalise(const lce_world *w, double *v, double *hv)
{
    const double nv = sqrt(vdot(w, v, v));
    int32_t k;
    if (nv > 0.0)
        for (k = 0; k < 3 * w->n_nodes; k++) {
            v[k] /= nv;
            if (hv != NULL)
                hv[k] /= nv;
        }
    return nv;
}

/* The mode's pattern into r: each tet's director turned by
 * MODE_SENSE_TURN with the sign of its rotation in the mode, where that
 * is above MODE_SENSE_FRAC of the largest (else unturned), measured at
 * x0; then the director relaxed at x0 again. */
static int pattern_measure(lce_world *w, lce_mode_one *r, lce_diag *d)
{
    const double a = atan2(w->n0[1], w->n0[0]);
    double pmax = 0.0, vmax = 0.0;
    int32_t t, k;
    int rc;
    hessian_apply(w, m_x, m_hw, 1);
    for (t = 0; t < w->n_tets; t++)
        if (fabs(m_phi[t]) > pmax)
            pmax = fabs(m_phi[t]);
    for (k = 0; k < 3 * w->n_nodes; k++)
        if (fabs(m_x[k]) > vmax)
            vmax = fabs(m_x[k]);
    r->dphi_max = vmax > 0.0 ? pmax / vmax : 0.0;
    lce_qs_move(w, m_x0, m_x, 0.0); /* back to x0 */
    for (t = 0; t < w->n_tets; t++) {
        const double th = fabs(m_phi[t]) > MODE_SENSE_FRAC * pmax
                              ? (m_phi[t] > 0 ? MODE_SENSE_TURN
                                              : -MODE_SENSE_TURN)
                              : 0.0;
        w->nx[t] = (lce_real)cos(a + th);
        w->ny[t] = (lce_real)sin(a + th);
        w->nz[t] = (lce_real)0.0;
    }
    rc = lce_analysis_measure(w, &r->ana, d);
    r->count = (int)r->ana.lines_med;
    r->width_ref = r->ana.width_ref;
    r->width_def = r->ana.width_def;
    for (t = 0; t < w->n_tets; t++) { /* the relaxed director again */
        w->nx[t] = (lce_real)w->n0[0];
        w->ny[t] = (lce_real)w->n0[1];
        w->nz[t] = (lce_real)w->n0[2];
    }
    {
        lce_diag dd;
        (void)lce_world_relax_exact(w, MODE_RELAX_SWEEPS, m_relax_tol, &dd);
    }
    return rc;
}

void lce_mode_hessian(lce_world *w, const double *v, double *hv)
{
    hessian_apply(w, v, hv, 0);
}

const double *lce_mode_vector(int k) { return k >= 0 && k < m_ny ? m_y[k] : NULL; }

/* v <- P^-1 of a fixed pseudo-random vector (stream s, xorshift64*:
 * entries uniform in [-1, 1)), fixed directions 0: a smooth start, the low
 * modes dominating it. */
static void random_start(lce_world *w, uint64_t *s, double *v)
{
    int32_t k;
    for (k = 0; k < 3 * w->n_nodes; k++) {
        *s ^= *s >> 12, *s ^= *s << 25, *s ^= *s >> 27;
        v[k] = (double)((*s * UINT64_C(2685821657736338717)) >> 11) /
                   9007199254740992.0 * 2.0 - 1.0;
    }
    vzero_fixed(w, v);
    lce_qs_lbfgs_precond(w, v);
    vzero_fixed(w, v);
}

/* One eigenpair by LOBPCG in the complement of the modes found (m_y), from
 * start (3 per node) or, if NULL, a pseudo-random start (stream s); into
 * m_x, m_hx.  Returns the Ritz
 * value; *res the residual of a fresh H x, *iters the iterations. */
static double lobpcg(lce_world *w, const lce_mode_opts *o, uint64_t *s,
                     const double *start, double *res, int32_t *iters)
{
    const int32_t n3 = 3 * w->n_nodes;
    double rho, best = HUGE_VAL, best_rho = HUGE_VAL;
    int32_t k, it;
    int have_p = 0, since = 0;
    random_start(w, s, m_x);
    if (start != NULL) { /* a warm start, with some of the smooth random
                            vector: an eigenvector of a higher mode alone
                            would hold LOBPCG there */
        double a = sqrt(vdot(w, start, start));
        (void)normalise(w, m_x, NULL);
        for (k = 0; k < n3; k++)
            m_x[k] = (a > 0.0 ? start[k] / a : 0.0) + MODE_WARM_MIX * m_x[k];
        vzero_fixed(w, m_x);
    }
    deflate(w, m_x, NULL);
    (void)normalise(w, m_x, NULL);
    hessian_apply(w, m_x, m_hx, 0);
    rho = vdot(w, m_x, m_hx);
    for (it = 0; it < o->max_iter; it++) {
        double A[3][3], B[3][3], c[3], theta, xw, rn;
        double *bv[3], *hb[3];
        int m, i, j;
        if (it > 0 && it % MODE_REFRESH == 0) { /* H x afresh, p kept */
            hessian_apply(w, m_x, m_hx, 0);
            rho = vdot(w, m_x, m_hx);
        }
        for (k = 0; k < n3; k++)
            m_w[k] = m_hx[k] - rho * m_x[k];
        rn = sqrt(vdot(w, m_w, m_w)) / fabs(rho);
        /* the best iterate so far: a lower residual, or a Ritz value
         * lower by more than the products' noise (LOBPCG's values fall
         * monotonically while it converges, slowly in a cluster); none in
         * MODE_STALL iterations: the noise is reached */
        if (rn < best || rho < best_rho - MODE_RHO_NOISE * fabs(best_rho)) {
            best = rn, best_rho = rho, since = 0;
            for (k = 0; k < n3; k++)
                m_best[k] = m_x[k];
        } else if (++since > MODE_STALL)
            break;
        if (rn <= o->tol)
            break;
        lce_qs_lbfgs_precond(w, m_w);
        vzero_fixed(w, m_w);
        deflate(w, m_w, NULL);
        xw = vdot(w, m_x, m_w); /* w orthogonal to x: a better Gram */
        for (k = 0; k < n3; k++)
            m_w[k] -= xw * m_x[k];
        (void)normalise(w, m_w, NULL);
        hessian_apply(w, m_w, m_hw, 0);
        bv[0] = m_x, bv[1] = m_w, bv[2] = m_p;
        hb[0] = m_hx, hb[1] = m_hw, hb[2] = m_hp;
        m = have_p ? 3 : 2;
        for (i = 0; i < m; i++) /* Rayleigh-Ritz on span{x, w, p} */
            for (j = 0; j <= i; j++) {
                A[i][j] = A[j][i] = 0.5 * (vdot(w, bv[i], hb[j]) +
                                           vdot(w, bv[j], hb[i]));
                B[i][j] = B[j][i] = vdot(w, bv[i], bv[j]);
            }
        if (ritz_smallest(A, B, m, c, &theta) != 0) {
            if (m == 3 && ritz_smallest(A, B, 2, c, &theta) == 0)
                m = 2; /* p nearly in span{x, w}: dropped */
            else
                break;
        }
        for (k = 0; k < n3; k++) { /* p <- c1 w + c2 p; x <- c0 x + p */
            const double pk = c[1] * m_w[k] + (m == 3 ? c[2] * m_p[k] : 0.0);
            const double hpk =
                c[1] * m_hw[k] + (m == 3 ? c[2] * m_hp[k] : 0.0);
            m_p[k] = pk, m_hp[k] = hpk;
            m_x[k] = c[0] * m_x[k] + pk;
            m_hx[k] = c[0] * m_hx[k] + hpk;
        }
        have_p = normalise(w, m_p, m_hp) > 0.0;
        deflate(w, m_x, m_hx);
        (void)normalise(w, m_x, m_hx);
        rho = vdot(w, m_x, m_hx);
    }
    /* the best iterate, its residual with H x afresh (the combinations
     * carry the differences' noise) */
    for (k = 0; k < n3; k++)
        m_x[k] = m_best[k];
    hessian_apply(w, m_x, m_hx, 0);
    rho = vdot(w, m_x, m_hx);
    for (k = 0; k < n3; k++)
        m_w[k] = m_hx[k] - rho * m_x[k];
    *res = sqrt(vdot(w, m_w, m_w)) / fabs(rho);
    *iters = it;
    return rho;
}

int lce_mode_find(lce_world *w, const lce_mode_opts *o, lce_mode_result *r,
                  lce_diag *d)
{
    lce_stripes_rung rung;
    uint64_t s = UINT64_C(0x9e3779b97f4a7c15);
    int32_t k;
    int j, rc;
    memset(r, 0, sizeof *r);
    rc = lce_stripes_rung_relax(w, &o->seed, &rung, d);
    if (rc != LCE_OK)
        return rc;
    r->balanced = rung.balanced;
    r->energy = rung.energy;
    r->stress = rung.stress;
    r->count = rung.count;
    r->rot_frac = rung.ana.rot_frac;
    for (k = 0; k < w->n_nodes; k++) /* at rest: no viscous force */
        w->vx[k] = w->vy[k] = w->vz[k] = (lce_real)0;
    lce_qs_positions(w, m_x0);
    m_relax_tol = MODE_RELAX_TOL;
    director_x0_save(w);
    rc = lce_qs_lbfgs_refactor(w, d);
    if (rc != LCE_OK)
        return rc;
    m_ny = 0;
    r->n_modes = o->n_modes < LCE_MODE_MAX ? o->n_modes : LCE_MODE_MAX;
    for (j = 0; j < r->n_modes; j++) {
        lce_mode_one *e = &r->mode[j];
        double z2 = 0.0;
        e->lambda = lobpcg(w, o, &s, NULL, &e->residual, &e->iters);
        e->converged = e->residual <= o->tol;
        for (k = 0; k < w->n_nodes; k++)
            z2 += m_x[3 * k + 2] * m_x[3 * k + 2];
        e->out_of_plane = z2; /* m_x is unit */
        for (k = 0; k < 3 * w->n_nodes; k++)
            m_y[m_ny][k] = m_x[k];
        m_ly[m_ny++] = e->lambda;
        rc = pattern_measure(w, e, d);
        if (rc != LCE_OK)
            return rc;
    }
    return LCE_OK;
}

void lce_mode_jacobi(double *a, int n, int ld, double *e, double *v)
{
    int i, j, k, sweep;
#define A_(r, c) a[(r) * ld + (c)]
#define V_(r, c) v[(r) * ld + (c)]
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            V_(i, j) = i == j ? 1.0 : 0.0;
    for (sweep = 0; sweep < 50; sweep++) {
        double off = 0.0, dia = 0.0;
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) {
                if (i == j)
                    dia += A_(i, j) * A_(i, j);
                else
                    off += A_(i, j) * A_(i, j);
            }
        if (off <= 1e-30 * dia)
            break;
        for (i = 0; i < n - 1; i++)
            for (j = i + 1; j < n; j++) {
                double th, t, c, sn;
                if (A_(i, j) == 0.0)
                    continue;
                th = (A_(j, j) - A_(i, i)) / (2.0 * A_(i, j));
                t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                sn = t * c;
                for (k = 0; k < n; k++) {
                    const double ki = A_(k, i), kj = A_(k, j);
                    A_(k, i) = c * ki - sn * kj;
                    A_(k, j) = sn * ki + c * kj;
                }
                for (k = 0; k < n; k++) {
                    const double ik = A_(i, k), jk = A_(j, k);
                    A_(i, k) = c * ik - sn * jk;
                    A_(j, k) = sn * ik + c * jk;
                }
                for (k = 0; k < n; k++) {
                    const double ki = V_(k, i), kj = V_(k, j);
                    V_(k, i) = c * ki - sn * kj;
                    V_(k, j) = sn * ki + c * kj;
                }
            }
    }
    for (i = 0; i < n; i++)
        e[i] = A_(i, i);
    for (i = 0; i < n; i++) /* ascending (selection sort, columns too) */
        for (j = i + 1; j < n; j++)
            if (e[j] < e[i]) {
                double t = e[i];
                e[i] = e[j], e[j] = t;
                for (k = 0; k < n; k++)
                    t = V_(k, i), V_(k, i) = V_(k, j), V_(k, j) = t;
            }
#undef A_
#undef V_
}

/* The basis of the block step: up to 6 vectors and their H images (the
 * mode slots 1..7 are free while lce_mode_lowest runs: m_y[1..6] hold the
 * second column of X, H X, W, H W, P, H P). */
#define B_X2 m_y[1]
#define B_HX2 m_y[2]
#define B_W2 m_y[3]
#define B_HW2 m_y[4]
#define B_P2 m_y[5]
#define B_HP2 m_y[6]

/* Orthonormalises the vectors s[0..m-1] in order (modified Gram-Schmidt,
 * twice), each image hs[] combined the same way (H is linear); a vector
 * left below MODE_GS_DROP of its length is dropped.  Returns the count
 * kept (compacted to the front). */
#define MODE_GS_DROP 1e-6
static int orthonormalise(const lce_world *w, double **s, double **hs, int m)
{
    const int32_t n3 = 3 * w->n_nodes;
    int i, j, pass, kept = 0;
    for (i = 0; i < m; i++) {
        const double n_in = sqrt(vdot(w, s[i], s[i]));
        double nv;
        int32_t k;
        for (pass = 0; pass < 2; pass++)
            for (j = 0; j < kept; j++) {
                const double c = vdot(w, s[j], s[i]);
                for (k = 0; k < n3; k++) {
                    s[i][k] -= c * s[j][k];
                    hs[i][k] -= c * hs[j][k];
                }
            }
        nv = sqrt(vdot(w, s[i], s[i]));
        if (!(nv > MODE_GS_DROP * n_in) || !(nv > 0.0))
            continue;
        for (k = 0; k < n3; k++) {
            s[i][k] /= nv;
            hs[i][k] /= nv;
        }
        if (kept != i) { /* compact: swap the pointers */
            double *t = s[kept], *th = hs[kept];
            s[kept] = s[i], hs[kept] = hs[i];
            s[i] = t, hs[i] = th;
        }
        kept++;
    }
    return kept;
}

/* The two lowest eigenpairs by block LOBPCG (Knyazev 2001, block size 2:
 * Rayleigh-Ritz on span{X, W, P}, 6 vectors orthonormalised, two H
 * products an iteration), from the smooth random vector and its
 * preconditioned image; stops when the lower pair's residual is <= o
 * ->tol, after MODE_STALL iterations without a better one, or at o
 * ->max_iter.  The lower pair into m_x, m_hx (its best iterate, H x
 * afresh), like lobpcg.  A block finds the lowest of two close modes
 * (film_thin2c past its threshold: the stripe mode below a uniform one at
 * +4.8e-3 N/m) where one vector can settle on the upper. */
static double lobpcg2(lce_world *w, const lce_mode_opts *o, uint64_t *s,
                      double *res, int32_t *iters)
{
    const int32_t n3 = 3 * w->n_nodes;
    double *x[2], *hx[2], *wv[2], *hw[2], *pv[2], *hp[2];
    double best = HUGE_VAL, best_rho = HUGE_VAL, rho[2] = {0, 0};
    int32_t k, it;
    int j, have_p = 0, since = 0;
    x[0] = m_x, hx[0] = m_hx, x[1] = B_X2, hx[1] = B_HX2;
    wv[0] = m_w, hw[0] = m_hw, wv[1] = B_W2, hw[1] = B_HW2;
    pv[0] = m_p, hp[0] = m_hp, pv[1] = B_P2, hp[1] = B_HP2;
    random_start(w, s, x[1]); /* the random vector, and its image once
                                 more smoothed */
    for (k = 0; k < n3; k++)
        x[0][k] = x[1][k];
    lce_qs_lbfgs_precond(w, x[1]);
    vzero_fixed(w, x[1]);
    for (j = 0; j < 2; j++)
        hessian_apply(w, x[j], hx[j], 0);
    for (it = 0;; it++) {
        double *sv[6], *hs[6], A[6][6], V[6][6], e[6], rn;
        int m, i, q;
        /* Rayleigh-Ritz on span{X, W, P} */
        sv[0] = x[0], sv[1] = x[1], hs[0] = hx[0], hs[1] = hx[1];
        m = 2;
        if (it > 0) {
            sv[m] = wv[0], hs[m++] = hw[0];
            sv[m] = wv[1], hs[m++] = hw[1];
            if (have_p) {
                sv[m] = pv[0], hs[m++] = hp[0];
                sv[m] = pv[1], hs[m++] = hp[1];
            }
        }
        m = orthonormalise(w, sv, hs, m);
        if (m < 2)
            break;
        for (i = 0; i < m; i++)
            for (q = 0; q <= i; q++)
                A[i][q] = A[q][i] = 0.5 * (vdot(w, sv[i], hs[q]) +
                                           vdot(w, sv[q], hs[i]));
        lce_mode_jacobi(&A[0][0], m, 6, e, &V[0][0]);
        /* X <- S V[:, 0..1]; P <- the part of it off span{X old} (the
         * basis columns past 2, as LOBPCG's P) */
        for (k = 0; k < n3; k++) {
            double xs[2], hxs[2], ps[2], hps[2];
            for (j = 0; j < 2; j++) {
                xs[j] = hxs[j] = ps[j] = hps[j] = 0.0;
                for (i = 0; i < m; i++) {
                    xs[j] += V[i][j] * sv[i][k];
                    hxs[j] += V[i][j] * hs[i][k];
                    if (i >= 2) {
                        ps[j] += V[i][j] * sv[i][k];
                        hps[j] += V[i][j] * hs[i][k];
                    }
                }
            }
            /* the new X, H X and P, H P go into arrays the basis no
             * longer needs at index k (each entry only reads index k) */
            for (j = 0; j < 2; j++) {
                x[j][k] = xs[j], hx[j][k] = hxs[j];
                pv[j][k] = ps[j], hp[j][k] = hps[j];
            }
        }
        have_p = m > 2;
        rho[0] = e[0], rho[1] = e[1];
        for (k = 0; k < n3; k++)
            for (j = 0; j < 2; j++)
                wv[j][k] = hx[j][k] - rho[j] * x[j][k];
        rn = sqrt(vdot(w, wv[0], wv[0])) / fabs(rho[0]);
        if (rn < best || rho[0] < best_rho - MODE_RHO_NOISE * fabs(best_rho)) {
            best = rn, best_rho = rho[0], since = 0;
            for (k = 0; k < n3; k++)
                m_best[k] = x[0][k];
        } else if (++since > MODE_STALL)
            break;
        if (rn <= o->tol || it + 1 >= o->max_iter)
            break;
        for (j = 0; j < 2; j++) { /* W = P^-1 R, and its image */
            lce_qs_lbfgs_precond(w, wv[j]);
            vzero_fixed(w, wv[j]);
            (void)normalise(w, wv[j], NULL);
            hessian_apply(w, wv[j], hw[j], 0);
        }
        if (it % MODE_REFRESH == MODE_REFRESH - 1) { /* X's images afresh,
                                                      P kept */
            for (j = 0; j < 2; j++) {
                (void)normalise(w, x[j], NULL);
                hessian_apply(w, x[j], hx[j], 0);
            }
        }
    }
    for (k = 0; k < n3; k++)
        m_x[k] = m_best[k];
    hessian_apply(w, m_x, m_hx, 0);
    rho[0] = vdot(w, m_x, m_hx);
    for (k = 0; k < n3; k++)
        m_w[k] = m_hx[k] - rho[0] * m_x[k];
    *res = sqrt(vdot(w, m_w, m_w)) / fabs(rho[0]);
    *iters = it;
    return rho[0];
}

int lce_mode_lowest(lce_world *w, const double *start, int32_t max_iter,
                    double tol, double relax_tol, lce_mode_one *e)
{
    static const lce_mode_opts o0;
    lce_mode_opts o = o0;
    uint64_t s = UINT64_C(0x9e3779b97f4a7c15);
    int32_t k;
    double z2 = 0.0;
    memset(e, 0, sizeof *e);
    o.max_iter = max_iter;
    o.tol = tol;
    lce_qs_positions(w, m_x0);
    m_relax_tol = relax_tol;
    director_x0_save(w);
    m_ny = 0;
    /* cold: a block of two (one vector can settle on the upper of two
     * close modes); warm: one vector, the last mode tracked */
    e->lambda = start == NULL
                    ? lobpcg2(w, &o, &s, &e->residual, &e->iters)
                    : lobpcg(w, &o, &s, start, &e->residual, &e->iters);
    m_relax_tol = MODE_RELAX_TOL;
    e->converged = e->residual <= tol;
    for (k = 0; k < w->n_nodes; k++)
        z2 += m_x[3 * k + 2] * m_x[3 * k + 2];
    e->out_of_plane = z2;
    for (k = 0; k < 3 * w->n_nodes; k++)
        m_y[0][k] = m_x[k];
    m_ly[0] = e->lambda;
    m_ny = 1;
    lce_qs_move(w, m_x0, m_x, 0.0); /* back to x0 (the director: the
                                       caller's) */
    return e->lambda < 0.0;
}
