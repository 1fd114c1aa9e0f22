/*
 * out_gif.c -- animated GIF89a (the GIF89a specification, CompuServe 1990:
 * sec. 18 logical screen descriptor, 19 global colour table, 20 image
 * descriptor, 22 table-based image data, 23 graphic control extension, 26
 * application extension, 27 trailer, appendix F variable-length-code LZW;
 * the NETSCAPE2.0 looping extension), and the movie of a run built on it.
 *
 * LZW (appendix F): codes 0..255 are the pixel values, 256 the clear code,
 * 257 end-of-information, 258.. the strings the encoder adds, one per code
 * it sends.  Codes are packed least significant bit first.  The code size
 * starts at 9 bits; it is the size the decoder reads with, so the encoder
 * follows the decoder's own rule: the decoder adds a string for every code
 * but the first after a clear, and widens the code when its next free
 * entry reaches 2^size (up to 12 bits).  When the encoder's table is full
 * (4096 entries) it sends a clear code and starts again.
 *
 * Static buffers (not reentrant): the LZW hash table (5003 entries, ~30 kB)
 * and the movie's frame buffer (3 * LCE_MAX_IMAGE_PIXELS bytes) with its
 * per-tet palette indices (3 * LCE_MAX_TETS bytes).
 */
#include "lce/gif.h"
#include "lce/font.h"

#include <math.h>
#include <string.h>

#define GIF_CLEAR 256
#define GIF_EOI 257
#define GIF_FIRST 258
#define GIF_TABLE 4096
#define GIF_HASH 5003   /* prime, > GIF_TABLE: open addressing stays short */

static int32_t gif_hkey[GIF_HASH];   /* (prefix << 8 | pixel) + 1; 0 free */
static int16_t gif_hcode[GIF_HASH];  /* the string's code */

/* The bit packer and sub-block buffer of one frame's image data. */
typedef struct gif_bits {
    FILE *f;
    uint32_t acc;       /* bits not yet in a byte, low bits first */
    int nacc;           /* how many */
    unsigned char blk[256];   /* blk[0] the sub-block's size */
    int nblk;           /* data bytes in blk */
    int err;
} gif_bits;

static void bits_flush(gif_bits *b)
{
    if (b->nblk == 0)
        return;
    b->blk[0] = (unsigned char)b->nblk;
    if (fwrite(b->blk, 1, (size_t)b->nblk + 1, b->f) != (size_t)b->nblk + 1)
        b->err = 1;
    b->nblk = 0;
}

static void bits_put(gif_bits *b, int code, int size)
{
    b->acc |= (uint32_t)code << b->nacc;
    b->nacc += size;
    while (b->nacc >= 8) {
        b->blk[1 + b->nblk++] = (unsigned char)(b->acc & 0xFFu);
        b->acc >>= 8;
        b->nacc -= 8;
        if (b->nblk == 255)
            bits_flush(b);
    }
}

/* The encoder's state: its table and its copy of the decoder's. */
typedef struct gif_lzw {
    gif_bits bits;
    int size;           /* code size the decoder reads the next code with */
    int next;           /* encoder's next free code */
    int dec_next;       /* decoder's next free code */
    int fresh;          /* the next code is the first after a clear */
} gif_lzw;

static void lzw_clear(gif_lzw *z)
{
    bits_put(&z->bits, GIF_CLEAR, z->size);
    memset(gif_hkey, 0, sizeof gif_hkey);
    z->size = 9;
    z->next = z->dec_next = GIF_FIRST;
    z->fresh = 1;
}

/* Sends a data code and applies to the code size what the decoder does on
 * reading it. */
static void lzw_send(gif_lzw *z, int code)
{
    bits_put(&z->bits, code, z->size);
    if (!z->fresh && z->dec_next < GIF_TABLE) {
        z->dec_next++;
        if (z->dec_next == 1 << z->size && z->size < 12)
            z->size++;
    }
    z->fresh = 0;
}

