/*
 * perturb.h -- controlled symmetry breaking (issue 20 item 1): a small,
 * seeded, reproducible random jitter of the mesh's reference nodes in the
 * film plane, so that a run can be repeated as an ensemble over seeds.
 *
 * Scene keys perturb_amp (m) and perturb_seed (integer); with
 * perturb_amp = 0 (the default) nothing is touched and every result is
 * bitwise what it was without this module.
 *
 * Why the mesh and not the director or the displacement: the stripe count
 * is picked at the symmetric saddle by the mesh's irregularity, a quenched
 * disorder present at every strain.  A perturbation of the state (director
 * angle, displacement) at zero strain relaxes away long before the
 * threshold: measured on film_coarse (solver = fire, vol_mode = j, frank_K
 * = 1e-5 N, to 15% strain), director turns of up to 0.05 and 0.3 rad at the
 * start left the count at 5 and moved the stress by <= 1e-4 for two seeds
 * each, while a jitter of 4 um (a tenth of an element) gave 3, 5 and 5
 * stripes for seeds 1, 2, 3 (src/README.md section 14).
 *
 * The random numbers are a counter-based splitmix64 (Steele, Lea & Flood
 * 2014): the number k of a seed is a pure function of (seed, k), so the
 * jitter does not depend on visiting order, threads or build; no libc
 * rand().
 */
#ifndef LCE_PERTURB_H
#define LCE_PERTURB_H

#include "lce/mesh.h"

/* The k-th 64-bit output of the stream of seed. */
uint64_t lce_perturb_bits(uint64_t seed, uint64_t k);

/* The same as a double uniform in [-1, 1) (53 random bits). */
double lce_perturb_uniform(uint64_t seed, uint64_t k);

/* Moves every reference node i of m by (amp u_2i, amp u_2i+1, 0), u_k =
 * lce_perturb_uniform(seed, k), amp in m: each in-plane component uniform
 * in [-amp, amp), z untouched, except that a node on a boundary face whose
 * normal is not along z (the clamp faces, the free edges, a disk's rim) is
 * not moved, so every face of the body stays where it was and the top and
 * bottom faces stay plane.  amp = 0: returns without touching m.
 * LCE_ERR_RANGE for amp < 0 or not finite; LCE_ERR_GEOMETRY (m then
 * jittered: read it again) when a tet's volume falls to half or less,
 * naming it.  Call before lce_world_init. */
int lce_perturb_mesh(lce_mesh *m, double amp, uint64_t seed, lce_diag *d);

/* Whether lce_perturb_mesh leaves node i of m in place (after a call: the
 * nodes of its last mesh; 0 for every node before any call). */
int lce_perturb_pinned(int32_t i);

#endif
