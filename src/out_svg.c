/*
 * out_svg.c -- the stress-strain plot of the paper's Figs 2, 3 and 5 as SVG:
 * strain (%) along x, engineering stress (kPa) on the left axis as a line
 * with filled circles, <sin^2 phi> on the right axis (0..1) as a dashed line
 * with open squares, one colour per series (up to 4), a legend and a title.
 * Axes start at 0 (or below, for negative data) and end on a "nice" tick
 * (lce_nice_axis).  Non-finite values leave a gap.  The file is streamed
 * (no buffers) and written atomically.
 *
 * Data markers carry class="mk", legend items class="lg", so a reader can
 * tell them apart.
 */
#include "lce/output.h"

#include <math.h>
#include <string.h>

#define SVG_MAX_SERIES 4

static const char *const svg_colour[SVG_MAX_SERIES] = {
    "#000000", "#d62728", "#1f77b4", "#2ca02c"};

double lce_nice_axis(double a, double b, double *lo, double *hi)
{
    double span, raw, p10, step, m;
    if (!(b > a)) {
        m = fabs(a) > 1 ? fabs(a) : 1;
        a -= m;
        b = a + 2 * m;
    }
    span = b - a;
    raw = span / 5;
    p10 = pow(10, floor(log10(raw)));
    /* The smallest of 1, 2, 5, 10 times p10 not below raw (a little slack
     * so that exactly 2 * p10 does not round up to 5 * p10). */
    if (raw <= 1 * p10 * (1 + 1e-9))
        step = p10;
    else if (raw <= 2 * p10 * (1 + 1e-9))
        step = 2 * p10;
    else if (raw <= 5 * p10 * (1 + 1e-9))
        step = 5 * p10;
    else
        step = 10 * p10;
    *lo = floor(a / step + 1e-9) * step;
    *hi = ceil(b / step - 1e-9) * step;
    if (*hi <= *lo)
        *hi = *lo + step;
    return step;
}

/* Writes s with the five XML special characters escaped. */
static void svg_text(FILE *f, const char *s)
{
    for (; s != NULL && *s != '\0'; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        default:
            /* Control characters are not allowed in XML 1.0. */
            if ((unsigned char)*s >= 0x20 || *s == '\t')
                fputc(*s, f);
        }
    }
}

typedef struct svg_map {
    double x0, x1, y0, y1;   /* x axis (%) and left axis (kPa) ranges */
} svg_map;

static double map_x(const svg_map *m, double strain_pc)
{
    return LCE_SVG_LEFT + (strain_pc - m->x0) / (m->x1 - m->x0) * LCE_SVG_PW;
}

static double map_yl(const svg_map *m, double kpa)
{
    return LCE_SVG_TOP + LCE_SVG_PH - (kpa - m->y0) / (m->y1 - m->y0) * LCE_SVG_PH;
}

static double map_yr(double s)
{
    return LCE_SVG_TOP + LCE_SVG_PH - s * LCE_SVG_PH;
}

/* Tick value i of an axis, with round-off near zero removed. */
static double tick(double lo, double step, int i)
{
    double v = lo + i * step;
    return fabs(v) < 1e-9 * step ? 0 : v;
}

