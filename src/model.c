/*
 * model.c -- parameter defaults (the paper's values where it gives them; the
 * project's documented choices where it does not: see src/README.md).
 */
#include "lce/model.h"

#include <math.h>

void lce_params_default(lce_params *p)
{
    p->mu = 5.7e5;            /* paper */
    p->bulk = 2.8e7;          /* paper */
    p->vol_mode = LCE_VOL_SVK;
    p->element = LCE_ELEMENT_PLAIN; /* paper; src/README.md section 2b */
    p->rho = 1000.0;          /* not in the paper: a typical elastomer */
    p->mass_scale = 1.0;
    p->S = 1.0;               /* not in the paper; thresholds grow with S */
    p->alpha = p->mu;         /* paper: alpha = mu */
    p->beta = 0.3 * p->mu;    /* paper: beta = 0.3 mu */
    p->frank_mode = LCE_FRANK_AREA;
    p->frank_K = 1e-7;        /* paper's gamma = 1e-7 read as K in newtons */
    p->gamma_pair = 1e-13;    /* literal per-pair form, J (option only) */
    p->nematic = 1;
    p->angle_deg = 90.0;
    p->relax_sweeps = 4;
    p->relax_tol = 1e-3;      /* a jump: see src/README.md section 4 */
    p->relax_every = 1;
    p->relax_order = LCE_RELAX_CONSISTENT;
    p->reference_kernels = 0;
    p->eta = 0.5;             /* not in the paper: Pa s, see src/README.md */
    p->load = LCE_LOAD_NONE;
    p->speed = 1e-3;          /* paper: 1 mm/s */
    p->strain_end = 0.4;
    p->clamp_depth = 0.0;
    p->ramp_strain = 0.002;
    p->stress_rate = 0.0;
    p->roller = 0;
    p->dt = 0.0;
    p->cfl_fraction = 0.5;
    p->allow_unstable = 0;
    p->energy_guard = 10.0;
    p->threads = 1;
    p->dt_cutbacks = 0;
    p->svk_pass_inverted = 0;
    p->solver = LCE_SOLVER_DYNAMIC;
    p->qs_strain_step = 0.0025;
    p->qs_tol = 1e-4;
    p->qs_max_iter = 20000;
    p->qs_branch = 0;
    p->qs_branch_iters = 150;
    p->qs_branch_from = 0.0;
    p->lbfgs_tangent = 0.22;
}

const char *lce_params_element_name(const lce_params *p)
{
    return p->element == LCE_ELEMENT_ANPF  ? "anpf"
           : p->element == LCE_ELEMENT_ANP ? "anp"
                                           : "plain";
}

double lce_params_lambda(const lce_params *p)
{
    return p->bulk - 2.0 * p->mu / 3.0;
}

int lce_params_check_bulk(const lce_params *p, lce_diag *d)
{
    if (p->vol_mode != LCE_VOL_SVK || lce_params_lambda(p) > -2.0 * p->mu / 3.0)
        return LCE_OK;
    return lce_diag_set(d, LCE_ERR_RANGE, "bulk %g Pa against mu %g Pa: "
                        "lambda = bulk - 2 mu / 3 must exceed -2 mu / 3 "
                        "(bulk > 0 and not lost in mu's round-off)", p->bulk,
                        p->mu);
}

double lce_params_wave_speed(const lce_params *p)
{
    return sqrt((p->bulk + 4.0 * p->mu / 3.0) / (p->rho * p->mass_scale));
}
