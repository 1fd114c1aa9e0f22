/* sim.c -- STUB while the physics is written (replaced). */
#include "lce/sim.h"
#include <string.h>
int lce_world_init(lce_world *w, const lce_mesh *m, const lce_params *p, lce_diag *d)
{ (void)w; (void)m; (void)p; return lce_diag_set(d, LCE_ERR_USAGE, "not yet"); }
int lce_world_step(lce_world *w, int64_t n, lce_diag *d) { (void)w; (void)n; return lce_diag_set(d, LCE_ERR_USAGE, "not yet"); }
int lce_world_relax(lce_world *w, int s, double tol, lce_diag *d) { (void)w; (void)s; (void)tol; return lce_diag_set(d, LCE_ERR_USAGE, "not yet"); }
void lce_world_observe(const lce_world *w, lce_obs *o) { (void)w; memset(o, 0, sizeof *o); }
double lce_world_forces(lce_world *w) { (void)w; return 0; }
double lce_world_energy(const lce_world *w) { (void)w; return 0; }
void lce_world_tet_fields(const lce_world *w, int32_t t, lce_tet_fields *f) { (void)w; (void)t; memset(f, 0, sizeof *f); }
double lce_world_strain(const lce_world *w) { (void)w; return 0; }
