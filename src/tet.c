/*
 * tet.c -- the element physics of one linear tetrahedron: reference data,
 * deformation gradient, Green-Lagrange strain, the energies of the paper's
 * eqs. 1 and 2 and their stresses, the viscous stress and the nodal forces.
 * Walk-through: src/README.md sections 2-4.
 */
#include "lce/tet.h"
#include "lce/model.h"

#include <math.h>
#include <string.h>

void lce_mat_init(lce_mat *m, const lce_params *p, const double n0[3])
{
    m->lambda = lce_params_lambda(p);
    m->mu = p->mu;
    m->bulk = p->bulk;
    m->alpha = p->nematic ? p->alpha : 0.0;
    m->beta = p->nematic ? p->beta : 0.0;
    m->S = p->S;
    m->eta = p->eta;
    m->vol_mode = p->vol_mode;
    lce_q_tensor(p->S, n0, m->Q0);
}

double lce_mat3_det(const double A[9])
{
    return A[0] * (A[4] * A[8] - A[5] * A[7]) -
           A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}

void lce_mat3_mul(const double A[9], const double B[9], double C[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] +
                           A[3 * i + 2] * B[6 + j];
}

/* Inverse of A (det given); row-major adjugate / det. */
static void mat3_inverse(const double A[9], double det, double Ai[9])
{
    double s = 1.0 / det;
    Ai[0] = (A[4] * A[8] - A[5] * A[7]) * s;
    Ai[1] = (A[2] * A[7] - A[1] * A[8]) * s;
    Ai[2] = (A[1] * A[5] - A[2] * A[4]) * s;
    Ai[3] = (A[5] * A[6] - A[3] * A[8]) * s;
    Ai[4] = (A[0] * A[8] - A[2] * A[6]) * s;
    Ai[5] = (A[2] * A[3] - A[0] * A[5]) * s;
    Ai[6] = (A[3] * A[7] - A[4] * A[6]) * s;
    Ai[7] = (A[1] * A[6] - A[0] * A[7]) * s;
    Ai[8] = (A[0] * A[4] - A[1] * A[3]) * s;
}

/* Polar rotation by Higham's iteration R <- (R + R^-T)/2 (converges
 * quadratically for det A > 0; bounded at 30 iterations). */
void lce_mat3_polar_rotation(const double A[9], double R[9])
{
    int it, i;
    memcpy(R, A, 9 * sizeof R[0]);
    for (it = 0; it < 30; it++) {
        double Ri[9], d = lce_mat3_det(R), diff = 0.0;
        if (!(fabs(d) > 1e-300))
            break;
        mat3_inverse(R, d, Ri);
        for (i = 0; i < 9; i++) {
            /* R^-T element (r,c) is Ri element (c,r) */
            double nv = 0.5 * (R[i] + Ri[3 * (i % 3) + i / 3]);
            diff += fabs(nv - R[i]);
            R[i] = nv;
        }
        if (diff < 1e-14)
            break;
    }
}

double lce_tet_reference(double X[4][3], double dminv[9])
{
    double Dm[9], det;
    int i, k;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++)
            Dm[3 * i + k] = X[k + 1][i] - X[0][i]; /* column k = edge k */
    det = lce_mat3_det(Dm);
    if (det == 0.0 || !isfinite(det)) {
        memset(dminv, 0, 9 * sizeof dminv[0]);
        return 0.0;
    }
    mat3_inverse(Dm, det, dminv);
    return det / 6.0;
}

void lce_tet_deformation(double xa[4][3], const double dminv[9],
                         double F[9])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += (xa[k + 1][i] - xa[0][i]) * dminv[3 * k + j];
            F[3 * i + j] = s;
        }
}

