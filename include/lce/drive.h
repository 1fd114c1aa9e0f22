/*
 * drive.h -- boundary conditions (src/drive.c, src/README.md section 9):
 * the driven nodes, their prescribed path, the end-face traction, and the
 * clamps' power and reaction.  The step loop (sim.c) calls these; the
 * world's public calls on the drive (lce_world_drive_time, _drive_to,
 * _drive_time_inverse) are declared in sim.h and defined in drive.c.
 */
#ifndef LCE_DRIVE_H
#define LCE_DRIVE_H

#include "lce/sim.h"

/* Marks the driven nodes in w->drive from the mesh groups (film:
 * clamp_left / clamp_right; disk: rim; each extended clamp_depth into the
 * body) and sets the gauge length w->gauge0 (m) and the reference
 * cross-section w->area0 (m^2); load = traction: the end-face nodes and
 * their shares of the face area instead.  LCE_ERR_RANGE with a message if
 * a group is missing or empty, or the clamps overlap. */
int lce_drive_setup(lce_world *w, lce_diag *d);

/* The number of nodes of each kind LCE_NODE_* (index) in w->drive. */
void lce_drive_count(const lce_world *w, int32_t count[4]);

/* The driven node count per group of w's load as one line of text into
 * buf (n bytes): film "clamp_left L, clamp_right R", disk "rim N",
 * traction "none (traction on N end-face nodes)".  What lce run prints
 * and writes to summary.txt (driven_nodes). */
void lce_drive_describe(const lce_world *w, char *buf, size_t n);

/* Direction times speed of driven node i's path, m/s (0 for a free node). */
void lce_drive_direction(const lce_world *w, int32_t i, double v[3]);

/* Prescribed velocity of driven node i at time t, m/s: the direction
 * times the ramp factor min(t / ramp_time, 1). */
void lce_drive_velocity(const lce_world *w, int32_t i, double t, double v[3]);

/* load = traction: adds the end-face forces stress_rate * t * (node's
 * share of its face's area), N, to w->fx.  Does nothing for other loads. */
void lce_drive_apply_traction(lce_world *w);

/* From the current forces: the clamps' power sum (-f) . v, W, into
 * w->clamp_power, and the reaction along the pull axis, N, into w->react
 * (film: the mean of the two clamps' x-reactions; disk: the rim's radial
 * reaction; traction: the applied force). */
void lce_drive_measure(lce_world *w);

#endif
