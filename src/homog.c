/*
 * homog.c -- the homogeneous single-material-point oracle (src/README.md
 * section 11).
 *
 * Uniaxial stretch along x: F_xx = 1 + e is prescribed and every other
 * component is free, i.e. the lateral faces are traction-free and shear is
 * free, so only P_xx of the first Piola-Kirchhoff stress P = F S is non-zero.
 * P = P_xx e_x e_x^T with S = F^-1 P symmetric forces F e_x || e_x; with the
 * remaining rotation fixed so the material xy plane stays the lab xy plane
 * (the film's plane), F is upper triangular:
 *        [ lam  a  b ]
 *    F = [  0   c  d ]      unknowns u = (a, b, c, d, f),
 *        [  0   0  f ]
 * and every SPD C with C_xx = lam^2 has exactly one such F (Cholesky).  The
 * director is eliminated exactly: Wr(u) = min_n W(F(u), n) (top eigenvector,
 * director.h), and by the envelope theorem dWr/du = (P_xy, P_xz, P_yy, P_yz,
 * P_zz).  Newton's method with a finite-difference Hessian made positive
 * definite by a diagonal shift, and a backtracking line search on Wr, finds
 * the minimum; the strain sweep continues from the previous minimum.
 *
 * Equibiaxial in-plane stretch (LCE_HOMOG_BIAXIAL, the uniformly pulled
 * disk): F_xx = F_yy = 1 + e and F_xy = 0 are prescribed as well, the
 * lateral (z) face is free: the unknowns are F's third column (b, d, f)
 * and the gradient is (P_xz, P_yz, P_zz) = P e_z.  src/README.md section
 * 11b proves that this stretch exerts no torque on an in-plane director.
 */
#include "lce/homog.h"
#include "lce/director.h"
#include "lce/tet.h"

#include <math.h>
#include <string.h>

#define NEWTON_MAX 200

static void homog_mat(const lce_params *p, lce_mat *m, double n0[3])
{
    double a = p->angle_deg * LCE_PI / 180.0;
    n0[0] = cos(a);
    n0[1] = sin(a);
    n0[2] = 0.0;
    lce_mat_init(m, p, n0);
    m->eta = 0.0; /* a static material point */
}

double lce_homog_energy(const lce_params *p, const double F[9],
                        const double n[3])
{
    lce_mat m;
    double n0[3], E[9], Spk[9], W;
    homog_mat(p, &m, n0);
    lce_tet_green(F, E);
    W = lce_tet_elastic(&m, F, E, Spk);
    if (p->nematic)
        W += lce_tet_nematic(&m, E, n, Spk);
    return W;
}

static void build_F(double lam, const double u[5], double F[9])
{
    F[0] = lam;  F[1] = u[0]; F[2] = u[1];
    F[3] = 0.0;  F[4] = u[2]; F[5] = u[3];
    F[6] = 0.0;  F[7] = 0.0;  F[8] = u[4];
}

/* Reduced energy Wr(u), its gradient, P_xx and the minimising director
 * (warm-started from n). */
static double reduced(const lce_params *p, double lam, const double u[5],
                      double n[3], double g[5], double *Pxx)
{
    lce_mat m;
    double n0[3], F[9], E[9], Spk[9], P[9], W;
    homog_mat(p, &m, n0);
    build_F(lam, u, F);
    lce_tet_green(F, E);
    if (p->nematic) {
        double M[9], prev[3];
        int i;
        /* M per unit volume, director.h (no neighbour term) */
        for (i = 0; i < 9; i++)
            M[i] = 1.5 * p->S * m.alpha * E[i];
        lce_sym3_add_outer(M, 4.5 * p->S * p->S * m.beta, n0);
        memcpy(prev, n, sizeof prev);
        lce_director_solve(M, prev, n);
    }
    W = lce_tet_elastic(&m, F, E, Spk);
    if (p->nematic)
        W += lce_tet_nematic(&m, E, n, Spk);
    lce_mat3_mul(F, Spk, P);
    if (g != NULL) {
        g[0] = P[1];
        g[1] = P[2];
        g[2] = P[4];
        g[3] = P[5];
        g[4] = P[8];
    }
    if (Pxx != NULL)
        *Pxx = P[0];
    return W;
}

