/*
 * lbfgs.c -- the L-BFGS minimiser of the quasi-static solver (scene key
 * solver = lbfgs; quasistatic.h lce_qs_lbfgs; src/README.md section 13).
 *
 * Each increment minimises the relaxed potential energy
 *     U(x) = min_n [ W_elastic + W_nematic + W_Frank ]      (eqs. 1-2)
 * over the free nodal degrees of freedom.  Every evaluation is one pass of
 * the fast loop (lce_world_static_forces): one Gauss-Seidel sweep of the
 * director, each move an exact minimisation given the neighbours, then the
 * nodal forces with the director held.  With n at its minimum the forces
 * are -dU/dx (no dn/dx term: the energy is stationary in n), and the
 * energy of the same evaluation, W_elastic + W_nematic from the pass plus
 * W_Frank summed here, is U at that x: the line search below compares
 * energies and slopes of one function.  (One sweep is the minimum only
 * while the neighbour coupling is weak against the local terms, as with
 * the paper's K: penetration length 0.4 um against 8-16 um elements.
 * Where it is strong, as in the stripe studies at K >= 1e-5 N, the
 * director is relaxed to relax_tol at each evaluation: evaluate below.)
 *
 * The method: limited-memory BFGS (Nocedal, Math. Comp. 35, 773 (1980);
 * Nocedal & Wright, Numerical Optimization, 2nd ed., Algorithm 7.4, the
 * two-loop recursion) with LCE_LBFGS_M pairs, the initial inverse Hessian
 * H0 = gamma P^-1 with P the rest-state linear elastic stiffness K0 (its
 * shear modulus raised, k0_rows), applied by its sparse Cholesky factor
 * (chol.h; the nodal 3x3 blocks, block-Jacobi, when K0 is singular), and
 * gamma = s.y / y.P^-1.y of the newest pair (N&W eq. 7.20 in P's metric);
 * one solve per step (direction).  The line search starts at the unit step,
 * capped so that no coordinate moves more than LB_STEP_CAP node spacings,
 * and backtracks by cubic interpolation (N&W eq. 3.59) until the Armijo
 * condition holds, or, where energy differences are at round-off, the
 * approximate Wolfe condition of Hager & Zhang (SIAM J. Optim. 16, 170
 * (2005), eq. 4.1): the energy within noise and the slope at the step at
 * most (1 - 2 delta) of the first slope's size.  A trial that inverts an
 * element counts as infinite energy (the step is cut by 4).
 *
 * The energy is not convex: at the stripe threshold the unrotated film
 * becomes a saddle.  A pair with s.y <= 0 (negative curvature along the
 * step) is not stored; a direction that is not downhill (g.d >= 0) drops
 * the history and falls back to -P^-1 g, which always is.  A line search
 * that fails (LB_MAX_TRIALS trials) returns to its start and hands over to
 * LB_FIRE_ITERS iterations of FIRE (lce_qs_fire), after which L-BFGS starts
 * afresh.  Symmetry breaking: nothing is added.  The mesh is unstructured,
 * so the film is never exactly symmetric and the forces carry a component
 * along the unstable mode; the secant guess of the next increment carries
 * whatever pattern grew in the last one.  Whether that is enough is
 * measured, not assumed: tests/test_model.c qs_lbfgs_through_threshold and
 * tools/BENCH.md (the stripes start at the same strain as with FIRE).
 */
#include "lce/quasistatic.h"

#include "lce/tet.h"

#include <math.h>

#define LB_C1 1e-4          /* Armijo: sufficient decrease (N&W 3.4) */
#define LB_SLOPE_UP 0.8     /* approximate Wolfe: 1 - 2 delta, delta 0.1 */
#define LB_EPS_E 1e4        /* energy noise: LB_EPS_E eps_real |U| */
#define LB_MAX_TRIALS 12    /* line-search trials before the fallback */
#define LB_STEP_CAP 0.25    /* largest coordinate move per step, in node
                               spacings (an element inverts at ~1) */
#define LB_FIRE_ITERS 100   /* FIRE iterations after a failed search */
#define LB_BULK_SHEAR 6.0   /* largest B / mu of the factored stiffness
                               (k0_rows) */

int lce_qs_dof_free(const lce_world *w, int32_t i, int c)
{
    return w->minv[i] > 0 && (c > 0 || w->drive[i] == LCE_NODE_FREE);
}

/* Threads (make OMP=1): the node loops run on w->hot_parts threads, the
 * element pass's partitions (scene key threads).  Each sum is cut into
 * the same number of contiguous chunks, each summed alone, the chunks'
 * sums added in order: the same bits with or without OpenMP.  One part
 * (threads = 1) is the plain sum. */
#if defined(_OPENMP)
#define NODES_PARALLEL_NT \
    _Pragma("omp parallel for num_threads(nt) if (nt > 1) schedule(static)")
#define NODES_MAX_PARALLEL \
    _Pragma("omp parallel for num_threads(nt) if (nt > 1) schedule(static) reduction(max : r)")
#define CHUNKS_PARALLEL \
    _Pragma("omp parallel for num_threads(np) if (np > 1) schedule(static, 1)")
#else
#define NODES_PARALLEL_NT
#define NODES_MAX_PARALLEL
#define CHUNKS_PARALLEL
#endif


/* a . b in 8 interleaved partial sums (the compiler may not reorder a
 * floating-point sum, and one chain of dependent adds runs at a quarter
 * of the machine's rate). */
