/*
 * report.h -- `lce report DIR`: reads the results of `make paper`
 * (DIR/<run>/series.csv, analysis.csv, summary.txt for each run of the
 * paper's experiments) and writes DIR/report.md, a Markdown table of each
 * number the paper states beside what this code measured, with the
 * definitions used, the fidelity and the date; and DIR/rate.svg, the two
 * pull speeds compared (the paper's Fig. 5).  Runs that are missing are
 * listed as "not run".  Methods: meshes/scenes/paper/README.md.
 */
#ifndef LCE_REPORT_H
#define LCE_REPORT_H

#include "lce/sim.h"

/* Columns a CSV table may have. */
#define LCE_REPORT_MAX_COLS 40
/* Longest CSV line, bytes. */
#define LCE_REPORT_LINE 2048

/* One CSV file in memory: the header's names and the numbers. */
typedef struct lce_report_table {
    int n_rows, n_cols;
    char names[LCE_REPORT_MAX_COLS][40];
    double v[LCE_MAX_SAMPLES][LCE_REPORT_MAX_COLS];
} lce_report_table;

/* The report's workspace (large: declare it static). */
typedef struct lce_report_work {
    lce_report_table series, analysis;
    lce_obs plot[4][LCE_MAX_SAMPLES];   /* the curves of rate.svg */
    int plot_n[4];
} lce_report_work;

/* Reads a CSV file with a header row into t.  LCE_ERR_IO if it cannot be
 * opened, LCE_ERR_PARSE on a malformed line (with the line number),
 * LCE_ERR_CAPACITY beyond LCE_MAX_SAMPLES rows or LCE_REPORT_MAX_COLS
 * columns. */
int lce_report_read_csv(const char *path, lce_report_table *t, lce_diag *d);

/* Index of the column called name, or -1. */
int lce_report_col(const lce_report_table *t, const char *name);

/* The plateau of a stress-strain curve (n rows, strain and stress arrays
 * with stride): slope0 = least-squares slope over strains [0.005, 0.03];
 * local slope = least squares over the rows within +-0.005 of strain; the
 * plateau starts at the first strain > 0.02 where the local slope is below
 * 0.25 slope0 and ends at the first strain >= start + 0.01 where it is
 * back above 0.5 slope0.  *start, *end = -1 when not found. */
void lce_report_plateau(const double *strain, const double *stress, int n,
                        int stride, double *slope0, double *start,
                        double *end);

/* Writes DIR/report.md and DIR/rate.svg. */
int lce_report_write(const char *dir, lce_report_work *wk, lce_diag *d);

#endif
