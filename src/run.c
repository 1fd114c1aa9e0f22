/*
 * run.c -- the driver of one experiment: output directory, mesh, world,
 * the step loop in chunks, the observable series, images, VTK files, the
 * plot and the summary.
 *
 * Reading order: run_setup (every check, the mesh, the world, a restart,
 * the warnings), the table `writers` ("what is written when": one entry
 * per output with its strain marks), and lce_run_checkpointed at the end
 * (open the outputs, loop over chunks, write what is due after each).
 *
 * The loop is bounded: every chunk takes at least one step and the run
 * stops with LCE_ERR_NOCONV if the applied strain has not reached
 * strain_end after 1.5 x the expected number of steps + 1000.
 */
#include "lce/scene.h"
#include "lce/output.h"
#include "lce/gif.h"
#include "lce/checkpoint.h"
#include "lce/analysis.h"
#include "lce/quasistatic.h"
#include "lce/drive.h"
#include "lce/perturb.h"
#include "lce/branch.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Largest strain increment of one chunk (the step loop returns to the
 * driver at least this often in strain). */
#define CHUNK_STRAIN 1e-3

/* Wanted processor time of one chunk, s (sets the progress refresh). */
#define CHUNK_SECONDS 0.25

/* Most frames of a vtk_every time series (frame_NNNN.vtu has 4 digits). */
#define RUN_MAX_FRAMES 10000

/* Threshold of <sin^2 phi> for the "rotation onset" strain in the summary. */
#define SIN2PHI_ONSET 0.05

/* Where warnings and the progress line go (lce_run_set_messages); NULL is
 * stderr. */
static FILE *run_msgs = NULL;

void lce_run_set_messages(FILE *f) { run_msgs = f; }

static FILE *msgs(void) { return run_msgs != NULL ? run_msgs : stderr; }

double lce_run_drift_ulps(const lce_world *w, double eps)
{
    const double v = w->p.load == LCE_LOAD_FILM   ? 0.5 * w->p.speed
                     : w->p.load == LCE_LOAD_DISK ? w->p.speed
                                                  : 0.0;
    const double scale = eps * lce_world_max_coord(w);
    if (!(v > 0.0) || !(scale > 0.0))
        return HUGE_VAL;
    return w->dt * v / scale;
}

long lce_run_rows_needed(const lce_scene *s)
{
    double k = floor(s->p.strain_end / s->sample_every + 1e-9);
    long rows;
    if (!(k < 1e9))
        return 1000000000L;
    rows = (long)k + 1;
    if (k * s->sample_every < s->p.strain_end * (1.0 - 1e-9))
        rows++;   /* the final row at strain_end */
    return rows;
}

static int path_safe(const char *p)
{
    size_t i;
    if (p[0] == '\0')
        return 0;
    for (i = 0; p[i] != '\0'; i++) {
        char c = p[i];
        if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
              (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '/' ||
              c == '+' || c == '-'))
            return 0;
    }
    return p[0] != '-';   /* never looks like an option to mkdir */
}

/* Joins dir and file into buf. */
static int join(char *buf, size_t cap, const char *dir, const char *file,
                lce_diag *d)
{
    int n = snprintf(buf, cap, "%s/%s", dir, file);
    if (n < 0 || (size_t)n >= cap)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: output path too long "
                            "(more than %d bytes)", dir, (int)cap - 1);
    return LCE_OK;
}

/* Creates and removes DIR/.lce_probe; 0 if that worked. */
static int probe(const char *dir)
{
    char path[LCE_SCENE_PATH + 16];
    FILE *f;
    if (join(path, sizeof path, dir, ".lce_probe", NULL) != LCE_OK)
        return -1;
    f = fopen(path, "wb");
    if (f == NULL)
        return -1;
    if (fputc('x', f) == EOF) {
        fclose(f);
        remove(path);
        return -1;
    }
    if (fclose(f) != 0) {
        remove(path);
        return -1;
    }
    return remove(path) == 0 ? 0 : -1;
}

/* Whether directories a and b are the same one, however they are spelt
 * (./d, d/, an absolute path, a link): a probe file made in a is looked
 * for in b.  C99 has no stat() or realpath(). */
static int same_dir(const char *a, const char *b)
{
    char pa[LCE_SCENE_PATH + 48], pb[LCE_SCENE_PATH + 48];
    FILE *f;
    int same = 0;
    snprintf(pa, sizeof pa, "%s/.lce_same_%lx_%lx", a,
             (unsigned long)time(NULL), (unsigned long)clock());
    snprintf(pb, sizeof pb, "%s/%s", b, strrchr(pa, '/') + 1);
    f = fopen(pa, "wb");
    if (f == NULL)
        return 0;
    fclose(f);
    f = fopen(pb, "rb");
    if (f != NULL) {
        same = 1;
        fclose(f);
    }
    remove(pa);
    return same;
}

/* Whether PATH names something that exists (a file, or on POSIX a
 * directory, which fopen opens for reading): C99 has no stat(). */
static int path_exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return 0;
    fclose(f);
    return 1;
}

static int dir_usable(const char *dir, lce_diag *d)
{
    if (!path_safe(dir))
        return lce_diag_set(d, LCE_ERR_USAGE, "output directory '%.200s': "
                            "only the characters A-Z a-z 0-9 . _ / + - are "
                            "allowed (and no leading '-')", dir);
    if (strlen(dir) + 1 > LCE_SCENE_PATH)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "output directory longer "
                            "than %d bytes", LCE_SCENE_PATH - 1);
    return LCE_OK;
}

/* Called after each failed probe of lce_run_check_dir (tests). */
static void (*check_dir_hook)(const char *path) = NULL;

void lce_run_set_check_dir_hook(void (*hook)(const char *path))
{
    check_dir_hook = hook;
}

int lce_run_check_dir(const char *dir, lce_diag *d)
{
    char up[LCE_SCENE_PATH];
    size_t n;
    int rc = dir_usable(dir, d);
    if (rc != LCE_OK)
        return rc;
    /* DIR, or else the nearest ancestor that exists, decides (mkdir -p
     * will create the rest below it).  Race-free against a sibling run
     * making a shared parent (make -j2 paper): a path seen to exist is
     * "not writable" only if a probe made after that fails too, so a
     * directory that appears between a failed probe and the look at it is
     * taken as the writable directory it is. */
    memcpy(up, dir, strlen(dir) + 1);
    for (;;) {
        if (probe(up) == 0)
            return LCE_OK;   /* DIR, or a writable one DIR can be made in */
        if (check_dir_hook != NULL)
            check_dir_hook(up);
        if (path_exists(up)) {
            if (probe(up) == 0)
                return LCE_OK;   /* it was made in between */
            break;   /* exists, but not a writable directory */
        }
        if (strcmp(up, ".") == 0 || strcmp(up, "/") == 0)
            break;
        n = strlen(up);
        while (n > 0 && up[n - 1] == '/')
            up[--n] = '\0';
        while (n > 0 && up[n - 1] != '/')
            up[--n] = '\0';
        while (n > 1 && up[n - 1] == '/')
            up[--n] = '\0';
        if (n == 0)
            memcpy(up, ".", 2);
    }
    return lce_diag_set(d, LCE_ERR_IO, "%s: output directory cannot be "
                        "created or is not writable", dir);
}

int lce_run_prepare_dir(const char *dir, lce_diag *d)
{
    char cmd[LCE_SCENE_PATH + 48];
    int rc = dir_usable(dir, d);
    if (rc != LCE_OK)
        return rc;
    if (probe(dir) == 0)
        return LCE_OK;
    /* C99 has no mkdir(); the path is checked above, so quoting is safe,
     * and mkdir's own complaint is not passed on (the line below says it
     * once). */
    snprintf(cmd, sizeof cmd, "mkdir -p '%s' 2>/dev/null", dir);
    if (system(NULL) == 0)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot create the output "
                            "directory (no command processor); create it "
                            "by hand", dir);
    (void)system(cmd);
    if (probe(dir) != 0)
        return lce_diag_set(d, LCE_ERR_IO, "%s: output directory cannot be "
                            "created or is not writable", dir);
    return LCE_OK;
}

