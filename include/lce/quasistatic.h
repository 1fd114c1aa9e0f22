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
    int32_t iters;      /* force evaluations (FIRE: one per iteration;
                           L-BFGS: one per line-search trial) */
    int converged;      /* 1 if the balance test passed within qs_max_iter */
    double residual;    /* largest free nodal force at the end, N */
    double force_tol;   /* the force it had to be below, N */
    double max_dn;      /* director change of the last iteration, rad */
    int32_t resets;     /* FIRE restarts (power F.v <= 0); L-BFGS:
                           history dropped (not a descent direction) */
    int32_t steps;      /* L-BFGS: accepted steps (iterations) */
    int32_t fallbacks;  /* L-BFGS: line searches that failed and were
                           followed by FIRE iterations */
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

/* FIRE from the current state (its forces w->fx.. current, *e_pot and
 * *dn the energy and director change of their evaluation as
 * lce_world_static_forces gives them; velocities zero) until the balance
 * test passes (info->converged = 1, info->residual) or max_it force
 * evaluations, counted in *used; *e_pot and *dn then those of the last
 * evaluation; ends at rest.  Returns -1, or a tet found inverted (the
 * state is then the inverted one: the caller restores).  The minimiser of
 * solver = fire, and L-BFGS's fallback. */
int32_t lce_qs_fire(lce_world *w, int32_t max_it, double *e_pot, double *dn,
                    lce_qs_info *info, int32_t *used);

/* Preconditioned L-BFGS (src/lbfgs.c, src/README.md section 13) from the
 * current state, under the same contract as lce_qs_fire (e_pot: the
 * energy of the current forces' evaluation, J): the minimiser of solver =
 * lbfgs.  A line search that fails hands over to FIRE for a few
 * iterations (info->fallbacks); *used may exceed max_it by one (the
 * return to the last accepted point when the bound cuts a line search). */
int32_t lce_qs_lbfgs(lce_world *w, int32_t max_it, double e_pot, double *dn,
                     lce_qs_info *info, int32_t *used);

/* solver = lbfgs's preconditioner for w built (or found current): 0, or
 * LCE_ERR_CAPACITY when K0's factor exceeds LCE_CHOL_BLOCKS (d says how
 * to rebuild).  lce_qs_increment calls it before each increment. */
int lce_qs_lbfgs_prepare(lce_world *w, lce_diag *d);

/* solver = lbfgs's factor refactored as the tangent of the current state
 * (unless it is that already), for a caller that needs a preconditioner
 * at a given state (src/mode.c): 0, or LCE_ERR_CAPACITY as above. */
int lce_qs_lbfgs_refactor(lce_world *w, lce_diag *d);

/* The minimisers' vectors (3 entries per node, node order: x y z of node
 * i at 3i..).  lce_qs_dof_free: 1 if direction c of node i is free (not
 * driven, and not a roller's x).  lce_qs_gradient: g <- minus the free
 * nodal forces w->fx.. (0 on fixed directions), N; returns max |g|.
 * lce_qs_positions: x <- the node positions, m.  lce_qs_move: the free
 * directions of the nodes moved to x0 + a d (the fixed ones left). */
int lce_qs_dof_free(const lce_world *w, int32_t i, int c);
double lce_qs_gradient(const lce_world *w, double *g);
void lce_qs_positions(const lce_world *w, double *x);
void lce_qs_move(lce_world *w, const double *x0, const double *d, double a);

/* v <- P^-1 v with solver = lbfgs's preconditioner (3 entries per node;
 * fixed directions stay 0). */
void lce_qs_lbfgs_precond(lce_world *w, double *v);

/* Tet t's blocks (a, b = 0..3, as chol.h's lce_chol_rows_fn) of the
 * tangent stiffness of the relaxed energy at the current positions and
 * directors, the preconditioner of lbfgs_tangent (src/lbfgs.c), N/m. */
void lce_qs_tangent_rows(const lce_world *w, int32_t t, int a,
                         double blk[4][9]);

/* The mean node spacing a, a^3 the mean reference volume per node, m. */
double lce_qs_node_spacing(const lce_world *w);

/* The largest nodal force on a free degree of freedom of the current
 * forces w->fx.. (a roller: y and z only), N. */
double lce_qs_residual(const lce_world *w);

/* The balance tolerance on that force: qs_tol mu a^2, a^3 the mean
 * reference volume per node, N. */
double lce_qs_force_tol(const lce_world *w);

/* The threads of the solvers' node loops: w->hot_parts, the element
 * pass's partitions (scene key threads; in parallel under make OMP=1). */
int lce_qs_threads(const lce_world *w);

/* The round-off floor of the balance: positions rounded to this build's
 * lce_coord (relative eps_c, at |x| up to xmax) give strains wrong by
 * ~eps_c xmax / a, the element arithmetic in lce_real (eps_r, with F near
 * I) by ~eps_r more, and nodal forces by B a^2 times their sum, N.  A
 * balance tolerance below it cannot be met reliably. */
double lce_qs_force_floor(const lce_world *w);

#endif
