/*
 * gif.h -- animated GIF89a written frame by frame (LZW, libc only, no
 * heap), and the movie of a run: the crossed-polariser view of the film at
 * a chosen number of strains, each frame labelled with its strain.
 *
 * The file is built in "PATH.tmp", one frame appended at a time (the file
 * is closed between frames, so a run holds no stream open across its loop),
 * and renamed to PATH by lce_gif_finish once the trailer is written: a
 * reader of PATH sees a complete movie or none.
 */
#ifndef LCE_GIF_H
#define LCE_GIF_H

#include "lce/output.h"

/* A GIF being written.  All frames fill the whole logical screen and use
 * the one 256-entry global colour table. */
typedef struct lce_gif {
    char path[480];     /* final name */
    char tmp[488];      /* name while being written */
    int w, h;           /* logical screen = every frame, pixels */
    int delay_cs;       /* display time of each frame, 1/100 s */
    int n_frames;       /* frames appended so far */
} lce_gif;

/* Starts PATH.tmp: header "GIF89a", logical screen descriptor (w x h,
 * global colour table of 256 entries, background index 255), the table
 * (palette: 256 RGB triples) and the NETSCAPE2.0 application extension
 * (loop forever).  w, h in [1, 65535]; delay_cs in [0, 65535]. */
int lce_gif_begin(lce_gif *g, const char *path, int w, int h,
                  const unsigned char palette[768], int delay_cs,
                  lce_diag *d);
/* Appends one frame of g->w * g->h palette indices (row-major, top row
 * first): graphic control extension (disposal 1, the delay), image
 * descriptor at (0, 0), LZW data (minimum code size 8, variable codes of
 * 9 to 12 bits, a clear code first and whenever the 4096-entry table is
 * full, end-of-information last) in sub-blocks of at most 255 bytes.
 * On failure PATH.tmp is removed. */
int lce_gif_frame(lce_gif *g, const unsigned char *idx, lce_diag *d);
/* Ends the GIF whose frames are in PATH.tmp: appends the trailer (0x3B)
 * and renames it to PATH.  Needs no lce_gif: a run that stops early ends
 * its movie from the name alone.  No PATH.tmp: nothing to do, LCE_OK. */
int lce_gif_finish(const char *path, lce_diag *d);
/* Removes PATH.tmp. */
void lce_gif_abort(lce_gif *g);

/* --- The movie of a run (scene key movie_frames) --- */

/* Palette of the movie: indices 0..LCE_MOVIE_LEVELS-1 are the polariser
 * colours at intensity I = k / (LCE_MOVIE_LEVELS - 1) (the blend of
 * lce_polariser_colour_i, rounded as there), LCE_MOVIE_INK is black (the
 * label), every index above it white (255 the background). */
#define LCE_MOVIE_LEVELS 252
#define LCE_MOVIE_INK 252
#define LCE_MOVIE_WHITE 255

typedef struct lce_movie {
    lce_gif gif;
    lce_view view;      /* one view for every frame (the body moves in it) */
    int label_rows;     /* rows above the body for the strain label */
    int scale;          /* label font scale */
    int frames;         /* frames wanted */
    int next;           /* index of the next frame to write */
    double strain_end;  /* strain of the last frame (no unit) */
} lce_movie;

/* Starts the movie of w's run at path: frames frames (>= 1) at the strains
 * k * strain_end / (frames - 1) (one frame: at strain_end), width_px
 * columns.  The view is fixed: the body's current xy box grown by
 * (1 + strain_end) about its centre (a film's clamps or a disk's rim move
 * by at most that), with a label strip on top.  Frames whose strain lies
 * below the current strain (a restart) are skipped.  The frame delay is
 * 800 / frames 1/100 s, clamped to [4, 50]. */
int lce_movie_begin(lce_movie *m, const char *path, const lce_world *w,
                    int frames, double strain_end, int width_px,
                    lce_diag *d);
/* Strain of the next frame, HUGE_VAL once all are written. */
double lce_movie_next_strain(const lce_movie *m);
/* Writes the next frame: w seen between crossed polarisers in the fixed
 * view, labelled "strain S %" with the given strain (applied, no unit). */
int lce_movie_frame(lce_movie *m, const lce_world *w, double strain,
                    lce_diag *d);
/* The label of a frame at strain (no unit): "strain 12.34 %". */
void lce_movie_label(char *b, size_t n, double strain);
/* The movie's palette (768 bytes). */
void lce_movie_palette(unsigned char palette[768]);

#endif