/* Whether the progress line is wanted: C99 has no isatty, so "auto" takes
 * TERM set and not "dumb", and CI unset, as the sign of a terminal. */
static int progress_wanted(int mode)
{
    const char *term, *ci;
    if (mode == LCE_PROGRESS_ON)
        return 1;
    if (mode == LCE_PROGRESS_OFF)
        return 0;
    term = getenv("TERM");
    ci = getenv("CI");
    return term != NULL && term[0] != '\0' && strcmp(term, "dumb") != 0 &&
           ci == NULL;
}

static void progress_print(double strain, double end, double steps_per_s,
                           double rate_strain_s)
{
    double left = rate_strain_s > 0 ? (end - strain) / rate_strain_s : 0;
    long l;
    if (!(left < 1e9))
        left = 1e9;  /* ~32 years; converting a larger left (or inf, from a
                        tiny rate) to long would be undefined */
    l = left > 0 ? (long)(left + 0.5) : 0;
    fprintf(msgs(), "\r%5.1f%%  strain %.4f  %.0f steps/s  "
            "left %ld:%02ld:%02ld  ", 100.0 * strain / end, strain,
            steps_per_s, l / 3600, (l / 60) % 60, l % 60);
    fflush(msgs());
}

/* Writes DIR/summary.txt (temporary file, then rename); why: the cause of
 * a stop (a status other than ok), or NULL. */
