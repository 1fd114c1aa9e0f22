/*
 * cli.c -- the command-line program `lce`: subcommands run, info, homog,
 * bench and their --help.  Every error is one line on the message stream
 * and an exit code (lce --help lists them): 0 ok, 1 numerical failure,
 * 2 usage or bad input, 3 a file cannot be read or written.
 */
#include "lce/scene.h"
#include "lce/homog.h"
#include "lce/checkpoint.h"
#include "lce/report.h"
#include "lce/hotloop.h"
#include "lce/drive.h"
#include "lce/analysis.h"
#include "lce/frank.h"
#include "lce/perturb.h"
#include "lce/mode.h"
#include "lce/stripes.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
/* Only in the opt-in OpenMP build (make OMP=1; README): omp_get_wtime, the
 * wall clock for lce bench's rate with threads.  The default build is libc
 * + libm only and never sees this header. */
#ifdef _OPENMP
#include <omp.h>
#endif

/* The big state lives here, once: the program runs one thing at a time. */
static lce_mesh cli_mesh;
static lce_world cli_world;
static lce_lbfgs_work cli_lbfgs; /* solver = lbfgs (lbfgs.h) */

lce_lbfgs_work *lce_cli_lbfgs(void) { return &cli_lbfgs; }
static lce_run_result cli_result;
static lce_homog_point cli_points[LCE_HOMOG_MAX_POINTS];
static lce_report_work cli_report;

int lce_cli_exit_code(int err)
{
    switch (err) {
    case LCE_OK: return LCE_EXIT_OK;
    case LCE_ERR_UNSTABLE:
    case LCE_ERR_NOCONV: return LCE_EXIT_RUNTIME;
    case LCE_ERR_IO: return LCE_EXIT_IO;
    default: return LCE_EXIT_USAGE;
    }
}

static const char help_main[] =
    "usage: lce SUBCOMMAND [ARGS]\n"
    "\n"
    "  lce run SCENE [key=value ...] [--out DIR] [--force] [--quiet]\n"
    "          [--checkpoint-every DE] [--restart FILE]\n"
    "        run one experiment (a scene file) into DIR\n"
    "  lce info MESH           describe a .lcem mesh\n"
    "  lce homog [key=value ...]\n"
    "        homogeneous single-point stress-strain table (the oracle)\n"
    "  lce bench MESH [key=value ...] [steps=N]\n"
    "        time the step loop on a mesh\n"
    "  lce stripes SCENE [key=value ...] [strain=S] [nmax=N]\n"
    "        the energy ladder: seeded states of 0..N stripes, relaxed\n"
    "  lce mode SCENE [key=value ...] [strain=S] [n=N]\n"
    "        a balanced state's stability: its lowest eigenpairs\n"
    "  lce report DIR          the paper's numbers beside ours, from the\n"
    "        runs of make paper in DIR: DIR/report.md, DIR/rate.svg,\n"
    "        DIR/figN_RUN.png\n"
    "  lce SUBCOMMAND --help   help for one subcommand\n"
    "\n"
    "Scene keys (units, defaults): meshes/scenes/README.md\n"
    "\n"
    "exit codes:\n"
    "  0  success\n"
    "  1  numerical failure (unstable run, iteration out of its bound)\n"
    "  2  usage error or bad input (scene, mesh, value, refused overwrite)\n"
    "  3  a file cannot be read or written\n";

static const char help_run[] =
    "usage: lce run SCENE [key=value ...] [--out DIR] [--force] [--quiet]\n"
    "               [--checkpoint-every DE] [--restart FILE]\n"
    "\n"
    "Reads the scene file, applies the key=value overrides (same keys and\n"
    "checks as the file; see meshes/scenes/README.md), reads the mesh and\n"
    "pulls the sample to strain_end, writing into DIR:\n"
    "  series.csv          observables every sample_every of strain\n"
    "  stress_strain.svg   engineering stress and <sin^2 phi> vs strain\n"
    "  summary.txt         final strain, steps, times, dt, max stress, ...\n"
    "  polariser_eX.png    crossed-polariser image at each images_at strain\n"
    "  rotation_eX.png     beside it: the director's signed rotation\n"
    "  movie.gif           with movie_frames=N: the polariser view, N frames\n"
    "  state_eX.vtk        VTK state at each vtk_at strain\n"
    "  frames.pvd          with vtk_every=DE: ParaView time series of\n"
    "                      frame_NNNN.vtu, one every DE of strain\n"
    "  last_good.vtk       the last good state when a run goes unstable\n"
    "Before the run it prints the domain-wall width xi = sqrt(frank_K/mu)\n"
    "beside the mesh's in-plane element size h (mean in-plane edge), with\n"
    "a warning when h > 1.5 xi: the stripes are then the mesh's.\n"
    "\n"
    "  --out DIR   output directory (default: key out, else\n"
    "              out/<scene name>);"
" only A-Z a-z 0-9 . _ / + - in the name;\n"
    "              created if needed\n"
    "  --force     overwrite results in DIR (without it, an existing\n"
    "              DIR/series.csv is refused)\n"
    "  --quiet     no progress line (same as progress=off)\n"
    "  --checkpoint-every DE\n"
    "              write DIR/checkpoint.lcec every DE of applied strain\n"
    "              and at the end (0 = never, the default)\n"
    "  --restart FILE\n"
    "              resume from a checkpoint written by a run of the same\n"
    "              scene (same mesh and parameters; strain_end may be\n"
    "              larger): DIR/series.csv is rewritten with the rows so far\n"
    "              and continued, bitwise as an uninterrupted run\n"
    "\n"
    "exit codes: 0 ok, 1 unstable/numerical failure, 2 usage or bad input,\n"
    "3 a file cannot be read or written\n";

static const char help_info[] =
    "usage: lce info MESH\n"
    "\n"
    "Reads and validates a .lcem mesh and prints its size, volume, bounding\n"
    "box, element quality and groups.\n"
    "exit codes: 0 ok, 2 bad mesh, 3 cannot read\n";

static const char help_homog[] =
    "usage: lce homog [key=value ...]\n"
    "\n"
    "Stress-strain of one homogeneous material point under uniaxial stretch\n"
    "along x (lateral faces free), minimised over F and the director.\n"
    "load=biaxial: equibiaxial stretch in the xy plane instead (F_xx = F_yy\n"
    "= 1 + strain, F_xy = 0, the z face free: the uniformly pulled disk;\n"
    "the stress is P_xx = P_yy); load=uniaxial is the default.\n"
    "Keys: angle (degrees, = angle_deg), S, mu (Pa), B (Pa, = bulk),\n"
    "alpha (Pa), beta (Pa), emax (largest strain, 0.5), de (strain step,\n"
    "0.005), load, and any model key of meshes/scenes/README.md (not the\n"
    "keys of a mesh, a run's driver or output files: those are refused).\n"
    "Prints '# ' header lines and the columns: strain  eng_stress_Pa  "
    "phi_deg\n"
    "J (det F)  lambda1 lambda2 lambda3 (principal stretches, descending).\n"
    "Where the path reaches or jumps to a collapsed branch (det F <= 1e-6,\n"
    "the St Venant-Kirchhoff collapse) a '# ' line says so, phi is nan\n"
    "(the rotation of a singular F is undefined) and stderr has a warning.\n"
    "exit codes: 0 ok, 1 no convergence, 2 bad key or value\n";

