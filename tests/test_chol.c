/*
 * test_chol.c -- the sparse Cholesky factor (include/lce/chol.h): the
 * nested-dissection ordering, the symbolic factorisation against a dense
 * elimination, the numeric factor against a dense Cholesky in double, the
 * solve against the residual of the assembled matrix, and the capacity
 * error.  The stiffness here is linear elasticity assembled from the mesh
 * coordinates by this file (not lbfgs.c's copy), lambda = 50 mu (nearly
 * incompressible, like the films).
 */
#include "lce/chol.h"
#include "lce/quasistatic.h"
#include "lce/scene.h"
#include "test.h"
#include "test_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DN 128          /* nodes of the dense factor reference */
#define DM (3 * DN)
#define FN 400          /* nodes of the dense fill count */

static lce_mesh cm;
static double kd[DM][DM]; /* K, dense, in the factor's order */
static double ld[DM][DM]; /* its dense Cholesky factor */
static unsigned char fill[FN][FN];
static double vb[DM], vx[DM], vr[DM], vs[DM];
static float val1[DN * DN / 2][9]; /* the one-part factor's blocks */
static double dinv1[DN][9];        /* and its inverted diagonals */

static const double LAM = 50.0, MU = 1.0;

/* Gradients of tet t's shape functions from the coordinates (Dm^-1 by
 * the adjugate), and the volume. */
static double tet_grads(const lce_mesh *m, int32_t t, double g[4][3])
{
    const int32_t *q = m->tet[t];
    double D[3][3], det;
    int c;
    for (c = 0; c < 3; c++) {
        D[0][c] = m->x[q[c + 1]] - m->x[q[0]];
        D[1][c] = m->y[q[c + 1]] - m->y[q[0]];
        D[2][c] = m->z[q[c + 1]] - m->z[q[0]];
    }
    det = D[0][0] * (D[1][1] * D[2][2] - D[1][2] * D[2][1]) -
          D[0][1] * (D[1][0] * D[2][2] - D[1][2] * D[2][0]) +
          D[0][2] * (D[1][0] * D[2][1] - D[1][1] * D[2][0]);
    /* row a-1 of Dm^-1 = grad N_a: the cofactors of column a-1 / det */
    for (c = 0; c < 3; c++) {
        const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
        g[c + 1][0] = (D[1][c1] * D[2][c2] - D[1][c2] * D[2][c1]) / det;
        g[c + 1][1] = (D[2][c1] * D[0][c2] - D[2][c2] * D[0][c1]) / det;
        g[c + 1][2] = (D[0][c1] * D[1][c2] - D[0][c2] * D[1][c1]) / det;
    }
    for (c = 0; c < 3; c++)
        g[0][c] = -(g[1][c] + g[2][c] + g[3][c]);
    return det / 6.0;
}

static void rows(const void *ctx, int32_t t, int a, double blk[4][9])
{
    const lce_mesh *m = ctx;
    double g[4][3];
    const double V = tet_grads(m, t, g);
    int b, i, j;
    for (b = 0; b < 4; b++) {
        const double gg = g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2];
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                blk[b][3 * i + j] =
                    V * (LAM * g[a][i] * g[b][j] +
                         MU * ((i == j ? gg : 0.0) + g[a][j] * g[b][i]));
    }
}

/* The box mesh of the tests, its ends held: x = 0 fully, x = Lx in x
 * only (a roller's pattern: both kinds of fixed mask). */
static int box(lce_chol *c, int nx, int ny, int nz, double jitter)
{
    int32_t i;
    if (lce_test_box(&cm, nx, ny, nz, 1.0, 0.5, 0.25, jitter) != 0)
        return -1;
    for (i = 0; i < cm.n_nodes; i++)
        c->fixed[i] = cm.x[i] < 1e-9 ? 7 : cm.x[i] > 1.0 - 1e-9 ? 1 : 0;
    return 0;
}

