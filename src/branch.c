/*
 * branch.c -- branch switching at a saddle of the quasi-static pull
 * (include/lce/branch.h; scene key qs_branch = mode; src/README.md
 * section 15).
 *
 * After an increment has balanced at x0 (forces below qs_tol, director at
 * its minimum), the state is a minimum of the relaxed energy U(x) =
 * min_n U(x, n) only if the Hessian H = d^2U/dx^2 has no negative
 * eigenvalue.  Its lowest pair (lambda, v) comes from src/mode.c's LOBPCG
 * (H v by differences of the forces, the director relaxed exactly at each
 * point, the neighbour term in).  Near a saddle
 *     U(x0 + a v) = U(x0) + lambda a^2 / 2 + O(a^3),
 * so for lambda < 0 the energy falls along v, by symmetry equally along
 * -v at a symmetric saddle (the two senses of the director's rotation).
 * The step: U at a = +-a_1 (a_1 a sixteenth of a node spacing at v's
 * largest node), the lower sign, then a doubled while U falls; L-BFGS
 * from the lowest point to the new balance.  A descent method started
 * below U(x0) cannot come back to the saddle, so the pull continues on a
 * branch below it: the one the critical mode leads to.
 */
#include "lce/branch.h"

#include "lce/mode.h"
#include "lce/quasistatic.h"

#include <math.h>
#include <string.h>

#define BRANCH_TOL 1e-2        /* LOBPCG's relative residual: an
                                  eigenvalue within 1% of the one found */
#define BRANCH_A1 (1.0 / 16.0) /* the first trial move, node spacings */
#define BRANCH_DOUBLINGS 10    /* trial moves up to 2^10 a_1: 64 spacings */
#define BRANCH_SWEEPS 20000    /* director sweeps per trial point at most */
#ifndef BRANCH_RELAX_TOL
#define BRANCH_RELAX_TOL 1e-11 /* the products' director tolerance, rad.
                                  The residual is relative to the lowest
                                  |lambda|, a near-cancellation: at 1e-9
                                  its noise held it at 0.03-0.5 (film_
                                  thin2c, 1e-3 N, 10-13.5%: 0 of 6
                                  positive checks resolved in 60
                                  iterations, lambda off by 13% at 11%);
                                  1e-10, 1e-11, 1e-12: all resolved in
                                  20-50, processor time 0.74, 0.82, 1.23
                                  of 1e-9's (tools/BENCH.md) */
#endif

static double b_x0[3 * LCE_MAX_NODES]; /* the balanced state's positions */
static double b_v[3 * LCE_MAX_NODES];  /* the last check's mode (warm
                                          start), unit */
static int32_t b_warm_nodes;           /* its node count, 0: none */

void lce_branch_reset(void) { b_warm_nodes = 0; }
int32_t lce_branch_mode_nodes(void) { return b_warm_nodes; }
const double *lce_branch_mode(void) { return b_v; }
double *lce_branch_mode_restore(int32_t n_nodes)
{
    b_warm_nodes = n_nodes;
    return b_v;
}

static void zero_velocities(lce_world *w)
{
    int32_t i;
    for (i = 0; i < w->n_nodes; i++)
        w->vx[i] = w->vy[i] = w->vz[i] = (lce_real)0;
}

/* The director of the snapshot (x0's) back in place. */
static void director_back(lce_world *w)
{
    const size_t nt = sizeof(lce_real) * (size_t)w->n_tets;
    memcpy(w->nx, w->gnx, nt);
    memcpy(w->ny, w->gny, nt);
    memcpy(w->nz, w->gnz, nt);
}

/* The state of the call back: positions x0, its director and velocities,
 * its forces and reaction (evaluated at rest: no viscous term, as the
 * minimiser's last evaluation had none). */
static void state_back(lce_world *w)
{
    const size_t nn = sizeof(lce_real) * (size_t)w->n_nodes;
    lce_qs_move(w, b_x0, b_v, 0.0);
    director_back(w);
    w->w_relax = w->g_w_relax;
    zero_velocities(w);
    (void)lce_world_forces(w);
    memcpy(w->vx, w->gvx, nn);
    memcpy(w->vy, w->gvy, nn);
    memcpy(w->vz, w->gvz, nn);
}

/* U at x0 + a v, the director relaxed from x0's (relax_tol), J; *bad a
 * tet with det F <= 0 there, else -1. */