static void svg_axes(FILE *f, const svg_map *m, double xs, double ys)
{
    const int L = LCE_SVG_LEFT, T = LCE_SVG_TOP, R = LCE_SVG_LEFT + LCE_SVG_PW,
              B = LCE_SVG_TOP + LCE_SVG_PH;
    int i, n;
    fprintf(f, "<rect class=\"frame\" x=\"%d\" y=\"%d\" width=\"%d\" "
               "height=\"%d\" fill=\"none\" stroke=\"#000\"/>\n",
            L, T, LCE_SVG_PW, LCE_SVG_PH);
    fputs("<g font-family=\"sans-serif\" font-size=\"13\">\n", f);
    n = (int)floor((m->x1 - m->x0) / xs + 0.5);
    for (i = 0; i <= n; i++) {
        double v = tick(m->x0, xs, i), px = map_x(m, v);
        fprintf(f, "<line x1=\"%g\" y1=\"%d\" x2=\"%g\" y2=\"%d\" "
                   "stroke=\"#000\"/>\n", px, B, px, B + 5);
        fprintf(f, "<text x=\"%g\" y=\"%d\" text-anchor=\"middle\">%g</text>\n",
                px, B + 20, v);
    }
    n = (int)floor((m->y1 - m->y0) / ys + 0.5);
    for (i = 0; i <= n; i++) {
        double v = tick(m->y0, ys, i), py = map_yl(m, v);
        fprintf(f, "<line x1=\"%d\" y1=\"%g\" x2=\"%d\" y2=\"%g\" "
                   "stroke=\"#000\"/>\n", L - 5, py, L, py);
        fprintf(f, "<text x=\"%d\" y=\"%g\" text-anchor=\"end\">%g</text>\n",
                L - 8, py + 4, v);
    }
    for (i = 0; i <= 5; i++) {
        double v = tick(0, 0.2, i), py = map_yr(v);
        fprintf(f, "<line x1=\"%d\" y1=\"%g\" x2=\"%d\" y2=\"%g\" "
                   "stroke=\"#000\"/>\n", R, py, R + 5, py);
        fprintf(f, "<text x=\"%d\" y=\"%g\" text-anchor=\"start\">%g</text>\n",
                R + 8, py + 4, v);
    }
    fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">"
               "Strain (%%)</text>\n", L + LCE_SVG_PW / 2, B + 42);
    fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" "
               "transform=\"rotate(-90 %d %d)\">Engineering stress (kPa)"
               "</text>\n", L - 55, T + LCE_SVG_PH / 2, L - 55,
            T + LCE_SVG_PH / 2);
    /* <sin^2 phi> with the angle brackets, superscript 2 and phi as
     * character references (the file stays ASCII). */
    fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" "
               "transform=\"rotate(90 %d %d)\">&#x27E8;sin&#xB2;&#x3C6;&#x27E9;"
               " (director rotation)</text>\n", R + 50, T + LCE_SVG_PH / 2,
            R + 50, T + LCE_SVG_PH / 2);
    fputs("</g>\n", f);
}

static int finite2(double a, double b)
{
    return isfinite(a) && isfinite(b);
}

/* One curve as a path with gaps at non-finite rows; which = 0 stress,
 * 1 sin^2 phi. */
static void svg_curve(FILE *f, const svg_map *m, const lce_obs *o, int n,
                      int which, const char *colour)
{
    int i, pen = 0;
    fprintf(f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s "
               "d=\"", colour, which ? " stroke-dasharray=\"6,3\"" : "");
    for (i = 0; i < n; i++) {
        double v = which ? o[i].sin2phi : o[i].stress / 1000;
        double px, py;
        if (!finite2(o[i].strain, v)) {
            pen = 0;
            continue;
        }
        px = map_x(m, 100 * o[i].strain);
        py = which ? map_yr(v) : map_yl(m, v);
        fprintf(f, "%s%g %g", pen ? " L" : (i > 0 ? " M" : "M"), px, py);
        pen = 1;
    }
    fputs("\"/>\n", f);
}

static void svg_markers(FILE *f, const svg_map *m, const lce_obs *o, int n,
                        const char *colour)
{
    int stride = (n + LCE_SVG_MAX_MARKERS - 1) / LCE_SVG_MAX_MARKERS, i;
    if (stride < 1)
        stride = 1;
    for (i = 0; i < n; i += stride) {
        double px = map_x(m, 100 * o[i].strain);
        if (finite2(o[i].strain, o[i].stress))
            fprintf(f, "<circle class=\"mk\" cx=\"%g\" cy=\"%g\" r=\"3\" "
                       "fill=\"%s\"/>\n", px, map_yl(m, o[i].stress / 1000),
                    colour);
        if (finite2(o[i].strain, o[i].sin2phi))
            fprintf(f, "<rect class=\"mk\" x=\"%g\" y=\"%g\" width=\"6\" "
                       "height=\"6\" fill=\"#fff\" stroke=\"%s\"/>\n",
                    px - 3, map_yr(o[i].sin2phi) - 3, colour);
    }
}

