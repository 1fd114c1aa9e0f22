/*
 * sim.c -- the world and its step loop: lumped masses, the fused element
 * pass (strain -> director relaxation -> stress -> nodal forces), velocity
 * Verlet and the blow-up guard.  The boundary conditions are drive.c's, the
 * stability limit stability.c's.  Walk-through: src/README.md sections 3-8.
 *
 * One step (paper, after eq. 2: "the first part of each step is
 * elastodynamics holding Q constant ... in the second part we relax the
 * director"):
 *   v += dt/2 f/m;  x += dt v;  (driven nodes follow their prescribed path)
 *   relax n at the new strain;  f = f(x, n, v);  v += dt/2 f/m.
 * Relaxing before the force evaluation makes the force the gradient of the
 * relaxed energy W*(x) = min_n W(x, n), so Verlet sees a conservative force
 * (energy error O(dt^2), tested: hard/verlet_energy_second_order).  What
 * the relaxation releases at fixed positions is summed in w_relax as a
 * diagnostic; it comes back through the forces and is not in the budget
 * (lce_world_budget).  One sweep per step leaves the neighbour term's
 * directors lagging their joint minimum, a small dissipation (src/README.md
 * section 7).
 */
#include "lce/sim.h"
#include "lce/anp.h"
#include "lce/director.h"
#include "lce/drive.h"
#include "lce/frank.h"
#include "lce/hotloop.h"
#include "lce/stability.h"
#include "lce/tet.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Steps between blow-up checks of the full energy balance and snapshots of
 * the last good state. */
#define CHECK_EVERY 64

static void world_mat(const lce_world *w, lce_mat *m)
{
    lce_mat_init(m, &w->p, w->n0);
}

/* Elastic energy density (J/m^3) and stress (Pa) of tet t: the plain
 * element's eq. 1, or with element = anp its deviatoric part and the
 * stress of the patch pressure (the volumetric energy is then the nodes':
 * lce_anp_energy, from w->anp_theta as the last lce_anp_update left it). */
static double tet_elastic(const lce_world *w, const lce_mat *m, int32_t t,
                          const double F[9], const double E[9], double Spk[9])
{
    if (w->p.element == LCE_ELEMENT_ANP || w->p.element == LCE_ELEMENT_ANPF)
        return lce_tet_elastic_dev(m, F, E, lce_anp_tet_pressure(w, t), Spk);
    return lce_tet_elastic(m, F, E, Spk);
}

/* The nodal volumetric strain's update for the current positions
 * (element = anp, anpf): W_vol, J; 0 for the plain element. */
static double nodal_update(lce_world *w)
{
    return w->p.element == LCE_ELEMENT_PLAIN ? 0.0 : lce_anp_update(w);
}

/* Gathers the current positions (and velocities) of tet t's vertices. */
static void gather(const lce_world *w, int32_t t, double xa[4][3],
                   double va[4][3])
{
    int a;
    for (a = 0; a < 4; a++) {
        int32_t i = w->mesh->tet[t][a];
        xa[a][0] = (double)w->x[i];
        xa[a][1] = (double)w->y[i];
        xa[a][2] = (double)w->z[i];
        if (va != NULL) {
            va[a][0] = (double)w->vx[i];
            va[a][1] = (double)w->vy[i];
            va[a][2] = (double)w->vz[i];
        }
    }
}

static void tet_dminv(const lce_world *w, int32_t t, double dm[9])
{
    int k;
    for (k = 0; k < 9; k++)
        dm[k] = (double)w->dminv[t][k];
}

void lce_world_tet_strain(const lce_world *w, int32_t t, double F[9],
                          double E[9])
{
    double xa[4][3], dm[9];
    gather(w, t, xa, NULL);
    tet_dminv(w, t, dm);
    lce_tet_deformation(xa, dm, F);
    lce_tet_green(F, E);
}

static void tet_n(const lce_world *w, int32_t t, double n[3])
{
    /* normalised here: a stored director is a unit vector only to its
     * rounding (6e-8 in float), and the energies (1 - (n.n0)^2, the Frank
     * term's 1 - (n.n')^2) would book that as energy */
    const double x = (double)w->nx[t], y = (double)w->ny[t],
                 z = (double)w->nz[t], r2 = x * x + y * y + z * z,
                 s = r2 > 0.0 ? 1.0 / sqrt(r2) : 1.0;
    n[0] = x * s;
    n[1] = y * s;
    n[2] = z * s;
}