/* The hash slot of key: its own, or the free one where it would go. */
static int lzw_slot(int32_t key)
{
    int h = (int)(((uint32_t)key * 2654435761u) % GIF_HASH);
    while (gif_hkey[h] != 0 && gif_hkey[h] != key + 1)
        h = h + 1 < GIF_HASH ? h + 1 : 0;
    return h;
}

/* The LZW-coded image data of n pixels (min code size byte, sub-blocks,
 * terminator). */
static int lzw_write(FILE *f, const unsigned char *idx, long n)
{
    gif_lzw z;
    int prefix;
    long i;
    unsigned char zero = 0, mcs = 8;
    if (fwrite(&mcs, 1, 1, f) != 1)
        return -1;
    memset(&z, 0, sizeof z);
    z.bits.f = f;
    z.size = 9;
    lzw_clear(&z);
    prefix = idx[0];
    for (i = 1; i < n; i++) {
        int32_t key = (int32_t)prefix << 8 | idx[i];
        int h = lzw_slot(key);
        if (gif_hkey[h] != 0) {   /* prefix + pixel is a string: extend */
            prefix = gif_hcode[h];
            continue;
        }
        lzw_send(&z, prefix);
        if (z.next < GIF_TABLE) {
            gif_hkey[h] = key + 1;
            gif_hcode[h] = (int16_t)z.next++;
        } else {
            lzw_clear(&z);
        }
        prefix = idx[i];
    }
    lzw_send(&z, prefix);
    bits_put(&z.bits, GIF_EOI, z.size);
    if (z.bits.nacc > 0)
        bits_put(&z.bits, 0, 8 - z.bits.nacc);
    bits_flush(&z.bits);
    if (z.bits.err || fwrite(&zero, 1, 1, f) != 1)
        return -1;
    return 0;
}

static void put_le16(unsigned char *p, int v)
{
    p[0] = (unsigned char)(v & 0xFF);
    p[1] = (unsigned char)((v >> 8) & 0xFF);
}

int lce_gif_begin(lce_gif *g, const char *path, int w, int h,
                  const unsigned char palette[768], int delay_cs,
                  lce_diag *d)
{
    static const unsigned char loop[19] = {
        0x21, 0xFF, 0x0B, 'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.',
        '0', 0x03, 0x01, 0x00, 0x00, 0x00};   /* loop count 0: for ever */
    unsigned char lsd[13];
    size_t n;
    FILE *f;
    int bad;
    memset(g, 0, sizeof *g);
    if (path == NULL || path[0] == '\0')
        return lce_diag_set(d, LCE_ERR_RANGE, "(empty): output path is empty");
    n = strlen(path);
    if (n + 1 > sizeof g->path)
        return lce_diag_set(d, LCE_ERR_RANGE, "%.60s...: output path longer "
                            "than %u bytes", path,
                            (unsigned)(sizeof g->path - 1));
    if (w < 1 || h < 1 || w > 65535 || h > 65535)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: GIF size %d x %d outside "
                            "1..65535", path, w, h);
    if (delay_cs < 0 || delay_cs > 65535)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: frame delay %d outside "
                            "0..65535", path, delay_cs);
    memcpy(g->path, path, n + 1);
    memcpy(g->tmp, path, n);
    memcpy(g->tmp + n, ".tmp", 5);
    g->w = w;
    g->h = h;
    g->delay_cs = delay_cs;
    memcpy(lsd, "GIF89a", 6);
    put_le16(lsd + 6, w);
    put_le16(lsd + 8, h);
    lsd[10] = 0xF7;   /* global table, 8-bit colour resolution, 2^(7+1) */
    lsd[11] = LCE_MOVIE_WHITE;   /* background colour index */
    lsd[12] = 0;      /* no aspect ratio given */
    f = fopen(g->tmp, "wb");
    if (f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open for writing",
                            g->tmp);
    bad = fwrite(lsd, 1, 13, f) != 13 || fwrite(palette, 1, 768, f) != 768 ||
          fwrite(loop, 1, 19, f) != 19;
    if (fclose(f) != 0 || bad) {
        remove(g->tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed", g->tmp);
    }
    return LCE_OK;
}