static double dot8(const double *a, const double *b, int32_t n)
{
    double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    int32_t k = 0;
    int l;
    for (; k + 8 <= n; k += 8)
        for (l = 0; l < 8; l++)
            acc[l] += a[k + l] * b[k + l];
    for (; k < n; k++)
        acc[0] += a[k] * b[k];
    return ((acc[0] + acc[1]) + (acc[2] + acc[3])) +
           ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

/* a . b in np chunks (see above); seq: each chunk in one chain of adds
 * (the pair's s.y, as it always was) instead of dot8's. */
static double dot_parts(const double *a, const double *b, int32_t n, int np,
                        int seq)
{
    double part[LCE_MAX_THREADS] = {0}, e;
    int r;
    if (np <= 1 && !seq)
        return dot8(a, b, n);
    CHUNKS_PARALLEL
    for (r = 0; r < np; r++) {
        const int32_t lo = (int32_t)((int64_t)n * r / np),
                      hi = (int32_t)((int64_t)n * (r + 1) / np);
        int32_t k;
        if (!seq) {
            part[r] = dot8(a + lo, b + lo, hi - lo);
            continue;
        }
        part[r] = 0.0;
        for (k = lo; k < hi; k++)
            part[r] += a[k] * b[k];
    }
    e = part[0];
    for (r = 1; r < np; r++)
        e += part[r];
    return e;
}

static double dot(const lce_world *w, const double *a, const double *b,
                  int32_t n)
{
    return dot_parts(a, b, n, lce_qs_threads(w), 0);
}

/* max |a_k| (exact in any order). */
static double abs_max(const lce_world *w, const double *a, int32_t n)
{
    const int nt = lce_qs_threads(w);
    double r = 0.0;
    int32_t k;
    NODES_MAX_PARALLEL
    for (k = 0; k < n; k++)
        if (fabs(a[k]) > r)
            r = fabs(a[k]);
    (void)nt;
    return r;
}

double lce_qs_gradient(const lce_world *w, double *g)
{
    const int nt = lce_qs_threads(w);
    double r = 0.0;
    int32_t i;
    NODES_MAX_PARALLEL
    for (i = 0; i < w->n_nodes; i++) {
        const lce_real *f[3];
        int c;
        f[0] = &w->fx[i];
        f[1] = &w->fy[i];
        f[2] = &w->fz[i];
        for (c = 0; c < 3; c++) {
            double v = lce_qs_dof_free(w, i, c) ? -(double)*f[c] : 0.0;
            g[3 * i + c] = v;
            if (fabs(v) > r)
                r = fabs(v);
        }
    }
    (void)nt;
    return r;
}

/* The gradients of a tet's four shape functions (rows of Dm^-1 for
 * N_1..3, N_0 = minus their sum), 1/m. */
static void shape_gradients(const lce_world *w, int32_t t, double gr[4][3])
{
    const lce_real *dm = w->dminv[t];
    int c;
    for (c = 0; c < 3; c++) {
        gr[1][c] = (double)dm[c];
        gr[2][c] = (double)dm[3 + c];
        gr[3][c] = (double)dm[6 + c];
        gr[0][c] = -(gr[1][c] + gr[2][c] + gr[3][c]);
    }
}

/* Entry (i, j) of the rest-state stiffness block of nodes a, b of a tet of
 * volume V: V [lambda ga_i gb_j + mu (ga.gb delta_ij + ga_j gb_i)]
 * (linear isotropic elasticity, lambda = B - 2 mu / 3 for both volume
 * terms: they agree to second order at rest), N/m. */
static double stiffness_entry(double V, double lam, double mu,
                              const double *ga, const double *gb, int i,
                              int j)
{
    const double gg = ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2];
    return V * (lam * ga[i] * gb[j] + mu * ((i == j ? gg : 0.0) + ga[j] * gb[i]));
}

/* pinv: each node's 3x3 diagonal block of K0 (the block-Jacobi
 * preconditioner), inverted with the fixed DOFs' rows and columns out. */
