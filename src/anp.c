/*
 * anp.c -- the averaged-nodal-pressure tetrahedron (anp.h; src/README.md
 * section 2b) and its variant on the free nodes (element = anpf, section
 * 2c): nodal patch volumes, the nodal volumetric strain and its energy, and
 * the pressure a tet sees.  The reference kernels' path; the fast loop
 * (hotloop.c) computes the same sums in its first pass.
 */
#include "lce/anp.h"
#include "lce/tet.h"

void lce_anp_shares(const lce_world *w, int32_t t, double s[4])
{
    const int32_t *n = w->mesh->tet[t];
    int a, nf = 0;
    if (w->p.element == LCE_ELEMENT_ANPF)
        for (a = 0; a < 4; a++)
            nf += w->minv[n[a]] > 0;
    for (a = 0; a < 4; a++)
        s[a] = nf == 0 ? 0.25 : (w->minv[n[a]] > 0 ? 1.0 / nf : 0.0);
}

/* The fast loop's copy: the one share of each tet's free nodes, the
 * largest of its shares s (their theta_a being 0 at driven nodes, the sum
 * over all four nodes times it is pbar / B). */
static lce_real free_share(const double s[4])
{
    double m = 0.0;
    int a;
    for (a = 0; a < 4; a++)
        m = s[a] > m ? s[a] : m;
    return (lce_real)m;
}

void lce_anp_setup(lce_world *w)
{
    int32_t t, i;
    int a;
    for (i = 0; i < w->n_nodes; i++) {
        w->anp_vol[i] = 0.0;
        w->anp_theta[i] = 0.0;
    }
    for (t = 0; t < w->n_tets; t++) {
        double sh[4];
        lce_anp_shares(w, t, sh);
        w->anp_share[t] = free_share(sh);
        for (a = 0; a < 4; a++)
            w->anp_vol[w->mesh->tet[t][a]] += sh[a] * (double)w->vol0[t];
    }
}

double lce_anp_update(lce_world *w)
{
    lce_mat m;
    int32_t t, i;
    lce_mat_init(&m, &w->p, w->n0);
    for (i = 0; i < w->n_nodes; i++)
        w->anp_theta[i] = 0.0;
    for (t = 0; t < w->n_tets; t++) {
        double F[9], E[9], q, sh[4];
        int a;
        lce_world_tet_strain(w, t, F, E);
        lce_anp_shares(w, t, sh);
        q = (double)w->vol0[t] * lce_tet_theta(&m, F, E);
        for (a = 0; a < 4; a++)
            w->anp_theta[w->mesh->tet[t][a]] += sh[a] * q;
    }
    for (i = 0; i < w->n_nodes; i++)
        if (w->anp_vol[i] > 0.0) /* anpf: a driven node carries nothing */
            w->anp_theta[i] /= w->anp_vol[i];
    return lce_anp_energy(w);
}

double lce_anp_energy(const lce_world *w)
{
    double e = 0.0;
    int32_t i;
    for (i = 0; i < w->n_nodes; i++) {
        double th = (double)w->anp_theta[i];
        e += w->anp_vol[i] * th * th;
    }
    return 0.5 * w->p.bulk * e;
}

double lce_anp_tet_pressure(const lce_world *w, int32_t t)
{
    const int32_t *n = w->mesh->tet[t];
    double sh[4];
    lce_anp_shares(w, t, sh);
    return w->p.bulk * (sh[0] * (double)w->anp_theta[n[0]] +
                        sh[1] * (double)w->anp_theta[n[1]] +
                        sh[2] * (double)w->anp_theta[n[2]] +
                        sh[3] * (double)w->anp_theta[n[3]]);
}