static int write_summary(const char *dir, const lce_scene *s,
                         const lce_world *w, const lce_run_result *r,
                         const char *status, const char *why, lce_diag *d)
{
    char path[LCE_SCENE_PATH + 16], tmp[LCE_SCENE_PATH + 24];
    FILE *f;
    int bad;
    int rc = join(path, sizeof path, dir, "summary.txt", d);
    if (rc != LCE_OK)
        return rc;
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    f = fopen(tmp, "wb");
    if (f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot write", tmp);
    fprintf(f, "# lce run summary (SI units)\n");
    fprintf(f, "scene: %s\n", s->path[0] ? s->path : "(none)");
    fprintf(f, "title: %s\n", s->title);
    fprintf(f, "mesh: %s\n", s->mesh);
    fprintf(f, "status: %s\n", status);
    if (why != NULL) { /* one line: the message's own newlines cannot be */
        const char *c;
        fputs("stop_reason: ", f);
        for (c = why; *c != '\0'; c++)
            fputc(*c == '\n' || *c == '\r' ? ' ' : *c, f);
        fputc('\n', f);
    }
    fprintf(f, "nodes: %ld\n", (long)w->n_nodes);
    fprintf(f, "tets: %ld\n", (long)w->n_tets);
    fprintf(f, "element: %s\n",
            lce_params_element_name(&s->p));
    {
        char driven[96];
        lce_drive_describe(w, driven, sizeof driven);
        fprintf(f, "driven_nodes: %s\n", driven);
    }
    fprintf(f, "final_strain: %.6g\n", r->strain);
    fprintf(f, "steps: %lld\n", (long long)r->steps);
    fprintf(f, "cpu_time_s: %.3f\n", r->cpu_s);
    fprintf(f, "wall_time_s: %.0f\n", r->wall_s);
    fprintf(f, "element_steps_per_s: %.4g\n", r->elem_steps_per_s);
    fprintf(f, "dt_s: %.6g\n", w->dt);
    fprintf(f, "dt_cutbacks: %d\n", (int)w->n_cutbacks);
    fprintf(f, "solver: %s\n",
            s->p.solver == LCE_SOLVER_FIRE
                ? "fire"
                : s->p.solver == LCE_SOLVER_LBFGS ? "lbfgs" : "dynamic");
    if (s->p.solver != LCE_SOLVER_DYNAMIC) {
        fprintf(f, "qs_strain_step: %.6g\n", s->p.qs_strain_step);
        fprintf(f, "qs_iterations: %lld\n", (long long)w->qs_iters);
        fprintf(f, "qs_increments_unconverged: %ld\n",
                (long)w->qs_unconverged);
        fprintf(f, "qs_cutbacks: %ld\n", (long)w->qs_cuts);
        if (s->p.solver == LCE_SOLVER_LBFGS && w->lbfgs != NULL) {
            fprintf(f, "lbfgs_preconditioner: %s\n",
                    w->lbfgs->factored == 2   ? "tangent"
                    : w->lbfgs->factored > 0 ? "cholesky"
                                             : "block-jacobi");
            fprintf(f, "lbfgs_tangent_factorisations: %ld\n",
                    (long)w->qs_tangents);
        }
        if (s->p.qs_branch) {
            fprintf(f, "qs_branch_checks: %ld\n", (long)w->qs_checks);
            fprintf(f, "qs_branch_switches: %ld\n", (long)w->qs_switches);
            fprintf(f, "qs_branch_unresolved_checks: %ld\n",
                    (long)w->qs_unresolved);
            fprintf(f, "qs_branch_first_switch_strain: %.6g\n",
                    w->qs_switch_first);
            fprintf(f, "qs_branch_last_stable_strain: %.6g\n",
                    w->qs_stable_last);
            fprintf(f, "qs_branch_first_unstable_strain: %.6g\n",
                    w->qs_unstable_first);
        }
    }
    fprintf(f, "dt_limit_s: %.6g\n", w->dt_limit);
    fprintf(f, "speed_m_per_s: %.6g\n", s->p.speed);
    fprintf(f, "mass_scale: %.6g\n", s->p.mass_scale);
    fprintf(f, "max_stress_Pa: %.6g\n", r->max_stress);
    if (r->strain_sin2phi >= 0)
        fprintf(f, "strain_sin2phi_gt_0.05: %.6g\n", r->strain_sin2phi);
    else
        fprintf(f, "strain_sin2phi_gt_0.05: none\n");
    fprintf(f, "rows: %d\n", r->n_rows);
    {   /* the final state's domain walls (lce_analysis.wall_width_ref)
         * beside the in-plane element size: their ratio says whether the
         * walls were resolved (issue 20 item 7).  The last row measured
         * them; a restart that measured no row measures here. */
        lce_analysis a;
        lce_diag dd;
        long nw = r->walls_final;
        double ww = r->wall_width_final;
        if (nw < 0 && lce_analysis_measure(w, &a, &dd) == LCE_OK) {
            nw = a.n_walls;
            ww = a.wall_width_ref;
        }
        if (nw >= 0) {
            fprintf(f, "walls_final: %ld\n", nw);
            fprintf(f, "wall_width_ref_m: %.6g\n", ww);
            fprintf(f, "inplane_h_m: %.6g\n",
                    lce_analysis_inplane_h(w->mesh));
        }
    }
    /* numerical health: relaxation bound, energy balance, worst element */
    fprintf(f, "relax_steps_unconverged: %lld\n",
            (long long)w->relax_unconverged);
    {
        lce_obs o;
        double total, budget;
        lce_world_observe(w, &o);
        total = o.e_elastic + o.e_nematic + o.e_frank + o.e_kinetic;
        budget = lce_world_budget(w);
        fprintf(f, "min_detF: %.6g\n", o.min_detF);
        fprintf(f, "energy_total_J: %.6g\n", total);
        fprintf(f, "energy_budget_J: %.6g\n", budget);
        fprintf(f, "energy_balance_rel_error: %.3g\n",
                budget != 0.0 ? (total - budget) / budget : 0.0);
    }
    if (s->p.solver == LCE_SOLVER_LBFGS && w->lbfgs != NULL &&
        w->lbfgs->factored == -1)
        fprintf(msgs(), "lce run: warning: solver = lbfgs used the nodal "
                        "block-Jacobi preconditioner (slow): the rest-state "
                        "stiffness is singular (rollers)\n");
    if (w->qs_unconverged > 0)
        fprintf(msgs(), "lce run: warning: %ld increments were not balanced "
                        "within qs_max_iter = %d %s\n",
                (long)w->qs_unconverged, s->p.qs_max_iter,
                s->p.solver == LCE_SOLVER_FIRE ? "FIRE iterations"
                                               : "force evaluations");
    if (w->relax_unconverged > 0)
        fprintf(msgs(), "lce run: warning: director relaxation ran out of "
                        "its %d sweeps in %lld steps (relax_sweeps)\n",
                w->p.relax_sweeps, (long long)w->relax_unconverged);
    bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        remove(tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed", tmp);
    }
    if (rename(tmp, path) != 0) {
        remove(tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot rename to %s", tmp,
                            path);
    }
    return LCE_OK;
}

/* The file names of the polariser image and the VTK state at strain e. */
static void image_name(char *b, size_t n, double e)
{
    snprintf(b, n, "polariser_e%g.png", e);
}

/* ... and of the signed-rotation image written beside it. */
static void rotation_name(char *b, size_t n, double e)
{
    snprintf(b, n, "rotation_e%g.png", e);
}

static void vtk_name(char *b, size_t n, double e)
{
    snprintf(b, n, "state_e%g.vtk", e);
}

/* Removes DIR/NAME.tmp for every NAME this run can write: the temporary
 * files a run killed by a signal leaves (an ended run leaves none). */
static void remove_stale_tmps(const lce_scene *s, const char *dir)
{
    static const char *const fixed[] = {
        "series.csv", "analysis.csv", "summary.txt", "stress_strain.svg",
        "checkpoint.lcec", "last_good.vtk", "movie.gif", "frames.pvd"};
    char name[80], tmp[88], path[LCE_SCENE_PATH + 96];
    int k, nf = (int)(sizeof fixed / sizeof fixed[0]);
    for (k = 0; k < nf + 2 * s->n_images + s->n_vtk; k++) {
        if (k < nf)
            snprintf(name, sizeof name, "%s", fixed[k]);
        else if (k < nf + s->n_images)
            image_name(name, sizeof name, s->images_at[k - nf]);
        else if (k < nf + s->n_images + s->n_vtk)
            vtk_name(name, sizeof name, s->vtk_at[k - nf - s->n_images]);
        else
            rotation_name(name, sizeof name,
                          s->images_at[k - nf - s->n_images - s->n_vtk]);
        snprintf(tmp, sizeof tmp, "%s.tmp", name);
        if (join(path, sizeof path, dir, tmp, NULL) == LCE_OK)
            remove(path);
    }
    for (k = 0; s->vtk_every > 0 && k < RUN_MAX_FRAMES &&
                (double)k * s->vtk_every <= s->p.strain_end * (1 + 1e-9);
         k++) {
        lce_vtu_frame_name(name, sizeof name, k);
        snprintf(tmp, sizeof tmp, "%s.tmp", name);
        if (join(path, sizeof path, dir, tmp, NULL) == LCE_OK)
            remove(path);
    }
}

/* Keeps the running maxima of one observation. */
static void track(lce_run_result *r, const lce_obs *o)
{
    if (o->stress > r->max_stress)
        r->max_stress = o->stress;
    if (r->strain_sin2phi < 0 && o->sin2phi > SIN2PHI_ONSET)
        r->strain_sin2phi = o->strain;
}

/* Writes the plot of the series. */
static int write_plot(const lce_scene *s, const char *dir,
                      const lce_run_result *r, lce_diag *d)
{
    char path[LCE_SCENE_PATH + 32];
    const lce_obs *series[1];
    const char *labels[1];
    int n[1];
    int rc = join(path, sizeof path, dir, "stress_strain.svg", d);
    if (rc != LCE_OK)
        return rc;
    series[0] = r->rows;
    labels[0] = s->name;
    n[0] = r->n_rows;
    return lce_svg_write_curves(path, s->title, series, n, labels, 1, d);
}

/* The refusal of results already in DIR (without --force). */
static int refuse_existing(const char *path, lce_diag *d)
{
    return lce_diag_set(d, LCE_ERR_USAGE, "%s exists: results are not "
                        "overwritten; use --force or another --out", path);
}

/* Whether the checkpoint restart lies in the run's output directory (the
 * results there are then its own to continue). */
static int restart_in_own_dir(const lce_scene *s, const char *restart)
{
    char own[LCE_SCENE_PATH + 32], from[LCE_SCENE_PATH + 32];
    const char *slash = strrchr(restart, '/');
    size_t n = slash != NULL ? (size_t)(slash - restart) : 0;
    if (s->out[0] != '\0')
        snprintf(own, sizeof own, "%s", s->out);
    else
        snprintf(own, sizeof own, "out/%s", s->name);
    if (slash == NULL)
        snprintf(from, sizeof from, ".");
    else if (n == 0)
        snprintf(from, sizeof from, "/");
    else
        snprintf(from, sizeof from, "%.*s", (int)n, restart);
    return same_dir(own, from);
}

/* The polariser image of the reference shape must fit the image buffer:
 * found before the run, not at its first image after hours.  The message
 * names the largest png_width that fits. */
static int check_png_width(const lce_scene *s, const lce_world *w,
                           lce_diag *d)
{
    lce_view v;
    int wmax = s->png_width;
    if (s->n_images == 0 || lce_png_view_fit(w, wmax, &v, NULL) == LCE_OK)
        return LCE_OK;
    while (wmax > 16 && lce_png_view_fit(w, wmax, &v, NULL) != LCE_OK)
        wmax = wmax * 9 / 10;
    while (wmax < s->png_width &&
           lce_png_view_fit(w, wmax + 1, &v, NULL) == LCE_OK)
        wmax++;
    return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: png_width %d makes an "
                        "image of this mesh larger than LCE_MAX_IMAGE_PIXELS "
                        "= %ld: use png_width <= %d (or rebuild with make "
                        "EXTRA_CFLAGS=-DLCE_MAX_IMAGE_PIXELS=N)", s->mesh,
                        s->png_width, (long)LCE_MAX_IMAGE_PIXELS, wmax);
}

/* Warnings (msgs()) for a run that is legal but probably not meant: files
 * listed beyond strain_end, very many increments or steps. */
static void warn_long_run(const lce_scene *s, const lce_world *w,
                          double de_step)
{
    if ((s->n_images > 0 &&
         s->images_at[s->n_images - 1] > s->p.strain_end * (1 + 1e-6)) ||
        (s->n_vtk > 0 &&
         s->vtk_at[s->n_vtk - 1] > s->p.strain_end * (1 + 1e-6)))
        fprintf(msgs(), "lce run: warning: images_at or vtk_at lists strains "
                        "beyond strain_end %g; those files are not "
                        "written\n", s->p.strain_end);
    if (s->p.solver != LCE_SOLVER_DYNAMIC &&
        s->p.strain_end / s->p.qs_strain_step > 1e5)
        fprintf(msgs(), "lce run: warning: strain_end %g in increments of "
                        "qs_strain_step %g is %.3g increments, each a force "
                        "balance of hundreds of element passes\n",
                s->p.strain_end, s->p.qs_strain_step,
                s->p.strain_end / s->p.qs_strain_step);
    if (s->p.solver == LCE_SOLVER_DYNAMIC && s->p.strain_end / de_step > 1e9)
        fprintf(msgs(), "lce run: warning: %s: strain_end %g needs ~%.3g "
                        "steps of dt = %.3g s (%.3g element-steps); the "
                        "smallest element sets dt (lce info shows the mesh "
                        "quality)\n",
                s->mesh, s->p.strain_end, s->p.strain_end / de_step, w->dt,
                s->p.strain_end / de_step * (double)w->n_tets);
}

