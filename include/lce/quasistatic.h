/*
 * quasistatic.h -- the quasi-static solver (scene key solver = fire): the
 * applied strain grows in increments, and after each the body is brought
 * to a force balance (with the director at its minimum) by FIRE
 * minimisation of the potential energy.  No inertia, no viscosity, no pull
 * speed: the rate-independent limit of the paper's experiments, an
 * accelerator to be measured against the dynamic reference
 * (tools/BENCH.md "Speed against error").  src/README.md section 13.
 */
#ifndef LCE_QUASISTATIC_H
#define LCE_QUASISTATIC_H

#include "lce/sim.h"

/* What one increment did. */
typedef struct lce_qs_info {
    int32_t iters;      /* FIRE iterations (force evaluations) */
    int converged;      /* 1 if the balance test passed within qs_max_iter */
    double residual;    /* largest free nodal force at the end, N */
    double force_tol;   /* the force it had to be below, N */
    double max_dn;      /* director change of the last iteration, rad */
    int32_t resets;     /* FIRE restarts (power F.v <= 0) */
    int32_t cuts;       /* times the increment was halved after an
                           element inverted in it */
} lce_qs_info;

/* Raises the applied strain by de (film: clamp separation; disk: rim
 * radius; through w->t, the time the pull would take at p.speed) and
 * minimises: FIRE (Bitzek et al., PRL 97, 170201 (2006); the semi-implicit
 * "FIRE 2.0" form of Guenole et al., Comput. Mater. Sci. 175, 109584
 * (2020)) on the free degrees of freedom with the lumped masses, time
 * steps up to the stability limit, one director relaxation step per force
 * evaluation (the first guess: the secant along the last increment, or an
 * affine stretch at the start).  Ends with the velocities holding the
 * quasi-static rate (x_new - x_old) / (t_new - t_old) of the free nodes
 * (driven ones 0), w->step one more, the clamp work
 * (trapezoid on the reaction) booked in w->w_clamp and w->qs_iters,
 * w->qs_unconverged updated.  If an element inverts, the increment goes
 * back to its start and is redone in halves from rest (load-step
 * cutback, up to 6 halvings, w->qs_cuts); LCE_ERR_UNSTABLE if it still
 * inverts, with the state the last balanced one. */
int lce_qs_increment(lce_world *w, double de, lce_qs_info *info,
                     lce_diag *d);

/* The largest nodal force on a free degree of freedom of the current
 * forces w->fx.. (a roller: y and z only), N. */
double lce_qs_residual(const lce_world *w);

/* The balance tolerance on that force: qs_tol mu a^2, a^3 the mean
 * reference volume per node, N. */
double lce_qs_force_tol(const lce_world *w);

/* The round-off floor of the balance: positions rounded to this build's
 * lce_coord (relative eps_c, at |x| up to xmax) give strains wrong by
 * ~eps_c xmax / a, the element arithmetic in lce_real (eps_r, with F near
 * I) by ~eps_r more, and nodal forces by B a^2 times their sum, N.  A
 * balance tolerance below it cannot be met reliably. */
double lce_qs_force_floor(const lce_world *w);

#endif