static void jacobi_build(const lce_world *w, lce_lbfgs_work *b)
{
    const double mu = w->p.mu, lam = lce_params_lambda(&w->p);
    static const int ij[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    int32_t t, i;
    for (i = 0; i < w->n_nodes; i++) {
        int k;
        for (k = 0; k < 6; k++)
            b->pinv[i][k] = 0.0;
    }
    for (t = 0; t < w->n_tets; t++) {
        double gr[4][3];
        int a, k;
        shape_gradients(w, t, gr);
        for (a = 0; a < 4; a++)
            for (k = 0; k < 6; k++)
                b->pinv[w->mesh->tet[t][a]][k] +=
                    stiffness_entry((double)w->vol0[t], lam, mu, gr[a], gr[a],
                                    ij[k][0], ij[k][1]);
    }
    for (i = 0; i < w->n_nodes; i++) {
        double *P = b->pinv[i], A[9], C[6], det;
        int r, c;
        A[0] = P[0], A[4] = P[1], A[8] = P[2];
        A[1] = A[3] = P[3], A[2] = A[6] = P[4], A[5] = A[7] = P[5];
        for (r = 0; r < 3; r++) /* a fixed DOF: its row and column out */
            if (!lce_qs_dof_free(w, i, r))
                for (c = 0; c < 3; c++)
                    A[3 * r + c] = A[3 * c + r] = r == c ? 1.0 : 0.0;
        /* adjugate / determinant (xx yy zz xy xz yz) */
        C[0] = A[4] * A[8] - A[5] * A[7];
        C[1] = A[0] * A[8] - A[2] * A[6];
        C[2] = A[0] * A[4] - A[1] * A[3];
        C[3] = A[2] * A[7] - A[1] * A[8];
        C[4] = A[1] * A[5] - A[2] * A[4];
        C[5] = A[2] * A[3] - A[0] * A[5];
        det = A[0] * C[0] + A[1] * C[3] + A[2] * C[4];
        for (r = 0; r < 6; r++)
            P[r] = det > 0.0 && lce_qs_dof_free(w, i, ij[r][0]) &&
                           lce_qs_dof_free(w, i, ij[r][1])
                       ? C[r] / det
                       : 0.0; /* a node in no tet is left out */
    }
}

/* The tet blocks of the factored matrix for lce_chol_factor: row a of
 * tet t's rest-state stiffness (ctx: the world) with the bulk modulus B
 * and the shear modulus raised to at least B / LB_BULK_SHEAR (lambda =
 * B - 2 mu / 3 as in K0; SPD for any B, mu > 0).  On film_medium (B/mu =
 * 49) to 30%, the evaluations with mu x 1, 2, 4, 8, 16 were 5001, 4041,
 * 3674, 3540, 3841 (tools/BENCH.md "The sparse factor"): the film's
 * own near-incompressibility, taken exactly, makes a worse metric for the
 * soft, director-rotating modes past the threshold than a milder one.
 * Without the nematic terms K0 is the energy's Hessian at rest and is
 * kept as it is (the first step is then Newton's). */
static double factored_mu(const lce_world *w)
{
    return w->p.nematic ? fmax(w->p.mu, w->p.bulk / LB_BULK_SHEAR) : w->p.mu;
}

static void k0_rows(const void *ctx, int32_t t, int a, double blk[4][9])
{
    const lce_world *w = ctx;
    const double mu = factored_mu(w), lam = w->p.bulk - 2.0 * mu / 3.0;
    double gr[4][3];
    int b, i, j;
    shape_gradients(w, t, gr);
    for (b = 0; b < 4; b++)
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                blk[b][3 * i + j] = stiffness_entry((double)w->vol0[t], lam, mu,
                                                    gr[a], gr[b], i, j);
}

/* A <- its positive part (symmetric 3x3, row-major): the eigenvalues
 * below 0 set to 0, by cyclic Jacobi rotations (Golub & Van Loan, Matrix
 * Computations, 4th ed., section 8.5). */
static void sym3_positive_part(double A[9])
{
    double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    int i, j, k, sweep;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            a[i][j] = 0.5 * (A[3 * i + j] + A[3 * j + i]);
    for (sweep = 0; sweep < 8; sweep++) {
        const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        const double dia = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        int p, q;
        if (off <= 1e-30 * dia || off == 0.0)
            break;
        for (p = 0; p < 2; p++)
            for (q = p + 1; q < 3; q++) {
                double th, t, c, sn;
                if (a[p][q] == 0.0)
                    continue;
                th = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                t = (th >= 0.0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                sn = t * c;
                for (k = 0; k < 3; k++) { /* a <- a G (columns p, q) */
                    const double kp = a[k][p], kq = a[k][q];
                    a[k][p] = c * kp - sn * kq;
                    a[k][q] = sn * kp + c * kq;
                }
                for (k = 0; k < 3; k++) { /* a <- G^T a (rows p, q) */
                    const double pk = a[p][k], qk = a[q][k];
                    a[p][k] = c * pk - sn * qk;
                    a[q][k] = sn * pk + c * qk;
                }
                for (k = 0; k < 3; k++) {
                    const double kp = v[k][p], kq = v[k][q];
                    v[k][p] = c * kp - sn * kq;
                    v[k][q] = sn * kp + c * kq;
                }
            }
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double e = 0.0;
            for (k = 0; k < 3; k++)
                if (a[k][k] > 0.0)
                    e += a[k][k] * v[i][k] * v[j][k];
            A[3 * i + j] = e;
        }
}

/* The tangent of the relaxed energy at the current state: tet t's blocks
 * for lce_chol_factor (ctx: the world), the preconditioner of
 * lbfgs_tangent > 0 (src/README.md section 13).  With the director at
 * its minimum the element's energy per reference volume is
 *     w*(E) = min_n [w_el(E) - n.M(E).n / V]
 * (section 4: M = V [(3 S alpha / 2) E + (9 S^2 beta / 2) n0 n0]
 * + (9 S^2 / 2) sum_q w_pq n_q n_q, the neighbours held), and its second
 * derivative in E is the elastic one less the director's response (the
 * Schur complement of the director block):
 *     C* = C - sum_k c_k P_k (x) P_k,   P_k = sym(e_k (x) n),
 *     c_k = 9 S^2 alpha^2 V / (2 (lam_1 - lam_k)),
 * lam_1 = n.M.n and lam_k, e_k (k = 2, 3) the eigenpairs of M on n's
 * orthogonal plane (turning towards e_k costs 2 (lam_1 - lam_k) per
 * rad^2, and the shear couples to it by -3 S alpha V e_k.dE.n).  At rest
 * c = alpha^2 / beta: the monodomain's shear stiffness 2 mu -
 * alpha^2 / (2 beta) of section 3.  The elastic part, written in dF (dE
 * = sym(F^T dF), dF = du_b (x) grad N_b):
 *   vol_mode = j: B (cof F : dF)^2 + 2 mu (dE:dE - (tr dE)^2 / 3), the
 *     exact second derivative but for B (J - 1) d^2J, whose share goes
 *     into the geometric term through the stress below;
 *   svk: lambda (tr dE)^2 + 2 mu dE:dE, exact;
 * and the geometric (initial-stress) term S+ : (dF^T dF), S+ the positive
 * part of the second Piola-Kirchhoff stress (eq. 1's and the coupling's
 * -alpha (Q - Q0)).  Each part is positive semi-definite: P_k / |P_k| is
 * a shear eigenvector of the deviatoric 2 mu (eigenvalue 2 mu, |P_k|^2 =
 * 1/2), so C* stays so while c_k < 4 mu, and past the threshold, where an
 * element's gap can close, c_k is capped at 4 mu (1 - LB_TANGENT_FLOOR);
 * the stress's negative eigenvalues are dropped.  The sum is the exact
 * Hessian of a homogeneous SVK state under tension (tested:
 * model/qs_tangent_exact), and on film_paper it took the evaluations to
 * 30% from 3,842 to ~900 (tools/BENCH.md "The tangent preconditioner").
 * Block (a, b), row i (direction i of node a), column j, N/m:
 *   V [B c_a,i c_b,j - (2 mu / 3)(f_i.g_a)(f_j.g_b)
 *      + mu ((f_i.f_j)(g_a.g_b) + (f_i.g_b)(g_a.f_j))
 *      - sum_k c_k p_k(i, a) p_k(j, b) + (g_a.S+.g_b) delta_ij],
 * f_i = F^T e_i (row i of F), g_a = grad N_a, c_a = cof F g_a,
 * p_k(i, a) = P_k : sym(f_i (x) g_a) = ((e_k.f_i)(n.g_a) +
 * (n.f_i)(e_k.g_a)) / 2 (svk: lambda (f_i.g_a)(f_j.g_b) in place of the
 * first two terms). */
#define LB_TANGENT_FLOOR 0.05

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* c[k], e[k] (k = 0, 1): the director's softening coefficients c_k, Pa,
 * and directions e_k of the tangent above for tet t with strain E and
 * unit director n. */
static void director_softening(const lce_world *w, int32_t t, const double E[9],
                               const double n[3], double c[2], double e[2][3])
{
    const double S = w->p.S, V = (double)w->vol0[t], mu = w->p.mu;
    const double ca = 1.5 * S * w->p.alpha, cb = 4.5 * S * S * w->p.beta;
    const double cmax = 4.0 * mu * (1.0 - LB_TANGENT_FLOOR);
    double M[9], u[3], v[3], Mu[3], Mv[3], Mn[3], l1, auu, auv, avv, h, r, th;
    int i, j, k;
    for (i = 0; i < 3; i++) /* M / V */
        for (j = 0; j < 3; j++)
            M[3 * i + j] = ca * E[3 * i + j] + cb * w->n0[i] * w->n0[j];
    for (k = 0; k < 4; k++) {
        const int32_t q = w->mesh->adj[t][k];
        const double wq = (double)w->fw[t][k];
        if (q >= 0 && wq != 0.0) {
            double nq[3] = {(double)w->nx[q], (double)w->ny[q], (double)w->nz[q]};
            const double f = 4.5 * S * S * wq / (V * dot3(nq, nq));
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++)
                    M[3 * i + j] += f * nq[i] * nq[j];
        }
    }
    /* u, v: an orthonormal basis of n's plane (u from the axis least
     * along n) */
    k = fabs(n[0]) < fabs(n[1]) ? (fabs(n[0]) < fabs(n[2]) ? 0 : 2)
                                : (fabs(n[1]) < fabs(n[2]) ? 1 : 2);
    u[0] = u[1] = u[2] = 0.0;
    u[k] = 1.0;
    h = u[k] * n[k];
    for (i = 0; i < 3; i++)
        u[i] -= h * n[i];
    h = sqrt(dot3(u, u));
    for (i = 0; i < 3; i++)
        u[i] /= h;
    v[0] = n[1] * u[2] - n[2] * u[1];
    v[1] = n[2] * u[0] - n[0] * u[2];
    v[2] = n[0] * u[1] - n[1] * u[0];
    for (i = 0; i < 3; i++) {
        Mu[i] = dot3(M + 3 * i, u);
        Mv[i] = dot3(M + 3 * i, v);
        Mn[i] = dot3(M + 3 * i, n);
    }
    l1 = dot3(n, Mn);
    auu = dot3(u, Mu);
    auv = dot3(u, Mv);
    avv = dot3(v, Mv);
    /* the plane's block [auu auv; auv avv]: eigenvalues h +- r, vectors
     * (cos th, sin th) and (-sin th, cos th) in (u, v) */
    h = 0.5 * (auu + avv);
    r = hypot(0.5 * (auu - avv), auv);
    th = 0.5 * atan2(2.0 * auv, auu - avv);
    for (i = 0; i < 3; i++) {
        e[0][i] = cos(th) * u[i] + sin(th) * v[i];
        e[1][i] = -sin(th) * u[i] + cos(th) * v[i];
    }
    for (k = 0; k < 2; k++) {
        const double gap = l1 - (k == 0 ? h + r : h - r);
        const double ck = 4.5 * S * S * w->p.alpha * w->p.alpha / gap;
        c[k] = gap > 0.0 && ck < cmax ? ck : cmax;
    }
}

static void tangent_rows(const void *ctx, int32_t t, int a, double blk[4][9])
{
    const lce_world *w = ctx;
    const double mu = w->p.mu, B = w->p.bulk, lam = B - 2.0 * mu / 3.0;
    const double V = (double)w->vol0[t];
    const int jmode = w->p.vol_mode == LCE_VOL_J;
    double gr[4][3], F[9], E[9], n[3] = {0, 0, 0};
    double c[2] = {0.0, 0.0}, ek[2][3], pk[2][4][3], Sg[9], cof[9], cg[4][3], J;
    int b, i, j, k;
    shape_gradients(w, t, gr);
    lce_world_tet_strain(w, t, F, E);
    /* cof F = J F^-T (row i: dJ / dF_i.) */
    cof[0] = F[4] * F[8] - F[5] * F[7];
    cof[1] = F[5] * F[6] - F[3] * F[8];
    cof[2] = F[3] * F[7] - F[4] * F[6];
    cof[3] = F[2] * F[7] - F[1] * F[8];
    cof[4] = F[0] * F[8] - F[2] * F[6];
    cof[5] = F[1] * F[6] - F[0] * F[7];
    cof[6] = F[1] * F[5] - F[2] * F[4];
    cof[7] = F[2] * F[3] - F[0] * F[5];
    cof[8] = F[0] * F[4] - F[1] * F[3];
    J = dot3(F, cof);
    { /* S+ */
        const double tr = E[0] + E[4] + E[8];
        for (i = 0; i < 9; i++)
            Sg[i] = 2.0 * mu * E[i] + (i % 4 == 0 ? (jmode ? -2.0 * mu / 3.0 : lam) * tr : 0.0);
        if (jmode) { /* + B (J - 1) J C^-1, J C^-1 = cof F^T cof F / J */
            const double pj = B * (J - 1.0) / J;
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++)
                    Sg[3 * i + j] += pj * (cof[i] * cof[j] + cof[3 + i] * cof[3 + j] +
                                           cof[6 + i] * cof[6 + j]);
        }
        if (w->p.nematic) {
            double Q[9], Q0[9], nn;
            n[0] = (double)w->nx[t], n[1] = (double)w->ny[t], n[2] = (double)w->nz[t];
            nn = sqrt(dot3(n, n));
            for (i = 0; i < 3; i++)
                n[i] /= nn;
            lce_q_tensor(w->p.S, n, Q);
            lce_q_tensor(w->p.S, w->n0, Q0);
            for (i = 0; i < 9; i++)
                Sg[i] -= w->p.alpha * (Q[i] - Q0[i]);
            director_softening(w, t, E, n, c, ek);
        }
        sym3_positive_part(Sg);
    }
    for (b = 0; b < 4; b++)
        for (i = 0; i < 3; i++) {
            const double *f = F + 3 * i;
            cg[b][i] = dot3(cof + 3 * i, gr[b]);
            for (k = 0; k < 2; k++)
                pk[k][b][i] = w->p.nematic
                                  ? 0.5 * (dot3(ek[k], f) * dot3(n, gr[b]) +
                                           dot3(n, f) * dot3(ek[k], gr[b]))
                                  : 0.0;
        }
    for (b = 0; b < 4; b++) {
        const double gab = dot3(gr[a], gr[b]);
        double gsg = 0.0;
        for (i = 0; i < 3; i++)
            gsg += gr[a][i] * dot3(Sg + 3 * i, gr[b]);
        for (i = 0; i < 3; i++) {
            const double *fi = F + 3 * i;
            const double fia = dot3(fi, gr[a]), fib = dot3(fi, gr[b]);
            for (j = 0; j < 3; j++) {
                const double *fj = F + 3 * j;
                const double fjb = dot3(fj, gr[b]), fja = dot3(fj, gr[a]);
                double e = mu * (dot3(fi, fj) * gab + fib * fja) +
                           (jmode ? B * cg[a][i] * cg[b][j] - 2.0 * mu / 3.0 * fia * fjb
                                  : lam * fia * fjb);
                for (k = 0; k < 2; k++)
                    e -= c[k] * pk[k][a][i] * pk[k][b][j];
                blk[b][3 * i + j] = V * (e + (i == j ? gsg : 0.0));
            }
        }
    }
}