static const char help_bench[] =
    "usage: lce bench MESH [key=value ...] [steps=N] [skeleton=1]\n"
    "\n"
    "Builds a world on the mesh (load = film when the mesh has the groups\n"
    "clamp_left and clamp_right, unless load is given), takes a warm-up of\n"
    "10 steps, then times N steps (default 200) of processor time.  On the\n"
    "fast element loop it also prints the flops and streamed bytes per\n"
    "element-step (counted by hand) and the GFLOP/s and GB/s they make\n"
    "(build/lce_peak measures the machine's side).  skeleton=1 then times\n"
    "N passes of the element pass's memory accesses alone (its gathers,\n"
    "stores and scatter with ~90 flops per tet: a ceiling for its rate).\n"
    "The last line is 'element_steps_per_s: X'.\n"
    "exit codes: 0 ok, 1 unstable, 2 bad input, 3 cannot read the mesh\n";

static int is_help(const char *a)
{
    return strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0;
}

static int usage_error(FILE *err, const char *cmd, const char *what,
                       const char *arg)
{
    fprintf(err, "lce%s%s: %s%s%s%s (see lce%s%s --help)\n",
            cmd[0] ? " " : "", cmd, what, arg ? " '" : "", arg ? arg : "",
            arg ? "'" : "", cmd[0] ? " " : "", cmd);
    return LCE_EXIT_USAGE;
}

static int fail(FILE *err, const char *cmd, int code, const lce_diag *d)
{
    fprintf(err, "lce %s: %s\n", cmd, d->msg);
    return lce_cli_exit_code(code);
}

/* --- run --- */

/* lce run's wall-resolution lines (issue 20 item 7; analysis.h): xi =
 * sqrt(frank_K/mu) beside the mesh's in-plane element size, and a warning
 * when h > LCE_ANALYSIS_WALL_RATIO xi, on out before the run starts.  Not
 * on the message stream: at the paper's frank_K (xi = 0.42 um) every
 * committed mesh is unresolved, so it is a property of the result, printed
 * with the result lines, not a problem of the run.  The mesh is read here
 * once more (~1% of even a short run); a mesh that cannot be read prints
 * nothing, and lce_run reports it in its own order. */
static void walls_print(const lce_scene *s, FILE *out)
{
    lce_walls wl;
    if (lce_mesh_read(&cli_mesh, s->mesh, NULL) != LCE_OK)
        return;
    lce_analysis_walls(&cli_mesh, &s->p, &wl);
    if (!wl.applies)
        return;
    fprintf(out, "%s: walls: xi = sqrt(frank_K/mu) = %.3g m, in-plane "
            "element size h = %.3g m (mean in-plane edge), h/xi = %.3g\n",
            s->name, wl.xi, wl.h, wl.ratio);
    if (!wl.resolved)
        fprintf(out, "%s: warning: domain walls unresolved: h/xi = %.3g > "
                "%g, so stripe widths and counts are set by the mesh "
                "(issue 20: they converge for h <~ xi); use elements of at "
                "most %.3g m in the film plane or frank_K >= %.3g N\n",
                s->name, wl.ratio, LCE_ANALYSIS_WALL_RATIO,
                LCE_ANALYSIS_WALL_RATIO * wl.xi,
                s->p.mu * (wl.h / LCE_ANALYSIS_WALL_RATIO) *
                    (wl.h / LCE_ANALYSIS_WALL_RATIO));
    fprintf(out, "%s: neighbour term: effective K along x, y, z = %.3g, "
            "%.3g, %.3g x frank_K (the elements' shapes: src/README.md "
            "section 5)\n", s->name, wl.M[0][0], wl.M[1][1], wl.M[2][2]);
    if (wl.M_off)
        fprintf(out, "%s: warning: the neighbour term's in-plane Frank "
                "constant is %.3g (x) and %.3g (y) x frank_K on this mesh, "
                "off by more than %g, so stripes are those of another K; "
                "use elements about as thick as they are wide (an "
                "extruded film: more layers)\n", s->name, wl.M[0][0],
                wl.M[1][1], LCE_FRANK_TENSOR_TOL);
    if (wl.M[2][2] > LCE_FRANK_TALL_ZZ)
        fprintf(out, "%s: warning: the elements are much taller than wide "
                "(the neighbour term's K through the thickness is %.3g x "
                "frank_K, above %g): such meshes selected more stripes "
                "than any other (tools/BENCH.md \"The walls' width\"); "
                "refine through the thickness with the plane\n", s->name,
                wl.M[2][2], LCE_FRANK_TALL_ZZ);
}

/* The final state's domain walls as the run measured them
 * (lce_run_result.walls_final, wall_width_final: summary.txt's), against
 * the in-plane element size h: where walls were found, one line with
 * their count and mean width in elements, and a warning when that is below
 * LCE_ANALYSIS_WALL_ELEMS, where the study found the walls' width still
 * moving with the mesh (tools/BENCH.md "The walls' width").  After xi's
 * check above, which predicts before the run, this one reads the result. */
static void final_walls_print(const lce_scene *s, const lce_run_result *r,
                              FILE *out)
{
    double h;
    if (!(s->p.frank_K > 0) || r->walls_final <= 0)
        return;
    h = lce_analysis_inplane_h(cli_world.mesh);
    if (!(h > 0))
        return;
    fprintf(out, "%s: final walls: %ld on the 5 reference lines, mean "
            "width %.3g m = %.2f in-plane elements (h = %.3g m)\n", s->name,
            (long)r->walls_final, r->wall_width_final,
            r->wall_width_final / h, h);
    if (r->wall_width_final < LCE_ANALYSIS_WALL_ELEMS * h)
        fprintf(out, "%s: warning: the walls span fewer than %g elements: "
                "their width is not converged, and the stripe count may "
                "be the mesh's (tools/BENCH.md \"The walls' width\")\n",
                s->name, LCE_ANALYSIS_WALL_ELEMS);
}

