/*
 * out_figure.c -- figures of labelled panels assembled from lce's own PNGs
 * (include/lce/figure.h: the reader's subset and the layout).
 *
 * The reader streams the file through one 64 KiB buffer: chunk headers and
 * CRCs (W3C PNG spec, 2nd ed., sec. 5.3), the zlib header and Adler-32
 * (RFC 1950), stored deflate blocks (RFC 1951 sec. 3.2.4: a header byte
 * with BTYPE 00, LEN, NLEN = ~LEN, LEN bytes), and the raw rows (filter
 * byte 0, then 3 w bytes).  Each raw byte goes straight to its place in
 * the destination (the figure, subsampled by k), so no source image is
 * held.
 *
 * Static buffers (compile-time sizes, not reentrant):
 *   rd_buf   the file reader's buffer, 64 KiB;
 *   fig_rgb  the figure, 3 * LCE_MAX_IMAGE_PIXELS bytes.
 */
#include "lce/figure.h"
#include "lce/font.h"
#include "lce/output.h"

#include <errno.h>
#include <string.h>

static unsigned char rd_buf[65536];
static unsigned char fig_rgb[3 * (size_t)LCE_MAX_IMAGE_PIXELS];

/* One PNG being read, and where its pixels go. */
typedef struct png_in {
    FILE *f;
    const char *path;
    size_t pos, n;           /* rd_buf[pos..n) not yet used */
    int w, h;
    /* the current chunk: its type, bytes left, running CRC */
    char type[5];
    uint32_t left, crc;
    /* destination: pixel (x, y) of the image goes to pixel
     * (ox + x / k, oy + y / k) of dst (dw pixels a row) when k divides x
     * and y; dst NULL: nowhere (the size pass) */
    unsigned char *dst;
    int dw, ox, oy, k;
    /* raw-stream position: row, byte within the row (0 = filter byte) */
    long row, col;
} png_in;

static uint32_t get_be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 |
           (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

/* The next n bytes of the file into b; -1 at its end or on an error. */
static int rd_bytes(png_in *s, unsigned char *b, size_t n)
{
    while (n > 0) {
        size_t k;
        if (s->pos == s->n) {
            s->n = fread(rd_buf, 1, sizeof rd_buf, s->f);
            s->pos = 0;
            if (s->n == 0)
                return -1;
        }
        k = s->n - s->pos < n ? s->n - s->pos : n;
        memcpy(b, rd_buf + s->pos, k);
        s->pos += k;
        b += k;
        n -= k;
    }
    return 0;
}

static int cut(png_in *s, lce_diag *d)
{
    if (ferror(s->f))
        return lce_diag_set(d, LCE_ERR_IO, "%s: read error", s->path);
    return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: cut short (ends inside "
                        "chunk %s)", s->path, s->type);
}

/* Reads the next chunk's length and type; its data follow. */
static int chunk_begin(png_in *s, lce_diag *d)
{
    unsigned char b[8];
    int k;
    if (rd_bytes(s, b, 8) != 0)
        return cut(s, d);
    s->left = get_be32(b);
    memcpy(s->type, b + 4, 4);
    s->type[4] = '\0';
    for (k = 0; k < 4; k++)
        if (!((s->type[k] >= 'A' && s->type[k] <= 'Z') ||
              (s->type[k] >= 'a' && s->type[k] <= 'z')))
            return lce_diag_set(d, LCE_ERR_FORMAT, "%s: bad chunk type "
                                "(not 4 letters)", s->path);
    if (s->left > 0x7FFFFFFFu)
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: chunk %s: length over "
                            "2^31 - 1", s->path, s->type);
    s->crc = lce_crc32(0, b + 4, 4);
    return LCE_OK;
}

/* n data bytes of the current chunk (n <= s->left), CRC updated. */
static int chunk_data(png_in *s, unsigned char *b, size_t n, lce_diag *d)
{
    if (rd_bytes(s, b, n) != 0)
        return cut(s, d);
    s->crc = lce_crc32(s->crc, b, n);
    s->left -= (uint32_t)n;
    return LCE_OK;
}

