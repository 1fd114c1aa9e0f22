/*
 * sim.h -- the world: the state of one simulation in fixed arrays, and the
 * step loop (velocity Verlet + director relaxation, paper after eq. 2).
 *
 * The caller owns the world:   static lce_world w;   (it is large).
 * Hot per-step arrays are structure-of-arrays; per-element reference data
 * (inverse reference edge matrix, volume) is computed once by lce_world_init.
 */
#ifndef LCE_SIM_H
#define LCE_SIM_H

#include "lce/lbfgs.h"
#include "lce/mesh.h"
#include "lce/model.h"

/* What drives a node. */
enum {
    LCE_NODE_FREE = 0,
    LCE_NODE_CLAMP_LEFT = 1,   /* film: moves at -speed/2 along x */
    LCE_NODE_CLAMP_RIGHT = 2,  /* film: moves at +speed/2 along x */
    LCE_NODE_RIM = 3           /* disk: moves radially at speed */
};

/* One row of the observable time series (paper Figs 2, 3, 5). */
typedef struct lce_obs {
    int64_t step;
    double t;           /* time, s */
    double strain;      /* applied engineering strain (film: separation
                           change / initial gauge length; disk: radial) */
    double stress;      /* engineering stress: clamp reaction along the pull
                           axis / reference cross-section, Pa (disk: rim
                           radial force / rim area) */
    double sin2phi;     /* volume average of sin^2 of the lab-frame director's
                           angle to its initial direction */
    double e_elastic;   /* eq. 1 strain energy, J */
    double e_nematic;   /* eq. 2 local terms (coupling + memory), J */
    double e_frank;     /* eq. 2 neighbour term, J */
    double e_kinetic;   /* J */
    double w_clamp;     /* work done on the body by the clamps, J */
    double w_diss;      /* energy taken by the viscous damping, J */
    double w_relax;     /* released by director relaxation at fixed
                           positions, summed, J (a diagnostic: not an
                           energy lost; lce_world_budget) */
    double min_detF;    /* smallest det F over the tets */
    double max_speed;   /* largest node speed, m/s */
    int32_t relax_sweeps; /* sweeps the last relaxation used */
} lce_obs;

/* Per-element derived fields for output and tests (not hot). */
typedef struct lce_tet_fields {
    double F[9];        /* deformation gradient, row-major F[3*i+j] = dx_i/dX_j */
    double E[9];        /* Green-Lagrange strain (F^T F - I)/2 */
    double Spk[9];      /* second Piola-Kirchhoff stress, Pa */
    double sigma[9];    /* Cauchy stress F Spk F^T / J, Pa */
    double J;           /* det F */
    double n_body[3];   /* director in the body (reference) frame */
    double n_lab[3];    /* R n_body, R the rotation of F = R U */
    double Q_lab[9];    /* S/2 (3 n_lab n_lab - I) */
} lce_tet_fields;

