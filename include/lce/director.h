/*
 * director.h -- the director minimiser (NOTES "Director relaxation is exact
 * and cheap"; src/README.md section 5).
 *
 * With Q = S/2 (3 n n - I) the energy of element p as a function of its unit
 * director (strain and neighbours fixed) is  -n.M.n + const  with
 *   M = V [ (3 S alpha / 2) E + (9 S^2 beta / 2) n0 n0 ]
 *       + (9 S^2 / 2) sum_q w_pq n_q n_q,
 * so the minimiser is the eigenvector of the largest eigenvalue of M.
 */
#ifndef LCE_DIRECTOR_H
#define LCE_DIRECTOR_H

/* A relaxation move is made only if it lowers the element's energy by more
 * than this times sum_ij |M_ij| (round-off of n.M.n is ~1e-16 of that):
 * near a degenerate top eigenvalue the solver's answer is defined only to
 * ~eps/gap, and moving on noise would make the sweeps cycle.  A move
 * skipped by it is smaller than ~sqrt(eps * |M| / gap) rad.  The gain is
 * the change of the Rayleigh quotient n.M.n / |n|^2, formed from the move
 * itself (hotloop.c): a stored director's norm is 1 only to its rounding,
 * and n.M.n alone would count that as a gain or a loss. */
/* (overridable for experiments: src/README.md section 7 measures what the
 * threshold costs a fast vibration) */
#ifndef LCE_RELAX_GAIN_EPS
#define LCE_RELAX_GAIN_EPS 1e-15
#endif

/* Eigenvalues of symmetric A, descending (closed form, trigonometric). */
void lce_sym3_eigenvalues(const double A[9], double lam[3]);

/* Principal stretches of a deformation gradient F (row-major,
 * F[3*i+j] = dx_i/dX_j), descending: the square roots of the eigenvalues of
 * C = F^T F (no unit; a singular F has a zero stretch, round-off below 0 is
 * taken as 0).  lce homog and the VTK writers use it. */
void lce_principal_stretches(const double F[9], double s[3]);

/* Unit eigenvector of the largest eigenvalue of symmetric A, with the sign
 * that makes it agree with prev (and, where the top eigenvalue is
 * degenerate, the vector of the top eigenspace closest to prev).  Returns
 * the eigenvalue gap lam1 - lam2 (>= 0). */
double lce_director_solve(const double A[9], const double prev[3],
                          double n[3]);

/* Adds c * u u^T into A. */
void lce_sym3_add_outer(double A[9], double c, const double u[3]);

#endif
