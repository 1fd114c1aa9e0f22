/*
 * report.c -- `lce report DIR`: the paper's numbers beside ours
 * (include/lce/report.h).  Reads what `make paper` wrote, derives each
 * number with the definitions printed in the report itself, and writes
 * DIR/report.md and DIR/rate.svg (atomic: PATH.tmp, then rename).
 */
#include "lce/report.h"
#include "lce/analysis.h"
#include "lce/output.h"
#include "lce/figure.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- CSV ---- */

int lce_report_col(const lce_report_table *t, const char *name)
{
    int i;
    for (i = 0; i < t->n_cols; i++)
        if (strcmp(t->names[i], name) == 0)
            return i;
    return -1;
}

/* What read_line found. */
enum { LN_OK, LN_EOF, LN_LONG, LN_NUL, LN_NONL, LN_ERR };

/* Reads one line of f into buf (n bytes) without its newline and a final
 * carriage return.  LN_EOF at the end of the file; LN_NONL for a last
 * line without a newline (lce writes every line whole, so the file was
 * cut); LN_LONG, LN_NUL and LN_ERR as read_error() words them. */
static int read_line(FILE *f, char *buf, size_t n)
{
    size_t k = 0;
    int c;
    while ((c = getc(f)) != EOF && c != '\n') {
        if (c == '\0' || k + 1 >= n) {
            buf[k] = '\0';
            return c == '\0' ? LN_NUL : LN_LONG;
        }
        buf[k++] = (char)c;
    }
    buf[k] = '\0';
    if (c == EOF)
        return ferror(f) ? LN_ERR : k == 0 ? LN_EOF : LN_NONL;
    if (k > 0 && buf[k - 1] == '\r')
        buf[k - 1] = '\0';
    return LN_OK;
}

/* The message for a read_line status other than LN_OK / LN_EOF at line
 * ln of path. */
static int read_error(lce_diag *d, const char *path, long ln, int st,
                      size_t n)
{
    if (st == LN_ERR)
        return lce_diag_set(d, LCE_ERR_IO, "%s:%ld: read error", path, ln);
    if (st == LN_LONG)
        return lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: line longer than "
                            "%d characters", path, ln, (int)n - 1);
    if (st == LN_NUL)
        return lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: NUL byte", path, ln);
    return lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: last line has no "
                        "newline (file truncated)", path, ln);
}

/* The header line: the column names, each non-empty and unique. */
static int csv_header(const char *path, char *line, lce_report_table *t,
                      lce_diag *d)
{
    char *p = line;
    for (;;) {
        char *c = strchr(p, ',');
        size_t n = c ? (size_t)(c - p) : strlen(p);
        if (t->n_cols == LCE_REPORT_MAX_COLS)
            return lce_diag_set(d, LCE_ERR_CAPACITY, "%s:1: more than %d "
                                "columns (LCE_REPORT_MAX_COLS)", path,
                                LCE_REPORT_MAX_COLS);
        if (n == 0 || n >= sizeof t->names[0])
            return lce_diag_set(d, LCE_ERR_PARSE, "%s:1: column %d has %s "
                                "name", path, t->n_cols + 1,
                                n == 0 ? "an empty" : "a too long (> 39 "
                                                      "characters)");
        memcpy(t->names[t->n_cols], p, n);
        t->names[t->n_cols][n] = '\0';
        if (lce_report_col(t, t->names[t->n_cols]) >= 0)
            return lce_diag_set(d, LCE_ERR_PARSE, "%s:1: column %d repeats "
                                "the name '%s'", path, t->n_cols + 1,
                                t->names[t->n_cols]);
        t->n_cols++;
        if (c == NULL)
            return LCE_OK;
        p = c + 1;
    }
}

/* One data row (line ln): exactly n_cols numbers. */
static int csv_row(const char *path, long ln, const char *line,
                   lce_report_table *t, lce_diag *d)
{
    const char *p;
    int k, n = 1;
    for (p = line; *p != '\0'; p++)
        n += *p == ',';
    if (n != t->n_cols)
        return lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: %d columns, the "
                            "header has %d", path, ln, n, t->n_cols);
    if (t->n_rows == LCE_MAX_SAMPLES)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: more than %d rows "
                            "(LCE_MAX_SAMPLES)", path, LCE_MAX_SAMPLES);
    p = line;
    for (k = 0; k < t->n_cols; k++) {
        char *end;
        double v;
        errno = 0;
        v = strtod(p, &end);
        if (end == p || errno == ERANGE || (*end != ',' && *end != '\0') ||
            !isfinite(v)) {
            /* lce run writes finite numbers only (a failed run's last row
             * is its restored state), so nan or inf is damage */
            size_t w = strcspn(p, ",");
            return lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: column %d (%s) "
                                "is not a finite number: '%.*s'", path, ln,
                                k + 1, t->names[k], w > 40 ? 40 : (int)w, p);
        }
        t->v[t->n_rows][k] = v;
        p = *end == ',' ? end + 1 : end;
    }
    t->n_rows++;
    return LCE_OK;
}

int lce_report_read_csv(const char *path, lce_report_table *t, lce_diag *d)
{
    char line[LCE_REPORT_LINE];
    FILE *f = fopen(path, "rb");
    long ln = 1;
    int st, rc;
    t->n_rows = t->n_cols = 0;
    if (f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open", path);
    st = read_line(f, line, sizeof line);
    if (st == LN_EOF)
        rc = lce_diag_set(d, LCE_ERR_PARSE, "%s: empty (no header)", path);
    else if (st != LN_OK)
        rc = read_error(d, path, 1, st, sizeof line);
    else
        rc = csv_header(path, line, t, d);
    while (rc == LCE_OK && (st = read_line(f, line, sizeof line)) == LN_OK) {
        ln++;
        if (line[0] != '\0')
            rc = csv_row(path, ln, line, t, d);
    }
    if (rc == LCE_OK && st != LN_EOF)
        rc = read_error(d, path, ln + 1, st, sizeof line);
    fclose(f);
    return rc;
}

/* ---- curves ---- */

/* Least-squares slope of y on x over rows with x in [a, b]; NAN if fewer
 * than 3 rows. */
static double ls_slope(const double *x, const double *y, int n, int stride,
                       double a, double b)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, det;
    int i, m = 0;
    for (i = 0; i < n; i++) {
        double u = x[i * stride], v = y[i * stride];
        if (u < a || u > b || !isfinite(v))
            continue;
        sx += u;
        sy += v;
        sxx += u * u;
        sxy += u * v;
        m++;
    }
    if (m < 3)
        return NAN;
    det = m * sxx - sx * sx;
    return det > 0 ? (m * sxy - sx * sy) / det : NAN;
}

void lce_report_plateau(const double *strain, const double *stress, int n,
                        int stride, double *slope0, double *start,
                        double *end)
{
    int i;
    *start = *end = -1;
    *slope0 = ls_slope(strain, stress, n, stride, 0.005, 0.03);
    if (!(*slope0 > 0))
        return;
    for (i = 0; i < n; i++) {
        double e = strain[i * stride];
        double s = ls_slope(strain, stress, n, stride, e - 0.005, e + 0.005);
        if (*start < 0) {
            if (e > 0.02 && s < 0.25 * *slope0)
                *start = e;
        } else if (e >= *start + 0.01 && s > 0.5 * *slope0) {
            *end = e;
            return;
        }
    }
}

/* ---- the runs ---- */

typedef struct run_info {
    const char *name;     /* directory under DIR */
    const char *label;    /* what it is */
} run_info;

enum { R_90, R_80, R_70, R_60, R_FAST, R_DISK, R_90J, R_FASTJ, R_HALF,
       R_FINE, R_DISKJ, R_GRIP4, R_GRIP8, R_GRIP16,
       /* FIDELITY=paper (issue 23): the other angles with vol_mode=j, the
        * rate series, the locking-free element, the mesh check */
       R_80J, R_70J, R_60J, R_V5, R_V1, R_V02, R_ANP, R_MED, R_COARSE,
       R_NMAIN };