/* The tangent's blocks, for tests (quasistatic.h). */
void lce_qs_tangent_rows(const lce_world *w, int32_t t, int a, double blk[4][9])
{
    tangent_rows(w, t, a, blk);
}

/* A checksum of the positions, directors and nematic constants (what
 * the tangent depends on beyond precond_build's key). */
static double state_sum(const lce_world *w)
{
    double s = w->p.alpha + 2.0 * w->p.beta + 3.0 * w->p.S + 4.0 * w->p.frank_K;
    int32_t i;
    for (i = 0; i < w->n_nodes; i++)
        s += ((double)w->x[i] + 2.0 * (double)w->y[i] + 3.0 * (double)w->z[i]) *
             (double)(i + 1);
    for (i = 0; i < w->n_tets; i++)
        s += ((double)w->nx[i] + 2.0 * (double)w->ny[i] + 3.0 * (double)w->nz[i]) *
             (double)(i + 1);
    return s;
}

/* The factor's parts (chol.h lce_chol_partition: of the factorisation
 * and the solve) for the world's threads. */
static void parts_set(const lce_world *w, lce_lbfgs_work *b)
{
    if (b->parts != lce_qs_threads(w)) {
        b->parts = lce_qs_threads(w);
        (void)lce_chol_partition(&b->chol, b->parts);
    }
}