static int cmd_run(int argc, char **argv, FILE *out, FILE *err)
{
    static lce_scene s;
    lce_diag d;
    const char *scene = NULL, *out_dir = NULL, *restart = NULL;
    double ck_every = 0;
    int force = 0, quiet = 0, ck_given = 0, i, rc;
    /* First pass: options and the scene path. */
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (is_help(a)) {
            fputs(help_run, out);
            return LCE_EXIT_OK;
        } else if (strcmp(a, "--force") == 0) {
            force = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
        } else if ((strcmp(a, "--out") == 0 && out_dir != NULL) ||
                   (strcmp(a, "--restart") == 0 && restart != NULL) ||
                   (strcmp(a, "--checkpoint-every") == 0 && ck_given)) {
            return usage_error(err, "run", "option given twice:", a);
        } else if (strcmp(a, "--out") == 0) {
            if (i + 1 >= argc)
                return usage_error(err, "run", "--out needs a directory",
                                   NULL);
            out_dir = argv[++i];
            if (out_dir[0] == '\0')
                return usage_error(err, "run", "--out needs a directory, "
                                   "got an empty name", NULL);
        } else if (strcmp(a, "--restart") == 0) {
            if (i + 1 >= argc)
                return usage_error(err, "run", "--restart needs a "
                                   "checkpoint file", NULL);
            restart = argv[++i];
            if (restart[0] == '\0')
                return usage_error(err, "run", "--restart needs a checkpoint "
                                   "file, got an empty name", NULL);
        } else if (strcmp(a, "--checkpoint-every") == 0) {
            char *end;
            if (i + 1 >= argc)
                return usage_error(err, "run", "--checkpoint-every needs a "
                                   "strain increment", NULL);
            errno = 0;
            ck_given = 1;
            ck_every = strtod(argv[++i], &end);
            if (end == argv[i] || *end != '\0' || errno != 0 ||
                strpbrk(argv[i], "xX") != NULL || !isfinite(ck_every) ||
                !(ck_every == 0 || (ck_every >= 1e-9 && ck_every <= 10)))
                return usage_error(err, "run", "--checkpoint-every must be "
                                   "0 or a decimal number in [1e-9, 10], "
                                   "got", argv[i]);
        } else if (a[0] == '-') {
            return usage_error(err, "run", "unknown option", a);
        } else if (strchr(a, '=') == NULL) {
            if (scene != NULL)
                return usage_error(err, "run", "more than one scene file; "
                                   "second is", a);
            scene = a;
        }
    }
    if (scene == NULL)
        return usage_error(err, "run", "no scene file given", NULL);
    lce_scene_default(&s);
    rc = lce_scene_read(&s, scene, &d);
    if (rc != LCE_OK)
        return fail(err, "run", rc, &d);
    for (i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--out") == 0 ||
            strcmp(argv[i], "--restart") == 0 ||
            strcmp(argv[i], "--checkpoint-every") == 0) {
            i++;
            continue;
        }
        if (argv[i][0] == '-' || strchr(argv[i], '=') == NULL)
            continue;
        rc = lce_scene_override(&s, argv[i], &d);
        if (rc != LCE_OK)
            return fail(err, "run", rc, &d);
    }
    rc = lce_scene_finish(&s, &d);
    if (rc != LCE_OK)
        return fail(err, "run", rc, &d);
    if (out_dir != NULL) {
        if (strlen(out_dir) + 1 > sizeof s.out)
            return usage_error(err, "run", "--out directory name too long",
                               NULL);
        memcpy(s.out, out_dir, strlen(out_dir) + 1);
    }
    if (quiet)
        s.progress = LCE_PROGRESS_OFF;
    walls_print(&s, out);
    lce_run_set_messages(err);
    cli_world.lbfgs = &cli_lbfgs;
    rc = lce_run_checkpointed(&s, force, ck_every, restart, &cli_world,
                              &cli_mesh, &cli_result, &d);
    lce_run_set_messages(NULL);
    if (rc != LCE_OK) {
        if (cli_result.started) { /* it ran: the cause, then where */
            fprintf(err, "lce run: %s; stopped at strain %g after %lld "
                    "steps, results so far in %s\n", d.msg, cli_result.strain,
                    (long long)cli_result.steps, cli_result.out_dir);
            return lce_cli_exit_code(rc);
        }
        return fail(err, "run", rc, &d);
    }
    fprintf(out, "%s: strain %g in %lld steps, %.1f s processor time "
            "(%.3g element-steps/s); %d rows; results in %s\n", s.name,
            cli_result.strain, (long long)cli_result.steps, cli_result.cpu_s,
            cli_result.elem_steps_per_s, cli_result.n_rows,
            cli_result.out_dir);
    {   /* what the mesh groups drove (a grip on part of a face: its own) */
        char driven[96];
        lce_drive_describe(&cli_world, driven, sizeof driven);
        fprintf(out, "%s: driven nodes: %s\n", s.name, driven);
    }
    final_walls_print(&s, &cli_result, out);
    return LCE_EXIT_OK;
}

/* --- info --- */

static int cmd_info(int argc, char **argv, FILE *out, FILE *err)
{
    lce_diag d;
    int rc;
    if (argc >= 1 && is_help(argv[0])) {
        fputs(help_info, out);
        return LCE_EXIT_OK;
    }
    if (argc != 1)
        return usage_error(err, "info", "expects exactly one mesh file",
                           NULL);
    rc = lce_mesh_read(&cli_mesh, argv[0], &d);
    if (rc != LCE_OK)
        return fail(err, "info", rc, &d);
    fprintf(out, "mesh: %s\n", argv[0]);
    rc = lce_mesh_info_print(out, &cli_mesh);
    if (rc != LCE_OK) {
        fprintf(err, "lce info: cannot write the output\n");
        return LCE_EXIT_IO;
    }
    return LCE_EXIT_OK;
}

/* --- homog --- */

/* Parses the whole of v as a finite number > 0 (end pointer, errno). */
static int parse_pos(const char *v, double *x)
{
    char *end;
    double t;
    errno = 0;
    t = strtod(v, &end);
    if (end == v || *end != '\0' || errno != 0 || !isfinite(t) || !(t > 0))
        return -1;
    *x = t;
    return 0;
}

/* bench and homog write no files and take no mesh key: a key of lce run's
 * outputs or driver (homog: also of the load) would be ignored, so it is
 * refused.  LCE_EXIT_OK if none is set. */
static int refuse_run_keys(const lce_scene *s, const char *cmd, int homog,
                           FILE *err)
{
    /* lce run's outputs and driver */
    static const char *const run_keys[] = {
        "mesh", "out", "title", "strain_end", "sample_every", "images_at",
        "vtk_at", "png_width", "movie_frames", "vtk_every", "progress",
        "perturb_amp", "perturb_seed", NULL};
    /* homog also: one material point, no mesh to load or step */
    static const char *const load_keys[] = {
        "load", "speed", "clamp_depth", "ramp_strain", "dt_cutbacks",
        "roller", "dt", "cfl_fraction", "threads", "solver", NULL};
    const char *const *lists[2] = {run_keys, load_keys};
    int l, k;
    for (l = 0; l < (homog ? 2 : 1); l++)
        for (k = 0; lists[l][k] != NULL; k++)
            if (lce_scene_is_set(s, lists[l][k]))
                return usage_error(err, cmd, homog
                                       ? "key not used by lce homog (one "
                                         "material point, no mesh, no "
                                         "files):"
                                       : "key not used by lce bench (the "
                                         "mesh is the first argument; no "
                                         "files are written):",
                                   lists[l][k]);
    return LCE_EXIT_OK;
}

/* Before point i of the homog table: a '# ' line where the path enters
 * or leaves a collapsed branch (det F <= LCE_HOMOG_COLLAPSED_J; homog.h),
 * and on entering a warning on err.  "reaches": det F was already small
 * (< 0.05) at the point before; "jumps": it was not. */
static void homog_branch_note(FILE *out, FILE *err, const lce_homog_point *q,
                              int i)
{
    const lce_homog_point *a = i > 0 ? &q[i - 1] : NULL;
    if (q[i].collapsed && (a == NULL || !a->collapsed)) {
        const char *how = a == NULL || a->J < 0.05 ? "reaches" : "jumps to";
        fprintf(out, "# strain %g: the path %s a collapsed branch: det F = "
                "%.3g", q[i].strain, how, q[i].J);
        if (a != NULL)
            fprintf(out, " (%.3g at strain %g)", a->J, a->strain);
        fprintf(out, ", <= %g counts as det F <= 0 (the minimiser keeps det "
                "F > 0; the energy is even in it); phi undefined (nan)\n",
                LCE_HOMOG_COLLAPSED_J);
        fprintf(err, "lce homog: warning: det F <= 0 (collapsed: det F = "
                "%.3g) at strain %g; the rows from there are the collapsed "
                "branch, phi printed as nan\n", q[i].J, q[i].strain);
    } else if (!q[i].collapsed && a != NULL && a->collapsed) {
        fprintf(out, "# strain %g: the path leaves the collapsed branch: det "
                "F = %.3g\n", q[i].strain, q[i].J);
    }
}