/* kd <- K in position order (fixed directions: identity rows/columns). */
static void dense_assemble(const lce_chol *c)
{
    const int32_t n3 = 3 * cm.n_nodes;
    int32_t t, i, j;
    for (i = 0; i < n3; i++)
        for (j = 0; j < n3; j++)
            kd[i][j] = 0.0;
    for (t = 0; t < cm.n_tets; t++) {
        int a, b, r, s;
        for (a = 0; a < 4; a++) {
            double blk[4][9];
            const int32_t u = cm.tet[t][a];
            rows(&cm, t, a, blk);
            for (b = 0; b < 4; b++) {
                const int32_t v = cm.tet[t][b];
                for (r = 0; r < 3; r++)
                    for (s = 0; s < 3; s++)
                        if (!((c->fixed[u] >> r) & 1) && !((c->fixed[v] >> s) & 1))
                            kd[3 * c->pos[u] + r][3 * c->pos[v] + s] +=
                                blk[b][3 * r + s];
            }
        }
    }
    for (i = 0; i < cm.n_nodes; i++) {
        int r;
        for (r = 0; r < 3; r++)
            if ((c->fixed[i] >> r) & 1)
                kd[3 * c->pos[i] + r][3 * c->pos[i] + r] = 1.0;
    }
}

/* The number of off-diagonal blocks of L by dense symbolic elimination
 * of the node graph in position order (George & Liu's elimination graph:
 * eliminating k joins all its later neighbours). */
static long dense_fill(const lce_chol *c)
{
    const int32_t n = cm.n_nodes;
    int32_t t, i, j, k;
    long cnt = 0;
    memset(fill, 0, sizeof fill);
    for (t = 0; t < cm.n_tets; t++) {
        int a, b;
        for (a = 0; a < 4; a++)
            for (b = 0; b < 4; b++)
                fill[c->pos[cm.tet[t][a]]][c->pos[cm.tet[t][b]]] = 1;
    }
    for (k = 0; k < n; k++)
        for (i = k + 1; i < n; i++)
            if (fill[i][k])
                for (j = k + 1; j < n; j++)
                    if (fill[j][k])
                        fill[i][j] = 1;
    for (j = 0; j < n; j++)
        for (i = j + 1; i < n; i++)
            cnt += fill[i][j];
    return cnt;
}

/* The ordering is a permutation; the pattern is what a dense elimination
 * fills (exactly: same count, and every structurally filled block
 * stored); the tree is the pattern's (parent(j) = first row below j,
 * Liu 1990 eq. 2.1); the factor matches a dense Cholesky of the same K
 * to float rounding; a solve leaves a residual at the float factor's
 * level, and one step of iterative refinement in double contracts it by
 * that level again (to 1e-8: the solve is K^-1 to ~1e-5). */