/* The rest of the chunk's data skipped, then its CRC checked. */
static int chunk_end(png_in *s, lce_diag *d)
{
    unsigned char b[256];
    while (s->left > 0) {
        size_t k = s->left < sizeof b ? s->left : sizeof b;
        int r = chunk_data(s, b, k, d);
        if (r != LCE_OK)
            return r;
    }
    if (rd_bytes(s, b, 4) != 0)
        return cut(s, d);
    if (get_be32(b) != s->crc)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: chunk %s: CRC "
                            "mismatch", s->path, s->type);
    return LCE_OK;
}

/* The next byte of the zlib stream, across IDAT chunks. */
static int z_byte(png_in *s, unsigned char *b, lce_diag *d)
{
    while (s->left == 0) {
        int r = chunk_end(s, d);
        if (r == LCE_OK)
            r = chunk_begin(s, d);
        if (r != LCE_OK)
            return r;
        if (strcmp(s->type, "IDAT") != 0)
            return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: image data end "
                                "before the zlib stream does (chunk %s "
                                "follows)", s->path, s->type);
    }
    return chunk_data(s, b, 1, d);
}

/* One byte of the raw (filtered) image stream to its place. */
static int raw_byte(png_in *s, unsigned char b, lce_diag *d)
{
    const long row_bytes = 1 + 3L * s->w;
    if (s->row >= s->h)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: more image data than "
                            "%d x %d pixels", s->path, s->w, s->h);
    if (s->col == 0) {
        if (b != 0)
            return lce_diag_set(d, LCE_ERR_FORMAT, "%s: row %ld has filter "
                                "type %d (lce reads filter 0, the one it "
                                "writes)", s->path, s->row, (int)b);
    } else if (s->dst != NULL) {
        long x = (s->col - 1) / 3;
        if (s->row % s->k == 0 && x % s->k == 0) {
            size_t p = (size_t)(s->oy + s->row / s->k) * (size_t)s->dw +
                       (size_t)(s->ox + x / s->k);
            s->dst[3 * p + (size_t)((s->col - 1) % 3)] = b;
        }
    }
    if (++s->col == row_bytes) {
        s->col = 0;
        s->row++;
    }
    return LCE_OK;
}

/* The zlib stream of the IDAT chunks (the first begun): stored blocks
 * only, Adler-32 (RFC 1950 sec. 8.2) checked, exactly h rows. */
static int png_zlib(png_in *s, lce_diag *d)
{
    unsigned char b[4], hdr;
    uint32_t s1 = 1, s2 = 0, len, i;
    int r, k;
    for (k = 0; k < 2; k++)
        if ((r = z_byte(s, b + k, d)) != LCE_OK)
            return r;
    if ((b[0] & 0x0F) != 8 || (b[0] * 256 + b[1]) % 31 != 0 || (b[1] & 0x20))
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: bad zlib header", s->path);
    do {
        if ((r = z_byte(s, &hdr, d)) != LCE_OK)
            return r;
        if ((hdr & 6) != 0)
            return lce_diag_set(d, LCE_ERR_FORMAT, "%s: compressed deflate "
                                "block (lce reads the stored blocks it "
                                "writes, not other programs' PNGs)", s->path);
        for (k = 0; k < 4; k++)
            if ((r = z_byte(s, b + k, d)) != LCE_OK)
                return r;
        len = (uint32_t)b[0] | (uint32_t)b[1] << 8;
        if ((((uint32_t)b[2] | (uint32_t)b[3] << 8) ^ len) != 0xFFFFu)
            return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: stored block: NLEN "
                                "is not the complement of LEN", s->path);
        for (i = 0; i < len; i++) {
            unsigned char c;
            if ((r = z_byte(s, &c, d)) != LCE_OK ||
                (r = raw_byte(s, c, d)) != LCE_OK)
                return r;
            s1 = (s1 + c) % 65521u;
            s2 = (s2 + s1) % 65521u;
        }
    } while (!(hdr & 1));
    for (k = 0; k < 4; k++)
        if ((r = z_byte(s, b + k, d)) != LCE_OK)
            return r;
    if (get_be32(b) != ((s2 << 16) | s1))
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: Adler-32 mismatch (image "
                            "data damaged)", s->path);
    if (s->row != s->h)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: image data hold %ld of "
                            "its %d rows", s->path, s->row, s->h);
    if (s->left != 0)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: bytes after the zlib "
                            "stream", s->path);
    return chunk_end(s, d);
}

