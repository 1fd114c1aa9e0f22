/*
 * model.h -- the material and model parameters of the paper's Hamiltonian
 * (Mbanga et al., eqs. 1-2) plus everything the paper leaves open.  Each
 * field's default is set by lce_params_default(); src/README.md explains
 * every choice.
 */
#ifndef LCE_MODEL_H
#define LCE_MODEL_H

#include "lce/lce.h"

/* How the neighbour ("Frank-like") term of eq. 2 is discretised. */
enum {
    LCE_FRANK_OFF = 0,    /* no neighbour term */
    LCE_FRANK_AREA = 1,   /* weight K A_f / d_pq per face: converges (default) */
    LCE_FRANK_PAIR = 2,   /* paper's literal constant gamma per pair */
    LCE_FRANK_CALIBRATED = 3 /* area's weights times e^T C e per face (e
                                the centroid link's direction), C making
                                the mesh's Frank tensor the identity
                                (frank.h) */
};

/* Volumetric part of the elastic energy. */
enum {
    LCE_VOL_SVK = 0,      /* paper: lambda/2 (tr E)^2 + mu E:E */
    LCE_VOL_J = 1         /* variant: B/2 (J-1)^2 + mu |dev E|^2 */
};

/* How the volumetric part of the elastic energy is integrated (scene key
 * element; src/anp.c, src/README.md sections 2b and 2c). */
enum {
    LCE_ELEMENT_PLAIN = 0, /* paper: every tet carries its own volumetric
                              energy (locks when B >> mu) */
    LCE_ELEMENT_ANP = 1,   /* averaged nodal pressure (Bonet & Burton 1998):
                              the volumetric strain is averaged over each
                              node's patch of tets, the deviatoric energy
                              stays per tet */
    LCE_ELEMENT_ANPF = 2   /* anp with the volumetric constraints carried by
                              the free nodes only: a tet's volume change is
                              shared among its nodes that are not fully
                              driven (src/README.md section 2c) */
};

/* Where in the step the director is relaxed. */
enum {
    LCE_RELAX_CONSISTENT = 0, /* relax at the new positions, then forces with
                                 the relaxed director: Verlet on the relaxed
                                 energy, conservative (default) */
    LCE_RELAX_PAPER = 1       /* paper: forces with Q held, then relax; the
                                 energy relaxation releases is dissipated */
};

/* How the loading is followed (scene key solver; src/quasistatic.c). */
enum {
    LCE_SOLVER_DYNAMIC = 0, /* the paper: elastodynamics at the pull speed */
    LCE_SOLVER_FIRE = 1,    /* quasi-static: strain increments, each relaxed
                               to a force balance by FIRE minimisation */
    LCE_SOLVER_LBFGS = 2    /* the same increments, each minimised by
                               preconditioned L-BFGS with a line search
                               (src/lbfgs.c) */
};

/* Loading geometry: which nodes are driven and how. */
enum {
    LCE_LOAD_NONE = 0,    /* free body */
    LCE_LOAD_FILM = 1,    /* groups clamp_left / clamp_right pulled apart along x */
    LCE_LOAD_DISK = 2,    /* group rim pulled radially outward in the xy plane */
    LCE_LOAD_TRACTION = 3 /* uniform traction stress_rate * t along x on the
                             faces clamp_right (+) and clamp_left (-), the
                             faces otherwise free: the force-controlled test
                             whose exact solution is the homogeneous oracle */
};

