/*
 * test_paper.c -- issue 5: the director-field analysis on hand-built
 * fields (bands of alternating sense, a radial disk), the report's CSV
 * reader and plateau finder, and a reduced reproduction of the paper
 * through the public API: the coarse film pulled at 90 and 60 degrees
 * must show (90) a rotation threshold, a stress plateau and stripes of
 * alternating sense across the width, and (60) none of these.  (~25 s of
 * processor time on an idle core: two runs of ~2.5e4 steps on 3 853 tets.)
 */
#include "test.h"
#include "test_util.h"

#include "lce/analysis.h"
#include "lce/report.h"
#include "lce/output.h"
#include "lce/scene.h"
#include "lce/sim.h"

#include <stdlib.h>
#include <string.h>

/* The big state on the heap (tests may allocate; the static data of the
 * test binary is near the 2 GB limit of the default code model), allocated
 * once by have_state() and kept for the run. */
static lce_mesh *mesh_p;
static lce_world *world_p;
static lce_report_table *table_p;
#define mesh (*mesh_p)
#define world (*world_p)
#define table (*table_p)

static int have_state(void)
{
    if (world_p == NULL) {
        world_p = (lce_world *)calloc(1, sizeof *world_p);
        mesh_p = (lce_mesh *)calloc(1, sizeof *mesh_p);
        table_p = (lce_report_table *)calloc(1, sizeof *table_p);
    }
    return world_p != NULL && mesh_p != NULL && table_p != NULL;
}

#define ENSURE_OK(expr)                                                    \
    do {                                                                   \
        int rc_ = (expr);                                                  \
        if (rc_ != 0)                                                      \
            fprintf(stderr, "  rc %d: %s\n", rc_, d.msg);                 \
        ENSURE(rc_ == 0);                                                  \
    } while (0)

/* Reference centroid of tet t. */
static void centroid(int32_t t, double c[3])
{
    int q;
    c[0] = c[1] = c[2] = 0;
    for (q = 0; q < 4; q++) {
        c[0] += 0.25 * mesh.x[mesh.tet[t][q]];
        c[1] += 0.25 * mesh.y[mesh.tet[t][q]];
        c[2] += 0.25 * mesh.z[mesh.tet[t][q]];
    }
}

static void sense_is_even_in_n(void)
{
    double n0[3] = {0, 1, 0}, a[3] = {0.5, 0.8660254037844386, 0};
    double b[3] = {-0.5, -0.8660254037844386, 0};
    double c[3] = {-0.5, 0.8660254037844386, 0}, x[3] = {1, 0, 0};
    double small[3] = {0.05, 0.99874921777190895, 0};
    ENSURE(lce_analysis_sense(a, n0) == 1);    /* rotated towards +x */
    ENSURE(lce_analysis_sense(b, n0) == 1);    /* same director, -n */
    ENSURE(lce_analysis_sense(c, n0) == -1);   /* the other sense */
    ENSURE(lce_analysis_sense(n0, n0) == 0);   /* unrotated */
    ENSURE(lce_analysis_sense(small, n0) == 0);/* sin^2 = 0.0025 < 0.01 */
    ENSURE(lce_analysis_sense(x, n0) == 0);    /* fully realigned */
}

/* Bands of width Ly/6 across the width (y) of a 1.5 x 0.5 x 0.05 mm box,
 * director at +-30 degrees from y alternately: 6 stripes of width Ly/6
 * everywhere, rotated volume 1, the two senses balanced. */
static void stripes_bands(void)
{
    lce_params p;
    lce_analysis a;
    lce_diag d;
    const double Ly = 0.5e-3, bw = Ly / 6, dy = Ly / LCE_ANALYSIS_LINE;
    int32_t t;
    int k, changes = 0;
    ENSURE(have_state());
    ENSURE(lce_test_box(&mesh, 6, 24, 1, 1.5e-3, Ly, 0.05e-3, 0.0) == 0);
    lce_params_default(&p);
    p.load = LCE_LOAD_FILM;
    p.angle_deg = 90;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    for (t = 0; t < world.n_tets; t++) {
        double c[3];
        int band;
        centroid(t, c);
        band = (int)floor(c[1] / bw);
        world.nx[t] = (lce_real)((band % 2 ? -1 : 1) * 0.5);
        world.ny[t] = (lce_real)0.8660254037844386;
        world.nz[t] = 0;
    }
    ENSURE_OK(lce_analysis_measure(&world, &a, &d));
    ENSURE(a.n_stripes == 6);
    ENSURE_NEAR(a.line_width, Ly, 1e-12);
    ENSURE_NEAR(a.line_sensed, 1.0, 1e-12);
    ENSURE_NEAR(a.stripe_width, bw, 1e-12);
    ENSURE_NEAR(a.stripe_width_centre, bw, dy);
    ENSURE_NEAR(a.stripe_width_edge, bw, dy);
    ENSURE_NEAR(a.dft_stripe_width, bw, 1e-12);
    ENSURE_NEAR(a.rot_frac, 1.0, 1e-12);
    ENSURE_NEAR(a.sense_balance, 0.0, 1e-12);
    ENSURE_NEAR(a.rot_y, 0.5, 0.02);   /* spread uniformly across y */
    for (k = 1; k < LCE_ANALYSIS_LINE; k++)
        changes += a.line_s[k] != a.line_s[k - 1];
    ENSURE(changes == 5);
    /* one band of the other sense only at the free edges: nucleation at
     * the edges reads rot_y near 1 */
    for (t = 0; t < world.n_tets; t++) {
        double c[3];
        centroid(t, c);
        if (c[1] > bw && c[1] < Ly - bw) {
            world.nx[t] = 0;
            world.ny[t] = 1;
        }
    }
    ENSURE_OK(lce_analysis_measure(&world, &a, &d));
    ENSURE(a.n_stripes == 2);
    ENSURE_NEAR(a.rot_frac, 2.0 / 6.0, 1e-9);
    ENSURE(a.rot_y > 0.8);
    ENSURE_NEAR(a.stripe_width_edge, bw, dy);
    ENSURE(a.stripe_width_centre == 0.0);
}