static const run_info main_runs[R_NMAIN] = {
    {"film90", "90 deg, paper's SVK model"},
    {"film80", "80 deg"},
    {"film70", "70 deg"},
    {"film60", "60 deg"},
    {"film90_fast", "90 deg, 5 x faster"},
    {"disk", "disk, radial pull"},
    {"film90_j", "90 deg, vol_mode=j"},
    {"film90_fast_j", "90 deg, 5 x faster, vol_mode=j"},
    {"film90_half", "90 deg, half speed (fidelity check)"},
    {"film90_fine", "90 deg, finer mesh (fidelity check)"},
    {"disk_j", "disk, vol_mode=j"},
    {"disk_grip4", "disk pulled by 4 grips, quasi-static"},
    {"disk_grip8", "disk pulled by 8 grips, quasi-static"},
    {"disk_grip16", "disk pulled by 16 grips, quasi-static"},
    {"film80_j", "80 deg, vol_mode=j"},
    {"film70_j", "70 deg, vol_mode=j"},
    {"film60_j", "60 deg, vol_mode=j"},
    {"film90_v5", "90 deg, vol_mode=j, dynamic at 5 m/s"},
    {"film90_v1", "90 deg, vol_mode=j, dynamic at 1 m/s"},
    {"film90_v02", "90 deg, vol_mode=j, dynamic at 0.2 m/s"},
    {"film90_anp", "90 deg, vol_mode=j, element=anp (locking-free)"},
    {"film90_medium", "90 deg, vol_mode=j, film_medium (mesh check)"},
    {"film90_coarse", "90 deg, vol_mode=j, film_coarse (mesh check)"},
};

/* The rate series (FIDELITY=paper), fastest first; its limit v -> 0 is
 * the quasi-static film90_j. */
static const int rate_runs[] = {R_V5, R_V1, R_V02};
#define N_RATE ((int)(sizeof rate_runs / sizeof rate_runs[0]))

/* The disk runs (no paper speed; the radial-order table). */
static const int disk_runs[] = {R_DISK, R_DISKJ, R_GRIP4, R_GRIP8, R_GRIP16};
#define N_DISK ((int)(sizeof disk_runs / sizeof disk_runs[0]))

static int is_disk(int i)
{
    int k;
    for (k = 0; k < N_DISK; k++)
        if (disk_runs[k] == i)
            return 1;
    return 0;
}

#define N_SENS 9
static const run_info sens_runs[N_SENS] = {
    {"sens_base", "base (film90's settings to 25%: S=1, eta=0.5 Pa s, "
                  "clamp_depth=0, frank_mode=area, rho=1000)"},
    {"sens_S08", "S = 0.8"},
    {"sens_eta025", "eta = 0.25 Pa s"},
    {"sens_eta2", "eta = 2 Pa s"},
    {"sens_clamp100", "clamp_depth = 0.1 mm"},
    {"sens_pair", "frank_mode = pair (gamma_pair 1e-13 J)"},
    {"sens_off", "frank_mode = off"},
    {"sens_rho4", "rho = 4000 kg/m^3"},
    {"sens_speed01", "speed = 0.1 m/s"},
};

/* What the report derives from one run. */
typedef struct metrics {
    int present, has_analysis;
    char absent[32];         /* a run without results: "not run", or
                                "failed (exit N)" from DIR/<run>/exit_code */
    char status[32], mesh[160], title[160];
    char why[24];            /* the stop's cause in brief, from stop_reason */
    char solver[16];         /* summary.txt's solver (optional key):
                                dynamic, fire, lbfgs; "" = dynamic */
    char element[16];        /* summary.txt's element (optional): plain,
                                anp; "" = plain */
    long qs_unconverged;     /* quasi-static increments left unbalanced
                                (optional key; 0 for a dynamic run) */
    long tets;
    double speed, mass_scale, cpu_s, wall_s, final_strain, dt;
    double onset_sin2;       /* <sin^2 phi> > 0.05 */
    double onset_rot;        /* rot_frac > 0.01 */
    double onset_rot_y, onset_rot_x;
    double thr_ratio;        /* <sin^2>(e_on / 2) / <sin^2>(e_on) */
    double first_stripes;    /* n_stripes >= 2 with line_sensed >= 0.5 */
    double striped;          /* >= 2 stripes covering >= 90% of the line,
                                rot_frac >= 0.5 */
    int max_stripes;
    double at_strain;        /* where the widths below are taken */
    int n_at;
    double w_mean, w_centre, w_edge, w_dft;
    double slope0, plat_start, plat_end;
    double mono;             /* aligned_frac >= 0.75 after the onset */
    double clamp_l, clamp_r, centre_end;
    double peak, peak_strain, dip, overshoot;
    double radial0, radial_end;
    double sin2_end, stress_end;
} metrics;

/* The number v of key at line ln of path, finite, into *x. */
static int summary_number(const char *path, long ln, const char *key,
                          const char *v, double *x, lce_diag *d)
{
    char *end;
    errno = 0;
    *x = strtod(v, &end);
    if (end == v || *end != '\0' || errno == ERANGE || !isfinite(*x))
        return lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: bad number '%.40s' "
                            "for key '%s'", path, ln, v, key);
    return LCE_OK;
}

/* The keys of summary.txt the report uses (every one is written by
 * src/run.c's write_summary, so each must be there); the others are the
 * run's numbers the report does not show and are passed over. */
enum { S_STATUS, S_TITLE, S_MESH, S_TETS, S_ROWS, S_STRAIN, S_CPU, S_WALL,
       S_DT, S_SPEED, S_MASS, S_N };
static const char *const summary_keys[S_N] = {
    "status", "title", "mesh", "tets", "rows", "final_strain", "cpu_time_s",
    "wall_time_s", "dt_s", "speed_m_per_s", "mass_scale"};

/* Reads the "key: value" lines of path (DIR/<run>/summary.txt) into m;
 * *rows = its row count of series.csv. */
static int read_summary(const char *path, metrics *m, long *rows,
                        lce_diag *d)
{
    char line[LCE_REPORT_LINE];
    double *num[S_N] = {NULL};
    long seen[S_N] = {0}, ln = 0;
    int k, st, rc = LCE_OK;
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open", path);
    num[S_STRAIN] = &m->final_strain;
    num[S_CPU] = &m->cpu_s;
    num[S_WALL] = &m->wall_s;
    num[S_DT] = &m->dt;
    num[S_SPEED] = &m->speed;
    num[S_MASS] = &m->mass_scale;
    while (rc == LCE_OK && (st = read_line(f, line, sizeof line)) == LN_OK) {
        char *c, *v, *end;
        ln++;
        if (line[0] == '\0' || line[0] == '#')
            continue;
        c = strchr(line, ':');
        if (c == NULL) {
            rc = lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: expected 'key: "
                              "value', no ':' in '%.40s'", path, ln, line);
            break;
        }
        *c = '\0';
        for (v = c + 1; *v == ' '; v++)
            ;
        for (k = 0; k < S_N && strcmp(line, summary_keys[k]) != 0; k++)
            ;
        if (k == S_N) {
            if (strcmp(line, "stop_reason") == 0) /* optional (not ok) */
                snprintf(m->why, sizeof m->why, "%s",
                         strstr(v, "det F <= 0") != NULL ? "det F -> 0"
                         : strstr(v, "blow-up") != NULL  ? "blow-up"
                         : strstr(v, "non-finite") != NULL
                             ? "non-finite state"
                             : "");
            if (strcmp(line, "solver") == 0)
                snprintf(m->solver, sizeof m->solver, "%s", v);
            if (strcmp(line, "element") == 0)
                snprintf(m->element, sizeof m->element, "%s", v);
            if (strcmp(line, "qs_increments_unconverged") == 0)
                m->qs_unconverged = strtol(v, NULL, 10);
            continue;
        }
        if (seen[k]) {
            rc = lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: duplicate key '%s' "
                              "(first at line %ld)", path, ln, line,
                              seen[k]);
            break;
        }
        seen[k] = ln;
        if (num[k] != NULL) {
            rc = summary_number(path, ln, line, v, num[k], d);
        } else if (k == S_STATUS) {
            if (strcmp(v, "ok") != 0 && strcmp(v, "unstable") != 0 &&
                strcmp(v, "failed") != 0)
                rc = lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: bad status "
                                  "'%.40s' (one of ok|unstable|failed)",
                                  path, ln, v);
            snprintf(m->status, sizeof m->status, "%s", v);
        } else if (k == S_TITLE) {
            snprintf(m->title, sizeof m->title, "%s", v);
        } else if (k == S_MESH) {
            snprintf(m->mesh, sizeof m->mesh, "%s", v);
        } else {                       /* tets, rows: counts */
            long x;
            errno = 0;
            x = strtol(v, &end, 10);
            if (end == v || *end != '\0' || errno == ERANGE || x < 0 ||
                (k == S_TETS && x == 0))
                rc = lce_diag_set(d, LCE_ERR_PARSE, "%s:%ld: bad count "
                                  "'%.40s' for key '%s'", path, ln, v, line);
            if (k == S_TETS)
                m->tets = x;
            else
                *rows = x;
        }
    }
    if (rc == LCE_OK && st != LN_EOF)
        rc = read_error(d, path, ln + 1, st, sizeof line);
    fclose(f);
    for (k = 0; rc == LCE_OK && k < S_N; k++)
        if (!seen[k])
            rc = lce_diag_set(d, LCE_ERR_PARSE, "%s: no '%s' line (not a "
                              "summary written by lce run)", path,
                              summary_keys[k]);
    return rc;
}

