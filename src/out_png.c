/*
 * out_png.c -- PNG images without a compression library, and the
 * crossed-polariser view of the film (paper Figs 1, 4, 6).
 *
 * PNG (W3C PNG spec, 2nd ed.): signature, IHDR (8-bit RGB, colour type 2),
 * one IDAT holding a zlib stream (RFC 1950: CMF 0x78, FLG 0x01, Adler-32 of
 * the raw data, big-endian) whose deflate data (RFC 1951 sec. 3.2.4) is a
 * run of stored blocks (BTYPE 00, at most 65535 bytes, LEN and NLEN = ~LEN
 * little-endian), IEND.  Each raw row is filter byte 0 followed by the row's
 * RGB bytes.  The zlib length is known in advance, so the IDAT is streamed
 * through one static block buffer: no copy of the image is made.
 *
 * Static buffers (all sized by compile-time constants, not reentrant):
 *   png_block   one stored block, 65540 bytes;
 *   png_zbuf    the z-buffer of the rasteriser, LCE_MAX_IMAGE_PIXELS floats;
 *   png_rgb     the polariser image, 3 * LCE_MAX_IMAGE_PIXELS bytes;
 *   png_tetrgb  per-tet colours, 3 * LCE_MAX_TETS bytes.
 *
 * Two views of the director field share the rasteriser: the polariser view
 * (intensity sin^2 2phi, even in phi) and the signed-rotation view (hue by
 * the sense of the rotation from n0, so stripes of +phi and -phi show).
 */
#include "lce/output.h"
#include "lce/font.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define PNG_BLOCK_MAX 65535u

static unsigned char png_block[PNG_BLOCK_MAX + 5];
static float png_zbuf[LCE_MAX_IMAGE_PIXELS];
static unsigned char png_rgb[3 * (size_t)LCE_MAX_IMAGE_PIXELS];
static unsigned char png_tetrgb[3 * (size_t)LCE_MAX_TETS];

static void put_be32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* Adler-32 (RFC 1950 sec. 8.2) continued over n bytes; s1 starts at 1. */
static void adler_update(uint32_t *s1, uint32_t *s2, const unsigned char *p,
                         size_t n)
{
    /* 5552 bytes keep s2 below 2^32 between reductions (zlib's NMAX). */
    while (n > 0) {
        size_t k = n < 5552 ? n : 5552, i;
        for (i = 0; i < k; i++) {
            *s1 += p[i];
            *s2 += *s1;
        }
        *s1 %= 65521u;
        *s2 %= 65521u;
        p += k;
        n -= k;
    }
}

/* Writes one chunk whose data are given whole (IHDR, IEND). */
static int png_chunk(FILE *f, const char *type, const unsigned char *data,
                     uint32_t n)
{
    unsigned char b[8];
    uint32_t crc;
    put_be32(b, n);
    memcpy(b + 4, type, 4);
    crc = lce_crc32(0, b + 4, 4);
    crc = lce_crc32(crc, data, n);
    if (fwrite(b, 1, 8, f) != 8)
        return -1;
    if (n > 0 && fwrite(data, 1, n, f) != n)
        return -1;
    put_be32(b, crc);
    return fwrite(b, 1, 4, f) == 4 ? 0 : -1;
}

/* Streams the IDAT chunk: zlib header, stored blocks of the filtered raw
 * rows, Adler-32, chunk CRC. */
