/*
 * hotloop.h -- the fast fused element pass (src/hotloop.c): the same
 * physics as the reference kernels of tet.h for the St Venant-Kirchhoff
 * energy, in one loop shaped for speed.
 */
#ifndef LCE_HOTLOOP_H
#define LCE_HOTLOOP_H

#include "lce/sim.h"

/* What the pass needs (a context struct; loop-invariant). */
typedef struct lce_hotloop_ctx {
    double lambda, mu;     /* Lame constants, Pa */
    double alpha, beta, S; /* nematic coupling and memory, Pa; order */
    double eta;            /* viscosity, Pa s */
    int nematic;           /* director terms on */
    int relax;             /* relax each director (Gauss-Seidel) first */
    int frank;             /* neighbour term in the relaxation */
    int visc;              /* viscous stress on */
} lce_hotloop_ctx;

/* What it measured. */
typedef struct lce_hotloop_out {
    double e_pot;   /* elastic + local nematic energy, J */
    double diss;    /* viscous dissipation rate, W */
    double relax;   /* energy released by relaxation, J */
    double max_dn;  /* largest director change, rad */
    double min_J;   /* smallest det F */
    int32_t bad;    /* first tet with det F <= 0, or -1 */
} lce_hotloop_out;

/* Zeroes w->fx.. and fills them with the nodal forces of every tet. */
void lce_hotloop_pass(lce_world *w, const lce_hotloop_ctx *c,
                      lce_hotloop_out *o);

#endif