/* b's factor: the tangent at the current state (b->factored = 2), or,
 * if that is not positive definite, K0 (1), or the nodal blocks (-1). */
static void precond_factor(lce_world *w, lce_lbfgs_work *b, int tangent)
{
    parts_set(w, b);
    /* on rollers the rigid slides are free: K0 is singular (the nodal
     * blocks below), and the tangent, whose geometric term stiffens a
     * rigid turn of the stretched film, nearly so (in float it can pass
     * the pivot test) */
    if (tangent && !w->p.roller && lce_chol_factor(&b->chol, w->mesh, tangent_rows, w) == 0) {
        b->factored = 2;
        b->state = state_sum(w);
        w->qs_tangents++;
        return;
    }
    b->factored = lce_chol_factor(&b->chol, w->mesh, k0_rows, w) == 0 ? 1 : -1;
    if (b->factored < 0)
        jacobi_build(w, b);
}

/* The preconditioner for this world: the analysis and first factor
 * (precond_factor), redone only when the mesh, mu, B, the drive pattern or
 * the kind of factor changed (*built = 1 then, if built is not NULL).
 * Returns 0, or LCE_ERR_CAPACITY when the factor does not fit (d says how
 * to rebuild; the nodal blocks are then used). */
static int precond_build(lce_world *w, lce_lbfgs_work *b, lce_diag *d,
                         int *built)
{
    double key[8], c1 = 0.0, c2 = 0.0;
    int32_t i;
    int same = b->factored != 0, k, rc;
    for (i = 0; i < w->n_nodes; i++)
        c1 += (double)(2 * w->drive[i] + (w->minv[i] > 0)) * (double)(i + 1);
    for (i = 0; i < w->n_tets; i++)
        c2 += (double)w->vol0[i] * (double)(i + 1);
    key[0] = (double)(uintptr_t)w->mesh;
    key[1] = w->n_nodes;
    key[2] = w->n_tets;
    key[3] = factored_mu(w);
    key[4] = w->p.bulk;
    key[5] = c1;
    key[6] = c2;
    key[7] = w->p.lbfgs_tangent > 0;
    for (k = 0; k < 8; k++)
        same &= key[k] == b->key[k];
    if (built != NULL)
        *built = !same;
    if (same)
        return 0;
    b->factored = 0;
    b->parts = 1; /* lce_chol_analyse: the sequential solve */
    rc = lce_chol_analyse(&b->chol, w->mesh, d);
    if (rc != 0) { /* lce_qs_increment refuses it; a direct caller of
                      lce_qs_lbfgs gets the nodal blocks */
        b->factored = -2;
        jacobi_build(w, b);
        return rc;
    }
    for (k = 0; k < 8; k++)
        b->key[k] = key[k];
    for (i = 0; i < w->n_nodes; i++) {
        int c;
        b->chol.fixed[i] = 0;
        for (c = 0; c < 3; c++)
            if (!lce_qs_dof_free(w, i, c))
                b->chol.fixed[i] |= (unsigned char)(1u << c);
    }
    precond_factor(w, b, w->p.lbfgs_tangent > 0);
    return 0;
}

