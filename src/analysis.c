/*
 * analysis.c -- measurements of the director field for the comparison with
 * the paper (include/lce/analysis.h; methods in
 * meshes/scenes/paper/README.md).  Pure: reads a const world, writes a
 * caller-owned struct, no I/O, no state between calls (one scratch array
 * within a call: not re-entrant).
 */
#include "lce/analysis.h"
#include "lce/frank.h"

#include <math.h>
#include <string.h>

#define N_LINE LCE_ANALYSIS_LINE

/* Scratch of lce_analysis_measure: each tet's director in the lab frame
 * (lce_tet_fields.n_lab), computed first on the world's threads (each tet
 * alone, so the same bits on any number), then read by the sums. */
static double nlab[LCE_MAX_TETS][3];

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

double lce_analysis_twist(const double n[3], const double n0[3])
{
    double c = n[0] * n0[0] + n[1] * n0[1] + n[2] * n0[2];
    double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!(nn > 0))
        return 0.0;
    return (n[0] * n0[1] - n[1] * n0[0]) * c / nn;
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

/* --- the reference-frame lines (issue 20 item 10) --- */

#define N_LINES LCE_ANALYSIS_LINES

typedef struct ref_lines {
    double X[N_LINES];          /* reference x of each line, m */
    double Zc;                  /* reference mid-plane, m */
    double band;                /* tets and nodes within this of a line, m */
    double ylo[N_LINES], yhi[N_LINES];  /* reference y extent, m */
    double dlo[N_LINES], dhi[N_LINES];  /* deformed y extent, m */
    double best[N_LINES][N_LINE];       /* squared distance of the nearest
                                           centroid so far, m^2 */
    signed char s[N_LINES][N_LINE];     /* its sense */
    double t[N_LINES][N_LINE];          /* its signed rotation
                                           lce_analysis_twist, no unit */
} ref_lines;

/* Lines at X = Xc + (j - 2) L0 / 8 and their extents from the nodes. */
static void ref_setup(ref_lines *L, const lce_world *w, double Xlo,
                      double Xhi, double band)
{
    const lce_mesh *m = w->mesh;
    double zlo, zhi;
    int32_t i;
    int j, k;
    extent_d(m->z, m->n_nodes, &zlo, &zhi);
    L->Zc = 0.5 * (zlo + zhi);
    L->band = band;
    for (j = 0; j < N_LINES; j++) {
        L->X[j] = 0.5 * (Xlo + Xhi) + (j - 2) * (Xhi - Xlo) / 8.0;
        L->ylo[j] = L->dlo[j] = HUGE_VAL;
        L->yhi[j] = L->dhi[j] = -HUGE_VAL;
        for (k = 0; k < N_LINE; k++) {
            L->best[j][k] = HUGE_VAL;
            L->s[j][k] = 0;
            L->t[j][k] = 0;
        }
    }
    for (i = 0; i < m->n_nodes; i++)
        for (j = 0; j < N_LINES; j++)
            if (fabs(m->x[i] - L->X[j]) < band) {
                const double Y = m->y[i], y = (double)w->y[i];
                if (Y < L->ylo[j]) L->ylo[j] = Y;
                if (Y > L->yhi[j]) L->yhi[j] = Y;
                if (y < L->dlo[j]) L->dlo[j] = y;
                if (y > L->dhi[j]) L->dhi[j] = y;
            }
}

/* A tet with reference centroid (X, Y, Z), sense s and signed rotation
 * tw: the points of every line it is nearest to so far. */
static void ref_tet(ref_lines *L, double X, double Y, double Z, int s,
                    double tw)
{
    int j, k;
    for (j = 0; j < N_LINES; j++) {
        double dxz, dy;
        if (!(fabs(X - L->X[j]) < L->band) || !(L->yhi[j] > L->ylo[j]))
            continue;
        dxz = (X - L->X[j]) * (X - L->X[j]) + (Z - L->Zc) * (Z - L->Zc);
        dy = (L->yhi[j] - L->ylo[j]) / N_LINE;
        for (k = 0; k < N_LINE; k++) {
            const double yk = L->ylo[j] + (k + 0.5) * dy;
            const double d2 = dxz + (Y - yk) * (Y - yk);
            if (d2 < L->best[j][k]) {
                L->best[j][k] = d2;
                L->s[j][k] = (signed char)s;
                L->t[j][k] = tw;
            }
        }
    }
}

/* The stripe width of a line of width W from its spectrum, m: W / k for
 * the k >= 1 of largest |c_k|, c_k = sum_j s_j sin(pi k (j + 1/2) / N)
 * (a sine transform, DST-II).  Its basis function k changes sign at
 * Y = m W / k, m = 1 .. k-1: it is k equal stripes with those at the free
 * edges whole, so k stripes of one width are the one function k (two
 * domains: k = 2, three: k = 3, one sense everywhere: k = 1), where the
 * DFT's whole periods make only even counts (3 stripes read W/2 or W/4
 * there).  Nothing sensed: 0. */