static int png_idat(FILE *f, const unsigned char *rgb, uint32_t w, uint32_t h)
{
    const uint64_t row = 1 + 3 * (uint64_t)w;
    const uint64_t raw = row * h;
    const uint64_t nblk = (raw + PNG_BLOCK_MAX - 1) / PNG_BLOCK_MAX;
    const uint64_t zlen = 2 + 5 * nblk + raw + 4;
    unsigned char b[8];
    uint32_t crc, s1 = 1, s2 = 0;
    uint64_t pos = 0;   /* raw byte index */
    if (zlen > 0x7FFFFFFFu)
        return -1;   /* PNG chunk lengths are 31-bit; capacity prevents it */
    put_be32(b, (uint32_t)zlen);
    memcpy(b + 4, "IDAT", 4);
    if (fwrite(b, 1, 8, f) != 8)
        return -1;
    crc = lce_crc32(0, "IDAT", 4);
    b[0] = 0x78;   /* CMF: deflate, 32 K window */
    b[1] = 0x01;   /* FLG: no dictionary, (0x78 * 256 + 0x01) % 31 == 0 */
    crc = lce_crc32(crc, b, 2);
    if (fwrite(b, 1, 2, f) != 2)
        return -1;
    while (pos < raw) {
        uint64_t left = raw - pos;
        uint32_t len = left < PNG_BLOCK_MAX ? (uint32_t)left : PNG_BLOCK_MAX;
        uint32_t i = 0;
        png_block[0] = (unsigned char)(left == len ? 1 : 0);  /* BFINAL */
        png_block[1] = (unsigned char)(len & 0xFFu);
        png_block[2] = (unsigned char)(len >> 8);
        png_block[3] = (unsigned char)(~len & 0xFFu);
        png_block[4] = (unsigned char)((~len >> 8) & 0xFFu);
        /* Fill with raw bytes: a filter byte 0 at the start of each row. */
        while (i < len) {
            uint64_t r = pos / row, c = pos % row;
            if (c == 0) {
                png_block[5 + i++] = 0;
                pos++;
            } else {
                uint64_t run = row - c;
                uint32_t k = run < (uint64_t)(len - i) ? (uint32_t)run
                                                        : len - i;
                memcpy(png_block + 5 + i, rgb + r * 3 * w + (c - 1), k);
                i += k;
                pos += k;
            }
        }
        adler_update(&s1, &s2, png_block + 5, len);
        crc = lce_crc32(crc, png_block, (size_t)len + 5);
        if (fwrite(png_block, 1, (size_t)len + 5, f) != (size_t)len + 5)
            return -1;
    }
    put_be32(b, (s2 << 16) | s1);
    crc = lce_crc32(crc, b, 4);
    put_be32(b + 4, crc);
    return fwrite(b, 1, 8, f) == 8 ? 0 : -1;
}

static int png_check_size(int w, int h, const char *path, lce_diag *d)
{
    if (w <= 0 || h <= 0)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: bad image size %d x %d",
                            path, w, h);
    if ((long)w > (long)LCE_MAX_IMAGE_PIXELS / h)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "%s: image %d x %d exceeds LCE_MAX_IMAGE_PIXELS "
                            "(%ld)", path, w, h, (long)LCE_MAX_IMAGE_PIXELS);
    return LCE_OK;
}

int lce_png_write_rgb(const char *path, const unsigned char *rgb, int w,
                      int h, lce_diag *d)
{
    static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    unsigned char ihdr[13];
    lce_outfile o;
    int r = png_check_size(w, h, path != NULL ? path : "(null)", d);
    if (r != LCE_OK)
        return r;
    r = lce_outfile_open(&o, path, "wb", d);
    if (r != LCE_OK)
        return r;
    put_be32(ihdr, (uint32_t)w);
    put_be32(ihdr + 4, (uint32_t)h);
    ihdr[8] = 8;    /* bit depth */
    ihdr[9] = 2;    /* colour type: RGB */
    ihdr[10] = 0;   /* compression: deflate */
    ihdr[11] = 0;   /* filter method 0 */
    ihdr[12] = 0;   /* no interlace */
    if (fwrite(sig, 1, 8, o.f) != 8 || png_chunk(o.f, "IHDR", ihdr, 13) != 0
        || png_idat(o.f, rgb, (uint32_t)w, (uint32_t)h) != 0
        || png_chunk(o.f, "IEND", NULL, 0) != 0) {
        lce_outfile_abort(&o);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed", o.tmp);
    }
    return lce_outfile_commit(&o, d);
}

