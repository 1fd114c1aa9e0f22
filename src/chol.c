/*
 * chol.c -- sparse Cholesky factorisation of a tet-assembled stiffness in
 * 3x3 node blocks (include/lce/chol.h; src/README.md section 13).
 *
 * Ordering: nested dissection (George, SIAM J. Numer. Anal. 10, 345
 * (1973)) by recursive coordinate bisection: a part of the mesh's nodes is
 * split at the median of its longest extent; the nodes of one half that
 * touch the other (through a tet) form a vertex separator (the half with
 * fewer such nodes gives it); the order is left, right, separator, each
 * half dissected the same way down to LCE_CHOL_LEAF nodes.  Eliminating a
 * separator last confines the fill of each half to itself and the
 * separator (George & Liu, Computer Solution of Large Sparse Positive
 * Definite Systems, 1981, ch. 8).  The geometry is enough here: the
 * meshes are quasi-uniform, so equal node counts are equal volumes and
 * a plane cut crosses ~(n)^(2/3) nodes (a thin film: its cross-section).
 *
 * Symbolic factorisation: the elimination tree (Liu, SIAM J. Matrix Anal.
 * Appl. 11, 134 (1990); Davis, Direct Methods for Sparse Linear Systems,
 * SIAM 2006, section 4.1, cs_etree with path compression), and the
 * pattern of each row k of L as the row subtree of k: the union of the
 * tree paths from the nodes of K's row k up to k (Davis 4.2, cs_ereach),
 * counted into column counts (Davis 4.4's first method: cost |L|).
 *
 * Numeric factorisation: the up-looking method (Davis 4.8, cs_chol), a
 * block row at a time: row k of L solves L(0:k-1, 0:k-1) L(k, 0:k-1)^T =
 * K(0:k-1, k) over the row subtree in topological order, then the
 * diagonal block is the 3x3 Cholesky factor of what is left.  Everything
 * is per node (one row index per 3x3 block: 9x less index traffic than
 * scalars); K's row k is assembled on the fly from the tets of node k
 * (the callback), so K itself is never stored.
 *
 * Static memory only: the arrays are the caller's (lce_chol); recursion
 * is an explicit stack bounded by the depth of the bisection.
 */
#include "lce/chol.h"

#include <math.h>

/* Ranges waiting on the dissection stack: each split halves a part, so
 * the depth is at most log2(LCE_MAX_NODES) + 1 < 64 and the stack holds
 * at most one pending sibling per level. */
#define ND_STACK 128

/* Heap sort's sift-down on idx[0..n) by the key k[idx] (ties by index). */
static void sift(int32_t *idx, const double *k, int32_t i, int32_t n)
{
    for (;;) {
        int32_t c = 2 * i + 1, top = i;
        if (c < n && (k[idx[c]] > k[idx[top]] ||
                      (k[idx[c]] == k[idx[top]] && idx[c] > idx[top])))
            top = c;
        c++;
        if (c < n && (k[idx[c]] > k[idx[top]] ||
                      (k[idx[c]] == k[idx[top]] && idx[c] > idx[top])))
            top = c;
        if (top == i)
            return;
        c = idx[i];
        idx[i] = idx[top];
        idx[top] = c;
        i = top;
    }
}

static void nodes_sort(int32_t *idx, const double *k, int32_t n)
{
    int32_t i;
    for (i = n / 2 - 1; i >= 0; i--)
        sift(idx, k, i, n);
    for (i = n - 1; i > 0; i--) {
        const int32_t t = idx[0];
        idx[0] = idx[i];
        idx[i] = t;
        sift(idx, k, 0, i);
    }
}

/* The node-to-tet incidence table. */
static void incidence_build(lce_chol *c, const lce_mesh *m)
{
    const int32_t n = m->n_nodes;
    int32_t i, t;
    int a;
    for (i = 0; i <= n; i++)
        c->tstart[i] = 0;
    for (t = 0; t < m->n_tets; t++)
        for (a = 0; a < 4; a++)
            c->tstart[m->tet[t][a] + 1]++;
    for (i = 0; i < n; i++) {
        c->tstart[i + 1] += c->tstart[i];
        c->tmp[i] = c->tstart[i];
    }
    for (t = 0; t < m->n_tets; t++)
        for (a = 0; a < 4; a++)
            c->tinc[c->tmp[m->tet[t][a]]++] = t;
}