/* The value of column c at row i, NAN if the column is missing. */
static double val(const lce_report_table *t, int i, int c)
{
    return c >= 0 && i >= 0 && i < t->n_rows ? t->v[i][c] : NAN;
}

/* Row of t whose strain is nearest e. */
static int row_near(const lce_report_table *t, int ce, double e)
{
    int i, best = -1;
    double bd = HUGE_VAL;
    for (i = 0; i < t->n_rows; i++) {
        double dd = fabs(val(t, i, ce) - e);
        if (dd < bd) {
            bd = dd;
            best = i;
        }
    }
    return best;
}

/* 1 if path can be opened for reading, 0 if it is not there (nor its
 * directory), else LCE_ERR_IO (there but unreadable). */
static int probe(const char *path, lce_diag *d)
{
    FILE *f;
    errno = 0;
    f = fopen(path, "rb");
    if (f != NULL) {
        fclose(f);
        return 1;
    }
    if (errno == ENOENT || errno == ENOTDIR)
        return 0;
    return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open (%s)", path,
                        strerror(errno));
}

/* Reads the CSV file path into t: at least one data row and the n columns
 * names[] (their indices into idx[]). */
static int read_table(const char *path, lce_report_table *t,
                      const char *const *names, int *idx, int n, lce_diag *d)
{
    int k, rc = lce_report_read_csv(path, t, d);
    if (rc != LCE_OK)
        return rc;
    if (t->n_rows == 0)
        return lce_diag_set(d, LCE_ERR_PARSE, "%s: no data rows (header "
                            "only)", path);
    for (k = 0; k < n; k++) {
        idx[k] = lce_report_col(t, names[k]);
        if (idx[k] < 0)
            return lce_diag_set(d, LCE_ERR_PARSE, "%s:1: no column '%s'",
                                path, names[k]);
    }
    return LCE_OK;
}

/* The columns the report reads from series.csv and analysis.csv. */
static const char *const series_cols[3] = {"strain", "stress_Pa", "sin2phi"};
#define N_ACOLS 15
static const char *const analysis_cols[N_ACOLS] = {
    "strain", "rot_frac", "aligned_frac", "n_stripes", "line_sensed",
    "stripe_width_m", "stripe_width_centre_m", "stripe_width_edge_m",
    "dft_stripe_width_m", "rot_y", "rot_x", "sin2_clamp_left",
    "sin2_clamp_right", "sin2_centre", "radial_order"};

/* Reads and checks the three files of run directory DIR/name into m (its
 * summary) and wk's tables.  None of them there: the run was not run
 * (m->present = 0, LCE_OK).  Some there, others not, or any of them
 * unreadable or malformed: an error naming the file (a run leaves all
 * three: src/run.c writes each atomically, also when the run fails). */
static int read_run(const char *dir, const char *name, lce_report_work *wk,
                    metrics *m, lce_diag *d)
{
    static const char *const file[3] = {"series.csv", "analysis.csv",
                                        "summary.txt"};
    char path[3][600];
    int there[3], k, rc, n_there = 0, cols[N_ACOLS];
    long rows = -1;
    for (k = 0; k < 3; k++) {
        snprintf(path[k], sizeof path[k], "%s/%s/%s", dir, name, file[k]);
        there[k] = probe(path[k], d);
        if (there[k] < 0)
            return there[k];
        n_there += there[k];
    }
    if (n_there == 0)
        return LCE_OK;
    for (k = 0; k < 3; k++)
        if (!there[k])
            return lce_diag_set(d, LCE_ERR_IO, "%s: missing, but the run's "
                                "%s is there (an incomplete run: remove "
                                "%s/%s and run make paper again)", path[k],
                                file[there[0] ? 0 : there[1] ? 1 : 2], dir,
                                name);
    rc = read_summary(path[2], m, &rows, d);
    if (rc == LCE_OK)
        rc = read_table(path[0], &wk->series, series_cols, cols, 3, d);
    if (rc == LCE_OK && wk->series.n_rows != rows)
        rc = lce_diag_set(d, LCE_ERR_PARSE, "%s: %d data rows, %s says %ld "
                          "(truncated, or from another run)", path[0],
                          wk->series.n_rows, file[2], rows);
    if (rc == LCE_OK)
        rc = read_table(path[1], &wk->analysis, analysis_cols, cols, N_ACOLS,
                        d);
    /* n_stripes is a count of runs along the line of LCE_ANALYSIS_LINE
     * points; anything else is damage (and converting a huge number to int
     * would be undefined) */
    for (k = 0; rc == LCE_OK && k < wk->analysis.n_rows; k++) {
        const double v = wk->analysis.v[k][cols[3]];
        if (!(v >= 0 && v <= LCE_ANALYSIS_LINE && v == floor(v)))
            rc = lce_diag_set(d, LCE_ERR_PARSE, "%s: data row %d: "
                              "n_stripes %.6g is not a count (a whole "
                              "number, 0 to %d)", path[1], k + 1, v,
                              LCE_ANALYSIS_LINE);
    }
    if (rc == LCE_OK)
        m->present = m->has_analysis = 1;
    return rc;
}

/* A run without results: its exit code, if make paper recorded one in
 * DIR/name/exit_code (the recipe writes `lce run`'s exit status there, so
 * a run refused with a usage or I/O error reads "failed (exit 3)", not
 * "not run"); no such file: "not run". */