static void test_factor_matches_dense(void)
{
    lce_chol *c = &lce_cli_lbfgs()->chol;
    lce_diag d;
    int32_t n, n3, i, j, k;
    long p;
    double err = 0.0, scale = 0.0, rb, rx;
    unsigned seed = 7u;
    int it;
    lce_cli_lbfgs()->factored = 0; /* the preconditioner's key goes stale */
    ENSURE(box(c, LCE_MAX_NODES >= DN ? 6 : 3, LCE_MAX_NODES >= DN ? 4 : 2, 2, 0.25) == 0);
    n = cm.n_nodes, n3 = 3 * n;
    ENSURE(n <= DN);
    if (lce_chol_analyse(c, &cm, &d) == LCE_ERR_CAPACITY)
        return; /* the tiny build's limit: test_capacity_tiny */
    ENSURE(c->n == n);
    for (i = 0; i < n; i++)
        vs[i] = 0.0;
    for (k = 0; k < n; k++) {
        ENSURE(c->perm[k] >= 0 && c->perm[k] < n && vs[c->perm[k]] == 0.0);
        vs[c->perm[k]] = 1.0;
        ENSURE(c->pos[c->perm[k]] == k);
    }
    ENSURE(c->n_blocks == dense_fill(c));
    ENSURE(c->k_blocks < c->n_blocks);
    ENSURE(lce_chol_factor(c, &cm, rows, &cm) == 0);
    for (j = 0; j < n; j++) {
        ENSURE(c->colp[j + 1] >= c->colp[j]);
        ENSURE(c->parent[j] == (c->colp[j + 1] > c->colp[j] ? c->row[c->colp[j]] : -1));
        for (p = c->colp[j]; p < c->colp[j + 1]; p++) {
            ENSURE(c->row[p] > j && fill[c->row[p]][j]);
            ENSURE(p == c->colp[j] || c->row[p] > c->row[p - 1]);
        }
    }
    dense_assemble(c);
    for (j = 0; j < n3; j++) { /* ld <- chol(kd), column by column */
        double s = kd[j][j];
        for (k = 0; k < j; k++)
            s -= ld[j][k] * ld[j][k];
        ENSURE(s > 0.0);
        ld[j][j] = sqrt(s);
        for (i = j + 1; i < n3; i++) {
            s = kd[i][j];
            for (k = 0; k < j; k++)
                s -= ld[i][k] * ld[j][k];
            ld[i][j] = s / ld[j][j];
        }
    }
    /* the sparse factor's blocks against ld, relative to each row's scale
     * sqrt(K_rr) (a row of the diagonally scaled factor has unit norm);
     * a block not stored must be zero in ld */
    for (j = 0; j < n; j++) {
        for (p = c->colp[j]; p < c->colp[j + 1]; p++) {
            const int32_t r = c->row[p];
            int a, b;
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++) {
                    const double e = fabs((double)c->val[p][3 * a + b] -
                                          ld[3 * r + a][3 * j + b]) /
                                     sqrt(kd[3 * r + a][3 * r + a]);
                    err = fmax(err, e);
                    ld[3 * r + a][3 * j + b] = 0.0; /* checked */
                }
        }
        for (i = 3 * j; i < 3 * j + 3; i++) /* the diagonal block */
            for (k = 3 * j; k <= i; k++)
                ld[i][k] = 0.0;
    }
    for (i = 0; i < n3; i++)
        for (k = 0; k <= i; k++)
            scale = fmax(scale, fabs(ld[i][k]) / sqrt(kd[i][i]));
    ENSURE(scale < 1e-12); /* nothing outside the pattern */
    ENSURE(err < 1e-5);    /* measured 4.6e-7 */
    /* the solve: b random on the free directions (node order) */
    for (i = 0; i < n; i++) {
        int r;
        for (r = 0; r < 3; r++)
            vb[3 * i + r] = (c->fixed[i] >> r) & 1 ? 0.0 : lce_test_rand(&seed);
    }
    for (i = 0; i < n3; i++)
        vx[i] = 0.0;
    for (it = 0; it < 3; it++) {
        for (i = 0; i < n3; i++) { /* r = b - K x (kd is in position order) */
            double s = 0.0;
            for (k = 0; k < n3; k++)
                s += kd[3 * c->pos[i / 3] + i % 3][3 * c->pos[k / 3] + k % 3] * vx[k];
            vr[i] = vb[i] - s;
        }
        rb = 0.0, rx = 0.0;
        for (i = 0; i < n3; i++)
            rb += vb[i] * vb[i], rx += vr[i] * vr[i];
        rx = sqrt(rx / rb);
        if (it == 1)
            ENSURE(rx < 1e-3); /* one solve: measured 1.6e-5 */
        if (it == 2)
            ENSURE(rx < 1e-8); /* one refinement: measured 3.2e-10 */
        lce_chol_solve(c, vr);
        for (i = 0; i < n3; i++)
            vx[i] += vr[i];
    }
    for (i = 0; i < n; i++) { /* fixed directions stay 0 */
        int r;
        for (r = 0; r < 3; r++)
            if ((c->fixed[i] >> r) & 1)
                ENSURE(vx[3 * i + r] == 0.0);
    }
    /* The parallel solve's parts (2 and 4): disjoint, increasing, each
     * column's rows inside its part or in the top; the factorisation by
     * parts: the parts' columns bitwise the one-part factor's (the same
     * operations per row), the separators' columns and diagonals to the
     * float factor's rounding (the separator rows sum the parts' updates
     * in part order: chol.c factor_top_row); the solve the same as the
     * one-part solve to round-off (only the order of the top rows'
     * updates differs), and the same bits on a second call. */
    ENSURE(c->n_blocks <= DN * DN / 2);
    memcpy(val1, c->val, (size_t)c->n_blocks * sizeof c->val[0]);
    memcpy(dinv1, c->dinv, (size_t)n * sizeof c->dinv[0]);
    for (it = 2; it <= 4; it += 2) {
        int r, np = lce_chol_partition(c, it);
        int32_t covered = c->n_top;
        double dmax = 0.0, vmax = 0.0, emax = 0.0;
        ENSURE(np == it);
        ENSURE(lce_chol_factor(c, &cm, rows, &cm) == 0);
        for (j = 0; j < n; j++) {
            const int sep = c->topi[j] >= 0;
            for (p = c->colp[j]; p < c->colp[j + 1]; p++) {
                int a;
                for (a = 0; a < 9; a++) {
                    const double e = fabs((double)c->val[p][a] - (double)val1[p][a]) /
                                     (fabs((double)val1[p][a]) + 1e-3 * fabs((double)dinv1[j][0]));
                    if (!sep)
                        ENSURE(c->val[p][a] == val1[p][a]);
                    emax = fmax(emax, e);
                }
            }
            for (k = 0; k < 9; k++) {
                if (!sep)
                    ENSURE(c->dinv[j][k] == dinv1[j][k]);
                else
                    emax = fmax(emax, fabs(c->dinv[j][k] - dinv1[j][k]) /
                                          (fabs(dinv1[j][k]) + 1e-3 * fabs(dinv1[j][0])));
            }
        }
        /* a float's last bit is 6e-8 relative; measured 4.2e-13 (the
         * diagonals; no stored float differs on this box) */
        ENSURE(emax < 1e-6);
        for (r = 0; r < np; r++) {
            ENSURE(c->part_lo[r] < c->part_hi[r]);
            ENSURE(r == 0 || c->part_lo[r] >= c->part_hi[r - 1]);
            covered += c->part_hi[r] - c->part_lo[r];
            for (j = c->part_lo[r]; j < c->part_hi[r]; j++) {
                ENSURE(c->topi[j] == -1);
                for (p = c->colp[j]; p < c->colp[j + 1]; p++)
                    ENSURE(c->row[p] < c->part_hi[r] || c->topi[c->row[p]] >= 0);
            }
        }
        ENSURE(covered == n && c->n_top > 0);
        for (i = 0; i < n3; i++)
            vr[i] = vb[i];
        lce_chol_solve(c, vr);
        for (i = 0; i < n3; i++)
            vs[i] = vb[i];
        lce_chol_solve(c, vs);
        for (i = 0; i < n3; i++)
            ENSURE(vs[i] == vr[i]);
        (void)lce_chol_partition(c, 1);
        ENSURE(c->n_parts == 1 && c->n_top == 0);
        for (i = 0; i < n3; i++)
            vs[i] = vb[i];
        lce_chol_solve(c, vs);
        for (i = 0; i < n3; i++) {
            dmax = fmax(dmax, fabs(vs[i] - vr[i]));
            vmax = fmax(vmax, fabs(vs[i]));
        }
        ENSURE(dmax <= 1e-12 * vmax); /* measured: see BENCH.md */
    }
}