static int cmd_homog(int argc, char **argv, FILE *out, FILE *err)
{
    static lce_scene s;
    lce_diag d;
    double emax = 0.5, de = 0.005, npts;
    int i, rc, n = 0, seen_emax = 0, seen_de = 0, seen_load = 0;
    lce_homog_load load = LCE_HOMOG_UNIAXIAL;
    lce_scene_default(&s);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        char arg[LCE_SCENE_MAX_LINE + 16];
        const char *eq = strchr(a, '=');
        if (is_help(a)) {
            fputs(help_homog, out);
            return LCE_EXIT_OK;
        }
        if (eq == NULL)
            return usage_error(err, "homog", "expected key=value, got", a);
        if (strncmp(a, "emax=", 5) == 0 || strncmp(a, "de=", 3) == 0) {
            double *x = a[0] == 'e' ? &emax : &de;
            int *seen = a[0] == 'e' ? &seen_emax : &seen_de;
            if ((*seen)++)
                return usage_error(err, "homog", "duplicate key", a);
            if (parse_pos(eq + 1, x) != 0 || *x > 10)
                return usage_error(err, "homog", "bad value (must be a "
                                   "number in (0, 10]) in", a);
            continue;
        }
        /* homog's own loads (a scene's load keys name a mesh's driver) */
        if (strncmp(a, "load=", 5) == 0) {
            if (seen_load++)
                return usage_error(err, "homog", "duplicate key", a);
            if (strcmp(eq + 1, "biaxial") == 0)
                load = LCE_HOMOG_BIAXIAL;
            else if (strcmp(eq + 1, "uniaxial") != 0)
                return usage_error(err, "homog", "bad value (must be "
                                   "uniaxial or biaxial) in", a);
            continue;
        }
        /* The short names of the paper's symbols. */
        if (strncmp(a, "angle=", 6) == 0)
            snprintf(arg, sizeof arg, "angle_deg=%s", eq + 1);
        else if (strncmp(a, "B=", 2) == 0)
            snprintf(arg, sizeof arg, "bulk=%s", eq + 1);
        else
            snprintf(arg, sizeof arg, "%s", a);
        rc = lce_scene_override(&s, arg, &d);
        if (rc != LCE_OK)
            return fail(err, "homog", rc, &d);
    }
    rc = refuse_run_keys(&s, "homog", 1, err);
    if (rc != LCE_EXIT_OK)
        return rc;
    rc = lce_scene_finish(&s, &d);
    if (rc != LCE_OK)
        return fail(err, "homog", rc, &d);
    npts = floor(emax / de + 1e-9) + 1;
    if (npts > LCE_HOMOG_MAX_POINTS) {
        fprintf(err, "lce homog: emax/de gives %.3g points, more than %d "
                "(LCE_HOMOG_MAX_POINTS): raise de\n", npts,
                LCE_HOMOG_MAX_POINTS);
        return LCE_EXIT_USAGE;
    }
    rc = lce_homog_sweep_load(&s.p, load, emax, de, cli_points,
                              LCE_HOMOG_MAX_POINTS, &n, &d);
    if (rc != LCE_OK)
        return fail(err, "homog", rc, &d);
    fprintf(out, "# lce homog: %s, one material point\n",
            load == LCE_HOMOG_BIAXIAL
                ? "equibiaxial stretch in the xy plane (F_xx = F_yy = 1 + "
                  "strain, z face free)"
                : "uniaxial stretch along x");
    fprintf(out, "# mu=%g Pa B=%g Pa S=%g alpha=%g Pa beta=%g Pa "
            "angle=%g deg vol_mode=%s nematic=%d\n", s.p.mu, s.p.bulk,
            s.p.S, s.p.alpha, s.p.beta, s.p.angle_deg,
            s.p.vol_mode == LCE_VOL_J ? "j" : "svk", s.p.nematic);
    fprintf(out, "# strain  eng_stress_Pa  phi_deg  J  lambda1  lambda2  "
            "lambda3\n");
    for (i = 0; i < n; i++) {
        const lce_homog_point *q = &cli_points[i];
        homog_branch_note(out, err, cli_points, i);
        fprintf(out, "%.6f  %.6e  ", q->strain, q->stress);
        if (q->collapsed)
            fprintf(out, "nan");   /* printf's NaN spelling is the C
                                      library's; this one is fixed */
        else
            fprintf(out, "%.4f", q->phi_deg);
        fprintf(out, "  %.6e  %.6f  %.6f  %.6f\n", q->J, q->stretch[0],
                q->stretch[1], q->stretch[2]);
    }
    return ferror(out) ? LCE_EXIT_IO : LCE_EXIT_OK;
}

/* --- bench --- */

static int cmd_bench(int argc, char **argv, FILE *out, FILE *err)
{
    static lce_scene s;
    lce_diag d;
    const char *mesh = NULL;
    long steps = 200, warm;
    int i, rc, seen_steps = 0, skeleton = 0, seen_skel = 0;
    clock_t c0;
    double sec, wall = 0.0, rate, flops, bytes;
#ifdef _OPENMP
    double w0;
#endif
    lce_scene_default(&s);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (is_help(a)) {
            fputs(help_bench, out);
            return LCE_EXIT_OK;
        }
        if (strncmp(a, "steps=", 6) == 0) {
            char *end;
            if (seen_steps++)
                return usage_error(err, "bench", "duplicate key", a);
            steps = strtol(a + 6, &end, 10);
            if (end == a + 6 || *end != '\0' || steps < 1 ||
                steps > 1000000000L)
                return usage_error(err, "bench", "steps must be an integer "
                                   "in [1, 1e9], got", a);
        } else if (strncmp(a, "skeleton=", 9) == 0) {
            if (seen_skel++)
                return usage_error(err, "bench", "duplicate key", a);
            if (strcmp(a + 9, "0") != 0 && strcmp(a + 9, "1") != 0)
                return usage_error(err, "bench", "skeleton must be 0 or 1, "
                                   "got", a);
            skeleton = a[9] == '1';
        } else if (strchr(a, '=') != NULL) {
            rc = lce_scene_override(&s, a, &d);
            if (rc != LCE_OK)
                return fail(err, "bench", rc, &d);
        } else if (a[0] == '-') {
            return usage_error(err, "bench", "unknown option", a);
        } else if (mesh == NULL) {
            mesh = a;
        } else {
            return usage_error(err, "bench", "more than one mesh; second is",
                               a);
        }
    }
    if (mesh == NULL)
        return usage_error(err, "bench", "no mesh given", NULL);
    rc = refuse_run_keys(&s, "bench", 0, err);
    if (rc != LCE_EXIT_OK)
        return rc;
    rc = lce_scene_finish(&s, &d);
    if (rc != LCE_OK)
        return fail(err, "bench", rc, &d);
    rc = lce_mesh_read(&cli_mesh, mesh, &d);
    if (rc != LCE_OK)
        return fail(err, "bench", rc, &d);
    if (!lce_scene_is_set(&s, "load") &&
        lce_mesh_group_find(&cli_mesh, "clamp_left") >= 0 &&
        lce_mesh_group_find(&cli_mesh, "clamp_right") >= 0)
        s.p.load = LCE_LOAD_FILM;
    rc = lce_world_init(&cli_world, &cli_mesh, &s.p, &d);
    if (rc != LCE_OK) {   /* the physics on this mesh: name it */
        fprintf(err, "lce bench: %s: %s\n", mesh, d.msg);
        return lce_cli_exit_code(rc);
    }
    warm = steps < 10 ? steps : 10;
    rc = lce_world_step(&cli_world, warm, &d);
    if (rc != LCE_OK)
        return fail(err, "bench", rc, &d);
    c0 = clock();