static int read_exit_code(const char *dir, const char *name, metrics *m,
                          lce_diag *d)
{
    char path[600], line[32], *end;
    long code;
    int st;
    FILE *f;
    snprintf(m->absent, sizeof m->absent, "not run");
    snprintf(path, sizeof path, "%s/%s/exit_code", dir, name);
    st = probe(path, d);
    if (st <= 0)
        return st;
    f = fopen(path, "rb");
    if (f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open", path);
    st = read_line(f, line, sizeof line);
    fclose(f);
    if (st != LN_OK)
        return read_error(d, path, 1, st, sizeof line);
    errno = 0;
    code = strtol(line, &end, 10);
    if (end == line || *end != '\0' || line[0] == '-' || line[0] == '+' ||
        errno == ERANGE || code > 255)
        return lce_diag_set(d, LCE_ERR_PARSE, "%s:1: bad exit code "
                            "'%.20s' (a number 0 to 255)", path, line);
    if (code != 0)
        snprintf(m->absent, sizeof m->absent, "failed (exit %d)", (int)code);
    return LCE_OK;
}

/* Derives the metrics of run directory DIR/name (read_run's checks
 * first). */
static int measure_run(const char *dir, const char *name,
                       lce_report_work *wk, metrics *m, lce_obs *plot,
                       int *plot_n, lce_diag *d)
{
    lce_report_table *s = &wk->series, *a = &wk->analysis;
    int ce, cs, cp, i, ae, arot, astr, asen, aw, awc, awe, adft, ay, ax;
    int aal, acl, acr, acc, arad, ipk = -1, rc;
    memset(m, 0, sizeof *m);
    m->onset_sin2 = m->onset_rot = m->first_stripes = m->striped = -1;
    m->mono = m->plat_start = m->plat_end = m->at_strain = -1;
    m->thr_ratio = m->overshoot = NAN;
    snprintf(m->status, sizeof m->status, "not run");
    snprintf(m->absent, sizeof m->absent, "not run");
    rc = read_run(dir, name, wk, m, d);
    if (rc == LCE_OK && !m->present)
        rc = read_exit_code(dir, name, m, d);
    if (rc != LCE_OK || !m->present)
        return rc;
    ce = lce_report_col(s, "strain");
    cs = lce_report_col(s, "stress_Pa");
    cp = lce_report_col(s, "sin2phi");
    if (plot != NULL) {
        *plot_n = 0;
        for (i = 0; i < s->n_rows && i < LCE_MAX_SAMPLES; i++) {
            memset(&plot[i], 0, sizeof plot[i]);
            plot[i].strain = val(s, i, ce);
            plot[i].stress = val(s, i, cs);
            plot[i].sin2phi = val(s, i, cp);
            (*plot_n)++;
        }
    }
    lce_report_plateau(&s->v[0][ce], &s->v[0][cs], s->n_rows,
                       LCE_REPORT_MAX_COLS, &m->slope0, &m->plat_start,
                       &m->plat_end);
    for (i = 0; i < s->n_rows; i++)
        if (val(s, i, cp) > 0.05) {
            int h;
            m->onset_sin2 = val(s, i, ce);
            h = row_near(s, ce, 0.5 * m->onset_sin2);
            m->thr_ratio = val(s, h, cp) / val(s, i, cp);
            break;
        }
    /* the first stress peak (overshoot) and the dip after it */
    {
        double lim = m->plat_start > 0 ? m->plat_start + 0.03 : 0.15;
        m->peak = -HUGE_VAL;
        for (i = 0; i < s->n_rows; i++)
            if (val(s, i, ce) <= lim && val(s, i, cs) > m->peak) {
                m->peak = val(s, i, cs);
                m->peak_strain = val(s, i, ce);
                ipk = i;
            }
        m->dip = m->peak;
        for (i = ipk + 1; i >= 1 && i < s->n_rows; i++)
            if (val(s, i, ce) <= m->peak_strain + 0.05 &&
                val(s, i, cs) < m->dip)
                m->dip = val(s, i, cs);
        m->overshoot = m->peak - m->dip;
    }
    m->sin2_end = val(s, s->n_rows - 1, cp);
    m->stress_end = val(s, s->n_rows - 1, cs);

    ae = lce_report_col(a, "strain");
    arot = lce_report_col(a, "rot_frac");
    aal = lce_report_col(a, "aligned_frac");
    astr = lce_report_col(a, "n_stripes");
    asen = lce_report_col(a, "line_sensed");
    aw = lce_report_col(a, "stripe_width_m");
    awc = lce_report_col(a, "stripe_width_centre_m");
    awe = lce_report_col(a, "stripe_width_edge_m");
    adft = lce_report_col(a, "dft_stripe_width_m");
    ay = lce_report_col(a, "rot_y");
    ax = lce_report_col(a, "rot_x");
    acl = lce_report_col(a, "sin2_clamp_left");
    acr = lce_report_col(a, "sin2_clamp_right");
    acc = lce_report_col(a, "sin2_centre");
    arad = lce_report_col(a, "radial_order");
    for (i = 0; i < a->n_rows; i++) {
        double e = val(a, i, ae);
        int ns = (int)val(a, i, astr);
        if (m->onset_rot < 0 && val(a, i, arot) > 0.01) {
            m->onset_rot = e;
            m->onset_rot_y = val(a, i, ay);
            m->onset_rot_x = val(a, i, ax);
        }
        if (val(a, i, asen) >= 0.5 && ns > m->max_stripes)
            m->max_stripes = ns;
        if (m->first_stripes < 0 && ns >= 2 && val(a, i, asen) >= 0.5)
            m->first_stripes = e;
        if (m->striped < 0 && ns >= 2 && val(a, i, asen) >= 0.9 &&
            val(a, i, arot) >= 0.5)
            m->striped = e;
        if (m->mono < 0 && m->onset_rot >= 0 && val(a, i, aal) >= 0.75)
            m->mono = e;
    }
    m->at_strain = m->striped >= 0 ? m->striped : m->first_stripes;
    if (m->at_strain >= 0) {
        int r = row_near(a, ae, m->at_strain);
        m->n_at = (int)val(a, r, astr);
        m->w_mean = val(a, r, aw);
        m->w_centre = val(a, r, awc);
        m->w_edge = val(a, r, awe);
        m->w_dft = val(a, r, adft);
    }
    i = a->n_rows - 1;
    m->clamp_l = val(a, i, acl);
    m->clamp_r = val(a, i, acr);
    m->centre_end = val(a, i, acc);
    m->radial0 = val(a, 0, arad);
    m->radial_end = val(a, i, arad);
    return LCE_OK;
}

/* ---- Markdown helpers ---- */

/* A strain as a percentage, or a word. */
static const char *pct(char *b, size_t n, double e)
{
    if (e < 0 || !isfinite(e))
        snprintf(b, n, "none");
    else
        snprintf(b, n, "%.2f%%", 100.0 * e);
    return b;
}

static const char *um(char *b, size_t n, double x)
{
    if (!(x > 0) || !isfinite(x))
        snprintf(b, n, "-");
    else
        snprintf(b, n, "%.0f um", 1e6 * x);
    return b;
}

static const char *where_y(double ry)
{
    return ry > 0.6 ? "free edges" : ry < 0.4 ? "centre line" : "spread";
}

static const char *where_x(double rx)
{
    return rx > 0.6 ? "near the clamps" : rx < 0.4 ? "mid-length" :
                                                     "along the length";
}

static int file_exists(const char *p)
{
    FILE *f = fopen(p, "rb");
    if (f == NULL)
        return 0;
    fclose(f);
    return 1;
}

/* The status of a run in words, with the strain it stopped at. */
static const char *status(char *b, size_t n, const metrics *m)
{
    if (!m->present)
        snprintf(b, n, "%s", m->absent);
    else if (strcmp(m->status, "ok") == 0)
        snprintf(b, n, "ok to %.1f%%", 100 * m->final_strain);
    else if (m->why[0] != '\0')
        snprintf(b, n, "%s at %.2f%% (%s)", m->status,
                 100 * m->final_strain, m->why);
    else
        snprintf(b, n, "%s at %.2f%%", m->status, 100 * m->final_strain);
    return b;
}

/* The onset of a run: rot_frac > 1% and where. */
static const char *onset(char *b, size_t n, const metrics *m)
{
    char t[32];
    if (!m->present)
        snprintf(b, n, "%s", m->absent);
    else if (m->onset_rot < 0)
        snprintf(b, n, "none");
    else
        snprintf(b, n, "%s (%s, %s; rot_y %.2f, rot_x %.2f)",
                 pct(t, sizeof t, m->onset_rot), where_y(m->onset_rot_y),
                 where_x(m->onset_rot_x), m->onset_rot_y, m->onset_rot_x);
    return b;
}

/* Whether the clamp regions stayed unrotated at the end of a run. */
static const char *clamps(char *b, size_t n, const metrics *m)
{
    if (!m->has_analysis)
        snprintf(b, n, "%s", m->absent);
    else
        snprintf(b, n, "%s (clamps %.2f / %.2f, centre %.2f)",
                 m->clamp_l < 0.5 * m->centre_end &&
                         m->clamp_r < 0.5 * m->centre_end
                     ? "yes" : "no",
                 m->clamp_l, m->clamp_r, m->centre_end);
    return b;
}

static int has_threshold(const metrics *m)
{
    return m->onset_sin2 > 0 && m->thr_ratio < 0.05;
}

/* The cells of the paper's table (paper_table), one function a row: the
 * row's number of one run in words. */
typedef const char *(*cell_fn)(char *b, size_t n, const metrics *m);

static const char *cell_sin2(char *b, size_t n, const metrics *m)
{
    return pct(b, n, m->onset_sin2);
}

static const char *cell_striped(char *b, size_t n, const metrics *m)
{
    return pct(b, n, m->striped);
}

static const char *cell_count(char *b, size_t n, const metrics *m)
{
    char t[32];
    snprintf(b, n, "%d (at %s)", m->n_at, pct(t, sizeof t, m->at_strain));
    return b;
}

static const char *cell_width(char *b, size_t n, const metrics *m)
{
    char t1[32], t2[32], t3[32];
    snprintf(b, n, "%s (mean %s, DFT %s)", um(t1, sizeof t1, m->w_centre),
             um(t2, sizeof t2, m->w_mean), um(t3, sizeof t3, m->w_dft));
    return b;
}

static const char *cell_edges(char *b, size_t n, const metrics *m)
{
    char t1[32], t2[32];
    snprintf(b, n, "%s (edge %s / centre %s)",
             m->w_edge > 1.1 * m->w_centre && m->w_centre > 0 ? "yes" : "no",
             um(t1, sizeof t1, m->w_edge), um(t2, sizeof t2, m->w_centre));
    return b;
}

static const char *cell_plat_start(char *b, size_t n, const metrics *m)
{
    return pct(b, n, m->plat_start);
}

static const char *cell_plat_end(char *b, size_t n, const metrics *m)
{
    if (m->plat_start >= 0 && m->plat_end < 0)
        snprintf(b, n, "not before the run's end (%.1f%%)",
                 100 * m->final_strain);
    else
        pct(b, n, m->plat_end);
    return b;
}

static const char *cell_mono(char *b, size_t n, const metrics *m)
{
    return pct(b, n, m->mono);
}

/* The basename of a mesh path without ".lcem" ("film_paper"), into b. */
static const char *mesh_name(char *b, size_t n, const char *mesh)
{
    const char *s = strrchr(mesh, '/');
    size_t k;
    s = s != NULL ? s + 1 : mesh;
    k = strlen(s);
    if (k > 5 && strcmp(s + k - 5, ".lcem") == 0)
        k -= 5;
    snprintf(b, n, "%.*s", (int)k, s);
    return b;
}

/* The paper's 90-degree numbers beside film90's, film90_j's and, when a
 * 90-degree SVK run other than film90 ran on the paper's mesh (index pm,
 * else -1), that run's. */
static void paper_table(FILE *f, const metrics *mm, int pm)
{
    static const struct {
        const char *q, *paper;
        cell_fn fn;
    } rows[] = {
        {"run", "-", status},
        {"rotation begins (rotated volume > 1%), where",
         "8.5%, at the free edges", onset},
        {"<sin^2 phi> > 0.05", "(Fig. 2: at the plateau's start)",
         cell_sin2},
        {"whole film striped (>= 2 stripes covering >= 90% of the "
         "mid-length line, rotated volume >= 50%)", "9%", cell_striped},
        {"stripes across the width at mid-length",
         "(~20 in Fig. 1: 0.5 mm / 25 um)", cell_count},
        {"stripe width near the centre", "~25 um", cell_width},
        {"stripes wider near the free edges", "yes, slightly", cell_edges},
        {"plateau starts (slope < 25% of the initial slope)", "~8.5%",
         cell_plat_start},
        {"plateau ends (slope back above 50%)", "over 30%", cell_plat_end},
        {"monodomain again (>= 75% of the volume within 18 deg of x)", "35%",
         cell_mono},
        {"clamp regions stay unrotated (mean sin^2 phi within 0.1 mm of "
         "each clamp vs the central half, at the run's end)",
         "yes (near the clamps the director does not fully realign)",
         clamps},
    };
    const metrics *col[3];
    char b[160], mn[64];
    size_t r;
    int k, nc = 2;
    col[0] = &mm[R_90];
    col[1] = &mm[R_90J];
    if (pm >= 0 && pm != R_90)
        col[nc++] = &mm[pm];
    fprintf(f, "## The paper's numbers beside ours (90 degrees)\n\n");
    fprintf(f, "| quantity | paper | this code: SVK (the paper's model%s) | "
               "this code: vol_mode=j |", pm == R_90 ? "; on the paper's "
               "mesh" : "");
    if (nc == 3)
        fprintf(f, " this code: SVK on the paper's mesh (%s, %s) |",
                main_runs[pm].name, mesh_name(mn, sizeof mn, mm[pm].mesh));
    fprintf(f, "\n|---|---|---|---|%s\n", nc == 3 ? "---|" : "");
    for (r = 0; r < sizeof rows / sizeof rows[0]; r++) {
        fprintf(f, "| %s | %s |", rows[r].q, rows[r].paper);
        for (k = 0; k < nc; k++)
            fprintf(f, " %s |", rows[r].fn(b, sizeof b, col[k]));
        fprintf(f, "\n");
    }
}

/* The 90-degree SVK run on the paper's mesh (film_paper): film90,
 * film90_fine or film90_half, whichever ran on it first in that order;
 * -1 if none did (which runs exist depends on make paper's FIDELITY). */
static int paper_mesh_run(const metrics *mm)
{
    static const int cand[3] = {R_90, R_FINE, R_HALF};
    char mn[64];
    int k;
    for (k = 0; k < 3; k++)
        if (mm[cand[k]].present &&
            strcmp(mesh_name(mn, sizeof mn, mm[cand[k]].mesh),
                   "film_paper") == 0)
            return cand[k];
    return -1;
}

/* 1 if the run was quasi-static (solver fire or lbfgs). */
static int is_qs(const metrics *m)
{
    return m->solver[0] != '\0' && strcmp(m->solver, "dynamic") != 0;
}

/* 1 if a run is to be listed: it has results, or make paper recorded a
 * failure for it.  The runs of another fidelity ("not run") are named
 * once, below the table, not given a row each. */
static int listed(const metrics *m)
{
    return m->present || strcmp(m->absent, "not run") != 0;
}

/* Writes the fidelity table of the main runs. */
static void fidelity_table(FILE *f, const metrics *mm, double *cpu_total)
{
    int i, n_not = 0;
    fprintf(f, "| run | what | mesh (tets) | element | speed (x paper) | "
               "mass scale | dt | status | CPU s | wall s |\n");
    fprintf(f, "|---|---|---|---|---|---|---|---|---|---|\n");
    for (i = 0; i < R_NMAIN; i++) {
        const metrics *m = &mm[i];
        char st[96], sp[96], dts[32];
        double paper = i == R_FAST || i == R_FASTJ ? 5e-3 : 1e-3;
        if (!listed(m))
            continue;
        if (!m->present) {
            fprintf(f, "| %s | %s | - | - | - | - | - | %s | - | - |\n",
                    main_runs[i].name, main_runs[i].label, m->absent);
            continue;
        }
        *cpu_total += m->cpu_s;
        if (is_qs(m))
            snprintf(dts, sizeof dts, "-");
        else
            snprintf(dts, sizeof dts, "%.3g s", m->dt);
        if (is_qs(m))
            snprintf(sp, sizeof sp, "quasi-static (%s%s)", m->solver,
                     m->qs_unconverged > 0 ? ", some increments "
                                             "unbalanced" : "");
        else if (is_disk(i))
            snprintf(sp, sizeof sp, "%g m/s (paper: not given)", m->speed);
        else
            snprintf(sp, sizeof sp, "%g m/s (%.0f x)", m->speed,
                     m->speed / paper);
        fprintf(f, "| %s | %s | %s (%ld) | %s | %s | %g | %s | %s | %.0f | "
                   "%.0f |\n", main_runs[i].name, main_runs[i].label,
                m->mesh, m->tets, m->element[0] ? m->element : "plain", sp,
                m->mass_scale, dts, status(st, sizeof st, m), m->cpu_s,
                m->wall_s);
    }
    for (i = 0; i < R_NMAIN; i++)
        if (!listed(&mm[i]))
            fprintf(f, "%s%s", n_not++ ? ", " : "\nNot run (another "
                                                "FIDELITY's runs): ",
                    main_runs[i].name);
    if (n_not)
        fprintf(f, ".\n");
}

/* A short line of key numbers of a 90-degree run for the comparisons. */
static void key_cols(FILE *f, const metrics *m)
{
    char a[32], b[32], c[32], e[32], g[32], h[96];
    if (!m->present) {
        fprintf(f, " %s | | | | | | | |\n", m->absent);
        return;
    }
    fprintf(f, " %s | %s | %s | %d | %s | %s | %.1f | %s |\n",
            pct(a, sizeof a, m->onset_rot), pct(b, sizeof b, m->striped),
            pct(c, sizeof c, m->plat_start), m->n_at,
            um(e, sizeof e, m->w_centre), um(g, sizeof g, m->w_dft),
            m->peak / 1e3, status(h, sizeof h, m));
}

/* Difference row b - a of the key numbers. */
static void diff_cols(FILE *f, const metrics *a, const metrics *b)
{
    if (!a->present || !b->present) {
        fprintf(f, " - | - | - | - | - | - | - | |\n");
        return;
    }
    fprintf(f, " %+.2f | %+.2f | %+.2f | %+d | %+.0f um | %+.0f um | %+.1f |"
               " |\n",
            a->onset_rot >= 0 && b->onset_rot >= 0
                ? 100 * (b->onset_rot - a->onset_rot) : NAN,
            a->striped >= 0 && b->striped >= 0
                ? 100 * (b->striped - a->striped) : NAN,
            a->plat_start >= 0 && b->plat_start >= 0
                ? 100 * (b->plat_start - a->plat_start) : NAN,
            b->n_at - a->n_at, 1e6 * (b->w_centre - a->w_centre),
            1e6 * (b->w_dft - a->w_dft), (b->peak - a->peak) / 1e3);
}

static const char key_head[] =
    "| run | onset (rot > 1%) | whole film striped | plateau start | "
    "stripes on the line | stripe width (centre) | stripe width (DFT) | "
    "peak stress kPa | status |\n|---|---|---|---|---|---|---|---|---|\n";

/* Links to the polariser images a run wrote (the strains the paper
 * shows, and a few more), each followed by the signed-rotation image
 * beside it when there is one: between crossed polarisers the two senses
 * of the stripes look the same, in the rotation image they take two
 * hues (out_png.c). */
static void images(FILE *f, const char *dir, const char *name)
{
    static const char *const at[] = {"0.05", "0.085", "0.09", "0.1", "0.12",
                                     "0.15", "0.2", "0.25", "0.3", "0.35"};
    char path[600];
    size_t i;
    int any = 0;
    for (i = 0; i < sizeof at / sizeof at[0]; i++) {
        snprintf(path, sizeof path, "%s/%s/polariser_e%s.png", dir, name,
                 at[i]);
        if (!file_exists(path))
            continue;
        fprintf(f, "%s[%g%%](%s/polariser_e%s.png)", any ? ", " : "",
                100.0 * strtod(at[i], NULL), name, at[i]);
        snprintf(path, sizeof path, "%s/%s/rotation_e%s.png", dir, name,
                 at[i]);
        if (file_exists(path))
            fprintf(f, " ([senses](%s/rotation_e%s.png))", name, at[i]);
        any = 1;
    }
    if (!any)
        fprintf(f, "(none)");
}

/* Least-squares fit of log d = log c + p log v over the n speeds v[]
 * whose excess d[] over the quasi-static value is positive; returns how
 * many were used (the fit needs 2), *c and *p the law d = c v^p. */
static int power_fit(const double *v, const double *d, int n, double *c,
                     double *p)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int k, m = 0;
    for (k = 0; k < n; k++) {
        double x, y;
        if (!(d[k] > 0) || !(v[k] > 0) || !isfinite(d[k]))
            continue;
        x = log(v[k]);
        y = log(d[k]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        m++;
    }
    if (m < 2 || !(m * sxx - sx * sx > 0))
        return m < 2 ? m : 0;
    *p = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    *c = exp((sy - *p * sx) / m);
    return m;
}

/* Quantity j of the rate series' extrapolation: 0 the rotation onset,
 * 1 the <sin^2 phi> > 0.05 strain, 2 the overshoot (Pa). */
static double rate_quantity(const metrics *m, int j)
{
    return j == 0 ? m->onset_rot : j == 1 ? m->onset_sin2 : m->overshoot;
}

/* The rate series (FIDELITY=paper): each speed's onset and overshoot,
 * the quasi-static run as its v -> 0 limit, and each quantity's excess
 * over that limit fitted by c v^p and carried to the paper's 1 and
 * 5 mm/s. */
static void rate_series(FILE *f, const metrics *mm)
{
    static const char *const qname[3] = {
        "rotation onset (rot > 1%), strain", "<sin^2 phi> > 0.05, strain",
        "overshoot, Pa"};
    const metrics *q0 = &mm[R_90J];
    double v[N_RATE], d[N_RATE];
    char b[96], sp[32], c1[32], c2[32], c3[32], c4[32];
    int k, j;
    fprintf(f, "The rate series: the 90 degree film with vol_mode=j on the "
               "same mesh, dynamically at 5, 1 and 0.2 m/s (5:1 steps, as "
               "the paper's 5 and 1 mm/s), and its limit of zero speed, "
               "the quasi-static film90_j.\n\n");
    fprintf(f, "| run | speed m/s | rotation onset | <sin^2> > 0.05 | "
               "stripes from | peak stress kPa (at) | dip after it kPa | "
               "overshoot kPa | status |\n|---|---|---|---|---|---|---|---|"
               "---|\n");
    for (k = 0; k <= N_RATE; k++) {
        const int r = k < N_RATE ? rate_runs[k] : R_90J;
        const metrics *m = &mm[r];
        if (!m->present) {
            fprintf(f, "| %s | | %s | | | | | | |\n", main_runs[r].name,
                    m->absent);
            continue;
        }
        if (is_qs(m))
            snprintf(sp, sizeof sp, "0 (quasi-static)");
        else
            snprintf(sp, sizeof sp, "%g", m->speed);
        fprintf(f, "| %s | %s | %s | %s | %s | %.1f (%s) | %.1f | %.1f | %s "
                   "|\n", main_runs[r].name,
                sp, pct(c1, sizeof c1, m->onset_rot),
                pct(c2, sizeof c2, m->onset_sin2),
                pct(c3, sizeof c3, m->first_stripes), m->peak / 1e3,
                pct(c4, sizeof c4, m->peak_strain), m->dip / 1e3,
                m->overshoot / 1e3, status(b, sizeof b, m));
    }
    if (!q0->present || !is_qs(q0)) {
        fprintf(f, "\nNo quasi-static film90_j: no extrapolation.\n");
        return;
    }
    fprintf(f, "\nExtrapolated to the paper's speeds: each quantity's "
               "excess over its quasi-static value, fitted by c v^p over "
               "the speeds where it is positive.\n\n| quantity | "
               "quasi-static | fit | at 5 mm/s | at 1 mm/s |\n"
               "|---|---|---|---|---|\n");
    for (j = 0; j < 3; j++) {
        double base = rate_quantity(q0, j);
        double c = 0, p = 0;
        int n;
        for (k = 0; k < N_RATE; k++) {
            const metrics *m = &mm[rate_runs[k]];
            double x = rate_quantity(m, j);
            v[k] = m->speed;
            d[k] = m->present && x >= 0 && base >= 0 ? x - base : NAN;
        }
        n = power_fit(v, d, N_RATE, &c, &p);
        if (n < 2)
            fprintf(f, "| %s | %.4g | fewer than 2 speeds above the "
                       "quasi-static value | - | - |\n", qname[j], base);
        else
            fprintf(f, "| %s | %.4g | excess %.3g v^%.2f (%d speeds) | "
                       "%.4g | %.4g |\n", qname[j], base, c, p, n,
                    base + c * pow(5e-3, p), base + c * pow(1e-3, p));
    }
}

/* ---- figures like the paper's ---- */

/* Strains of one figure. */
#define FIG_MAX_AT 8

/* A figure of the paper made from one run's polariser images
 * (polariser_e<strain>.png, the name src/run.c gives them with "%g"): the
 * strains the paper shows or names (Fig. 1: 8.5% onset, 9% striped, 35%
 * monodomain again, and the coarsening between; Figs 4 and 6 name none,
 * so an even spread over the run). */
typedef struct fig_spec {
    int fig, run, n, cols;
    double at[FIG_MAX_AT];
} fig_spec;

static const fig_spec fig_specs[] = {
    {1, R_90, 6, 2, {0.05, 0.085, 0.09, 0.15, 0.25, 0.35}},
    /* FIDELITY=paper: the SVK film collapses near 21% on film_paper, so
     * Fig. 1's last strains come from the J variant, and from the
     * locking-free element beside it */
    {1, R_90J, 6, 2, {0.05, 0.085, 0.09, 0.15, 0.25, 0.35}},
    {1, R_ANP, 6, 2, {0.05, 0.085, 0.09, 0.15, 0.25, 0.35}},
    {4, R_60, 6, 2, {0.05, 0.1, 0.15, 0.2, 0.25, 0.3}},
    {6, R_DISK, 4, 4, {0.05, 0.1, 0.2, 0.3}},
    {6, R_GRIP4, 4, 4, {0.05, 0.1, 0.2, 0.3}},
    {6, R_GRIP8, 4, 4, {0.05, 0.1, 0.2, 0.3}},
    {6, R_GRIP16, 4, 4, {0.05, 0.1, 0.2, 0.3}},
};
#define N_FIGS ((int)(sizeof fig_specs / sizeof fig_specs[0]))

/* What write_figures did for one (figure, run): written, or the run wrote
 * none of the images; which panels were blank. */
typedef struct fig_done {
    const fig_spec *spec;
    int run, written;
    int missing[FIG_MAX_AT];
} fig_done;

/* A strain as the figures label it: "8.5%". */
static const char *fig_label(char *b, size_t n, double e)
{
    snprintf(b, n, "%g%%", 100 * e);
    return b;
}

/* One figure of spec from run r into DIR/fig<N>_<run>.png (*fd: what was
 * done).  No image of the run at any of the strains: no figure. */
static int write_figure(const char *dir, const fig_spec *spec, int r,
                        const metrics *mm, fig_done *fd, lce_diag *d)
{
    char paths[FIG_MAX_AT][600], labels[FIG_MAX_AT][16], title[160];
    char file[600], mn[64];
    lce_figure_panel p[FIG_MAX_AT];
    lce_figure_info info;
    int k, any = 0, rc;
    fd->spec = spec;
    fd->run = r;
    fd->written = 0;
    for (k = 0; k < spec->n; k++) {
        snprintf(paths[k], sizeof paths[k], "%s/%s/polariser_e%g.png", dir,
                 main_runs[r].name, spec->at[k]);
        p[k].path = paths[k];
        p[k].label = fig_label(labels[k], sizeof labels[k], spec->at[k]);
        fd->missing[k] = !file_exists(paths[k]);
        any |= !fd->missing[k];
    }
    if (!any)
        return LCE_OK;
    snprintf(title, sizeof title, "Fig. %d: %s, %s (%s), crossed "
             "polarisers", spec->fig, main_runs[r].name, main_runs[r].label,
             mesh_name(mn, sizeof mn, mm[r].mesh));
    snprintf(file, sizeof file, "%s/fig%d_%s.png", dir, spec->fig,
             main_runs[r].name);
    rc = lce_figure_write(file, title, p, spec->n, spec->cols, &info, d);
    if (rc != LCE_OK)
        return rc;
    for (k = 0; k < spec->n; k++)
        fd->missing[k] = info.missing[k];
    fd->written = 1;
    return LCE_OK;
}

/* Every figure whose run is there (and Fig. 1 again for the paper-mesh
 * run pm when that is not film90); *n entries of done[]. */
static int write_figures(const char *dir, const metrics *mm, int pm,
                         fig_done *done, int *n, lce_diag *d)
{
    int i, k, rc;
    *n = 0;
    /* every image read through first: a bad one refuses the report before
     * any figure is written */
    for (i = 0; i < N_FIGS; i++) {
        const fig_spec *spec = &fig_specs[i];
        const int runs[2] = {spec->run, spec->fig == 1 ? pm : -1};
        int j;
        for (j = 0; j < 2; j++) {
            char path[600];
            if (runs[j] < 0 || !mm[runs[j]].present)
                continue;
            for (k = 0; k < spec->n; k++) {
                snprintf(path, sizeof path, "%s/%s/polariser_e%g.png", dir,
                         main_runs[runs[j]].name, spec->at[k]);
                rc = lce_png_check(path, d);
                if (rc < 0)
                    return rc;
            }
        }
    }
    for (i = 0; i <= N_FIGS; i++) {
        const fig_spec *spec = &fig_specs[i < N_FIGS ? i : 0];
        int r = i < N_FIGS ? spec->run : pm;
        if (r < 0 || (i == N_FIGS && r == R_90) || !mm[r].present)
            continue;
        rc = write_figure(dir, spec, r, mm, &done[*n], d);
        if (rc != LCE_OK)
            return rc;
        (*n)++;
    }
    return LCE_OK;
}

/* The figures' section of report.md. */
static void figures_section(FILE *f, const fig_done *done, int n)
{
    char b[16];
    int i, k, miss;
    fprintf(f, "\n## Figures like the paper's (crossed polarisers at the "
               "paper's strains)\n\n");
    if (n == 0)
        fprintf(f, "(no run of a figure is here)\n");
    for (i = 0; i < n; i++) {
        const fig_spec *s = done[i].spec;
        const char *name = main_runs[done[i].run].name;
        if (!done[i].written) {
            fprintf(f, "* Fig. %d (%s): the run wrote none of its images at "
                       "the figure's strains (", s->fig, name);
            for (k = 0; k < s->n; k++)
                fprintf(f, "%s%s", k ? ", " : "", fig_label(b, sizeof b,
                                                            s->at[k]));
            fprintf(f, "; images_at)\n");
            continue;
        }
        fprintf(f, "* Fig. %d (%s, %s): [fig%d_%s.png](fig%d_%s.png)", s->fig,
                name, main_runs[done[i].run].label, s->fig, name, s->fig,
                name);
        for (k = miss = 0; k < s->n; k++)
            if (done[i].missing[k])
                fprintf(f, "%s%s", miss++ ? ", " : "; no image at ",
                        fig_label(b, sizeof b, s->at[k]));
        fprintf(f, "%s\n", miss ? " (blank panels: not in the run's "
                                   "images_at, or the run stopped before)"
                                 : "");
        fprintf(f, "\n  ![Fig. %d, %s](fig%d_%s.png)\n\n", s->fig, name,
                s->fig, name);
    }
}

/* The body of report.md. */
static void write_body(FILE *f, const char *dir, const metrics *mm,
                       const metrics *ms, int pm, const fig_done *figs,
                       int n_figs)
{
    char b1[160], t1[32], t2[32];
    const metrics *m90 = &mm[R_90], *mj = &mm[R_90J];
    double cpu = 0;
    int i, k;
    char date[64];
    time_t now = time(NULL);
    struct tm *tm = gmtime(&now);
    if (tm == NULL || strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", tm)
                          == 0)
        snprintf(date, sizeof date, "(unknown date)");

    fprintf(f, "# Reproduction of Mbanga et al., \"Modeling elastic "
               "instabilities in nematic elastomers\"\n\n");
    fprintf(f, "Written by `lce report %s` on %s from the runs of `make "
               "paper` (definitions at the end; methods in "
               "meshes/scenes/paper/README.md).\n\n", dir, date);
    fprintf(f, "## Fidelity and accelerations\n\n");
    fidelity_table(f, mm, &cpu);
    for (i = 0; i < N_SENS; i++)
        if (ms[i].present)
            cpu += ms[i].cpu_s;
    fprintf(f, "\nThe paper: ~78 000 tets (film), 1 mm/s and 5 mm/s, "
               "dt = 1e-8 s, physical mass.  Total processor time of all "
               "runs here (including the sensitivity runs): %.0f s "
               "(%.1f min).  Wall times are per run, as each run measured "
               "its own (make -j2 runs two at a time; a shared machine "
               "stretches them).\n\n", cpu, cpu / 60);

    paper_table(f, mm, pm);
    fprintf(f, "\n## Other angles (paper: 60, 70, 80 degrees show no "
               "plateau, no threshold, no stripes; the director rotates "
               "smoothly)\n\n");
    fprintf(f, "| angle | plateau? (start) | threshold? (<sin^2>(e/2) / "
               "<sin^2>(e) at e = <sin^2> > 0.05) | stripes? (most runs of "
               "one sense on the line) | <sin^2 phi> at the end | status |\n"
               "|---|---|---|---|---|---|\n");
    for (k = 0; k < 8; k++) {
        static const int ang[8] = {R_90, R_80, R_70, R_60,
                                   R_90J, R_80J, R_70J, R_60J};
        const metrics *m = &mm[ang[k]];
        i = ang[k];
        if (k >= 4 && !listed(m))
            continue;
        if (!m->present) {
            fprintf(f, "| %s | %s | | | | |\n", main_runs[i].label,
                    m->absent);
            continue;
        }
        fprintf(f, "| %s | %s (%s) | %s (ratio %.3g at %s) | %s (%d) | %.3f "
                   "| %s |\n", main_runs[i].label,
                m->plat_start >= 0 ? "yes" : "no",
                pct(t1, sizeof t1, m->plat_start),
                has_threshold(m) ? "yes" : "no", m->thr_ratio,
                pct(t2, sizeof t2, m->onset_sin2),
                m->max_stripes >= 2 ? "yes" : "no", m->max_stripes,
                m->sin2_end, status(b1, sizeof b1, m));
    }

    fprintf(f, "\n## Strain rate (paper Fig. 5: at 5 mm/s a significant "
               "stress overshoot, stripes at 15%%)\n\n");
    if (listed(&mm[R_V5]) || listed(&mm[R_V1]) || listed(&mm[R_V02]))
        rate_series(f, mm);
    if (listed(&mm[R_FAST]) || listed(&mm[R_FASTJ])) {
        static const int rr[4] = {R_90, R_FAST, R_90J, R_FASTJ};
        fprintf(f, "| run | rotation onset | stripes from | peak stress kPa "
                   "(at) | dip after it kPa | overshoot kPa | status |\n"
                   "|---|---|---|---|---|---|---|\n");
        for (k = 0; k < 4; k++) {
            const metrics *m = &mm[rr[k]];
            char c1[32], c2[32], c3[32];
            if (!m->present) {
                fprintf(f, "| %s | %s | | | | | |\n",
                        main_runs[rr[k]].name, m->absent);
                continue;
            }
            fprintf(f, "| %s | %s | %s | %.1f (%s) | %.1f | %.1f | %s |\n",
                    main_runs[rr[k]].name, pct(c1, sizeof c1, m->onset_rot),
                    pct(c2, sizeof c2, m->first_stripes), m->peak / 1e3,
                    pct(c3, sizeof c3, m->peak_strain), m->dip / 1e3,
                    m->overshoot / 1e3, status(b1, sizeof b1, m));
        }
    }
    fprintf(f, "\n![stress and rotation against strain at each pull "
               "speed](rate.svg)\n");

    fprintf(f, "\n## Disk (paper Fig. 6: the director becomes radial)\n\n");
    fprintf(f, "Radial order <(n . r_hat)^2>: 1 radial, 0.5 the uniform "
               "initial state.\n\n| run | at the start | at the end | "
               "status |\n|---|---|---|---|\n");
    {
        for (k = 0; k < N_DISK; k++) {
            const metrics *m = &mm[disk_runs[k]];
            const char *name = main_runs[disk_runs[k]].name;
            if (m->present && m->has_analysis)
                fprintf(f, "| %s | %.3f | %.3f | %s |\n", name, m->radial0,
                        m->radial_end, status(b1, sizeof b1, m));
            else
                fprintf(f, "| %s | | | %s |\n", name, m->absent);
        }
    }

    fprintf(f, "\n## Fidelity: the accelerations' measured effect\n\n");
    fprintf(f, "Each row is the difference of one acceleration against a "
               "run of higher fidelity (percentage points of strain, um, "
               "kPa).\n\n");
    fprintf(f, "%s", key_head);
    if (listed(&mm[R_HALF]) || listed(&mm[R_FINE])) {
        fprintf(f, "| film90 (%s, %g m/s) |", m90->mesh, m90->speed);
        key_cols(f, m90);
        fprintf(f, "| film90_half (%s, %g m/s) |", mm[R_HALF].mesh,
                mm[R_HALF].speed);
        key_cols(f, &mm[R_HALF]);
        fprintf(f, "| film90_fine (%s, %g m/s) |", mm[R_FINE].mesh,
                mm[R_FINE].speed);
        key_cols(f, &mm[R_FINE]);
        fprintf(f, "| effect of 2 x the speed (film90 - film90_half) |");
        diff_cols(f, &mm[R_HALF], m90);
        fprintf(f, "| effect of the coarser mesh (film90 - film90_fine) |");
        diff_cols(f, &mm[R_FINE], m90);
    }
    if (listed(&mm[R_MED]) || listed(&mm[R_COARSE]) || listed(&mm[R_ANP])) {
        static const int mr[4] = {R_COARSE, R_MED, R_90J, R_ANP};
        for (k = 0; k < 4; k++) {
            const metrics *m = &mm[mr[k]];
            fprintf(f, "| %s (%s, %s) |", main_runs[mr[k]].name,
                    m->present ? m->mesh : "-",
                    m->element[0] ? m->element : "plain");
            key_cols(f, m);
        }
        fprintf(f, "| effect of the coarse mesh (film90_coarse - film90_j) "
                   "|");
        diff_cols(f, mj, &mm[R_COARSE]);
        fprintf(f, "| effect of the medium mesh (film90_medium - film90_j) "
                   "|");
        diff_cols(f, mj, &mm[R_MED]);
        fprintf(f, "| effect of the element: locking-free anp - the paper's "
                   "plain tet (film90_anp - film90_j) |");
        diff_cols(f, mj, &mm[R_ANP]);
    }

    fprintf(f, "\n## Sensitivity (%s, 0.2 m/s, the paper's SVK model; "
               "one key changed per run)\n\n", ms[0].mesh);
    fprintf(f, "%s", key_head);
    for (i = 0; i < N_SENS; i++) {
        fprintf(f, "| %s: %s |", sens_runs[i].name, sens_runs[i].label);
        key_cols(f, &ms[i]);
    }

    figures_section(f, figs, n_figs);

    fprintf(f, "\n## Images (crossed polarisers; blue: director along a "
               "polariser, red: at 45 degrees)\n\n");
    for (i = 0; i < R_NMAIN; i++) {
        if (!mm[i].present)
            continue;
        fprintf(f, "* %s (%s): ", main_runs[i].name, main_runs[i].label);
        images(f, dir, main_runs[i].name);
        fprintf(f, "; [stress-strain](%s/stress_strain.svg)\n",
                main_runs[i].name);
    }

    fprintf(f, "\n## Definitions\n\n");
    fprintf(f, "* phi: lab-frame angle between an element's director "
               "(R n, F = R U) and its initial direction n0.  Rotated: "
               "sin^2 phi > 0.1.  Sense: sign((n.n0)(n x n0)_z) while "
               "0.01 < sin^2 phi < 0.95.\n");
    fprintf(f, "* Stripes: the sense sampled at 256 points across the "
               "width at mid-length (nearest element centroid, deformed "
               "coordinates); a stripe is a run of one sense (points "
               "without a sense skipped).  Stripe width at the centre / "
               "edge: mean run length of the runs whose middle is within / "
               "beyond a quarter of the width from the centre line; DFT: "
               "half the dominant wavelength of the sense.  Taken at the "
               "'whole film striped' strain (else the first strain with "
               ">= 2 stripes).\n");
    fprintf(f, "* Onset location: volume mean of |Y|/(W/2) (rot_y: 1 at "
               "the free edges, 0.5 uniform) and |X|/(L/2) (rot_x: 1 at the "
               "clamps) of the rotated elements, reference coordinates, at "
               "the first row with more than 1%% rotated.\n");
    fprintf(f, "* Plateau: local stress-strain slope (least squares over "
               "+-0.5%% strain) below 25%% of the initial slope (0.5-3%%); "
               "its end: back above 50%%.  Overshoot: the first peak (up to "
               "3%% past the plateau start) minus the lowest stress in the "
               "5%% after it.\n");
    fprintf(f, "* Threshold: <sin^2 phi> at half the strain where it first "
               "exceeds 0.05, divided by its value there: < 0.05 is a "
               "threshold (smooth rotation from zero gives ~0.25-0.5).\n");
    fprintf(f, "* Status unstable: the run stopped when an element's det F "
               "reached 0 (the St Venant-Kirchhoff collapse, src/README.md "
               "section 2); its numbers are those up to that strain.\n");
}

/* The runs drawn in rate.svg, in wk->plot's slots: the rate series and
 * its quasi-static limit when the series was run (FIDELITY=paper), else
 * the 90-degree runs at the two speeds. */
static const int rate_plot_series[4] = {R_V5, R_V1, R_V02, R_90J};
static const int rate_plot_pair[4] = {R_90, R_FAST, R_90J, R_FASTJ};

/* Writes DIR/rate.svg from the runs of rr[] (wk->plot slot k = rr[k]). */
static int write_rate_svg(const char *dir, lce_report_work *wk,
                          const metrics *mm, const int *rr, lce_diag *d)
{
    const lce_obs *series[4];
    const char *labels[4];
    int n[4], k, c = 0;
    char path[600];
    for (k = 0; k < 4; k++)
        if (mm[rr[k]].present && wk->plot_n[k] > 0) {
            series[c] = wk->plot[k];
            n[c] = wk->plot_n[k];
            labels[c] = main_runs[rr[k]].name;
            c++;
        }
    if (c == 0)
        return LCE_OK;
    snprintf(path, sizeof path, "%s/rate.svg", dir);
    return lce_svg_write_curves(path, "Strain rate: 90 deg film at each "
                                "pull speed (paper Fig. 5)", series, n,
                                labels, c, d);
}

/* The slots of rate.svg: the series if any of its runs has results or
 * left an exit code in DIR, else the pair. */
static const int *rate_plot_runs(const char *dir)
{
    static const char *const f[2] = {"summary.txt", "exit_code"};
    char path[600];
    int k, j;
    for (k = 0; k < N_RATE; k++)
        for (j = 0; j < 2; j++) {
            snprintf(path, sizeof path, "%s/%s/%s", dir,
                     main_runs[rate_runs[k]].name, f[j]);
            if (file_exists(path))
                return rate_plot_series;
        }
    return rate_plot_pair;
}

int lce_report_write(const char *dir, lce_report_work *wk, lce_diag *d)
{
    static metrics mm[R_NMAIN], ms[N_SENS];
    static fig_done figs[N_FIGS + 1];
    const int *rr;
    char path[600];
    lce_outfile o;
    int i, any = 0, rc, pm, n_figs = 0;
    /* `lce report --bogus`: no results directory begins with '-' (lce run
     * refuses such an --out), so this is an option the CLI does not know */
    if (dir[0] == '-')
        return lce_diag_set(d, LCE_ERR_USAGE, "unknown option '%.40s' (see "
                            "lce report --help)", dir);
    if (dir[0] == '\0')
        return lce_diag_set(d, LCE_ERR_USAGE, "empty directory name (see "
                            "lce report --help)");
    if (strlen(dir) > 400)
        return lce_diag_set(d, LCE_ERR_RANGE, "report directory name longer "
                            "than 400 bytes");
    for (i = 0; i < 4; i++)
        wk->plot_n[i] = 0;
    rr = rate_plot_runs(dir);
    for (i = 0; i < R_NMAIN; i++) {
        int k;
        for (k = 3; k >= 0 && rr[k] != i; k--)
            ;
        rc = measure_run(dir, main_runs[i].name, wk, &mm[i],
                         k >= 0 ? wk->plot[k] : NULL,
                         k >= 0 ? &wk->plot_n[k] : NULL, d);
        if (rc != LCE_OK)
            return rc;
        any |= mm[i].present || strcmp(mm[i].absent, "not run") != 0;
    }
    for (i = 0; i < N_SENS; i++) {
        rc = measure_run(dir, sens_runs[i].name, wk, &ms[i], NULL, NULL, d);
        if (rc != LCE_OK)
            return rc;
        any |= ms[i].present || strcmp(ms[i].absent, "not run") != 0;
    }
    if (!any)
        return lce_diag_set(d, LCE_ERR_IO, "%s: no run results found (expected "
                            "%s/film90/series.csv etc.; run make paper)", dir,
                            dir);
    pm = paper_mesh_run(mm);
    rc = write_figures(dir, mm, pm, figs, &n_figs, d);
    if (rc != LCE_OK)
        return rc;
    rc = write_rate_svg(dir, wk, mm, rr, d);
    if (rc != LCE_OK)
        return rc;
    snprintf(path, sizeof path, "%s/report.md", dir);
    rc = lce_outfile_open(&o, path, "w", d);
    if (rc != LCE_OK)
        return rc;
    write_body(o.f, dir, mm, ms, pm, figs, n_figs);
    return lce_outfile_commit(&o, d);
}