/* Disk: a radial field gives (n . r_hat)^2 = 1, the uniform initial field
 * along y gives 0.5 (up to the mesh's discreteness), an azimuthal one 0. */
static void radial_order_disk(void)
{
    lce_params p;
    lce_analysis a;
    lce_diag d;
    int32_t t;
    ENSURE(have_state());
    ENSURE_OK(lce_mesh_read(&mesh, "meshes/disk_coarse.lcem", &d));
    lce_params_default(&p);
    p.load = LCE_LOAD_DISK;
    p.angle_deg = 90;
    ENSURE_OK(lce_world_init(&world, &mesh, &p, &d));
    ENSURE_OK(lce_analysis_measure(&world, &a, &d));
    ENSURE_NEAR(a.radial_order, 0.5, 0.01);
    ENSURE_NEAR(a.rot_frac, 0.0, 1e-12);
    for (t = 0; t < world.n_tets; t++) {
        double c[3], r;
        centroid(t, c);
        c[0] -= world.disk_center[0];
        c[1] -= world.disk_center[1];
        r = sqrt(c[0] * c[0] + c[1] * c[1]);
        world.nx[t] = (lce_real)(c[0] / r);
        world.ny[t] = (lce_real)(c[1] / r);
        world.nz[t] = 0;
    }
    ENSURE_OK(lce_analysis_measure(&world, &a, &d));
    ENSURE_NEAR(a.radial_order, 1.0, 1e-9);
    for (t = 0; t < world.n_tets; t++) {
        lce_real x = world.nx[t];
        world.nx[t] = -world.ny[t];
        world.ny[t] = x;
    }
    ENSURE_OK(lce_analysis_measure(&world, &a, &d));
    ENSURE_NEAR(a.radial_order, 0.0, 1e-9);
}

/* Writes n bytes of text to path; 1 if lce_report_read_csv then refuses
 * it with a message containing want. */
#define csv_refused(path, text, want) \
    csv_refused_n(path, text, sizeof text - 1, want)
static int csv_refused_n(const char *path, const char *text, size_t n,
                         const char *want)
{
    lce_diag d;
    FILE *f = fopen(path, "wb");
    if (f == NULL || fwrite(text, 1, n, f) != n) {
        if (f != NULL)
            fclose(f);
        return 0;
    }
    if (fclose(f) != 0)
        return 0;
    if (lce_report_read_csv(path, &table, &d) == LCE_OK)
        return 0;
    if (strstr(d.msg, want) == NULL) {
        fprintf(stderr, "  wanted '%s' in: %s\n", want, d.msg);
        return 0;
    }
    return 1;
}

/* The report's CSV reader and the plateau finder on a made-up curve:
 * slope 1e6 Pa to 10%, 1e4 Pa to 30%, 1e6 Pa after. */
static void report_csv_plateau(void)
{
    char path[512];
    FILE *f;
    lce_diag d;
    double slope0, start, end;
    int i;
    ENSURE(have_state());
    snprintf(path, sizeof path, "%s/paper_curve.csv", lce_test_tmp);
    f = fopen(path, "w");
    ENSURE(f != NULL);
    fprintf(f, "step,strain,stress_Pa\n");
    for (i = 0; i <= 160; i++) {
        double e = 0.0025 * i;
        double s = e < 0.1 ? 1e6 * e
                   : e < 0.3 ? 1e5 + 1e4 * (e - 0.1)
                             : 1e5 + 2e3 + 1e6 * (e - 0.3);
        fprintf(f, "%d,%.9g,%.9g\n", i, e, s);
    }
    ENSURE(fclose(f) == 0);
    ENSURE_OK(lce_report_read_csv(path, &table, &d));
    ENSURE(table.n_rows == 161 && table.n_cols == 3);
    ENSURE(lce_report_col(&table, "stress_Pa") == 2);
    ENSURE(lce_report_col(&table, "nope") == -1);
    lce_report_plateau(&table.v[0][1], &table.v[0][2], table.n_rows,
                       LCE_REPORT_MAX_COLS, &slope0, &start, &end);
    ENSURE_REL(slope0, 1e6, 1e-9);
    /* the +-0.5% window straddles the kink: the slope falls below 25% of
     * slope0 between 10% and 10.5% */
    ENSURE(start > 0.099 && start < 0.106);
    ENSURE(end > 0.295 && end < 0.302);
    /* a malformed row is refused with its line number */
    f = fopen(path, "a");
    ENSURE(f != NULL);
    fprintf(f, "161,0.4025,abc\n");
    ENSURE(fclose(f) == 0);
    ENSURE(lce_report_read_csv(path, &table, &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, ":163: column 3 (stress_Pa) is not a finite number: "
                         "'abc'") != NULL);
    /* a bad header, a NUL byte, a line longer than the reader's buffer */
    ENSURE(csv_refused(path, "a,,b\n1,2,3\n", ":1: column 2 has an empty "
                       "name"));
    ENSURE(csv_refused(path, "a,b,a\n1,2,3\n", ":1: column 3 repeats the "
                       "name 'a'"));
    ENSURE(csv_refused(path, "a,b\n1,2\n3,\0004\n", ":3: NUL byte"));
    f = fopen(path, "wb");
    ENSURE(f != NULL);
    fprintf(f, "a\n1\n");
    for (i = 0; i < LCE_REPORT_LINE; i++)
        fputc('1', f);
    fprintf(f, "\n");
    ENSURE(fclose(f) == 0);
    ENSURE(lce_report_read_csv(path, &table, &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, ":3: line longer than 2047 characters") != NULL);
    ENSURE(csv_refused(path, "a,b\n1,2\r\n3,4", ":3: last line has no "
                       "newline (file truncated)"));
    ENSURE(csv_refused(path, "a,b\n1,2\n3,1e999\n", ":3: column 2 (b) is "
                       "not a finite number: '1e999'"));
    remove(path);
}

