/*
 * out_analysis.c -- DIR/analysis.csv: one header row naming every column
 * with its unit, then one row per lce_analysis (written beside each row of
 * series.csv by the run driver).  Atomic: PATH.tmp, renamed on close.
 */
#include "lce/analysis.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

static const char analysis_header[] =
    "step,strain,rot_frac,aligned_frac,sense_balance,rot_y,rot_x,"
    "line_x_m,line_width_m,line_sensed,n_stripes,stripe_width_m,"
    "stripe_width_centre_m,stripe_width_edge_m,dft_stripe_width_m,"
    "sin2_clamp_left,sin2_clamp_right,sin2_centre,radial_order\n";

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

int lce_analysis_csv_row(lce_analysis_csv *c, int64_t step, double strain,
                         const lce_analysis *a, lce_diag *d)
{
    if (c->out.f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: not open", c->out.path);
    if (fprintf(c->out.f,
                "%" PRId64 ",%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                "%ld,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                step, strain, a->rot_frac, a->aligned_frac, a->sense_balance,
                a->rot_y, a->rot_x, a->line_x, a->line_width, a->line_sensed,
                (long)a->n_stripes, a->stripe_width, a->stripe_width_centre,
                a->stripe_width_edge, a->dft_stripe_width, a->sin2_clamp_left,
                a->sin2_clamp_right, a->sin2_centre, a->radial_order) < 0)
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed (step %" PRId64
                            ")", c->out.tmp, step);
    return LCE_OK;
}

int lce_analysis_csv_keep(lce_analysis_csv *c, const char *old_path,
                          int64_t last_step, lce_diag *d)
{
    static char line[4096];
    FILE *f = fopen(old_path, "rb");
    int kept = 0;
    if (f == NULL)
        return 0;
    if (fgets(line, sizeof line, f) == NULL ||
        strcmp(line, analysis_header) != 0) {
        fclose(f);
        return 0;   /* not this format: start afresh */
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *end;
        long long step = strtoll(line, &end, 10);
        size_t n = strlen(line);
        if (end == line || *end != ',' || n == 0 || line[n - 1] != '\n')
            break;   /* a cut or foreign line ends what is kept */
        if (step > last_step)
            break;
        if (fputs(line, c->out.f) < 0) {
            fclose(f);
            return lce_diag_set(d, LCE_ERR_IO, "%s: write failed",
                                c->out.tmp);
        }
        kept++;
    }
    fclose(f);
    return kept;
}

int lce_analysis_csv_close(lce_analysis_csv *c, lce_diag *d)
{
    return lce_outfile_commit(&c->out, d);
}

void lce_analysis_csv_abort(lce_analysis_csv *c)
{
    lce_outfile_abort(&c->out);
}