/* Once per increment: the factor built or found current, and with
 * lbfgs_tangent = r > 0 the tangent refactored at a run's first
 * increment (unless the factor is the tangent of this very state: lce run
 * prepares once before its first increment) and after an increment of
 * more than r factor_cost evaluations (the rule
 * depends on the run's own history only, so a run is reproducible; a
 * restart from a checkpoint refactors at its first increment, so it
 * follows the uninterrupted run to the balance tolerance, not bitwise).
 * On film_paper (factor_cost 183) a factorisation costs ~70 evaluations'
 * time; r = 0.22 (40 evaluations) took 8 factorisations to 30% at 1%
 * increments, a refactorisation at every increment 30 (fewer
 * evaluations, more time: tools/BENCH.md "The tangent preconditioner"). */
int lce_qs_lbfgs_prepare(lce_world *w, lce_diag *d)
{
    lce_lbfgs_work *b = w->lbfgs;
    lce_diag why;
    int built;
    const int rc = precond_build(w, b, &why, &built);
    if (rc != 0)
        return lce_diag_set(d, rc, "solver = lbfgs: %s", why.msg);
    if (!built && w->p.lbfgs_tangent > 0 && b->factored > 0 &&
        ((w->step == 0 && !(b->factored == 2 && b->state == state_sum(w))) ||
         (double)b->inc_evals > w->p.lbfgs_tangent * b->chol.factor_cost))
        precond_factor(w, b, 1);
    b->inc_evals = 0;
    return 0;
}

/* v <- P^-1 v: K0^-1 by the factor, or the nodal blocks. */
static void precond_apply(const lce_world *w, lce_lbfgs_work *b, double *v)
{
    int32_t i;
    if (b->factored > 0) {
        parts_set(w, b);
        lce_chol_solve(&b->chol, v);
        return;
    }
    for (i = 0; i < w->n_nodes; i++) {
        const double *P = b->pinv[i];
        double *u = v + 3 * i;
        const double a = u[0], c = u[1], e = u[2];
        u[0] = P[0] * a + P[3] * c + P[4] * e;
        u[1] = P[3] * a + P[1] * c + P[5] * e;
        u[2] = P[4] * a + P[5] * c + P[2] * e;
    }
}

int lce_qs_lbfgs_refactor(lce_world *w, lce_diag *d)
{
    lce_lbfgs_work *b = w->lbfgs;
    lce_diag why;
    const int rc = precond_build(w, b, &why, NULL);
    if (rc != 0)
        return lce_diag_set(d, rc, "solver = lbfgs: %s", why.msg);
    if (b->factored > 0 && !(b->factored == 2 && b->state == state_sum(w)))
        precond_factor(w, b, 1);
    return 0;
}

void lce_qs_lbfgs_precond(lce_world *w, double *v)
{
    precond_apply(w, w->lbfgs, v);
}

/* d <- -H g0 by the two-loop recursion over the np newest pairs (newest
 * at slot head - 1, cyclic), H0 = gamma P^-1 (N&W Algorithm 7.4), without
 * a solve: the first loop's q = g0 - sum a_i y_i is only dotted with the
 * s_i, and P^-1 q = P^-1 g0 - sum a_i P^-1 y_i from the stored pg and py
 * (P^-1 is linear; py_i = P^-1 g_i+1 - P^-1 g_i, so each step's one
 * solve, P^-1 g at the new point, serves both the next direction and
 * gamma).  g is the scratch for q. */
