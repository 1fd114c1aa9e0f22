/*
 * out_analysis.c -- DIR/analysis.csv: one header row naming every column
 * with its unit, then one row per lce_analysis (written beside each row of
 * series.csv by the run driver).  Atomic: PATH.tmp, renamed on close.
 */
#include "lce/analysis.h"

#include <inttypes.h>
#include <string.h>

static const char analysis_header[] =
    "step,strain,rot_frac,aligned_frac,sense_balance,rot_y,rot_x,"
    "line_x_m,line_width_m,line_sensed,n_stripes,stripe_width_m,"
    "stripe_width_centre_m,stripe_width_edge_m,dft_stripe_width_m,"
    "sin2_clamp_left,sin2_clamp_right,sin2_centre,radial_order,"
    "lines_stripes_min,lines_stripes_med,lines_stripes_max,"
    "stripe_width_ref_m,stripe_width_pos_ref_m,stripe_width_neg_ref_m,"
    "stripe_width_def_m,stripe_width_centre_ref_m,stripe_width_edge_ref_m,"
    "dft_stripe_width_ref_m\n";

int lce_analysis_csv_open(lce_analysis_csv *c, const char *path,
                          lce_diag *d)
{
    int r = lce_outfile_open(&c->out, path, "w", d);
    if (r != LCE_OK)
        return r;
    if (fputs(analysis_header, c->out.f) < 0) {
        lce_outfile_abort(&c->out);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed (header)",
                            c->out.tmp);
    }
    return LCE_OK;
}

void lce_analysis_pack(const lce_analysis *a, double v[LCE_ANALYSIS_VALUES])
{
    v[0] = a->rot_frac;
    v[1] = a->aligned_frac;
    v[2] = a->sense_balance;
    v[3] = a->rot_y;
    v[4] = a->rot_x;
    v[5] = a->line_x;
    v[6] = a->line_width;
    v[7] = a->line_sensed;
    v[8] = (double)a->n_stripes;
    v[9] = a->stripe_width;
    v[10] = a->stripe_width_centre;
    v[11] = a->stripe_width_edge;
    v[12] = a->dft_stripe_width;
    v[13] = a->sin2_clamp_left;
    v[14] = a->sin2_clamp_right;
    v[15] = a->sin2_centre;
    v[16] = a->radial_order;
    v[17] = (double)a->lines_min;
    v[18] = (double)a->lines_med;
    v[19] = (double)a->lines_max;
    v[20] = a->width_ref;
    v[21] = a->width_pos_ref;
    v[22] = a->width_neg_ref;
    v[23] = a->width_def;
    v[24] = a->width_centre_ref;
    v[25] = a->width_edge_ref;
    v[26] = a->dft_width_ref;
}

int lce_analysis_csv_row(lce_analysis_csv *c, int64_t step, double strain,
                         const double v[LCE_ANALYSIS_VALUES], lce_diag *d)
{
    if (c->out.f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: not open", c->out.path);
    /* n_stripes (v[8]) and the lines' counts (v[17..19]) are counts of
     * runs: %.0f prints them as the integers they are */
    if (fprintf(c->out.f,
                "%" PRId64 ",%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                "%.0f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                "%.0f,%.0f,%.0f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                step, strain, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7],
                v[8], v[9], v[10], v[11], v[12], v[13], v[14], v[15],
                v[16], v[17], v[18], v[19], v[20], v[21], v[22], v[23],
                v[24], v[25], v[26]) < 0 ||
        fflush(c->out.f) != 0)   /* readable at once, as series.csv */
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed (step %" PRId64
                            ")", c->out.tmp, step);
    return LCE_OK;
}

int lce_analysis_csv_close(lce_analysis_csv *c, lce_diag *d)
{
    return lce_outfile_commit(&c->out, d);
}

void lce_analysis_csv_abort(lce_analysis_csv *c)
{
    lce_outfile_abort(&c->out);
}