/* ---------------------------------------------------------------------- */
/* Colours */

double lce_polariser_intensity(const double n[3])
{
    /* sin(2 phi) = 2 nx ny / (nx^2 + ny^2), so sin^2(2 phi) (nx^2 + ny^2)^2
     * = 4 nx^2 ny^2 for a unit n; no atan2 needed, and smooth at n = z. */
    double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!(nn > 0))
        return 0;
    return 4 * n[0] * n[0] * n[1] * n[1] / (nn * nn);
}

void lce_polariser_colour_i(double I, unsigned char rgb[3])
{
    static const double blue[3] = {LCE_POL_BLUE_R, LCE_POL_BLUE_G,
                                   LCE_POL_BLUE_B};
    static const double red[3] = {LCE_POL_RED_R, LCE_POL_RED_G, LCE_POL_RED_B};
    int k;
    if (!(I > 0))
        I = 0;   /* also NaN */
    if (I > 1)
        I = 1;
    for (k = 0; k < 3; k++)
        rgb[k] = (unsigned char)floor(blue[k] + I * (red[k] - blue[k]) + 0.5);
}

void lce_polariser_colour(double phi, unsigned char rgb[3])
{
    double s = sin(2 * phi);
    lce_polariser_colour_i(s * s, rgb);
}

/* ---------------------------------------------------------------------- */
/* Rasteriser */

/* Draws one projected triangle (pixel coordinates u, v; depth z). */
static void raster_tri(unsigned char *rgb, const lce_view *vw,
                       const double u[3], const double v[3], const double z[3],
                       const unsigned char col[3])
{
    double area = (u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]);
    double umin = u[0], umax = u[0], vmin = v[0], vmax = v[0];
    int i0, i1, j0, j1, i, j, k;
    /* Faces seen edge-on (vertical in the lab) cover no pixel centre. */
    if (!(fabs(area) > 1e-12))
        return;
    for (k = 1; k < 3; k++) {
        if (u[k] < umin) umin = u[k];
        if (u[k] > umax) umax = u[k];
        if (v[k] < vmin) vmin = v[k];
        if (v[k] > vmax) vmax = v[k];
    }
    /* Pixel centres at i + 0.5: the covered columns are ceil(umin - 0.5)..
     * floor(umax - 0.5), clipped to the image. */
    if (umax < 0 || vmax < 0 || umin > vw->w || vmin > vw->h)
        return;
    i0 = (int)ceil(umin - 0.5);
    i1 = (int)floor(umax - 0.5);
    j0 = (int)ceil(vmin - 0.5);
    j1 = (int)floor(vmax - 0.5);
    if (i0 < 0) i0 = 0;
    if (j0 < 0) j0 = 0;
    if (i1 > vw->w - 1) i1 = vw->w - 1;
    if (j1 > vw->h - 1) j1 = vw->h - 1;
    for (j = j0; j <= j1; j++) {
        double pv = j + 0.5;
        for (i = i0; i <= i1; i++) {
            double pu = i + 0.5;
            /* Barycentric weights; a small tolerance closes the cracks
             * between neighbouring faces (shared edges draw twice, the
             * z test decides). */
            double b1 = ((pu - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (pv - v[0])) / area;
            double b2 = ((u[1] - u[0]) * (pv - v[0]) - (pu - u[0]) * (v[1] - v[0])) / area;
            double b0 = 1 - b1 - b2;
            const double eps = -1e-9;
            long p;
            double zz;
            if (b0 < eps || b1 < eps || b2 < eps)
                continue;
            zz = b0 * z[0] + b1 * z[1] + b2 * z[2];
            p = (long)j * vw->w + i;
            if (zz > png_zbuf[p]) {
                png_zbuf[p] = (float)zz;
                memcpy(rgb + 3 * p, col, 3);
            }
        }
    }
}