typedef struct lce_world {
    const lce_mesh *mesh;   /* the reference mesh (caller-owned) */
    lce_params p;
    int32_t n_nodes, n_tets;

    /* --- hot node state (SoA) --- */
    lce_coord x[LCE_MAX_NODES], y[LCE_MAX_NODES], z[LCE_MAX_NODES];   /* m */
    lce_real vx[LCE_MAX_NODES], vy[LCE_MAX_NODES], vz[LCE_MAX_NODES]; /* m/s */
    lce_real fx[LCE_MAX_NODES], fy[LCE_MAX_NODES], fz[LCE_MAX_NODES]; /* N */
    lce_real minv[LCE_MAX_NODES];   /* 1 / lumped mass, 1/kg (0: driven) */
    uint8_t drive[LCE_MAX_NODES];   /* LCE_NODE_* */
    /* element = anp (src/anp.c): the patch-averaged volumetric strain of
     * each node at the last force evaluation (J - 1 for vol_mode j, tr E
     * for svk; dimensionless), and each node's reference patch volume
     * sum V0/4 over its tets, m^3 */
    double anp_theta[LCE_MAX_NODES];
    double anp_vol[LCE_MAX_NODES];
    /* element = anpf: each tet's share 1/(its free nodes) of its volume at
     * each free node (1/4 if none is free; anp.h), dimensionless */
    lce_real anp_share[LCE_MAX_TETS];

    /* --- hot per-tet reference data --- */
    lce_real dminv[LCE_MAX_TETS][9];/* inverse reference edge matrix Dm^-1,
                                       1/m (rows = grad N_1..3) */
    lce_real vol0[LCE_MAX_TETS];    /* reference volume, m^3 */
    lce_real nx[LCE_MAX_TETS + LCE_MAX_GHOSTS], ny[LCE_MAX_TETS + LCE_MAX_GHOSTS],
        nz[LCE_MAX_TETS + LCE_MAX_GHOSTS]; /* body-frame director, unit;
                                       entries from LCE_MAX_TETS on are the
                                       fast loop's ghost copies (threads) */
    lce_real fw[LCE_MAX_TETS][4];   /* neighbour weight per face, J (0 on the
                                       boundary or when the term is off) */

    /* --- cold data --- */
    double n0[3];           /* initial (cross-link) director, unit */
    double dt;              /* time step in use, s */
    double dt_limit;        /* stability limit found by lce_world_init, s */
    double gauge0;          /* film: initial clamp separation; disk: radius, m */
    double area0;           /* reference cross-section for the stress, m^2 */
    double t;               /* time, s */
    int64_t step;
    double w_clamp, w_diss, w_relax;  /* accumulated, J */
    double react;           /* last clamp reaction along the pull axis, N */
    int32_t last_sweeps;
    int32_t bad_tet;        /* element that stopped the run, or -1 */
    int64_t relax_unconverged; /* steps whose sweeps ran out of the bound */
    int32_t n_cutbacks;     /* times lce run halved dt (p.dt_cutbacks) */
    int64_t qs_iters;       /* solver = fire: FIRE iterations so far (since
                               the start or the restart) */
    int32_t qs_unconverged; /* increments that used all qs_max_iter */
    int32_t qs_cuts;        /* halvings of increments (element inverted) */
    int32_t qs_checks;      /* qs_branch = mode: stability checks made */
    int32_t qs_switches;    /* and saddles left down a mode */
    int32_t qs_unresolved;  /* checks that found no negative eigenvalue
                               with the residual above 1e-2 in
                               p.qs_branch_iters: stability not shown */
    double qs_switch_first; /* applied strain of the first switch (-1:
                               none), no unit */
    double qs_unstable_first; /* of the first check that found a saddle
                               (-1: none) */
    double qs_stable_last;  /* of the last check before it that found
                               none (-1: none): the threshold is between */
    int32_t qs_tangents;    /* solver = lbfgs: factorisations of the
                               tangent preconditioner (p.lbfgs_tangent) */
    double clamp_power;     /* power of the clamps at the last pass, W */
    double e_start;         /* total energy at t = 0, J */
    double e_floor;         /* energy scale for the blow-up guard, J */
    double pull_sign_area;  /* 1 / area0 (0 if no clamps), 1/m^2 */
    int has_left, has_right, has_rim;
    double disk_center[2];  /* disk: centre of the rim in xy, m */
    double disk_thick;      /* disk: thickness (z extent), m */
    double ramp_time;       /* clamps reach full speed after this, s */
    /* load = traction: nodes of the end faces and their signed x-areas */
    int32_t n_trac;
    int32_t trac_node[LCE_MAX_NODES];
    double trac_area[LCE_MAX_NODES];    /* m^2, negative on clamp_left */
    double trac_x0[2];      /* reference mean x of the left/right face, m */

    /* --- last good state (restored when a run blows up) --- */
    lce_coord gx[LCE_MAX_NODES], gy[LCE_MAX_NODES], gz[LCE_MAX_NODES];
    lce_real gvx[LCE_MAX_NODES], gvy[LCE_MAX_NODES], gvz[LCE_MAX_NODES];
    lce_real gnx[LCE_MAX_TETS], gny[LCE_MAX_TETS], gnz[LCE_MAX_TETS];
    double g_t, g_w_clamp, g_w_diss, g_w_relax, g_clamp_power;
    int64_t g_step;

    /* --- the fast loop's copy of the per-tet reference data (node and
     * neighbour indices, Dm^-1, V0, face weights) in blocks of 16 tets,
     * structure of arrays within a block; layout, builder and validity
     * rule in src/hotloop.c (lce_hotloop_prepare) --- */
    lce_real hot_ref[(LCE_MAX_TETS + 15) / 16 * 16 * 14];
    int32_t hot_idx[(LCE_MAX_TETS + 15) / 16 * 16 * 8];
    const lce_mesh *hot_mesh;   /* mesh the copy was built from, or NULL */
    int32_t hot_tets;           /* tets in the copy */
    lce_real hot_f[LCE_MAX_NODES][4]; /* the pass's force accumulator, x y z
                                   per node (scratch), N */
    int32_t hot_parts;          /* partitions in the copy (p.threads, or
                                   fewer on a small mesh) */
    int32_t hot_want;           /* p.threads when the copy was built */
    int32_t hot_part_block[LCE_MAX_THREADS + 1]; /* first block of each */
    int32_t n_ghost;            /* neighbour faces across partitions */
    int32_t ghost_src[LCE_MAX_GHOSTS]; /* tet whose director ghost k copies */
    lce_real hot_fp[LCE_MAX_THREADS > 1 ? LCE_MAX_THREADS - 1 : 1]
                   [LCE_MAX_NODES][4]; /* accumulators of partitions 1.., N */

    /* --- solver = lbfgs: the minimiser's work arrays (lbfgs.h), owned by
     * the caller (static lce_lbfgs_work b; w.lbfgs = &b;) and kept out of
     * the world: they are as large as it on a big mesh; NULL: solver =
     * lbfgs is refused.  lce_world_init leaves the pointer alone. --- */
    lce_lbfgs_work *lbfgs;
} lce_world;

