/*
 * director.c -- exact minimiser of one element's director: the top
 * eigenvector of a symmetric 3x3 matrix (see include/lce/director.h for the
 * derivation of M).  Closed-form eigenvalues (Smith 1961, trigonometric
 * solution of the characteristic cubic), eigenvector from the cross products
 * of the rows of A - lam1 I, one shifted power step to polish it.
 */
#include "lce/director.h"

#include <math.h>

void lce_sym3_add_outer(double A[9], double c, const double u[3])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            A[3 * i + j] += c * u[i] * u[j];
}

void lce_sym3_eigenvalues(const double A[9], double lam[3])
{
    double m = (A[0] + A[4] + A[8]) / 3.0;
    double a = A[0] - m, b = A[4] - m, c = A[8] - m;
    double p1 = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
    double p = (a * a + b * b + c * c + 2.0 * p1) / 6.0;
    double q, r, phi, sp;
    if (p <= 1e-300) {
        lam[0] = lam[1] = lam[2] = m;
        return;
    }
    sp = sqrt(p);
    /* det(A - mI) / 2 */
    q = 0.5 * (a * (b * c - A[5] * A[5]) - A[1] * (A[1] * c - A[5] * A[2]) +
               A[2] * (A[1] * A[5] - b * A[2]));
    r = q / (p * sp);
    if (r <= -1.0)
        phi = 1.0471975511965977462;
    else if (r >= 1.0)
        phi = 0.0;
    else
        phi = acos(r) / 3.0;
    lam[0] = m + 2.0 * sp * cos(phi);
    lam[2] = m + 2.0 * sp * cos(phi + 2.0943951023931954923);
    lam[1] = 3.0 * m - lam[0] - lam[2];
}

void lce_principal_stretches(const double F[9], double s[3])
{
    double C[9];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = 0.0;
            for (k = 0; k < 3; k++)
                C[3 * i + j] += F[3 * k + i] * F[3 * k + j];
        }
    lce_sym3_eigenvalues(C, s);
    for (i = 0; i < 3; i++)
        s[i] = s[i] > 0.0 ? sqrt(s[i]) : 0.0;
}

/* Unit vector along the largest cross product of the rows of B (a rank-<=2
 * matrix whose null space is wanted); returns its squared norm before
 * normalisation. */
static double null_vector(const double B[9], double v[3])
{
    const double *r0 = B, *r1 = B + 3, *r2 = B + 6;
    double c[3][3], best = -1.0;
    int k, bk = 0;
    c[0][0] = r0[1] * r1[2] - r0[2] * r1[1];
    c[0][1] = r0[2] * r1[0] - r0[0] * r1[2];
    c[0][2] = r0[0] * r1[1] - r0[1] * r1[0];
    c[1][0] = r0[1] * r2[2] - r0[2] * r2[1];
    c[1][1] = r0[2] * r2[0] - r0[0] * r2[2];
    c[1][2] = r0[0] * r2[1] - r0[1] * r2[0];
    c[2][0] = r1[1] * r2[2] - r1[2] * r2[1];
    c[2][1] = r1[2] * r2[0] - r1[0] * r2[2];
    c[2][2] = r1[0] * r2[1] - r1[1] * r2[0];
    for (k = 0; k < 3; k++) {
        double s = c[k][0] * c[k][0] + c[k][1] * c[k][1] + c[k][2] * c[k][2];
        if (s > best) {
            best = s;
            bk = k;
        }
    }
    if (best > 0.0) {
        double s = 1.0 / sqrt(best);
        v[0] = c[bk][0] * s;
        v[1] = c[bk][1] * s;
        v[2] = c[bk][2] * s;
    }
    return best;
}

static void normalise(double v[3])
{
    double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (s > 0.0) {
        v[0] /= s;
        v[1] /= s;
        v[2] /= s;
    }
}

double lce_director_solve(const double A[9], const double prev[3], double n[3])
{
    double lam[3], B[9], scale, gap, t[3];
    int i;
    lce_sym3_eigenvalues(A, lam);
    scale = fabs(lam[0]) + fabs(lam[2]) + 1e-300;
    gap = lam[0] - lam[1];
    n[0] = prev[0];
    n[1] = prev[1];
    n[2] = prev[2];
    if (lam[0] - lam[2] <= 1e-12 * scale)
        return 0.0; /* isotropic: every direction is a minimiser; keep prev */
    if (gap > 1e-7 * scale) {
        for (i = 0; i < 9; i++)
            B[i] = A[i] - ((i % 4) == 0 ? lam[0] : 0.0);
        if (null_vector(B, n) <= 0.0) {
            n[0] = prev[0];
            n[1] = prev[1];
            n[2] = prev[2];
        }
    } else {
        /* lam1 ~ lam2: the top eigenspace is the plane normal to the
         * eigenvector of lam3; take prev's projection onto it. */
        double v3[3], d;
        for (i = 0; i < 9; i++)
            B[i] = A[i] - ((i % 4) == 0 ? lam[2] : 0.0);
        if (null_vector(B, v3) > 0.0) {
            d = prev[0] * v3[0] + prev[1] * v3[1] + prev[2] * v3[2];
            n[0] = prev[0] - d * v3[0];
            n[1] = prev[1] - d * v3[1];
            n[2] = prev[2] - d * v3[2];
            if (n[0] * n[0] + n[1] * n[1] + n[2] * n[2] < 1e-24) {
                /* prev is the lam3 direction: any unit vector normal to it */
                double e[3] = {1.0, 0.0, 0.0};
                if (fabs(v3[0]) > 0.9) {
                    e[0] = 0.0;
                    e[1] = 1.0;
                }
                d = e[0] * v3[0] + e[1] * v3[1] + e[2] * v3[2];
                n[0] = e[0] - d * v3[0];
                n[1] = e[1] - d * v3[1];
                n[2] = e[2] - d * v3[2];
            }
        }
    }
    normalise(n);
    /* polish: one power step on A - lam3 I (spectrum lam1-lam3 >= lam2-lam3
     * >= 0), which shrinks the error by (lam2-lam3)/(lam1-lam3) */
    for (i = 0; i < 3; i++)
        t[i] = A[3 * i] * n[0] + A[3 * i + 1] * n[1] + A[3 * i + 2] * n[2] -
               lam[2] * n[i];
    if (t[0] * t[0] + t[1] * t[1] + t[2] * t[2] > 0.0) {
        n[0] = t[0];
        n[1] = t[1];
        n[2] = t[2];
        normalise(n);
    }
    if (n[0] * prev[0] + n[1] * prev[1] + n[2] * prev[2] < 0.0) {
        n[0] = -n[0];
        n[1] = -n[1];
        n[2] = -n[2];
    }
    return gap;
}
