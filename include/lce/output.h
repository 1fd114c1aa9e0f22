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

/* --- Atomic output file (shared by the writers): written to "PATH.tmp",
 * renamed to PATH by lce_outfile_commit; on any failure the tmp file is
 * removed, so PATH is either the complete new file or untouched. --- */
typedef struct lce_outfile {
    FILE *f;
    char path[480];      /* final name */
    char tmp[488];       /* name while being written */
} lce_outfile;
/* mode is "w" (text) or "wb" (binary).  LCE_ERR_IO if the tmp file cannot be
 * created, LCE_ERR_RANGE if path is empty or too long. */
int lce_outfile_open(lce_outfile *o, const char *path, const char *mode,
                     lce_diag *d);
/* Checks the stream for write errors, closes, renames to the final name. */
int lce_outfile_commit(lce_outfile *o, lce_diag *d);
/* Closes (if open) and removes the tmp file. */
void lce_outfile_abort(lce_outfile *o);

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

/* Intensity between crossed polarisers along x and y for a lab-frame unit
 * director n seen along z: I = sin^2(2 phi) (n_x^2 + n_y^2)^2 = 4 n_x^2 n_y^2,
 * phi = atan2(n_y, n_x); the factor (n_x^2+n_y^2)^2 is the in-plane
 * projection (a director along z transmits nothing).  No unit, in [0, 1];
 * n need not be normalised (it is divided by |n|^2; 0 for n = 0). */
double lce_polariser_intensity(const double n[3]);
/* The colour for intensity I in [0, 1] (clamped): linear blend from
 * LCE_POL_BLUE (I = 0) to LCE_POL_RED (I = 1). */
void lce_polariser_colour_i(double I, unsigned char rgb[3]);
#define LCE_POL_BLUE_R 40
#define LCE_POL_BLUE_G 60
#define LCE_POL_BLUE_B 200
#define LCE_POL_RED_R 210
#define LCE_POL_RED_G 40
#define LCE_POL_RED_B 40

/* The signed-rotation image (stripes of opposite sense look alike between
 * crossed polarisers, sin^2 2phi being even in phi; here they differ):
 * like lce_png_write_polariser, but each tet coloured by the in-plane angle
 * of its lab director from the initial director w->n0
 * (lce_rotation_angle), with a legend in lce_rotation_legend_rows(width_px)
 * rows below the body: a caption, a colour bar from -90 to +90 degrees and
 * its ticks. */
int lce_png_write_rotation(const char *path, const lce_world *w,
                           int width_px, lce_diag *d);
int lce_rotation_legend_rows(int width_px);
/* Signed in-plane angle of n from n0 seen from +z (counter-clockwise
 * positive), radians, wrapped to (-pi/2, pi/2] as n = -n; *weight gets the
 * in-plane part (n_x^2 + n_y^2) / |n|^2 (no unit, 0 to 1). */
double lce_rotation_angle(const double n[3], const double n0[3],
                          double *weight);
/* Colour of a rotation: hue LCE_ROT_POS for dphi >= 0 (counter-clockwise),
 * LCE_ROT_NEG for dphi < 0, blended from grey LCE_ROT_ZERO by the
 * brightness b = |sin dphi| * weight (clamped to [0, 1]): |sin dphi| rather
 * than |sin 2 dphi| because a rotation grows from 0 to 90 degrees and must
 * stay bright at 90. */
void lce_rotation_colour(double dphi, double weight, unsigned char rgb[3]);
#define LCE_ROT_ZERO 25
#define LCE_ROT_POS_R 235
#define LCE_ROT_POS_G 125
#define LCE_ROT_POS_B 20
#define LCE_ROT_NEG_R 20
#define LCE_ROT_NEG_G 140
#define LCE_ROT_NEG_B 235

/* An orthographic top view: pixel (i, j) (column i, row j from the top) has
 * its centre at x = x_min + (i + 0.5) / px_per_m, y = y_max - (j + 0.5) /
 * px_per_m. */
typedef struct lce_view {
    int w, h;            /* image size, pixels (w * h <= LCE_MAX_IMAGE_PIXELS) */
    double x_min;        /* x of the image's left edge, m */
    double y_max;        /* y of the image's top edge, m */
    double px_per_m;     /* scale, pixels per metre */
} lce_view;