static double line_energy(lce_world *w, double a, int32_t *bad)
{
    lce_diag dd;
    double e_pot, dn;
    lce_qs_move(w, b_x0, b_v, a);
    director_back(w);
    if (w->p.nematic) /* to the products' tolerance: the energy's fall
                         near the saddle, lambda a^2 / 2, is ~1e-5 of U at
                         a_1, and relax_tol's (1e-3 rad) error is not */
        (void)lce_world_relax_exact(w, BRANCH_SWEEPS, BRANCH_RELAX_TOL, &dd);
    *bad = lce_world_static_forces(w, &e_pot, &dn);
    return *bad >= 0 ? HUGE_VAL : lce_world_energy(w);
}

int lce_branch_check(lce_world *w, lce_branch_info *bi, lce_diag *d)
{
    const int32_t n3 = 3 * w->n_nodes;
    lce_mode_one e;
    const double *v;
    double vmax = 0.0, a1, sign = 1.0, a_best = 0.0, e_best, e_pot, dn;
    int32_t k, bad;
    lce_qs_info info;
    int32_t used = 0;
    memset(bi, 0, sizeof *bi);
    lce_world_snapshot(w);
    zero_velocities(w); /* H of the potential: no viscous force */
    w->qs_checks++;
    bi->unstable = lce_mode_lowest(w, b_warm_nodes == w->n_nodes ? b_v : NULL,
                                   w->p.qs_branch_iters, BRANCH_TOL,
                                   BRANCH_RELAX_TOL, &e);
    bi->lambda = e.lambda;
    bi->residual = e.residual;
    bi->resolved = e.converged; /* residual <= BRANCH_TOL */
    if (!bi->unstable && !bi->resolved)
        w->qs_unresolved++; /* the Rayleigh quotient is an upper bound:
                               positive and unconverged proves nothing */
    bi->iters = e.iters;
    v = lce_mode_vector(0);
    for (k = 0; k < n3; k++) {
        b_v[k] = v[k];
        if (fabs(v[k]) > vmax)
            vmax = fabs(v[k]);
    }
    b_warm_nodes = w->n_nodes;
    if (w->qs_unstable_first < 0.0) { /* the threshold's bracket */
        if (bi->unstable)
            w->qs_unstable_first = lce_world_strain(w);
        else
            w->qs_stable_last = lce_world_strain(w);
    }
    lce_qs_positions(w, b_x0); /* lce_mode_lowest left them at x0 */
    if (!bi->unstable || !(vmax > 0.0)) {
        state_back(w);
        return LCE_OK;
    }
    bi->u0 = bi->u1 = line_energy(w, 0.0, &bad); /* U(x0) measured as the
                                                    line's points are */
    /* the line search: both signs at a_1, then the lower one doubled */
    a1 = BRANCH_A1 * lce_qs_node_spacing(w) / vmax;
    {
        const double ep = line_energy(w, a1, &bad);
        const double em = line_energy(w, -a1, &bad);
        sign = em < ep ? -1.0 : 1.0;
        e_best = fmin(ep, em);
        a_best = a1;
    }
    for (k = 1; k <= BRANCH_DOUBLINGS; k++) {
        const double a = a1 * (double)(1L << k);
        const double ek = line_energy(w, sign * a, &bad);
        if (bad >= 0)
            break;
        if (ek < e_best)
            e_best = ek, a_best = a;
        else if (e_best < bi->u0)
            break; /* past the line's minimum */
    }
    w->w_relax = w->g_w_relax; /* the trial relaxations are no work */
    if (!(e_best < bi->u0)) { /* no descent found: lambda ~ 0 in noise */
        state_back(w);
        return LCE_OK;
    }
    bi->step = a_best * vmax;
    (void)line_energy(w, sign * a_best, &bad);
    (void)lce_world_static_forces(w, &e_pot, &dn);
    memset(&info, 0, sizeof info);
    bad = lce_qs_lbfgs(w, w->p.qs_max_iter, e_pot, &dn, &info, &used);
    w->qs_iters += used;
    bi->evals = used;
    bi->converged = info.converged;
    if (bad >= 0) {
        state_back(w);
        return lce_diag_set(d, LCE_ERR_UNSTABLE, "qs_branch: det F <= 0 in "
                            "tet %ld in the balance after the switch at "
                            "strain %.6g; state restored", (long)bad,
                            lce_world_strain(w));
    }
    bi->u1 = lce_world_energy(w);
    if (!(bi->u1 < bi->u0)) { /* came back up: not a switch */
        bi->u1 = bi->u0;
        state_back(w);
        return LCE_OK;
    }
    bi->switched = 1;
    if (!info.converged)
        w->qs_unconverged++;
    w->qs_switches++;
    if (w->qs_switch_first < 0.0)
        w->qs_switch_first = lce_world_strain(w);
    zero_velocities(w);
    return LCE_OK;
}
