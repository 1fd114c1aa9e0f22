/*
 * quasistatic.c -- the quasi-static solver (scene key solver = fire;
 * src/README.md section 13).
 *
 * The paper pulls at a finite speed and integrates the dynamics; when the
 * pull is slow the body passes through near-equilibrium states, and the
 * stress-strain curve is the sequence of minima of the potential energy
 *     U(x) = min_n [ W_elastic + W_nematic + W_Frank ]     (eqs. 1-2)
 * under the imposed clamp positions.  This module follows that sequence
 * directly: raise the strain by one increment, predict the free nodes by
 * the same affine stretch, then minimise U by FIRE (Fast Inertial
 * Relaxation Engine: Bitzek, Koskinen, Gaehler, Moseler & Gumbsch, PRL 97,
 * 170201 (2006); here the "FIRE 2.0" variant of Guenole et al., Comput.
 * Mater. Sci. 175, 109584 (2020), Algorithm 2 with semi-implicit Euler):
 *
 *   P = f . v
 *   P > 0: after N_delay such steps dt <- min(f_inc dt, dt_max),
 *          alpha <- f_alpha alpha
 *   P <= 0: dt <- f_dec dt (not below dt_min), alpha <- alpha_0,
 *          x <- x - dt/2 v, v <- 0                       (a restart)
 *   v <- v + dt M^-1 f
 *   v <- (1 - alpha) v + alpha |v| f / |f|               (steer downhill)
 *   x <- x + dt v
 *   f <- -dU/dx at the new x, after one director relaxation step
 *
 * i.e. damped dynamics with the lumped masses whose damping is switched
 * off while the motion goes downhill and that stops dead when it goes
 * uphill.  The director is relaxed once per force evaluation (the Rayleigh
 * step of the fast loop, hotloop.c), so it converges along with the
 * positions.  The increment is balanced when the largest free nodal force
 * is below qs_tol mu a^2 (a^3 the mean volume per node: a stress error of
 * ~qs_tol mu on a node's share of area) and the last director change is
 * below relax_tol.
 *
 * What this leaves out, by design: inertia and the viscous stress (so no
 * rate dependence: a run at any speed gives the same curve; speed only
 * maps strain to the reported time), and the dynamic selection between
 * competing minima (near the stripe threshold the minimiser follows the
 * branch it is on until it becomes unstable, where the dynamics may
 * switch earlier).  The error this makes against the dynamic reference is
 * measured in tools/BENCH.md, not assumed.
 */
#include "lce/quasistatic.h"

#include <float.h>
#include <math.h>

/* FIRE constants (Guenole et al. 2020, Table 1), except alpha_0: 0.1, the
 * value of Bitzek et al. 2006, took 2.6x fewer iterations than FIRE 2.0's
 * 0.25 on film_coarse to 30% (20k against 54k), 1.3x fewer on film_paper,
 * the same on film_medium (tools/BENCH.md "Speed against error"). */
#define FIRE_N_DELAY 5      /* downhill steps before dt may grow */
#define FIRE_F_INC 1.1      /* dt growth */
#define FIRE_F_DEC 0.5      /* dt cut on a restart */
#define FIRE_ALPHA0 0.1     /* initial steering weight */
#define FIRE_F_ALPHA 0.99   /* steering decay */
#define FIRE_DT_MIN 0.02    /* dt_min as a fraction of the start dt */
/* The step cap.  FIRE may grow dt up to the stability limit dt_limit of
 * the explicit step (stability.c), but the limit is an estimate at the
 * reference state: where it is too long for the state at hand, the
 * fastest mode grows at the cap until the power F.v turns negative, FIRE
 * restarts, dt regrows to the cap (~13 iterations) and the cycle repeats.
 * Measured on disk_coarse (vol_mode=j, to 10%): a restart every ~12
 * iterations, 645 iterations per 0.25% increment; with the cap at 0.5
 * dt_limit, 6 restarts and 138 iterations.  A fixed lower cap costs the
 * films, whose restarts are rare (film_medium 1.8x more iterations at
 * 0.5), so the cap is lowered only when that cycle is seen: the
 * FIRE_CAP_RUN-th restart near the cap (dt >= FIRE_CAP_NEAR cap) in a
 * row, each within FIRE_CAP_WINDOW iterations of the one before, sets the
 * cap to FIRE_CAP_DEC times the largest dt of those restarts (and starts
 * the count again), down to FIRE_CAP_MIN dt_limit.  "Near", not "at":
 * the equibiaxially stretched disk thins as 1/lambda^2 (vol_mode = j), and
 * its stability limit with it (the tangent's top eigenvalue: 0.81
 * dt_limit at 17% strain, 0.65 at 30%; tools/BENCH.md "FIRE on
 * disk_coarse"), so dt regrowing from each halving overshoots the true
 * limit before it reaches the cap, every restart came below the cap, and
 * the rule "at the cap" never fired: ~3,000 iterations per increment
 * past 17%, some increments unbalanced.  disk_coarse (nematic = 0) to
 * 30%: 228,982 iterations and 3 increments unbalanced at the cap, 40,579
 * and none with 0.6 (0.5: 34,962, but film_coarse and film_medium
 * +21% and +7%; 0.6 leaves their counts exactly as they were; 0.75:
 * 136,752, 3 unbalanced). */
