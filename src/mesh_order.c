/*
 * mesh_order.c -- renumbering nodes and tets for memory locality
 * (include/lce/msh.h).  An element loop gathers 4 nodes and scatters 12
 * forces per tet; when consecutive tets touch nearby node indices those
 * accesses hit cache.  Nodes are sorted along a 3-D Hilbert curve (Skilling,
 * "Programming the Hilbert curve", AIP Conf. Proc. 707, 2004), then tets by
 * their smallest new node index.  tools/README.md has the measured effect.
 *
 * Fixed scratch: one key and one index per node and per tet (static).
 * Sorting is an in-place heap sort (no recursion, O(n log n) bounded).
 */
#include "lce/msh.h"

#include <string.h>

#define KEYS (LCE_MAX_NODES > LCE_MAX_TETS ? LCE_MAX_NODES : LCE_MAX_TETS)
static uint64_t s_key[KEYS];
static int32_t s_ord[KEYS];    /* s_ord[new] = old */
static int32_t s_newn[LCE_MAX_NODES];

/* Sifts root down the heap key[0..n) (with idx moved alongside). */
static void sift(uint64_t *key, int32_t *idx, int32_t root, int32_t n)
{
    while (2 * (int64_t)root + 1 < n) {
        int32_t c = 2 * root + 1;
        uint64_t k;
        int32_t j;
        if (c + 1 < n && key[c + 1] > key[c])
            c++;
        if (key[root] >= key[c])
            return;
        k = key[root];
        key[root] = key[c];
        key[c] = k;
        j = idx[root];
        idx[root] = idx[c];
        idx[c] = j;
        root = c;
    }
}

void lce_sort_pairs(uint64_t *key, int32_t *idx, int32_t n)
{
    int32_t i;
    for (i = n / 2 - 1; i >= 0; i--)
        sift(key, idx, i, n);
    for (i = n - 1; i > 0; i--) {
        uint64_t k = key[0];
        int32_t j = idx[0];
        key[0] = key[i];
        idx[0] = idx[i];
        key[i] = k;
        idx[i] = j;
        sift(key, idx, 0, i);
    }
}

double lce_mesh_mean_span(const lce_mesh *m)
{
    double s = 0.0;
    int32_t t;
    for (t = 0; t < m->n_tets; t++) {
        int a, b;
        for (a = 0; a < 4; a++)
            for (b = a + 1; b < 4; b++) {
                long dd = (long)m->tet[t][a] - (long)m->tet[t][b];
                s += (double)(dd < 0 ? -dd : dd);
            }
    }
    return m->n_tets > 0 ? s / (6.0 * (double)m->n_tets) : 0.0;
}

/* Hilbert index of a point with 21-bit integer coordinates (Skilling's
 * AxestoTranspose, then the transposed bits interleaved into 63 bits). */
static uint64_t hilbert3(uint32_t x0, uint32_t x1, uint32_t x2)
{
    uint32_t X[3];
    uint32_t M = 1u << 20, P, Q, t;
    uint64_t key = 0;
    int i, b;
    X[0] = x0;
    X[1] = x1;
    X[2] = x2;
    for (Q = M; Q > 1; Q >>= 1) {
        P = Q - 1;
        for (i = 0; i < 3; i++) {
            if (X[i] & Q) {
                X[0] ^= P;
            } else {
                t = (X[0] ^ X[i]) & P;
                X[0] ^= t;
                X[i] ^= t;
            }
        }
    }
    for (i = 1; i < 3; i++)
        X[i] ^= X[i - 1];
    t = 0;
    for (Q = M; Q > 1; Q >>= 1)
        if (X[2] & Q)
            t ^= Q - 1;
    for (i = 0; i < 3; i++)
        X[i] ^= t;
    for (b = 20; b >= 0; b--)
        for (i = 0; i < 3; i++)
            key = (key << 1) | ((X[i] >> b) & 1u);
    return key;
}

static uint64_t xorshift(uint64_t *s)
{
    uint64_t x = *s;
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    *s = x;
    return x;
}

static uint32_t quantise(double v, double lo, double scale)
{
    double q = (v - lo) * scale;
    if (!(q > 0.0))
        return 0;
    if (q > 2097151.0)
        return 2097151u;
    return (uint32_t)q;
}