/* Checks everything that can be checked before the mesh is read. */
static int run_check(const lce_scene *s, int force, char *dir,
                     lce_diag *d)
{
    char path[LCE_SCENE_PATH + 16];
    long rows;
    int rc;
    if (s->mesh[0] == '\0')
        return lce_diag_set(d, LCE_ERR_USAGE, "%s: no mesh given (key "
                            "'mesh')", s->path[0] ? s->path : "scene");
    if (s->p.load == LCE_LOAD_NONE)
        return lce_diag_set(d, LCE_ERR_USAGE, "%s: load = none drives "
                            "nothing; a run needs load = film or disk",
                            s->path[0] ? s->path : "scene");
    rows = lce_run_rows_needed(s);
    if (rows > LCE_MAX_SAMPLES)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "strain_end %g with "
                            "sample_every %g needs %ld rows, more than %d: "
                            "raise sample_every or rebuild with make "
                            "MAX_SAMPLES=%ld", s->p.strain_end,
                            s->sample_every, rows, LCE_MAX_SAMPLES, rows);
    if (s->vtk_every > 0 &&
        s->p.strain_end / s->vtk_every >= RUN_MAX_FRAMES)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "vtk_every %g with "
                            "strain_end %g makes more than %d frames "
                            "(frame_NNNN.vtu): raise vtk_every",
                            s->vtk_every, s->p.strain_end, RUN_MAX_FRAMES);
    if (s->out[0] != '\0')
        snprintf(dir, LCE_SCENE_PATH, "%s", s->out);
    else if (snprintf(dir, LCE_SCENE_PATH, "out/%s", s->name) >=
             LCE_SCENE_PATH)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "output directory name "
                            "too long");
    rc = dir_usable(dir, d);
    if (rc != LCE_OK)
        return rc;
    rc = join(path, sizeof path, dir, "series.csv", d);
    if (rc != LCE_OK)
        return rc;
    if (!force && path_exists(path))
        return refuse_existing(path, d);
    return lce_run_check_dir(dir, d);
}

/* Fills the timing fields of r. */
static void stamp(lce_run_result *r, const lce_world *w, clock_t c0,
                  time_t t0, double strain)
{
    r->cpu_s = (double)(clock() - c0) / CLOCKS_PER_SEC;
    r->wall_s = difftime(time(NULL), t0);
    r->strain = strain;
    /* solver = fire: per FIRE iteration (one element pass each), of this
     * call's iterations, as steps - steps0 counts this call's steps (a
     * restart's checkpoint carries the iterations before it) */
    r->elem_steps_per_s =
        r->cpu_s > 0 ? (double)w->n_tets *
                           (double)(w->p.solver != LCE_SOLVER_DYNAMIC
                                        ? w->qs_iters - r->qs_iters0
                                        : r->steps - r->steps0) /
                           r->cpu_s
                     : 0;
}

/* Measures the director field (lce_analysis_measure) into r->ana[k] and
 * writes the row of DIR/analysis.csv that goes with series.csv's row k
 * (r->rows[k]). */
static int analysis_row(lce_analysis_csv *ac, const lce_world *w,
                        lce_run_result *r, int k, lce_diag *d)
{
    lce_analysis a;
    int rc = lce_analysis_measure(w, &a, d);
    if (rc != LCE_OK)
        return rc;
    lce_analysis_pack(&a, r->ana[k]);
    r->walls_final = a.n_walls;
    r->wall_width_final = a.wall_width_ref;
    return lce_analysis_csv_row(ac, r->rows[k].step, r->rows[k].strain,
                                r->ana[k], d);
}

/* The strain per step at w's current dt (*de_step), and a bound on the
 * steps to add `strain` more: 1.5x the steady-rate count + 1000, plus
 * the ramp's extra (uniform acceleration to ramp_strain takes twice the
 * steps of the steady rate: ramp_strain / de_step more).  Before a run,
 * after a restart and after a cutback.  The caller has checked that the
 * counts fit (lce_run_checkpointed: at most 9e15 steps, 1e8 increments). */
static int64_t strain_steps(const lce_scene *s, const lce_world *w,
                            double strain, double *de_step)
{
    if (s->p.solver != LCE_SOLVER_DYNAMIC) { /* a step is one increment */
        *de_step = s->p.qs_strain_step;
        return (int64_t)ceil(strain / *de_step) + 2;
    }
    *de_step = s->p.speed * w->dt / w->gauge0;
    return (int64_t)((1.5 * strain + s->p.ramp_strain) / *de_step) + 1000;
}

/* solver = fire: n increments of de (the last one cut to end on
 * strain_end); with qs_branch = mode each balanced increment from
 * qs_branch_from on is checked for stability (src/branch.c), and a switch
 * off a saddle is said on the messages stream. */
static int qs_steps(const lce_scene *s, lce_world *w, int64_t n, double de,
                    lce_diag *d)
{
    int64_t k;
    for (k = 0; k < n; k++) {
        lce_qs_info info;
        double left = s->p.strain_end - lce_world_strain(w);
        int rc = lce_qs_increment(w, left < de && left > 1e-9 * de ? left : de,
                                  &info, d);
        if (rc != LCE_OK)
            return rc;
        if (s->p.qs_branch &&
            lce_world_strain(w) >= s->p.qs_branch_from - 1e-9 * de) {
            lce_branch_info bi;
            rc = lce_branch_check(w, &bi, d);
            if (rc != LCE_OK)
                return rc;
            fprintf(msgs(), "lce run: strain %.6g: lowest eigenvalue %.4g "
                    "N/m (residual %.2g, %ld LOBPCG iterations): %s",
                    lce_world_strain(w), bi.lambda, bi.residual,
                    (long)bi.iters,
                    !bi.unstable && bi.resolved ? "stable\n"
                    : !bi.unstable ? "no negative eigenvalue found, not "
                    "resolved (residual above 1e-2: stability not shown; "
                    "raise qs_branch_iters)\n"
                    : bi.switched ? "a saddle; " : "a saddle, no descent "
                    "found along its mode (kept)\n");
            if (bi.switched)
                fprintf(msgs(), "stepped %.3g m down its mode, U %.6g -> "
                        "%.6g J (%+.3g permille) in %ld L-BFGS evaluations"
                        "%s\n", bi.step, bi.u0, bi.u1,
                        1e3 * (bi.u1 - bi.u0) / fabs(bi.u0), (long)bi.evals,
                        bi.converged ? "" : " (not balanced)");
        }
    }
    return LCE_OK;
}

/* The first multiple of every beyond strain + tol. */
static double next_multiple(double every, double strain, double tol)
{
    return (floor((strain + tol) / every) + 1.0) * every;
}

int lce_run(const lce_scene *s, int force, lce_world *w, lce_mesh *m,
            lce_run_result *r, lce_diag *d)
{
    return lce_run_checkpointed(s, force, 0.0, NULL, w, m, r, d);
}


/* ===================================================================
 * The outputs of a run: what is written when.
 *
 * Every file written while the run goes on has one writer in the table
 * `writers` below: its strain marks (`next`: the strain of its next file
 * or row, HUGE_VAL when none is left) and what it writes once the run has
 * reached them (`due`).  The loop calls outputs_due once after every chunk
 * and never steps past the nearest mark of any writer (outputs_next), so
 * each file lands on the first step that reaches its strain (within tol),
 * however the loop is cut into chunks: what makes a restarted run match an
 * uninterrupted one.  Files written once: stress_strain.svg and
 * summary.txt at the end (outputs_end), last_good.vtk on a blow-up
 * (run_fail).  A new output is a writer here and a line in the table.
 * =================================================================== */