int lce_gif_frame(lce_gif *g, const unsigned char *idx, lce_diag *d)
{
    unsigned char gce[8] = {0x21, 0xF9, 0x04, 0x04, 0, 0, 0, 0};
    unsigned char desc[10] = {0x2C, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    FILE *f = fopen(g->tmp, "ab");
    int bad;
    if (f == NULL) {
        remove(g->tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open for appending",
                            g->tmp);
    }
    /* GCE packed field 0x04: disposal method 1 (leave in place), no user
     * input, no transparency */
    put_le16(gce + 4, g->delay_cs);
    put_le16(desc + 5, g->w);
    put_le16(desc + 7, g->h);   /* packed 0: no local table, sequential */
    bad = fwrite(gce, 1, 8, f) != 8 || fwrite(desc, 1, 10, f) != 10 ||
          lzw_write(f, idx, (long)g->w * g->h) != 0;
    if (fclose(f) != 0 || bad) {
        remove(g->tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed", g->tmp);
    }
    g->n_frames++;
    return LCE_OK;
}

int lce_gif_finish(const char *path, lce_diag *d)
{
    lce_outfile o;
    if (snprintf(o.path, sizeof o.path, "%s", path) >= (int)sizeof o.path)
        return lce_diag_set(d, LCE_ERR_RANGE, "%.60s...: output path too "
                            "long", path);
    snprintf(o.tmp, sizeof o.tmp, "%s.tmp", path);
    o.f = fopen(o.tmp, "rb");
    if (o.f == NULL)
        return LCE_OK;   /* no movie begun (or it failed and was removed) */
    fclose(o.f);
    o.f = fopen(o.tmp, "ab");
    if (o.f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open for appending",
                            o.tmp);
    fputc(0x3B, o.f);   /* trailer; a failure shows in ferror */
    return lce_outfile_commit(&o, d);   /* close, rename (or remove) */
}

void lce_gif_abort(lce_gif *g)
{
    if (g->tmp[0] != '\0')
        remove(g->tmp);
}

/* ---------------------------------------------------------------------- */
/* The movie */

static unsigned char movie_buf[3 * (size_t)LCE_MAX_IMAGE_PIXELS];
static unsigned char movie_tet[3 * (size_t)LCE_MAX_TETS];

void lce_movie_palette(unsigned char palette[768])
{
    int k;
    for (k = 0; k < 256; k++) {
        unsigned char *c = palette + 3 * k;
        if (k < LCE_MOVIE_LEVELS)
            lce_polariser_colour_i((double)k / (LCE_MOVIE_LEVELS - 1), c);
        else if (k == LCE_MOVIE_INK)
            c[0] = c[1] = c[2] = 0;
        else
            c[0] = c[1] = c[2] = 255;
    }
}

void lce_movie_label(char *b, size_t n, double strain)
{
    snprintf(b, n, "strain %.2f %%", 100 * strain);
}

double lce_movie_next_strain(const lce_movie *m)
{
    if (m->next >= m->frames)
        return HUGE_VAL;
    if (m->frames == 1)
        return m->strain_end;
    return m->strain_end * m->next / (m->frames - 1);
}

int lce_movie_begin(lce_movie *m, const char *path, const lce_world *w,
                    int frames, double strain_end, int width_px,
                    lce_diag *d)
{
    unsigned char pal[768];
    double box[4], g = 1 + strain_end, cx, cy, hx, hy, s, hh;
    double strain = lce_world_strain(w);
    memset(m, 0, sizeof *m);
    if (frames < 1 || !(strain_end > 0))
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: movie of %d frames to "
                            "strain %g", path, frames, strain_end);
    if (w->n_nodes <= 0 || w->mesh == NULL || w->n_tets <= 0)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: world has no tets", path);
    if (width_px <= 2 * LCE_PNG_MARGIN)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: width %d px too small",
                            path, width_px);
    if (lce_png_world_box(w, box, d) != LCE_OK)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: degenerate or non-finite "
                            "extent", path);
    cx = 0.5 * (box[0] + box[1]);
    cy = 0.5 * (box[2] + box[3]);
    hx = 0.5 * (box[1] - box[0]) * g;
    hy = 0.5 * (box[3] - box[2]) * g;
    m->scale = width_px >= 480 ? 2 : 1;
    m->label_rows = (LCE_FONT_ROWS + 6) * m->scale;
    s = (width_px - 2 * LCE_PNG_MARGIN) / (2 * hx);
    hh = ceil(2 * hy * s) + 2 * LCE_PNG_MARGIN + m->label_rows;
    if (hh * width_px > (double)LCE_MAX_IMAGE_PIXELS || hh > 65535)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: movie frames of %d x "
                            "%.0f pixels exceed LCE_MAX_IMAGE_PIXELS (%ld): "
                            "lower png_width (or rebuild with make "
                            "EXTRA_CFLAGS=-DLCE_MAX_IMAGE_PIXELS=N)", path,
                            width_px, hh, (long)LCE_MAX_IMAGE_PIXELS);
    m->view.w = width_px;
    m->view.h = (int)hh;
    m->view.px_per_m = s;
    m->view.x_min = cx - hx - LCE_PNG_MARGIN / s;
    /* the body's box centred in the rows below the label */
    m->view.y_max = cy + (0.5 * (hh - m->label_rows) + m->label_rows) / s;
    m->frames = frames;
    m->strain_end = strain_end;
    /* a restart: the frames before its strain are not in this run */
    while (m->next < frames &&
           lce_movie_next_strain(m) < strain - 1e-9 * strain_end)
        m->next++;
    lce_movie_palette(pal);
    {
        int delay = 800 / frames;
        delay = delay < 4 ? 4 : delay > 50 ? 50 : delay;
        return lce_gif_begin(&m->gif, path, m->view.w, m->view.h, pal, delay,
                             d);
    }
}