/* Opens path and reads the signature and IHDR into s.  1 if done, 0 if
 * there is no file (only when missing_ok), else an error. */
static int png_open(png_in *s, const char *path, int missing_ok,
                    lce_diag *d)
{
    static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    unsigned char b[13];
    int r;
    memset(s, 0, sizeof *s);
    s->path = path;
    s->k = 1;
    memcpy(s->type, "none", 5);
    errno = 0;
    s->f = fopen(path, "rb");
    if (s->f == NULL) {
        if (missing_ok && (errno == ENOENT || errno == ENOTDIR))
            return 0;
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open (%s)", path,
                            strerror(errno));
    }
    if (rd_bytes(s, b, 8) != 0 || memcmp(b, sig, 8) != 0)
        r = lce_diag_set(d, LCE_ERR_FORMAT, "%s: not a PNG (no PNG "
                         "signature)", path);
    else
        r = chunk_begin(s, d);
    if (r == LCE_OK && (strcmp(s->type, "IHDR") != 0 || s->left != 13))
        r = lce_diag_set(d, LCE_ERR_FORMAT, "%s: not a PNG (first chunk "
                         "is not a 13-byte IHDR)", path);
    if (r == LCE_OK)
        r = chunk_data(s, b, 13, d);
    if (r == LCE_OK)
        r = chunk_end(s, d);
    if (r == LCE_OK) {
        uint32_t w = get_be32(b), h = get_be32(b + 4);
        if (w == 0 || h == 0 || w > 0x7FFFFFFFu || h > 0x7FFFFFFFu)
            r = lce_diag_set(d, LCE_ERR_FORMAT, "%s: bad image size %lu x "
                             "%lu", path, (unsigned long)w, (unsigned long)h);
        else if (b[8] != 8 || b[9] != 2 || b[10] != 0 || b[11] != 0 ||
                 b[12] != 0)
            r = lce_diag_set(d, LCE_ERR_FORMAT, "%s: bit depth %d, colour "
                             "type %d, interlace %d: lce reads 8-bit RGB "
                             "(type 2), not interlaced", path, (int)b[8],
                             (int)b[9], (int)b[12]);
        else if ((double)w * (double)h > (double)LCE_MAX_IMAGE_PIXELS)
            r = lce_diag_set(d, LCE_ERR_CAPACITY, "%s: image %lu x %lu "
                             "exceeds LCE_MAX_IMAGE_PIXELS (%ld; rebuild "
                             "with a larger one)", path, (unsigned long)w,
                             (unsigned long)h, (long)LCE_MAX_IMAGE_PIXELS);
        s->w = (int)w;
        s->h = (int)h;
    }
    if (r != LCE_OK) {
        fclose(s->f);
        return r;
    }
    return 1;
}

/* After png_open: the chunks up to IEND, the pixels to s's destination. */
static int png_pixels(png_in *s, lce_diag *d)
{
    int r, seen_idat = 0;
    for (;;) {
        r = chunk_begin(s, d);
        if (r != LCE_OK)
            break;
        if (strcmp(s->type, "IEND") == 0) {
            r = chunk_end(s, d);
            if (r == LCE_OK && !seen_idat)
                r = lce_diag_set(d, LCE_ERR_CORRUPT, "%s: no image data "
                                 "(IDAT)", s->path);
            break;
        }
        if (strcmp(s->type, "IDAT") == 0) {
            if (seen_idat) {
                r = lce_diag_set(d, LCE_ERR_CORRUPT, "%s: IDAT chunks not "
                                 "consecutive", s->path);
                break;
            }
            seen_idat = 1;
            r = png_zlib(s, d);
        } else if ((s->type[0] & 0x20) || strcmp(s->type, "PLTE") == 0) {
            r = chunk_end(s, d);   /* ancillary, or a suggested palette */
        } else {
            r = lce_diag_set(d, LCE_ERR_FORMAT, "%s: unknown critical chunk "
                             "%s", s->path, s->type);
        }
        if (r != LCE_OK)
            break;
    }
    fclose(s->f);
    return r;
}