/* Whether the segment (ax, ay)-(bx, by) meets the rectangle [x0, x1] x
 * [y0, y1] (Liang-Barsky clipping: the parameter interval of the segment
 * inside each slab, intersected). */
static int seg_hits_box(double ax, double ay, double bx, double by,
                        double x0, double y0, double x1, double y1)
{
    const double p[4] = {-(bx - ax), bx - ax, -(by - ay), by - ay};
    const double q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
    double t0 = 0, t1 = 1;
    int i;
    for (i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0)
                return 0;   /* parallel to this edge and outside it */
        } else {
            double t = q[i] / p[i];
            if (p[i] < 0 && t > t0)
                t0 = t;
            if (p[i] > 0 && t < t1)
                t1 = t;
        }
    }
    return t0 <= t1;
}

/* Whether a box at (x, y), w x h pixels, is clear of everything the plot
 * draws for the series: each curve's polyline (segments between
 * consecutive finite rows, as svg_curve draws them) and its markers, with
 * a margin of pad pixels (the markers' half size and a gap). */
static int svg_box_clear(const svg_map *m, const lce_obs *const *series,
                         const int *n_rows, int k, double x, double y,
                         double w, double h)
{
    const double pad = 6;
    const double x0 = x - pad, y0 = y - pad, x1 = x + w + pad, y1 = y + h + pad;
    int s, which, i;
    for (s = 0; s < k; s++)
        for (which = 0; which < 2; which++) {
            double px = 0, py = 0;
            int pen = 0;
            for (i = 0; i < n_rows[s]; i++) {
                const lce_obs *o = &series[s][i];
                double v = which ? o->sin2phi : o->stress / 1000, qx, qy;
                if (!finite2(o->strain, v)) {
                    pen = 0;
                    continue;
                }
                qx = map_x(m, 100 * o->strain);
                qy = which ? map_yr(v) : map_yl(m, v);
                if (seg_hits_box(pen ? px : qx, pen ? py : qy, qx, qy, x0,
                                 y0, x1, y1))
                    return 0;
                px = qx;
                py = qy;
                pen = 1;
            }
        }
    return 1;
}

/* Where the legend (LCE_SVG_LEGEND_W x lh) goes: the first corner of the
 * plot area (top left, top right, bottom right, bottom left, 12 px in)
 * that no curve or marker touches; if none is clear, below the x-axis
 * title, outside the axes (the canvas then grows to hold it). */
static void svg_legend_place(const svg_map *m, const lce_obs *const *series,
                             const int *n_rows, int k, int lh, int *x,
                             int *y)
{
    const int L = LCE_SVG_LEFT, T = LCE_SVG_TOP, R = L + LCE_SVG_PW,
              B = T + LCE_SVG_PH, W = LCE_SVG_LEGEND_W;
    const int cx[4] = {L + 12, R - 12 - W, R - 12 - W, L + 12};
    const int cy[4] = {T + 12, T + 12, B - 12 - lh, B - 12 - lh};
    int c;
    for (c = 0; c < 4; c++)
        if (svg_box_clear(m, series, n_rows, k, cx[c], cy[c], W, lh)) {
            *x = cx[c];
            *y = cy[c];
            return;
        }
    *x = L + (LCE_SVG_PW - W) / 2;
    *y = B + 56;
}

