/*
 * perturb.c -- the seeded jitter of the reference mesh in the film plane
 * (include/lce/perturb.h; scene keys perturb_amp, perturb_seed).
 */
#include "lce/perturb.h"

#include <math.h>

/* splitmix64's finaliser (Steele, Lea & Flood 2014; the constants are
 * Stafford's "Mix13"): a bijection of 64-bit words whose outputs for
 * consecutive inputs pass BigCrush. */
static uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

uint64_t lce_perturb_bits(uint64_t seed, uint64_t k)
{
    /* the seed is mixed before the counter is added, so that the streams
     * of seeds s and s + golden are not shifted copies of each other (the
     * plain splitmix64 state s + (k + 1) golden would make them so) */
    const uint64_t golden = UINT64_C(0x9E3779B97F4A7C15);
    return mix64(mix64(seed ^ UINT64_C(0x6A09E667F3BCC909)) +
                 (k + 1) * golden);
}

double lce_perturb_uniform(uint64_t seed, uint64_t k)
{
    /* the top 53 bits as an integer 0 .. 2^53 - 1, exact in a double */
    const double u = (double)(lce_perturb_bits(seed, k) >> 11) *
                     (1.0 / 9007199254740992.0);   /* 2^-53: [0, 1) */
    return 2.0 * u - 1.0;
}

/* Which nodes stay put (one call at a time; the flags of the last call,
 * for lce_perturb_pinned and the tests). */
static unsigned char pinned[LCE_MAX_NODES];

int lce_perturb_pinned(int32_t i)
{
    return i >= 0 && i < LCE_MAX_NODES && pinned[i];
}

/* Node i's in-plane move, m (0 if pinned). */
static void node_move(uint64_t seed, double amp, int32_t i, double mv[2])
{
    const uint64_t k = 2 * (uint64_t)i;
    mv[0] = pinned[i] ? 0.0 : amp * lce_perturb_uniform(seed, k);
    mv[1] = pinned[i] ? 0.0 : amp * lce_perturb_uniform(seed, k + 1);
}

/* Moves the nodes of tet t by sign times their moves. */
static void tet_shift(lce_mesh *m, int32_t t, uint64_t seed, double amp,
                      double sign)
{
    int q;
    for (q = 0; q < 4; q++) {
        const int32_t i = m->tet[t][q];
        double mv[2];
        node_move(seed, amp, i, mv);
        m->x[i] += sign * mv[0];
        m->y[i] += sign * mv[1];
    }
}

/* Flags the nodes of every boundary face whose normal is not along z. */
static void pin_lateral(const lce_mesh *m)
{
    /* the face opposite local vertex k */
    static const int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3},
                                   {0, 2, 1}};
    int32_t i, t;
    int k, q;
    for (i = 0; i < m->n_nodes; i++)
        pinned[i] = 0;
    for (t = 0; t < m->n_tets; t++)
        for (k = 0; k < 4; k++) {
            const int32_t *v = m->tet[t];
            const int32_t a = v[face[k][0]], b = v[face[k][1]],
                          c = v[face[k][2]];
            double e1[3], e2[3], n[3];
            if (m->adj[t][k] >= 0)
                continue;
            e1[0] = m->x[b] - m->x[a];
            e1[1] = m->y[b] - m->y[a];
            e1[2] = m->z[b] - m->z[a];
            e2[0] = m->x[c] - m->x[a];
            e2[1] = m->y[c] - m->y[a];
            e2[2] = m->z[c] - m->z[a];
            n[0] = e1[1] * e2[2] - e1[2] * e2[1];
            n[1] = e1[2] * e2[0] - e1[0] * e2[2];
            n[2] = e1[0] * e2[1] - e1[1] * e2[0];
            /* a top or bottom face (normal within ~1e-6 rad of z): an
             * in-plane move keeps it plane and in place */
            if (n[0] * n[0] + n[1] * n[1] <= 1e-12 * n[2] * n[2])
                continue;
            for (q = 0; q < 3; q++)
                pinned[v[face[k][q]]] = 1;
        }
}

int lce_perturb_mesh(lce_mesh *m, double amp, uint64_t seed, lce_diag *d)
{
    int32_t i, t;
    if (amp == 0.0)
        return LCE_OK;   /* off: the mesh is not touched at all */
    if (!isfinite(amp) || amp < 0.0)
        return lce_diag_set(d, LCE_ERR_RANGE, "perturb_amp %g m must be a "
                            "finite length >= 0", amp);
    pin_lateral(m);
    for (i = 0; i < m->n_nodes; i++) {
        double mv[2];
        node_move(seed, amp, i, mv);
        m->x[i] += mv[0];
        m->y[i] += mv[1];
    }
    /* every tet keeps more than half its volume (the moves are a pure
     * function of (seed, node), so the volume before is found by moving a
     * tet's nodes back: no copy of the mesh) */
    for (t = 0; t < m->n_tets; t++) {
        const double v1 = lce_mesh_tet_volume(m, t);
        double v0;
        tet_shift(m, t, seed, amp, -1.0);
        v0 = lce_mesh_tet_volume(m, t);
        tet_shift(m, t, seed, amp, 1.0);
        if (!(v1 > 0.5 * v0))
            return lce_diag_set(d, LCE_ERR_GEOMETRY, "perturb_amp %g m "
                                "takes tet %ld from %.3g to %.3g m^3 (to "
                                "half or less): use a smaller amplitude",
                                amp, (long)t, v0, v1);
    }
    return LCE_OK;
}