/* The state of every output of one run. */
typedef struct run_out {
    const lce_scene *s;
    const char *dir;        /* the output directory */
    double tol;             /* a strain is reached within tol (no unit) */
    lce_csv csv;            /* series.csv */
    lce_analysis_csv ac;    /* analysis.csv */
    lce_movie mv;           /* movie.gif (movie_frames > 0) */
    double next_sample;     /* strain of the next row (no unit) */
    int next_img, next_vtk; /* next entries of images_at, vtk_at */
    int next_frame;         /* index of the next vtk_every frame */
    double ckpt_every;      /* --checkpoint-every (0: never) */
    double next_ckpt;       /* strain of the next checkpoint */
} run_out;

typedef struct run_writer {
    const char *files;   /* what it writes, and when */
    double (*next)(const run_out *o);
    int (*due)(run_out *o, const lce_world *w, lce_run_result *r,
               const lce_obs *ob, lce_diag *d);
} run_writer;

/* series.csv, analysis.csv: a row every sample_every and at strain_end. */
static double rows_next(const run_out *o) { return o->next_sample; }

static int rows_due(run_out *o, const lce_world *w, lce_run_result *r,
                    const lce_obs *ob, lce_diag *d)
{
    const lce_scene *s = o->s;
    const double strain = ob->strain;
    int rc;
    if (strain < o->next_sample - o->tol && strain < s->p.strain_end - o->tol)
        return LCE_OK;
    r->rows[r->n_rows++] = *ob;
    rc = lce_csv_row(&o->csv, ob, d);
    if (rc == LCE_OK)
        rc = analysis_row(&o->ac, w, r, r->n_rows - 1, d);
    if (rc != LCE_OK)
        return rc;
    while (o->next_sample <= strain + o->tol)
        o->next_sample += s->sample_every;
    if (r->n_rows == LCE_MAX_SAMPLES && strain < s->p.strain_end - o->tol)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "more than %d rows "
                            "(LCE_MAX_SAMPLES)", LCE_MAX_SAMPLES);
    return LCE_OK;
}

/* polariser_eX.png and rotation_eX.png at each images_at strain. */
static double images_next(const run_out *o)
{
    return o->next_img < o->s->n_images ? o->s->images_at[o->next_img]
                                        : HUGE_VAL;
}

static int images_due(run_out *o, const lce_world *w, lce_run_result *r,
                      const lce_obs *ob, lce_diag *d)
{
    char name[64], path[LCE_SCENE_PATH + 64];
    int rc;
    (void)r;
    while (ob->strain >= images_next(o) - o->tol) {
        const double e = o->s->images_at[o->next_img];
        image_name(name, sizeof name, e);
        rc = join(path, sizeof path, o->dir, name, d);
        if (rc == LCE_OK)
            rc = lce_png_write_polariser(path, w, o->s->png_width, d);
        rotation_name(name, sizeof name, e);
        if (rc == LCE_OK)
            rc = join(path, sizeof path, o->dir, name, d);
        if (rc == LCE_OK)
            rc = lce_png_write_rotation(path, w, o->s->png_width, d);
        if (rc != LCE_OK)
            return rc;
        o->next_img++;
    }
    return LCE_OK;
}

/* state_eX.vtk at each vtk_at strain. */
static double vtk_next(const run_out *o)
{
    return o->next_vtk < o->s->n_vtk ? o->s->vtk_at[o->next_vtk] : HUGE_VAL;
}

static int vtk_due(run_out *o, const lce_world *w, lce_run_result *r,
                   const lce_obs *ob, lce_diag *d)
{
    char name[64], path[LCE_SCENE_PATH + 64];
    int rc;
    (void)r;
    while (ob->strain >= vtk_next(o) - o->tol) {
        vtk_name(name, sizeof name, o->s->vtk_at[o->next_vtk]);
        rc = join(path, sizeof path, o->dir, name, d);
        if (rc == LCE_OK)
            rc = lce_vtk_write(path, w, d);
        if (rc != LCE_OK)
            return rc;
        o->next_vtk++;
    }
    return LCE_OK;
}

/* frame_NNNN.vtu and frames.pvd every vtk_every: frame k at the applied
 * strain k * vtk_every <= strain_end, the collection rewritten (atomically)
 * after each frame so that it always lists the frames on disk. */
static double frames_mark(const run_out *o, int k)
{
    const double e = (double)k * o->s->vtk_every;
    return o->s->vtk_every > 0 && e <= o->s->p.strain_end + o->tol ? e
                                                                     : HUGE_VAL;
}

static double frames_next(const run_out *o)
{
    return frames_mark(o, o->next_frame);
}

/* The index of the first frame due after strain (a restart goes on from
 * it): what frames_due leaves after a call at strain, as the frames and
 * the .pvd a checkpoint's run wrote are a function of its strain alone. */
static int frames_after(const run_out *o, double strain)
{
    int k;
    if (!(o->s->vtk_every > 0))
        return 0;
    k = (int)fmin(floor((strain + o->tol) / o->s->vtk_every), RUN_MAX_FRAMES);
    if (k < 0)
        k = 0;
    while (k > 0 && frames_mark(o, k - 1) - o->tol > strain)
        k--;
    while (k < RUN_MAX_FRAMES && frames_mark(o, k) - o->tol <= strain)
        k++;
    return k;
}

static int frames_due(run_out *o, const lce_world *w, lce_run_result *r,
                      const lce_obs *ob, lce_diag *d)
{
    char name[32], path[LCE_SCENE_PATH + 32];
    int rc;
    (void)r;
    while (ob->strain >= frames_next(o) - o->tol) {
        lce_vtu_frame_name(name, sizeof name, o->next_frame);
        rc = join(path, sizeof path, o->dir, name, d);
        if (rc == LCE_OK)
            rc = lce_vtu_write(path, w, ob->strain, d);
        if (rc == LCE_OK)
            rc = join(path, sizeof path, o->dir, "frames.pvd", d);
        if (rc == LCE_OK)
            rc = lce_pvd_write(path, o->next_frame + 1, o->s->vtk_every, d);
        if (rc != LCE_OK)
            return rc;
        o->next_frame++;
    }
    return LCE_OK;
}

/* movie.gif: movie_frames frames evenly from 0 to strain_end. */
static double movie_next(const run_out *o)
{
    return lce_movie_next_strain(&o->mv);
}

static int movie_due(run_out *o, const lce_world *w, lce_run_result *r,
                     const lce_obs *ob, lce_diag *d)
{
    int rc = LCE_OK;
    (void)r;
    while (rc == LCE_OK && ob->strain >= movie_next(o) - o->tol)
        rc = lce_movie_frame(&o->mv, w, ob->strain, d);
    return rc;
}

/* Writes DIR/checkpoint.lcec: the world, the series so far and the
 * writers' marks. */
static int write_checkpoint(const run_out *o, const lce_world *w,
                            const lce_run_result *r, lce_diag *d)
{
    char path[LCE_SCENE_PATH + 32];
    lce_ckpt_cursor c;
    int rc = join(path, sizeof path, o->dir, "checkpoint.lcec", d);
    if (rc != LCE_OK)
        return rc;
    c.sample_every = o->s->sample_every;
    c.next_sample = o->next_sample;
    c.next_img = o->next_img;
    c.next_vtk = o->next_vtk;
    return lce_checkpoint_write(w, r, &c, path, d);
}