#ifdef _OPENMP
    w0 = omp_get_wtime();
#endif
    rc = lce_world_step(&cli_world, steps, &d);
    sec = (double)(clock() - c0) / CLOCKS_PER_SEC;
#ifdef _OPENMP
    /* threads: the rate is per second of wall time (C99 has no wall clock
     * of that resolution; one thread's processor time is its wall time) */
    wall = omp_get_wtime() - w0;
#endif
    if (rc != LCE_OK)
        return fail(err, "bench", rc, &d);
    if (sec <= 0)
        sec = 1.0 / CLOCKS_PER_SEC;   /* below the clock's resolution */
    fprintf(out, "mesh: %s\n", mesh);
    fprintf(out, "tets: %ld\n", (long)cli_world.n_tets);
    fprintf(out, "nodes: %ld\n", (long)cli_world.n_nodes);
    fprintf(out, "load: %s\n", s.p.load == LCE_LOAD_FILM ? "film" :
            s.p.load == LCE_LOAD_DISK ? "disk" : "none");
    fprintf(out, "dt_s: %.6g\n", cli_world.dt);
    fprintf(out, "steps: %ld (after %ld warm-up)\n", steps, warm);
    fprintf(out, "threads: %d (partitions of the element pass; %s)\n",
            (int)cli_world.hot_parts,
#ifdef _OPENMP
            "in parallel, OpenMP build"
#else
            "one after another: build with OMP=1 to run them in parallel"
#endif
    );
    fprintf(out, "seconds: %.4f (processor time)\n", sec);
    if (wall > 0.0) {
        fprintf(out, "wall_seconds: %.4f\n", wall);
        sec = wall;
    }
    fprintf(out, "memory_reserved_bytes: %lu (sizeof(lce_world) + "
            "sizeof(lce_mesh))\n",
            (unsigned long)(sizeof(lce_world) + sizeof(lce_mesh)));
    rate = (double)cli_world.n_tets * (double)steps / sec;
    if (lce_world_cost(&cli_world, &flops, &bytes)) {
        /* the roofline's inputs (tools/BENCH.md; lce_peak measures the
         * machine's side) */
        fprintf(out, "flops_per_element_step: %.0f (counted by hand, "
                "src/hotloop.c)\n", flops);
        fprintf(out, "bytes_per_element_step: %.0f (streamed per tet, node "
                "passes included)\n", bytes);
        fprintf(out, "gflops_per_s: %.2f\n", rate * flops / 1e9);
        fprintf(out, "gbytes_per_s: %.2f\n", rate * bytes / 1e9);
    }
    if (skeleton) {
        /* after the timed steps (it leaves a meaningless state): the
         * pass's loads and stores alone, a ceiling for its rate */
        c0 = clock();
        lce_hotloop_skeleton(&cli_world, steps);
        sec = (double)(clock() - c0) / CLOCKS_PER_SEC;
        if (sec <= 0)
            sec = 1.0 / CLOCKS_PER_SEC;
        fprintf(out, "skeleton_element_steps_per_s: %.6g (the element "
                "pass's memory accesses alone, one thread, processor "
                "time)\n", (double)cli_world.n_tets * (double)steps / sec);
    }
    fprintf(out, "element_steps_per_s: %.6g\n", /* per wall second with
                                                   OpenMP, else processor */
            rate);
    return ferror(out) ? LCE_EXIT_IO : LCE_EXIT_OK;
}

/* --- stripes --- */

static const char help_stripes[] =
    "usage: lce stripes SCENE [key=value ...] [strain=S] [nmax=N]\n"
    "                   [nmin=N] [phi0=DEG] [shear=G]\n"
    "\n"
    "The energy ladder of stripe states (issue 20): on the scene's mesh\n"
    "(load = film) and for N = nmin, ..., nmax, seeds a state of N stripe\n"
    "domains at the engineering strain S (the director turned by +phi0 and\n"
    "-phi0 about z in N equal bands across the reference width, y, and the\n"
    "matching alternating shear dx/dY of amplitude G in the displacement;\n"
    "N = 0: unturned, no shear), relaxes it to balance with the scene's\n"
    "quasi-static solver (fire, or lbfgs; one increment from rest to S)\n"
    "and measures it with the stripe measure of analysis.csv.  Prints '# '\n"
    "lines, then one line per N:\n"
    "  stripes N energy_J E stable yes|no count_after M width_m W\n"
    "      width_def_m W' stress_Pa P balanced yes|no iterations I\n"
    "(E elastic + nematic + Frank energy; M the median stripe count of the\n"
    "five reference-frame lines; stable: M = N; W, W' the mean width in\n"
    "the reference and the deformed frame; balanced: the minimiser's\n"
    "balance test was met within qs_max_iter), and last 'lowest: N', the\n"
    "stable N of least energy ('lowest: none' if none is stable) among\n"
    "those printed, after a '# ' line with the least energy of any rung\n"
    "and the count it relaxed to.\n"
    "  strain=S   applied strain, in (0, 1] (default 0.15)\n"
    "  nmax=N     largest count, integer in [0, "
    LCE_STRIPES_STR(LCE_STRIPES_MAX)
    "] (default 8;\n"
    "             LCE_STRIPES_MAX, make STRIPES_MAX=...)\n"
    "  nmin=N     smallest count, integer in [0, nmax] (default 0; a\n"
    "             ladder split into jobs, one rung each)\n"
    "  phi0=DEG   director turn of the seed, degrees in (0, 90) (default "
    "30)\n"
    "  shear=G    shear of the seed, in [0, 2] (default 0.3)\n"
    "Any scene key may be set (meshes/scenes/README.md); solver defaults to\n"
    "fire here, and the keys of lce run's outputs are refused.\n"
    "exit codes: 0 ok, 1 a rung failed (unstable), 2 usage or bad input,\n"
    "3 cannot read the scene or mesh\n";

/* A quasi-static subcommand's own key: NAME=value into *x, within [lo,
 * hi] (open at lo when lo_open). */
typedef struct own_key {
    const char *name;
    double lo, hi;
    int lo_open, integer;
    double *x;
    int seen;
} own_key;

/* a as one of keys[0..n): 1 if it matched a name, -1 on a bad value or a
 * repeat (message printed, *rc the exit code), 0 if it matched none. */
