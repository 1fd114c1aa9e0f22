/*
 * stability.h -- the explicit step's stability limit (src/stability.c,
 * src/README.md section 8).
 */
#ifndef LCE_STABILITY_H
#define LCE_STABILITY_H

#include "lce/sim.h"

/* Sets w->dt_limit, s: 2 / omega_max lowered by the viscous damping, from
 * power iterations on the force kernel at the reference state (the world's
 * masses, drive flags and reference data must be set; positions and
 * velocities are left at the reference state, at rest).  LCE_ERR_RANGE if
 * the limit leaves double's range, LCE_ERR_GEOMETRY if no node is free. */
int lce_stability_limit(lce_world *w, lce_diag *d);

#endif