#define FIRE_CAP_WINDOW 40
#define FIRE_CAP_NEAR 0.6
#define FIRE_CAP_RUN 3
#define FIRE_CAP_DEC 0.7
#define FIRE_CAP_MIN 0.25
/* Halvings of an increment after an element inverted in it. */
#define QS_MAX_CUTS 6

/* Threads (make OMP=1): FIRE's node loops run on w->hot_parts threads,
 * the element pass's partitions (scene key threads); each sum is cut into
 * that many contiguous ranges of nodes, summed alone and added in range
 * order, so the result is the same with or without OpenMP (and, with one
 * range, the plain sum). */
#if defined(_OPENMP)
#define NODES_PARALLEL \
    _Pragma("omp parallel for num_threads(np) if (np > 1) schedule(static)")
#define RANGES_PARALLEL \
    _Pragma("omp parallel for num_threads(np) schedule(static, 1)")
#else
#define NODES_PARALLEL
#define RANGES_PARALLEL
#endif

int lce_qs_threads(const lce_world *w)
{
    return w->hot_parts > 1 ? (int)w->hot_parts : 1;
}

/* The first node of range r of np. */
static int32_t range_lo(const lce_world *w, int r, int np)
{
    return (int32_t)((int64_t)w->n_nodes * r / np);
}

static int is_free_x(const lce_world *w, int32_t i)
{
    return w->drive[i] == LCE_NODE_FREE;
}

double lce_qs_node_spacing(const lce_world *w)
{
    double v = 0.0;
    int32_t t;
    for (t = 0; t < w->n_tets; t++)
        v += (double)w->vol0[t];
    return cbrt(v / (w->n_nodes > 0 ? w->n_nodes : 1));
}

double lce_qs_force_tol(const lce_world *w)
{
    const double a = lce_qs_node_spacing(w);
    return w->p.qs_tol * w->p.mu * a * a;
}

double lce_qs_force_floor(const lce_world *w)
{
    const double a = lce_qs_node_spacing(w);
    const double xmax = lce_world_max_coord(w);
    /* strain noise: the positions' eps_coord xmax / a, plus the element
     * arithmetic's eps_real (F near I); stress noise B times that, on area
     * a^2 */
    return a > 0.0 ? w->p.bulk * (LCE_COORD_EPS * xmax / a + LCE_REAL_EPS) *
                         a * a
                   : 0.0;
}

/* The first guess of the free nodes at the new strain.  After an increment
 * the velocities hold the quasi-static rate dx/dt of the last one, and the
 * guess is the secant x + v dt (a linear extrapolation along the path,
 * which carries the lateral contraction and any growing pattern).  At the
 * start (all at rest) the nodes follow the applied strain affinely: film,
 * x about the clamps' mid-plane; disk, x and y about the centre. */
static void predict(lce_world *w, double e_old, double e_new, double dt)
{
    const double s = (1.0 + e_new) / (1.0 + e_old);
    double cx = 0.0, cy = 0.0, lo = HUGE_VAL, hi = -HUGE_VAL;
    int32_t i;
    int moving = 0;
    for (i = 0; i < w->n_nodes && !moving; i++)
        moving = w->minv[i] > 0 && (w->vx[i] != 0 || w->vy[i] != 0 ||
                                    w->vz[i] != 0);
    if (moving) {
        for (i = 0; i < w->n_nodes; i++) {
            if (!(w->minv[i] > 0))
                continue;
            if (is_free_x(w, i))
                w->x[i] += (lce_coord)dt * w->vx[i];
            w->y[i] += (lce_coord)dt * w->vy[i];
            w->z[i] += (lce_coord)dt * w->vz[i];
        }
        return;
    }
    if (w->p.load == LCE_LOAD_DISK) {
        cx = w->disk_center[0];
        cy = w->disk_center[1];
    } else {
        for (i = 0; i < w->n_nodes; i++) {
            double X = w->mesh->x[i];
            if (X < lo)
                lo = X;
            if (X > hi)
                hi = X;
        }
        cx = 0.5 * (lo + hi);
    }
    for (i = 0; i < w->n_nodes; i++) {
        if (!is_free_x(w, i))
            continue;
        w->x[i] = (lce_coord)(cx + ((double)w->x[i] - cx) * s);
        if (w->p.load == LCE_LOAD_DISK)
            w->y[i] = (lce_coord)(cy + ((double)w->y[i] - cy) * s);
    }
}