/* ---- lce report on made-up results ---- */

static char rep_dir[256];

/* Writes text to rep_dir/rel (rel may name a run directory, made first);
 * returns 0 or -1. */
static int rep_write(const char *rel, const char *text)
{
    char path[512];
    lce_diag d;
    const char *slash = strrchr(rel, '/');
    FILE *f;
    if (slash != NULL) {
        snprintf(path, sizeof path, "%s/%.*s", rep_dir, (int)(slash - rel),
                 rel);
        if (lce_run_prepare_dir(path, &d) != LCE_OK)
            return -1;
    }
    snprintf(path, sizeof path, "%s/%s", rep_dir, rel);
    f = fopen(path, "wb");
    if (f == NULL)
        return -1;
    fputs(text, f);
    return fclose(f) == 0 ? 0 : -1;
}

/* A small polariser image at rep_dir/rel (a real PNG: the report's
 * figures read it); 0 or -1. */
static int rep_png(const char *rel)
{
    static unsigned char rgb[3 * 20 * 10];
    char path[512];
    lce_diag d;
    size_t i;
    for (i = 0; i < sizeof rgb; i++)
        rgb[i] = (unsigned char)(i * 5);
    snprintf(path, sizeof path, "%s/%s", rep_dir, rel);
    return lce_png_write_rgb(path, rgb, 20, 10, &d) == LCE_OK ? 0 : -1;
}

static int rep_exists(const char *rel)
{
    return lce_test_exists(rep_dir, rel);
}

static void rep_remove(const char *rel)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", rep_dir, rel);
    remove(path);
}

/* rep_dir/report.md into buf (n bytes); 0 or -1. */
static int rep_read_report(char *buf, size_t n)
{
    char path[512];
    size_t k;
    FILE *f;
    snprintf(path, sizeof path, "%s/report.md", rep_dir);
    f = fopen(path, "rb");
    if (f == NULL)
        return -1;
    k = fread(buf, 1, n - 1, f);
    buf[k] = '\0';
    fclose(f);
    return 0;
}

/* What lce run leaves in a run directory, made up: 5 rows to 2% strain. */
static const char rep_series[] =
    "step,t_s,strain,stress_Pa,sin2phi\n"
    "0,0,0,0,0\n"
    "10,0.001,0.005,5000,0\n"
    "20,0.002,0.01,10000,0.001\n"
    "30,0.003,0.015,15000,0.002\n"
    "40,0.004,0.02,20000,0.003\n";
static const char rep_analysis_head[] =
    "step,strain,rot_frac,aligned_frac,sense_balance,rot_y,rot_x,"
    "line_x_m,line_width_m,line_sensed,n_stripes,stripe_width_m,"
    "stripe_width_centre_m,stripe_width_edge_m,dft_stripe_width_m,"
    "sin2_clamp_left,sin2_clamp_right,sin2_centre,radial_order\n";
static const char rep_analysis_rows[] =
    "0,0,0,0,0,0.5,0.5,0,5e-4,0,0,0,0,0,0,0,0,0,0.5\n"
    "10,0.005,0,0,0,0.5,0.5,0,5e-4,0,0,0,0,0,0,0,0,0,0.5\n"
    "20,0.01,0,0,0,0.5,0.5,0,5e-4,0,0,0,0,0,0,0,0,0,0.5\n"
    "30,0.015,0,0,0,0.5,0.5,0,5e-4,0,0,0,0,0,0,0,0,0,0.5\n"
    "40,0.02,0,0,0,0.5,0.5,0,5e-4,0,0,0,0,0,0,0,0,0,0.5\n";
static const char rep_summary_top[] =
    "# lce run summary (SI units)\nscene: x.scene\ntitle: made up\n"
    "mesh: meshes/film_coarse.lcem\nstatus: ok\nnodes: 10\ntets: 20\n";
static const char rep_summary_rest[] =
    "final_strain: 0.02\nsteps: 40\ncpu_time_s: 1.5\nwall_time_s: 2\n"
    "dt_s: 4e-08\nspeed_m_per_s: 0.2\nmass_scale: 1\nrows: 5\n";

/* 1 if report.md (in buf) names run `name` on its line of runs not run
 * (the runs of another fidelity get no row of the fidelity table). */
static int rep_not_run(const char *buf, const char *name)
{
    const char *p = strstr(buf, "Not run (another FIDELITY's runs): ");
    const char *e = p != NULL ? strchr(p, '\n') : NULL;
    size_t n = strlen(name);
    if (e == NULL)
        return 0;
    for (p = strchr(p, ':') + 2; p < e; p++)
        if (strncmp(p, name, n) == 0 && (p[n] == ',' || p[n] == '.') &&
            (p[-1] == ' '))
            return 1;
    return 0;
}

/* A whole run directory rep_dir/name; the three files as given (NULL: the
 * good one). */
static int rep_run(const char *name, const char *series,
                   const char *analysis, const char *summary)
{
    char rel[128], a[2048], s[1024];
    snprintf(a, sizeof a, "%s%s", rep_analysis_head, rep_analysis_rows);
    snprintf(s, sizeof s, "%s%s", rep_summary_top, rep_summary_rest);
    snprintf(rel, sizeof rel, "%s/series.csv", name);
    if (rep_write(rel, series ? series : rep_series) != 0)
        return -1;
    snprintf(rel, sizeof rel, "%s/analysis.csv", name);
    if (rep_write(rel, analysis ? analysis : a) != 0)
        return -1;
    snprintf(rel, sizeof rel, "%s/summary.txt", name);
    return rep_write(rel, summary ? summary : s);
}

/* Runs `lce report rep_dir`: the exit code; a failure must leave one line
 * on the message stream, beginning "lce report: " + want (a leading "D" in
 * want stands for rep_dir), and neither report.md nor rate.svg. */
