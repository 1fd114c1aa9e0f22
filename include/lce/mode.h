/*
 * mode.h -- a balanced state's stability: the lowest eigenpairs of the
 * Hessian of its relaxed energy (issue 20; `lce mode`, src/mode.c,
 * src/README.md section 14).
 *
 * A balanced state x0 of the relaxed energy U(x) = min_n U(x, n) (the
 * director at its minimum for the positions) is a minimum when every
 * eigenvalue of the Hessian H = d^2U/dx^2 over the free degrees of freedom
 * is positive, a saddle when one is negative; the eigenvector of the
 * lowest is the way the state softens first.  H is applied by central
 * differences of the forces with the director relaxed exactly at each
 * point, so it holds every term of the model (the neighbour term too,
 * which the factored tangent of solver = lbfgs leaves out), and the
 * lowest eigenpairs are found by LOBPCG in the Euclidean metric,
 * preconditioned by that tangent's factor.  Each mode's pattern is read by
 * the stripe measure: each tet's director given the sense of the mode's
 * director rotation (where that is above a tenth of its largest), counted
 * across the width like a relaxed state's.
 */
#ifndef LCE_MODE_H
#define LCE_MODE_H

#include "lce/analysis.h"
#include "lce/quasistatic.h"
#include "lce/stripes.h"

/* Modes found at most (each 3 doubles per node of static memory). */
#define LCE_MODE_MAX 8

typedef struct lce_mode_opts {
    lce_stripes_seed seed; /* the state: as a rung of lce stripes (n = 0:
                              the unrotated film) at seed.strain */
    int n_modes;        /* lowest eigenpairs wanted, 1 .. LCE_MODE_MAX */
    int32_t max_iter;   /* LOBPCG iterations per mode at most (2 force
                           evaluations each, with the director relaxed) */
    double tol;         /* stop when |H v - lambda v| <= tol |lambda| (v
                           unit; no unit) */
} lce_mode_opts;

/* One eigenpair. */
typedef struct lce_mode_one {
    double lambda;      /* eigenvalue of H on the free DOFs, N/m */
    double residual;    /* |H v - lambda v| / |lambda| of a fresh H v */
    int converged;      /* residual <= tol */
    int32_t iters;      /* LOBPCG iterations */
    double out_of_plane; /* share of |v|^2 in the z components */
    int count;          /* stripes of the mode's pattern: lines_med of
                           lce_analysis_measure */
    double width_ref;   /* their mean width, reference frame, m */
    double width_def;   /* the same, deformed frame (of x0), m */
    double dphi_max;    /* largest director rotation of the mode per metre
                           of its largest nodal displacement, rad/m */
    lce_analysis ana;   /* the whole measure of the pattern */
} lce_mode_one;

typedef struct lce_mode_result {
    int balanced;       /* the state x0 met the minimiser's balance test */
    double energy;      /* U(x0), J */
    double stress;      /* engineering stress at x0, Pa */
    int count;          /* the state's own stripes (the rung's count) */
    double rot_frac;    /* its volume share with sin^2 phi > 0.05 */
    int n_modes;
    lce_mode_one mode[LCE_MODE_MAX]; /* ascending eigenvalues (each found
                           in the complement of those before it) */
} lce_mode_result;

/* In a world at its reference state (as lce_world_init leaves it, load =
 * film, solver = lbfgs): balances the state o->seed describes (one
 * increment from rest, as lce stripes' rung), then finds the o->n_modes
 * lowest eigenpairs of H there, each by LOBPCG deflated against those
 * before it, and measures each mode's pattern.  The world is left at x0
 * with its relaxed director.  Returns 0, or an error code (d says what:
 * an inverted element, the factor's capacity). */
int lce_mode_find(lce_world *w, const lce_mode_opts *o, lce_mode_result *r,
                  lce_diag *d);

/* After lce_mode_find on w: hv <- H v at its state x0 (3 entries per
 * node, fixed directions 0; the central difference above; w's positions
 * and director end at x0 - h v). */
void lce_mode_hessian(lce_world *w, const double *v, double *hv);

/* Mode k of the last lce_mode_find or lce_mode_lowest (unit, 3 per
 * node), NULL if none. */
const double *lce_mode_vector(int k);

/* The lowest eigenpair of H at w's current state x0 (balanced by the
 * caller, velocities 0, solver = lbfgs's factor built: the
 * preconditioner) by LOBPCG from start (3 per node; a warm start, e.g.
 * the last increment's mode, plus 0.3 of the smooth random vector) or, if
 * NULL, by block LOBPCG of two vectors from the random vector and its
 * smoothed image (one vector from a cold start can settle on the upper
 * of two close modes: film_thin2c at 1e-3 N and 10.5%, +4.8e-3 N/m found
 * where -1.3e-2 N/m is there; the block finds it, at two products an
 * iteration); at most max_iter iterations, tol as lce_mode_opts; the director
 * relaxed to relax_tol (rad) at each point of a difference (lce mode:
 * 1e-12; the products' relative noise ~ relax_tol / (h dphi), h dphi the
 * director's move, ~1e-5 rad).  Into e
 * (lambda, residual, converged, iters, out_of_plane; no pattern) and
 * lce_mode_vector(0).  The positions end at x0, the director where the
 * last difference left it (the caller restores it).  Returns 1 if the
 * Rayleigh quotient found is negative (then H has a negative eigenvalue
 * at least that low, converged or not), else 0. */
int lce_mode_lowest(lce_world *w, const double *start, int32_t max_iter,
                    double tol, double relax_tol, lce_mode_one *e);

/* The eigenvalues (e, ascending) and eigenvectors (the columns of v) of
 * the symmetric n x n matrix a, row-major with row length ld (a and v),
 * by cyclic Jacobi rotations (Golub & Van Loan, Matrix Computations,
 * section 8.5) to off-diagonal^2 <= 1e-30 diagonal^2; a is destroyed.
 * Block LOBPCG's Rayleigh-Ritz step, and the tests' dense oracle. */
void lce_mode_jacobi(double *a, int n, int ld, double *e, double *v);

#endif