/* The largest free nodal force (a roller: y and z only) and the power
 * P = f . v over the free degrees of freedom of nodes [lo, hi), in one
 * pass over them. */
static double residual_power_range(const lce_world *w, int32_t lo, int32_t hi,
                                   double *P)
{
    double r = 0.0, p = 0.0;
    int32_t i;
    for (i = lo; i < hi; i++) {
        double ax = 0.0, ay, az, fx = 0.0, vx = 0.0;
        if (!(w->minv[i] > 0))
            continue;
        if (is_free_x(w, i)) {
            fx = (double)w->fx[i];
            vx = (double)w->vx[i];
            ax = fabs(fx);
        }
        ay = fabs((double)w->fy[i]);
        az = fabs((double)w->fz[i]);
        if (ax > r)
            r = ax;
        if (ay > r)
            r = ay;
        if (az > r)
            r = az;
        p += fx * vx + (double)w->fy[i] * w->vy[i] + (double)w->fz[i] * w->vz[i];
    }
    *P = p;
    return r;
}

/* The same over all nodes, in the threads' ranges. */
static double residual_power(const lce_world *w, double *P)
{
    const int np = lce_qs_threads(w);
    double rr[LCE_MAX_THREADS], pp[LCE_MAX_THREADS], r;
    int k;
    if (np == 1)
        return residual_power_range(w, 0, w->n_nodes, P);
    RANGES_PARALLEL
    for (k = 0; k < np; k++)
        rr[k] = residual_power_range(w, range_lo(w, k, np),
                                     range_lo(w, k + 1, np), &pp[k]);
    r = rr[0], *P = pp[0];
    for (k = 1; k < np; k++) {
        r = fmax(r, rr[k]);
        *P += pp[k];
    }
    return r;
}

double lce_qs_residual(const lce_world *w)
{
    double P;
    return residual_power(w, &P);
}

/* v <- v + dt M^-1 f on the free degrees of freedom of nodes [lo, hi),
 * and the sums |f|^2 and |v|^2 (after the kick) over them, in one pass
 * over the nodes. */
static void kick_range(lce_world *w, double dt, int32_t lo, int32_t hi,
                       double *ff_out, double *vv_out)
{
    double ff = 0.0, vv = 0.0;
    int32_t i;
    for (i = lo; i < hi; i++) {
        lce_real mi = w->minv[i];
        double fx = 0.0, vx = 0.0;
        if (!(mi > 0))
            continue;
        if (is_free_x(w, i)) {
            w->vx[i] += (lce_real)dt * mi * w->fx[i];
            fx = (double)w->fx[i];
            vx = (double)w->vx[i];
        }
        w->vy[i] += (lce_real)dt * mi * w->fy[i];
        w->vz[i] += (lce_real)dt * mi * w->fz[i];
        ff += fx * fx + (double)w->fy[i] * w->fy[i] +
              (double)w->fz[i] * w->fz[i];
        vv += vx * vx + (double)w->vy[i] * w->vy[i] +
              (double)w->vz[i] * w->vz[i];
    }
    *ff_out = ff;
    *vv_out = vv;
}

/* The kick over all nodes, in the threads' ranges; the norms |f|, |v|. */
static void kick(lce_world *w, double dt, double *fn, double *vn)
{
    const int np = lce_qs_threads(w);
    double ff[LCE_MAX_THREADS], vv[LCE_MAX_THREADS];
    int k;
    if (np == 1)
        kick_range(w, dt, 0, w->n_nodes, &ff[0], &vv[0]);
    else {
        RANGES_PARALLEL
        for (k = 0; k < np; k++)
            kick_range(w, dt, range_lo(w, k, np), range_lo(w, k + 1, np),
                       &ff[k], &vv[k]);
        for (k = 1; k < np; k++) {
            ff[0] += ff[k];
            vv[0] += vv[k];
        }
    }
    *fn = sqrt(ff[0]);
    *vn = sqrt(vv[0]);
}