/* The matrix M of director.h for tet t with strain E. */
static void director_matrix(const lce_world *w, const lce_mat *m, int32_t t,
                            const double E[9], double M[9])
{
    double V = (double)w->vol0[t], S = m->S;
    double c = 1.5 * S * m->alpha * V;
    int i, k;
    for (i = 0; i < 9; i++)
        M[i] = c * E[i];
    lce_sym3_add_outer(M, 4.5 * S * S * m->beta * V, w->n0);
    for (k = 0; k < 4; k++) {
        int32_t q = w->mesh->adj[t][k];
        double wq = (double)w->fw[t][k];
        if (q >= 0 && wq != 0.0) {
            double nq[3];
            tet_n(w, q, nq);
            lce_sym3_add_outer(M, 4.5 * S * S * wq, nq);
        }
    }
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double quad(const double M[9], const double n[3])
{
    int i;
    double s = 0.0;
    for (i = 0; i < 3; i++)
        s += n[i] * (M[3 * i] * n[0] + M[3 * i + 1] * n[1] + M[3 * i + 2] * n[2]);
    return s;
}

/* lce_world_relax_exact's over-relaxation: each move is this multiple of
 * the step to the tet's own minimum (nonlinear SOR; Ortega & Rheinboldt,
 * Iterative Solution of Nonlinear Equations, 1970, section 7.4), as the
 * neighbour coupling makes the sweeps a Gauss-Seidel iteration on a
 * Laplacian-like operator whose slow, smooth errors SOR damps faster.  On
 * film_thin2c at frank_K = 1e-3 N (lce mode at 10.25%): 1.0: 85 s, 1.6: 22
 * s, 1.8: 24 s, 1.9: 46 s, the eigenvalue the same within 2e-4. */
#ifndef RELAX_EXACT_OMEGA /* overridable for the benchmark of the choice */
#define RELAX_EXACT_OMEGA 1.6
#endif
/* Relaxes tet t's director for strain E (Gauss-Seidel: neighbours as they
 * are now).  Returns the energy released (>= 0 up to round-off), J, and the
 * chord the director moved (~ the angle, rad) in *dn. */
static double relax_one(lce_world *w, const lce_mat *m, int32_t t,
                        const double E[9], double *dn, int exact)
{
    double M[9], n_old[3], n_new[3], c, gain, scale = 0.0;
    int i;
    director_matrix(w, m, t, E, M);
    tet_n(w, t, n_old);
    lce_director_solve(M, n_old, n_new);
    /* Rayleigh quotients: a stored director's norm is 1 only to its
     * rounding (6e-8 in float), and q(n_old) - q(n_new) with |n_old| != 1
     * would book lambda (|n_old|^2 - 1) as a gain or a loss: in float that
     * refused 27% of the moves in a free vibration, and the lagging director
     * lost 11% of its energy (model/energy_relaxed_bounded) */
    gain = quad(M, n_new) / dot3(n_new, n_new) -
           quad(M, n_old) / dot3(n_old, n_old);
    for (i = 0; i < 9; i++)
        scale += fabs(M[i]);
    /* a move that gains nothing beyond round-off is not made: near a
     * degenerate top eigenvalue the solver's answer is only defined to
     * ~eps/gap, and moving on noise would make the sweeps cycle */
    if (!exact && !(gain > LCE_RELAX_GAIN_EPS * scale)) {
        *dn = 0.0;
        return 0.0;
    }
    /* the chord |n_new - s n_old| (s = sign of their dot product), as the
     * fast loop measures it (hotloop.c): the angle to O(angle^3), and
     * resolved to one ulp where acos(|cos|) floors at sqrt(2 eps) */
    c = n_old[0] * n_new[0] + n_old[1] * n_new[1] + n_old[2] * n_new[2];
    {
        const double s = c < 0.0 ? -1.0 : 1.0, e0 = n_new[0] - s * n_old[0],
                     e1 = n_new[1] - s * n_old[1], e2 = n_new[2] - s * n_old[2];
        *dn = sqrt(e0 * e0 + e1 * e1 + e2 * e2);
        if (exact) { /* over-relaxed, renormalised */
            double u[3], nu;
            u[0] = s * n_old[0] + RELAX_EXACT_OMEGA * e0;
            u[1] = s * n_old[1] + RELAX_EXACT_OMEGA * e1;
            u[2] = s * n_old[2] + RELAX_EXACT_OMEGA * e2;
            nu = sqrt(dot3(u, u));
            for (i = 0; i < 3; i++)
                n_new[i] = u[i] / nu;
        }
    }
    w->nx[t] = (lce_real)n_new[0];
    w->ny[t] = (lce_real)n_new[1];
    w->nz[t] = (lce_real)n_new[2];
    return gain;
}

/* What one element pass measured (the fast loop's record). */
typedef lce_hotloop_out pass_out;

/* Pass flags. */
enum { PASS_ELASTIC = 1, PASS_NEMATIC = 2, PASS_VISCOUS = 4, PASS_RELAX = 8 };

/* The fast loop's context for a pass with these flags; 0 when the pass
 * takes the reference kernels instead (scene key reference_kernels = 1;
 * relax_order = paper, which relaxes after the forces; a pass with neither
 * the elastic nor the viscous stress). */
static int hot_ctx(const lce_world *w, int flags, lce_hotloop_ctx *c)
{
    const int nem = (flags & PASS_NEMATIC) && w->p.nematic;
    const int relax = nem && (flags & PASS_RELAX);
    const int visc = (flags & PASS_VISCOUS) && w->p.eta > 0.0;
    const int after = w->p.relax_order == LCE_RELAX_PAPER;
    const int elastic = (flags & PASS_ELASTIC) != 0;
    /* the viscous stress alone (the stability limit's damping operator)
     * is the fast loop with the elastic constants and the director terms
     * off */
    if (w->p.reference_kernels || !(elastic ? !after : visc))
        return 0;
    c->lambda = elastic ? lce_params_lambda(&w->p) : 0.0;
    c->mu = elastic ? w->p.mu : 0.0;
    c->alpha = w->p.alpha;
    c->beta = w->p.beta;
    c->S = w->p.S;
    c->eta = w->p.eta;
    c->nematic = elastic && nem &&
                 (w->p.alpha != 0.0 || w->p.beta != 0.0 || relax);
    c->relax = relax;
    c->frank = w->p.frank_mode != LCE_FRANK_OFF &&
               (w->p.frank_mode != LCE_FRANK_PAIR ? w->p.frank_K > 0.0
                                                  : w->p.gamma_pair > 0.0);
    c->visc = visc;
    c->volj = elastic && w->p.vol_mode == LCE_VOL_J;
    c->bulk = elastic ? w->p.bulk : 0.0;
    c->anp = elastic && w->p.element != LCE_ELEMENT_PLAIN;
    c->anpf = elastic && w->p.element == LCE_ELEMENT_ANPF;
    return 1;
}

/* Node data a step reads and writes, in values per node: the half kick
 * and drift (minv, f, v and x read, v and x written: 16, of which the 6
 * position values are lce_coord), the pass's accumulator (zeroed 4, read 4,
 * f written 3: 11) and the second half kick (minv, f read, v read and
 * written: 10). */
#define STEP_NODE_REALS 37
#define STEP_NODE_COORDS 6

int lce_world_cost(const lce_world *w, double *flops, double *bytes)
{
    lce_hotloop_ctx c;
    double f0, b0, f1, b1, every = (double)w->p.relax_every;
    const int base = PASS_ELASTIC | PASS_NEMATIC | PASS_VISCOUS;
    *flops = *bytes = 0.0;
    if (w->n_tets < 1 || !hot_ctx(w, base, &c))
        return 0;
    lce_hotloop_cost(&c, &f0, &b0);
    hot_ctx(w, base | PASS_RELAX, &c);
    lce_hotloop_cost(&c, &f1, &b1);
    /* relaxing on one step in relax_every */
    *flops = f0 + (f1 - f0) / every;
    *bytes = b0 + (b1 - b0) / every +
             ((double)(STEP_NODE_REALS - STEP_NODE_COORDS) * sizeof(lce_real) +
              (double)STEP_NODE_COORDS * sizeof(lce_coord)) *
                 (double)w->n_nodes / (double)w->n_tets;
    return 1;
}

/* The fused element pass: gather -> F, E -> (relax n) -> stress -> scatter.
 * Zeroes and fills w->fx.. */
static void element_pass(lce_world *w, int flags, pass_out *o)
{
    lce_mat m;
    int32_t t, i;
    lce_hotloop_ctx c;
    const int nem = (flags & PASS_NEMATIC) && w->p.nematic;
    const int relax = nem && (flags & PASS_RELAX);
    const int visc = (flags & PASS_VISCOUS) && w->p.eta > 0.0;
    const int after = w->p.relax_order == LCE_RELAX_PAPER;
    if (hot_ctx(w, flags, &c)) {
        lce_hotloop_pass(w, &c, o);
        lce_drive_apply_traction(w);
        return;
    }
    world_mat(w, &m);
    o->e_pot = o->diss = o->relax = o->max_dn = 0.0;
    o->min_J = DBL_MAX;
    o->bad = -1;
    for (i = 0; i < w->n_nodes; i++)
        w->fx[i] = w->fy[i] = w->fz[i] = 0;
    if (flags & PASS_ELASTIC)
        o->e_pot += nodal_update(w);
    for (t = 0; t < w->n_tets; t++) {
        double xa[4][3], va[4][3], dm[9], F[9], E[9], Spk[9], f[4][3], J;
        double V = (double)w->vol0[t];
        int a;
        gather(w, t, xa, visc ? va : NULL);
        tet_dminv(w, t, dm);
        lce_tet_deformation(xa, dm, F);
        J = lce_mat3_det(F);
        if (J < o->min_J)
            o->min_J = J;
        if (!(J > 0.0) && o->bad < 0 &&
            !(J <= 0.0 && w->p.svk_pass_inverted &&
              w->p.vol_mode == LCE_VOL_SVK))
            o->bad = t;
        lce_tet_green(F, E);
        if (flags & PASS_ELASTIC)
            o->e_pot += V * tet_elastic(w, &m, t, F, E, Spk);
        else
            memset(Spk, 0, sizeof Spk);
        if (nem) {
            double n[3], dn;
            if (relax && !after) {
                o->relax += relax_one(w, &m, t, E, &dn, 0);
                if (dn > o->max_dn)
                    o->max_dn = dn;
            }
            tet_n(w, t, n);
            o->e_pot += V * lce_tet_nematic(&m, E, n, Spk);
            if (relax && after) {
                /* paper order: the stress used Q as it was; relax now */
                o->relax += relax_one(w, &m, t, E, &dn, 0);
                if (dn > o->max_dn)
                    o->max_dn = dn;
            }
        }
        if (visc) {
            double Fd[9];
            lce_tet_deformation(va, dm, Fd);
            o->diss += V * lce_tet_viscous(&m, F, Fd, Spk);
        }
        lce_tet_forces(V, dm, F, Spk, f);
        for (a = 0; a < 4; a++) {
            int32_t n_ = w->mesh->tet[t][a];
            w->fx[n_] += (lce_real)f[a][0];
            w->fy[n_] += (lce_real)f[a][1];
            w->fz[n_] += (lce_real)f[a][2];
        }
    }
    lce_drive_apply_traction(w);
}

/* Relax-only Gauss-Seidel sweep (strain recomputed); exact: every tet
 * takes its solve's answer, over-relaxed (no round-off gate,
 * lce_world_relax_exact). */
static void relax_sweep(lce_world *w, double *max_dn, double *gain,
                        int exact)
{
    lce_mat m;
    int32_t t;
    world_mat(w, &m);
    *max_dn = 0.0;
    *gain = 0.0;
    for (t = 0; t < w->n_tets; t++) {
        double xa[4][3], dm[9], F[9], E[9], dn;
        gather(w, t, xa, NULL);
        tet_dminv(w, t, dm);
        lce_tet_deformation(xa, dm, F);
        lce_tet_green(F, E);
        *gain += relax_one(w, &m, t, E, &dn, exact);
        if (dn > *max_dn)
            *max_dn = dn;
    }
}

/* Frank-like neighbour energy: sum over faces (each once) of
 * w_pq |Q_p - Q_q|^2 = w_pq (9 S^2 / 2) (1 - (n_p . n_q)^2). */
/* The neighbour energy of tets [t0, t1) (each face once, from its lower
 * tet), J. */
static double frank_energy_range(const lce_world *w, int32_t t0, int32_t t1)
{
    double e = 0.0, c = 4.5 * w->p.S * w->p.S;
    int32_t t;
    int k;
    for (t = t0; t < t1; t++) {
        double np[3];
        int have = 0;
        for (k = 0; k < 4; k++) {
            int32_t q = w->mesh->adj[t][k];
            if (q > t) {
                double nq[3], d;
                if (!have) { /* t's director normalised once */
                    tet_n(w, t, np);
                    have = 1;
                }
                tet_n(w, q, nq);
                d = np[0] * nq[0] + np[1] * nq[1] + np[2] * nq[2];
                e += (double)w->fw[t][k] * c * (1.0 - d * d);
            }
        }
    }
    return e;
}

/* In w->hot_parts contiguous ranges of tets, summed in range order (the
 * same bits with or without OpenMP; one range is the plain sum). */
static double frank_energy(const lce_world *w)
{
    const int np = w->hot_parts > 1 ? (int)w->hot_parts : 1;
    double part[LCE_MAX_THREADS], e;
    int r;
    if (!w->p.nematic || w->p.frank_mode == LCE_FRANK_OFF)
        return 0.0;
    if (np == 1)
        return frank_energy_range(w, 0, w->n_tets);
#if defined(_OPENMP)
    _Pragma("omp parallel for num_threads(np) schedule(static, 1)")
#endif
    for (r = 0; r < np; r++)
        part[r] = frank_energy_range(
            w, (int32_t)((int64_t)w->n_tets * r / np),
            (int32_t)((int64_t)w->n_tets * (r + 1) / np));
    e = part[0];
    for (r = 1; r < np; r++)
        e += part[r];
    return e;
}

double lce_world_frank_energy(const lce_world *w) { return frank_energy(w); }

/* ---------------------------------------------------------------------- */
/* Set-up                                                                  */

/* Neighbour weights w_pq per face (src/README.md section 5; the face
 * geometry: frank.c). */
static int setup_frank(lce_world *w, lce_diag *d)
{
    const lce_mesh *m = w->mesh;
    int32_t t;
    int k;
    double S2 = w->p.S * w->p.S, C[3][3];
    const int cal = w->p.nematic && w->p.frank_mode == LCE_FRANK_CALIBRATED;
    if (cal && lce_frank_calibration(m, C) != 0)
        return lce_diag_set(d, LCE_ERR_GEOMETRY,
                            "frank_mode = calibrated: this mesh's Frank "
                            "tensor cannot be made the identity with "
                            "positive face weights (use frank_mode = area)");
    for (t = 0; t < w->n_tets; t++) {
        for (k = 0; k < 4; k++) {
            int32_t q = m->adj[t][k];
            double wt = 0.0;
            if (q >= 0 && w->p.nematic) {
                if (w->p.frank_mode == LCE_FRANK_PAIR) {
                    wt = w->p.gamma_pair;
                } else if (w->p.frank_mode == LCE_FRANK_AREA || cal) {
                    double A, dc[3];
                    const double dist = lce_frank_face(m, t, k, &A, dc);
                    /* K/2 |grad n|^2 = (K / 9S^2) |grad Q|^2 ~ sum K A/(9S^2 d) |dQ|^2 */
                    if (dist > 0.0 && S2 > 0.0)
                        wt = w->p.frank_K * A / (9.0 * S2 * dist);
                    if (cal)
                        wt *= lce_frank_gain(C, dc);
                }
            }
            w->fw[t][k] = (lce_real)wt;
        }
    }
    return LCE_OK;
}

void lce_world_snapshot(lce_world *w)
{
    size_t nc = sizeof w->x[0] * (size_t)w->n_nodes;  /* lce_coord */
    size_t nn = sizeof(lce_real) * (size_t)w->n_nodes;
    size_t nt = sizeof(lce_real) * (size_t)w->n_tets;
    memcpy(w->gx, w->x, nc);
    memcpy(w->gy, w->y, nc);
    memcpy(w->gz, w->z, nc);
    memcpy(w->gvx, w->vx, nn);
    memcpy(w->gvy, w->vy, nn);
    memcpy(w->gvz, w->vz, nn);
    memcpy(w->gnx, w->nx, nt);
    memcpy(w->gny, w->ny, nt);
    memcpy(w->gnz, w->nz, nt);
    w->g_t = w->t;
    w->g_step = w->step;
    w->g_w_clamp = w->w_clamp;
    w->g_w_diss = w->w_diss;
    w->g_w_relax = w->w_relax;
    w->g_clamp_power = w->clamp_power;
}

static void restore(lce_world *w)
{
    size_t nc = sizeof w->x[0] * (size_t)w->n_nodes;  /* lce_coord */
    size_t nn = sizeof(lce_real) * (size_t)w->n_nodes;
    size_t nt = sizeof(lce_real) * (size_t)w->n_tets;
    pass_out o;
    memcpy(w->x, w->gx, nc);
    memcpy(w->y, w->gy, nc);
    memcpy(w->z, w->gz, nc);
    memcpy(w->vx, w->gvx, nn);
    memcpy(w->vy, w->gvy, nn);
    memcpy(w->vz, w->gvz, nn);
    memcpy(w->nx, w->gnx, nt);
    memcpy(w->ny, w->gny, nt);
    memcpy(w->nz, w->gnz, nt);
    w->t = w->g_t;
    w->step = w->g_step;
    w->w_clamp = w->g_w_clamp;
    w->w_diss = w->g_w_diss;
    w->w_relax = w->g_w_relax;
    element_pass(w, PASS_ELASTIC | PASS_NEMATIC | PASS_VISCOUS, &o);
    lce_drive_measure(w);
}

static int check_params(const lce_params *p, lce_diag *d)
{
    if (!(p->mu > 0.0) || !(p->bulk > 0.0) || !(p->rho > 0.0) ||
        !(p->mass_scale > 0.0))
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "mu, bulk, rho and mass_scale must be > 0");
    if (lce_params_check_bulk(p, d) != LCE_OK)
        return LCE_ERR_RANGE;
    if (p->roller && p->load == LCE_LOAD_DISK)
        return lce_diag_set(d, LCE_ERR_RANGE, "roller = 1 applies to load = "
                            "film only (the disk's rim is driven in every "
                            "direction)");
    if (!(p->S > 0.0 && p->S <= 1.0))
        return lce_diag_set(d, LCE_ERR_RANGE, "S must be in (0, 1]");
    if (!(p->eta >= 0.0) || !(p->alpha >= 0.0 || p->alpha < 0.0) ||
        !(p->beta >= 0.0) || !(p->frank_K >= 0.0) || !(p->gamma_pair >= 0.0))
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "eta, beta, frank_K, gamma_pair must be >= 0");
    if (!(p->dt >= 0.0) || !(p->cfl_fraction > 0.0))
        return lce_diag_set(d, LCE_ERR_RANGE, "dt must be >= 0, cfl_fraction > 0");
    if (p->relax_sweeps < 1 || p->relax_every < 1)
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "relax_sweeps and relax_every must be >= 1");
    if (p->solver == LCE_SOLVER_FIRE &&
        !(p->load == LCE_LOAD_FILM || p->load == LCE_LOAD_DISK))
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "solver = fire needs load = film or disk (the "
                            "strain is imposed by the driven nodes)");
    if (!(p->qs_strain_step > 0.0) || !(p->qs_tol > 0.0) || p->qs_max_iter < 1)
        return lce_diag_set(d, LCE_ERR_RANGE, "qs_strain_step and qs_tol "
                            "must be > 0, qs_max_iter >= 1");
    if (p->qs_branch && p->solver != LCE_SOLVER_LBFGS)
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "qs_branch = mode needs solver = lbfgs (its "
                            "factor preconditions the eigenvalue search)");
    if (p->qs_branch_iters < 1 || !(p->qs_branch_from >= 0.0))
        return lce_diag_set(d, LCE_ERR_RANGE, "qs_branch_iters must be >= "
                            "1, qs_branch_from >= 0");
    if (p->threads < 1 || p->threads > LCE_MAX_THREADS)
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "threads must be in 1..%d (LCE_MAX_THREADS; "
                            "rebuild with make MAX_THREADS=N for more)",
                            LCE_MAX_THREADS);
    return LCE_OK;
}