static int rep_fails(const char *want)
{
    char args[400], line[600];
    int code;
    snprintf(args, sizeof args, "report %s", rep_dir);
    rep_remove("report.md");
    rep_remove("rate.svg");
    code = lce_test_cli(args, "report");
    if (want[0] == 'D')
        snprintf(line, sizeof line, "lce report: %s%s", rep_dir, want + 1);
    else
        snprintf(line, sizeof line, "lce report: %s", want);
    if (strncmp(lce_test_err, line, strlen(line)) != 0 ||
        strchr(lce_test_err, '\n') != lce_test_err + strlen(lce_test_err) - 1
        || rep_exists("report.md") || rep_exists("rate.svg") ||
        rep_exists("report.md.tmp")) {
        fprintf(stderr, "  wanted '%s...', got exit %d: %s", line, code,
                lce_test_err);
        return -1;
    }
    return code;
}

/* Removes what report_refuses_bad_results writes (also what a failed
 * earlier run of it left). */
static void rep_clean(void)
{
    static const char *const runs[] = {"film90", "film60", "film80",
                                       "film90_fine", "film90_j",
                                       "film90_v5", "film90_v1",
                                       "film90_v02"};
    static const char *const files[] = {"series.csv/x", "series.csv",
                                        "analysis.csv", "summary.txt",
                                        "exit_code", "polariser_e0.15.png",
                                        "rotation_e0.15.png",
                                        "polariser_e0.1.png"};
    char rel[64];
    size_t i, k;
    for (k = 0; k < sizeof runs / sizeof runs[0]; k++) {
        for (i = 0; i < sizeof files / sizeof files[0]; i++) {
            snprintf(rel, sizeof rel, "%s/%s", runs[k], files[i]);
            rep_remove(rel);
        }
        rep_remove(runs[k]);
    }
    rep_remove("report.md");
    rep_remove("rate.svg");
    rep_remove("fig1_film90.png");
    rep_remove("fig1_film90_fine.png");
    rep_remove("");
}

/* A corrupt series.csv, analysis.csv or summary.txt stops the report with
 * exit 2 (3 for a missing or unreadable file) and one line naming the file,
 * the line and what is wrong, and writes nothing; a run directory that is
 * not there is "not run". */
