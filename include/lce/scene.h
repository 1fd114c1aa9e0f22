/*
 * scene.h -- scene files (one experiment: mesh, parameters, outputs), the
 * run driver that carries one out, and the command-line program.
 *
 * A scene file is plain text, one `key = value` per line, `#` starts a
 * comment (anywhere on a line), blank lines are ignored.  Every key, its
 * unit, default and meaning is listed in meshes/scenes/README.md, the one
 * place keys are documented.  Unknown keys, bad values, values out of
 * range, duplicate keys, overlong lines and overlong lists are errors
 * "FILE:LINE: what".  Command-line overrides `key=value` are applied on top
 * with the same checks; their errors start with "command line: ".
 */
#ifndef LCE_SCENE_H
#define LCE_SCENE_H

#include <stdio.h>
#include "lce/sim.h"
#include "lce/analysis.h"

/* Longest scene-file line, characters, excluding the newline. */
#ifndef LCE_SCENE_MAX_LINE
#define LCE_SCENE_MAX_LINE 512
#endif

/* Most entries of a list value (images_at, vtk_at). */
#ifndef LCE_SCENE_MAX_LIST
#define LCE_SCENE_MAX_LIST 32
#endif

/* Longest path (scene, mesh, output directory), bytes including the NUL. */
#define LCE_SCENE_PATH 400

/* Longest title, bytes including the NUL. */
#define LCE_SCENE_TITLE 128

/* Most keys a scene knows (size of the "set by" table). */
#define LCE_SCENE_MAX_KEYS 64

/* Most points `lce homog` computes in one sweep. */
#ifndef LCE_HOMOG_MAX_POINTS
#define LCE_HOMOG_MAX_POINTS 20001
#endif

/* Progress line on stderr. */
enum {
    LCE_PROGRESS_AUTO = 0,  /* on when the environment looks like a terminal
                               (TERM set and not "dumb", CI unset) */
    LCE_PROGRESS_ON = 1,
    LCE_PROGRESS_OFF = 2
};

/* Who set a key (for duplicates and derived defaults). */
enum {
    LCE_SET_DEFAULT = 0,
    LCE_SET_FILE = 1,
    LCE_SET_CLI = 2
};

typedef struct lce_scene {
    lce_params p;                    /* model parameters (SI units, model.h) */
    char path[LCE_SCENE_PATH];       /* the scene file read ("" if none) */
    char name[LCE_SCENE_PATH];       /* scene basename without ".scene" */
    char mesh[LCE_SCENE_PATH];       /* mesh path, resolved: relative to the
                                        scene's directory when set in the
                                        file, to the current directory when
                                        set on the command line */
    char title[LCE_SCENE_TITLE];     /* plot title (default: name) */
    char out[LCE_SCENE_PATH];        /* output directory ("" = out/<name>) */
    double sample_every;             /* applied-strain increment between
                                        CSV rows (no unit; 0.0025) */
    int n_images;                    /* entries of images_at */
    double images_at[LCE_SCENE_MAX_LIST]; /* strains (no unit) for PNG
                                        polariser images, ascending */
    int n_vtk;                       /* entries of vtk_at */
    double vtk_at[LCE_SCENE_MAX_LIST];    /* strains for VTK files */
    int png_width;                   /* PNG width, pixels (600) */
    int movie_frames;                /* frames of movie.gif (0 = none) */
    double vtk_every;                /* applied-strain interval of the
                                        ParaView frames frame_NNNN.vtu and
                                        frames.pvd (no unit; 0 = none) */
    double perturb_amp;              /* largest in-plane jitter of a
                                        reference node, m (0 = off;
                                        include/lce/perturb.h) */
    int perturb_seed;                /* seed of the jitter */
    int progress;                    /* LCE_PROGRESS_* */
    unsigned char set_by[LCE_SCENE_MAX_KEYS]; /* LCE_SET_* per key */
    int set_line[LCE_SCENE_MAX_KEYS];  /* scene-file line that set it */
} lce_scene;

/* Fills s with the defaults (lce_params_default plus the scene keys). */
void lce_scene_default(lce_scene *s);

/* Reads scene file path on top of s (call lce_scene_default first). */
int lce_scene_read(lce_scene *s, const char *path, lce_diag *d);

/* Parses scene text (NUL-terminated) on top of s; name is used in
 * messages ("NAME:LINE: ..."), dir is the directory relative mesh paths are
 * resolved against ("" = current directory). */
int lce_scene_parse(lce_scene *s, const char *text, const char *name,
                    const char *dir, lce_diag *d);

/* Applies one "key=value" command-line override. */
int lce_scene_override(lce_scene *s, const char *arg, lce_diag *d);

/* Sets one key; where prefixes messages ("FILE:LINE" or "command line"),
 * source is LCE_SET_FILE or LCE_SET_CLI, dir as for lce_scene_parse. */
int lce_scene_set(lce_scene *s, const char *key, const char *value,
                  const char *where, int source, const char *dir,
                  lce_diag *d);

/* Completes s after all keys are set: alpha = mu and beta = 0.3 mu for the
 * final mu unless alpha/beta were set explicitly; title and name defaults;
 * cross-key checks.  Call once, before using s. */
int lce_scene_finish(lce_scene *s, lce_diag *d);

/* Number of keys and the name of key i (for documentation checks). */
int lce_scene_key_count(void);
const char *lce_scene_key_name(int i);

/* Whether key was set (by the file or the command line). */
int lce_scene_is_set(const lce_scene *s, const char *key);

