/* homog.c -- STUB while the physics is written (replaced). */
#include "lce/homog.h"
int lce_homog_sweep(const lce_params *p, double emax, double de, lce_homog_point *out, int cap, int *n_out, lce_diag *d)
{ (void)p; (void)emax; (void)de; (void)out; (void)cap; *n_out = 0; return lce_diag_set(d, LCE_ERR_USAGE, "not yet"); }
double lce_homog_energy(const lce_params *p, const double F[9], const double n[3]) { (void)p; (void)F; (void)n; return 0; }