/* checkpoint.lcec every checkpoint_every (last in the table: it saves the
 * other writers' marks as they are after this chunk). */
static double ckpt_next(const run_out *o) { return o->next_ckpt; }

static int ckpt_due(run_out *o, const lce_world *w, lce_run_result *r,
                    const lce_obs *ob, lce_diag *d)
{
    int rc;
    if (ob->strain < o->next_ckpt - o->tol)
        return LCE_OK;
    rc = write_checkpoint(o, w, r, d);
    o->next_ckpt = next_multiple(o->ckpt_every, ob->strain, o->tol);
    return rc;
}

/* What is written when, in the order it is written after a chunk. */
static const run_writer writers[] = {
    {"series.csv, analysis.csv: every sample_every, at strain_end",
     rows_next, rows_due},
    {"polariser_eX.png, rotation_eX.png: at images_at", images_next,
     images_due},
    {"state_eX.vtk: at vtk_at", vtk_next, vtk_due},
    {"frame_NNNN.vtu, frames.pvd: every vtk_every", frames_next, frames_due},
    {"movie.gif: movie_frames frames from 0 to strain_end", movie_next,
     movie_due},
    {"checkpoint.lcec: every --checkpoint-every", ckpt_next, ckpt_due},
};
#define N_WRITERS ((int)(sizeof writers / sizeof writers[0]))

/* Every writer's files whose strain the run has reached at ob. */
static int outputs_due(run_out *o, const lce_world *w, lce_run_result *r,
                       const lce_obs *ob, lce_diag *d)
{
    int k, rc = LCE_OK;
    for (k = 0; k < N_WRITERS && rc == LCE_OK; k++)
        rc = writers[k].due(o, w, r, ob, d);
    return rc;
}

/* The strain the next chunk must not pass: the nearest mark of any
 * writer beyond strain, strain_end, and at most CHUNK_STRAIN ahead. */
static double outputs_next(const run_out *o, double strain)
{
    double t = o->s->p.strain_end;
    int k;
    for (k = 0; k < N_WRITERS; k++) {
        double e = writers[k].next(o);
        if (e < t && e > strain)
            t = e;
    }
    return fmin(t, strain + CHUNK_STRAIN);
}

/* Opens series.csv, analysis.csv and movie.gif (after the stale .tmp
 * files of a killed run are gone). */
static int outputs_open(run_out *o, const lce_world *w, int keep,
                        lce_diag *d)
{
    char path[LCE_SCENE_PATH + 16];
    int rc = join(path, sizeof path, o->dir, "series.csv", d);
    /* again now that DIR exists: "res/new/.." is res only once res/new
     * is there; then the leftovers of a killed run go */
    if (rc == LCE_OK && !keep && path_exists(path))
        rc = refuse_existing(path, d);
    if (rc == LCE_OK)
        remove_stale_tmps(o->s, o->dir);
    if (rc == LCE_OK)
        rc = lce_csv_open(&o->csv, path, d);
    if (rc != LCE_OK)
        return rc;
    rc = join(path, sizeof path, o->dir, "analysis.csv", d);
    if (rc == LCE_OK)
        rc = lce_analysis_csv_open(&o->ac, path, d);
    if (rc != LCE_OK) {
        lce_csv_abort(&o->csv);
        return rc;
    }
    if (o->s->movie_frames > 0) {
        rc = join(path, sizeof path, o->dir, "movie.gif", d);
        if (rc == LCE_OK)
            rc = lce_movie_begin(&o->mv, path, w, o->s->movie_frames,
                                 o->s->p.strain_end, o->s->png_width, d);
        if (rc != LCE_OK) {
            lce_csv_abort(&o->csv);
            lce_analysis_csv_abort(&o->ac);
            return rc;
        }
    }
    return LCE_OK;
}

/* Removes the files being written (a run that fails before it starts). */
static void outputs_abort(run_out *o)
{
    lce_csv_abort(&o->csv);
    lce_analysis_csv_abort(&o->ac);
    lce_gif_abort(&o->mv.gif);
}

/* A restart: the series and the analysis so far, exactly as they were
 * written (the checkpoint holds both; the files of a killed run were only
 * PATH.tmp, removed by outputs_open), so a restart, also from a checkpoint
 * copied elsewhere, writes every row the run it continues wrote. */
static int outputs_replay(run_out *o, const lce_run_result *r, lce_diag *d)
{
    int i, rc = LCE_OK;
    for (i = 0; i < r->n_rows && rc == LCE_OK; i++) {
        rc = lce_csv_row(&o->csv, &r->rows[i], d);
        if (rc == LCE_OK)
            rc = lce_analysis_csv_row(&o->ac, r->rows[i].step,
                                      r->rows[i].strain, r->ana[i], d);
    }
    return rc;
}

/* The end of a finished run: the movie, the final checkpoint (for a
 * resumed run to a larger strain_end), series.csv and analysis.csv
 * renamed into place, the plot and the summary. */
static int outputs_end(run_out *o, const lce_world *w,
                       const lce_run_result *r, lce_diag *d)
{
    int rc = LCE_OK;
    if (o->s->movie_frames > 0)
        rc = lce_gif_finish(o->mv.gif.path, d);
    if (rc == LCE_OK && o->ckpt_every > 0)
        rc = write_checkpoint(o, w, r, d);
    if (rc != LCE_OK) {
        lce_csv_abort(&o->csv);
        lce_analysis_csv_abort(&o->ac);
        return rc;
    }
    rc = lce_csv_close(&o->csv, d);
    if (rc == LCE_OK)
        rc = lce_analysis_csv_close(&o->ac, d);
    else
        lce_analysis_csv_abort(&o->ac);
    if (rc == LCE_OK)
        rc = write_plot(o->s, o->dir, r, d);
    if (rc == LCE_OK)
        rc = write_summary(o->dir, o->s, w, r, "ok", NULL, d);
    return rc;
}

/* Ends an unstable or failed run: the CSV so far, the last good state,
 * the plot, the movie so far and the summary.  Returns the original
 * code, d keeping its message. */
static int run_fail(const lce_scene *s, lce_world *w, lce_run_result *r,
                    run_out *out, clock_t c0, time_t t0, int code,
                    lce_diag *d)
{
    lce_diag d2;
    char path[LCE_SCENE_PATH + 16];
    const char *dir = r->out_dir;
    lce_obs o;
    lce_world_observe(w, &o);
    stamp(r, w, c0, t0, o.strain);
    if (r->n_rows < LCE_MAX_SAMPLES &&
        (r->n_rows == 0 || o.step > r->rows[r->n_rows - 1].step)) {
        r->rows[r->n_rows++] = o;
        (void)lce_csv_row(&out->csv, &o, &d2);
        (void)analysis_row(&out->ac, w, r, r->n_rows - 1, &d2);
    }
    (void)lce_csv_close(&out->csv, &d2);
    (void)lce_analysis_csv_close(&out->ac, &d2);
    if (code == LCE_ERR_UNSTABLE &&
        join(path, sizeof path, dir, "last_good.vtk", &d2) == LCE_OK)
        (void)lce_vtk_write(path, w, &d2);
    (void)write_plot(s, dir, r, &d2);
    /* the movie up to here (nothing if movie_frames = 0) */
    if (join(path, sizeof path, dir, "movie.gif", &d2) == LCE_OK)
        (void)lce_gif_finish(path, &d2);
    (void)write_summary(dir, s, w, r,
                        code == LCE_ERR_UNSTABLE ? "unstable" : "failed",
                        d != NULL ? d->msg : "(no message)", &d2);
    return code;
}

/* ===================================================================
 * Setup: everything checked, the mesh read and the world built before
 * any output exists.
 * =================================================================== */