/* The mesh sizes (bounding-box diagonal, m) lce_world_init accepts. */
#define LCE_MESH_SIZE_MIN 1e-9
#define LCE_MESH_SIZE_MAX 1e3

int lce_world_init(lce_world *w, const lce_mesh *m, const lce_params *p,
                   lce_diag *d)
{
    int32_t t, i;
    int rc;
    double a, vtot = 0.0;
    double ymin = DBL_MAX, ymax = -DBL_MAX, zmin = DBL_MAX, zmax = -DBL_MAX;
    pass_out o;
    rc = check_params(p, d);
    if (rc)
        return rc;
    if (m->n_nodes <= 0 || m->n_tets <= 0)
        return lce_diag_set(d, LCE_ERR_RANGE, "mesh is empty");
    {
        /* Coordinates are metres.  Far outside nanometres to a kilometre
         * the volumes and the stability limit leave double's range (a
         * mesh scaled by 1e-100 has volumes ~1e-312 m^3, by 1e100 no
         * finite dt), so such a mesh is refused by its size. */
        double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX};
        double hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX}, diag = 0.0;
        int k;
        for (i = 0; i < m->n_nodes; i++) {
            const double x[3] = {m->x[i], m->y[i], m->z[i]};
            for (k = 0; k < 3; k++) {
                lo[k] = x[k] < lo[k] ? x[k] : lo[k];
                hi[k] = x[k] > hi[k] ? x[k] : hi[k];
            }
        }
        for (k = 0; k < 3; k++)
            diag += (hi[k] - lo[k]) * (hi[k] - lo[k]);
        diag = sqrt(diag);
        if (!(diag >= LCE_MESH_SIZE_MIN && diag <= LCE_MESH_SIZE_MAX))
            return lce_diag_set(d, LCE_ERR_RANGE, "mesh size (bounding-box "
                                "diagonal) %g m is outside %g..%g m "
                                "(coordinates are metres: rescale the mesh)",
                                diag, LCE_MESH_SIZE_MIN, LCE_MESH_SIZE_MAX);
    }
    w->mesh = m;
    w->p = *p;
    w->hot_tets = 0;
    w->n_nodes = m->n_nodes;
    w->n_tets = m->n_tets;
    w->t = 0.0;
    w->step = 0;
    w->w_clamp = w->w_diss = w->w_relax = 0.0;
    w->react = 0.0;
    w->last_sweeps = 0;
    w->bad_tet = -1;
    w->relax_unconverged = 0;
    w->n_cutbacks = 0;
    w->qs_iters = 0;
    w->qs_unconverged = 0;
    w->qs_cuts = 0;
    w->qs_checks = 0;
    w->qs_switches = 0;
    w->qs_unresolved = 0;
    w->qs_switch_first = -1.0;
    w->qs_unstable_first = -1.0;
    w->qs_stable_last = -1.0;
    w->qs_tangents = 0;
    w->area0 = 0.0;
    w->gauge0 = 0.0;
    a = p->angle_deg * LCE_PI / 180.0;
    w->n0[0] = cos(a);
    w->n0[1] = sin(a);
    w->n0[2] = 0.0;
    for (i = 0; i < m->n_nodes; i++) {
        w->x[i] = (lce_coord)m->x[i];
        w->y[i] = (lce_coord)m->y[i];
        w->z[i] = (lce_coord)m->z[i];
        w->vx[i] = w->vy[i] = w->vz[i] = 0;
        w->minv[i] = 0;
        if (m->y[i] < ymin) ymin = m->y[i];
        if (m->y[i] > ymax) ymax = m->y[i];
        if (m->z[i] < zmin) zmin = m->z[i];
        if (m->z[i] > zmax) zmax = m->z[i];
    }
    /* reference data and lumped masses (each element's mass split equally
     * among its four nodes; paper after eq. 1) */
    {
        static double mass[LCE_MAX_NODES];
        memset(mass, 0, sizeof mass[0] * (size_t)m->n_nodes);
        for (t = 0; t < m->n_tets; t++) {
            double X[4][3], dm[9], V;
            int k;
            for (k = 0; k < 4; k++) {
                int32_t j = m->tet[t][k];
                X[k][0] = m->x[j];
                X[k][1] = m->y[j];
                X[k][2] = m->z[j];
            }
            V = lce_tet_reference(X, dm);
            if (!(V > 0.0))
                return lce_diag_set(d, LCE_ERR_GEOMETRY,
                                    "tet %ld has reference volume %g m^3 <= 0",
                                    (long)t, V);
            for (k = 0; k < 9; k++)
                w->dminv[t][k] = (lce_real)dm[k];
            w->vol0[t] = (lce_real)V;
            vtot += V;
            for (k = 0; k < 4; k++)
                mass[m->tet[t][k]] += 0.25 * p->rho * p->mass_scale * V;
            w->nx[t] = (lce_real)w->n0[0];
            w->ny[t] = (lce_real)w->n0[1];
            w->nz[t] = (lce_real)w->n0[2];
        }
        rc = lce_drive_setup(w, d);
        if (rc)
            return rc;
        for (i = 0; i < m->n_nodes; i++) {
            if (!(mass[i] > 0.0))
                return lce_diag_set(d, LCE_ERR_GEOMETRY,
                                    "node %ld belongs to no tet", (long)i);
            w->minv[i] = (w->drive[i] == LCE_NODE_FREE ||
                          (p->roller && w->drive[i] != LCE_NODE_RIM))
                             ? (lce_real)(1.0 / mass[i])
                             : 0;
        }
        lce_anp_setup(w); /* after minv: element = anpf reads it */
    }
    if (p->load == LCE_LOAD_FILM)
        w->area0 = (ymax - ymin) * (zmax - zmin);
    w->n_trac = p->load == LCE_LOAD_TRACTION ? w->n_trac : 0;
    w->pull_sign_area = w->area0 > 0.0 ? 1.0 / w->area0 : 0.0;
    rc = setup_frank(w, d);
    if (rc)
        return rc;
    {
        /* the fast loop's blocked copy of the above */
        int32_t need = lce_hotloop_prepare(w);
        if (need > 0)
            return lce_diag_set(d, LCE_ERR_CAPACITY,
                                "threads = %d needs %ld cross-partition "
                                "neighbour faces, more than LCE_MAX_GHOSTS = "
                                "%ld (rebuild with make MAX_GHOSTS=%ld, or "
                                "use fewer threads)",
                                p->threads, (long)need, (long)LCE_MAX_GHOSTS,
                                (long)need);
    }
    w->ramp_time = (p->speed > 0.0 && w->gauge0 > 0.0)
                       ? 2.0 * p->ramp_strain * w->gauge0 / p->speed
                       : 0.0;
    rc = lce_stability_limit(w, d);   /* w->dt_limit (stability.c) */
    if (rc)
        return rc;
    if (p->dt > 0.0) {
        if (p->dt > w->dt_limit && !p->allow_unstable)
            return lce_diag_set(d, LCE_ERR_UNSTABLE,
                                "dt = %g s is above the stability limit %g s "
                                "(set allow_unstable = 1 to run anyway)",
                                p->dt, w->dt_limit);
        w->dt = p->dt;
    } else {
        if (p->cfl_fraction > 1.0 && !p->allow_unstable)
            return lce_diag_set(d, LCE_ERR_UNSTABLE,
                                "cfl_fraction = %g puts dt above the "
                                "stability limit %g s (set allow_unstable = "
                                "1 to run anyway)",
                                p->cfl_fraction, w->dt_limit);
        w->dt = p->cfl_fraction * w->dt_limit;
    }
    /* the initial state: drive velocities, director relaxed, forces */
    for (i = 0; i < m->n_nodes; i++)
        if (w->drive[i] != LCE_NODE_FREE) {
            double v[3];
            lce_drive_velocity(w, i, 0.0, v);
            w->vx[i] = (lce_real)v[0];
            if (!w->p.roller) {
                w->vy[i] = (lce_real)v[1];
                w->vz[i] = (lce_real)v[2];
            }
        }
    element_pass(w, PASS_ELASTIC | PASS_NEMATIC | PASS_VISCOUS | PASS_RELAX, &o);
    lce_drive_measure(w);
    w->e_start = lce_world_energy(w);
    {
        lce_obs ob;
        lce_world_observe(w, &ob);
        w->e_start = ob.e_elastic + ob.e_nematic + ob.e_frank + ob.e_kinetic;
    }
    w->e_floor = 1e-9 * p->mu * vtot;
    lce_world_snapshot(w);
    return LCE_OK;
}

