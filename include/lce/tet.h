/*
 * tet.h -- point-wise kernels of one linear tetrahedron (libCEED style: pure
 * functions of their inputs, no I/O, no globals).
 *
 * Notation (src/README.md section 2): reference vertices X_a, current x_a,
 * Dm = [X1-X0, X2-X0, X3-X0], F = Ds Dm^-1 (row-major F[3i+j] = dx_i/dX_j),
 * grad N_k = row k of Dm^-1 (k = 1..3), grad N_0 = -(sum of the rows).
 */
#ifndef LCE_TET_H
#define LCE_TET_H

#include "lce/lce.h"

/* Material constants the stress kernel needs (a context struct). */
typedef struct lce_mat {
    double lambda;   /* Lame lambda = B - 2mu/3, Pa */
    double mu;       /* shear modulus, Pa */
    double bulk;     /* bulk modulus, Pa */
    double alpha;    /* strain-order coupling, Pa */
    double beta;     /* cross-link memory, Pa */
    double S;        /* scalar order parameter */
    double eta;      /* viscosity, Pa s */
    int vol_mode;    /* LCE_VOL_SVK or LCE_VOL_J */
    double Q0[9];    /* reference order tensor S/2 (3 n0 n0 - I) */
} lce_mat;

struct lce_params;
/* Fills m from the model parameters and the cross-link director n0 (the
 * nematic constants are zero when p->nematic is 0). */
void lce_mat_init(lce_mat *m, const struct lce_params *p, const double n0[3]);

/* Dm^-1 of a tet from its reference vertices; returns the signed volume
 * det(Dm)/6, m^3 (0 if degenerate: dminv is then left zero). */
double lce_tet_reference(double X[4][3], double dminv[9]);

/* F = Ds Dm^-1 from the four current vertex positions (xa[a][i]). */
void lce_tet_deformation(double xa[4][3], const double dminv[9],
                         double F[9]);

/* Green-Lagrange strain E = (F^T F - I)/2. */
void lce_tet_green(const double F[9], double E[9]);

/* Order tensor Q = S/2 (3 n n - I). */
void lce_q_tensor(double S, const double n[3], double Q[9]);

/* The volumetric strain of the element = anp formulation (src/anp.c):
 * theta = J - 1 (vol_mode j) or tr E (svk), so that the volumetric energy
 * density is B/2 theta^2 in both (SVK: lambda/2 (tr E)^2 + mu E:E =
 * B/2 (tr E)^2 + mu |dev E|^2 with B = lambda + 2 mu / 3). */
double lce_tet_theta(const lce_mat *m, const double F[9], const double E[9]);

/* The deviatoric part mu |dev E|^2 of the elastic energy density, J/m^3,
 * returned, and the stress Se = 2 mu dev E + p dtheta/dE, Pa, with p the
 * pressure B theta the volumetric term supplies (Pa; the element = anp
 * formulation passes the mean of its nodes' patch pressures);
 * dtheta/dE = I (svk) or J C^-1 (j).  With p = B theta(F) it is
 * lce_tet_elastic less B/2 theta^2. */
double lce_tet_elastic_dev(const lce_mat *m, const double F[9],
                           const double E[9], double p, double Se[9]);

/* Elastic energy density (eq. 1, or the J-based variant) and its second
 * Piola-Kirchhoff stress Se = dW/dE, Pa.  Returns W, J/m^3. */
double lce_tet_elastic(const lce_mat *m, const double F[9], const double E[9],
                       double Se[9]);

/* Local nematic energy density of eq. 2 (coupling + memory) for strain E
 * and director n, J/m^3; adds its stress -alpha (Q - Q0) into Spk. */
double lce_tet_nematic(const lce_mat *m, const double E[9], const double n[3],
                       double Spk[9]);

/* Viscous second Piola-Kirchhoff stress 2 eta sym(F^T Fdot) added to Spk;
 * returns the dissipation density 2 eta |Edot|^2, W/m^3. */
double lce_tet_viscous(const lce_mat *m, const double F[9],
                       const double Fdot[9], double Spk[9]);

/* Nodal forces f[a][i] = -V0 (F Spk) grad N_a. */
void lce_tet_forces(double vol0, const double dminv[9], const double F[9],
                    const double Spk[9], double f[4][3]);

/* 3x3 helpers (row-major). */
double lce_mat3_det(const double A[9]);
void lce_mat3_mul(const double A[9], const double B[9], double C[9]);
/* Rotation R of the polar decomposition A = R U (det A > 0). */
void lce_mat3_polar_rotation(const double A[9], double R[9]);

#endif
