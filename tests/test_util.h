/* test_util.h -- helpers shared by the test suites. */
#ifndef LCE_TEST_UTIL_H
#define LCE_TEST_UTIL_H

#include "lce/mesh.h"

/* Builds a box [0,Lx]x[0,Ly]x[0,Lz] of nx*ny*nz cells, 6 tets each
 * (Kuhn split), interior nodes displaced by jitter * cell size (a
 * deterministic pseudo-random field) so the mesh is unstructured; groups
 * "clamp_left" (x = 0) and "clamp_right" (x = Lx) tag the end-face nodes.
 * Returns 0 or an error code (capacity). */
int lce_test_box(lce_mesh *m, int nx, int ny, int nz, double Lx, double Ly,
                 double Lz, double jitter);

/* Deterministic pseudo-random number in [-1, 1]. */
double lce_test_rand(unsigned *state);

#endif