static void zero_velocities(lce_world *w)
{
    const int np = lce_qs_threads(w);
    int32_t i;
    NODES_PARALLEL
    for (i = 0; i < w->n_nodes; i++)
        w->vx[i] = w->vy[i] = w->vz[i] = 0;
    (void)np;
}

/* FIRE from the current state (quasistatic.h). */
int32_t lce_qs_fire(lce_world *w, int32_t max_it, double *e_pot, double *dn,
                    lce_qs_info *info, int32_t *used)
{
    const double dt0 = w->dt, dt_max = w->dt_limit,
                 dt_min = FIRE_DT_MIN * w->dt;
    const double ftol = lce_qs_force_tol(w);
    double dt = dt0, alpha = FIRE_ALPHA0, cap = dt_max;
    int32_t n_pos = 0, it, bad = -1, i, last_cap = -2 * FIRE_CAP_WINDOW;
    int quick = 0; /* restarts near the cap in a row, each soon after the
                      last (last_cap: the iteration of the last; dt_hi:
                      their largest dt) */
    double dt_hi = 0.0;
    const int np = lce_qs_threads(w);

    for (it = 0; bad < 0; it++) {
        double P, fn, vn, mix;
        info->residual = residual_power(w, &P);
        if (info->residual < ftol && *dn < w->p.relax_tol) {
            info->converged = 1;
            break;
        }
        if (it >= max_it)
            break;
        if (P > 0.0) {
            if (++n_pos > FIRE_N_DELAY) {
                dt = fmin(dt * FIRE_F_INC, cap);
                alpha *= FIRE_F_ALPHA;
            }
        } else {
            n_pos = 0;
            if (dt >= FIRE_CAP_NEAR * cap) {
                if (it - last_cap <= FIRE_CAP_WINDOW) {
                    quick++;
                    dt_hi = fmax(dt_hi, dt);
                } else {
                    quick = 1;
                    dt_hi = dt;
                }
                last_cap = it;
                if (quick >= FIRE_CAP_RUN) {
                    cap = fmax(FIRE_CAP_DEC * fmin(dt_hi, cap), FIRE_CAP_MIN * dt_max);
                    quick = 0;
                    dt_hi = 0.0;
                }
            }
            if (it >= FIRE_N_DELAY) { /* FIRE 2.0: no cuts at the start */
                if (dt * FIRE_F_DEC >= dt_min)
                    dt *= FIRE_F_DEC;
                alpha = FIRE_ALPHA0;
            }
            NODES_PARALLEL
            for (i = 0; i < w->n_nodes; i++) { /* back half a step */
                w->x[i] -= (lce_coord)(0.5 * dt) * w->vx[i];
                w->y[i] -= (lce_coord)(0.5 * dt) * w->vy[i];
                w->z[i] -= (lce_coord)(0.5 * dt) * w->vz[i];
            }
            zero_velocities(w);
            info->resets++;
        }
        /* semi-implicit Euler, then steer the velocity towards the force
         * (mix uses |v| after the kick, as in FIRE 2.0) */
        kick(w, dt, &fn, &vn);
        mix = fn > 0.0 ? alpha * vn / fn : 0.0;
        NODES_PARALLEL
        for (i = 0; i < w->n_nodes; i++) {
            if (!(w->minv[i] > 0))
                continue;
            if (is_free_x(w, i))
                w->vx[i] = (lce_real)((1.0 - alpha) * w->vx[i] + mix * w->fx[i]);
            w->vy[i] = (lce_real)((1.0 - alpha) * w->vy[i] + mix * w->fy[i]);
            w->vz[i] = (lce_real)((1.0 - alpha) * w->vz[i] + mix * w->fz[i]);
            w->x[i] += (lce_coord)dt * w->vx[i];
            w->y[i] += (lce_coord)dt * w->vy[i];
            w->z[i] += (lce_coord)dt * w->vz[i];
        }
        bad = lce_world_static_forces(w, e_pot, dn);
    }
    *used = it;
    zero_velocities(w);
    (void)np;
    return bad;
}

/* One try at raising the strain by de: guess, minimise (FIRE or L-BFGS),
 * and on success the rate and the clamp work; adds to info.  Returns -1,
 * or the tet found inverted (the state is then restored to that at the
 * call). */