/* 1 if node v shares a tet with a node tagged tag. */
static int touches(const lce_chol *c, const lce_mesh *m, int32_t v,
                   int32_t tag)
{
    int32_t p;
    for (p = c->tstart[v]; p < c->tstart[v + 1]; p++) {
        const int32_t *q = m->tet[c->tinc[p]];
        if (c->flag[q[0]] == tag || c->flag[q[1]] == tag ||
            c->flag[q[2]] == tag || c->flag[q[3]] == tag)
            return 1;
    }
    return 0;
}

/* Splits perm[lo..hi) (see the file comment) into left, right and the
 * separator, in that order; *nl, *nr the two halves left after the
 * separator is taken out. */
static void part_split(lce_chol *c, const lce_mesh *m, int32_t lo,
                       int32_t hi, int32_t stamp, int32_t *nl, int32_t *nr)
{
    const double *ax[3];
    const double *key;
    double best = -1.0;
    const int32_t mid = lo + (hi - lo) / 2;
    int32_t i, cnt[2] = {0, 0}, fill[3], base[3];
    int s, side;
    ax[0] = m->x, ax[1] = m->y, ax[2] = m->z;
    key = ax[0];
    for (s = 0; s < 3; s++) {
        double a = HUGE_VAL, b = -HUGE_VAL;
        for (i = lo; i < hi; i++) {
            a = fmin(a, ax[s][c->perm[i]]);
            b = fmax(b, ax[s][c->perm[i]]);
        }
        if (b - a > best) {
            best = b - a;
            key = ax[s];
        }
    }
    nodes_sort(c->perm + lo, key, hi - lo);
    for (i = lo; i < hi; i++)
        c->flag[c->perm[i]] = stamp + (i >= mid);
    for (i = lo; i < hi; i++) {
        const int h = i >= mid;
        cnt[h] += touches(c, m, c->perm[i], stamp + 1 - h);
    }
    side = cnt[1] < cnt[0]; /* the half whose boundary is the separator */
    for (i = side ? mid : lo; i < (side ? hi : mid); i++)
        if (touches(c, m, c->perm[i], stamp + 1 - side))
            c->flag[c->perm[i]] = stamp + 2;
    /* stable partition by tag: left, right, separator */
    fill[0] = mid - lo - (side ? 0 : cnt[0]);
    fill[1] = hi - mid - (side ? cnt[1] : 0);
    base[0] = 0, base[1] = fill[0], base[2] = fill[0] + fill[1];
    fill[0] = base[0], fill[1] = base[1], fill[2] = base[2];
    for (i = lo; i < hi; i++) {
        const int32_t v = c->perm[i];
        c->tmp[fill[c->flag[v] - stamp]++] = v;
    }
    for (i = lo; i < hi; i++)
        c->perm[i] = c->tmp[i - lo];
    *nl = base[1];
    *nr = base[2] - base[1];
    c->n_seps += hi - lo - base[2];
}

/* perm, pos: the nested-dissection order (explicit stack: parts pending
 * a split).  The ranges of the first LCE_CHOL_LEVELS levels are kept
 * (lvl_lo/lvl_hi; a range not split is carried down as itself) for
 * lce_chol_partition. */
static void order_build(lce_chol *c, const lce_mesh *m)
{
    int32_t lo_s[ND_STACK], hi_s[ND_STACK], i, stamp = 0;
    int dep_s[ND_STACK];
    int top = 0, l;
    for (i = 0; i < m->n_nodes; i++) {
        c->perm[i] = i;
        c->flag[i] = -1;
    }
    c->n_seps = 0;
    for (l = 0; l <= LCE_CHOL_LEVELS; l++)
        c->lvl_n[l] = 0;
    lo_s[top] = 0, hi_s[top] = m->n_nodes, dep_s[top] = 0, top++;
    while (top > 0) {
        int32_t lo, hi, nl, nr;
        int dep;
        top--;
        lo = lo_s[top], hi = hi_s[top], dep = dep_s[top];
        if (dep <= LCE_CHOL_LEVELS) {
            c->lvl_lo[dep][c->lvl_n[dep]] = lo;
            c->lvl_hi[dep][c->lvl_n[dep]++] = hi;
        }
        if (hi - lo <= LCE_CHOL_LEAF || top + 2 > ND_STACK) {
            for (l = dep + 1; l <= LCE_CHOL_LEVELS; l++) { /* carried down */
                c->lvl_lo[l][c->lvl_n[l]] = lo;
                c->lvl_hi[l][c->lvl_n[l]++] = hi;
            }
            continue; /* a leaf: any order */
        }
        part_split(c, m, lo, hi, stamp, &nl, &nr);
        stamp += 3;
        lo_s[top] = lo, hi_s[top] = lo + nl, dep_s[top] = dep + 1, top++;
        lo_s[top] = lo + nl, hi_s[top] = lo + nl + nr, dep_s[top] = dep + 1,
        top++;
    }
    for (i = 0; i < m->n_nodes; i++)
        c->pos[c->perm[i]] = i;
}