/* After the caller edits the state (positions, velocities, director):
 * recomputes the forces, restarts the energy budget from the current total
 * energy and takes a fresh last-good snapshot. */
void lce_world_rebase(lce_world *w);

/* Takes the current state as the last good one (restored on a blow-up). */
void lce_world_snapshot(lce_world *w);

/* Energy budget: e_start + w_clamp - w_diss, J (what the total energy
 * should equal; the difference is the integrator's error).  w_relax is not
 * in it: in the default step order the energy the relaxation releases at
 * fixed positions comes back through the forces (src/README.md section 7). */
double lce_world_budget(const lce_world *w);

/* Element whose (reference) CFL limit is smallest, and that limit, s
 * (stability.c). */
double lce_world_cfl_element(const lce_world *w, int32_t *tet);

/* The nodal forces of one term alone, into w->fx..: LCE_TERM_ELASTIC, the
 * elastic stress at the current positions (no director terms, no
 * viscosity); LCE_TERM_VISCOUS, the viscous stress of the current
 * velocities.  The stability limit's operators K and C (stability.c). */
enum { LCE_TERM_ELASTIC = 1, LCE_TERM_VISCOUS = 2 };
void lce_world_term_forces(lce_world *w, int term);

/* Builds the world from a mesh and parameters: reference data, masses,
 * drive flags from the mesh groups, the director field n = n0, the neighbour
 * weights, and the stable time step (refusing p->dt above the limit unless
 * p->allow_unstable). */
int lce_world_init(lce_world *w, const lce_mesh *m, const lce_params *p,
                   lce_diag *d);

/* The work of one step per tet on the fast loop, for roofline figures
 * (lce bench, tools/BENCH.md): *flops counted by hand (hotloop.h
 * lce_hotloop_cost, the relaxation weighted by 1 / relax_every; the
 * extra sweeps after a large jump not counted) and *bytes, the per-tet
 * data streamed plus the step's node passes (as if none of it stayed in
 * cache).  Returns 0 (and zeros) when the step runs the reference kernels
 * instead, 1 otherwise. */