/* ---------------------------------------------------------------------- */
/* Time stepping                                                           */

static int fail(lce_world *w, lce_diag *d, const char *what, int32_t tet)
{
    int64_t s = w->step;
    w->bad_tet = tet;
    restore(w);
    if (tet >= 0)
        return lce_diag_set(d, LCE_ERR_UNSTABLE,
                            "run stopped at step %lld (t = %.6g s): %s in tet "
                            "%ld; state restored to step %lld",
                            (long long)s, (double)s * w->dt, what, (long)tet,
                            (long long)w->step);
    return lce_diag_set(d, LCE_ERR_UNSTABLE,
                        "run stopped at step %lld (t = %.6g s): %s; state "
                        "restored to step %lld",
                        (long long)s, (double)s * w->dt, what,
                        (long long)w->step);
}

/* The node loops of a step, on the pass's threads in a build with OpenMP
 * (make OMP=1; each node is independent, so the result is the same). */
#if defined(_OPENMP)
#define NODES_PARALLEL \
    _Pragma("omp parallel for num_threads(nthr) if (nthr > 1) schedule(static)")
#else
#define NODES_PARALLEL
#endif

int lce_world_step(lce_world *w, int64_t nsteps, lce_diag *d)
{
    int64_t k;
    const double dt = w->dt, h = 0.5 * w->dt;
    int32_t i, n = w->n_nodes;
#if defined(_OPENMP)
    const int nthr = w->hot_parts;
#endif
    for (k = 0; k < nsteps; k++) {
        pass_out o;
        double p_old = w->clamp_power;
        int flags = PASS_ELASTIC | PASS_NEMATIC | PASS_VISCOUS;
        double tn, sd;
        /* half kick and drift (free nodes); driven nodes on their path */
        w->t += dt;
        tn = w->t;
        sd = lce_world_drive_time(w, tn);
        NODES_PARALLEL
        for (i = 0; i < n; i++) {
            lce_real mi = w->minv[i];
            if (w->drive[i] == LCE_NODE_FREE) {
                w->vx[i] += (lce_real)h * mi * w->fx[i];
                w->vy[i] += (lce_real)h * mi * w->fy[i];
                w->vz[i] += (lce_real)h * mi * w->fz[i];
                w->x[i] += (lce_coord)dt * w->vx[i];
                w->y[i] += (lce_coord)dt * w->vy[i];
                w->z[i] += (lce_coord)dt * w->vz[i];
            } else {
                double v[3], u[3];
                lce_drive_direction(w, i, u);
                lce_drive_velocity(w, i, tn, v);
                w->x[i] = (lce_coord)(w->mesh->x[i] + u[0] * sd);
                w->vx[i] = (lce_real)v[0];
                if (mi > 0) { /* roller: free across the pull axis */
                    w->vy[i] += (lce_real)h * mi * w->fy[i];
                    w->vz[i] += (lce_real)h * mi * w->fz[i];
                    w->y[i] += (lce_coord)dt * w->vy[i];
                    w->z[i] += (lce_coord)dt * w->vz[i];
                } else {
                    w->y[i] = (lce_coord)(w->mesh->y[i] + u[1] * sd);
                    w->z[i] = (lce_coord)(w->mesh->z[i] + u[2] * sd);
                    w->vy[i] = (lce_real)v[1];
                    w->vz[i] = (lce_real)v[2];
                }
            }
        }
        w->step++;
        if ((w->step % w->p.relax_every) == 0)
            flags |= PASS_RELAX;
        element_pass(w, flags, &o);
        w->last_sweeps = (flags & PASS_RELAX) ? 1 : 0;
        if ((flags & PASS_RELAX) && w->p.nematic && o.max_dn > w->p.relax_tol &&
            w->p.relax_order == LCE_RELAX_CONSISTENT) {
            /* a large jump: sweep to convergence, then recompute forces */
            double dn = o.max_dn, gain;
            while (dn > w->p.relax_tol && w->last_sweeps < w->p.relax_sweeps) {
                relax_sweep(w, &dn, &gain, 0);
                o.relax += gain;
                w->last_sweeps++;
            }
            if (dn > w->p.relax_tol)
                w->relax_unconverged++;
            {
                double rel = o.relax, diss;
                element_pass(w, PASS_ELASTIC | PASS_NEMATIC | PASS_VISCOUS, &o);
                diss = o.diss;
                o.relax = rel;
                o.diss = diss;
            }
        }
        if (o.bad >= 0)
            return fail(w, d, "det F <= 0", o.bad);
        if (!isfinite(o.e_pot))
            return fail(w, d, "non-finite energy", -1);
        NODES_PARALLEL
        for (i = 0; i < n; i++) {
            lce_real mi = w->minv[i];
            if (mi > 0) {
                if (w->drive[i] == LCE_NODE_FREE)
                    w->vx[i] += (lce_real)h * mi * w->fx[i];
                w->vy[i] += (lce_real)h * mi * w->fy[i];
                w->vz[i] += (lce_real)h * mi * w->fz[i];
            }
        }
        lce_drive_measure(w);
        w->w_clamp += 0.5 * dt * (p_old + w->clamp_power);
        w->w_diss += dt * o.diss;
        w->w_relax += o.relax;
        if ((w->step % CHECK_EVERY) == 0) {
            /* the pass's energy (no second element loop) + neighbour
             * term + kinetic energy against the budget */
            double total, budget, ke = 0.0;
            for (i = 0; i < n; i++)
                if (w->minv[i] > 0) {
                    double vx2 = w->drive[i] == LCE_NODE_FREE
                                     ? (double)w->vx[i] * w->vx[i] : 0.0;
                    ke += 0.5 * (vx2 + (double)w->vy[i] * w->vy[i] +
                                 (double)w->vz[i] * w->vz[i]) /
                          (double)w->minv[i];
                }
            total = o.e_pot + frank_energy(w) + ke;
            budget = lce_world_budget(w);
            if (!isfinite(total))
                return fail(w, d, "non-finite state", -1);
            if (total - budget > w->p.energy_guard * (fabs(budget) + w->e_floor))
                return fail(w, d,
                            w->dt > 0.6 * w->dt_limit
                                ? "energy growing without input (blow-up; dt "
                                  "is above 0.6 of the limit found at the "
                                  "reference state, and a stretched mesh is "
                                  "stiffer: try a smaller cfl_fraction)"
                                : "energy growing without input (blow-up)",
                            -1);
            lce_world_snapshot(w);
        }
    }
    return LCE_OK;
}