static void direction(const lce_world *w, lce_lbfgs_work *b, int np, int head,
                      double gamma)
{
    const int32_t n = 3 * w->n_nodes;
    const int nt = lce_qs_threads(w);
    int32_t k;
    int j;
    NODES_PARALLEL_NT
    for (k = 0; k < n; k++) {
        b->g[k] = b->g0[k];
        b->d[k] = b->pg[k];
    }
    for (j = 0; j < np; j++) {
        const int s = (head - 1 - j + 2 * LCE_LBFGS_M) % LCE_LBFGS_M;
        const double a = b->rho[s] * dot(w, b->s[s], b->g, n);
        const double *y = b->y[s], *py = b->py[s];
        b->a[s] = a;
        NODES_PARALLEL_NT
        for (k = 0; k < n; k++) {
            b->g[k] -= a * y[k];
            b->d[k] -= a * py[k];
        }
    }
    NODES_PARALLEL_NT
    for (k = 0; k < n; k++)
        b->d[k] *= gamma;
    for (j = np - 1; j >= 0; j--) {
        const int s = (head - 1 - j + 2 * LCE_LBFGS_M) % LCE_LBFGS_M;
        const double c = b->a[s] - b->rho[s] * dot(w, b->y[s], b->d, n);
        const double *sv = b->s[s];
        NODES_PARALLEL_NT
        for (k = 0; k < n; k++)
            b->d[k] += c * sv[k];
    }
    NODES_PARALLEL_NT
    for (k = 0; k < n; k++)
        b->d[k] = -b->d[k];
    (void)nt;
}

/* pg <- P^-1 g0 (the one solve of a step). */
static void pg_load(const lce_world *w, lce_lbfgs_work *b)
{
    const int32_t n = 3 * w->n_nodes;
    const int nt = lce_qs_threads(w);
    int32_t k;
    NODES_PARALLEL_NT
    for (k = 0; k < n; k++)
        b->pg[k] = b->g0[k];
    precond_apply(w, b, b->pg);
    (void)nt;
}

/* The neighbour term's strength against the memory term: sum of the
 * face weights w_pq over sum beta V_p (no unit; both multiply 9 S^2 / 2
 * (1 - cos^2) in the energy).  The paper's K = 1e-7 N on film_paper:
 * 0.010; K = 1e-5 N there 1.0; film_thin2 at 1e-4 N 8.5. */
static double neighbour_coupling(const lce_world *w)
{
    double f = 0.0, m = 0.0;
    int32_t t;
    int k;
    for (t = 0; t < w->n_tets; t++) {
        for (k = 0; k < 4; k++)
            f += (double)w->fw[t][k];
        m += w->p.beta * (double)w->vol0[t];
    }
    return m > 0.0 ? f / m : 0.0;
}

/* One evaluation at the current positions: the fast loop's pass (one
 * director sweep, then the forces).  Where the neighbour term is strong
 * (coupling above LB_RELAX_COUPLING) one sweep is not the director's
 * minimum: if it moved a director by more than relax_tol, the director is
 * relaxed to relax_tol (bounded sweeps) and the pass repeated, so that
 * the energy and forces are those of U(x) and not of the path.  Without
 * it the line search compared energies of different director states: on
 * film_thin2 at K = 1e-4 N (coupling 8.5) the 2-stripe rung of `lce
 * stripes` fell back to FIRE 162 times, returned to each search's start
 * 1-3 permille above the energy it had left there, and stopped
 * unbalanced at 20,000 evaluations at 6.1385e-7 J (100,000: 6.1303e-7);
 * relaxed, it balanced in 515 evaluations at 6.0683e-7 J.  On film_paper
 * at K = 1e-7 N the same would cost 63% more time for the same states
 * (energies to 2e-8), so the weak coupling keeps the one sweep. */
#define LB_RELAX_COUPLING 0.1

static int32_t evaluate(lce_world *w, int relax, double *e_pot, double *dn)
{
    int32_t bad = lce_world_static_forces(w, e_pot, dn);
    if (relax && bad < 0 && *dn > w->p.relax_tol) {
        lce_diag d;
        (void)lce_world_relax(w, w->p.relax_sweeps, w->p.relax_tol, &d);
        bad = lce_world_static_forces(w, e_pot, dn);
    }
    return bad;
}

void lce_qs_move(lce_world *w, const double *x0, const double *d, double a)
{
    const int nt = lce_qs_threads(w);
    int32_t i;
    NODES_PARALLEL_NT
    for (i = 0; i < w->n_nodes; i++) {
        const double *p = x0 + 3 * i, *q = d + 3 * i;
        if (!(w->minv[i] > 0))
            continue;
        if (w->drive[i] == LCE_NODE_FREE)
            w->x[i] = (lce_coord)(p[0] + a * q[0]);
        w->y[i] = (lce_coord)(p[1] + a * q[1]);
        w->z[i] = (lce_coord)(p[2] + a * q[2]);
    }
    (void)nt;
}

void lce_qs_positions(const lce_world *w, double *x)
{
    const int nt = lce_qs_threads(w);
    int32_t i;
    NODES_PARALLEL_NT
    for (i = 0; i < w->n_nodes; i++) {
        x[3 * i] = (double)w->x[i];
        x[3 * i + 1] = (double)w->y[i];
        x[3 * i + 2] = (double)w->z[i];
    }
    (void)nt;
}

/* The next trial step after a rejected one at a: the minimiser of the
 * cubic through phi(0) = e0, phi'(0) = d0, phi(a) = ea, phi'(a) = da
 * (N&W eq. 3.59), kept in [a/10, a/2] (bisection when the cubic has no
 * minimiser or the values are not finite). */