static double line_dst_ref(const signed char *s, double W)
{
    double sn[4 * N_LINE], best = 0;
    int j, k, sensed = 0, kbest = 0;
    for (j = 0; j < N_LINE; j++)
        sensed += s[j] != 0;
    if (sensed == 0)
        return 0.0;
    /* sin(pi m / (2N)), m = k (2j + 1) mod 4N */
    for (j = 0; j < 4 * N_LINE; j++)
        sn[j] = sin(LCE_PI * j / (2.0 * N_LINE));
    for (k = 1; k < N_LINE; k++) {
        double c = 0;
        for (j = 0; j < N_LINE; j++)
            c += s[j] * sn[(k * (2 * j + 1)) % (4 * N_LINE)];
        if (c * c > best * (1.0 + 1e-12)) {
            best = c * c;
            kbest = k;
        }
    }
    return kbest > 0 ? W / kbest : 0.0;
}

/* The walls of one line (issue 20 item 7): between each pair of
 * neighbouring runs of opposite sense (as counted by ref_finish), from the
 * middle of one to the middle of the other, the integral of
 * 1 - min(1, (t / t_d)^2) dY, t the points' signed rotation and t_d the
 * mean of the two runs' largest |t| (their domains' value).  For a tanh
 * wall t = t_d tanh(Y / delta) between runs much wider than delta the
 * integral is 2 delta; a wall that jumps between two neighbouring points
 * reads 0, one with a single intermediate element about that element's
 * length along the line.  Adds each wall's integral to *sum (m) and
 * counts it in *n. */
static void line_walls(const signed char *s, const double *t, double dy,
                       double *sum, long *n)
{
    int rs[N_LINE], re[N_LINE], nr = 0, cur = 0, k, r;
    double rm[N_LINE];
    for (k = 0; k < N_LINE; k++) {
        if (s[k] == 0)
            continue;
        if (s[k] != cur) {
            rs[nr] = k;
            rm[nr] = 0;
            nr++;
            cur = s[k];
        }
        re[nr - 1] = k;
        if (fabs(t[k]) > rm[nr - 1])
            rm[nr - 1] = fabs(t[k]);
    }
    for (r = 0; r + 1 < nr; r++) {
        const double ca = 0.5 * (rs[r] + re[r]);
        const double cb = 0.5 * (rs[r + 1] + re[r + 1]);
        const double td = 0.5 * (rm[r] + rm[r + 1]);
        double wsum = 0;
        if (!(td > 0))
            continue;
        for (k = (int)ceil(ca); k <= (int)floor(cb); k++) {
            const double q = t[k] / td;
            wsum += q * q < 1.0 ? (1.0 - q * q) * dy : 0.0;
        }
        *sum += wsum;
        (*n)++;
    }
}

static void sort_d(double *v, int n)
{
    int i, j;
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && v[j - 1] > v[j]; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
}

/* The runs of every line into a's reference-frame fields. */
static void ref_finish(const ref_lines *L, lce_analysis *a)
{
    double cnt[N_LINES], dft[N_LINES];
    double sum = 0, sum_def = 0, sp = 0, sn = 0, wc = 0, oc = 0, we = 0,
           oe = 0, wall = 0;
    long runs = 0, np = 0, nn = 0, walls = 0;
    int j, n_dft = 0;
    for (j = 0; j < N_LINES; j++) {
        const double W = L->yhi[j] - L->ylo[j], dy = W / N_LINE;
        const double stretch = W > 0 ? (L->dhi[j] - L->dlo[j]) / W : 0.0;
        int k, cur = 0, count = 0, inner = 0, n = 0;
        cnt[j] = 0;
        if (!(W > 0))
            continue;
        for (k = 0; k <= N_LINE; k++) {
            const int s = k < N_LINE ? L->s[j][k] : 2;   /* 2 closes */
            if (s == 0)
                continue;
            if (s != cur && cur != 0) {
                const double wr = count * dy;
                n++;
                sum += wr;
                sum_def += wr * stretch;
                if (cur > 0) {
                    sp += wr;
                    np++;
                } else {
                    sn += wr;
                    nn++;
                }
                /* weighted by its points in the central half / outside */
                wc += inner * wr;
                oc += inner;
                we += (count - inner) * wr;
                oe += count - inner;
                count = inner = 0;
            }
            cur = s;
            if (k < N_LINE) {
                count++;
                inner += fabs(k + 0.5 - 0.5 * N_LINE) < 0.25 * N_LINE;
            }
        }
        cnt[j] = n;
        runs += n;
        line_walls(L->s[j], L->t[j], dy, &wall, &walls);
        if (n > 0)
            dft[n_dft++] = line_dst_ref(L->s[j], W);
    }
    sort_d(cnt, N_LINES);
    a->lines_min = (int32_t)cnt[0];
    a->lines_med = (int32_t)cnt[N_LINES / 2];
    a->lines_max = (int32_t)cnt[N_LINES - 1];
    a->width_ref = runs > 0 ? sum / (double)runs : 0.0;
    a->width_def = runs > 0 ? sum_def / (double)runs : 0.0;
    a->width_pos_ref = np > 0 ? sp / (double)np : 0.0;
    a->width_neg_ref = nn > 0 ? sn / (double)nn : 0.0;
    a->width_centre_ref = oc > 0 ? wc / oc : 0.0;
    a->width_edge_ref = oe > 0 ? we / oe : 0.0;
    a->n_walls = (int32_t)walls;
    a->wall_width_ref = walls > 0 ? wall / (double)walls : 0.0;
    sort_d(dft, n_dft);
    a->dft_width_ref = n_dft == 0 ? 0.0
                       : n_dft % 2 ? dft[n_dft / 2]
                                   : 0.5 * (dft[n_dft / 2 - 1] +
                                            dft[n_dft / 2]);
}