int lce_png_render_top(unsigned char *rgb, const lce_view *v,
                       const lce_coord *x, const lce_coord *y,
                       const lce_coord *z, int32_t n_nodes,
                       const int32_t *tet, int32_t n_tets,
                       const unsigned char *tet_rgb, lce_diag *d)
{
    /* Local vertex triples of the four faces of a tet. */
    static const int face[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    long npix, p;
    int32_t t;
    int r = png_check_size(v->w, v->h, "image", d);
    if (r != LCE_OK)
        return r;
    if (!(v->px_per_m > 0) || !isfinite(v->x_min) || !isfinite(v->y_max))
        return lce_diag_set(d, LCE_ERR_RANGE, "image: bad view (scale %g)",
                            v->px_per_m);
    npix = (long)v->w * v->h;
    memset(rgb, 255, 3 * (size_t)npix);
    for (p = 0; p < npix; p++)
        png_zbuf[p] = -FLT_MAX;
    for (t = 0; t < n_tets; t++) {
        double u[4], vv[4], zz[4];
        int k, f;
        for (k = 0; k < 4; k++) {
            int32_t a = tet[4 * t + k];
            if (a < 0 || a >= n_nodes)
                return lce_diag_set(d, LCE_ERR_RANGE,
                                    "image: tet %ld node %ld out of range",
                                    (long)t, (long)a);
            u[k] = ((double)x[a] - v->x_min) * v->px_per_m;
            vv[k] = (v->y_max - (double)y[a]) * v->px_per_m;
            zz[k] = (double)z[a];
            if (!isfinite(u[k]) || !isfinite(vv[k]) || !isfinite(zz[k]))
                return lce_diag_set(d, LCE_ERR_RANGE,
                                    "image: node %ld not finite", (long)a);
        }
        for (f = 0; f < 4; f++) {
            double fu[3], fv[3], fz[3];
            for (k = 0; k < 3; k++) {
                fu[k] = u[face[f][k]];
                fv[k] = vv[face[f][k]];
                fz[k] = zz[face[f][k]];
            }
            raster_tri(rgb, v, fu, fv, fz, tet_rgb + 3 * (size_t)t);
        }
    }
    return LCE_OK;
}

int lce_png_world_box(const lce_world *w, double box[4], lce_diag *d)
{
    double x0, x1, y0, y1;
    int32_t i;
    if (w->n_nodes <= 0)
        return lce_diag_set(d, LCE_ERR_RANGE, "image: world has no nodes");
    x0 = x1 = (double)w->x[0];
    y0 = y1 = (double)w->y[0];
    for (i = 1; i < w->n_nodes; i++) {
        double xi = (double)w->x[i], yi = (double)w->y[i];
        if (xi < x0) x0 = xi;
        if (xi > x1) x1 = xi;
        if (yi < y0) y0 = yi;
        if (yi > y1) y1 = yi;
    }
    if (!(x1 > x0) || !(y1 >= y0) || !isfinite(x1 - x0) || !isfinite(y1 - y0))
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "image: degenerate or non-finite extent");
    box[0] = x0;
    box[1] = x1;
    box[2] = y0;
    box[3] = y1;
    return LCE_OK;
}

/* The view of w's deformed top at width_px columns; fit: shrink the scale
 * so that the image and extra_rows more (a legend) fit the buffer. */