static void report_refuses_bad_results(void)
{
    char args[400], buf[16384], *p;
    size_t k;
    snprintf(rep_dir, sizeof rep_dir, "%s/rep", lce_test_tmp);
    rep_clean();
    /* nothing there */
    ENSURE(rep_fails("D: no run results found") == 3);
    /* the good run: a report, film80 not run */
    ENSURE(rep_run("film90", NULL, NULL, NULL) == 0);
    snprintf(args, sizeof args, "report %s", rep_dir);
    ENSURE(lce_test_cli(args, "report") == 0);
    ENSURE(rep_exists("report.md") && rep_exists("rate.svg"));
    ENSURE(rep_read_report(buf, sizeof buf) == 0);
    ENSURE(strstr(buf, "| film90 | 90 deg, paper's SVK model | "
                       "meshes/film_coarse.lcem (20) |") != NULL);
    ENSURE(strstr(buf, "ok to 2.0%") != NULL);
    ENSURE(rep_not_run(buf, "film80"));
    ENSURE(strstr(buf, "polariser_e") == NULL);
    /* the images a run wrote are linked, each rotation image (the two
     * senses of the stripes) beside its polariser image (the files need
     * only exist) */
    ENSURE(!rep_exists("fig1_film90.png"));
    ENSURE(strstr(buf, "| quantity | paper | this code: SVK (the paper's "
                       "model) | this code: vol_mode=j |\n|---|---|---|---|"
                       "\n") != NULL);
    ENSURE(rep_png("film90/polariser_e0.15.png") == 0);
    ENSURE(rep_write("film90/rotation_e0.15.png", "x") == 0);
    ENSURE(rep_png("film90/polariser_e0.1.png") == 0);
    ENSURE(lce_test_cli(args, "report") == 0);
    ENSURE(rep_read_report(buf, sizeof buf) == 0);
    ENSURE(strstr(buf, "[10%](film90/polariser_e0.1.png), [15%](film90/"
                       "polariser_e0.15.png) ([senses](film90/"
                       "rotation_e0.15.png))") != NULL);
    ENSURE(strstr(buf, "rotation_e0.1.png") == NULL);
    /* Fig. 1 from film90's images at the paper's strains: 15% there, the
     * others blank and listed (10% is not one of them) */
    ENSURE(rep_exists("fig1_film90.png"));
    ENSURE(strstr(buf, "* Fig. 1 (film90, 90 deg, paper's SVK model): "
                       "[fig1_film90.png](fig1_film90.png); no image at 5%, "
                       "8.5%, 9%, 25%, 35% (blank panels") != NULL);
    ENSURE(strstr(buf, "![Fig. 1, film90](fig1_film90.png)") != NULL);
    /* a damaged image stops the report, naming it, before any figure is
     * written (film60's Fig. 4 comes after film90's Fig. 1) */
    ENSURE(rep_run("film60", NULL, NULL, NULL) == 0);
    ENSURE(rep_write("film60/polariser_e0.1.png", "x") == 0);
    rep_remove("fig1_film90.png");
    ENSURE(rep_fails("D/film60/polariser_e0.1.png: not a PNG (no PNG "
                     "signature)\n") == 2);
    ENSURE(!rep_exists("fig1_film90.png") && !rep_exists("fig4_film60.png"));
    rep_remove("film60/polariser_e0.1.png");
    rep_remove("film60/series.csv");
    rep_remove("film60/analysis.csv");
    rep_remove("film60/summary.txt");
    rep_remove("film60");
    rep_remove("film90/polariser_e0.15.png");
    rep_remove("fig1_film90.png");
    ENSURE(lce_test_cli(args, "report") == 0);
    ENSURE(!rep_exists("fig1_film90.png"));
    /* a 90-degree run on the paper's mesh: its own column, and its Fig. 1
     * (no image: "wrote none") */
    {
        char sm[1024];
        const char *q = strstr(rep_summary_top, "film_coarse");
        ENSURE(q != NULL);
        if (q == NULL)
            return;
        snprintf(sm, sizeof sm, "%.*sfilm_paper%s%s",
                 (int)(q - rep_summary_top), rep_summary_top,
                 q + strlen("film_coarse"), rep_summary_rest);
        ENSURE(rep_run("film90_fine", NULL, NULL, sm) == 0);
        ENSURE(lce_test_cli(args, "report") == 0);
        ENSURE(rep_read_report(buf, sizeof buf) == 0);
        ENSURE(strstr(buf, "| this code: vol_mode=j | this code: SVK on the "
                           "paper's mesh (film90_fine, film_paper) |\n"
                           "|---|---|---|---|---|\n| run | - | ok to 2.0% | "
                           "not run | ok to 2.0% |") != NULL);
        ENSURE(strstr(buf, "* Fig. 1 (film90_fine): the run wrote none of "
                           "its images at the figure's strains (5%, 8.5%, "
                           "9%, 15%, 25%, 35%; images_at)") != NULL);
        /* film90 itself on it: no third column, its header says so */
        ENSURE(rep_run("film90", NULL, NULL, sm) == 0);
        ENSURE(lce_test_cli(args, "report") == 0);
        ENSURE(rep_read_report(buf, sizeof buf) == 0);
        ENSURE(strstr(buf, "| this code: SVK (the paper's model; on the "
                           "paper's mesh) | this code: vol_mode=j |\n"
                           "|---|---|---|---|\n") != NULL);
        rep_remove("film90_fine/series.csv");
        rep_remove("film90_fine/analysis.csv");
        rep_remove("film90_fine/summary.txt");
        rep_remove("film90_fine");
    }
    /* a stopped run: its status with the cause given in stop_reason, and
     * no cause where that names none (it said "det F -> 0" for all) */
    {
        static const char *const why[3][2] = {
            {"unstable\nstop_reason: run stopped at step 9 (t = 1 s): det F "
             "<= 0 in tet 3; state restored to step 8\n",
             "unstable at 2.00% (det F -> 0) |"},
            {"unstable\nstop_reason: run stopped at step 9 (t = 1 s): energy "
             "growing without input (blow-up); state restored\n",
             "unstable at 2.00% (blow-up) |"},
            {"failed\nstop_reason: step budget used up\n",
             "failed at 2.00% |"}};
        char sm[1024];
        int j;
        for (j = 0; j < 3; j++) {
            snprintf(sm, sizeof sm, "%s%s", rep_summary_top,
                     rep_summary_rest);
            p = strstr(sm, "status: ok\n");
            ENSURE(p != NULL);
            if (p == NULL)
                break;
            snprintf(buf, sizeof buf, "%.*sstatus: %s%s", (int)(p - sm), sm,
                     why[j][0], p + strlen("status: ok\n"));
            ENSURE(rep_run("film90", NULL, NULL, buf) == 0);
            ENSURE(lce_test_cli(args, "report") == 0);
            ENSURE(rep_read_report(buf, sizeof buf) == 0);
            ENSURE(strstr(buf, why[j][1]) != NULL);
        }
        ENSURE(rep_run("film90", NULL, NULL, NULL) == 0);
    }
    /* with and without another good run beside it */
    for (k = 0; k < 2; k++) {
        if (k == 1)
            ENSURE(rep_run("film60", NULL, NULL, NULL) == 0);
        /* the review's case: a bad number in row 3 */
        strcpy(buf, rep_series);
        p = strstr(buf, "20,0.002,");
        memmove(p + 6, p + 8, strlen(p + 8) + 1);
        memcpy(p, "12,abc", 6);        /* 12,abc,0.01,10000,0.001 */
        ENSURE(rep_run("film90", buf, NULL, NULL) == 0);
        ENSURE(rep_fails("D/film90/series.csv:4: column 2 (t_s) is not a "
                         "finite number: 'abc'\n") == 2);
        /* nan and inf: lce run writes neither */
        memcpy(p, "12,nan", 6);
        ENSURE(rep_run("film90", buf, NULL, NULL) == 0);
        ENSURE(rep_fails("D/film90/series.csv:4: column 2 (t_s) is not a "
                         "finite number: 'nan'\n") == 2);
        memcpy(p, "12,inf", 6);
        ENSURE(rep_run("film90", buf, NULL, NULL) == 0);
        ENSURE(rep_fails("D/film90/series.csv:4: column 2 (t_s) is not a "
                         "finite number: 'inf'\n") == 2);
    }
    /* wrong column count, too many or too few */
    ENSURE(rep_run("film90", "step,t_s,strain,stress_Pa,sin2phi\n0,0,0,0,0\n"
                   "1,0,0,0,0,7\n", NULL, NULL) == 0);
    ENSURE(rep_fails("D/film90/series.csv:3: 6 columns, the header has 5\n")
           == 2);
    ENSURE(rep_run("film90", "step,t_s,strain,stress_Pa,sin2phi\n0,0,0,0\n",
                   NULL, NULL) == 0);
    ENSURE(rep_fails("D/film90/series.csv:2: 4 columns, the header has 5\n")
           == 2);
    /* cut in a row, or after one (the summary counts the rows) */
    strcpy(buf, rep_series);
    buf[strlen(buf) - 4] = '\0';
    ENSURE(rep_run("film90", buf, NULL, NULL) == 0);
    ENSURE(rep_fails("D/film90/series.csv:6: last line has no newline (file "
                     "truncated)\n") == 2);
    strcpy(buf, rep_series);
    *strstr(buf, "40,0.004") = '\0';
    ENSURE(rep_run("film90", buf, NULL, NULL) == 0);
    ENSURE(rep_fails("D/film90/series.csv: 4 data rows, summary.txt says 5 "
                     "(truncated, or from another run)\n") == 2);
    ENSURE(rep_run("film90", "step,t_s,strain,stress_Pa,sin2phi\n", NULL,
                   NULL) == 0);
    ENSURE(rep_fails("D/film90/series.csv: no data rows (header only)\n") ==
           2);
    ENSURE(rep_run("film90", "", NULL, NULL) == 0);
    ENSURE(rep_fails("D/film90/series.csv: empty (no header)\n") == 2);
    ENSURE(rep_run("film90", "step,t_s,strain,stress,sin2phi\n0,0,0,0,0\n",
                   NULL, NULL) == 0);
    ENSURE(rep_fails("D/film90/series.csv:1: no column 'stress_Pa'\n") == 2);
    /* analysis.csv: a bad number, a missing column */
    snprintf(buf, sizeof buf, "%s%s", rep_analysis_head, rep_analysis_rows);
    p = strstr(buf, "20,0.01,0,");
    p[8] = 'x';
    ENSURE(rep_run("film90", NULL, buf, NULL) == 0);
    ENSURE(rep_fails("D/film90/analysis.csv:4: column 3 (rot_frac) is not a "
                     "finite number: 'x'\n") == 2);
    ENSURE(rep_run("film90", NULL, "step,strain\n0,0\n", NULL) == 0);
    ENSURE(rep_fails("D/film90/analysis.csv:1: no column 'rot_frac'\n") ==
           2);
    /* n_stripes not a count: huge (its conversion to int was undefined),
     * fractional, negative */
    {
        static const char *const bad[3][2] = {
            {"1e300", "1e+300"}, {"2.5", "2.5"}, {"-1", "-1"}};
        for (k = 0; k < 3; k++) {
            char want[160];
            snprintf(buf, sizeof buf, "%s%s"
                     "20,0.01,0,0,0,0.5,0.5,0,5e-4,0,%s,0,0,0,0,0,0,0,0.5\n",
                     rep_analysis_head, "0,0,0,0,0,0.5,0.5,0,5e-4,0,0,0,0,0,0,"
                     "0,0,0,0.5\n10,0.005,0,0,0,0.5,0.5,0,5e-4,0,0,0,0,0,0,0,"
                     "0,0,0.5\n", bad[k][0]);
            ENSURE(rep_run("film90", NULL, buf, NULL) == 0);
            snprintf(want, sizeof want, "D/film90/analysis.csv: data row 3: "
                     "n_stripes %s is not a count (a whole number, 0 to "
                     "%d)\n", bad[k][1], LCE_ANALYSIS_LINE);
            ENSURE(rep_fails(want) == 2);
        }
    }
    /* summary.txt: a bad number, a bad status, a key missing */
    snprintf(buf, sizeof buf, "%scpu_time_s: fast\n", rep_summary_top);
    ENSURE(rep_run("film90", NULL, NULL, buf) == 0);
    ENSURE(rep_fails("D/film90/summary.txt:8: bad number 'fast' for key "
                     "'cpu_time_s'\n") == 2);
    snprintf(buf, sizeof buf, "%s%s", rep_summary_top, rep_summary_rest);
    memcpy(strstr(buf, "status: ok"), "status: ?k", 10);
    ENSURE(rep_run("film90", NULL, NULL, buf) == 0);
    ENSURE(rep_fails("D/film90/summary.txt:5: bad status '?k' (one of "
                     "ok|unstable|failed)\n") == 2);
    snprintf(buf, sizeof buf, "%s%s", rep_summary_top, rep_summary_rest);
    *strstr(buf, "dt_s:") = '#';
    ENSURE(rep_run("film90", NULL, NULL, buf) == 0);
    ENSURE(rep_fails("D/film90/summary.txt: no 'dt_s' line (not a summary "
                     "written by lce run)\n") == 2);
    snprintf(buf, sizeof buf, "%stets 20\n", rep_summary_top);
    ENSURE(rep_run("film90", NULL, NULL, buf) == 0);
    ENSURE(rep_fails("D/film90/summary.txt:8: expected 'key: value', no ':' "
                     "in 'tets 20'\n") == 2);
    /* one of the three files missing, or unreadable (a directory): exit 3 */
    ENSURE(rep_run("film90", NULL, NULL, NULL) == 0);
    rep_remove("film90/analysis.csv");
    ENSURE(rep_fails("D/film90/analysis.csv: missing, but the run's "
                     "series.csv is there") == 3);
    ENSURE(rep_run("film90", NULL, NULL, NULL) == 0);
    rep_remove("film90/series.csv");
    ENSURE(rep_write("film90/series.csv/x", "") == 0);
    rep_remove("film90/series.csv/x");
    ENSURE(rep_fails("D/film90/series.csv:1: read error\n") == 3);
    rep_remove("film90/series.csv");
    rep_remove("film90/analysis.csv");
    rep_remove("film90/summary.txt");
    /* film90 not there at all: not run, film60 reported */
    rep_remove("film90");
    ENSURE(lce_test_cli(args, "report") == 0);
    ENSURE(rep_read_report(buf, sizeof buf) == 0);
    ENSURE(rep_not_run(buf, "film90"));
    ENSURE(strstr(buf, "| film60 | 60 deg | meshes/film_coarse.lcem (20) |")
           != NULL);
    rep_clean();
}

