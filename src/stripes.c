/*
 * stripes.c -- seeded stripe states and their relaxation, the rungs of
 * the energy ladder `lce stripes` (include/lce/stripes.h; src/README.md
 * section 14).
 */
#include "lce/stripes.h"

#include <math.h>

int lce_stripes_band(double Y, double ylo, double yhi, int n)
{
    const double eta = yhi > ylo ? (Y - ylo) / (yhi - ylo) : 0.0;
    int k = (int)floor(n * eta);
    if (k < 0)
        k = 0;
    if (k > n - 1)
        k = n - 1;
    return k;
}

/* Extents of a reference coordinate array. */
static void span(const double *v, int32_t n, double *lo, double *hi)
{
    int32_t i;
    *lo = HUGE_VAL;
    *hi = -HUGE_VAL;
    for (i = 0; i < n; i++) {
        if (v[i] < *lo) *lo = v[i];
        if (v[i] > *hi) *hi = v[i];
    }
}

/* The zigzag T(Y) of slope s_k c in band k (s_k = (-1)^k), continuous,
 * T(ylo) = 0, less its mean c b / 2 over the width (every band's mean is
 * c b / 2, b = W / n): a shear pattern with no net slide of the middle
 * against the clamps. */
static double zigzag(double Y, double ylo, double yhi, int n, double c)
{
    const double b = (yhi - ylo) / n;
    const int k = lce_stripes_band(Y, ylo, yhi, n);
    const double s = k % 2 ? -1.0 : 1.0;
    return c * b * (k % 2) + c * s * (Y - ylo - k * b) - 0.5 * c * b;
}

double lce_stripes_seed_world(lce_world *w, const lce_stripes_seed *sd)
{
    const lce_mesh *m = w->mesh;
    const double a = atan2(w->n0[1], w->n0[0]);   /* n0's angle to x */
    const double c2 = cos(2.0 * a);
    const double lat = 1.0 / sqrt(1.0 + sd->strain) - 1.0;
    const double t_new = lce_world_drive_time_inverse(
        w, sd->strain * w->gauge0 / w->p.speed);
    const double h = t_new - w->t;
    double Xlo, Xhi, Ylo, Yhi, Zlo, Zhi, Xc, Yc, Zc;
    int32_t i, t;
    span(m->x, m->n_nodes, &Xlo, &Xhi);
    span(m->y, m->n_nodes, &Ylo, &Yhi);
    span(m->z, m->n_nodes, &Zlo, &Zhi);
    Xc = 0.5 * (Xlo + Xhi);
    Yc = 0.5 * (Ylo + Yhi);
    Zc = 0.5 * (Zlo + Zhi);
    /* the director: band k of the tet's reference centroid turned by
     * (-1)^k phi0 about z (body frame = lab frame at the reference) */
    for (t = 0; t < w->n_tets && sd->n > 0; t++) {
        double Y = 0, th, cs, sn;
        int q, k;
        for (q = 0; q < 4; q++)
            Y += 0.25 * m->y[m->tet[t][q]];
        k = lce_stripes_band(Y, Ylo, Yhi, sd->n);
        th = (k % 2 ? -1.0 : 1.0) * sd->phi0;
        cs = cos(th);
        sn = sin(th);
        w->nx[t] = (lce_real)(cs * w->n0[0] - sn * w->n0[1]);
        w->ny[t] = (lce_real)(sn * w->n0[0] + cs * w->n0[1]);
        w->nz[t] = (lce_real)w->n0[2];
    }
    /* the guess, as the velocity that takes the reference there in h.
     * Band k's turn th_k lowers -alpha Q:E by ~3 alpha S E_xy th_k
     * cos(2a) (n_x n_y = sin(2(a + th)) / 2), so its shear dx/dY has the
     * sign of th_k cos(2a): the zigzag's slope */
    for (i = 0; i < m->n_nodes; i++) {
        const double X = m->x[i], Y = m->y[i], Z = m->z[i];
        const double g = Xhi > Xlo ? sin(LCE_PI * (X - Xlo) / (Xhi - Xlo))
                                   : 0.0;
        double gx, gy, gz;
        if (!(w->minv[i] > 0) || !(h > 0)) {
            w->vx[i] = w->vy[i] = w->vz[i] = 0;
            continue;
        }
        gx = Xc + (X - Xc) * (1.0 + sd->strain);
        if (sd->n > 0 && sd->shear != 0.0)
            gx += sd->shear * g * zigzag(Y, Ylo, Yhi, sd->n, c2);
        gy = Yc + (Y - Yc) * (1.0 + lat * g);
        gz = Zc + (Z - Zc) * (1.0 + lat * g);
        w->vx[i] = w->drive[i] == LCE_NODE_FREE
                       ? (lce_real)((gx - (double)w->x[i]) / h)
                       : (lce_real)0;
        w->vy[i] = (lce_real)((gy - (double)w->y[i]) / h);
        w->vz[i] = (lce_real)((gz - (double)w->z[i]) / h);
    }
    return h;
}

int lce_stripes_rung_relax(lce_world *w, const lce_stripes_seed *sd,
                           lce_stripes_rung *r, lce_diag *d)
{
    lce_qs_info info;
    lce_obs o;
    int rc;
    r->n = sd->n;
    (void)lce_stripes_seed_world(w, sd);
    /* one increment from the reference to the strain: the secant
     * predictor moves the free nodes along the velocities just set, onto
     * the seeded guess, and the minimiser balances from there (an
     * inverted element: the increment is redone in halves from rest, the
     * director seed kept, the displacement seed lost) */
    rc = lce_qs_increment(w, sd->strain, &info, d);
    if (rc != LCE_OK)
        return rc;
    r->balanced = info.converged;
    r->iters = info.iters;
    r->energy = lce_world_energy(w);
    lce_world_observe(w, &o);
    r->stress = o.stress;
    rc = lce_analysis_measure(w, &r->ana, d);
    if (rc != LCE_OK)
        return rc;
    r->count = (int)r->ana.lines_med;
    r->stable = r->count == sd->n;
    r->width_ref = r->ana.width_ref;
    r->width_def = r->ana.width_def;
    return LCE_OK;
}