int lce_png_read_size(const char *path, int *w, int *h, lce_diag *d)
{
    png_in s;
    int r = png_open(&s, path, 1, d);
    if (r != 1)
        return r;
    fclose(s.f);
    *w = s.w;
    *h = s.h;
    return 1;
}

int lce_png_check(const char *path, lce_diag *d)
{
    png_in s;
    int r = png_open(&s, path, 1, d);
    if (r != 1)
        return r;
    r = png_pixels(&s, d);   /* s.dst = NULL: checked, kept nowhere */
    return r == LCE_OK ? 1 : r;
}

int lce_png_read_rgb(const char *path, unsigned char *rgb, size_t cap,
                     int *w, int *h, lce_diag *d)
{
    png_in s;
    int r = png_open(&s, path, 0, d);
    if (r != 1)
        return r;
    if (3 * (size_t)s.w * (size_t)s.h > cap) {
        fclose(s.f);
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: image %d x %d does "
                            "not fit the %lu bytes given", path, s.w, s.h,
                            (unsigned long)cap);
    }
    s.dst = rgb;
    s.dw = s.w;
    r = png_pixels(&s, d);
    if (r == LCE_OK) {
        *w = s.w;
        *h = s.h;
    }
    return r;
}

/* ---------------------------------------------------------------------- */
/* The figure */

/* The grid for subsampling k (figure.h's layout): the image area of a
 * cell, the figure size; in[] the panels' sizes (0 x 0 missing). */
typedef struct fig_layout {
    int k, cw, ch, rows, title_band, label_band, W, H;
} fig_layout;

static void layout_make(fig_layout *L, int k, const int *iw, const int *ih,
                        const int *tw, int n, int cols, int title_w,
                        int any_missing)
{
    const int s = LCE_FIGURE_FONT, G = LCE_FIGURE_GAP;
    int i;
    L->k = k;
    L->cw = L->ch = 0;
    for (i = 0; i < n; i++) {
        int w = (iw[i] + k - 1) / k, h = (ih[i] + k - 1) / k;
        if (w > L->cw) L->cw = w;
        if (h > L->ch) L->ch = h;
        if (tw[i] > L->cw) L->cw = tw[i];
    }
    if (any_missing) {
        int nw = lce_font_width("no image", s) + 2;
        if (nw > L->cw) L->cw = nw;
        if (LCE_FONT_ROWS * s + 2 > L->ch) L->ch = LCE_FONT_ROWS * s + 2;
    }
    L->rows = (n + cols - 1) / cols;
    L->title_band = LCE_FONT_ROWS * s + 2 * G;
    L->label_band = LCE_FONT_ROWS * s + G;
    L->W = G + cols * (L->cw + G);
    if (title_w + 2 * G > L->W)
        L->W = title_w + 2 * G;
    L->H = L->title_band + L->rows * (L->label_band + L->ch + G);
}

/* text cut to LCE_FIGURE_TEXT - 1 bytes into b. */
static const char *fig_text(char *b, const char *text)
{
    snprintf(b, LCE_FIGURE_TEXT, "%s", text != NULL ? text : "");
    return b;
}