typedef struct lce_params {
    /* --- elasticity (eq. 1) --- */
    double mu;          /* shear modulus, Pa (5.7e5) */
    double bulk;        /* bulk modulus B, Pa (2.8e7) */
    int vol_mode;       /* LCE_VOL_SVK or LCE_VOL_J */
    int element;        /* LCE_ELEMENT_PLAIN, _ANP or _ANPF */
    double rho;         /* mass density, kg/m^3 (1000; not in the paper) */
    double mass_scale;  /* factor on every nodal mass (1 = physical) */

    /* --- nematic (eq. 2) --- */
    double S;           /* scalar order parameter of Q = S/2 (3nn - I) (1) */
    double alpha;       /* strain-order coupling, Pa (= mu) */
    double beta;        /* cross-link memory, Pa (= 0.3 mu) */
    int frank_mode;     /* LCE_FRANK_* */
    double frank_K;     /* Frank-like constant for LCE_FRANK_AREA and
                           LCE_FRANK_CALIBRATED, N (1e-7) */
    double gamma_pair;  /* energy per neighbour pair for LCE_FRANK_PAIR, J */
    int nematic;        /* 0: no director at all (pure elastomer) */
    double angle_deg;   /* initial director angle to the pull axis x, degrees,
                           in the xy plane (90: director along y) */

    /* --- director relaxation --- */
    int relax_sweeps;   /* max neighbour sweeps per step (bounded) */
    double relax_tol;   /* stop sweeping when max |dn| < this (rad) */
    int relax_every;    /* relax every k-th step (1 = paper) */
    int relax_order;    /* LCE_RELAX_CONSISTENT or LCE_RELAX_PAPER */
    int reference_kernels; /* 1: step with the reference kernels of tet.c
                              instead of the fast loop (tests, teaching) */

    /* --- dissipation --- */
    double eta;         /* viscosity of the velocity-gradient damping, Pa s */

    /* --- loading --- */
    int load;           /* LCE_LOAD_* */
    double speed;       /* film: clamp separation rate; disk: rim radial
                           speed; m/s (1e-3) */
    double strain_end;  /* stop at this applied strain (0.4) */
    double clamp_depth; /* extra clamped depth beyond the tagged faces, m */
    double stress_rate; /* load = traction: rate of the applied traction,
                           Pa/s */
    double ramp_strain; /* the clamps accelerate uniformly from rest until
                           this applied strain, then move at speed (0.002) */
    int roller;         /* film: 1 = clamps prescribe only the pull-axis
                           motion (free to slide across it), 0 = fully
                           clamped (default) */

    /* --- time stepping --- */
    double dt;          /* time step, s; 0 = cfl_fraction x limit */
    double cfl_fraction;/* default step as a fraction of the limit (0.5) */
    int allow_unstable; /* 1: accept dt above the limit (for tests) */
    double energy_guard;/* stop if total energy exceeds input work by this
                           factor of the current energy scale (blow-up) */
    int dt_cutbacks;    /* lce run: blow-ups (det F <= 0, energy growth)
                           survived by halving dt and continuing from the
                           restored state (0: stop at the first) */
    int svk_pass_inverted; /* 1: under vol_mode = svk an element may pass
                           through det F <= 0 and the run goes on (SVK's
                           energy depends on F only through C = F^T F, so
                           forces stay defined; the hypothesis of issue
                           23 item 2); 0 (default): the first det F <= 0
                           stops the run with the tet named.  A NaN det F
                           stops it either way */

    /* --- quasi-static loading (solver = fire, src/quasistatic.c) --- */
    int solver;         /* LCE_SOLVER_* */
    double qs_strain_step; /* applied strain per load increment (0.0025) */
    double qs_tol;      /* an increment is balanced when every free nodal
                           force is below qs_tol mu a^2, a^3 the mean volume
                           per node, and every director moved < relax_tol
                           in the last iteration (1e-4) */
    int qs_max_iter;    /* FIRE iterations allowed per increment (20000);
                           an increment that uses them all is counted as
                           unconverged, and the run goes on */
    double lbfgs_tangent; /* solver = lbfgs: 0 = precondition with the
                           rest-state stiffness throughout; r > 0 = with
                           the tangent of the relaxed energy, factored at
                           a run's first increment and again before every
                           increment that follows one of more than r
                           factor_cost force evaluations (chol.h; 0.22:
                           40 on film_paper, 115 on film_big; src/lbfgs.c),
                           no unit */
    int qs_branch;      /* solver = lbfgs: 0 (default) = each increment
                           ends at the balance the minimiser reaches; 1
                           (qs_branch = mode) = branch switching: after
                           each increment from qs_branch_from on, the
                           lowest eigenpair of the relaxed energy's
                           Hessian, and at a saddle a step down its mode
                           and a new balance (src/branch.c) */
    int qs_branch_iters; /* LOBPCG iterations per check at most (150) */
    double qs_branch_from; /* applied strain from which the checks run
                           (0): below a known threshold they only cost,
                           no unit */

    /* --- execution --- */
    int threads;        /* partitions of the element pass (1): the tets are
                           split into this many contiguous ranges, each
                           with its own force accumulator, whose directors
                           see the other ranges' as they were at the start
                           of the step; run in parallel in a build with
                           OMP=1, one after another otherwise, with the
                           same result (deterministic for a given value) */
} lce_params;

/* Fills p with the paper's values and the project's documented defaults. */
void lce_params_default(lce_params *p);

/* Lame's first parameter lambda = B - 2 mu / 3, Pa. */
double lce_params_lambda(const lce_params *p);

/* The scene word of p->element: "plain", "anp" or "anpf". */
const char *lce_params_element_name(const lce_params *p);

/* The SVK volume term needs lambda > -2 mu / 3, i.e. bulk > 0 after
 * rounding against mu (mu = 1e300 loses the default bulk):
 * LCE_ERR_RANGE with the values, else LCE_OK. */
int lce_params_check_bulk(const lce_params *p, lce_diag *d);

/* Longitudinal wave speed sqrt((B + 4 mu/3)/rho), m/s (with mass scaling). */
double lce_params_wave_speed(const lce_params *p);

#endif