static int world_relax(lce_world *w, int max_sweeps, double tol, int exact,
                       lce_diag *d)
{
    int s;
    double dn = 2.0 * tol + 1.0, gain;
    pass_out o;
    if (!w->p.nematic)
        return LCE_OK;
    for (s = 0; s < max_sweeps && dn > tol; s++) {
        relax_sweep(w, &dn, &gain, exact);
        w->w_relax += gain;
    }
    w->last_sweeps = s;
    element_pass(w, PASS_ELASTIC | PASS_NEMATIC | PASS_VISCOUS, &o);
    lce_drive_measure(w);
    if (dn > tol)
        return lce_diag_set(d, LCE_ERR_NOCONV,
                            "director relaxation: %d sweeps left a change of "
                            "%g rad > tol %g",
                            max_sweeps, dn, tol);
    return LCE_OK;
}

int lce_world_relax(lce_world *w, int max_sweeps, double tol, lce_diag *d)
{
    return world_relax(w, max_sweeps, tol, 0, d);
}

int lce_world_relax_exact(lce_world *w, int max_sweeps, double tol,
                          lce_diag *d)
{
    return world_relax(w, max_sweeps, tol, 1, d);
}

double lce_world_forces(lce_world *w)
{
    pass_out o;
    element_pass(w, PASS_ELASTIC | PASS_NEMATIC | PASS_VISCOUS, &o);
    lce_drive_measure(w);
    return o.e_pot + frank_energy(w);
}