/* The pattern of row k of L (positions < k) into stack[top..n), in
 * topological order (each before its ancestors): the row subtree, the
 * union of the tree paths from K's row k up to k (Davis, cs_ereach).
 * flag[] marks the visited nodes with k. */
static int32_t row_pattern(lce_chol *c, const lce_mesh *m, int32_t k,
                           int32_t top, int32_t *tmp)
{
    const int32_t v = c->perm[k];
    int32_t p;
    c->flag[k] = k;
    for (p = c->tstart[v]; p < c->tstart[v + 1]; p++) {
        const int32_t *q = m->tet[c->tinc[p]];
        int a;
        for (a = 0; a < 4; a++) {
            int32_t i = c->pos[q[a]], len = 0;
            if (i > k)
                continue;
            for (; i >= 0 && c->flag[i] != k; i = c->parent[i]) {
                tmp[len++] = i;
                c->flag[i] = k;
            }
            while (len > 0)
                c->stack[--top] = tmp[--len];
        }
    }
    return top;
}

/* The elimination tree (Davis, cs_etree: ancestors with path compression,
 * tmp[] the ancestor links) and the count of K's off-diagonal blocks
 * (stack[] marks the neighbours already counted). */
static void etree_build(lce_chol *c, const lce_mesh *m)
{
    int32_t k, p;
    c->k_blocks = 0;
    for (k = 0; k < c->n; k++)
        c->stack[k] = -1;
    for (k = 0; k < c->n; k++) {
        const int32_t v = c->perm[k];
        c->parent[k] = -1;
        c->tmp[k] = -1;
        for (p = c->tstart[v]; p < c->tstart[v + 1]; p++) {
            const int32_t *q = m->tet[c->tinc[p]];
            int a;
            for (a = 0; a < 4; a++) {
                int32_t i = c->pos[q[a]], inext;
                if (i >= k)
                    continue;
                if (c->stack[i] != k) {
                    c->stack[i] = k;
                    c->k_blocks++;
                }
                for (; i != -1 && i < k; i = inext) {
                    inext = c->tmp[i];
                    c->tmp[i] = k;
                    if (inext == -1)
                        c->parent[i] = k;
                }
            }
        }
    }
}

int lce_chol_analyse(lce_chol *c, const lce_mesh *m, lce_diag *d)
{
    int32_t k, j;
    c->n = m->n_nodes;
    c->n_blocks = 0;
    incidence_build(c, m);
    order_build(c, m);
    c->n_parts = 1; /* the sequential solve until lce_chol_partition */
    etree_build(c, m);
    for (j = 0; j < c->n; j++) {
        c->next[j] = 0;
        c->flag[j] = -1;
    }
    for (k = 0; k < c->n; k++) {
        int32_t p;
        for (p = row_pattern(c, m, k, c->n, c->tmp); p < c->n; p++)
            c->next[c->stack[p]]++;
    }
    c->colp[0] = 0;
    c->factor_cost = 0.0;
    for (j = 0; j < c->n; j++) {
        c->colp[j + 1] = c->colp[j] + c->next[j];
        c->factor_cost += (double)c->next[j] * (double)c->next[j];
    }
    c->n_blocks = c->colp[c->n];
    c->factor_cost /= c->n_blocks > 0 ? (double)c->n_blocks : 1.0;
    if (c->n_blocks > (long)LCE_CHOL_BLOCKS)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "the stiffness factor of %ld nodes needs %ld "
                            "3x3 blocks, over LCE_CHOL_BLOCKS=%ld (rebuild "
                            "with make CHOL_BLOCKS=%ld; 40 bytes each)",
                            (long)c->n, c->n_blocks, (long)LCE_CHOL_BLOCKS,
                            c->n_blocks + c->n_blocks / 8);
    return 0;
}