static int own_key_read(const char *cmd, const char *a, own_key *keys, int n,
                        FILE *err, int *rc)
{
    int k;
    for (k = 0; k < n; k++) {
        own_key *o = &keys[k];
        const size_t l = strlen(o->name);
        char *end;
        double t;
        if (strncmp(a, o->name, l) != 0 || a[l] != '=')
            continue;
        if (o->seen++) {
            *rc = usage_error(err, cmd, "duplicate key", a);
            return -1;
        }
        errno = 0;
        t = strtod(a + l + 1, &end);
        if (end == a + l + 1 || *end != '\0' || errno != 0 || !isfinite(t) ||
            strpbrk(a + l + 1, "xX") != NULL ||
            (o->lo_open ? !(t > o->lo) : !(t >= o->lo)) ||
            !(t <= o->hi) || (o->integer && t != floor(t))) {
            char what[160];
            snprintf(what, sizeof what, "%s must be %s in %s%g, %g], got",
                     o->name, o->integer ? "an integer" : "a decimal number",
                     o->lo_open ? "(" : "[", o->lo, o->hi);
            *rc = usage_error(err, cmd, what, a);
            return -1;
        }
        *o->x = t;
        return 1;
    }
    return 0;
}

/* The common start of lce stripes and lce mode: SCENE and key=value
 * arguments (the command's own keys, else scene keys; lce run's output
 * keys refused), the solver defaulting to `solver` unless set, a
 * quasi-static solver, load = film and a mesh required (qs_command_mesh
 * reads it, after the command's own checks).  Returns -1 to go on, else
 * the exit code (help printed: 0). */
static int qs_command_start(const char *cmd, const char *help, int argc,
                            char **argv, own_key *keys, int nkeys,
                            int solver, lce_scene *s, FILE *out,
                            FILE *err)
{
    /* lce run's outputs: these commands write no files */
    static const char *const out_keys[] = {
        "out", "title", "strain_end", "sample_every", "images_at", "vtk_at",
        "png_width", "movie_frames", "vtk_every", "progress", NULL};
    lce_diag d;
    const char *scene = NULL;
    int i, rc;
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (is_help(a)) {
            fputs(help, out);
            return LCE_EXIT_OK;
        }
        if (a[0] == '-')
            return usage_error(err, cmd, "unknown option", a);
        if (strchr(a, '=') == NULL) {
            if (scene != NULL)
                return usage_error(err, cmd, "more than one scene "
                                   "file; second is", a);
            scene = a;
        }
    }
    if (scene == NULL)
        return usage_error(err, cmd, "no scene file given", NULL);
    lce_scene_default(s);
    rc = lce_scene_read(s, scene, &d);
    if (rc != LCE_OK)
        return fail(err, cmd, rc, &d);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        int k, r;
        if (strchr(a, '=') == NULL)
            continue;
        if ((r = own_key_read(cmd, a, keys, nkeys, err, &rc)) != 0) {
            if (r < 0)
                return rc;
            continue;
        }
        for (k = 0; out_keys[k] != NULL; k++) {
            const size_t l = strlen(out_keys[k]);
            if (strncmp(a, out_keys[k], l) == 0 && a[l] == '=') {
                char what[96];
                snprintf(what, sizeof what, "key not used by lce %s (it "
                         "writes no files; the strain is strain=):", cmd);
                return usage_error(err, cmd, what, a);
            }
        }
        rc = lce_scene_override(s, a, &d);
        if (rc != LCE_OK)
            return fail(err, cmd, rc, &d);
    }
    if (!lce_scene_is_set(s, "solver"))
        s->p.solver = solver;
    rc = lce_scene_finish(s, &d);
    if (rc != LCE_OK)
        return fail(err, cmd, rc, &d);
    if (s->p.solver == LCE_SOLVER_DYNAMIC)
        return usage_error(err, cmd, "needs a quasi-static solver "
                           "(solver = fire or lbfgs), got solver = dynamic",
                           NULL);
    if (s->p.load != LCE_LOAD_FILM)
        return usage_error(err, cmd, "needs load = film (stripes "
                           "across a film's width), not that of", s->path);
    if (s->mesh[0] == '\0')
        return usage_error(err, cmd, "the scene names no mesh:", s->path);
    return -1;
}

/* The scene's mesh into cli_mesh (jittered as the scene says): -1, or
 * the exit code (message printed). */
static int qs_command_mesh(const char *cmd, const lce_scene *s, FILE *err)
{
    lce_diag d;
    int rc = lce_mesh_read(&cli_mesh, s->mesh, &d);
    if (rc == LCE_OK)
        rc = lce_perturb_mesh(&cli_mesh, s->perturb_amp,
                              (uint64_t)s->perturb_seed, &d);
    if (rc != LCE_OK) {
        fprintf(err, "lce %s: %s: %s\n", cmd, s->mesh, d.msg);
        return lce_cli_exit_code(rc);
    }
    return -1;
}

/* The walls line of lce stripes and lce mode. */
static void walls_line(const lce_scene *s, FILE *out)
{
    lce_walls wl;
    lce_analysis_walls(&cli_mesh, &s->p, &wl);
    if (wl.applies)
        fprintf(out, "# walls: xi = %.3g m, in-plane h = %.3g m, h/xi = "
                "%.3g%s; neighbour K x, y, z = %.3g, %.3g, %.3g x "
                "frank_K%s\n", wl.xi, wl.h, wl.ratio,
                wl.resolved ? "" : " (unresolved: counts set by the mesh)",
                wl.M[0][0], wl.M[1][1], wl.M[2][2],
                wl.M_off ? " (off: stripes of another K)" : "");
}

static lce_stripes_rung stripes_rungs[LCE_STRIPES_MAX + 1];

