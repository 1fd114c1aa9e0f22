/*
 * analysis.c -- measurements of the director field for the comparison with
 * the paper (include/lce/analysis.h; methods in
 * meshes/scenes/paper/README.md).  Pure: reads a const world, writes a
 * caller-owned struct, no I/O, no state between calls.
 */
#include "lce/analysis.h"

#include <math.h>
#include <string.h>

#define N_LINE LCE_ANALYSIS_LINE

int lce_analysis_sense(const double n[3], const double n0[3])
{
    double c = n[0] * n0[0] + n[1] * n0[1] + n[2] * n0[2];
    double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    double s2, cz;
    if (!(nn > 0))
        return 0;
    s2 = 1.0 - c * c / nn;
    if (s2 <= LCE_ANALYSIS_SENSE_MIN || s2 >= LCE_ANALYSIS_SENSE_MAX)
        return 0;
    cz = (n[0] * n0[1] - n[1] * n0[0]) * c;   /* (n x n0)_z (n . n0) */
    return cz > 0 ? 1 : (cz < 0 ? -1 : 0);
}

/* Extents of a coordinate array. */
static void extent(const lce_coord *v, int32_t n, double *lo, double *hi)
{
    int32_t i;
    *lo = HUGE_VAL;
    *hi = -HUGE_VAL;
    for (i = 0; i < n; i++) {
        double t = (double)v[i];
        if (t < *lo) *lo = t;
        if (t > *hi) *hi = t;
    }
}

static void extent_d(const double *v, int32_t n, double *lo, double *hi)
{
    int32_t i;
    *lo = HUGE_VAL;
    *hi = -HUGE_VAL;
    for (i = 0; i < n; i++) {
        if (v[i] < *lo) *lo = v[i];
        if (v[i] > *hi) *hi = v[i];
    }
}

/* Runs of one sense along the line: count, widths (all, central, edge).
 * A run is a maximal sequence of points of one sign, points without a
 * sense skipped; its width is its number of points times the spacing. */
static void line_runs(lce_analysis *a, double dy)
{
    int k, cur = 0, start = 0, last = 0, count = 0;
    int n_c = 0, n_e = 0, sensed = 0;
    double w_c = 0, w_e = 0;
    a->n_stripes = 0;
    for (k = 0; k <= N_LINE; k++) {
        int s = k < N_LINE ? a->line_s[k] : 2;   /* 2 closes the last run */
        if (s == 0)
            continue;
        if (s != cur) {
            if (cur != 0) {
                double mid = 0.5 * (start + last) + 0.5;   /* in points */
                double off = fabs(mid - 0.5 * N_LINE) / (double)N_LINE;
                if (off < 0.25) {
                    w_c += count * dy;
                    n_c++;
                } else {
                    w_e += count * dy;
                    n_e++;
                }
                a->n_stripes++;
            }
            cur = s;
            start = k;
            count = 0;
        }
        if (k < N_LINE) {
            count++;
            sensed++;
            last = k;
        }
    }
    a->line_sensed = (double)sensed / N_LINE;
    a->stripe_width = a->n_stripes > 0
                          ? a->line_width * a->line_sensed / a->n_stripes
                          : 0.0;
    a->stripe_width_centre = n_c > 0 ? w_c / n_c : 0.0;
    a->stripe_width_edge = n_e > 0 ? w_e / n_e : 0.0;
}

/* Half the dominant wavelength of s along the line (DFT, k = 1..N/2). */
static double line_dft(const lce_analysis *a)
{
    double cs[N_LINE], sn[N_LINE], best = 0;
    int j, k, kbest = 0;
    const double two_pi = 6.283185307179586;
    for (j = 0; j < N_LINE; j++) {
        cs[j] = cos(two_pi * j / N_LINE);
        sn[j] = sin(two_pi * j / N_LINE);
    }
    for (k = 1; k <= N_LINE / 2; k++) {
        double re = 0, im = 0, p;
        for (j = 0; j < N_LINE; j++) {
            int m = (j * k) % N_LINE;
            re += a->line_s[j] * cs[m];
            im -= a->line_s[j] * sn[m];
        }
        p = re * re + im * im;
        if (p > best * (1.0 + 1e-12)) {
            best = p;
            kbest = k;
        }
    }
    return kbest > 0 ? 0.5 * a->line_width / kbest : 0.0;
}