static double backtrack(double a, double e0, double d0, double ea, double da)
{
    const double d1 = d0 + da - 3.0 * (ea - e0) / a;
    const double disc = d1 * d1 - d0 * da;
    double an = 0.5 * a;
    if (disc >= 0.0 && isfinite(disc)) {
        const double d2 = sqrt(disc), den = da - d0 + 2.0 * d2;
        if (den != 0.0)
            an = a - a * (da + d2 - d1) / den;
    }
    if (!(an >= 0.1 * a))
        an = 0.1 * a;
    return an > 0.5 * a ? 0.5 * a : an;
}

int32_t lce_qs_lbfgs(lce_world *w, int32_t max_it, double e_pot, double *dn,
                     lce_qs_info *info, int32_t *used)
{
    lce_lbfgs_work *b = w->lbfgs;
    const int32_t n = 3 * w->n_nodes;
    const int nt = lce_qs_threads(w);
    const double ftol = lce_qs_force_tol(w);
    const double cap = LB_STEP_CAP * lce_qs_node_spacing(w);
    const int relax = w->p.nematic && neighbour_coupling(w) > LB_RELAX_COUPLING;
    double e0 = e_pot + lce_world_frank_energy(w), res, gamma = 1.0;
    int32_t it = 0, bad = -1, k;
    int np = 0, head = 0;

    (void)precond_build(w, b, NULL, NULL);
    res = lce_qs_gradient(w, b->g0);
    pg_load(w, b);
    lce_qs_positions(w, b->x0);
    for (;;) {
        double slope, dmax = 0.0, a = 1.0, e = e0, sa = 0.0, rt = res;
        int trial, ok = 0;
        info->residual = res;
        if (res < ftol && *dn < w->p.relax_tol) {
            info->converged = 1;
            break;
        }
        if (it >= max_it)
            break;
        direction(w, b, np, head, gamma);
        slope = dot(w, b->g0, b->d, n);
        if (!(slope < 0.0)) { /* not downhill: history dropped */
            np = 0;
            gamma = 1.0;
            info->resets++;
            direction(w, b, 0, head, gamma);
            slope = dot(w, b->g0, b->d, n);
        }
        dmax = abs_max(w, b->d, n);
        if (dmax > cap)
            a = cap / dmax;
        for (trial = 0; trial < LB_MAX_TRIALS && it < max_it && slope < 0.0;
             trial++) {
            lce_qs_move(w, b->x0, b->d, a);
            bad = evaluate(w, relax, &e_pot, dn);
            it++;
            if (bad >= 0) { /* inverted: as if the energy were infinite */
                a *= 0.25;
                continue;
            }
            e = e_pot + lce_world_frank_energy(w);
            rt = lce_qs_gradient(w, b->g);
            sa = dot(w, b->g, b->d, n);
            if ((rt < ftol && *dn < w->p.relax_tol) ||
                e - e0 <= LB_C1 * a * slope ||
                (fabs(e - e0) <= LB_EPS_E * LCE_REAL_EPS * fabs(e0) &&
                 sa <= -LB_SLOPE_UP * slope)) {
                ok = 1;
                break;
            }
            a = backtrack(a, e0, slope, e, sa);
        }
        if (!ok) { /* back to the search's start, then FIRE for a while */
            int32_t fit = 0;
            lce_qs_move(w, b->x0, b->d, 0.0);
            bad = evaluate(w, relax, &e_pot, dn);
            it++;
            if (bad < 0 && it < max_it) {
                info->fallbacks++;
                bad = lce_qs_fire(w, max_it - it < LB_FIRE_ITERS
                                         ? max_it - it
                                         : LB_FIRE_ITERS,
                                  &e_pot, dn, info, &fit);
                it += fit;
            }
            if (bad >= 0)
                break;
            np = 0;
            gamma = 1.0;
            e0 = e_pot + lce_world_frank_energy(w);
            res = lce_qs_gradient(w, b->g0);
            pg_load(w, b);
            lce_qs_positions(w, b->x0);
            info->converged = 0;
            continue;
        }
        { /* the pair: s = a d, y = g - g0, py = P^-1 y; kept if s.y > 0
             and y.P^-1.y > 0 */
            double *sv = b->s[head], *y = b->y[head], *py = b->py[head];
            double sy, yy;
            NODES_PARALLEL_NT
            for (k = 0; k < n; k++) {
                sv[k] = a * b->d[k];
                y[k] = b->g[k] - b->g0[k];
                b->g0[k] = b->g[k];
            }
            sy = dot_parts(sv, y, n, nt, 1);
            /* gamma = s.y / y.P^-1.y (gamma = 1 or s.y / s.K0.s instead
             * took 1.9x and 2.4x the evaluations on film_medium,
             * tools/BENCH.md: past the threshold the unit step of either
             * was ~5x too long). */
            NODES_PARALLEL_NT
            for (k = 0; k < n; k++) /* d is scratch here */
                b->d[k] = b->g0[k];
            precond_apply(w, b, b->d);
            NODES_PARALLEL_NT
            for (k = 0; k < n; k++) {
                py[k] = b->d[k] - b->pg[k];
                b->pg[k] = b->d[k];
            }
            yy = dot(w, y, py, n);
            if (sy > 0.0 && yy > 0.0) {
                b->rho[head] = 1.0 / sy;
                gamma = sy / yy;
                head = (head + 1) % LCE_LBFGS_M;
                if (np < LCE_LBFGS_M)
                    np++;
            }
        }
        lce_qs_positions(w, b->x0);
        e0 = e;
        res = rt;
        info->steps++;
    }
    *used = it;
    b->inc_evals += it;
    return bad;
}