/* make paper records each run's exit code in DIR/<run>/exit_code: a run
 * without results whose code is not 0 is "failed (exit N)" in every table,
 * not "not run" (a run refused with exit 2 or 3 leaves no results); with
 * results the summary's status counts; a bad code is refused. */
/* Runs `lce report rep_dir`, which must succeed, and reads report.md into
 * buf (n bytes): 1 if both worked. */
static int rep_ok(char *buf, size_t n)
{
    char args[400];
    snprintf(args, sizeof args, "report %s", rep_dir);
    if (lce_test_cli(args, "report") != 0) {
        fprintf(stderr, "  %s", lce_test_err);
        return 0;
    }
    return rep_read_report(buf, n) == 0;
}

static void report_marks_failed(void)
{
    char buf[16384];
    snprintf(rep_dir, sizeof rep_dir, "%s/rep", lce_test_tmp);
    rep_clean();
    /* only a failed run: still a report (it is a result of make paper) */
    ENSURE(rep_write("film80/exit_code", "3\n") == 0);
    ENSURE(rep_ok(buf, sizeof buf));
    ENSURE(strstr(buf, "| film80 | 80 deg | - | - | - | - | - | failed (exit "
                       "3) | - | - |") != NULL);
    ENSURE(strstr(buf, "| 80 deg | failed (exit 3) | | | | |") != NULL);
    ENSURE(rep_not_run(buf, "film60") && !rep_not_run(buf, "film80"));
    /* exit 0 without results (removed by hand): not run; exit 1 with
     * results: the summary's status */
    ENSURE(rep_write("film60/exit_code", "0\n") == 0);
    ENSURE(rep_run("film90", NULL, NULL, NULL) == 0);
    ENSURE(rep_write("film90/exit_code", "1\n") == 0);
    ENSURE(rep_write("film80/exit_code", "2\n") == 0);
    ENSURE(rep_ok(buf, sizeof buf));
    ENSURE(rep_not_run(buf, "film60"));
    ENSURE(strstr(buf, "| film80 | 80 deg | - | - | - | - | - | failed (exit "
                       "2) |") != NULL);
    ENSURE(strstr(buf, "| film90 | 90 deg, paper's SVK model | "
                       "meshes/film_coarse.lcem (20) |") != NULL);
    ENSURE(strstr(buf, "ok to 2.0%") != NULL);
    /* a code that is not one */
    ENSURE(rep_write("film80/exit_code", "x3\n") == 0);
    ENSURE(rep_fails("D/film80/exit_code:1: bad exit code 'x3' (a number 0 "
                     "to 255)") == 2);
    ENSURE(rep_write("film80/exit_code", "256\n") == 0);
    ENSURE(rep_fails("D/film80/exit_code:1: bad exit code '256'") == 2);
    ENSURE(rep_write("film80/exit_code", "-1\n") == 0);
    ENSURE(rep_fails("D/film80/exit_code:1: bad exit code '-1'") == 2);
    ENSURE(rep_write("film80/exit_code", "3") == 0);
    ENSURE(rep_fails("D/film80/exit_code:1: last line has no newline") == 2);
    rep_clean();
}