static int view_fit(const lce_world *w, int width_px, int fit, int extra_rows,
                    lce_view *v, lce_diag *d)
{
    double box[4], x0, x1, y0, y1, s, hh;
    int r;
    if (width_px <= 2 * LCE_PNG_MARGIN)
        return lce_diag_set(d, LCE_ERR_RANGE, "image: width %d px too small",
                            width_px);
    r = lce_png_world_box(w, box, d);
    if (r != LCE_OK)
        return r;
    x0 = box[0];
    x1 = box[1];
    y0 = box[2];
    y1 = box[3];
    s = (width_px - 2 * LCE_PNG_MARGIN) / (x1 - x0);
    hh = ceil((y1 - y0) * s) + 2 * LCE_PNG_MARGIN;
    if (fit && (hh + extra_rows) * width_px > (double)LCE_MAX_IMAGE_PIXELS) {
        /* a body that grew taller during a run: a smaller scale, so the
         * image still fits (lce run checked the width at the start) */
        double hmax = floor((double)LCE_MAX_IMAGE_PIXELS / width_px) -
                      extra_rows;
        if (hmax > 2 * LCE_PNG_MARGIN + 1 && y1 > y0) {
            s = (hmax - 2 * LCE_PNG_MARGIN - 1) / (y1 - y0);
            hh = ceil((y1 - y0) * s) + 2 * LCE_PNG_MARGIN;
        }
    }
    if (hh > (double)LCE_MAX_IMAGE_PIXELS)
        hh = (double)LCE_MAX_IMAGE_PIXELS + 1;   /* caught by the check */
    v->w = width_px;
    v->h = (int)hh;
    v->px_per_m = s;
    v->x_min = x0 - LCE_PNG_MARGIN / s;
    /* Centre the body vertically (h was rounded up). */
    v->y_max = y1 + 0.5 * (v->h - (y1 - y0) * s) / s;
    return png_check_size(v->w, v->h + extra_rows, "polariser view", d);
}

int lce_png_view_fit(const lce_world *w, int width_px, lce_view *v,
                     lce_diag *d)
{
    return view_fit(w, width_px, 0, 0, v, d);
}

/* The in-plane angle of n from the in-plane direction of n0, wrapped to
 * (-pi/2, pi/2] (n and -n are the same director), and the in-plane part
 * of n, (n_x^2 + n_y^2) / |n|^2, in *weight (0 for n along z or n = 0;
 * then the angle is 0).  n0 along z has no in-plane direction: angles are
 * then taken from x. */
double lce_rotation_angle(const double n[3], const double n0[3],
                          double *weight)
{
    const double pi = LCE_PI;
    double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    double pp = n[0] * n[0] + n[1] * n[1];
    double a0 = n0[0] * n0[0] + n0[1] * n0[1] > 0 ? atan2(n0[1], n0[0]) : 0;
    double a;
    *weight = nn > 0 ? pp / nn : 0;
    if (!(pp > 0) || !(*weight > 0)) {
        *weight = 0;
        return 0;
    }
    a = atan2(n[1], n[0]) - a0;   /* in (-2 pi, 2 pi) */
    a = a - pi * floor(a / pi);   /* [0, pi) */
    return a > 0.5 * pi ? a - pi : a;
}

void lce_rotation_colour(double dphi, double weight, unsigned char rgb[3])
{
    static const double pos[3] = {LCE_ROT_POS_R, LCE_ROT_POS_G,
                                  LCE_ROT_POS_B};
    static const double neg[3] = {LCE_ROT_NEG_R, LCE_ROT_NEG_G,
                                  LCE_ROT_NEG_B};
    const double *hue = dphi >= 0 ? pos : neg;
    double b = fabs(sin(dphi)) * weight;
    int k;
    if (!(b > 0))
        b = 0;   /* also NaN */
    if (b > 1)
        b = 1;
    for (k = 0; k < 3; k++)
        rgb[k] = (unsigned char)floor(LCE_ROT_ZERO + b * (hue[k] -
                                                          LCE_ROT_ZERO) + 0.5);
}

/* Colours every tet of w (mode 0: crossed polarisers, 1: signed rotation)
 * and renders the deformed top into png_rgb at width_px columns, leaving
 * extra_rows rows below it (white) for a legend.  *v gets the view. */
