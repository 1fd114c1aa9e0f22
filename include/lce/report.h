/*
 * report.h -- `lce report DIR`: reads the results of `make paper`
 * (DIR/<run>/series.csv, analysis.csv, summary.txt for each run of the
 * paper's experiments) and writes DIR/report.md, a Markdown table of each
 * number the paper states beside what this code measured, with the
 * definitions used, the fidelity and the date; and DIR/rate.svg, the two
 * pull speeds compared (the paper's Fig. 5).  A run whose directory holds
 * none of the three files is listed as "not run"; a run with some of them
 * missing, unreadable or malformed stops the report with one line naming
 * the file (and line), before anything is written.  Methods:
 * meshes/scenes/paper/README.md.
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

/* Reads a CSV file with a header row into t: unique non-empty names, then
 * rows of exactly that many numbers (strtod, no overflow; blank lines
 * skipped), every line ending in a newline.  LCE_ERR_IO if it cannot be
 * opened or read; LCE_ERR_PARSE with "PATH:LINE: ..." on a bad number, a
 * wrong column count, a NUL byte, a line of LCE_REPORT_LINE bytes or more,
 * a last line without its newline (a cut file) or an empty file;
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

/* Reads every run of DIR (series.csv, analysis.csv, summary.txt; checks
 * in meshes/scenes/paper/README.md) and writes DIR/rate.svg and
 * DIR/report.md (atomically).  LCE_ERR_USAGE for a DIR beginning with '-'
 * (an unknown option of lce report: lce run refuses such an --out) or
 * empty; the codes of lce_report_read_csv for a bad file; LCE_ERR_IO when
 * no run is there or a run lacks one of its files. */
int lce_report_write(const char *dir, lce_report_work *wk, lce_diag *d);

#endif
