/*
 * lbfgs.h -- the work arrays of the L-BFGS quasi-static minimiser (scene
 * key solver = lbfgs; src/lbfgs.c, quasistatic.h lce_qs_lbfgs,
 * src/README.md section 13).  The world holds one (sim.h), so the caller
 * owns it like every other array; nothing in it survives from one
 * increment to the next.
 */
#ifndef LCE_LBFGS_H
#define LCE_LBFGS_H

#include "lce/chol.h"

/* Vectors run over 3 degrees of freedom per node (x y z of node i at
 * 3i, 3i+1, 3i+2); the fixed ones (driven nodes, a roller's x) are 0 in
 * every vector, so plain dot products are over the free ones.  Memory:
 * (3 LCE_LBFGS_M + 5) x 3 + 6 doubles per node of LCE_MAX_NODES, and the
 * factor (chol.h). */
typedef struct lce_lbfgs_work {
    double s[LCE_LBFGS_M][3 * LCE_MAX_NODES]; /* steps x_k+1 - x_k, m */
    double y[LCE_LBFGS_M][3 * LCE_MAX_NODES]; /* gradient changes
                                                 g_k+1 - g_k, N */
    double py[LCE_LBFGS_M][3 * LCE_MAX_NODES]; /* P^-1 y of each pair
                                                  (P the preconditioner),
                                                  m */
    double pg[3 * LCE_MAX_NODES]; /* P^-1 g0, m */
    double rho[LCE_LBFGS_M];      /* 1 / (s . y) of each pair, 1/J */
    double a[LCE_LBFGS_M];        /* the two-loop recursion's
                                     coefficients, 1/m (scratch) */
    double x0[3 * LCE_MAX_NODES]; /* positions at the line search's
                                     start, m */
    double g0[3 * LCE_MAX_NODES]; /* energy gradient there (minus the
                                     free nodal forces), N */
    double g[3 * LCE_MAX_NODES];  /* gradient at the trial point, N */
    double d[3 * LCE_MAX_NODES];  /* search direction, m */
    double pinv[LCE_MAX_NODES][6];/* inverse of each node's 3x3 block of
                                     the rest-state stiffness (xx yy zz
                                     xy xz yz; fixed rows 0), m/N: the
                                     preconditioner when the factor below
                                     does not fit or does not exist */

    /* The rest-state stiffness K0 (free DOFs; a fixed DOF's row and
     * column replaced by the identity's) and its sparse Cholesky factor
     * (chol.h: nested-dissection order, 3x3 node blocks, float).  Built
     * once per mesh, parameters and drive pattern (the key below), kept
     * from one increment to the next. */
    lce_chol chol;
    int factored;   /* 2: chol holds the tangent's factor (lbfgs.c
                       tangent_rows, scene key lbfgs_tangent);
                       1: chol holds K0's factor for key; -1: K0 has no
                       factor (not positive definite: a film on rollers),
                       block-Jacobi used; -2: the factor is over
                       LCE_CHOL_BLOCKS (lce_qs_increment refuses the
                       increment; lce_qs_lbfgs alone uses block-Jacobi);
                       0: not built */
    double state;      /* lbfgs.c state_sum of the tangent's state */
    int32_t inc_evals; /* evaluations since the last
                          lce_qs_lbfgs_prepare (this increment's) */
    int parts;      /* the factor's solve parts (lce_chol_partition), for
                       w->hot_parts threads */
    double key[8];  /* what the factor was built from: mesh address, n
                       nodes, n tets, the factored shear modulus and B
                       (lbfgs.c k0_rows), a checksum of the drive flags, a
                       checksum of the reference volumes, tangent or not */
} lce_lbfgs_work;

#endif
