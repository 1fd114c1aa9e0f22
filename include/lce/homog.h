/*
 * homog.h -- the homogeneous single-material-point oracle: uniaxial stretch
 * along x with every other component of F free: lateral faces traction-free,
 * shear free; minimised over F and the director.
 */
#ifndef LCE_HOMOG_H
#define LCE_HOMOG_H

#include <stdio.h>
#include "lce/model.h"

typedef struct lce_homog_point {
    double strain;      /* F_xx - 1 */
    double stress;      /* P_xx, first Piola-Kirchhoff = engineering, Pa */
    double phi_deg;     /* lab-frame director angle from its initial one */
    double F[9];        /* the minimising deformation gradient (row-major) */
    double n[3];        /* body-frame director */
    double energy;      /* energy density at the minimum, J/m^3 */
} lce_homog_point;

/* Sweeps strain 0, de, 2de, ... emax (continuation from the previous
 * minimum); writes up to cap points into out, *n_out their number. */
int lce_homog_sweep(const lce_params *p, double emax, double de,
                    lce_homog_point *out, int cap, int *n_out, lce_diag *d);

/* Energy density W(F, n) of the model at one material point, J/m^3
 * (elastic + coupling + memory; no neighbour term). */
double lce_homog_energy(const lce_params *p, const double F[9],
                        const double n[3]);

#endif
