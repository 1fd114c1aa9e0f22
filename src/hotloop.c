/*
 * hotloop.c -- the fused element pass of the step loop, written for speed
 * (src/README.md section 8; bench numbers in tests/README.md).
 *
 * Per tet, all in registers:
 *   gather 4 positions (+ 4 velocities)  ->  F = Ds Dm^-1, E = (F^T F - I)/2
 *   -> director: one Rayleigh-quotient step from the previous director
 *      (cubically convergent), checked to be the TOP eigenvector, falling
 *      back to the closed-form solver (director.c) when it is not
 *   -> S = lambda tr(E) I + 2 mu E - alpha (Q - Q0) + 2 eta sym(F^T Fdot)
 *   -> P = F S, f_a = -V0 P grad N_a, scatter-add.
 * It computes exactly what the reference kernels of tet.c compute for the
 * paper's St Venant-Kirchhoff energy (tests/test_model.c hotloop_matches);
 * the J-based variant goes through the reference path in sim.c.
 * Terms a scene switches off are compiled out of the loop by the flags,
 * which are loop-invariant (the compiler unswitches them).
 */
#include "lce/hotloop.h"
#include "lce/director.h"

#include <float.h>
#include <math.h>

typedef lce_real R;

/* Rayleigh-quotient step for the top eigenvector of symmetric M (packed
 * m00 m11 m22 m01 m02 m12) from n; returns 1 and the new unit director in
 * n when n is (near) the top eigenvector, 0 when the closed-form solver is
 * needed.  With mu = n.M.n and A = M - mu I, adj(A) = sum_i prod_{j!=i}
 * (lam_j - mu) v_i v_i^T, so adj(A) n is dominated by the top eigenvector
 * with coefficient (lam2 - mu)(lam3 - mu) > 0 when mu is above lam2, lam3:
 * one step takes an error e to ~e^3. */
static int rq_step(const R m[6], R n[3], R *q_old)
{
    R n0 = n[0], n1 = n[1], n2 = n[2];
    R Mn0 = m[0] * n0 + m[3] * n1 + m[4] * n2;
    R Mn1 = m[3] * n0 + m[1] * n1 + m[5] * n2;
    R Mn2 = m[4] * n0 + m[5] * n1 + m[2] * n2;
    R mu = n0 * Mn0 + n1 * Mn1 + n2 * Mn2;
    R a0 = m[0] - mu, a1 = m[1] - mu, a2 = m[2] - mu;
    /* cofactors of the symmetric A */
    R c00 = a1 * a2 - m[5] * m[5];
    R c11 = a0 * a2 - m[4] * m[4];
    R c22 = a0 * a1 - m[3] * m[3];
    R c01 = m[4] * m[5] - m[3] * a2;
    R c02 = m[3] * m[5] - m[4] * a1;
    R c12 = m[3] * m[4] - a0 * m[5];
    R x0 = c00 * n0 + c01 * n1 + c02 * n2;
    R x1 = c01 * n0 + c11 * n1 + c12 * n2;
    R x2 = c02 * n0 + c12 * n1 + c22 * n2;
    R xx = x0 * x0 + x1 * x1 + x2 * x2;
    R xn = x0 * n0 + x1 * n1 + x2 * n2;
    /* projected 2x2 spectrum on n-perp: sum s, and (mu - l2)(mu - l3) =
     * c00 + c11 + c22 (sum of the principal minors of A) */
    R s = m[0] + m[1] + m[2] - mu;
    R pm = c00 + c11 + c22;
    R scale = (R)fabs((double)m[0]) + (R)fabs((double)m[1]) +
              (R)fabs((double)m[2]) + (R)fabs((double)m[3]) +
              (R)fabs((double)m[4]) + (R)fabs((double)m[5]);
    *q_old = mu;
    if (!(xn > 0) || !(pm > (R)1e-10 * scale * scale) || !(s < 2 * mu) ||
        !(xx > 0))
        return 0;
    {
        R inv = (R)(1.0 / sqrt((double)xx));
        n[0] = x0 * inv;
        n[1] = x1 * inv;
        n[2] = x2 * inv;
    }
    return 1;
}