void lce_tet_green(const double F[9], double E[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            E[3 * i + j] = 0.5 * (F[i] * F[j] + F[3 + i] * F[3 + j] +
                                  F[6 + i] * F[6 + j] - (i == j ? 1.0 : 0.0));
}

void lce_q_tensor(double S, const double n[3], double Q[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            Q[3 * i + j] = 0.5 * S * (3.0 * n[i] * n[j] - (i == j ? 1.0 : 0.0));
}

/* Eq. 1 with isotropic C_ijkl: W = lambda/2 (tr E)^2 + mu E:E, so
 * S = lambda tr(E) I + 2 mu E.  The J-variant (NOTES, "pathology"):
 * W = B/2 (J-1)^2 + mu |dev E|^2, S = B (J-1) J C^-1 + 2 mu dev E. */
double lce_tet_elastic(const lce_mat *m, const double F[9], const double E[9],
                       double Se[9])
{
    double tr = E[0] + E[4] + E[8], ee = 0.0;
    int i;
    if (m->vol_mode == LCE_VOL_J) {
        double J = lce_mat3_det(F), C[9], Ci[9], dev[9], dd = 0.0;
        for (i = 0; i < 9; i++)
            C[i] = 2.0 * E[i] + ((i % 4) == 0 ? 1.0 : 0.0);
        mat3_inverse(C, J * J, Ci);
        for (i = 0; i < 9; i++) {
            dev[i] = E[i] - ((i % 4) == 0 ? tr / 3.0 : 0.0);
            dd += dev[i] * dev[i];
            Se[i] = m->bulk * (J - 1.0) * J * Ci[i] + 2.0 * m->mu * dev[i];
        }
        return 0.5 * m->bulk * (J - 1.0) * (J - 1.0) + m->mu * dd;
    }
    for (i = 0; i < 9; i++) {
        ee += E[i] * E[i];
        Se[i] = 2.0 * m->mu * E[i] + ((i % 4) == 0 ? m->lambda * tr : 0.0);
    }
    return 0.5 * m->lambda * tr * tr + m->mu * ee;
}

double lce_tet_theta(const lce_mat *m, const double F[9], const double E[9])
{
    return m->vol_mode == LCE_VOL_J ? lce_mat3_det(F) - 1.0
                                    : E[0] + E[4] + E[8];
}

/* The split of eq. 1 into deviatoric and volumetric parts that the
 * averaged-nodal-pressure element needs (Bonet & Burton 1998, eq. 10 with
 * the volumetric variable theta): the deviatoric energy stays per tet, the
 * volumetric energy's pressure comes from the caller. */
double lce_tet_elastic_dev(const lce_mat *m, const double F[9],
                           const double E[9], double p, double Se[9])
{
    double tr = E[0] + E[4] + E[8], dd = 0.0;
    int i;
    if (m->vol_mode == LCE_VOL_J) {
        /* dJ/dE = J C^-1 = adj(C) / J */
        double J = lce_mat3_det(F), C[9], Ci[9];
        for (i = 0; i < 9; i++)
            C[i] = 2.0 * E[i] + ((i % 4) == 0 ? 1.0 : 0.0);
        mat3_inverse(C, J * J, Ci);
        for (i = 0; i < 9; i++) {
            double dev = E[i] - ((i % 4) == 0 ? tr / 3.0 : 0.0);
            dd += dev * dev;
            Se[i] = p * J * Ci[i] + 2.0 * m->mu * dev;
        }
    } else {
        for (i = 0; i < 9; i++) {
            double dev = E[i] - ((i % 4) == 0 ? tr / 3.0 : 0.0);
            dd += dev * dev;
            Se[i] = ((i % 4) == 0 ? p : 0.0) + 2.0 * m->mu * dev;
        }
    }
    return m->mu * dd;
}

/* Eq. 2, local terms, per unit reference volume:
 *   -alpha E:(Q - Q0) + beta |Q - Q0|^2;  dW/dE = -alpha (Q - Q0). */
double lce_tet_nematic(const lce_mat *m, const double E[9], const double n[3],
                       double Spk[9])
{
    double Q[9], eq = 0.0, qq = 0.0;
    int i;
    lce_q_tensor(m->S, n, Q);
    for (i = 0; i < 9; i++) {
        double dq = Q[i] - m->Q0[i];
        eq += E[i] * dq;
        qq += dq * dq;
        Spk[i] -= m->alpha * dq;
    }
    return -m->alpha * eq + m->beta * qq;
}

/* Velocity-gradient damping (paper: "force which depends on the local
 * velocity gradient", isotropic, director-independent).  Frame-indifferent
 * Kelvin-Voigt form: S_v = 2 eta Edot, Edot = sym(F^T Fdot), so a rigid
 * rotation dissipates nothing. */
double lce_tet_viscous(const lce_mat *m, const double F[9],
                       const double Fdot[9], double Spk[9])
{
    double d = 0.0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double ed = 0.5 * (F[i] * Fdot[j] + F[3 + i] * Fdot[3 + j] +
                               F[6 + i] * Fdot[6 + j] + Fdot[i] * F[j] +
                               Fdot[3 + i] * F[3 + j] + Fdot[6 + i] * F[6 + j]);
            Spk[3 * i + j] += 2.0 * m->eta * ed;
            d += ed * ed;
        }
    return 2.0 * m->eta * d;
}

void lce_tet_forces(double vol0, const double dminv[9], const double F[9],
                    const double Spk[9], double f[4][3])
{
    double P[9];
    int i, k;
    lce_mat3_mul(F, Spk, P);
    for (i = 0; i < 3; i++) {
        double s0 = 0.0;
        for (k = 0; k < 3; k++) {
            double fk = -vol0 * (P[3 * i] * dminv[3 * k] +
                                 P[3 * i + 1] * dminv[3 * k + 1] +
                                 P[3 * i + 2] * dminv[3 * k + 2]);
            f[k + 1][i] = fk;
            s0 -= fk;
        }
        f[0][i] = s0;
    }
}