/* D <- its 3x3 Cholesky factor's inverse (lower triangular, row-major),
 * from D's lower triangle.  Returns -1 if a squared pivot is not above
 * 1e-10 of its diagonal entry (d0, before the updates). */
static int diag_invert(double *D, const double *d0)
{
    double l00, l10, l20, l11, l21, l22, i00, i11, i22, i10;
    double p0 = D[0], p1, p2;
    if (!(p0 > 1e-10 * d0[0]))
        return -1;
    l00 = sqrt(p0);
    l10 = D[3] / l00;
    l20 = D[6] / l00;
    p1 = D[4] - l10 * l10;
    if (!(p1 > 1e-10 * d0[1]))
        return -1;
    l11 = sqrt(p1);
    l21 = (D[7] - l20 * l10) / l11;
    p2 = D[8] - l20 * l20 - l21 * l21;
    if (!(p2 > 1e-10 * d0[2]))
        return -1;
    l22 = sqrt(p2);
    i00 = 1.0 / l00, i11 = 1.0 / l11, i22 = 1.0 / l22;
    i10 = -l10 * i00 * i11;
    D[0] = i00, D[1] = 0.0, D[2] = 0.0;
    D[3] = i10, D[4] = i11, D[5] = 0.0;
    D[6] = -(l20 * i00 + l21 * i10) * i22, D[7] = -l21 * i11 * i22;
    D[8] = i22;
    return 0;
}

/* Block row k of K (positions <= k) into work[] and D: each tet of node
 * v = perm[k] gives its blocks K_e(v, u); fixed directions' rows and
 * columns are left out, and D gets their identity. */
static void row_assemble(lce_chol *c, const lce_mesh *m, int32_t k,
                         lce_chol_rows_fn fn, const void *ctx, double *D)
{
    const int32_t v = c->perm[k];
    const unsigned fv = c->fixed[v];
    int32_t p;
    int r, s;
    for (r = 0; r < 9; r++)
        D[r] = 0.0;
    for (p = c->tstart[v]; p < c->tstart[v + 1]; p++) {
        const int32_t t = c->tinc[p];
        double blk[4][9];
        int a = 0, b;
        while (a < 3 && m->tet[t][a] != v)
            a++;
        fn(ctx, t, a, blk);
        for (b = 0; b < 4; b++) {
            const int32_t u = m->tet[t][b], i = c->pos[u];
            const unsigned fu = c->fixed[u];
            double *dst = i == k ? D : c->work[i];
            if (i > k)
                continue;
            for (r = 0; r < 3; r++)
                for (s = 0; s < 3; s++)
                    if (!((fv >> r) & 1u) && !((fu >> s) & 1u))
                        dst[3 * r + s] += blk[b][3 * r + s];
        }
    }
    for (r = 0; r < 3; r++)
        if ((fv >> r) & 1u)
            D[4 * r] = 1.0;
}

/* The updates of block row k from the columns i of its pattern pat[0..len)
 * that lie in the position range [lo, hi) (all of them: lo = 0, hi = n;
 * only the separators': tops = 1, the range ignored): L(k, i), then the
 * rows below i of column i, X(r) -= L(k, i) L(r, i)^T, and D -= L(k, i)
 * L(k, i)^T (lower).  X is work[r] for rows r < hi; rows at or past hi
 * (a part's separator rows) go to buf (9 per top index) instead. */
