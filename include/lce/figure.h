/*
 * figure.h -- figures assembled from the PNG images a run wrote: a grid
 * of panels, each labelled (the strain), under a title, as one PNG
 * (src/out_figure.c; `lce report` writes one per figure of the paper).
 *
 * The reader takes the PNGs lce writes (src/out_png.c): 8-bit RGB, not
 * interlaced, a zlib stream of stored deflate blocks, filter 0 on every
 * row; ancillary chunks are skipped.  Anything else (a compressed or
 * palette PNG from another program, a bad CRC or Adler-32, a cut file) is
 * refused with the file and what is wrong.  No decompressor: the pixels are
 * copied from the stream straight into the figure, so no image is held.
 *
 * Layout (pixels; s = LCE_FIGURE_FONT, the font scale; G = LCE_FIGURE_GAP):
 *   title band  at the top, 7 s + 2 G rows, the title at row G;
 *   cells       in rows of `cols`, left to right then top to bottom; each
 *               cell is a label band of 7 s + G rows (the label at its top,
 *               left-aligned with the image) over an image area of
 *               cw x ch, cw = max(max_i ceil(w_i / k), label widths),
 *               ch = max_i ceil(h_i / k) over the panels' images;
 *               G columns / rows between and around the cells;
 *   panel image pixel (i, j) = source pixel (k i, k j): subsampling by the
 *               integer k >= 1, the smallest with the figure within
 *               LCE_MAX_IMAGE_PIXELS; the image centred in its area
 *               (offsets rounded down); the rest of the figure white;
 *   a missing panel (no file): its area grey (LCE_FIGURE_BLANK) with
 *               "no image" at its centre, its label as the others.
 */
#ifndef LCE_FIGURE_H
#define LCE_FIGURE_H

#include "lce/lce.h"

/* Panels of one figure. */
#ifndef LCE_FIGURE_MAX_PANELS
#define LCE_FIGURE_MAX_PANELS 16
#endif

#define LCE_FIGURE_FONT 2      /* font scale of the title and labels */
#define LCE_FIGURE_GAP 8       /* pixels between and around the cells */
#define LCE_FIGURE_BLANK 208   /* grey level of a missing panel's area */
/* Longest title or label drawn, bytes (longer ones are cut). */
#define LCE_FIGURE_TEXT 96

/* One panel: the PNG file to show and its label. */
typedef struct lce_figure_panel {
    const char *path;    /* a PNG written by lce; not there: a blank panel */
    const char *label;   /* drawn above the image, e.g. "8.5%" */
} lce_figure_panel;

/* Where lce_figure_write put things (for the report and the tests). */
typedef struct lce_figure_info {
    int w, h;              /* figure size, pixels */
    int k;                 /* subsampling factor (1: pixel for pixel) */
    int cell_w, cell_h;    /* image area of a cell, pixels */
    int n_missing;         /* panels without a file */
    int missing[LCE_FIGURE_MAX_PANELS];   /* 1 for those panels */
    int img_x[LCE_FIGURE_MAX_PANELS];     /* top-left pixel of each panel's */
    int img_y[LCE_FIGURE_MAX_PANELS];     /* image (of its area if missing) */
    int img_w[LCE_FIGURE_MAX_PANELS];     /* its size after subsampling */
    int img_h[LCE_FIGURE_MAX_PANELS];     /* (the area's if missing) */
    int label_x[LCE_FIGURE_MAX_PANELS];   /* top-left pixel of each label */
    int label_y[LCE_FIGURE_MAX_PANELS];
} lce_figure_info;

/* Reads the size of the PNG at path (its IHDR, checked as the reader
 * checks it).  1 with *w, *h set; 0 if there is no such file; else an
 * error code (LCE_ERR_IO unreadable, LCE_ERR_FORMAT not a PNG lce reads,
 * LCE_ERR_CORRUPT bad CRC, LCE_ERR_CAPACITY over LCE_MAX_IMAGE_PIXELS). */
int lce_png_read_size(const char *path, int *w, int *h, lce_diag *d);

/* Reads the whole PNG at path, checking it as the reader does, and keeps
 * nothing: 1 if it is good, 0 if there is no such file, else the error
 * (so a caller can refuse a bad file before writing anything). */
int lce_png_check(const char *path, lce_diag *d);

/* Reads the PNG at path into rgb (3 w h bytes, row-major, top row first;
 * cap bytes available).  Errors as lce_png_read_size, and LCE_ERR_IO when
 * there is no file, LCE_ERR_CAPACITY when 3 w h > cap. */
int lce_png_read_rgb(const char *path, unsigned char *rgb, size_t cap,
                     int *w, int *h, lce_diag *d);

/* Writes the figure of n panels (1..LCE_FIGURE_MAX_PANELS) in rows of cols
 * to path (atomically, as every writer): the layout above.  LCE_ERR_RANGE
 * if no panel has a file (nothing to show) or n / cols are out of range;
 * the reader's errors for a panel's file; LCE_ERR_CAPACITY if even the
 * largest subsampling does not fit.  *info (may be NULL) gets the layout. */
int lce_figure_write(const char *path, const char *title,
                     const lce_figure_panel *p, int n, int cols,
                     lce_figure_info *info, lce_diag *d);

#endif