int lce_analysis_measure(const lce_world *w, lce_analysis *a, lce_diag *d)
{
    const lce_mesh *m = w->mesh;
    double xlo, xhi, zlo, zhi, ylo = HUGE_VAL, yhi = -HUGE_VAL;
    double Xlo, Xhi, Ylo, Yhi, Xc, Yc, hL, hW, xc, zc, cx0, cy0;
    double vsum = 0, vrot = 0, valn = 0, vs = 0, vsa = 0, ry = 0, rx = 0;
    double vcl = 0, scl = 0, vcr = 0, scr = 0, vce = 0, sce = 0, rad = 0;
    double h, band, zone, dy, ycl[N_LINE], best[N_LINE];
    int32_t i, t;
    int k;
    memset(a, 0, sizeof *a);
    if (w->n_tets <= 0 || m == NULL)
        return lce_diag_set(d, LCE_ERR_RANGE, "analysis: the world has no "
                            "tets");
    /* reference and deformed extents */
    extent_d(m->x, m->n_nodes, &Xlo, &Xhi);
    extent_d(m->y, m->n_nodes, &Ylo, &Yhi);
    Xc = 0.5 * (Xlo + Xhi);
    Yc = 0.5 * (Ylo + Yhi);
    hL = 0.5 * (Xhi - Xlo);
    hW = 0.5 * (Yhi - Ylo);
    extent(w->x, w->n_nodes, &xlo, &xhi);
    extent(w->z, w->n_nodes, &zlo, &zhi);
    xc = 0.5 * (xlo + xhi);
    zc = 0.5 * (zlo + zhi);
    /* the line's neighbourhood: two typical edge lengths of a regular tet
     * of the mean volume (V = e^3 / (6 sqrt 2)) either side */
    for (t = 0; t < w->n_tets; t++)
        vsum += (double)w->vol0[t];
    h = cbrt(6.0 * sqrt(2.0) * vsum / w->n_tets);
    band = 2.0 * h;
    for (i = 0; i < w->n_nodes; i++)
        if (fabs((double)w->x[i] - xc) < band) {
            double y = (double)w->y[i];
            if (y < ylo) ylo = y;
            if (y > yhi) yhi = y;
        }
    if (!(yhi > ylo))
        extent(w->y, w->n_nodes, &ylo, &yhi);
    a->line_x = xc;
    a->line_width = yhi - ylo;
    dy = a->line_width / N_LINE;
    for (k = 0; k < N_LINE; k++) {
        ycl[k] = ylo + (k + 0.5) * dy;
        best[k] = HUGE_VAL;
    }
    if (w->p.load == LCE_LOAD_DISK) {
        cx0 = w->disk_center[0];
        cy0 = w->disk_center[1];
    } else {
        double yl, yh;
        extent(w->y, w->n_nodes, &yl, &yh);
        cx0 = xc;
        cy0 = 0.5 * (yl + yh);
    }
    zone = w->p.clamp_depth + LCE_ANALYSIS_CLAMP_ZONE;

    vsum = 0;
    for (t = 0; t < w->n_tets; t++) {
        lce_tet_fields f;
        const int32_t *v = m->tet[t];
        double V = (double)w->vol0[t], c, s2, X = 0, Y = 0;
        double cx = 0, cy = 0, cz = 0, rr;
        int s, q;
        lce_world_tet_fields(w, t, &f);
        for (q = 0; q < 4; q++) {
            cx += 0.25 * (double)w->x[v[q]];
            cy += 0.25 * (double)w->y[v[q]];
            cz += 0.25 * (double)w->z[v[q]];
            X += 0.25 * m->x[v[q]];
            Y += 0.25 * m->y[v[q]];
        }
        c = f.n_lab[0] * w->n0[0] + f.n_lab[1] * w->n0[1] +
            f.n_lab[2] * w->n0[2];
        s2 = 1.0 - c * c;
        s = lce_analysis_sense(f.n_lab, w->n0);
        vsum += V;
        if (s2 > LCE_ANALYSIS_ROT) {
            vrot += V;
            ry += V * (hW > 0 ? fabs(Y - Yc) / hW : 0);
            rx += V * (hL > 0 ? fabs(X - Xc) / hL : 0);
        }
        if (f.n_lab[0] * f.n_lab[0] > LCE_ANALYSIS_ALIGNED)
            valn += V;
        vs += V * s;
        vsa += V * (s != 0);
        if (X - Xlo < zone) {
            vcl += V;
            scl += V * s2;
        }
        if (Xhi - X < zone) {
            vcr += V;
            scr += V * s2;
        }
        if (fabs(X - Xc) < 0.5 * hL) {
            vce += V;
            sce += V * s2;
        }
        rr = sqrt((cx - cx0) * (cx - cx0) + (cy - cy0) * (cy - cy0));
        if (rr > 0) {
            double nr = (f.n_lab[0] * (cx - cx0) + f.n_lab[1] * (cy - cy0)) /
                        rr;
            rad += V * nr * nr;
        }
        if (fabs(cx - xc) < band) {
            double dxz = (cx - xc) * (cx - xc) + (cz - zc) * (cz - zc);
            for (k = 0; k < N_LINE; k++) {
                double d2 = dxz + (cy - ycl[k]) * (cy - ycl[k]);
                if (d2 < best[k]) {
                    best[k] = d2;
                    a->line_s[k] = (signed char)s;
                }
            }
        }
    }
    a->rot_frac = vrot / vsum;
    a->aligned_frac = valn / vsum;
    a->sense_balance = vsa > 0 ? vs / vsa : 0.0;
    a->rot_y = vrot > 0 ? ry / vrot : 0.0;
    a->rot_x = vrot > 0 ? rx / vrot : 0.0;
    a->sin2_clamp_left = vcl > 0 ? scl / vcl : 0.0;
    a->sin2_clamp_right = vcr > 0 ? scr / vcr : 0.0;
    a->sin2_centre = vce > 0 ? sce / vce : 0.0;
    a->radial_order = rad / vsum;
    line_runs(a, dy);
    a->dft_stripe_width = line_dft(a);
    return LCE_OK;
}