static void svg_legend(FILE *f, const char *const *labels, int k, int x,
                       int y)
{
    int s;
    fprintf(f, "<g class=\"lg\" font-family=\"sans-serif\" font-size=\"12\">\n"
               "<rect class=\"lg\" x=\"%d\" y=\"%d\" width=\"%d\" "
               "height=\"%d\" fill=\"#fff\" stroke=\"#999\"/>\n", x, y,
            LCE_SVG_LEGEND_W, 8 + 36 * k);
    for (s = 0; s < k; s++) {
        const char *c = svg_colour[s];
        const char *lab = labels != NULL && labels[s] != NULL ? labels[s] : "";
        int yy = y + 16 + 36 * s;
        fprintf(f, "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" "
                   "stroke=\"%s\" stroke-width=\"1.5\"/>\n"
                   "<circle class=\"lg\" cx=\"%d\" cy=\"%d\" r=\"3\" "
                   "fill=\"%s\"/>\n", x + 8, yy, x + 36, yy, c, x + 22, yy, c);
        fprintf(f, "<text x=\"%d\" y=\"%d\">", x + 44, yy + 4);
        svg_text(f, lab);
        fputs(": stress</text>\n", f);
        yy += 16;
        fprintf(f, "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" "
                   "stroke=\"%s\" stroke-width=\"1.5\" "
                   "stroke-dasharray=\"6,3\"/>\n"
                   "<rect class=\"lg\" x=\"%d\" y=\"%d\" width=\"6\" "
                   "height=\"6\" fill=\"#fff\" stroke=\"%s\"/>\n",
                x + 8, yy, x + 36, yy, c, x + 19, yy - 3, c);
        fprintf(f, "<text x=\"%d\" y=\"%d\">", x + 44, yy + 4);
        svg_text(f, lab);
        fputs(": &#x27E8;sin&#xB2;&#x3C6;&#x27E9;</text>\n", f);
    }
    fputs("</g>\n", f);
}

int lce_svg_write_curves(const char *path, const char *title,
                         const lce_obs *const *series, const int *n_rows,
                         const char *const *labels, int k, lce_diag *d)
{
    svg_map m;
    double xmin = 0, xmax = 0, ymin = 0, ymax = 0, xs, ys;
    int s, i, r, lx, ly, height;
    lce_outfile o;
    const char *p = path != NULL ? path : "(null)";
    if (k < 1 || k > SVG_MAX_SERIES)
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "%s: %d series (1..%d allowed)", p, k,
                            SVG_MAX_SERIES);
    for (s = 0; s < k; s++) {
        if (n_rows[s] < 0 || (n_rows[s] > 0 && series[s] == NULL))
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "%s: series %d has %d rows", p, s, n_rows[s]);
        for (i = 0; i < n_rows[s]; i++) {
            const lce_obs *q = &series[s][i];
            if (isfinite(q->strain)) {
                double x = 100 * q->strain;
                if (x < xmin) xmin = x;
                if (x > xmax) xmax = x;
            }
            if (isfinite(q->stress)) {
                double y = q->stress / 1000;
                if (y < ymin) ymin = y;
                if (y > ymax) ymax = y;
            }
        }
    }
    xs = lce_nice_axis(xmin, xmax, &m.x0, &m.x1);
    ys = lce_nice_axis(ymin, ymax, &m.y0, &m.y1);
    svg_legend_place(&m, series, n_rows, k, 8 + 36 * k, &lx, &ly);
    height = ly + 8 + 36 * k + 12 > LCE_SVG_HEIGHT ? ly + 8 + 36 * k + 12
                                                  : LCE_SVG_HEIGHT;
    r = lce_outfile_open(&o, path, "w", d);
    if (r != LCE_OK)
        return r;
    fprintf(o.f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" "
                 "height=\"%d\" viewBox=\"0 0 %d %d\">\n"
                 "<rect class=\"bg\" x=\"0\" y=\"0\" width=\"%d\" "
                 "height=\"%d\" fill=\"#fff\"/>\n",
            LCE_SVG_WIDTH, height, LCE_SVG_WIDTH, height, LCE_SVG_WIDTH,
            height);
    fprintf(o.f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" "
                 "font-family=\"sans-serif\" font-size=\"16\">",
            LCE_SVG_WIDTH / 2, LCE_SVG_TOP - 25);
    svg_text(o.f, title);
    fputs("</text>\n", o.f);
    svg_axes(o.f, &m, xs, ys);
    for (s = 0; s < k; s++) {
        svg_curve(o.f, &m, series[s], n_rows[s], 0, svg_colour[s]);
        svg_curve(o.f, &m, series[s], n_rows[s], 1, svg_colour[s]);
        svg_markers(o.f, &m, series[s], n_rows[s], svg_colour[s]);
    }
    svg_legend(o.f, labels, k, lx, ly);
    fputs("</svg>\n", o.f);
    return lce_outfile_commit(&o, d);
}