/* Cholesky solve of the 5x5 system (A + tau I) x = b; 0 if not PD. */
static int chol_solve(const double A[25], double tau, const double b[5],
                      double x[5])
{
    double L[25], y[5];
    int i, j, k;
    for (i = 0; i < 5; i++)
        for (j = 0; j <= i; j++) {
            double s = A[5 * i + j] + (i == j ? tau : 0.0);
            for (k = 0; k < j; k++)
                s -= L[5 * i + k] * L[5 * j + k];
            if (i == j) {
                if (!(s > 0.0))
                    return 0;
                L[5 * i + i] = sqrt(s);
            } else {
                L[5 * i + j] = s / L[5 * j + j];
            }
        }
    for (i = 0; i < 5; i++) {
        double s = b[i];
        for (k = 0; k < i; k++)
            s -= L[5 * i + k] * y[k];
        y[i] = s / L[5 * i + i];
    }
    for (i = 4; i >= 0; i--) {
        double s = y[i];
        for (k = i + 1; k < 5; k++)
            s -= L[5 * k + i] * x[k];
        x[i] = s / L[5 * i + i];
    }
    return 1;
}

/* Which of u = (a, b, c, d, f) are unknowns: all under uniaxial stretch;
 * under equibiaxial stretch a = F_xy = 0 and c = F_yy = lam are held. */
static int u_free(lce_homog_load load, int i)
{
    return load == LCE_HOMOG_UNIAXIAL || (i != 0 && i != 2);
}

/* The reduced gradient with the held components zeroed. */
static double reduced_free(const lce_params *p, lce_homog_load load,
                           double lam, const double u[5], double n[3],
                           double g[5])
{
    double W = reduced(p, lam, u, n, g, NULL);
    int i;
    if (g != NULL)
        for (i = 0; i < 5; i++)
            if (!u_free(load, i))
                g[i] = 0.0;
    return W;
}

/* Minimises Wr over the free u at stretch lam; returns iterations used or
 * -1.  A held component has g = 0 and an identity row and column in H, so
 * its step is 0. */
static int minimise(const lce_params *p, lce_homog_load load, double lam,
                    double u[5], double n[3])
{
    int it;
    const double gtol = 1e-10 * p->mu;
    for (it = 0; it < NEWTON_MAX; it++) {
        double g[5], H[25], step[5], W0, gn = 0.0, tau, hmax = 0.0;
        int i, j, ok = 0;
        W0 = reduced_free(p, load, lam, u, n, g);
        for (i = 0; i < 5; i++)
            gn += g[i] * g[i];
        if (sqrt(gn) < gtol)
            return it;

        /* finite-difference Hessian of the (exact) gradient */
        for (j = 0; j < 5; j++) {
            double up[5], um[5], gp[5], gm[5], nn[3], hs = 1e-6;
            memcpy(up, u, sizeof up);
            memcpy(um, u, sizeof um);
            up[j] += hs;
            um[j] -= hs;
            if (!u_free(load, j)) {
                for (i = 0; i < 5; i++)
                    H[5 * i + j] = H[5 * j + i] = i == j ? 1.0 : 0.0;
                continue;
            }
            memcpy(nn, n, sizeof nn);
            reduced_free(p, load, lam, up, nn, gp);
            memcpy(nn, n, sizeof nn);
            reduced_free(p, load, lam, um, nn, gm);
            for (i = 0; i < 5; i++)
                H[5 * i + j] = u_free(load, i)
                                   ? (gp[i] - gm[i]) / (2.0 * hs)
                                   : (i == j ? 1.0 : 0.0);
        }
        for (i = 0; i < 5; i++)
            for (j = 0; j < i; j++)
                H[5 * i + j] = H[5 * j + i] = 0.5 * (H[5 * i + j] + H[5 * j + i]);
        for (i = 0; i < 5; i++)
            if (fabs(H[6 * i]) > hmax)
                hmax = fabs(H[6 * i]);
        for (tau = 0.0; tau < 1e6 * hmax + 1.0; tau = tau > 0.0 ? tau * 10.0 : 1e-8 * hmax) {
            double mg[5];
            for (i = 0; i < 5; i++)
                mg[i] = -g[i];
            if (chol_solve(H, tau, mg, step)) {
                ok = 1;
                break;
            }
        }
        if (!ok)
            for (i = 0; i < 5; i++)
                step[i] = -g[i] / (hmax + 1.0);
        /* backtracking line search on Wr */
        {
            double s = 1.0, slope = 0.0;
            for (i = 0; i < 5; i++)
                slope += g[i] * step[i];
            for (j = 0; j < 60; j++) {
                double ut[5], nt[3], Wt;
                for (i = 0; i < 5; i++)
                    ut[i] = u[i] + s * step[i];
                memcpy(nt, n, sizeof nt);
                Wt = reduced(p, lam, ut, nt, NULL, NULL);
                if (ut[2] > 0.0 && ut[4] > 0.0 &&
                    Wt <= W0 + 1e-4 * s * slope) {
                    memcpy(u, ut, sizeof ut);
                    memcpy(n, nt, sizeof nt);
                    break;
                }
                s *= 0.5;
            }
            /* no decrease possible: at the round-off floor of W */
            if (j == 60)
                return sqrt(gn) < 1e4 * gtol ? it : -1;
        }
    }
    /* out of iterations: accept a gradient at the round-off floor */
    {
        double g[5], gn = 0.0;
        int i;
        reduced_free(p, load, lam, u, n, g);
        for (i = 0; i < 5; i++)
            gn += g[i] * g[i];
        return sqrt(gn) < 1e4 * gtol ? NEWTON_MAX : -1;
    }
}