/* Flat-shaded z-buffered rasteriser seen from +z: every tet's four faces are
 * projected on the xy plane and the face with the largest z at a pixel centre
 * gives that pixel the colour of its tet, tet_rgb[3*t..3*t+2].  Pixels no tet
 * covers are white.  x, y, z: node positions, m; tet: 4 node indices per
 * tet.  rgb gets 3 * v->w * v->h bytes, top row first.  Uses a static z-buffer
 * of LCE_MAX_IMAGE_PIXELS floats (not reentrant). */
int lce_png_render_top(unsigned char *rgb, const lce_view *v,
                       const lce_coord *x, const lce_coord *y,
                       const lce_coord *z, int32_t n_nodes,
                       const int32_t *tet, int32_t n_tets,
                       const unsigned char *tet_rgb, lce_diag *d);

/* The view lce_png_write_polariser uses for a world: the bounding box of
 * the deformed xy projection, width_px columns with a margin of
 * LCE_PNG_MARGIN pixels on each side, height from the aspect ratio. */
#define LCE_PNG_MARGIN 4
/* The xy bounding box of w's nodes: box = {x_min, x_max, y_min, y_max},
 * m; LCE_ERR_RANGE without nodes or for a degenerate (x) or non-finite
 * extent. */
int lce_png_world_box(const lce_world *w, double box[4], lce_diag *d);
int lce_png_view_fit(const lce_world *w, int width_px, lce_view *v,
                     lce_diag *d);

/* SVG layout (pixels): the plot area is the rectangle from
 * (LCE_SVG_LEFT, LCE_SVG_TOP) of size LCE_SVG_PW x LCE_SVG_PH inside a
 * LCE_SVG_WIDTH x LCE_SVG_HEIGHT canvas.  Markers are drawn for at most
 * LCE_SVG_MAX_MARKERS rows per series (every ceil(n / max)-th row); the
 * lines use every finite row. */
#define LCE_SVG_WIDTH 720
#define LCE_SVG_HEIGHT 480
#define LCE_SVG_LEFT 90
#define LCE_SVG_TOP 60
#define LCE_SVG_PW 520
#define LCE_SVG_PH 340
#define LCE_SVG_MAX_MARKERS 80
/* The legend box: LCE_SVG_LEGEND_W x (8 + 36 k) pixels for k series, in
 * the first corner of the plot area (12 px in: top left, top right, bottom
 * right, bottom left) that no curve or marker comes within 6 px of, else
 * centred below the x-axis title (the canvas taller than LCE_SVG_HEIGHT
 * to hold it). */
#define LCE_SVG_LEGEND_W 250

/* Axis ticks: returns the step, the smallest 1, 2 or 5 times a power of ten
 * that is >= (b - a) / 5, and sets [*lo, *hi] = [floor(a / step),
 * ceil(b / step)] * step.  An empty span (b <= a) is widened to
 * [a - 1, a + 1] times max(|a|, 1) first. */
double lce_nice_axis(double a, double b, double *lo, double *hi);

/* --- VTK (legacy binary, big-endian as the format requires): the deformed
 * mesh, per-cell director (lab), Q (lab), strain E, Cauchy stress, det F,
 * deformation gradient F (9, row-major) and principal stretches (3,
 * descending); per-node displacement and velocity. --- */
int lce_vtk_write(const char *path, const lce_world *w, lce_diag *d);

/* --- ParaView time series (scene key vtk_every) --- */
/* The same mesh and fields as a VTK XML UnstructuredGrid (.vtu, format
 * "binary": inline base64 of a UInt32 byte count and the little-endian
 * values), with FieldData TimeValue (w->t, s) and strain (the applied
 * strain given, no unit). */
int lce_vtu_write(const char *path, const lce_world *w, double strain,
                  lce_diag *d);
/* Name of frame k: "frame_%04d.vtu". */
void lce_vtu_frame_name(char *b, size_t n, int k);
/* Writes the collection PATH (.pvd, XML, read by ParaView's PVD reader):
 * frames 0..n_frames-1, DataSet k with timestep = k * every (the applied
 * strain, no unit) and file = its frame name, relative to the .pvd. */
int lce_pvd_write(const char *path, int n_frames, double every,
                  lce_diag *d);

#endif
