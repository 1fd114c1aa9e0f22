/*
 * chol.h -- a sparse Cholesky factor K = L L^T of a symmetric positive
 * definite stiffness assembled from tets, in 3x3 node blocks, with a
 * nested-dissection ordering (src/chol.c, src/README.md section 13).
 * solver = lbfgs preconditions with it (lbfgs.h); nothing else depends on
 * it.  The caller owns the struct (it is large: see LCE_CHOL_BLOCKS in
 * config.h) and fills `fixed` before lce_chol_factor.
 *
 * Use: lce_chol_analyse once per mesh (ordering and symbolic
 * factorisation), lce_chol_factor once per matrix (the numeric factor,
 * through a callback giving each tet's stiffness blocks), lce_chol_solve
 * per right-hand side.
 */
#ifndef LCE_CHOL_H
#define LCE_CHOL_H

#include "lce/mesh.h"

/* Leaves of the nested dissection: a part of at most this many nodes is
 * not split further (its nodes stay in the order of the split above). */
#define LCE_CHOL_LEAF 8

/* Levels of the dissection kept for the parallel solve: up to
 * 2^LCE_CHOL_LEVELS independent parts (lce_chol_partition). */
#define LCE_CHOL_LEVELS 2
#define LCE_CHOL_MAX_PARTS (1 << LCE_CHOL_LEVELS)

/* The 3x3 blocks K_e(a, b), b = 0..3, of tet t's element stiffness for
 * its local node a (blk[b][3 i + j]: row i = direction i of node a,
 * column j = direction j of node b), N/m. */
typedef void (*lce_chol_rows_fn)(const void *ctx, int32_t t, int a,
                                 double blk[4][9]);

typedef struct lce_chol {
    int32_t n;          /* nodes (block rows) of the analysed mesh */
    long n_blocks;      /* off-diagonal 3x3 blocks of L (capacity:
                           LCE_CHOL_BLOCKS) */
    long k_blocks;      /* off-diagonal blocks of K's lower triangle
                           (for the fill ratio) */
    int32_t n_seps;     /* nodes in separators of the dissection */
    double factor_cost; /* sum c_j^2 / sum c_j over the factor's column
                           counts c_j: the factorisation's block
                           operations (~c_j^2 / 2 per column) per block
                           the solve reads twice; film_paper 183,
                           film_big 522 */

    /* Input to lce_chol_factor: bit c set = direction c of the node is
     * fixed: its row and column of K are replaced by the identity's. */
    unsigned char fixed[LCE_MAX_NODES];

    /* The ordering: node at each position, position of each node. */
    int32_t perm[LCE_MAX_NODES];
    int32_t pos[LCE_MAX_NODES];
    /* The node-to-tet incidence (CSR: tets of node i at
     * tinc[tstart[i]..tstart[i+1]-1]). */
    int32_t tstart[LCE_MAX_NODES + 1];
    int32_t tinc[4 * LCE_MAX_TETS];

    /* The factor, by positions: parent[j] is j's parent in the
     * elimination tree (-1 at a root); column j's off-diagonal blocks
     * L(row[p], j), row[p] > j increasing (row and val filled by
     * lce_chol_factor, colp by lce_chol_analyse), are val[p] for p in
     * colp[j]..colp[j+1]-1 (3x3 row-major, sqrt(N/m); float: half the
     * memory and the solve's traffic, formed and applied in double);
     * dinv[j] is the inverse of the lower-triangular diagonal block
     * L(j, j) (row-major, upper part 0), sqrt(m/N). */
    int32_t parent[LCE_MAX_NODES];
    long colp[LCE_MAX_NODES + 1];
    int32_t row[LCE_CHOL_BLOCKS];
    float val[LCE_CHOL_BLOCKS][9];
    double dinv[LCE_MAX_NODES][9];

    /* The dissection's first levels: the position ranges [lvl_lo,
     * lvl_hi) of the lvl_n[l] parts at level l (a leaf carried down). */
    int lvl_n[LCE_CHOL_LEVELS + 1];
    int32_t lvl_lo[LCE_CHOL_LEVELS + 1][LCE_CHOL_MAX_PARTS];
    int32_t lvl_hi[LCE_CHOL_LEVELS + 1][LCE_CHOL_MAX_PARTS];
    /* The solve's parts (lce_chol_partition): n_parts position ranges
     * [part_lo, part_hi), increasing; the n_top positions outside them
     * (the separators above them) in top[], increasing; topi[j]: j's
     * index in top[], or -1 in a part. */
    int n_parts;
    int32_t part_lo[LCE_CHOL_MAX_PARTS], part_hi[LCE_CHOL_MAX_PARTS];
    int32_t n_top;
    int32_t top[LCE_MAX_NODES];
    int32_t topi[LCE_MAX_NODES];
    /* Per part: its updates of the top rows, 3 per top index in the
     * solve, a 3x3 block per top index in the factorisation. */
    double buf[LCE_CHOL_MAX_PARTS][9 * LCE_MAX_NODES];

    /* Scratch (no meaning between calls). */
    long next[LCE_MAX_NODES];     /* the next free slot of each column */
    int32_t flag[LCE_MAX_NODES];  /* row subtree marks / dissection tags */
    int32_t stack[LCE_MAX_NODES]; /* a row's pattern, topological order */
    int32_t tmp[LCE_MAX_NODES];
    double work[LCE_MAX_NODES][9];  /* one block row of the factor */
    double z[3 * LCE_MAX_NODES];    /* a vector in position order */
} lce_chol;

/* The ordering (nested dissection by coordinate bisection of the mesh's
 * nodes) and the symbolic factorisation (elimination tree, the pattern of
 * L and its column pointers).  Returns 0, or LCE_ERR_CAPACITY when L
 * needs more than LCE_CHOL_BLOCKS blocks (d says how many and how to
 * rebuild). */
int lce_chol_analyse(lce_chol *c, const lce_mesh *m, lce_diag *d);

/* The numeric factorisation of K = sum over tets of fn's blocks (rows
 * and columns of fixed directions replaced by the identity's), by the
 * up-looking method, after lce_chol_analyse of the same mesh.  Returns 0,
 * or -1 if a pivot is not positive to 1e-10 of its diagonal (K not
 * positive definite) or the analysis found the factor over capacity. */
int lce_chol_factor(lce_chol *c, const lce_mesh *m, lce_chol_rows_fn fn,
                    const void *ctx);

/* The parts for up to `parts` threads: the largest power of two <= parts
 * (at most LCE_CHOL_MAX_PARTS) subtrees of the dissection, which the
 * factorisation and the forward and back substitutions run at once (in
 * parallel in a build with OpenMP, one after another otherwise: the same
 * result; a factorisation with parts differs from the one-part factor
 * only in the separator columns' rounding, chol.c factor_top_row).  One part
 * (the default after lce_chol_analyse) is the plain sequential solve.
 * Returns the number of parts (fewer if the mesh is small). */
int lce_chol_partition(lce_chol *c, int parts);

/* v <- K^-1 v (3 entries per node, node order: x y z of node i at 3i..),
 * by a forward and a back substitution with the factor. */
void lce_chol_solve(lce_chol *c, double *v);

#endif