/* --- the run driver --- */

/* Result of one run (the caller owns it; it is ~1 MB). */
typedef struct lce_run_result {
    int n_rows;                      /* rows in rows[] */
    lce_obs rows[LCE_MAX_SAMPLES];   /* the observable series */
    double ana[LCE_MAX_SAMPLES][LCE_ANALYSIS_VALUES]; /* analysis.csv's
                                        values of each row (units of its
                                        header; lce_analysis_pack) */
    int64_t steps;                   /* steps taken */
    int64_t steps0;                  /* of them, taken before this call's
                                        stepping (a restart's checkpoint) */
    int64_t qs_iters0;               /* solver = fire: FIRE iterations
                                        before this call's stepping */
    double strain;                   /* final applied strain */
    double cpu_s;                    /* processor time of the stepping, s */
    double wall_s;                   /* wall time of the stepping, s (1 s
                                        resolution) */
    double elem_steps_per_s;         /* tets x (steps - steps0) / cpu_s
                                        (solver = fire: FIRE iterations
                                        instead of steps), 1/s; 0 when no
                                        step was taken */
    double max_stress;               /* largest engineering stress, Pa */
    double strain_sin2phi;           /* strain at which <sin^2 phi> first
                                        exceeds 0.05, or -1 */
    int32_t walls_final;             /* the walls of the latest row's
                                        state (lce_analysis.n_walls), or -1
                                        before a row was measured (a
                                        restart's rows are read back) */
    double wall_width_final;         /* their mean width
                                        (lce_analysis.wall_width_ref), m */
    char out_dir[LCE_SCENE_PATH];    /* the output directory used */
    int started;                     /* 1 once the output files are open
                                        (a failure after it leaves results
                                        in out_dir) */
} lce_run_result;

/* Runs scene s (finished) into its output directory: checks capacities and
 * the output directory (refusing an existing DIR/series.csv unless force),
 * reads the mesh into m, builds the world w, steps to strain_end writing
 * series.csv, images, VTK files, stress_strain.svg and summary.txt.
 * On LCE_ERR_UNSTABLE the CSV so far and DIR/last_good.vtk are written. */
int lce_run(const lce_scene *s, int force, lce_world *w, lce_mesh *m,
            lce_run_result *r, lce_diag *d);

/* Sends lce_run's warnings, cutback notices and progress line to f (NULL:
 * stderr, the default); lce run's command line passes its message stream,
 * so the tests read them. */
void lce_run_set_messages(FILE *f);

/* Number of CSV rows a run of s needs (initial row, one per sample_every,
 * final row). */
long lce_run_rows_needed(const lce_scene *s);

/* How far the fastest driven node moves in one time step of w (film: half
 * the pull speed, disk: the speed, times dt), in units of eps times the
 * largest coordinate, i.e. in ulps of a coordinate for a real type with
 * epsilon eps; HUGE_VAL with no prescribed motion.  lce run warns below
 * LCE_RUN_MIN_DRIFT_ULPS for this build's coordinates (lce_coord): float
 * coordinates (COORD=float) on the paper's mesh at 0.1 m/s give 4.7, and
 * that dynamic run stopped at 0.007% strain as a blow-up in session 9 (at
 * 0.2 m/s, 9.4: it ran; tools/BENCH.md "Speed against error"). */
double lce_run_drift_ulps(const lce_world *w, double eps);
#define LCE_RUN_MIN_DRIFT_ULPS 8.0

/* Creates directory dir (with parents) if needed and checks it is writable
 * by creating and removing a probe file.  dir may contain only the
 * characters A-Z a-z 0-9 . _ / + - and must not be empty. */
int lce_run_prepare_dir(const char *dir, lce_diag *d);

/* The same checks without creating anything: dir is writable, or its
 * nearest existing ancestor is a writable directory (so that
 * lce_run_prepare_dir can make it); LCE_ERR_IO if an ancestor is a file or
 * not writable.  lce_run uses it before reading the mesh and creates the
 * directory only when the run starts.  A directory made by another process
 * while the check runs counts as there (a second probe decides). */
int lce_run_check_dir(const char *dir, lce_diag *d);

/* Tests: hook(path) is called by lce_run_check_dir after each failed
 * probe of path, before it looks whether path exists (a test makes the
 * directory there, as a sibling run of make -j2 paper may); NULL: none. */
void lce_run_set_check_dir_hook(void (*hook)(const char *path));

/* --- the command-line program --- */

/* Exit codes of `lce`. */
enum {
    LCE_EXIT_OK = 0,
    LCE_EXIT_RUNTIME = 1,   /* numerical failure (unstable run, no
                               convergence) */
    LCE_EXIT_USAGE = 2,     /* usage error or bad input (scene, mesh,
                               values, refused overwrite) */
    LCE_EXIT_IO = 3         /* a file cannot be read or written */
};

/* The exit code for an error code. */
int lce_cli_exit_code(int err);

/* The program: `lce SUBCOMMAND ...`; returns the exit code. */
int lce_cli_main(int argc, char **argv);

/* The same with explicit streams for normal output and messages (tests). */
int lce_cli_main_io(int argc, char **argv, FILE *out, FILE *err);

/* The command line's solver = lbfgs work arrays (one per program: they
 * are hundreds of MB at the default capacities), for a caller that runs
 * its own world with solver = lbfgs (the tests) while not running lce_cli_main. */
lce_lbfgs_work *lce_cli_lbfgs(void);

#endif