void lce_hotloop_pass(lce_world *w, const lce_hotloop_ctx *c,
                      lce_hotloop_out *o)
{
    const lce_mesh *mesh = w->mesh;
    const int32_t nt = w->n_tets;
    const int relax = c->relax, visc = c->visc, nem = c->nematic,
              frank = c->frank;
    const R lam = (R)c->lambda, mu2 = (R)(2.0 * c->mu), eta2 = (R)(2.0 * c->eta);
    const R ca = (R)(1.5 * c->S * c->alpha);       /* M: coefficient of E */
    const R cb = (R)(4.5 * c->S * c->S * c->beta); /* M: of n0 n0 */
    const R cf = (R)(4.5 * c->S * c->S);           /* M: of w n_q n_q */
    const R aq = (R)(1.5 * c->S * c->alpha);       /* stress: alpha 3S/2 */
    const R n00 = (R)w->n0[0], n01 = (R)w->n0[1], n02 = (R)w->n0[2];
    const R alpha = (R)c->alpha, beta = (R)c->beta, S = (R)c->S;
    double e_pot = 0.0, diss = 0.0, rel = 0.0, min_J = DBL_MAX, max_dn = 0.0;
    int32_t bad = -1, t, i;
    lce_real *restrict fx = w->fx, *restrict fy = w->fy, *restrict fz = w->fz;
    const lce_real *restrict x = w->x, *restrict y = w->y, *restrict z = w->z;
    const lce_real *restrict vx = w->vx, *restrict vy = w->vy,
                             *restrict vz = w->vz;
    for (i = 0; i < w->n_nodes; i++)
        fx[i] = fy[i] = fz[i] = 0;
    for (t = 0; t < nt; t++) {
        const int32_t *tv = mesh->tet[t];
        const lce_real *g = w->dminv[t];
        const int32_t i0 = tv[0], i1 = tv[1], i2 = tv[2], i3 = tv[3];
        const R V = w->vol0[t];
        R F[9], E00, E11, E22, E01, E02, E12, S00, S11, S22, S01, S02, S12;
        R d[9], J;
        int k;
        /* F_ij = sum_k (x_k - x_0)_i Dm^-1_kj */
        d[0] = x[i1] - x[i0]; d[1] = x[i2] - x[i0]; d[2] = x[i3] - x[i0];
        d[3] = y[i1] - y[i0]; d[4] = y[i2] - y[i0]; d[5] = y[i3] - y[i0];
        d[6] = z[i1] - z[i0]; d[7] = z[i2] - z[i0]; d[8] = z[i3] - z[i0];
        for (k = 0; k < 3; k++) {
            F[3 * k + 0] = d[3 * k] * g[0] + d[3 * k + 1] * g[3] + d[3 * k + 2] * g[6];
            F[3 * k + 1] = d[3 * k] * g[1] + d[3 * k + 1] * g[4] + d[3 * k + 2] * g[7];
            F[3 * k + 2] = d[3 * k] * g[2] + d[3 * k + 1] * g[5] + d[3 * k + 2] * g[8];
        }
        J = F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
            F[2] * (F[3] * F[7] - F[4] * F[6]);
        if ((double)J < min_J)
            min_J = (double)J;
        if (!(J > 0) && bad < 0)
            bad = t;
        E00 = (R)0.5 * (F[0] * F[0] + F[3] * F[3] + F[6] * F[6] - 1);
        E11 = (R)0.5 * (F[1] * F[1] + F[4] * F[4] + F[7] * F[7] - 1);
        E22 = (R)0.5 * (F[2] * F[2] + F[5] * F[5] + F[8] * F[8] - 1);
        E01 = (R)0.5 * (F[0] * F[1] + F[3] * F[4] + F[6] * F[7]);
        E02 = (R)0.5 * (F[0] * F[2] + F[3] * F[5] + F[6] * F[8]);
        E12 = (R)0.5 * (F[1] * F[2] + F[4] * F[5] + F[7] * F[8]);
        {
            R tr = E00 + E11 + E22;
            S00 = lam * tr + mu2 * E00;
            S11 = lam * tr + mu2 * E11;
            S22 = lam * tr + mu2 * E22;
            S01 = mu2 * E01;
            S02 = mu2 * E02;
            S12 = mu2 * E12;
            e_pot += (double)(V * ((R)0.5 * lam * tr * tr +
                                   (R)0.5 * mu2 * (E00 * E00 + E11 * E11 + E22 * E22 +
                                                   2 * (E01 * E01 + E02 * E02 + E12 * E12))));
        }
        if (nem) {
            R n[3], dq00, dq11, dq22, dq01, dq02, dq12, ed, qq, nn0;
            n[0] = w->nx[t];
            n[1] = w->ny[t];
            n[2] = w->nz[t];
            if (relax) {
                R m[6], q_old, nold0 = n[0], nold1 = n[1], nold2 = n[2], cth;
                m[0] = V * (ca * E00 + cb * n00 * n00);
                m[1] = V * (ca * E11 + cb * n01 * n01);
                m[2] = V * (ca * E22 + cb * n02 * n02);
                m[3] = V * (ca * E01 + cb * n00 * n01);
                m[4] = V * (ca * E02 + cb * n00 * n02);
                m[5] = V * (ca * E12 + cb * n01 * n02);
                if (frank) {
                    const int32_t *adj = mesh->adj[t];
                    const lce_real *fw = w->fw[t];
                    for (k = 0; k < 4; k++) {
                        int32_t q = adj[k];
                        if (q >= 0) {
                            R wq = cf * fw[k], a = w->nx[q], b = w->ny[q], cq = w->nz[q];
                            m[0] += wq * a * a;
                            m[1] += wq * b * b;
                            m[2] += wq * cq * cq;
                            m[3] += wq * a * b;
                            m[4] += wq * a * cq;
                            m[5] += wq * b * cq;
                        }
                    }
                }
                if (!rq_step(m, n, &q_old)) {
                    double M[9], pv[3], nv[3];
                    M[0] = m[0]; M[4] = m[1]; M[8] = m[2];
                    M[1] = M[3] = m[3]; M[2] = M[6] = m[4]; M[5] = M[7] = m[5];
                    pv[0] = nold0; pv[1] = nold1; pv[2] = nold2;
                    lce_director_solve(M, pv, nv);
                    n[0] = (R)nv[0]; n[1] = (R)nv[1]; n[2] = (R)nv[2];
                }
                {
                    R q_new = n[0] * (m[0] * n[0] + m[3] * n[1] + m[4] * n[2]) +
                              n[1] * (m[3] * n[0] + m[1] * n[1] + m[5] * n[2]) +
                              n[2] * (m[4] * n[0] + m[5] * n[1] + m[2] * n[2]);
                    R gain = q_new - q_old;
                    R sc = (R)(fabs((double)m[0]) + fabs((double)m[1]) +
                               fabs((double)m[2]) +
                               2.0 * (fabs((double)m[3]) + fabs((double)m[4]) +
                                      fabs((double)m[5])));
                    if (gain > (R)LCE_RELAX_GAIN_EPS * sc) { /* sim.c relax_one */
                        rel += (double)gain;
                        w->nx[t] = n[0];
                        w->ny[t] = n[1];
                        w->nz[t] = n[2];
                        cth = n[0] * nold0 + n[1] * nold1 + n[2] * nold2;
                        cth = cth < 0 ? -cth : cth;
                        /* 1 - cos ~ dn^2/2: compare without acos */
                        if ((double)(1 - cth) > 0.5 * max_dn * max_dn)
                            max_dn = sqrt(2.0 * (double)(1 - cth));
                    } else {
                        n[0] = nold0;
                        n[1] = nold1;
                        n[2] = nold2;
                    }
                }
            }
            /* Q - Q0 = (3S/2)(n n - n0 n0) */
            nn0 = n[0] * n00 + n[1] * n01 + n[2] * n02;
            dq00 = n[0] * n[0] - n00 * n00;
            dq11 = n[1] * n[1] - n01 * n01;
            dq22 = n[2] * n[2] - n02 * n02;
            dq01 = n[0] * n[1] - n00 * n01;
            dq02 = n[0] * n[2] - n00 * n02;
            dq12 = n[1] * n[2] - n01 * n02;
            S00 -= aq * dq00;
            S11 -= aq * dq11;
            S22 -= aq * dq22;
            S01 -= aq * dq01;
            S02 -= aq * dq02;
            S12 -= aq * dq12;
            ed = E00 * dq00 + E11 * dq11 + E22 * dq22 +
                 2 * (E01 * dq01 + E02 * dq02 + E12 * dq12);
            /* |Q - Q0|^2 = (9 S^2 / 2)(1 - (n.n0)^2) */
            qq = (R)4.5 * S * S * (1 - nn0 * nn0);
            e_pot += (double)(V * (-alpha * (R)1.5 * S * ed + beta * qq));
        }
        if (visc) {
            R Fd[9], dv[9], D00, D11, D22, D01, D02, D12;
            dv[0] = vx[i1] - vx[i0]; dv[1] = vx[i2] - vx[i0]; dv[2] = vx[i3] - vx[i0];
            dv[3] = vy[i1] - vy[i0]; dv[4] = vy[i2] - vy[i0]; dv[5] = vy[i3] - vy[i0];
            dv[6] = vz[i1] - vz[i0]; dv[7] = vz[i2] - vz[i0]; dv[8] = vz[i3] - vz[i0];
            for (k = 0; k < 3; k++) {
                Fd[3 * k + 0] = dv[3 * k] * g[0] + dv[3 * k + 1] * g[3] + dv[3 * k + 2] * g[6];
                Fd[3 * k + 1] = dv[3 * k] * g[1] + dv[3 * k + 1] * g[4] + dv[3 * k + 2] * g[7];
                Fd[3 * k + 2] = dv[3 * k] * g[2] + dv[3 * k + 1] * g[5] + dv[3 * k + 2] * g[8];
            }
            /* Edot = sym(F^T Fdot) */
            D00 = F[0] * Fd[0] + F[3] * Fd[3] + F[6] * Fd[6];
            D11 = F[1] * Fd[1] + F[4] * Fd[4] + F[7] * Fd[7];
            D22 = F[2] * Fd[2] + F[5] * Fd[5] + F[8] * Fd[8];
            D01 = (R)0.5 * (F[0] * Fd[1] + F[3] * Fd[4] + F[6] * Fd[7] +
                            Fd[0] * F[1] + Fd[3] * F[4] + Fd[6] * F[7]);
            D02 = (R)0.5 * (F[0] * Fd[2] + F[3] * Fd[5] + F[6] * Fd[8] +
                            Fd[0] * F[2] + Fd[3] * F[5] + Fd[6] * F[8]);
            D12 = (R)0.5 * (F[1] * Fd[2] + F[4] * Fd[5] + F[7] * Fd[8] +
                            Fd[1] * F[2] + Fd[4] * F[5] + Fd[7] * F[8]);
            S00 += eta2 * D00;
            S11 += eta2 * D11;
            S22 += eta2 * D22;
            S01 += eta2 * D01;
            S02 += eta2 * D02;
            S12 += eta2 * D12;
            diss += (double)(V * eta2 *
                             (D00 * D00 + D11 * D11 + D22 * D22 +
                              2 * (D01 * D01 + D02 * D02 + D12 * D12)));
        }
        {
            /* P = F S; f_k = -V P grad N_k (k = 1..3), f_0 = -(f_1+f_2+f_3) */
            R P[9], f[9];
            for (k = 0; k < 3; k++) {
                P[3 * k + 0] = F[3 * k] * S00 + F[3 * k + 1] * S01 + F[3 * k + 2] * S02;
                P[3 * k + 1] = F[3 * k] * S01 + F[3 * k + 1] * S11 + F[3 * k + 2] * S12;
                P[3 * k + 2] = F[3 * k] * S02 + F[3 * k + 1] * S12 + F[3 * k + 2] * S22;
            }
            for (k = 0; k < 3; k++) { /* row k of Dm^-1 is grad N_{k+1} */
                f[3 * k + 0] = -V * (P[0] * g[3 * k] + P[1] * g[3 * k + 1] + P[2] * g[3 * k + 2]);
                f[3 * k + 1] = -V * (P[3] * g[3 * k] + P[4] * g[3 * k + 1] + P[5] * g[3 * k + 2]);
                f[3 * k + 2] = -V * (P[6] * g[3 * k] + P[7] * g[3 * k + 1] + P[8] * g[3 * k + 2]);
            }
            fx[i1] += f[0]; fy[i1] += f[1]; fz[i1] += f[2];
            fx[i2] += f[3]; fy[i2] += f[4]; fz[i2] += f[5];
            fx[i3] += f[6]; fy[i3] += f[7]; fz[i3] += f[8];
            fx[i0] -= f[0] + f[3] + f[6];
            fy[i0] -= f[1] + f[4] + f[7];
            fz[i0] -= f[2] + f[5] + f[8];
        }
    }
    o->e_pot = e_pot;
    o->diss = diss;
    o->relax = rel;
    o->max_dn = max_dn;
    o->min_J = min_J;
    o->bad = bad;
}