int lce_homog_sweep(const lce_params *p, double emax, double de,
                    lce_homog_point *out, int cap, int *n_out, lce_diag *d)
{
    return lce_homog_sweep_load(p, LCE_HOMOG_UNIAXIAL, emax, de, out, cap,
                                n_out, d);
}

int lce_homog_sweep_load(const lce_params *p, lce_homog_load load,
                         double emax, double de, lce_homog_point *out,
                         int cap, int *n_out, lce_diag *d)
{
    double u[5] = {0.0, 0.0, 1.0, 0.0, 1.0}, n[3], n0[3];
    lce_mat m;
    int k, count;
    *n_out = 0;
    if (!(de > 0.0) || !(emax >= 0.0) || emax / de > 1e6)
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "need de > 0, emax >= 0, emax/de <= 1e6");
    if (!(p->mu > 0.0) || !(p->bulk > 0.0) || !(p->S > 0.0))
        return lce_diag_set(d, LCE_ERR_RANGE, "need mu, B, S > 0");
    if (lce_params_check_bulk(p, d) != LCE_OK)
        return LCE_ERR_RANGE;
    homog_mat(p, &m, n0);
    memcpy(n, n0, sizeof n);
    count = (int)floor(emax / de + 1e-9) + 1;
    if (count > cap)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "%d points exceed the table capacity %d",
                            count, cap);
    for (k = 0; k < count; k++) {
        double e = k * de, lam = 1.0 + e, F[9], R[9], nl[3], c, Pxx;
        int i;
        /* break the symmetry of the unrotated branch so an instability
         * can be found (a saddle has zero gradient); biaxial: F_xy and
         * F_yy are held, the director is still nudged */
        if (load == LCE_HOMOG_BIAXIAL) {
            u[0] = 0.0;
            u[2] = lam;
        } else if (fabs(u[0]) < 1e-7) {
            u[0] = 1e-7;
        }
        if (fabs(n[0] * n0[1] - n[1] * n0[0]) < 1e-7) {
            n[0] += 1e-6 * n0[1];
            n[1] -= 1e-6 * n0[0];
        }
        if (minimise(p, load, lam, u, n) < 0)
            return lce_diag_set(d, LCE_ERR_NOCONV,
                                "Newton did not converge at strain %g", e);
        out[k].energy = reduced(p, lam, u, n, NULL, &Pxx);
        build_F(lam, u, F);
        lce_mat3_polar_rotation(F, R);
        for (i = 0; i < 3; i++)
            nl[i] = R[3 * i] * n[0] + R[3 * i + 1] * n[1] + R[3 * i + 2] * n[2];
        c = fabs(nl[0] * n0[0] + nl[1] * n0[1] + nl[2] * n0[2]);
        out[k].strain = e;
        out[k].stress = Pxx;
        /* F upper triangular: det F is the diagonal's product */
        out[k].J = F[0] * F[4] * F[8];
        lce_principal_stretches(F, out[k].stretch);
        out[k].collapsed = out[k].J <= LCE_HOMOG_COLLAPSED_J;
        out[k].phi_deg = out[k].collapsed
                             ? NAN
                             : acos(c > 1.0 ? 1.0 : c) * 180.0 / LCE_PI;
        memcpy(out[k].F, F, sizeof F);
        memcpy(out[k].n, n, sizeof out[k].n);
    }
    *n_out = count;
    return LCE_OK;
}
