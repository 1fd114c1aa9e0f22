/*
 * out_csv.c -- the observable time series as CSV: one header row naming
 * each column with its unit, then one row per lce_obs, numbers as %.9g
 * (enough digits to round-trip to 1e-9 relative).
 */
#include "lce/output.h"

#include <inttypes.h>
#include <string.h>

static const char csv_header[] =
    "step,t_s,strain,stress_Pa,sin2phi,e_elastic_J,e_nematic_J,e_frank_J,"
    "e_kinetic_J,w_clamp_J,w_diss_J,w_relax_J,min_detF,max_speed_m_s,"
    "relax_sweeps\n";

/* lce_csv keeps its own copy of the lce_outfile fields (same sizes). */
static void csv_to_out(const lce_csv *c, lce_outfile *o)
{
    o->f = c->f;
    memcpy(o->path, c->path, sizeof o->path);
    memcpy(o->tmp, c->tmp, sizeof o->tmp);
}

int lce_csv_open(lce_csv *c, const char *path, lce_diag *d)
{
    lce_outfile o;
    int r = lce_outfile_open(&o, path, "w", d);
    c->f = o.f;
    memcpy(c->path, o.path, sizeof c->path);
    memcpy(c->tmp, o.tmp, sizeof c->tmp);
    if (r != LCE_OK)
        return r;
    if (fputs(csv_header, c->f) < 0) {
        lce_csv_abort(c);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed (header)",
                            c->tmp);
    }
    return LCE_OK;
}

int lce_csv_row(lce_csv *c, const lce_obs *o, lce_diag *d)
{
    if (c->f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: not open", c->path);
    if (fprintf(c->f,
                "%" PRId64 ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                "%.9g,%.9g,%.9g,%.9g,%" PRId32 "\n",
                o->step, o->t, o->strain, o->stress, o->sin2phi,
                o->e_elastic, o->e_nematic, o->e_frank, o->e_kinetic,
                o->w_clamp, o->w_diss, o->w_relax, o->min_detF, o->max_speed,
                o->relax_sweeps) < 0 ||
        fflush(c->f) != 0)   /* each row readable at once in PATH.tmp: a
                                person or a plot can follow a long run */
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed (step %" PRId64
                            ")", c->tmp, o->step);
    return LCE_OK;
}

int lce_csv_close(lce_csv *c, lce_diag *d)
{
    lce_outfile o;
    int r;
    csv_to_out(c, &o);
    r = lce_outfile_commit(&o, d);
    c->f = NULL;
    return r;
}

void lce_csv_abort(lce_csv *c)
{
    lce_outfile o;
    csv_to_out(c, &o);
    lce_outfile_abort(&o);
    c->f = NULL;
}