static int cmd_stripes(int argc, char **argv, FILE *out, FILE *err)
{
    static lce_scene s;
    lce_diag d;
    double strain = 0.15, nmax_d = 8, nmin_d = 0, phi0 = 30, shear = 0.3;
    own_key keys[5] = {{"strain", 0, 1, 1, 0, NULL, 0},
                       {"nmax", 0, LCE_STRIPES_MAX, 0, 1, NULL, 0},
                       {"nmin", 0, LCE_STRIPES_MAX, 0, 1, NULL, 0},
                       {"phi0", 0, 90, 1, 0, NULL, 0},
                       {"shear", 0, 2, 0, 0, NULL, 0}};
    int rc, nmax, n, lowest = -1;
    keys[0].x = &strain, keys[1].x = &nmax_d, keys[2].x = &nmin_d;
    keys[3].x = &phi0, keys[4].x = &shear;
    rc = qs_command_start("stripes", help_stripes, argc, argv, keys, 5,
                          LCE_SOLVER_FIRE, &s, out, err);
    if (rc >= 0)
        return rc;
    if (phi0 >= 90)
        return usage_error(err, "stripes", "phi0 must be below 90 degrees",
                           NULL);
    if (nmin_d > nmax_d)
        return usage_error(err, "stripes", "nmin must not exceed nmax",
                           NULL);
    if ((rc = qs_command_mesh("stripes", &s, err)) >= 0)
        return rc;
    nmax = (int)nmax_d;
    fprintf(out, "# lce stripes: %s, mesh %s, strain %g, solver %s, "
            "element %s, vol_mode %s, frank_K %g N\n", s.path, s.mesh,
            strain, s.p.solver == LCE_SOLVER_LBFGS ? "lbfgs" : "fire",
            lce_params_element_name(&s.p),
            s.p.vol_mode == LCE_VOL_J ? "j" : "svk", s.p.frank_K);
    fprintf(out, "# seed: director turned +-%g deg in N bands across y, "
            "shear dx/dY %g; one increment from rest to the strain\n", phi0,
            shear);
    walls_line(&s, out);
    fflush(out);
    for (n = (int)nmin_d; n <= nmax; n++) {
        lce_stripes_seed sd;
        lce_stripes_rung *r = &stripes_rungs[n];
        sd.n = n;
        sd.phi0 = phi0 * LCE_PI / 180.0;
        sd.shear = shear;
        sd.strain = strain;
        rc = lce_world_init(&cli_world, &cli_mesh, &s.p, &d);
        if (rc != LCE_OK) {
            fprintf(err, "lce stripes: %s: %s\n", s.mesh, d.msg);
            return lce_cli_exit_code(rc);
        }
        cli_world.lbfgs = &cli_lbfgs;
        rc = lce_stripes_rung_relax(&cli_world, &sd, r, &d);
        if (rc != LCE_OK) {
            fprintf(err, "lce stripes: N = %d: %s\n", n, d.msg);
            return lce_cli_exit_code(rc);
        }
        fprintf(out, "stripes %d energy_J %.6e stable %s count_after %d "
                "width_m %.4g width_def_m %.4g stress_Pa %.6g balanced %s "
                "iterations %ld\n", n, r->energy, r->stable ? "yes" : "no",
                r->count, r->width_ref, r->width_def, r->stress,
                r->balanced ? "yes" : "no", (long)r->iters);
        fflush(out);
        if (r->stable &&
            (lowest < 0 || r->energy < stripes_rungs[lowest].energy))
            lowest = n;
    }
    {   /* the least energy of any rung, stable or not: a seed that
         * relaxed to another count may have found a lower state */
        int m = (int)nmin_d, k;
        for (k = m + 1; k <= nmax; k++)
            if (stripes_rungs[k].energy < stripes_rungs[m].energy)
                m = k;
        fprintf(out, "# least energy of all rungs: N = %d, relaxed to %d "
                "stripes, %.6e J\n", m, stripes_rungs[m].count,
                stripes_rungs[m].energy);
    }
    if (lowest >= 0)
        fprintf(out, "lowest: %d\n", lowest);
    else
        fprintf(out, "lowest: none\n");
    return ferror(out) ? LCE_EXIT_IO : LCE_EXIT_OK;
}

/* --- mode --- */

static const char help_mode[] =
    "usage: lce mode SCENE [key=value ...] [strain=S] [n=N] [modes=K]\n"
    "                [phi0=DEG] [shear=G] [iters=I] [tol=T]\n"
    "\n"
    "The stability of a balanced state (issue 20): on the scene's mesh\n"
    "(load = film) balances the state of lce stripes' rung N at the\n"
    "engineering strain S (N = 0: the unrotated film), then finds the K\n"
    "lowest eigenvalues lambda of the Hessian of the relaxed energy (the\n"
    "director at its minimum at each point; by central differences of the\n"
    "forces) over the free degrees of freedom, by LOBPCG preconditioned\n"
    "with solver = lbfgs's tangent factor, each in the complement of those\n"
    "before it, and reads each eigenvector's pattern with the stripe\n"
    "measure (each tet given the sense of the mode's director rotation).\n"
    "All lambda > 0: a minimum; one below 0: a saddle, which a run leaves\n"
    "along that mode.  Prints '# ' lines, then\n"
    "  state n N count M rot_frac R energy_J E stress_Pa P balanced yes|no\n"
    "  mode k lambda_N_per_m L residual R converged yes|no iterations I\n"
    "      count M width_m W width_def_m W' dphi_per_m P active A rot_y Y\n"
    "      rot_x X out_of_plane F\n"
    "(one line per mode, ascending; M the median stripe count of the five\n"
    "reference-frame lines, W, W' the mean width in the reference and the\n"
    "deformed frame, P the mode's largest director rotation per metre of\n"
    "its largest nodal displacement, A the volume share where the mode\n"
    "turns the director by more than a tenth of that, Y and X that\n"
    "volume's mean |Y - Yc| / (W/2) and |X - Xc| / (L/2) (1/2: spread\n"
    "evenly; near 1: at the edges, at the clamps), F the share of the\n"
    "mode in z displacements), and last 'stable: yes|no' (no: the lowest\n"
    "lambda is below 0).\n"
    "  strain=S   applied strain, in (0, 1] (default 0.08)\n"
    "  n=N        the rung's seeded count, integer in [0, "
    LCE_STRIPES_STR(LCE_STRIPES_MAX)
    "] (default 0)\n"
    "  modes=K    eigenpairs, integer in [1, 8] (default 4)\n"
    "  phi0=DEG, shear=G   the seed, as lce stripes (defaults 30, 0.3)\n"
    "  iters=I    LOBPCG iterations per mode at most, integer in\n"
    "             [1, 10000] (default 300)\n"
    "  tol=T      residual |H v - lambda v| / |lambda| to stop at, in\n"
    "             (0, 1] (default 1e-3)\n"
    "Any scene key may be set (meshes/scenes/README.md); solver must be\n"
    "lbfgs (the default here), and the keys of lce run's outputs are\n"
    "refused.\n"
    "exit codes: 0 ok (stable or not), 1 the state failed (unstable), 2\n"
    "usage or bad input, 3 cannot read the scene or mesh\n";

static lce_mode_result mode_result;

