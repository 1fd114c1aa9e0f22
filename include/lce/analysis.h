/*
 * analysis.h -- measurements of the director field for comparison with the
 * paper: how much of the sample has rotated, whether it rotated in stripes
 * of alternating sense and how wide they are, where rotation starts, whether
 * the clamped ends stay unrotated, and (disk) how radial the director is.
 *
 * lce_analysis_measure is a pure function of a const world (it reads the
 * lab-frame directors through lce_world_tet_fields and the deformed node
 * positions); the CSV writer (src/out_analysis.c) is the only I/O.  The run
 * driver writes one row of DIR/analysis.csv next to every row of
 * DIR/series.csv.  Methods: meshes/scenes/paper/README.md.
 */
#ifndef LCE_ANALYSIS_H
#define LCE_ANALYSIS_H

#include "lce/sim.h"
#include "lce/output.h"

/* Points of the sampling line across the width at the film's centre. */
#ifndef LCE_ANALYSIS_LINE
#define LCE_ANALYSIS_LINE 256
#endif

/* An element has "rotated" when sin^2 phi > LCE_ANALYSIS_ROT (phi the
 * lab-frame angle between its director and n0: 18.4 degrees); its sense of
 * rotation is defined while LCE_ANALYSIS_SENSE_MIN < sin^2 phi <
 * LCE_ANALYSIS_SENSE_MAX (5.7 to 77 degrees: below, round-off and elastic
 * noise; beyond, the director is nearly perpendicular to n0 and the sense
 * is lost -- that is the realigned monodomain, not a stripe). */
#define LCE_ANALYSIS_ROT 0.1
#define LCE_ANALYSIS_SENSE_MIN 0.01
#define LCE_ANALYSIS_SENSE_MAX 0.95
/* Sampling lines of the reference-frame stripe measure. */
#define LCE_ANALYSIS_LINES 5

/* "Aligned with the pull": (n_lab . x)^2 > LCE_ANALYSIS_ALIGNED. */
#define LCE_ANALYSIS_ALIGNED 0.9
/* Depth of the clamp regions measured beyond clamp_depth, m. */
#define LCE_ANALYSIS_CLAMP_ZONE 1e-4