void lce_world_term_forces(lce_world *w, int term)
{
    pass_out o;
    element_pass(w, term == LCE_TERM_ELASTIC ? PASS_ELASTIC : PASS_VISCOUS, &o);
}

int32_t lce_world_static_forces(lce_world *w, double *e_pot, double *max_dn)
{
    pass_out o;
    element_pass(w, PASS_ELASTIC | PASS_NEMATIC | PASS_RELAX, &o);
    lce_drive_measure(w);
    w->w_relax += o.relax;
    w->last_sweeps = w->p.nematic ? 1 : 0;
    *e_pot = o.e_pot;
    *max_dn = w->p.nematic ? o.max_dn : 0.0;
    return isfinite(o.e_pot) ? o.bad : (o.bad >= 0 ? o.bad : 0);
}

void lce_world_restore(lce_world *w) { restore(w); }

double lce_world_energy(lce_world *w)
{
    lce_mat m;
    double e = 0.0;
    int32_t t;
    world_mat(w, &m);
    e = nodal_update(w);
    for (t = 0; t < w->n_tets; t++) {
        double xa[4][3], dm[9], F[9], E[9], Spk[9], n[3];
        gather(w, t, xa, NULL);
        tet_dminv(w, t, dm);
        lce_tet_deformation(xa, dm, F);
        lce_tet_green(F, E);
        e += (double)w->vol0[t] * tet_elastic(w, &m, t, F, E, Spk);
        if (w->p.nematic) {
            tet_n(w, t, n);
            e += (double)w->vol0[t] * lce_tet_nematic(&m, E, n, Spk);
        }
    }
    return e + frank_energy(w);
}