static int cmd_mode(int argc, char **argv, FILE *out, FILE *err)
{
    static lce_scene s;
    lce_diag d;
    lce_mode_opts o;
    lce_mode_result *r = &mode_result;
    double strain = 0.08, n_d = 0, modes = 4, phi0 = 30, shear = 0.3;
    double iters = 300, tol = 1e-3;
    own_key keys[7] = {{"strain", 0, 1, 1, 0, NULL, 0},
                       {"n", 0, LCE_STRIPES_MAX, 0, 1, NULL, 0},
                       {"modes", 1, LCE_MODE_MAX, 0, 1, NULL, 0},
                       {"phi0", 0, 90, 1, 0, NULL, 0},
                       {"shear", 0, 2, 0, 0, NULL, 0},
                       {"iters", 1, 10000, 0, 1, NULL, 0},
                       {"tol", 0, 1, 1, 0, NULL, 0}};
    int rc, k;
    keys[0].x = &strain, keys[1].x = &n_d, keys[2].x = &modes;
    keys[3].x = &phi0, keys[4].x = &shear, keys[5].x = &iters;
    keys[6].x = &tol;
    rc = qs_command_start("mode", help_mode, argc, argv, keys, 7,
                          LCE_SOLVER_LBFGS, &s, out, err);
    if (rc >= 0)
        return rc;
    if (s.p.solver != LCE_SOLVER_LBFGS)
        return usage_error(err, "mode", "needs solver = lbfgs (its tangent "
                           "factor preconditions the eigensolver)", NULL);
    if (phi0 >= 90)
        return usage_error(err, "mode", "phi0 must be below 90 degrees",
                           NULL);
    if ((rc = qs_command_mesh("mode", &s, err)) >= 0)
        return rc;
    fprintf(out, "# lce mode: %s, mesh %s, strain %g, rung %d, element %s, "
            "vol_mode %s, frank_K %g N, angle %g deg\n", s.path, s.mesh,
            strain, (int)n_d, lce_params_element_name(&s.p),
            s.p.vol_mode == LCE_VOL_J ? "j" : "svk", s.p.frank_K,
            s.p.angle_deg);
    walls_line(&s, out);
    fflush(out);
    rc = lce_world_init(&cli_world, &cli_mesh, &s.p, &d);
    if (rc != LCE_OK) {
        fprintf(err, "lce mode: %s: %s\n", s.mesh, d.msg);
        return lce_cli_exit_code(rc);
    }
    cli_world.lbfgs = &cli_lbfgs;
    o.seed.n = (int)n_d;
    o.seed.phi0 = phi0 * LCE_PI / 180.0;
    o.seed.shear = shear;
    o.seed.strain = strain;
    o.n_modes = (int)modes;
    o.max_iter = (int32_t)iters;
    o.tol = tol;
    rc = lce_mode_find(&cli_world, &o, r, &d);
    if (rc != LCE_OK) {
        fprintf(err, "lce mode: %s: %s\n", s.mesh, d.msg);
        return lce_cli_exit_code(rc);
    }
    fprintf(out, "state n %d count %d rot_frac %.4g energy_J %.6e stress_Pa "
            "%.6g balanced %s\n", (int)n_d, r->count, r->rot_frac, r->energy,
            r->stress, r->balanced ? "yes" : "no");
    for (k = 0; k < r->n_modes; k++) {
        const lce_mode_one *e = &r->mode[k];
        fprintf(out, "mode %d lambda_N_per_m %.6e residual %.3g converged %s "
                "iterations %ld count %d width_m %.4g width_def_m %.4g "
                "dphi_per_m %.4g active %.3g rot_y %.3g rot_x %.3g "
                "out_of_plane %.3g\n", k, e->lambda,
                e->residual, e->converged ? "yes" : "no", (long)e->iters,
                e->count, e->width_ref, e->width_def, e->dphi_max,
                e->ana.rot_frac, e->ana.rot_y, e->ana.rot_x,
                e->out_of_plane);
    }
    fprintf(out, "stable: %s\n", r->mode[0].lambda > 0.0 ? "yes" : "no");
    return ferror(out) ? LCE_EXIT_IO : LCE_EXIT_OK;
}

static const char help_report[] =
    "usage: lce report DIR\n"
    "\n"
    "Reads DIR/<run>/series.csv, analysis.csv and summary.txt for the runs\n"
    "of `make paper` (film90, film80, film70, film60, film90_fast, disk,\n"
    "film90_j, film90_fast_j, film90_half, film90_fine, disk_j, sens_*)\n"
    "and writes DIR/report.md (the paper's numbers beside ours, fidelity,\n"
    "date, definitions), DIR/rate.svg (the two pull speeds) and the\n"
    "figures like the paper's, DIR/figN_RUN.png (Fig. 1 film90, Fig. 4\n"
    "film60, Fig. 6 disk and disk_grip*: the run's polariser images at\n"
    "the paper's strains, each labelled; a missing one a grey panel).  A\n"
    "run with none of its files is reported as not run; a bad or missing\n"
    "file is an error naming it.\n"
    "exit codes: 0 ok, 2 bad CSV/summary.txt/PNG or unknown option, 3 no\n"
    "runs, a run's file missing or unreadable, or cannot write\n";

/* --- report --- */

static int cmd_report(int argc, char **argv, FILE *out, FILE *err)
{
    lce_diag d;
    int rc, i;
    for (i = 0; i < argc; i++) {
        if (is_help(argv[i])) {
            fputs(help_report, out);
            return LCE_EXIT_OK;
        }
        if (argv[i][0] == '-')
            return usage_error(err, "report", "unknown option", argv[i]);
    }
    if (argc != 1)
        return usage_error(err, "report", "expects exactly one directory",
                           NULL);
    rc = lce_report_write(argv[0], &cli_report, &d);
    if (rc != LCE_OK)
        return fail(err, "report", rc, &d);
    fprintf(out, "lce report: wrote %s/report.md, %s/rate.svg and the "
            "figures\n", argv[0], argv[0]);
    return LCE_EXIT_OK;
}

/* The help text of a subcommand, or NULL. */
static const char *help_for(const char *cmd)
{
    if (strcmp(cmd, "run") == 0)
        return help_run;
    if (strcmp(cmd, "info") == 0)
        return help_info;
    if (strcmp(cmd, "homog") == 0)
        return help_homog;
    if (strcmp(cmd, "bench") == 0)
        return help_bench;
    if (strcmp(cmd, "report") == 0)
        return help_report;
    if (strcmp(cmd, "stripes") == 0)
        return help_stripes;
    if (strcmp(cmd, "mode") == 0)
        return help_mode;
    return NULL;
}

static int cli_dispatch(int argc, char **argv, FILE *out, FILE *err);

int lce_cli_main_io(int argc, char **argv, FILE *out, FILE *err)
{
    int rc = cli_dispatch(argc, argv, out, err);
    /* a table or report that never reached its reader is an I/O error
     * (e.g. stdout on a full disk or /dev/full) */
    if (fflush(out) != 0 || ferror(out)) {
        fprintf(err, "lce: standard output: write failed\n");
        if (rc == LCE_EXIT_OK)
            rc = lce_cli_exit_code(LCE_ERR_IO);
    }
    return rc;
}

static int cli_dispatch(int argc, char **argv, FILE *out, FILE *err)
{
    const char *cmd;
    if (argc < 2)
        return usage_error(err, "", "no subcommand", NULL);
    cmd = argv[1];
    if (is_help(cmd)) {
        fputs(help_main, out);
        return LCE_EXIT_OK;
    }
    if (strcmp(cmd, "help") == 0) {
        const char *h = help_main;
        if (argc > 2) {
            h = help_for(argv[2]);
            if (h == NULL)
                return usage_error(err, "help", "unknown subcommand",
                                   argv[2]);
        }
        fputs(h, out);
        return LCE_EXIT_OK;
    }
    if (strcmp(cmd, "run") == 0)
        return cmd_run(argc - 2, argv + 2, out, err);
    if (strcmp(cmd, "info") == 0)
        return cmd_info(argc - 2, argv + 2, out, err);
    if (strcmp(cmd, "homog") == 0)
        return cmd_homog(argc - 2, argv + 2, out, err);
    if (strcmp(cmd, "bench") == 0)
        return cmd_bench(argc - 2, argv + 2, out, err);
    if (strcmp(cmd, "report") == 0)
        return cmd_report(argc - 2, argv + 2, out, err);
    if (strcmp(cmd, "stripes") == 0)
        return cmd_stripes(argc - 2, argv + 2, out, err);
    if (strcmp(cmd, "mode") == 0)
        return cmd_mode(argc - 2, argv + 2, out, err);
    return usage_error(err, "", "unknown subcommand", cmd);
}

int lce_cli_main(int argc, char **argv)
{
    return lce_cli_main_io(argc, argv, stdout, stderr);
}