static void row_columns(lce_chol *c, int32_t k, const int32_t *pat,
                        int32_t len, int32_t lo, int32_t hi, int tops,
                        double *buf, double *D)
{
    int32_t q;
    int r, s;
    for (q = 0; q < len; q++) {
        const int32_t i = pat[q];
        const double *Di = c->dinv[i];
        double *X = c->work[i], Lk[9];
        float *dst;
        long p;
        if (tops ? c->topi[i] < 0 : (i < lo || i >= hi))
            continue;
        dst = c->val[c->next[i]];
        /* L(k, i) = X L(i, i)^-T, rounded to the stored float */
        for (r = 0; r < 3; r++)
            for (s = 0; s < 3; s++) {
                const double *xr = X + 3 * r, *ds = Di + 3 * s;
                dst[3 * r + s] =
                    (float)(xr[0] * ds[0] + xr[1] * ds[1] + xr[2] * ds[2]);
                Lk[3 * r + s] = (double)dst[3 * r + s];
            }
        for (r = 0; r < 9; r++)
            X[r] = 0.0;
        for (p = c->colp[i]; p < c->next[i]; p++) {
            const float *Lr = c->val[p];
            const int32_t rw = c->row[p];
            double *W = rw < hi ? c->work[rw] : buf + 9 * c->topi[rw];
            int a;
            for (a = 0; a < 3; a++)
                for (s = 0; s < 3; s++)
                    W[3 * a + s] -= Lk[3 * a] * (double)Lr[3 * s] +
                                    Lk[3 * a + 1] * (double)Lr[3 * s + 1] +
                                    Lk[3 * a + 2] * (double)Lr[3 * s + 2];
        }
        for (r = 0; r < 3; r++)
            for (s = 0; s <= r; s++)
                D[3 * r + s] -= Lk[3 * r] * Lk[3 * s] +
                                Lk[3 * r + 1] * Lk[3 * s + 1] +
                                Lk[3 * r + 2] * Lk[3 * s + 2];
        c->row[c->next[i]++] = k;
    }
}

#if defined(_OPENMP)
#define PARTS_PARALLEL \
    _Pragma("omp parallel for num_threads(np) if (np > 1) schedule(static, 1)")
#else
#define PARTS_PARALLEL
#endif

/* Row k of the factor: its pattern (the stack from hi down, tmp the
 * scratch of its paths), K's row k, then L(k, i) for the pattern's
 * columns i in order and L(k, k).  Returns 0, or -1 if the pivot is not
 * positive. */
static int factor_row(lce_chol *c, const lce_mesh *m, lce_chol_rows_fn fn,
                      const void *ctx, int32_t k, int32_t hi, int32_t *tmp)
{
    double *D = c->dinv[k], d0[3];
    int32_t top = row_pattern(c, m, k, hi, tmp);
    row_assemble(c, m, k, fn, ctx, D);
    d0[0] = D[0], d0[1] = D[4], d0[2] = D[8];
    row_columns(c, k, c->stack + top, hi - top, 0, hi, 0, NULL, D);
    return diag_invert(D, d0);
}

/* Row k of a separator above the parts (k = top[j]): its pattern's
 * columns in the parts come first in any topological order (a part's
 * column is never an ancestor of a separator's), and those of different
 * parts touch different rows but for the separators' rows.  So the parts'
 * columns run at once, each part's updates of separator rows and of D
 * into its own buffer (c->buf[part], zero on entry and left zero), added
 * in part order; then the separators' columns.  L(k, i) for a part's
 * column is the one-part factor's bit for bit (the same operations in the
 * same order); the separators' columns and L(k, k) round differently
 * (the sums' order), the same on any number of threads. */
static int factor_top_row(lce_chol *c, const lce_mesh *m,
                          lce_chol_rows_fn fn, const void *ctx, int32_t k)
{
    const int np = c->n_parts;
    double *D = c->dinv[k], d0[3], Dp[LCE_CHOL_MAX_PARTS][9];
    const int32_t top = row_pattern(c, m, k, c->n, c->tmp);
    const int32_t *pat = c->stack + top, len = c->n - top;
    int32_t q;
    int r, s;
    row_assemble(c, m, k, fn, ctx, D);
    d0[0] = D[0], d0[1] = D[4], d0[2] = D[8];
    PARTS_PARALLEL
    for (r = 0; r < np; r++) {
        int e;
        for (e = 0; e < 9; e++)
            Dp[r][e] = 0.0;
        row_columns(c, k, pat, len, c->part_lo[r], c->part_hi[r], 0,
                    c->buf[r], Dp[r]);
    }
    for (q = 0; q < len; q++) { /* the buffers into X, zeroed again */
        const int32_t i = pat[q];
        if (c->topi[i] < 0)
            continue;
        for (r = 0; r < np; r++) {
            double *b = c->buf[r] + 9 * c->topi[i];
            for (s = 0; s < 9; s++) {
                c->work[i][s] += b[s];
                b[s] = 0.0;
            }
        }
    }
    for (r = 0; r < np; r++)
        for (s = 0; s < 9; s++)
            D[s] += Dp[r][s];
    row_columns(c, k, pat, len, 0, c->n, 1, NULL, D);
    return diag_invert(D, d0);
}