/* The rate series of FIDELITY=paper (issue 23): made-up runs at 5, 1 and
 * 0.2 m/s whose overshoot exceeds the quasi-static run's 2 kPa by
 * 1e4 Pa x sqrt(v / (m/s)) exactly.  The report's fit must find c = 1e4,
 * p = 0.5 and carry them to the paper's speeds: 2000 + 1e4 sqrt(0.005) =
 * 2707.1 Pa at 5 mm/s, 2000 + 1e4 sqrt(0.001) = 2316.2 Pa at 1 mm/s.  The
 * series: 0, 10, 20 + X, 18, 18.5 kPa at 0, 1, 2, 3, 4% strain (no
 * plateau by the report's rule: too few rows per +-0.5%), so the peak is
 * 20 + X at 2% and the dip 18: overshoot 2 + X kPa. */
static void report_rate_series(void)
{
    static const double v[3] = {5, 1, 0.2};
    static const char *const name[3] = {"film90_v5", "film90_v1",
                                        "film90_v02"};
    char buf[16384], ser[512], sum[1024], rel[64];
    int k;
    snprintf(rep_dir, sizeof rep_dir, "%s/rep", lce_test_tmp);
    rep_clean();
    for (k = 0; k <= 3; k++) {
        const double x = k < 3 ? 1e4 * sqrt(v[k]) : 0;
        snprintf(ser, sizeof ser, "step,t_s,strain,stress_Pa,sin2phi\n"
                 "0,0,0,0,0\n1,1,0.01,10000,0\n2,2,0.02,%.6f,0\n"
                 "3,3,0.03,18000,0\n4,4,0.04,18500,0\n", 20000 + x);
        snprintf(sum, sizeof sum, "%sfinal_strain: 0.04\nsteps: 4\n"
                 "cpu_time_s: 1\nwall_time_s: 1\ndt_s: 4e-08\n"
                 "speed_m_per_s: %g\nmass_scale: 1\nrows: 5\nsolver: %s\n",
                 rep_summary_top, k < 3 ? v[k] : 1e-3,
                 k < 3 ? "dynamic" : "fire");
        ENSURE(rep_run(k < 3 ? name[k] : "film90_j", ser, NULL, sum) == 0);
    }
    ENSURE(rep_ok(buf, sizeof buf));
    ENSURE(strstr(buf, "| film90_v5 | 5 | none | none | none | 42.4 (2.00%) "
                       "| 18.0 | 24.4 |") != NULL);
    ENSURE(strstr(buf, "| film90_j | 0 (quasi-static) | none | none | none "
                       "| 20.0 (2.00%) | 18.0 | 2.0 |") != NULL);
    ENSURE(strstr(buf, "| overshoot, Pa | 2000 | excess 1e+04 v^0.50 (3 "
                       "speeds) | 2707 | 2316 |") != NULL);
    ENSURE(strstr(buf, "quasi-static (fire)") != NULL);
    /* rate.svg draws the series and its limit */
    {
        char path[512];
        FILE *f;
        size_t n;
        snprintf(path, sizeof path, "%s/rate.svg", rep_dir);
        f = fopen(path, "rb");
        ENSURE(f != NULL);
        if (f != NULL) {
            n = fread(buf, 1, sizeof buf - 1, f);
            buf[n] = '\0';
            fclose(f);
            for (k = 0; k < 3; k++)
                ENSURE(strstr(buf, name[k]) != NULL);
            ENSURE(strstr(buf, "film90_j") != NULL);
        }
    }
    for (k = 0; k < 3; k++) {
        snprintf(rel, sizeof rel, "%s/exit_code", name[k]);
        rep_remove(rel);
    }
    rep_clean();
}