double lce_analysis_inplane_h(const lce_mesh *m)
{
    static const int edge[6][2] = {{0, 1}, {0, 2}, {0, 3},
                                   {1, 2}, {1, 3}, {2, 3}};
    double flat = 0, all = 0;
    long n_flat = 0, n_all = 0;
    int32_t t;
    int e;
    for (t = 0; t < m->n_tets; t++)
        for (e = 0; e < 6; e++) {
            const int32_t a = m->tet[t][edge[e][0]], b = m->tet[t][edge[e][1]];
            const double dx = m->x[b] - m->x[a], dy = m->y[b] - m->y[a],
                         dz = m->z[b] - m->z[a];
            const double p2 = dx * dx + dy * dy, lp = sqrt(p2);
            all += lp;
            n_all++;
            /* within 30 degrees of the plane: dz^2 <= (p2 + dz^2) / 4 */
            if (3.0 * dz * dz <= p2) {
                flat += lp;
                n_flat++;
            }
        }
    if (n_flat > 0)
        return flat / (double)n_flat;
    return n_all > 0 ? all / (double)n_all : 0.0;
}

void lce_analysis_walls(const lce_mesh *m, const lce_params *p,
                        lce_walls *wl)
{
    memset(wl, 0, sizeof *wl);
    if (!p->nematic || p->frank_mode != LCE_FRANK_AREA ||
        !(p->frank_K > 0.0) || !(p->mu > 0.0))
        return;
    wl->applies = 1;
    wl->xi = sqrt(p->frank_K / p->mu);
    wl->h = lce_analysis_inplane_h(m);
    wl->ratio = wl->xi > 0.0 ? wl->h / wl->xi : HUGE_VAL;
    wl->resolved = wl->ratio <= LCE_ANALYSIS_WALL_RATIO;
}