int lce_chol_factor(lce_chol *c, const lce_mesh *m, lce_chol_rows_fn fn,
                    const void *ctx)
{
    const int32_t n = c->n;
    const int np = c->n_parts;
    int32_t k, j;
    int r, bad[LCE_CHOL_MAX_PARTS] = {0};
    if (c->n_blocks > (long)LCE_CHOL_BLOCKS) /* analysis refused it */
        return -1;
    for (j = 0; j < n; j++) {
        c->next[j] = c->colp[j];
        c->flag[j] = -1;
        for (r = 0; r < 9; r++)
            c->work[j][r] = 0.0;
    }
    if (np <= 1) {
        for (k = 0; k < n; k++)
            if (factor_row(c, m, fn, ctx, k, n, c->tmp) != 0)
                return -1;
        return 0;
    }
    /* The parts' rows at once: a row's pattern, its columns, the rows of
     * those columns and K's row lie in its own subtree (its neighbours
     * of lower position are in its part; the separators come after), so
     * each part's rows touch only its own entries of work, flag, next and
     * the factor, and its stack and path scratch are its own position
     * range: the same operations in the same order as one after another.
     * Then the separators' rows, in order, their part columns at once
     * too (factor_top_row; its buffers start zero). */
    for (r = 0; r < np; r++)
        for (k = 0; k < 9 * c->n_top; k++)
            c->buf[r][k] = 0.0;
    PARTS_PARALLEL
    for (r = 0; r < np; r++) {
        int32_t q;
        for (q = c->part_lo[r]; q < c->part_hi[r] && !bad[r]; q++)
            bad[r] = factor_row(c, m, fn, ctx, q, c->part_hi[r],
                                c->tmp + c->part_lo[r]) != 0;
    }
    for (r = 0; r < np; r++)
        if (bad[r])
            return -1;
    for (j = 0; j < c->n_top; j++)
        if (factor_top_row(c, m, fn, ctx, c->top[j]) != 0)
            return -1;
    return 0;
}

int lce_chol_partition(lce_chol *c, int parts)
{
    int l = 0, r, q;
    int32_t j, k;
    while (l < LCE_CHOL_LEVELS && (2 << l) <= parts)
        l++;
    c->n_parts = c->lvl_n[l];
    for (r = 0; r < c->n_parts; r++) { /* ranges by position (sorted) */
        int32_t lo = c->lvl_lo[l][r], hi = c->lvl_hi[l][r];
        for (q = r; q > 0 && c->part_lo[q - 1] > lo; q--) {
            c->part_lo[q] = c->part_lo[q - 1];
            c->part_hi[q] = c->part_hi[q - 1];
        }
        c->part_lo[q] = lo, c->part_hi[q] = hi;
    }
    for (j = 0; j < c->n; j++)
        c->topi[j] = 0;
    for (r = 0; r < c->n_parts; r++)
        for (j = c->part_lo[r]; j < c->part_hi[r]; j++)
            c->topi[j] = -1;
    for (j = 0, k = 0; j < c->n; j++)
        if (c->topi[j] == 0) {
            c->top[k] = j;
            c->topi[j] = k++;
        }
    c->n_top = k;
    return c->n_parts;
}

/* One column j of the forward substitution L y = b: y_j from z_j, then
 * z_r -= L(r, j) y_j for the rows r below, those at or past `hi` into the
 * part's buffer zb (by top index) instead of z. */
