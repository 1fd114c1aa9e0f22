/*
 * stripes.h -- the energy ladder of stripe states (issue 20 item 2; `lce
 * stripes`, src/README.md section 14).
 *
 * Past the stripe threshold the film at 90 degrees has several balanced
 * states, one per count of stripe domains, and a quasi-static run samples
 * one of them (the one the mesh's irregularity picks at the symmetric
 * saddle).  To compare them, each count N is prepared on purpose: the
 * director turned by +phi0 and -phi0 about z in N equal bands across the
 * reference width (y: the direction the stripe measure of analysis.c runs
 * along; the walls between bands lie along the pull axis x), with the
 * matching alternating shear dx/dY in the displacement, at the target
 * strain; then the existing quasi-static minimiser (solver = fire or
 * lbfgs, one increment from rest to the strain) relaxes it to balance.
 * The state's energy (elastic + nematic + Frank) and its count by the
 * project's stripe measure then say whether N is a minimum and which N is
 * lowest.
 */
#ifndef LCE_STRIPES_H
#define LCE_STRIPES_H

#include "lce/analysis.h"
#include "lce/quasistatic.h"

/* LCE_STRIPES_MAX (config.h) as text, for the help. */
#define LCE_STRIPES_STR_(x) #x
#define LCE_STRIPES_STR(x) LCE_STRIPES_STR_(x)

/* What seeds a state of n stripes. */
typedef struct lce_stripes_seed {
    int n;              /* stripe domains across the width (0: none, the
                           unrotated director and no shear) */
    double phi0;        /* director turn in each band, rad (sign
                           alternating band to band) */
    double shear;       /* amplitude of the alternating shear dx/dY of the
                           displacement seed, no unit (0: none) */
    double strain;      /* applied engineering strain to relax at */
} lce_stripes_seed;

/* The relaxed state of one rung. */
typedef struct lce_stripes_rung {
    int n;              /* seeded count */
    double energy;      /* elastic + nematic + Frank energy, J
                           (lce_world_energy) */
    double stress;      /* engineering stress at the strain, Pa */
    int count;          /* stripes after the relaxation: lines_med of
                           lce_analysis_measure (the median over its five
                           reference-frame lines) */
    int stable;         /* count == n */
    double width_ref;   /* mean reference-frame stripe width, m */
    double width_def;   /* the same in the deformed frame, m */
    int balanced;       /* the minimiser met its balance test */
    int32_t iters;      /* force evaluations it took */
    lce_analysis ana;   /* the whole measure of the relaxed state */
} lce_stripes_rung;

/* The band (0 .. n-1) of reference Y in [ylo, yhi] for n >= 1: the
 * floor of n (Y - ylo) / (yhi - ylo), clamped. */
int lce_stripes_band(double Y, double ylo, double yhi, int n);

/* Puts the seed of sd into a world at its reference state (as
 * lce_world_init leaves it): the body-frame director of each tet turned
 * about z by (-1)^k phi0, k the band of its reference centroid, and the
 * free nodes moved to the guess at sd->strain: x stretched about the
 * clamps' mid-plane by 1 + strain, y and z contracted by
 * (1 + strain)^-1/2 about the body's centre (incompressible), both
 * scaled by g = sin(pi (X - Xlo) / (Xhi - Xlo)) towards the clamps, plus
 * the shear dx = shear g T(Y), T the zigzag of slope (-1)^k cos(2 angle)
 * (the sign that lowers the coupling energy -alpha Q:E of band k's turn;
 * src/README.md section 14).  The guess is left in the velocities
 * (v = (guess - x) / h, h the time to the strain) and the nodes at the
 * reference, so that lce_qs_increment's secant predictor lands on it.
 * Returns the increment's time h, s. */
double lce_stripes_seed_world(lce_world *w, const lce_stripes_seed *sd);

/* Seeds (lce_stripes_seed_world) and relaxes one rung on a world built
 * by lce_world_init (and nothing since), then measures it into r.
 * LCE_ERR_* of the increment (the state is then the last balanced one). */
int lce_stripes_rung_relax(lce_world *w, const lce_stripes_seed *sd,
                           lce_stripes_rung *r, lce_diag *d);

#endif