/* Moves nodes so new index r holds old node s_ord[r] (cycle following;
 * visited entries are marked by flipping s_ord to -1 - old). */
static void permute_nodes(lce_mesh *m)
{
    int32_t r;
    for (r = 0; r < m->n_nodes; r++) {
        int32_t j = r;
        double x, y, z;
        uint32_t tag;
        if (s_ord[r] < 0)
            continue;
        x = m->x[r];
        y = m->y[r];
        z = m->z[r];
        tag = m->node_tags[r];
        for (;;) {
            int32_t k = s_ord[j];
            s_ord[j] = -1 - k;
            if (k == r) {
                m->x[j] = x;
                m->y[j] = y;
                m->z[j] = z;
                m->node_tags[j] = tag;
                break;
            }
            m->x[j] = m->x[k];
            m->y[j] = m->y[k];
            m->z[j] = m->z[k];
            m->node_tags[j] = m->node_tags[k];
            j = k;
        }
    }
}

static void permute_tets(lce_mesh *m)
{
    int32_t r;
    for (r = 0; r < m->n_tets; r++) {
        int32_t j = r, v[4], g;
        if (s_ord[r] < 0)
            continue;
        memcpy(v, m->tet[r], sizeof v);
        g = m->tet_group[r];
        for (;;) {
            int32_t k = s_ord[j];
            s_ord[j] = -1 - k;
            if (k == r) {
                memcpy(m->tet[j], v, sizeof v);
                m->tet_group[j] = g;
                break;
            }
            memcpy(m->tet[j], m->tet[k], sizeof v);
            m->tet_group[j] = m->tet_group[k];
            j = k;
        }
    }
}

int lce_mesh_reorder(lce_mesh *m, int order, uint32_t seed, lce_diag *d)
{
    int32_t i, t;
    uint64_t rng = 0x9E3779B97F4A7C15ull ^ seed;
    double lo[3], hi[3], ext = 0.0, scale;
    int rc = lce_mesh_validate(m, "mesh", d);
    if (rc != LCE_OK)
        return rc;
    if (order != LCE_ORDER_HILBERT && order != LCE_ORDER_RANDOM)
        return lce_diag_set(d, LCE_ERR_USAGE, "mesh: unknown order %d",
                            order);
    lo[0] = hi[0] = m->x[0];
    lo[1] = hi[1] = m->y[0];
    lo[2] = hi[2] = m->z[0];
    for (i = 1; i < m->n_nodes; i++) {
        double p[3];
        int k;
        p[0] = m->x[i];
        p[1] = m->y[i];
        p[2] = m->z[i];
        for (k = 0; k < 3; k++) {
            if (p[k] < lo[k])
                lo[k] = p[k];
            if (p[k] > hi[k])
                hi[k] = p[k];
        }
    }
    for (i = 0; i < 3; i++)
        if (hi[i] - lo[i] > ext)
            ext = hi[i] - lo[i];
    /* one scale for all axes: the curve follows the real geometry */
    scale = ext > 0.0 ? 2097151.0 / ext : 0.0;
    for (i = 0; i < m->n_nodes; i++) {
        s_ord[i] = i;
        if (order == LCE_ORDER_RANDOM)
            s_key[i] = xorshift(&rng);
        else
            s_key[i] = hilbert3(quantise(m->x[i], lo[0], scale),
                                quantise(m->y[i], lo[1], scale),
                                quantise(m->z[i], lo[2], scale));
    }
    lce_sort_pairs(s_key, s_ord, m->n_nodes);
    for (i = 0; i < m->n_nodes; i++)
        s_newn[s_ord[i]] = i;
    permute_nodes(m);
    for (t = 0; t < m->n_tets; t++) {
        int32_t *v = m->tet[t], lo_n;
        int k;
        for (k = 0; k < 4; k++)
            v[k] = s_newn[v[k]];
        lo_n = v[0];
        for (k = 1; k < 4; k++)
            if (v[k] < lo_n)
                lo_n = v[k];
        s_ord[t] = t;
        s_key[t] = order == LCE_ORDER_RANDOM
                       ? xorshift(&rng)
                       : ((uint64_t)(uint32_t)lo_n << 32) | (uint32_t)t;
    }
    lce_sort_pairs(s_key, s_ord, m->n_tets);
    permute_tets(m);
    return lce_mesh_build_adjacency(m, d);
}