static int top_render(const char *path, const lce_world *w, int width_px,
                      int mode, int extra_rows, lce_view *v, lce_diag *d)
{
    int32_t t;
    int r;
    if (w->mesh == NULL || w->n_tets <= 0 || w->n_tets > LCE_MAX_TETS)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: world has no tets", path);
    r = view_fit(w, width_px, 1, extra_rows, v, d);
    if (r != LCE_OK) {
        char why[sizeof d->msg];
        memcpy(why, d != NULL ? d->msg : "", d != NULL ? sizeof why : 1);
        why[sizeof why - 1] = '\0';
        return lce_diag_set(d, r, "%s: %s", path, why);
    }
    for (t = 0; t < w->n_tets; t++) {
        lce_tet_fields tf;
        unsigned char *c = png_tetrgb + 3 * (size_t)t;
        lce_world_tet_fields(w, t, &tf);
        if (mode == 0) {
            lce_polariser_colour_i(lce_polariser_intensity(tf.n_lab), c);
        } else {
            double wt, a = lce_rotation_angle(tf.n_lab, w->n0, &wt);
            lce_rotation_colour(a, wt, c);
        }
    }
    r = lce_png_render_top(png_rgb, v, w->x, w->y, w->z, w->n_nodes,
                           &w->mesh->tet[0][0], w->n_tets, png_tetrgb, d);
    if (r == LCE_OK)
        memset(png_rgb + 3 * (size_t)v->w * (size_t)v->h, 255,
               3 * (size_t)v->w * (size_t)extra_rows);
    return r;
}

int lce_png_write_polariser(const char *path, const lce_world *w,
                            int width_px, lce_diag *d)
{
    lce_view v;
    int r = top_render(path, w, width_px, 0, 0, &v, d);
    if (r != LCE_OK)
        return r;
    return lce_png_write_rgb(path, png_rgb, v.w, v.h, d);
}

int lce_rotation_legend_rows(int width_px)
{
    return 34 * (width_px >= 480 ? 2 : 1);
}

/* The legend of the rotation image in rows y0.. of png_rgb (w columns):
 * a caption, a colour bar from -90 to +90 degrees at full in-plane
 * weight and its tick labels. */
static void rotation_legend(int w, int y0)
{
    static const unsigned char ink[3] = {0, 0, 0};
    static const char *const ticks[5] = {"-90", "-45", "0", "+45", "+90"};
    const char *cap = "director rotation from n0, deg";
    int sc = w >= 480 ? 2 : 1, pad = 3 * sc, x0 = w / 6, x1 = w - w / 6;
    int yb = y0 + pad + LCE_FONT_ROWS * sc + pad, i, j, k;
    lce_font_draw(png_rgb, w, y0 + lce_rotation_legend_rows(w), 3,
                  (w - lce_font_width(cap, sc)) / 2, y0 + pad, sc, cap, ink);
    for (i = x0; i < x1; i++) {
        unsigned char c[3];
        /* pixel centre i + 0.5 mapped to [-90, 90] degrees */
        double a = LCE_PI * ((i + 0.5 - x0) / (x1 - x0) - 0.5);
        lce_rotation_colour(a, 1.0, c);
        for (j = yb; j < yb + 8 * sc; j++)
            memcpy(png_rgb + 3 * ((size_t)j * (size_t)w + (size_t)i), c, 3);
    }
    for (k = 0; k < 5; k++) {
        int xc = x0 + (x1 - x0) * k / 4;
        lce_font_draw(png_rgb, w, y0 + lce_rotation_legend_rows(w), 3,
                      xc - lce_font_width(ticks[k], sc) / 2,
                      yb + 8 * sc + pad, sc, ticks[k], ink);
    }
}

int lce_png_write_rotation(const char *path, const lce_world *w,
                           int width_px, lce_diag *d)
{
    lce_view v;
    int extra = lce_rotation_legend_rows(width_px);
    int r = top_render(path, w, width_px, 1, extra, &v, d);
    if (r != LCE_OK)
        return r;
    rotation_legend(v.w, v.h);
    return lce_png_write_rgb(path, png_rgb, v.w, v.h + extra, d);
}