void lce_world_rebase(lce_world *w)
{
    lce_obs ob;
    pass_out o;
    element_pass(w, PASS_ELASTIC | PASS_NEMATIC | PASS_VISCOUS, &o);
    lce_drive_measure(w);
    lce_world_observe(w, &ob);
    w->e_start = 0.0;
    w->e_start = ob.e_elastic + ob.e_nematic + ob.e_frank + ob.e_kinetic -
                 lce_world_budget(w);
    lce_world_snapshot(w);
}

double lce_world_budget(const lce_world *w)
{
    /* w_relax is not booked: in smooth motion the energy the relaxation
     * releases at fixed positions comes back through the forces (measured
     * in tests/test_model.c energy_relaxed_bounded, both step orders, and
     * src/README.md section 7); it is reported as a diagnostic. */
    return w->e_start + w->w_clamp - w->w_diss;
}

double lce_world_strain(const lce_world *w)
{
    if (w->p.load == LCE_LOAD_TRACTION && w->gauge0 > 0.0) {
        /* mean end-face separation against its reference */
        double sx[2] = {0, 0}, cnt[2] = {0, 0};
        int32_t k;
        for (k = 0; k < w->n_trac; k++) {
            int side = w->trac_area[k] > 0.0;
            sx[side] += (double)w->x[w->trac_node[k]];
            cnt[side] += 1.0;
        }
        return (sx[1] / cnt[1] - sx[0] / cnt[0]) / w->gauge0 - 1.0;
    }
    if (w->gauge0 > 0.0)
        return w->p.speed * lce_world_drive_time(w, w->t) / w->gauge0;
    return 0.0;
}