typedef struct lce_analysis {
    /* volume fractions (no unit) */
    double rot_frac;        /* sin^2 phi > LCE_ANALYSIS_ROT */
    double aligned_frac;    /* (n_lab . e_x)^2 > LCE_ANALYSIS_ALIGNED */
    double sense_balance;   /* sum V s / sum V |s| over elements with a
                               sense: +-1 one sense everywhere, ~0 balanced
                               domains of both senses; 0 if none */
    /* where the rotated elements are, in the reference frame (no unit) */
    double rot_y;           /* volume mean of |Y - Yc| / (W0/2): 0 on the
                               centre line, 1 at the free edges, 0.5 for a
                               uniform spread; 0 if nothing rotated */
    double rot_x;           /* volume mean of |X - Xc| / (L0/2): 1 at the
                               clamps */
    /* the sampling line across the width (y) at x = the deformed centre */
    double line_x;          /* x of the line, m (deformed) */
    double line_width;      /* current width there (node extent in y), m */
    double line_sensed;     /* fraction of line points with a sense */
    int32_t n_stripes;      /* runs of one sense along the line (points
                               without a sense neither end nor start one) */
    double stripe_width;    /* line_width * line_sensed / n_stripes, m (0 if
                               no stripes) */
    double stripe_width_centre; /* mean run length of the runs whose middle
                               is within W/4 of the centre, m (0: none) */
    double stripe_width_edge;   /* the same for the runs nearer the free
                               edges, m (0: none) */
    double dft_stripe_width;    /* half the dominant wavelength of s along
                               the line (largest |DFT| at k >= 1), m (0 if
                               s = 0 everywhere) */
    /* mean sin^2 phi by region (reference frame) */
    double sin2_clamp_left; /* within clamp_depth + LCE_ANALYSIS_CLAMP_ZONE of
                               the left end (x min) */
    double sin2_clamp_right;
    double sin2_centre;     /* |X - Xc| < L0/4 */
    /* disk: volume mean of (n_lab . r_hat)^2, r_hat the in-plane radial
     * direction of the deformed centroid from the disk centre (film: from
     * the body's centre): 1 radial, 0.5 uniform in-plane, 0 azimuthal */
    double radial_order;
    /* --- issue 20 item 10: the stripes on LCE_ANALYSIS_LINES lines across
     * the width in the reference frame, at X = Xc + (j - 2) L0/8, j = 0..4
     * (the central half, clear of the clamps), each through the
     * mid-plane, LCE_ANALYSIS_LINE points from the lowest to the highest
     * reference Y of the nodes within two element sizes of the line; a
     * point takes the sense of the tet whose reference centroid is
     * nearest.  Runs as on the deformed line above.  These replace the
     * deformed line's quirks: stripe_width_centre reads 0 for two domains
     * (both runs' middles are W/4 from the centre), the whole-period DFT
     * reads W/2 for 3 stripes, and the widths are deformed lengths while
     * element sizes are reference ones (meshes/scenes/paper/README.md). */
    int32_t lines_min, lines_med, lines_max; /* fewest, median and most
                               runs of one sense over the lines */
    double width_ref;       /* every run's reference width (its points x
                               the spacing), mean over all lines, m (0: no
                               run) */
    double width_pos_ref;   /* the same over the runs of sense +1, m */
    double width_neg_ref;   /* the same over the runs of sense -1, m */
    double width_def;       /* width_ref times each line's lateral stretch
                               (deformed over reference y extent of its
                               nodes), m: the deformed-frame width */
    double width_centre_ref;/* mean run width weighted by each run's
                               overlap with the central half of its line
                               (|Y - Yc| < W/4), m: 0 only with no run
                               there */
    double width_edge_ref;  /* the same over the outer quarters, m */
    double dft_width_ref;   /* median over the lines of W / k, k >= 1 the
                               largest sine-transform coefficient of s
                               (basis k: k equal stripes, whole at the
                               edges), so 2 domains read W/2 and 3
                               stripes W/3 (the DFT's whole periods
                               cannot); one sense everywhere W; m */
    /* --- the walls between the reference lines' runs (not in
     * analysis.csv, which a checkpoint stores: lce run's summary.txt gives
     * the final state's; src/analysis.c line_walls) --- */
    int32_t n_walls;        /* pairs of neighbouring runs of opposite sense
                               over all LCE_ANALYSIS_LINES lines */
    double wall_width_ref;  /* their mean width, m: the integral of
                               1 - (t / t_d)^2 from the middle of one run
                               to that of the next, t = lce_analysis_twist
                               and t_d its domains' value (2 delta for a
                               tanh wall of width delta; 0: no wall) */
    /* the sense along the line: +1, -1, 0 (no sense: sin^2 phi outside
     * (LCE_ANALYSIS_SENSE_MIN, LCE_ANALYSIS_SENSE_MAX)) */
    signed char line_s[LCE_ANALYSIS_LINE];
} lce_analysis;

/* Sense of rotation of a lab-frame director n from n0 about z:
 * sign((n . n0) (n x n0)_z), even in n (the director's sign is arbitrary),
 * 0 when sin^2 phi <= LCE_ANALYSIS_SENSE_MIN or >= LCE_ANALYSIS_SENSE_MAX. */
int lce_analysis_sense(const double n[3], const double n0[3]);

/* Signed rotation of n from n0: (n . n0) (n x n0)_z / |n|^2, no unit:
 * sin(phi) cos(phi) = sin(2 phi) / 2 for an in-plane rotation by phi in
 * the sense of lce_analysis_sense, continuous through both kinds of wall
 * (0 where n is along n0 and where it is perpendicular to it); 0 for a
 * zero vector. */
double lce_analysis_twist(const double n[3], const double n0[3]);

/* Measures the current state of w into a (all fields; cost: one
 * lce_world_tet_fields per tet plus LCE_ANALYSIS_LINE distance tests per
 * tet near the line).  LCE_ERR_RANGE if the world has no tets. */
int lce_analysis_measure(const lce_world *w, lce_analysis *a, lce_diag *d);