/* An argument of lce report that begins with '-' is an unknown option, not
 * a directory (exit 2); help is help. */
static void report_cli_usage(void)
{
    ENSURE(lce_test_cli("report --bogus", "report") == 2);
    ENSURE(strcmp(lce_test_err, "lce report: unknown option '--bogus' (see "
                                "lce report --help)\n") == 0);
    ENSURE(lce_test_cli("report -x", "report") == 2);
    ENSURE(strstr(lce_test_err, "unknown option '-x'") != NULL);
    ENSURE(lce_test_cli("report", "report") == 2);
    ENSURE(lce_test_cli("report --help", "report") == 0);
    ENSURE(strstr(lce_test_out, "usage: lce report DIR") != NULL);
}

/* Pulls the coarse film (3 853 tets, 0.2 m/s as meshes/scenes/paper/
 * sens.scene) at angle_deg to strain e_end, recording strain, stress and
 * <sin^2 phi> every 0.0025 and the analysis at e_look. */
static int pull(double angle, double e_end, double e_look, int *n,
                double *strain, double *stress, double *sin2,
                lce_analysis *at, lce_diag *d)
{
    lce_params p;
    lce_obs o;
    double de_step, next = 0.0025;
    int rc, looked = 0;
    rc = lce_mesh_read(&mesh, "meshes/film_coarse.lcem", d);
    if (rc != LCE_OK)
        return rc;
    lce_params_default(&p);
    p.load = LCE_LOAD_FILM;
    p.angle_deg = angle;
    p.speed = 0.2;
    rc = lce_world_init(&world, &mesh, &p, d);
    if (rc != LCE_OK)
        return rc;
    de_step = p.speed * world.dt / world.gauge0;
    *n = 0;
    for (;;) {
        double e = lce_world_strain(&world);
        int64_t k = (int64_t)ceil((next - e) / de_step);
        rc = lce_world_step(&world, k < 1 ? 1 : k, d);
        if (rc != LCE_OK)
            return rc;
        lce_world_observe(&world, &o);
        strain[*n] = o.strain;
        stress[*n] = o.stress;
        sin2[*n] = o.sin2phi;
        (*n)++;
        if (!looked && o.strain >= e_look - 0.5 * de_step) {
            rc = lce_analysis_measure(&world, at, d);
            if (rc != LCE_OK)
                return rc;
            looked = 1;
        }
        if (o.strain >= e_end - 0.5 * de_step || *n >= 200)
            return LCE_OK;
        next += 0.0025;
    }
}

/* <sin^2 phi> at half the strain where it first exceeds 0.02 over its
 * value there, or -1 if it never does (the report's threshold measure,
 * with the level lowered from 0.05 to 0.02 so that the short 60-degree
 * run reaches it: its director turns ~0.85 degrees per % of strain). */
static double threshold_ratio(const double *e, const double *s2, int n)
{
    int i, j;
    for (i = 0; i < n; i++)
        if (s2[i] > 0.02) {
            double h = 0.5 * e[i];
            for (j = 0; j < i && e[j + 1] <= h; j++)
                ;
            return s2[j] / s2[i];
        }
    return -1;
}

static double e90[200], s90[200], p90[200], e60[200], s60[200], p60[200];

/* The paper's signatures on the coarse film: 90 degrees gives a threshold
 * (<sin^2 phi> ~ 0 until ~11%, then a jump), a plateau (the slope falls
 * below a quarter of the initial one), and stripes: the sense alternates
 * across the width (>= 3 runs on the mid-length line) with the two senses
 * near balance; 60 degrees gives none of these: smooth rotation from the
 * start, no plateau, one sense everywhere. */
static void signatures_90_60(void)
{
    lce_analysis a90, a60;
    lce_diag d;
    int n90, n60;
    double slope0, start, end, r90, r60;
    ENSURE(have_state());
    /* (the coarse film collapses at 17.7% at 90 degrees: SVK, src/README
     * section 2) */
    ENSURE_OK(pull(90, 0.145, 0.14, &n90, e90, s90, p90, &a90, &d));
    ENSURE_OK(pull(60, 0.12, 0.12, &n60, e60, s60, p60, &a60, &d));
    /* 90: threshold */
    r90 = threshold_ratio(e90, p90, n90);
    ENSURE(r90 >= 0 && r90 < 0.05);
    ENSURE(p90[20] < 1e-3);                     /* 5% strain: ~3e-5 */
    ENSURE(p90[n90 - 1] > 0.1);
    /* 90: plateau */
    lce_report_plateau(e90, s90, n90, 1, &slope0, &start, &end);
    ENSURE(start > 0.05 && start < 0.15);
    /* 90: stripes of alternating sense across the width */
    ENSURE(a90.n_stripes >= 3);
    ENSURE(a90.line_sensed > 0.5);
    ENSURE(fabs(a90.sense_balance) < 0.5);
    /* 60: no threshold, no plateau, one sense */
    r60 = threshold_ratio(e60, p60, n60);
    ENSURE(r60 > 0.1);
    ENSURE(p60[20] > 2e-3);                     /* oracle: 5.8e-3 */
    lce_report_plateau(e60, s60, n60, 1, &slope0, &start, &end);
    ENSURE(start < 0);
    ENSURE(a60.n_stripes <= 1);
    ENSURE(a60.line_sensed > 0.5);
    ENSURE(fabs(a60.sense_balance) > 0.9);
}

const lce_test_case lce_suite_paper[] = {
    {"sense_is_even_in_n", sense_is_even_in_n},
    {"stripes_bands", stripes_bands},
    {"radial_order_disk", radial_order_disk},
    {"report_csv_plateau", report_csv_plateau},
    {"report_refuses_bad_results", report_refuses_bad_results},
    {"report_marks_failed", report_marks_failed},
    {"report_rate_series", report_rate_series},
    {"report_cli_usage", report_cli_usage},
    {"signatures_90_60", signatures_90_60},
    {NULL, NULL},
};