double lce_world_max_coord(const lce_world *w)
{
    double xmax = 0.0;
    int32_t i;
    for (i = 0; i < w->n_nodes; i++) {
        double r = fabs((double)w->x[i]);
        if (fabs((double)w->y[i]) > r)
            r = fabs((double)w->y[i]);
        if (fabs((double)w->z[i]) > r)
            r = fabs((double)w->z[i]);
        if (r > xmax)
            xmax = r;
    }
    return xmax;
}

void lce_world_tet_fields(const lce_world *w, int32_t t, lce_tet_fields *f)
{
    lce_mat m;
    double xa[4][3], dm[9], R[9], Fi[9];
    int i;
    world_mat(w, &m);
    gather(w, t, xa, NULL);
    tet_dminv(w, t, dm);
    lce_tet_deformation(xa, dm, f->F);
    lce_tet_green(f->F, f->E);
    f->J = lce_mat3_det(f->F);
    tet_n(w, t, f->n_body);
    tet_elastic(w, &m, t, f->F, f->E, f->Spk);
    if (w->p.nematic)
        lce_tet_nematic(&m, f->E, f->n_body, f->Spk);
    /* sigma = F S F^T / J */
    {
        double FS[9];
        int r, c;
        lce_mat3_mul(f->F, f->Spk, FS);
        for (r = 0; r < 3; r++)
            for (c = 0; c < 3; c++)
                f->sigma[3 * r + c] =
                    (FS[3 * r] * f->F[3 * c] + FS[3 * r + 1] * f->F[3 * c + 1] +
                     FS[3 * r + 2] * f->F[3 * c + 2]) /
                    (f->J != 0.0 ? f->J : 1.0);
    }
    if (f->J > 0.0) {
        lce_mat3_polar_rotation(f->F, R);
    } else {
        memset(R, 0, sizeof R);
        R[0] = R[4] = R[8] = 1.0;
    }
    (void)Fi;
    for (i = 0; i < 3; i++)
        f->n_lab[i] = R[3 * i] * f->n_body[0] + R[3 * i + 1] * f->n_body[1] +
                      R[3 * i + 2] * f->n_body[2];
    lce_q_tensor(w->p.S, f->n_lab, f->Q_lab);
}

/* The tet sums of lce_world_observe over tets [t0, t1). */
typedef struct obs_sums {
    double e_elastic, e_nematic; /* J */
    double s2, vtot;             /* sum V sin^2 phi, sum V (m^3) */
    double min_detF;
} obs_sums;

static void observe_range(const lce_world *w, int32_t t0, int32_t t1,
                          obs_sums *o)
{
    lce_mat m;
    int32_t t;
    world_mat(w, &m);
    o->e_elastic = o->e_nematic = o->s2 = o->vtot = 0.0;
    o->min_detF = DBL_MAX;
    for (t = t0; t < t1; t++) {
        double xa[4][3], dm[9], F[9], E[9], Spk[9], n[3], R[9], nl[3], c, J;
        double V = (double)w->vol0[t];
        int k;
        gather(w, t, xa, NULL);
        tet_dminv(w, t, dm);
        lce_tet_deformation(xa, dm, F);
        lce_tet_green(F, E);
        J = lce_mat3_det(F);
        if (J < o->min_detF)
            o->min_detF = J;
        o->e_elastic += V * tet_elastic(w, &m, t, F, E, Spk);
        if (w->p.nematic) {
            tet_n(w, t, n);
            o->e_nematic += V * lce_tet_nematic(&m, E, n, Spk);
            if (J > 0.0) {
                lce_mat3_polar_rotation(F, R);
                for (k = 0; k < 3; k++)
                    nl[k] = R[3 * k] * n[0] + R[3 * k + 1] * n[1] + R[3 * k + 2] * n[2];
            } else {
                nl[0] = n[0];
                nl[1] = n[1];
                nl[2] = n[2];
            }
            c = nl[0] * w->n0[0] + nl[1] * w->n0[1] + nl[2] * w->n0[2];
            o->s2 += V * (1.0 - c * c);
        }
        o->vtot += V;
    }
}

/* The tet sums in w->hot_parts contiguous ranges, summed in range order
 * like frank_energy (the same bits with or without OpenMP; one range is
 * the plain sum). */
void lce_world_observe(const lce_world *w, lce_obs *o)
{
    const int np = w->hot_parts > 1 ? (int)w->hot_parts : 1;
    obs_sums part[LCE_MAX_THREADS];
    int32_t i;
    int r;
    double vtot, s2, ke = 0.0, vmax = 0.0;
#if defined(_OPENMP)
    _Pragma("omp parallel for num_threads(np) if (np > 1) schedule(static, 1)")
#endif
    for (r = 0; r < np; r++)
        observe_range(w, (int32_t)((int64_t)w->n_tets * r / np),
                      (int32_t)((int64_t)w->n_tets * (r + 1) / np), &part[r]);
    memset(o, 0, sizeof *o);
    o->e_elastic = part[0].e_elastic, o->e_nematic = part[0].e_nematic;
    s2 = part[0].s2, vtot = part[0].vtot, o->min_detF = part[0].min_detF;
    for (r = 1; r < np; r++) {
        o->e_elastic += part[r].e_elastic;
        o->e_nematic += part[r].e_nematic;
        s2 += part[r].s2;
        vtot += part[r].vtot;
        if (part[r].min_detF < o->min_detF)
            o->min_detF = part[r].min_detF;
    }
    for (i = 0; i < w->n_nodes; i++) {
        double v2 = (double)w->vx[i] * w->vx[i] + (double)w->vy[i] * w->vy[i] +
                    (double)w->vz[i] * w->vz[i];
        if (w->minv[i] > 0) /* rollers: only the free components */
            ke += 0.5 *
                  (w->drive[i] == LCE_NODE_FREE
                       ? v2
                       : v2 - (double)w->vx[i] * w->vx[i]) /
                  (double)w->minv[i];
        if (v2 > vmax)
            vmax = v2;
    }
    if (w->p.element != LCE_ELEMENT_PLAIN)
        o->e_elastic += lce_anp_energy(w);
    o->step = w->step;
    o->t = w->t;
    o->strain = lce_world_strain(w);
    o->stress = w->area0 > 0.0 ? w->react / w->area0 : 0.0;
    o->sin2phi = vtot > 0.0 ? s2 / vtot : 0.0;
    o->e_frank = frank_energy(w);
    o->e_kinetic = ke;
    o->w_clamp = w->w_clamp;
    o->w_diss = w->w_diss;
    o->w_relax = w->w_relax;
    o->max_speed = sqrt(vmax);
    o->relax_sweeps = w->last_sweeps;
}