static int32_t attempt(lce_world *w, double de, lce_qs_info *info)
{
    const double e_old = lce_world_strain(w), e_new = e_old + de;
    const double react_old = w->react, t_old = w->t;
    double e_pot, dn = HUGE_VAL, t_new, h;
    int32_t it = 0, bad, i;

    info->force_tol = lce_qs_force_tol(w);
    info->converged = 0;
    lce_world_snapshot(w);
    t_new = lce_world_drive_time_inverse(w, e_new * w->gauge0 / w->p.speed);
    h = t_new - t_old;
    predict(w, e_old, e_new, h);
    lce_world_drive_to(w, t_new);
    zero_velocities(w);
    bad = lce_world_static_forces(w, &e_pot, &dn);
    if (bad < 0)
        bad = w->p.solver == LCE_SOLVER_LBFGS
                  ? lce_qs_lbfgs(w, w->p.qs_max_iter, e_pot, &dn, info, &it)
                  : lce_qs_fire(w, w->p.qs_max_iter, &e_pot, &dn, info, &it);
    info->iters += it;
    info->max_dn = dn;
    w->qs_iters += it;
    if (bad >= 0) {
        w->bad_tet = bad;
        lce_world_restore(w);
        return bad;
    }
    /* the quasi-static velocity of the increment, for the next guess (and
     * for the outputs: the nodes' rate under the pull at speed) */
    for (i = 0; i < w->n_nodes; i++) {
        if (!(w->minv[i] > 0))
            continue;
        if (is_free_x(w, i))
            w->vx[i] = (lce_real)(((double)w->x[i] - w->gx[i]) / h);
        w->vy[i] = (lce_real)(((double)w->y[i] - w->gy[i]) / h);
        w->vz[i] = (lce_real)(((double)w->z[i] - w->gz[i]) / h);
    }
    w->w_clamp += 0.5 * (react_old + w->react) * w->gauge0 * de;
    return -1;
}

int lce_qs_increment(lce_world *w, double de, lce_qs_info *info,
                     lce_diag *d)
{
    const double e_old = lce_world_strain(w);
    double left = de, sub = de;
    const char *name = w->p.solver == LCE_SOLVER_LBFGS ? "lbfgs" : "fire";
    int all_converged = 1;
    info->iters = 0;
    info->resets = 0;
    info->cuts = 0;
    info->fallbacks = 0;
    info->steps = 0;
    if (!(w->p.load == LCE_LOAD_FILM || w->p.load == LCE_LOAD_DISK))
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "solver = %s needs load = film or disk (the "
                            "strain is imposed by the driven nodes)",
                            name);
    if (w->p.solver == LCE_SOLVER_LBFGS && w->lbfgs == NULL)
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "solver = lbfgs needs work arrays: set "
                            "lce_world.lbfgs (sim.h)");
    if (w->p.solver == LCE_SOLVER_LBFGS) {
        int rc = lce_qs_lbfgs_prepare(w, d);
        if (rc != 0)
            return rc;
    }
    /* Load-step cutback: an inverted element sends the increment back to
     * its start, and it is redone in halves (a quarter, ...) from rest
     * (the affine guess), at most QS_MAX_CUTS times.  Each part is
     * balanced before the next; the increment is one step. */
    while (left > 1e-12 * de) {
        double part = sub < left ? sub : left;
        int32_t bad = attempt(w, part, info);
        if (bad >= 0) {
            if (info->cuts >= QS_MAX_CUTS)
                return lce_diag_set(
                    d, LCE_ERR_UNSTABLE,
                    "solver %s: increment %lld (strain %.6g -> %.6g): det "
                    "F <= 0 in tet %ld even in parts of 1/%d; state "
                    "restored to strain %.6g (try a smaller "
                    "qs_strain_step)",
                    name, (long long)(w->step + 1), e_old, e_old + de, (long)bad,
                    1 << QS_MAX_CUTS, lce_world_strain(w));
            info->cuts++;
            w->qs_cuts++;
            sub *= 0.5;
            zero_velocities(w);
            { /* the reaction at rest, for the clamp work of the next try */
                double e_pot, dn;
                (void)lce_world_static_forces(w, &e_pot, &dn);
            }
            continue;
        }
        all_converged &= info->converged;
        left -= part;
    }
    info->converged = all_converged;
    if (!all_converged)
        w->qs_unconverged++;
    w->step++;
    return LCE_OK;
}
