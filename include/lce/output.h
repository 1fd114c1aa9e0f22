/*
 * output.h -- writers: CSV time series, SVG plots, PNG polariser images,
 * VTK files.  Writers never reach into the step loop: they read a const
 * world (through lce_world_tet_fields) or arrays of observables.  Every file
 * is written to "PATH.tmp" and renamed to PATH only when complete.
 */
#ifndef LCE_OUTPUT_H
#define LCE_OUTPUT_H

#include <stdio.h>
#include "lce/sim.h"

/* Largest PNG the writer builds (pixels); its buffer is static. */
#ifndef LCE_MAX_IMAGE_PIXELS
#define LCE_MAX_IMAGE_PIXELS (2048 * 1024)
#endif

/* --- CSV time series of lce_obs rows (header row with units) --- */
typedef struct lce_csv {
    FILE *f;
    char path[480];      /* final name */
    char tmp[488];       /* name while being written */
} lce_csv;
int lce_csv_open(lce_csv *c, const char *path, lce_diag *d);
int lce_csv_row(lce_csv *c, const lce_obs *o, lce_diag *d);
int lce_csv_close(lce_csv *c, lce_diag *d);   /* flush, close, rename */
void lce_csv_abort(lce_csv *c);               /* close and remove tmp */

/* --- SVG plot: engineering stress (left axis, kPa) and <sin^2 phi> (right
 * axis) against strain (%), laid out like the paper's Figs 2, 3 and 5.
 * k series (k <= 4), each with a label for the legend. --- */
int lce_svg_write_curves(const char *path, const char *title,
                         const lce_obs *const *series, const int *n_rows,
                         const char *const *labels, int k, lce_diag *d);

/* --- PNG images --- */
/* Writes an 8-bit RGB image (rgb has 3*w*h bytes, row-major, top row first)
 * as PNG with stored (uncompressed) deflate blocks. */
int lce_png_write_rgb(const char *path, const unsigned char *rgb, int w,
                      int h, lce_diag *d);
/* Renders the film seen from above (along -z) between crossed polarisers
 * along x and y from the lab-frame director field, paper colour convention:
 * blue where the in-plane director lies along polariser or analyser, red at
 * 45 degrees; background white.  width_px columns, height from the aspect
 * ratio of the deformed body. */
int lce_png_write_polariser(const char *path, const lce_world *w,
                            int width_px, lce_diag *d);
/* The colour for an in-plane director angle phi (radians from x), RGB. */
void lce_polariser_colour(double phi, unsigned char rgb[3]);

/* --- VTK (legacy binary, big-endian as the format requires): the deformed
 * mesh, per-cell director (lab), Q (lab), strain E, Cauchy stress, det F;
 * per-node displacement and velocity. --- */
int lce_vtk_write(const char *path, const lce_world *w, lce_diag *d);

#endif