int lce_analysis_measure(const lce_world *w, lce_analysis *a, lce_diag *d)
{
    const lce_mesh *m = w->mesh;
    double xlo, xhi, zlo, zhi, ylo = HUGE_VAL, yhi = -HUGE_VAL;
    double Xlo, Xhi, Ylo, Yhi, Xc, Yc, hL, hW, xc, zc, cx0, cy0;
    double vsum = 0, vrot = 0, valn = 0, vs = 0, vsa = 0, ry = 0, rx = 0;
    double vcl = 0, scl = 0, vcr = 0, scr = 0, vce = 0, sce = 0, rad = 0;
    double h, band, zone, dy, ycl[N_LINE], best[N_LINE];
    ref_lines L;          /* ~12 kB */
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
    ref_setup(&L, w, Xlo, Xhi, band);

    {
#if defined(_OPENMP)
        const int nthr = w->hot_parts > 1 ? (int)w->hot_parts : 1;
        _Pragma("omp parallel for num_threads(nthr) if (nthr > 1) schedule(static)")
#endif
        for (t = 0; t < w->n_tets; t++) {
            lce_tet_fields f;
            lce_world_tet_fields(w, t, &f);
            nlab[t][0] = f.n_lab[0];
            nlab[t][1] = f.n_lab[1];
            nlab[t][2] = f.n_lab[2];
        }
    }
    vsum = 0;
    for (t = 0; t < w->n_tets; t++) {
        const double *nl = nlab[t];
        const int32_t *v = m->tet[t];
        double V = (double)w->vol0[t], c, s2, X = 0, Y = 0;
        double cx = 0, cy = 0, cz = 0, rr;
        int s, q;
        for (q = 0; q < 4; q++) {
            cx += 0.25 * (double)w->x[v[q]];
            cy += 0.25 * (double)w->y[v[q]];
            cz += 0.25 * (double)w->z[v[q]];
            X += 0.25 * m->x[v[q]];
            Y += 0.25 * m->y[v[q]];
        }
        c = nl[0] * w->n0[0] + nl[1] * w->n0[1] +
            nl[2] * w->n0[2];
        s2 = 1.0 - c * c;
        s = lce_analysis_sense(nl, w->n0);
        vsum += V;
        if (s2 > LCE_ANALYSIS_ROT) {
            vrot += V;
            ry += V * (hW > 0 ? fabs(Y - Yc) / hW : 0);
            rx += V * (hL > 0 ? fabs(X - Xc) / hL : 0);
        }
        if (nl[0] * nl[0] > LCE_ANALYSIS_ALIGNED)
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
            double nr = (nl[0] * (cx - cx0) + nl[1] * (cy - cy0)) /
                        rr;
            rad += V * nr * nr;
        }
        ref_tet(&L, X, Y, 0.25 * (m->z[v[0]] + m->z[v[1]] + m->z[v[2]] +
                                  m->z[v[3]]), s,
                lce_analysis_twist(nl, w->n0));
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
    ref_finish(&L, a);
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
    if (!p->nematic ||
        (p->frank_mode != LCE_FRANK_AREA &&
         p->frank_mode != LCE_FRANK_CALIBRATED) ||
        !(p->frank_K > 0.0) || !(p->mu > 0.0))
        return;
    wl->applies = 1;
    wl->xi = sqrt(p->frank_K / p->mu);
    wl->h = lce_analysis_inplane_h(m);
    wl->ratio = wl->xi > 0.0 ? wl->h / wl->xi : HUGE_VAL;
    wl->resolved = wl->ratio <= LCE_ANALYSIS_WALL_RATIO;
    if (p->frank_mode == LCE_FRANK_CALIBRATED)
        (void)lce_frank_tensor_calibrated(m, wl->M);
    else
        lce_frank_tensor(m, wl->M);
    wl->M_off = lce_frank_tensor_off(wl->M);
}