static void forward_column(lce_chol *c, double *z, int32_t j, int32_t hi,
                           double *zb)
{
    const double *Di = c->dinv[j];
    const double z0 = z[3 * j], z1 = z[3 * j + 1], z2 = z[3 * j + 2];
    const double y0 = Di[0] * z0, y1 = Di[3] * z0 + Di[4] * z1,
                 y2 = Di[6] * z0 + Di[7] * z1 + Di[8] * z2;
    long p;
    z[3 * j] = y0, z[3 * j + 1] = y1, z[3 * j + 2] = y2;
    for (p = c->colp[j]; p < c->colp[j + 1]; p++) {
        const float *L = c->val[p];
        const int32_t rw = c->row[p];
        double *zr = rw < hi ? z + 3 * rw : zb + 3 * c->topi[rw];
        zr[0] -= (double)L[0] * y0 + (double)L[1] * y1 + (double)L[2] * y2;
        zr[1] -= (double)L[3] * y0 + (double)L[4] * y1 + (double)L[5] * y2;
        zr[2] -= (double)L[6] * y0 + (double)L[7] * y1 + (double)L[8] * y2;
    }
}

/* One column j of the back substitution L^T x = y: x_j from the rows
 * below (all final: they are j's ancestors).  The column's blocks are
 * read last to first, so that the whole back substitution reads the
 * factor as one descending stream, which the processor prefetches (read
 * first to first within each column, the sawtooth took 3x the forward
 * substitution's time: tools/BENCH.md "Both cores"). */
static void back_column(lce_chol *c, double *z, int32_t j)
{
    const double *Di = c->dinv[j];
    double t0 = z[3 * j], t1 = z[3 * j + 1], t2 = z[3 * j + 2];
    long p;
    for (p = c->colp[j + 1] - 1; p >= c->colp[j]; p--) {
        const float *L = c->val[p];
        const double *xr = z + 3 * c->row[p];
        t0 -= (double)L[0] * xr[0] + (double)L[3] * xr[1] + (double)L[6] * xr[2];
        t1 -= (double)L[1] * xr[0] + (double)L[4] * xr[1] + (double)L[7] * xr[2];
        t2 -= (double)L[2] * xr[0] + (double)L[5] * xr[1] + (double)L[8] * xr[2];
    }
    z[3 * j] = Di[0] * t0 + Di[3] * t1 + Di[6] * t2;
    z[3 * j + 1] = Di[4] * t1 + Di[7] * t2;
    z[3 * j + 2] = Di[8] * t2;
}

void lce_chol_solve(lce_chol *c, double *v)
{
    const int32_t n = c->n;
    const int np = c->n_parts;
    double *z = c->z;
    int32_t j;
    int r;
    for (j = 0; j < n; j++) {
        const double *s = v + 3 * c->perm[j];
        z[3 * j] = s[0], z[3 * j + 1] = s[1], z[3 * j + 2] = s[2];
    }
    if (np <= 1) {
        for (j = 0; j < n; j++) /* L y = b, by columns */
            forward_column(c, z, j, n, NULL);
        for (j = n - 1; j >= 0; j--) /* L^T x = y */
            back_column(c, z, j);
    } else {
        /* The parts (subtrees of the dissection) are independent: each
         * column's rows are its ancestors, inside its part or in the
         * separators above (the top).  Forward: the parts at once, their
         * updates of the top rows into a buffer each, added in part
         * order; then the top columns.  Back: the top columns, then the
         * parts at once.  The same arithmetic on any number of threads. */
        PARTS_PARALLEL
        for (r = 0; r < np; r++) {
            double *zb = c->buf[r];
            int32_t k;
            for (k = 0; k < 3 * c->n_top; k++)
                zb[k] = 0.0;
            for (k = c->part_lo[r]; k < c->part_hi[r]; k++)
                forward_column(c, z, k, c->part_hi[r], zb);
        }
        for (j = 0; j < c->n_top; j++) {
            double *zr = z + 3 * c->top[j];
            for (r = 0; r < np; r++) {
                zr[0] += c->buf[r][3 * j];
                zr[1] += c->buf[r][3 * j + 1];
                zr[2] += c->buf[r][3 * j + 2];
            }
        }
        for (j = 0; j < c->n_top; j++)
            forward_column(c, z, c->top[j], n, NULL);
        for (j = c->n_top - 1; j >= 0; j--)
            back_column(c, z, c->top[j]);
        PARTS_PARALLEL
        for (r = 0; r < np; r++) {
            int32_t k;
            for (k = c->part_hi[r] - 1; k >= c->part_lo[r]; k--)
                back_column(c, z, k);
        }
    }
    for (j = 0; j < n; j++) {
        double *s = v + 3 * c->perm[j];
        s[0] = z[3 * j], s[1] = z[3 * j + 1], s[2] = z[3 * j + 2];
    }
}
