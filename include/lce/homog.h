/*
 * homog.h -- the homogeneous single-material-point oracle: uniaxial stretch
 * along x with every other component of F free: lateral faces traction-free,
 * shear free; minimised over F and the director.
 */
#ifndef LCE_HOMOG_H
#define LCE_HOMOG_H

#include <stdio.h>
#include "lce/model.h"

/* det F at or below which a point counts as collapsed.  The minimiser keeps
 * det F > 0 (F upper triangular with positive diagonal: every C = F^T F
 * has one such F), and the energy depends on C only, so a state "through"
 * det F = 0 shows as det F pinned near 0+ (the St Venant-Kirchhoff
 * collapse, ~34.5% at 90 degrees: shared/NOTES.md).  There the polar
 * rotation, and with it phi, is undefined. */
#define LCE_HOMOG_COLLAPSED_J 1e-6

typedef struct lce_homog_point {
    double strain;      /* F_xx - 1 */
    double stress;      /* P_xx, first Piola-Kirchhoff = engineering, Pa */
    double phi_deg;     /* lab-frame director angle from its initial one,
                           degrees; NAN on a collapsed point */
    double F[9];        /* the minimising deformation gradient (row-major) */
    double n[3];        /* body-frame director */
    double energy;      /* energy density at the minimum, J/m^3 */
    double J;           /* det F (no unit) */
    double stretch[3];  /* principal stretches, sqrt of the eigenvalues of
                           F^T F, descending (no unit) */
    int collapsed;      /* 1 if J <= LCE_HOMOG_COLLAPSED_J */
} lce_homog_point;

/* The load of a sweep: uniaxial along x (lateral faces free, shear free),
 * or equibiaxial in the xy plane (F_xx = F_yy = 1 + e, F_xy = 0; the z
 * face free: the uniformly pulled disk, src/README.md section 11b). */
typedef enum lce_homog_load {
    LCE_HOMOG_UNIAXIAL = 0,
    LCE_HOMOG_BIAXIAL = 1
} lce_homog_load;

/* Sweeps strain 0, de, 2de, ... emax (continuation from the previous
 * minimum); writes up to cap points into out, *n_out their number.
 * Uniaxial; stress = P_xx. */
int lce_homog_sweep(const lce_params *p, double emax, double de,
                    lce_homog_point *out, int cap, int *n_out, lce_diag *d);

/* The same under the given load; biaxial: strain = F_xx - 1 = F_yy - 1,
 * stress = P_xx = P_yy (the engineering in-plane stress, Pa). */
int lce_homog_sweep_load(const lce_params *p, lce_homog_load load,
                         double emax, double de, lce_homog_point *out,
                         int cap, int *n_out, lce_diag *d);

/* Energy density W(F, n) of the model at one material point, J/m^3
 * (elastic + coupling + memory; no neighbour term). */
double lce_homog_energy(const lce_params *p, const double F[9],
                        const double n[3]);

#endif
