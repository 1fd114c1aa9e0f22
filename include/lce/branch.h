/*
 * branch.h -- branch switching for the quasi-static pull (scene key
 * qs_branch = mode; src/branch.c, src/README.md section 15; issue 20).
 *
 * A minimiser stops where the forces balance, and a symmetric state past
 * its threshold is balanced: a saddle of the energy.  Started on it (the
 * unrotated film at 90 degrees), L-BFGS and FIRE stay there until round-off
 * or the mesh's irregularity grows enough to push them off, which on a
 * smooth mesh is several percent of strain later (tools/BENCH.md "Selected
 * counts on the two mesh sequences": 13.5% against a threshold of 10.1% at
 * 1e-3 N).  A path-following code checks the stability of each converged
 * increment and, at a saddle, steps onto the branch below it ("branch
 * switching": Riks 1979; Wriggers, Nonlinear Finite Element Methods,
 * section 7.4): here the lowest eigenpair (lambda, v) of the relaxed
 * energy's Hessian H by LOBPCG (src/mode.c, warm-started from the last
 * check's mode), and when lambda < 0 a line search along +-v for the
 * lowest energy, then L-BFGS to the new balance.  The step follows the
 * critical mode, the pattern that grows first at the threshold, so the
 * state the pull selects is the one linear stability predicts, not the
 * one round-off picks.
 */
#ifndef LCE_BRANCH_H
#define LCE_BRANCH_H

#include "lce/sim.h"

/* What one check did. */
typedef struct lce_branch_info {
    int unstable;       /* the Rayleigh quotient went below 0: a saddle
                           (a proof: it bounds the lowest eigenvalue
                           from above, converged or not) */
    int resolved;       /* the residual met 1e-2; a positive lambda not
                           resolved shows nothing (the true lowest can
                           lie below 0) */
    int switched;       /* left it: a new balance at lower energy */
    double lambda;      /* the lowest eigenvalue found, N/m */
    double residual;    /* its |H v - lambda v| / |lambda| */
    int32_t iters;      /* LOBPCG iterations */
    double u0;          /* energy at the balanced state checked, J (0
                           when stable: not measured) */
    double u1;          /* energy after the switch (u0 if none), J */
    double step;        /* largest nodal move of the line search's best
                           point, m */
    int32_t evals;      /* L-BFGS force evaluations of the new balance */
    int converged;      /* that balance met the test within qs_max_iter */
} lce_branch_info;

/* Forgets the warm start (a new run, or a new world). */
void lce_branch_reset(void);

/* The warm start a checkpoint carries (src/checkpoint.c): the last check's
 * mode, unit, 3 per node in node order, and its node count (0: none). */
int32_t lce_branch_mode_nodes(void);
const double *lce_branch_mode(void);
/* A restart's: the buffer for n_nodes nodes' mode, which becomes the warm
 * start (the caller fills it). */
double *lce_branch_mode_restore(int32_t n_nodes);

/* At w's balanced state after an increment (solver = lbfgs, its factor
 * current): the lowest eigenpair of H (at most p.qs_branch_iters LOBPCG
 * iterations, relative residual 1e-2); if lambda < 0, the lowest energy
 * on x0 + a v over a = +-2^k a_1 (a_1 a sixteenth of a node spacing at
 * v's largest node, doubled while the energy falls), then L-BFGS from
 * there.  The switch is kept if it ends balanced (or unbalanced but
 * lower) below u0; else the state at the call is restored (positions,
 * director, velocities, forces), as it is when lambda >= 0.  After a
 * switch the velocities are 0 (the next increment's guess is the affine
 * stretch of the new state).  Counts in w->qs_checks, qs_switches,
 * qs_unresolved (checks with lambda >= 0 whose residual stayed above
 * 1e-2), qs_switch_first, and brackets the threshold in qs_stable_last,
 * qs_unstable_first.  Returns 0, or an error code from the minimiser (an
 * element inverted in the new balance: the state is restored, d says
 * where). */
int lce_branch_check(lce_world *w, lce_branch_info *bi, lce_diag *d);

#endif