/* Fill on cases with a known count: one tet (K full: 6 blocks in any
 * order); two tets on a face, in a leaf's order (0 1 2 3 4, an apex
 * first: eliminating a node joins only nodes already joined, so L has
 * K's 9 blocks); and structured boxes (no jitter), where the count must
 * be the dense elimination's, and nested dissection must beat the
 * box's natural order (x fastest, z slowest: a band one x-y layer wide)
 * on a plate, by a margin measured here (2-D nested dissection's fill
 * grows as n log n, a band's as n^1.5: George 1973). */
static void test_fill_known(void)
{
    lce_chol *c = &lce_cli_lbfgs()->chol;
    lce_diag d;
    int32_t i;
    long nd, nat;
    lce_cli_lbfgs()->factored = 0;
    ENSURE(box(c, 1, 1, 1, 0.0) == 0); /* 8 nodes, 6 tets */
    cm.n_tets = 1;
    cm.tet[0][0] = 0, cm.tet[0][1] = 1, cm.tet[0][2] = 2, cm.tet[0][3] = 3;
    cm.n_nodes = 4;
    ENSURE(lce_chol_analyse(c, &cm, &d) == 0);
    ENSURE(c->n_blocks == 6 && c->k_blocks == 6);
    cm.n_tets = 2; /* a second tet on face 1 2 3 */
    cm.tet[1][0] = 4, cm.tet[1][1] = 1, cm.tet[1][2] = 3, cm.tet[1][3] = 2;
    cm.n_nodes = 5;
    ENSURE(lce_chol_analyse(c, &cm, &d) == 0);
    ENSURE(c->n_blocks == 9 && c->k_blocks == 9);
    for (i = 0; i < 5; i++)
        ENSURE(c->perm[i] == i);
    if (LCE_MAX_NODES < FN || LCE_MAX_TETS < 6 * 16 * 16 * 2)
        return;
    ENSURE(box(c, 12, 8, 2, 0.0) == 0); /* 13 x 9 x 3 = 351 nodes */
    ENSURE(cm.n_nodes <= FN);
    ENSURE(lce_chol_analyse(c, &cm, &d) == 0);
    nd = c->n_blocks;
    ENSURE(nd == dense_fill(c));
    for (i = 0; i < cm.n_nodes; i++) /* lce_test_box numbers x fastest */
        c->perm[i] = c->pos[i] = i;
    nat = dense_fill(c);
    ENSURE(nd * 2 < nat); /* measured 11,231 against 31,758 */
}