int lce_movie_frame(lce_movie *m, const lce_world *w, double strain,
                    lce_diag *d)
{
    static const unsigned char ink = LCE_MOVIE_INK;
    char label[48];
    long p, npix = (long)m->view.w * m->view.h;
    int32_t t;
    int rc;
    if (w->n_tets > LCE_MAX_TETS || w->n_tets <= 0)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: world has no tets",
                            m->gif.path);
    /* each tet's colour is its palette index three times: the rasteriser
     * copies 3-byte colours, and byte 0 of every pixel is then the index
     * (background 255 = LCE_MOVIE_WHITE) */
    for (t = 0; t < w->n_tets; t++) {
        lce_tet_fields tf;
        double I;
        lce_world_tet_fields(w, t, &tf);
        I = lce_polariser_intensity(tf.n_lab);
        I = I > 0 ? (I < 1 ? I : 1) : 0;
        memset(movie_tet + 3 * (size_t)t,
               (int)floor(I * (LCE_MOVIE_LEVELS - 1) + 0.5), 3);
    }
    rc = lce_png_render_top(movie_buf, &m->view, w->x, w->y, w->z,
                            w->n_nodes, &w->mesh->tet[0][0], w->n_tets,
                            movie_tet, d);
    if (rc != LCE_OK) {
        lce_gif_abort(&m->gif);
        return rc;
    }
    for (p = 0; p < npix; p++)   /* in place: p <= 3 p */
        movie_buf[p] = movie_buf[3 * p];
    memset(movie_buf, LCE_MOVIE_WHITE,
           (size_t)m->view.w * (size_t)m->label_rows);
    lce_movie_label(label, sizeof label, strain);
    lce_font_draw(movie_buf, m->view.w, m->label_rows, 1, 3 * m->scale,
                  3 * m->scale, m->scale, label, &ink);
    rc = lce_gif_frame(&m->gif, movie_buf, d);
    if (rc == LCE_OK)
        m->next++;
    return rc;
}