int lce_figure_write(const char *path, const char *title,
                     const lce_figure_panel *p, int n, int cols,
                     lce_figure_info *info, lce_diag *d)
{
    static const unsigned char ink[3] = {0, 0, 0};
    const int s = LCE_FIGURE_FONT, G = LCE_FIGURE_GAP;
    int iw[LCE_FIGURE_MAX_PANELS], ih[LCE_FIGURE_MAX_PANELS];
    int tw[LCE_FIGURE_MAX_PANELS], have = 0, missing = 0, i, r, kmax = 1;
    char t[LCE_FIGURE_TEXT];
    fig_layout L;
    lce_figure_info local;
    lce_figure_info *fi = info != NULL ? info : &local;
    if (n < 1 || n > LCE_FIGURE_MAX_PANELS)
        return lce_diag_set(d, n < 1 ? LCE_ERR_RANGE : LCE_ERR_CAPACITY,
                            "%s: %d panels (1 to LCE_FIGURE_MAX_PANELS = %d;"
                            " rebuild with a larger one)", path, n,
                            LCE_FIGURE_MAX_PANELS);
    if (cols < 1 || cols > n)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: %d columns for %d "
                            "panels", path, cols, n);
    memset(fi, 0, sizeof *fi);
    for (i = 0; i < n; i++) {
        r = p[i].path != NULL ? lce_png_read_size(p[i].path, &iw[i], &ih[i],
                                                  d) : 0;
        if (r < 0)
            return r;
        if (r == 0) {
            iw[i] = ih[i] = 0;
            fi->missing[i] = 1;
            missing++;
        } else {
            have++;
            if (iw[i] > kmax) kmax = iw[i];
            if (ih[i] > kmax) kmax = ih[i];
        }
        tw[i] = lce_font_width(fig_text(t, p[i].label), s);
    }
    if (have == 0)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: none of the %d panels' "
                            "images is there", path, n);
    /* the smallest subsampling that fits; k = kmax makes every image one
     * pixel, so only the text can be too large */
    for (i = 1; i <= kmax; i++) {
        layout_make(&L, i, iw, ih, tw, n, cols,
                    lce_font_width(fig_text(t, title), s), missing > 0);
        if ((double)L.W * L.H <= (double)LCE_MAX_IMAGE_PIXELS)
            break;
    }
    if (i > kmax)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: %d panels do not fit "
                            "LCE_MAX_IMAGE_PIXELS (%ld) at any subsampling "
                            "(rebuild with a larger one)", path, n,
                            (long)LCE_MAX_IMAGE_PIXELS);
    memset(fig_rgb, 255, 3 * (size_t)L.W * (size_t)L.H);
    lce_font_draw(fig_rgb, L.W, L.H, 3, G, G, s, fig_text(t, title), ink);
    for (i = 0; i < n; i++) {
        int cx = G + (i % cols) * (L.cw + G);
        int cy = L.title_band + (i / cols) * (L.label_band + L.ch + G);
        int ay = cy + L.label_band;
        fi->label_x[i] = cx;
        fi->label_y[i] = cy;
        lce_font_draw(fig_rgb, L.W, L.H, 3, cx, cy, s, fig_text(t, p[i].label),
                      ink);
        if (fi->missing[i]) {
            int y;
            for (y = ay; y < ay + L.ch; y++)
                memset(fig_rgb + 3 * ((size_t)y * (size_t)L.W + (size_t)cx),
                       LCE_FIGURE_BLANK, 3 * (size_t)L.cw);
            lce_font_draw(fig_rgb, L.W, L.H, 3,
                          cx + (L.cw - lce_font_width("no image", s)) / 2,
                          ay + (L.ch - LCE_FONT_ROWS * s) / 2, s, "no image",
                          ink);
            fi->img_x[i] = cx;
            fi->img_y[i] = ay;
            fi->img_w[i] = L.cw;
            fi->img_h[i] = L.ch;
        } else {
            png_in in;
            int w = (iw[i] + L.k - 1) / L.k, h = (ih[i] + L.k - 1) / L.k;
            r = png_open(&in, p[i].path, 0, d);
            if (r != 1)
                return r;
            if (in.w != iw[i] || in.h != ih[i]) {
                fclose(in.f);
                return lce_diag_set(d, LCE_ERR_IO, "%s: changed while the "
                                    "figure was made", p[i].path);
            }
            in.dst = fig_rgb;
            in.dw = L.W;
            in.k = L.k;
            in.ox = cx + (L.cw - w) / 2;
            in.oy = ay + (L.ch - h) / 2;
            r = png_pixels(&in, d);
            if (r != LCE_OK)
                return r;
            fi->img_x[i] = in.ox;
            fi->img_y[i] = in.oy;
            fi->img_w[i] = w;
            fi->img_h[i] = h;
        }
    }
    fi->w = L.W;
    fi->h = L.H;
    fi->k = L.k;
    fi->cell_w = L.cw;
    fi->cell_h = L.ch;
    fi->n_missing = missing;
    return lce_png_write_rgb(path, fig_rgb, L.W, L.H, d);
}