/* A mesh that is not there: the message says where it was looked for and
 * why, since the same text resolves differently by where it is given
 * (mesh = in a scene file: from the scene's directory, like an include;
 * mesh= on the command line: from the current directory, like any
 * argument), and names the other place when the file is there. */
static int mesh_missing(const lce_scene *s, lce_diag *d)
{
    char sdir[LCE_SCENE_PATH], alt[2 * LCE_SCENE_PATH + 2];
    const char *slash = strrchr(s->path, '/'), *raw = s->mesh;
    size_t n;
    int k, by = LCE_SET_DEFAULT, line = 0;
    for (k = 0; k < lce_scene_key_count(); k++)
        if (strcmp(lce_scene_key_name(k), "mesh") == 0) {
            by = s->set_by[k];
            line = s->set_line[k];
        }
    if (slash == NULL)
        snprintf(sdir, sizeof sdir, ".");
    else
        snprintf(sdir, sizeof sdir, "%.*s", (int)(slash - s->path),
                 s->path);
    n = strlen(sdir);
    if (by == LCE_SET_FILE && strncmp(raw, sdir, n) == 0 && raw[n] == '/')
        raw += n + 1;   /* the text of the scene's line */
    if (raw[0] == '/' || by == LCE_SET_DEFAULT || s->path[0] == '\0')
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open", s->mesh);
    if (by == LCE_SET_CLI) {
        int there;
        snprintf(alt, sizeof alt, "%s/%s", sdir, raw);
        there = path_exists(alt);
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open (mesh= on the "
                            "command line is relative to the current "
                            "directory%s%s%s)", s->mesh,
                            there ? "; relative to the scene's directory "
                                    "it is " : "",
                            there ? alt : "", there ? ", which exists" : "");
    }
    return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open (mesh = %s at %s:%d "
                        "is relative to the scene's directory %s%s)",
                        s->mesh, raw, s->path, line, sdir,
                        path_exists(raw) ? "; the current directory has a "
                                           "file of that name" : "");
}

/* What the loop needs from the setup. */
typedef struct run_plan {
    double de_step;      /* strain per step (fire: per increment) */
    double tol;          /* a strain is reached within tol */
    int64_t max_steps;   /* the loop's bound */
} run_plan;

/* Checks the scene, the output directory and the options, reads the mesh,
 * builds the world, resumes a checkpoint (cursor c, else c untouched),
 * prints the warnings of a run that will start, and makes the output
 * directory. */
static int run_setup(const lce_scene *s, int force, double checkpoint_every,
                     const char *restart, lce_world *w, lce_mesh *m,
                     lce_run_result *r, lce_ckpt_cursor *c, run_plan *pl,
                     int *keep, lce_diag *d)
{
    int rc;
    double de_step;
    if (!(checkpoint_every >= 0) || !isfinite(checkpoint_every))
        return lce_diag_set(d, LCE_ERR_RANGE, "checkpoint_every %g must be "
                            ">= 0", checkpoint_every);
    /* a restart from a checkpoint in DIR continues the results in DIR, so
     * series.csv may exist; a checkpoint from elsewhere would replace
     * results it did not write, and needs --force */
    *keep = force || (restart != NULL && restart_in_own_dir(s, restart));
    rc = run_check(s, *keep, r->out_dir, d);
    if (rc != LCE_OK)
        return rc;
    rc = lce_mesh_read(m, s->mesh, d);
    if (rc == LCE_ERR_IO && !path_exists(s->mesh))
        return mesh_missing(s, d);
    if (rc != LCE_OK)
        return rc;
    rc = lce_perturb_mesh(m, s->perturb_amp, (uint64_t)s->perturb_seed, d);
    if (rc == LCE_OK) /* ^ seeded symmetry breaking (perturb.h; 0: off) */
        rc = lce_world_init(w, m, &s->p, d);
    lce_branch_reset(); /* qs_branch: no warm start from another run */
    if (rc != LCE_OK) {   /* the scene's physics on this mesh: name it */
        char why[sizeof d->msg];
        if (d == NULL)
            return rc;
        memcpy(why, d->msg, sizeof why);
        return lce_diag_set(d, rc, "%s: %s", s->mesh, why);
    }
    rc = check_png_width(s, w, d);
    if (rc != LCE_OK)
        return rc;
    /* Film: the clamps separate at speed; disk: the rim moves at speed;
     * both strains grow by speed dt / gauge0 per step. */
    de_step = s->p.speed * w->dt / w->gauge0;
    if (!(de_step > 0) || !isfinite(de_step))
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: no strain rate (speed %g"
                            " m/s, dt %g s, gauge %g m)", s->mesh,
                            s->p.speed, w->dt, w->gauge0);
    if (s->p.solver == LCE_SOLVER_LBFGS &&
        !(s->p.load == LCE_LOAD_FILM || s->p.load == LCE_LOAD_DISK))
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "solver = lbfgs needs load = film or disk (the "
                            "strain is imposed by the driven nodes)");
    if (s->p.solver == LCE_SOLVER_LBFGS && w->lbfgs != NULL) {
        /* the stiffness factor (built here, reused by the increments):
         * over capacity is refused before anything is written */
        rc = lce_qs_lbfgs_prepare(w, d);
        if (rc != LCE_OK)
            return rc;
    }
    if (s->p.solver != LCE_SOLVER_DYNAMIC) {
        /* no time steps: the speed only maps strain to the time column */
        if (!isfinite((s->p.strain_end + s->p.ramp_strain) * w->gauge0 /
                      s->p.speed))
            return lce_diag_set(d, LCE_ERR_RANGE, "%s: speed %g m/s makes "
                                "the time of strain_end %g overflow (gauge "
                                "%g m)", s->mesh, s->p.speed,
                                s->p.strain_end, w->gauge0);
    } else if ((1.5 * s->p.strain_end + s->p.ramp_strain) / de_step > 9e15)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: strain_end %g needs more "
                            "than 9e15 steps of dt = %g s (speed %g m/s, "
                            "gauge %g m)", s->mesh, s->p.strain_end, w->dt,
                            s->p.speed, w->gauge0);
    if (s->p.solver != LCE_SOLVER_DYNAMIC &&
        s->p.strain_end / s->p.qs_strain_step > 1e8)
        return lce_diag_set(d, LCE_ERR_RANGE, "strain_end %g in increments "
                            "of qs_strain_step %g is more than 1e8 "
                            "increments", s->p.strain_end,
                            s->p.qs_strain_step);
    pl->max_steps = strain_steps(s, w, s->p.strain_end, &pl->de_step);
    /* "Reached" a strain: within half a step, but never so loose that a
     * step larger than the whole run (a test of the blow-up guard) is
     * skipped or that two samples merge. */
    pl->tol = fmin(0.5 * pl->de_step,
                   0.25 * fmin(s->sample_every, s->p.strain_end));
    if (restart != NULL) {
        c->sample_every = s->sample_every;
        rc = lce_checkpoint_read(w, r, c, restart, d);
        if (rc != LCE_OK)
            return rc;
        if (lce_world_strain(w) > s->p.strain_end + pl->tol)
            return lce_diag_set(d, LCE_ERR_RANGE, "%s: checkpoint at strain "
                                "%g, beyond strain_end %g (a restart goes on "
                                "to the same or a larger strain_end)",
                                restart, lce_world_strain(w),
                                s->p.strain_end);
        if (w->n_cutbacks > 0) /* the checkpoint's halved dt */
            pl->max_steps = r->steps +
                            strain_steps(s, w, s->p.strain_end, &pl->de_step);
    }
    /* warnings only for a run that passed every check above */
    warn_long_run(s, w, pl->de_step);
    if (s->p.solver != LCE_SOLVER_DYNAMIC &&
        lce_qs_force_tol(w) < 2.0 * lce_qs_force_floor(w))
        fprintf(msgs(), "lce run: warning: qs_tol = %g is near the round-off "
                        "floor of this build's %d-byte reals (~%.2g): "
                        "increments may not balance; use qs_tol >= %.2g%s\n",
                s->p.qs_tol, (int)sizeof(lce_real),
                s->p.qs_tol * lce_qs_force_floor(w) / lce_qs_force_tol(w),
                s->p.qs_tol * 4.0 * lce_qs_force_floor(w) /
                    lce_qs_force_tol(w),
                sizeof(lce_real) < sizeof(double) ? " or a double build" : "");
    if (s->p.solver == LCE_SOLVER_DYNAMIC) {
        const double ulps = lce_run_drift_ulps(w, LCE_COORD_EPS),
                     xmax = lce_world_max_coord(w);
        if (ulps < LCE_RUN_MIN_DRIFT_ULPS)
            fprintf(msgs(), "lce run: warning: a time step moves the clamps "
                            "by %.2g m, %.1f ulps of this build's %d-byte "
                            "coordinates (up to %.2g m): rounding will drive "
                            "the motion, and the run may stop as a blow-up; "
                            "%s\n", ulps * LCE_COORD_EPS * xmax, ulps,
                    (int)sizeof(lce_coord), xmax,
                    sizeof(lce_coord) < sizeof(double)
                        ? "build without COORD=float (tools/BENCH.md)"
                        : "pull faster or raise cfl_fraction");
    }
    /* the directory is made only now, when the run is sure to start, so a
     * run refused above leaves no empty directory behind */
    return lce_run_prepare_dir(r->out_dir, d);
}