/* --- the wall-resolution check (issue 20 item 7; lce run prints it) ---
 *
 * A domain wall between stripes of opposite sense is ~xi = sqrt(K / mu)
 * wide (the nematic penetration length: the Frank energy K |grad n|^2
 * against the shear energy mu of the rotation's strain).  When the
 * elements across the film are much larger than xi the wall is one element
 * wide whatever K is, and the stripe width is the mesh's: issue 20
 * measured on the 2-layer extruded films (15% strain, fire) that the width
 * converges where h <~ xi -- at frank_K = 1e-4 N (xi = 13 um) the 13.5 and
 * 6.75 um meshes (h/xi = 1.0 and 0.5 by this measure) both gave 4 stripes,
 * 103 um -- and moves by 12-13% between them at 1e-5 N (h/xi = 3.2 and
 * 1.6) and at 1e-7 N (32 and 16).  The check warns above
 * LCE_ANALYSIS_WALL_RATIO, between the converged pair's coarser ratio 1.0
 * and the unconverged pair's finer 1.6. */
#define LCE_ANALYSIS_WALL_RATIO 1.5

/* The check of the result (lce run's "final walls" line): walls measured
 * (lce_analysis.wall_width_ref) narrower than this many in-plane elements
 * are not resolved.  From tools/BENCH.md "The walls' width" (calibrated
 * pulls to 15%): at frank_K = 1e-4 N the 3-stripe state's walls read
 * 57.2, 56.3 and 54.7 um on film_s2 / s3 / s4 (2.0, 3.0 and 3.9 elements:
 * within 5% from 2 elements on); at 1e-5 N the 5-stripe state's read
 * 12.9 to 16.5 um from film_s2 to film_s6 (0.46 to 1.75 elements: still
 * growing by 25%, while the count, 4 or 5, agreed on every mesh of 4 or
 * more layers); at 1e-7 N 0.7-1.2 um (0.05-0.14 elements: jumps; the
 * count 15-21, not converged). */
#define LCE_ANALYSIS_WALL_ELEMS 2.0

typedef struct lce_walls {
    double xi;          /* sqrt(frank_K / mu), m (0: no area Frank term) */
    double h;           /* in-plane element size (lce_analysis_inplane_h), m */
    double ratio;       /* h / xi (HUGE_VAL when xi = 0) */
    int resolved;       /* ratio <= LCE_ANALYSIS_WALL_RATIO */
    int applies;        /* 1 when p has a director and frank_mode = area
                           or calibrated
                           with frank_K > 0 (else no wall width to speak
                           of: the other fields are 0) */
    double M[3][3];     /* the neighbour term's effective Frank constant
                           over frank_K along each direction
                           (lce_frank_tensor, dimensionless) */
    int M_off;          /* lce_frank_tensor_off(M): in-plane K off by more
                           than LCE_FRANK_TENSOR_TOL */
} lce_walls;

/* The in-plane element size of m, m: the mean length, projected on the
 * film plane (xy), of the tets' edges within 30 degrees of that plane
 * (|dz| <= |edge| / 2), each edge counted once per tet that has it.  The
 * steep edges are left out so that an extruded mesh (vertical edges of
 * zero projection, diagonals across a layer) measures its in-plane
 * triangles: the gmsh lc of the in-plane size (film_thin2: 13.5 um).
 * With no such edge, the mean projected length of all of them; 0 for a
 * mesh without tets. */
double lce_analysis_inplane_h(const lce_mesh *m);

/* xi, h and their ratio, and the Frank tensor, for the mesh m and
 * parameters p. */
void lce_analysis_walls(const lce_mesh *m, const lce_params *p,
                        lce_walls *wl);

/* The values of a row of analysis.csv after step and strain: the fields
 * of lce_analysis above in order, line_s omitted, the counts as doubles
 * (exact).  The run driver keeps them per row (lce_run_result.ana) and a
 * checkpoint stores them, so a restarted run writes the rows before its
 * checkpoint byte for byte as the run it continues did. */
#define LCE_ANALYSIS_VALUES 27
void lce_analysis_pack(const lce_analysis *a, double v[LCE_ANALYSIS_VALUES]);

/* --- DIR/analysis.csv: a header row with units, one row per call ---
 * Columns (the report reads them by name): step, strain, then the values
 * of lce_analysis_pack. */
typedef struct lce_analysis_csv {
    lce_outfile out;
} lce_analysis_csv;
int lce_analysis_csv_open(lce_analysis_csv *c, const char *path,
                          lce_diag *d);
int lce_analysis_csv_row(lce_analysis_csv *c, int64_t step, double strain,
                         const double v[LCE_ANALYSIS_VALUES], lce_diag *d);
int lce_analysis_csv_close(lce_analysis_csv *c, lce_diag *d);
void lce_analysis_csv_abort(lce_analysis_csv *c);

#endif