int lce_world_cost(const lce_world *w, double *flops, double *bytes);

/* Advances n steps.  Stops early with LCE_ERR_UNSTABLE (d names step and
 * element) on a non-finite value, det F <= 0 or runaway energy; the state is
 * then the last good one. */
int lce_world_step(lce_world *w, int64_t n, lce_diag *d);

/* Relaxes the director field to its energy minimum with the current strain
 * (bounded neighbour sweeps); returns LCE_ERR_NOCONV if the bound ran out. */
int lce_world_relax(lce_world *w, int max_sweeps, double tol, lce_diag *d);

/* The same with every move made: lce_world_relax leaves a director alone
 * when its move gains no more than round-off (LCE_RELAX_GAIN_EPS: moves
 * below ~3e-8 rad in double), so that sweeps cannot cycle on noise near a
 * degenerate top eigenvalue; a linearisation needs the director to
 * machine precision (src/mode.c's differences of the forces), so this
 * one takes each solve's answer, over-relaxed (each move 1.6 times the
 * step to the tet's own minimum, renormalised: nonlinear SOR, ~4x fewer
 * sweeps at strong neighbour coupling; the energy booked in w_relax is
 * then not exact).  Only for states with a clear gap. */
int lce_world_relax_exact(lce_world *w, int max_sweeps, double tol,
                          lce_diag *d);

/* Measures the observables of the current state (with element = anp the
 * volumetric energy is that of w->anp_theta, i.e. of the last force
 * evaluation: every step and solver iteration ends with one). */
void lce_world_observe(const lce_world *w, lce_obs *o);

/* Forces of the current state into w->fx.. (elastic + nematic + damping);
 * returns the potential energy, J. */
double lce_world_forces(lce_world *w);

/* For the quasi-static solver (src/quasistatic.c): one director
 * relaxation step at the current positions, then the forces into w->fx..
 * with the viscous term off, and the clamp reaction.  *e_pot: elastic +
 * nematic energy (no neighbour term), J; *max_dn: the largest director
 * change of the relaxation step, rad.  Returns a tet with det F <= 0 (or
 * 0 if the energy is not finite), else -1. */
int32_t lce_world_static_forces(lce_world *w, double *e_pot, double *max_dn);

/* Sets the time to t and puts the driven nodes where their path has them
 * at t, at rest (a roller's free y, z components are left alone). */
void lce_world_drive_to(lce_world *w, double t);

/* The time t at which lce_world_drive_time(w, t) = s, s (s >= 0). */
double lce_world_drive_time_inverse(const lce_world *w, double s);

/* Restores the last good state (lce_world_snapshot) and its forces. */
void lce_world_restore(lce_world *w);

/* The neighbour ("Frank-like") energy of the current director field, J:
 * the sum over interior faces, each once, of w_pq (9 S^2 / 2)
 * (1 - (n_p . n_q)^2) with the directors normalised (src/README.md
 * section 5); the element pass's energy leaves it out. */
double lce_world_frank_energy(const lce_world *w);

/* Tet t's deformation gradient F and Green-Lagrange strain E at the
 * current positions (row-major). */
void lce_world_tet_strain(const lce_world *w, int32_t t, double F[9],
                          double E[9]);

/* Potential energy (elastic + nematic + Frank) of the current state, J.
 * With element = anp it recomputes w->anp_theta for the current positions
 * (hence not const). */
double lce_world_energy(lce_world *w);

/* Derived fields of tet t (for writers and tests). */
void lce_world_tet_fields(const lce_world *w, int32_t t, lce_tet_fields *f);

/* Distance the clamps have travelled by time t, divided by the speed, s
 * (t less half the ramp time once the ramp is over). */
double lce_world_drive_time(const lce_world *w, double t);

/* Applied strain of the current state. */
double lce_world_strain(const lce_world *w);

/* Largest |x|, |y| or |z| of the nodes, m: the scale of the coordinates'
 * round-off (eps times it). */
double lce_world_max_coord(const lce_world *w);

#endif