/* ===================================================================
 * The loop.
 * =================================================================== */

/* One chunk of n steps (solver = fire: n increments).  A blow-up with
 * dt_cutbacks left halves dt and goes on from the restored last good
 * state (the rows written since it stay): returns 1 then. */
static int run_chunk(const lce_scene *s, lce_world *w, lce_run_result *r,
                     int64_t n, run_plan *pl, int show, lce_diag *d)
{
    int rc;
    if (s->p.solver != LCE_SOLVER_DYNAMIC)
        rc = qs_steps(s, w, n, pl->de_step, d);
    else
        rc = lce_world_step(w, n, d);
    r->steps = w->step;
    if (rc == LCE_ERR_UNSTABLE && w->n_cutbacks < s->p.dt_cutbacks &&
        s->p.solver == LCE_SOLVER_DYNAMIC) {
        w->dt *= 0.5;
        w->n_cutbacks++;
        pl->max_steps = r->steps +
                        strain_steps(s, w, s->p.strain_end -
                                     lce_world_strain(w), &pl->de_step);
        if (show)
            fputc('\n', msgs());
        fprintf(msgs(), "lce run: %s; dt halved to %.6g s (cutback %d of "
                "%d)\n", d->msg, w->dt, (int)w->n_cutbacks,
                s->p.dt_cutbacks);
        return 1;
    }
    if (rc != LCE_OK && show)
        fputc('\n', msgs());
    return rc;
}

int lce_run_checkpointed(const lce_scene *s, int force,
                         double checkpoint_every, const char *restart,
                         lce_world *w, lce_mesh *m, lce_run_result *r,
                         lce_diag *d)
{
    run_out out;
    run_plan pl;
    lce_ckpt_cursor c;
    double strain, steps_per_s = 0;
    int64_t chunk = 10;
    int keep = 0, show, rc;
    clock_t c0, c_last;
    time_t t0;
    lce_obs o;

    memset(r, 0, sizeof *r);
    memset(&out, 0, sizeof out);   /* no movie frames: next HUGE_VAL */
    memset(&pl, 0, sizeof pl);
    r->strain_sin2phi = -1;
    r->walls_final = -1;
    r->max_stress = -HUGE_VAL;
    c.next_sample = 0.0;   /* a new run: a row, images, ... at strain 0 */
    c.next_img = c.next_vtk = 0;
    rc = run_setup(s, force, checkpoint_every, restart, w, m, r, &c, &pl,
                   &keep, d);
    if (rc != LCE_OK)
        return rc;
    out.s = s;
    out.dir = r->out_dir;
    out.tol = pl.tol;
    out.next_sample = c.next_sample;
    out.next_img = c.next_img;
    out.next_vtk = c.next_vtk;
    out.next_frame = restart != NULL ? frames_after(&out, lce_world_strain(w))
                                     : 0;
    out.ckpt_every = checkpoint_every;
    out.next_ckpt = HUGE_VAL;
    rc = outputs_open(&out, w, keep, d);
    if (rc != LCE_OK)
        return rc;
    lce_world_observe(w, &o);
    strain = o.strain;
    if (restart == NULL) {
        track(r, &o);
        rc = outputs_due(&out, w, r, &o, d);
    } else
        rc = outputs_replay(&out, r, d);
    if (rc != LCE_OK) {
        outputs_abort(&out);
        return rc;
    }
    r->started = 1;
    if (checkpoint_every > 0)
        out.next_ckpt = next_multiple(checkpoint_every, strain, pl.tol);
    show = progress_wanted(s->progress);
    r->steps0 = r->steps;
    r->qs_iters0 = w->qs_iters;
    c0 = c_last = clock();
    t0 = time(NULL);

    while (strain < s->p.strain_end - pl.tol) {
        /* Steps at the full rate to come within tol of the next mark: no
         * earlier step of the chunk can be within tol (the rate never
         * exceeds de_step). */
        double want = ceil((outputs_next(&out, strain) - pl.tol - strain) /
                           pl.de_step - 1e-6);
        int64_t n = want < 1 ? 1 : (int64_t)want;
        clock_t c1;
        double cpu;
        if (n > chunk)
            n = chunk;
        if (r->steps + n > pl.max_steps) {
            lce_diag_set(d, LCE_ERR_NOCONV, "%s: strain %g after %lld steps"
                         " has not reached strain_end %g", s->mesh, strain,
                         (long long)r->steps, s->p.strain_end);
            return run_fail(s, w, r, &out, c0, t0, LCE_ERR_NOCONV, d);
        }
        rc = run_chunk(s, w, r, n, &pl, show, d);
        if (rc == 1) {   /* cut back: on from the last good state */
            strain = lce_world_strain(w);
            continue;
        }
        if (rc != LCE_OK)
            return run_fail(s, w, r, &out, c0, t0, rc, d);
        lce_world_observe(w, &o);
        track(r, &o);
        strain = o.strain;
        rc = outputs_due(&out, w, r, &o, d);
        if (rc != LCE_OK)
            return run_fail(s, w, r, &out, c0, t0, rc, d);

        /* Size the chunks to ~CHUNK_SECONDS of processor time. */
        c1 = clock();
        cpu = (double)(c1 - c0) / CLOCKS_PER_SEC;
        if (cpu > 0.05) {
            double sps = (double)r->steps / cpu;
            int64_t k = (int64_t)(sps * CHUNK_SECONDS);
            chunk = k < 1 ? 1 : k;
        } else if (chunk < ((int64_t)1 << 40)) {
            chunk *= 2;
        }
        if (show && (double)(c1 - c_last) / CLOCKS_PER_SEC >= 1.0) {
            steps_per_s = cpu > 0 ? (double)r->steps / cpu : 0;
            progress_print(strain, s->p.strain_end, steps_per_s,
                           steps_per_s * pl.de_step);
            c_last = c1;
        }
    }
    if (show)
        fprintf(msgs(), "\r%5.1f%%  strain %.4f  done%30s\n", 100.0,
                strain, "");
    stamp(r, w, c0, t0, strain);
    return outputs_end(&out, w, r, d);
}