/* A factor over LCE_CHOL_BLOCKS is refused, by lce_chol_analyse, by
 * lce_qs_increment with solver = lbfgs and by lce run before it writes
 * anything, with the count and the make command (the tiny build's
 * CHOL_BLOCKS = 512 is below this mesh's fill). */
static void test_capacity_tiny(void)
{
    static lce_world *cw;
    lce_chol *c = &lce_cli_lbfgs()->chol;
    lce_params p;
    lce_diag d;
    lce_qs_info info;
    long need;
    lce_cli_lbfgs()->factored = 0;
    ENSURE(box(c, 5, 2, 2, 0.25) == 0); /* 54 nodes, 120 tets */
    if (lce_chol_analyse(c, &cm, &d) == 0) {
        ENSURE(c->n_blocks == dense_fill(c) && c->n_blocks <= LCE_CHOL_BLOCKS);
        return; /* fits: nothing to refuse in this build */
    }
    need = c->n_blocks;
    ENSURE(need > LCE_CHOL_BLOCKS);
    ENSURE(strstr(d.msg, "needs") != NULL);
    ENSURE(strstr(d.msg, "over LCE_CHOL_BLOCKS=") != NULL);
    ENSURE(strstr(d.msg, "make CHOL_BLOCKS=") != NULL);
    if (cw == NULL) /* allocated once (test_anp.c: the .bss limit) */
        cw = (lce_world *)calloc(1, sizeof *cw);
    ENSURE(cw != NULL);
    lce_params_default(&p);
    p.load = LCE_LOAD_FILM;
    p.solver = LCE_SOLVER_LBFGS;
    ENSURE(lce_world_init(cw, &cm, &p, &d) == 0);
    cw->lbfgs = lce_cli_lbfgs();
    ENSURE(lce_qs_increment(cw, 0.01, &info, &d) == LCE_ERR_CAPACITY);
    ENSURE(strncmp(d.msg, "solver = lbfgs: the stiffness factor of 54 nodes needs", 54) == 0);
    ENSURE(strstr(d.msg, "over LCE_CHOL_BLOCKS=") != NULL);
    ENSURE(cw->step == 0);
    { /* lce run: refused before the output directory is made */
        char args[1400], dir[600];
        const char *sc = lce_test_mesh_scene(&cm, "chol_cap",
                                             "load = film\nsolver = lbfgs\n"
                                             "strain_end = 0.01\n");
        ENSURE(sc != NULL);
        snprintf(dir, sizeof dir, "%s/chol_cap_out", lce_test_tmp);
        snprintf(args, sizeof args, "run %s --quiet --out %s", sc, dir);
        ENSURE(lce_test_cli(args, "chol") == 2);
        ENSURE(strstr(lce_test_err, "lce run: solver = lbfgs: the stiffness "
                                    "factor of 54 nodes needs") != NULL);
        ENSURE(strstr(lce_test_err, "block-Jacobi") == NULL);
        ENSURE(!lce_test_exists(dir, "series.csv"));
    }
}

const lce_test_case lce_suite_chol[] = {
    {"factor_matches_dense", test_factor_matches_dense},
    {"fill_known", test_fill_known},
    {"capacity_tiny", test_capacity_tiny},
    {NULL, NULL},
};
