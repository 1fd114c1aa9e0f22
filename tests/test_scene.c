/*
 * test_scene.c -- the scene parser (every key, every error kind with its
 * line number), command-line overrides, the command-line program's exit
 * codes and messages, and the run driver's checks before stepping.
 */
#include "test.h"

#include <stdlib.h>
#include <string.h>

#include "lce/frank.h"
#include "lce/scene.h"
#include "test_util.h"

/* --- helpers --- */

static lce_scene sc;   /* large-ish: one per test, reused */

/* Parses text with defaults; returns the code, message in d. */
static int parse(const char *text, lce_diag *d)
{
    d->msg[0] = '\0';
    lce_scene_default(&sc);
    return lce_scene_parse(&sc, text, "t.scene", "dir", d);
}

/* Writes text to the scratch file name; returns its path (static). */
static const char *scratch(const char *name, const char *text)
{
    return lce_test_scratch(name, text);
}

/* `lce ARGS` in-process (tests/test_util.c); output in out_text/err_text. */
#define out_text lce_test_out
#define err_text lce_test_err
static int cli(const char *args) { return lce_test_cli(args, "cli"); }

static int file_exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return 0;
    fclose(f);
    return 1;
}

/* --- parsing good input --- */

static const char good_scene[] =
    "# a scene setting every key\n"
    "\n"
    "mu = 6e5\n"
    "bulk = 3.0e7   # trailing comment\n"
    "vol_mode = j\n"
    "element = anp\n"
    "rho = 1100\n"
    "mass_scale = 4\n"
    "S = 0.8\n"
    "alpha = 5e5\n"
    "beta = 1.6e5\n"
    "frank_mode = pair\n"
    "frank_K = 2e-7\n"
    "gamma_pair = 3e-13\n"
    "nematic = 1\n"
    "angle_deg = 80\n"
    "relax_sweeps = 7\n"
    "relax_tol = 1e-5\n"
    "relax_every = 3\n"
    "eta = 0.25\n"
    "load = disk\n"
    "speed = 5e-3\n"
    "strain_end = 0.35\n"
    "clamp_depth = 1e-5\n"
    "dt = 2e-9\n"
    "cfl_fraction = 0.4\n"
    "allow_unstable = 1\n"
    "energy_guard = 20\n"
    "threads = 2\n"
    "dt_cutbacks = 4\n"
    "svk_pass_inverted = 0   # 1 needs vol_mode = svk\n"
    "solver = fire\n"
    "qs_strain_step = 0.005\n"
    "qs_tol = 3e-5\n"
    "qs_max_iter = 5000\n"
    "lbfgs_tangent = 0.5\n"
    "qs_branch = mode\n"
    "qs_branch_iters = 33\n"
    "qs_branch_from = 0.07\n"
    "ramp_strain = 0.004\n"
    "roller = 1\n"
    "relax_order = paper\n"
    "reference_kernels = 1\n"
    "\tmesh = ../film.lcem\r\n"
    "title = Film at 80 degrees\n"
    "out = out/x80\n"
    "sample_every = 0.005\n"
    "images_at = 0.3, 0.1,0.2 , 0.1\n"
    "vtk_at = 0.25\n"
    "png_width = 800\n"
    "movie_frames = 25\n"
    "vtk_every = 0.05\n"
    "perturb_amp = 2e-6\n"
    "perturb_seed = 17\n"
    "progress = off\n";

static void parse_every_key(void)
{
    lce_diag d;
    int i;
    ENSURE(parse(good_scene, &d) == LCE_OK);
    ENSURE(lce_scene_finish(&sc, &d) == LCE_OK);
    ENSURE(sc.p.mu == 6e5);
    ENSURE(sc.p.bulk == 3.0e7);
    ENSURE(sc.p.vol_mode == LCE_VOL_J);
    ENSURE(sc.p.rho == 1100);
    ENSURE(sc.p.mass_scale == 4);
    ENSURE(sc.p.S == 0.8);
    ENSURE(sc.p.alpha == 5e5);
    ENSURE(sc.p.beta == 1.6e5);
    ENSURE(sc.p.frank_mode == LCE_FRANK_PAIR);
    ENSURE(sc.p.frank_K == 2e-7);
    ENSURE(sc.p.gamma_pair == 3e-13);
    ENSURE(sc.p.nematic == 1);
    ENSURE(sc.p.angle_deg == 80);
    ENSURE(sc.p.relax_sweeps == 7);
    ENSURE(sc.p.relax_tol == 1e-5);
    ENSURE(sc.p.relax_every == 3);
    ENSURE(sc.p.eta == 0.25);
    ENSURE(sc.p.load == LCE_LOAD_DISK);
    ENSURE(sc.p.speed == 5e-3);
    ENSURE(sc.p.strain_end == 0.35);
    ENSURE(sc.p.clamp_depth == 1e-5);
    ENSURE(sc.p.dt == 2e-9);
    ENSURE(sc.p.cfl_fraction == 0.4);
    ENSURE(sc.p.allow_unstable == 1);
    ENSURE(sc.p.energy_guard == 20);
    ENSURE(sc.p.threads == 2);
    ENSURE(sc.p.dt_cutbacks == 4);
    ENSURE(sc.p.svk_pass_inverted == 0);
    ENSURE(sc.p.solver == LCE_SOLVER_FIRE);
    ENSURE(sc.p.qs_strain_step == 0.005);
    ENSURE(sc.p.qs_tol == 3e-5);
    ENSURE(sc.p.qs_max_iter == 5000);
    ENSURE(sc.p.lbfgs_tangent == 0.5);
    ENSURE(sc.p.qs_branch == 1 && sc.p.qs_branch_iters == 33 &&
           sc.p.qs_branch_from == 0.07);
    ENSURE(sc.p.ramp_strain == 0.004);
    ENSURE(sc.p.roller == 1);
    ENSURE(sc.p.relax_order == LCE_RELAX_PAPER);
    ENSURE(sc.p.reference_kernels == 1);
    ENSURE(sc.p.element == LCE_ELEMENT_ANP);
    /* relative to the scene's directory; '\r' of a CRLF line dropped */
    ENSURE(strcmp(sc.mesh, "dir/../film.lcem") == 0);
    ENSURE(strcmp(sc.title, "Film at 80 degrees") == 0);
    ENSURE(strcmp(sc.out, "out/x80") == 0);
    ENSURE(sc.sample_every == 0.005);
    /* sorted, the repeated 0.1 dropped */
    ENSURE(sc.n_images == 3);
    ENSURE(sc.images_at[0] == 0.1 && sc.images_at[1] == 0.2 &&
           sc.images_at[2] == 0.3);
    ENSURE(sc.n_vtk == 1 && sc.vtk_at[0] == 0.25);
    ENSURE(sc.png_width == 800);
    ENSURE(sc.movie_frames == 25);
    ENSURE(sc.vtk_every == 0.05);
    ENSURE(sc.perturb_amp == 2e-6 && sc.perturb_seed == 17);
    ENSURE(sc.progress == LCE_PROGRESS_OFF);
    /* every key of the table was set by this text */
    for (i = 0; i < lce_scene_key_count(); i++)
        ENSURE(lce_scene_is_set(&sc, lce_scene_key_name(i)));
    ENSURE(sc.set_line[0] == 3);   /* mu at line 3 */
}

static void defaults_match_model(void)
{
    lce_params p;
    lce_diag d;
    lce_params_default(&p);
    ENSURE(parse("# nothing\n\n   \n", &d) == LCE_OK);
    ENSURE(lce_scene_finish(&sc, &d) == LCE_OK);
    ENSURE(sc.p.mu == p.mu && sc.p.bulk == p.bulk && sc.p.S == p.S);
    ENSURE(sc.p.alpha == p.alpha && sc.p.beta == p.beta);
    ENSURE(sc.p.speed == p.speed && sc.p.strain_end == p.strain_end);
    ENSURE(sc.sample_every == 0.0025);
    ENSURE(sc.png_width == 600);
    ENSURE(sc.movie_frames == 0);
    ENSURE(sc.progress == LCE_PROGRESS_AUTO);
    ENSURE(sc.n_images == 0 && sc.n_vtk == 0 && sc.mesh[0] == '\0');
}

/* alpha = mu and beta = 0.3 mu follow a changed mu unless set. */
static void alpha_beta_follow_mu(void)
{
    lce_diag d;
    ENSURE(parse("mu = 1e6\n", &d) == LCE_OK);
    ENSURE(lce_scene_finish(&sc, &d) == LCE_OK);
    ENSURE(sc.p.alpha == 1e6);
    ENSURE_REL(sc.p.beta, 3e5, 1e-15);
    ENSURE(parse("mu = 1e6\nbeta = 2e5\n", &d) == LCE_OK);
    ENSURE(lce_scene_finish(&sc, &d) == LCE_OK);
    ENSURE(sc.p.alpha == 1e6 && sc.p.beta == 2e5);
    /* mu from the command line moves alpha too */
    ENSURE(parse("alpha = 4e5\n", &d) == LCE_OK);
    ENSURE(lce_scene_override(&sc, "mu=2e6", &d) == LCE_OK);
    ENSURE(lce_scene_finish(&sc, &d) == LCE_OK);
    ENSURE(sc.p.alpha == 4e5);
    ENSURE_REL(sc.p.beta, 6e5, 1e-15);
}

/* --- errors, each with its line number --- */

static void error_unknown_key_line3(void)
{
    lce_diag d;
    ENSURE(parse("mu = 1\n# c\nfoo = 2\n", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "t.scene:3: unknown key 'foo'") == 0);
}

static void error_bad_number_line5(void)
{
    lce_diag d;
    ENSURE(parse("\n\n\n\nmu = abc\n", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "t.scene:5: bad number 'abc' for key 'mu'") == 0);
    /* trailing junk, overflow, inf and nan are bad numbers too */
    ENSURE(parse("mu = 5e5x\n", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, "t.scene:1: bad number '5e5x'") != NULL);
    ENSURE(parse("mu = 1e999\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("mu = inf\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("mu = nan\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("relax_sweeps = 2.5\n", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, "bad integer '2.5'") != NULL);
    ENSURE(parse("load = pull\n", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, "t.scene:1: bad value 'pull' for key 'load'") !=
           NULL);
    ENSURE(parse("mu =\n", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "t.scene:1: missing value for key 'mu'") == 0);
}

static void error_duplicate_key(void)
{
    lce_diag d;
    ENSURE(parse("S = 0.5\nmu = 1\nS = 0.6\n", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "t.scene:3: duplicate key 'S' (first set at line "
                         "1)") == 0);
}

static void error_out_of_range(void)
{
    lce_diag d;
    ENSURE(parse("mu = -5\n", &d) == LCE_ERR_RANGE);
    ENSURE(strncmp(d.msg, "t.scene:1: value -5 for key 'mu' out of range",
                   45) == 0);
    ENSURE(parse("mu = 0\n", &d) == LCE_ERR_RANGE);
    ENSURE(parse("\nS = 1.5\n", &d) == LCE_ERR_RANGE);
    ENSURE(strstr(d.msg, "t.scene:2:") == d.msg);
    ENSURE(strstr(d.msg, "(0, 1]") != NULL);
    ENSURE(parse("S = 0\n", &d) == LCE_ERR_RANGE);
    ENSURE(parse("S = 1\n", &d) == LCE_OK);          /* closed at 1 */
    ENSURE(parse("angle_deg = 180\n", &d) == LCE_OK);
    ENSURE(parse("angle_deg = 0\n", &d) == LCE_OK);
    ENSURE(parse("angle_deg = 180.5\n", &d) == LCE_ERR_RANGE);
    ENSURE(parse("angle_deg = -1\n", &d) == LCE_ERR_RANGE);
    ENSURE(parse("nematic = 2\n", &d) == LCE_ERR_RANGE);
    ENSURE(parse("png_width = 4000\n", &d) == LCE_ERR_RANGE);
    ENSURE(parse("movie_frames = 1001\n", &d) == LCE_ERR_RANGE);
    ENSURE(parse("movie_frames = -1\n", &d) == LCE_ERR_RANGE);
    ENSURE(parse("images_at = 0.1, -0.2\n", &d) == LCE_ERR_RANGE);
}

static void error_missing_equals(void)
{
    lce_diag d;
    ENSURE(parse("mu = 1\nbulk 2\n", &d) == LCE_ERR_PARSE);
    ENSURE(strncmp(d.msg, "t.scene:2: expected 'key = value'", 33) == 0);
    ENSURE(parse("= 2\n", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "t.scene:1: missing key before '='") == 0);
}

static void error_overlong_line(void)
{
    static char text[LCE_SCENE_MAX_LINE + 64];
    lce_diag d;
    size_t n;
    /* exactly the limit is fine: "title = " + padding */
    strcpy(text, "mu = 1\ntitle = ");
    n = strlen(text);
    memset(text + n, 'a', LCE_SCENE_MAX_LINE - 8);
    text[n + LCE_SCENE_MAX_LINE - 8] = '\0';
    ENSURE(parse(text, &d) == LCE_ERR_CAPACITY);  /* title is 127 max */
    ENSURE(strstr(d.msg, "t.scene:2: value for key 'title' longer") ==
           d.msg);
    strcpy(text, "mu = 1\n#");
    n = strlen(text);
    memset(text + n, 'a', LCE_SCENE_MAX_LINE - 1);  /* a 512-char line */
    text[n + LCE_SCENE_MAX_LINE - 1] = '\0';
    ENSURE(parse(text, &d) == LCE_OK);
    text[n + LCE_SCENE_MAX_LINE - 1] = 'a';          /* one more: 513 */
    text[n + LCE_SCENE_MAX_LINE] = '\n';
    text[n + LCE_SCENE_MAX_LINE + 1] = '\0';
    ENSURE(parse(text, &d) == LCE_ERR_CAPACITY);
    ENSURE(strstr(d.msg, "t.scene:2: line longer than") == d.msg);
    ENSURE(strstr(d.msg, "LCE_SCENE_MAX_LINE") != NULL);
}

static void error_list_too_long(void)
{
    char text[1024];
    lce_diag d;
    int i, n;
    n = snprintf(text, sizeof text, "\nvtk_at = 0");
    for (i = 1; i < LCE_SCENE_MAX_LIST; i++)
        n += snprintf(text + n, sizeof text - (size_t)n, ",%g", 0.25 * i);
    snprintf(text + n, sizeof text - (size_t)n, "\n");
    ENSURE(parse(text, &d) == LCE_OK);          /* exactly the capacity */
    ENSURE(sc.n_vtk == LCE_SCENE_MAX_LIST);
    ENSURE(sc.vtk_at[LCE_SCENE_MAX_LIST - 1] ==
           0.25 * (LCE_SCENE_MAX_LIST - 1));
    snprintf(text + n, sizeof text - (size_t)n, ",0.5\n");
    ENSURE(parse(text, &d) == LCE_ERR_CAPACITY);
    ENSURE(strstr(d.msg, "t.scene:2: list for key 'vtk_at' has more than") ==
           d.msg);
    ENSURE(parse("images_at = 0.1,,0.2\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("images_at = none\n", &d) == LCE_OK && sc.n_images == 0);
    /* two strains that would name the same file (%g) */
    ENSURE(parse("images_at = 0.001, 0.0010000001\n", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "t.scene:1: list for key 'images_at': 0.001 and "
                         "0.0010000001 are the same to 6 digits (0.001), "
                         "which name output files") == 0);
    ENSURE(parse("images_at = 0.001, 0.00100001\n", &d) == LCE_OK);
    ENSURE(sc.n_images == 2);
    /* decimal numbers only (strtod alone would take C99 hex floats) */
    ENSURE(parse("mu = 0x10\n", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "t.scene:1: bad number '0x10' for key 'mu'") == 0);
    ENSURE(parse("images_at = 0x1p-3\n", &d) == LCE_ERR_PARSE);
}

static void error_nul_and_control(void)
{
    const char *p = scratch("nul.scene", "mu = 1\n");
    FILE *f;
    lce_diag d;
    ENSURE(p != NULL);
    f = fopen(p, "wb");
    ENSURE(f != NULL);
    {
        static const char bin[] = "mu = 1\nS = 0.\0005\n";
        fwrite(bin, 1, sizeof bin - 1, f);
    }
    fclose(f);
    lce_scene_default(&sc);
    ENSURE(lce_scene_read(&sc, p, &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, ":2: NUL byte") != NULL);
    ENSURE(parse("mu = 1\x01\n", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, "control character") != NULL);
    ENSURE(parse("mu = 1\x7f\n", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, ":1: control character 0x7f") != NULL);
    /* text must be UTF-8 (it goes into the SVG, declared UTF-8) */
    ENSURE(parse("title = \xff\xfe\n", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, ":1: byte 0xff at column 9 is not UTF-8 text") !=
           NULL);
    ENSURE(parse("title = a\xc3\n", &d) == LCE_ERR_PARSE);
    /* not text XML accepts: a surrogate, above U+10FFFF, overlong, a C1
     * control, U+FFFE */
    ENSURE(parse("title = \xed\xa0\x80\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("title = \xf4\x90\x80\x80\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("title = \xe0\x80\xaf\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("title = \xc2\x85\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("title = \xef\xbf\xbe\n", &d) == LCE_ERR_PARSE);
    ENSURE(parse("title = \xf0\x9f\x98\x80 \xc2\xa0\xed\x9f\xbf\n", &d) ==
           LCE_OK);
    ENSURE(parse("title = na\xc3\xafve \xe2\x80\x94 ok\n", &d) == LCE_OK);
    ENSURE(strcmp(sc.title, "na\xc3\xafve \xe2\x80\x94 ok") == 0);
    /* a byte-order mark at the start is skipped */
    ENSURE(parse("\xef\xbb\xbfmu = 7e5\n", &d) == LCE_OK);
    ENSURE(sc.p.mu == 7e5);
    /* a second one, or a no-break space, is not: the key in the message
     * shows the bytes (they were invisible, "unknown key 'mu'") */
    ENSURE(parse("\xef\xbb\xbf\xef\xbb\xbfmu = 7e5\n", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, ":1: unknown key '\\xEF\\xBB\\xBFmu'") != NULL);
    ENSURE(parse("mu\xc2\xa0= 7e5\n", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, ":1: unknown key 'mu\\xC2\\xA0'") != NULL);
    /* the command line has the same rules, and no '#' */
    lce_scene_default(&sc);
    ENSURE(lce_scene_override(&sc, "mu=1\n2", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "command line: control character 0x0a") == 0);
    ENSURE(lce_scene_override(&sc, "title=x\nstatus: ok", &d) ==
           LCE_ERR_PARSE);
    ENSURE(lce_scene_override(&sc, "title=x\x1b[2J", &d) == LCE_ERR_PARSE);
    ENSURE(lce_scene_override(&sc, "title=x#y", &d) == LCE_ERR_PARSE);
    ENSURE(strncmp(d.msg, "command line: '#' in a value", 28) == 0);
    ENSURE(lce_scene_override(&sc, "title=\xff", &d) == LCE_ERR_PARSE);
    ENSURE(strstr(d.msg, "is not UTF-8 text") != NULL);
    ENSURE(lce_scene_override(&sc, "title=ok", &d) == LCE_OK);
}

/* --- files and overrides --- */

static void read_file_and_override(void)
{
    const char *p = scratch("ov.scene", "mesh = m.lcem\nmu = 6e5\n"
                            "angle_deg = 70\n");
    lce_diag d;
    char want[600];
    ENSURE(p != NULL);
    lce_scene_default(&sc);
    ENSURE(lce_scene_read(&sc, p, &d) == LCE_OK);
    snprintf(want, sizeof want, "%s/m.lcem", lce_test_tmp);
    ENSURE(strcmp(sc.mesh, want) == 0);
    ENSURE(strcmp(sc.name, "ov") == 0);
    /* the command line wins over the file, with the same checks */
    ENSURE(lce_scene_override(&sc, "angle_deg=85", &d) == LCE_OK);
    ENSURE(lce_scene_override(&sc, "mesh=other.lcem", &d) == LCE_OK);
    ENSURE(lce_scene_finish(&sc, &d) == LCE_OK);
    ENSURE(sc.p.angle_deg == 85);
    ENSURE(sc.p.mu == 6e5);
    ENSURE(strcmp(sc.mesh, "other.lcem") == 0);  /* relative to cwd */
    ENSURE(strcmp(sc.title, "ov") == 0);
    ENSURE(lce_scene_override(&sc, "angle_deg=86", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "command line: duplicate key 'angle_deg'") == 0);
    ENSURE(lce_scene_override(&sc, "mu=abc", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "command line: bad number 'abc' for key 'mu'") ==
           0);
    ENSURE(lce_scene_override(&sc, "zeta=1", &d) == LCE_ERR_PARSE);
    ENSURE(strcmp(d.msg, "command line: unknown key 'zeta'") == 0);
    ENSURE(lce_scene_override(&sc, "S=2", &d) == LCE_ERR_RANGE);
    ENSURE(strncmp(d.msg, "command line: value 2 for key 'S'", 33) == 0);
    lce_scene_default(&sc);
    ENSURE(lce_scene_read(&sc, "no/such/file.scene", &d) == LCE_ERR_IO);
    ENSURE(strcmp(d.msg, "no/such/file.scene: cannot open scene file") ==
           0);
}

/* Every key of the table is documented (as `key`) in the README. */
static void readme_documents_every_key(void)
{
    static char text[65536];
    FILE *f = fopen("meshes/scenes/README.md", "rb");
    size_t n;
    int i;
    ENSURE(f != NULL);
    n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    ENSURE(lce_scene_key_count() >= 33);
    for (i = 0; i < lce_scene_key_count(); i++) {
        char k[80];
        snprintf(k, sizeof k, "| `%s` |", lce_scene_key_name(i));
        if (strstr(text, k) == NULL)
            fprintf(stderr, "README lacks %s\n", k);
        ENSURE(strstr(text, k) != NULL);
    }
}

/* The committed scenes parse, and point at the meshes named. */
static void committed_scenes_parse(void)
{
    static const char *const names[] = {
        "film90_default", "film90", "film80", "film70", "film60",
        "film90_fast", "disk", NULL};
    static const char *const meshes[] = {
        "film_coarse", "film_paper", "film_paper", "film_paper",
        "film_paper", "film_paper", "disk_coarse", NULL};
    static const double angles[] = {90, 90, 80, 70, 60, 90, 90};
    int i;
    for (i = 0; names[i] != NULL; i++) {
        char path[256], want[256];
        lce_diag d;
        snprintf(path, sizeof path, "meshes/scenes/%s.scene", names[i]);
        lce_scene_default(&sc);
        d.msg[0] = '\0';
        if (lce_scene_read(&sc, path, &d) != LCE_OK)
            fprintf(stderr, "%s\n", d.msg);
        ENSURE(d.msg[0] == '\0');
        ENSURE(lce_scene_finish(&sc, &d) == LCE_OK);
        snprintf(want, sizeof want, "meshes/scenes/../%s.lcem", meshes[i]);
        ENSURE(strcmp(sc.mesh, want) == 0);
        ENSURE(sc.p.angle_deg == angles[i]);
        ENSURE(sc.p.load == (i == 6 ? LCE_LOAD_DISK : LCE_LOAD_FILM));
        ENSURE(lce_run_rows_needed(&sc) <= LCE_MAX_SAMPLES ||
               LCE_MAX_SAMPLES < 1000);
    }
}

/* --- the run driver's checks --- */

static void rows_needed_count(void)
{
    lce_scene_default(&sc);
    sc.p.strain_end = 0.4;
    sc.sample_every = 0.0025;
    ENSURE(lce_run_rows_needed(&sc) == 161);   /* 0, 0.0025, ..., 0.4 */
    sc.sample_every = 0.003;
    ENSURE(lce_run_rows_needed(&sc) == 135);   /* 0 .. 0.399, then 0.4 */
    sc.sample_every = 0.5;
    ENSURE(lce_run_rows_needed(&sc) == 2);
}

/* Runs in both builds; in the tiny one LCE_MAX_SAMPLES is 16. */
static void tiny_samples_capacity(void)
{
    char args[1400];
    const char *p;
    snprintf(args, sizeof args,
             "mesh = nowhere.lcem\nload = film\nstrain_end = 0.4\n"
             "sample_every = %.17g\n", 0.4 / (LCE_MAX_SAMPLES + 3));
    p = scratch("cap.scene", args);
    ENSURE(p != NULL);
    snprintf(args, sizeof args, "run %s --quiet --out %s/cap", p,
             lce_test_tmp);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "raise sample_every or rebuild with make "
                  "MAX_SAMPLES=") != NULL);
}

/* lce_run_check_dir's hook: makes the directory race_parent when the
 * check has just failed to probe it, as a sibling run does in make -j2
 * paper (two runs into PAPER_OUT/a and PAPER_OUT/b, PAPER_OUT new). */
static char race_parent[512];
static int race_calls;

static void race_make_parent(const char *path)
{
    lce_diag d;
    race_calls++;
    if (strcmp(path, race_parent) == 0)
        (void)lce_run_prepare_dir(path, &d);
}

/* The parent of DIR appears after DIR's probe failed and before the check
 * looks at it: DIR can be made (it was taken as "exists but not writable",
 * exit 3, and make -j2 paper dropped the run). */
static void check_dir_parent_appears(void)
{
    char dir[600];
    lce_diag d;
    int rc;
    snprintf(race_parent, sizeof race_parent, "%s/race/p", lce_test_tmp);
    snprintf(dir, sizeof dir, "%s/run", race_parent);
    remove(dir);   /* left by an earlier run of the suite (empty dirs) */
    remove(race_parent);
    ENSURE(!file_exists(race_parent));
    race_calls = 0;
    lce_run_set_check_dir_hook(race_make_parent);
    rc = lce_run_check_dir(dir, &d);
    lce_run_set_check_dir_hook(NULL);
    if (rc != LCE_OK)
        fprintf(stderr, "  %s\n", d.msg);
    ENSURE(rc == LCE_OK);
    /* the hook ran for DIR and for the parent, which it made; the check
     * itself made nothing */
    ENSURE(race_calls == 2);
    ENSURE(file_exists(race_parent));
    ENSURE(!file_exists(dir));
    /* a path that does exist and is not a writable directory is still
     * refused (a regular file) */
    ENSURE(scratch("race/p/file", "x") != NULL);
    snprintf(dir, sizeof dir, "%s/file/run", race_parent);
    ENSURE(lce_run_check_dir(dir, &d) == LCE_ERR_IO);
    ENSURE(strstr(d.msg, "output directory cannot be created or is not "
                  "writable") != NULL);
    snprintf(dir, sizeof dir, "%s/file", race_parent);
    ENSURE(remove(dir) == 0);
}

static void prepare_dir_checks(void)
{
    char dir[512], probe[600];
    lce_diag d;
    snprintf(dir, sizeof dir, "%s/made/a/b", lce_test_tmp);
    ENSURE(lce_run_prepare_dir(dir, &d) == LCE_OK);
    snprintf(probe, sizeof probe, "%s/x.txt", dir);
    ENSURE(scratch("made/a/b/x.txt", "ok") != NULL);
    ENSURE(file_exists(probe));
    ENSURE(remove(probe) == 0);
    ENSURE(lce_run_prepare_dir("bad dir", &d) == LCE_ERR_USAGE);
    ENSURE(strstr(d.msg, "only the characters") != NULL);
    ENSURE(lce_run_prepare_dir("x';rm -rf y'", &d) == LCE_ERR_USAGE);
    ENSURE(lce_run_prepare_dir("-rf", &d) == LCE_ERR_USAGE);
    ENSURE(lce_run_prepare_dir("", &d) == LCE_ERR_USAGE);
    /* a directory under a regular file cannot be made */
    ENSURE(scratch("plainfile", "x") != NULL);
    snprintf(dir, sizeof dir, "%s/plainfile/sub", lce_test_tmp);
    ENSURE(lce_run_prepare_dir(dir, &d) == LCE_ERR_IO);
}

/* --- the command-line program --- */

/* Output that cannot be written (here /dev/full, where every write fails
 * with ENOSPC; skipped where there is none) is exit 3, not 0. */
static void cli_stdout_full(void)
{
    char a0[] = "lce", a1[] = "info", a2[] = "meshes/box_small.lcem";
    char h1[] = "homog", h2[] = "emax=0.3";   /* short of the collapse,
                                                 whose warning is on err */
    char *argv[] = {a0, a1, a2, NULL}, *hv[] = {a0, h1, h2, NULL};
    char ep[512], msg[256];
    FILE *full = fopen("/dev/full", "wb"), *err;
    size_t n;
    if (full == NULL)
        return;
    snprintf(ep, sizeof ep, "%s/full_err.txt", lce_test_tmp);
    err = fopen(ep, "w+b");
    ENSURE(err != NULL);
    if (err == NULL) {
        fclose(full);
        return;
    }
    ENSURE(lce_cli_main_io(3, argv, full, err) == 3);
    clearerr(full);
    ENSURE(lce_cli_main_io(3, hv, full, err) == 3);
    rewind(err);
    n = fread(msg, 1, sizeof msg - 1, err);
    msg[n] = '\0';
    ENSURE(strcmp(msg, "lce: standard output: write failed\n"
                       "lce: standard output: write failed\n") == 0);
    fclose(err);
    fclose(full);
}

static void cli_exit_codes(void)
{
    char args[1400];
    const char *p;
    ENSURE(cli("") == 2);
    ENSURE(strstr(err_text, "no subcommand") != NULL);
    ENSURE(cli("frobnicate") == 2);
    ENSURE(strstr(err_text, "unknown subcommand 'frobnicate'") != NULL);
    /* an option twice is an error, not last-wins; a directory is not a
     * scene; bench refuses the keys of lce run's files */
    ENSURE(cli("run x.scene --out a --out b") == 2);
    ENSURE(strstr(err_text, "option given twice: '--out'") != NULL);
    ENSURE(cli("run x.scene --checkpoint-every 0.1 --checkpoint-every 0.2")
           == 2);
    ENSURE(cli("run meshes") == 3);
    ENSURE(strstr(err_text, "meshes:1: read error (not a regular file") !=
           NULL);
    ENSURE(cli("bench meshes/box_small.lcem mesh=other.lcem") == 2);
    ENSURE(strstr(err_text, "key not used by lce bench") != NULL);
    ENSURE(cli("bench meshes/box_small.lcem out=/proc/x") == 2);
    ENSURE(cli("--help") == 0);
    ENSURE(strstr(out_text, "exit codes") != NULL);
    ENSURE(cli("run --help") == 0);
    ENSURE(strstr(out_text, "usage: lce run SCENE") != NULL);
    ENSURE(cli("info --help") == 0);
    ENSURE(cli("homog --help") == 0);
    ENSURE(cli("bench --help") == 0);
    ENSURE(strstr(out_text, "element_steps_per_s") != NULL);
    ENSURE(cli("help run") == 0);
    ENSURE(cli("run") == 2);
    ENSURE(cli("run --bogus x.scene") == 2);
    ENSURE(cli("run no/such.scene --quiet") == 3);
    ENSURE(strstr(err_text, "no/such.scene: cannot open scene file") !=
           NULL);
    p = scratch("cli.scene", "mesh = none.lcem\nload = film\n");
    ENSURE(p != NULL);
    snprintf(args, sizeof args, "run %s zeta=1 --quiet", p);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "command line: unknown key 'zeta'") != NULL);
    snprintf(args, sizeof args, "run %s S=7 --quiet", p);
    ENSURE(cli(args) == 2);
    snprintf(args, sizeof args, "run %s --quiet --out bad;dir", p);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "only the characters") != NULL);
    ENSURE(cli("info no/such/mesh.lcem") != 0);
    ENSURE(cli("info") == 2);
    ENSURE(cli("homog mu=-1") == 2);
    ENSURE(cli("homog emax=x") == 2);
    ENSURE(cli("homog nonsense") == 2);
    ENSURE(cli("homog vol_mode=j svk_pass_inverted=1") == 2);
    ENSURE(strstr(err_text, "svk_pass_inverted = 1 needs vol_mode = svk")
           != NULL);
    ENSURE(cli("homog load=film") == 2);
    ENSURE(strstr(err_text, "lce homog: bad value (must be uniaxial or "
                            "biaxial) in 'load=film'") != NULL);
    ENSURE(cli("homog load=biaxial load=biaxial") == 2);
    ENSURE(cli("homog load=biaxial angle=30 emax=0.1 de=0.05") == 0);
    ENSURE(strstr(out_text, "# lce homog: equibiaxial stretch in the xy "
                            "plane") != NULL);
    /* the director stays put: phi 0 in every row */
    ENSURE(strstr(out_text, "0.100000  ") != NULL);
    {
        double e, P, phi;
        ENSURE(sscanf(strstr(out_text, "0.100000  "), "%lf %lf %lf", &e, &P,
                      &phi) == 3);
        ENSURE(phi == 0.0 && P > 3e5);
    }
    ENSURE(cli("bench") == 2);
    ENSURE(cli("bench m.lcem steps=0") == 2);
}

static void cli_refuses_existing_output(void)
{
    char args[1400], csv[512], dir[256];
    const char *p;
    snprintf(dir, sizeof dir, "%s/exists", lce_test_tmp);
    p = scratch("ex.scene", "mesh = none.lcem\nload = film\n");
    ENSURE(p != NULL);
    ENSURE(lce_run_prepare_dir(dir, NULL) == LCE_OK);
    ENSURE(scratch("exists/series.csv", "old results\n") != NULL);
    snprintf(csv, sizeof csv, "%s/series.csv", dir);
    snprintf(args, sizeof args, "run %s --quiet --out %s", p, dir);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "series.csv exists") != NULL);
    ENSURE(strstr(err_text, "--force") != NULL);
    ENSURE(file_exists(csv));
    /* with --force it goes on, and fails at the missing mesh (I/O) */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s", p, dir);
    ENSURE(cli(args) == 3);
    ENSURE(strstr(err_text, "none.lcem") != NULL);
    /* the refused and the failed run left the old file alone */
    {
        FILE *f = fopen(csv, "rb");
        char line[64] = "";
        ENSURE(f != NULL);
        if (fgets(line, sizeof line, f) == NULL)
            line[0] = '\0';
        fclose(f);
        ENSURE(strcmp(line, "old results\n") == 0);
    }
    /* no mesh key, load none: usage errors before anything is made */
    p = scratch("nomesh.scene", "load = film\n");
    snprintf(args, sizeof args, "run %s --quiet --out %s/nm", p,
             lce_test_tmp);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "no mesh given") != NULL);
    p = scratch("noload.scene", "mesh = x.lcem\n");
    snprintf(args, sizeof args, "run %s --quiet --out %s/nl", p,
             lce_test_tmp);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "load = none") != NULL);
}


/* --- end to end on a small box mesh (48 tets: fits the tiny build) --- */

static lce_mesh e2e_mesh;

/* Writes the box mesh and a scene for it; returns the scene path. */
static const char *e2e_setup(const char *extra)
{
    static char scene[2048];
    char mesh[512];
    lce_diag d;
    if (lce_test_box(&e2e_mesh, 4, 2, 1, 200e-6, 100e-6, 50e-6, 0.2) != 0)
        return NULL;
    snprintf(mesh, sizeof mesh, "%s/e2e_box.lcem", lce_test_tmp);
    if (lce_mesh_write(&e2e_mesh, mesh, &d) != LCE_OK) {
        fprintf(stderr, "  %s\n", d.msg);
        return NULL;
    }
    snprintf(scene, sizeof scene,
             "mesh = e2e_box.lcem\nload = film\nspeed = 1\n"
             "strain_end = 0.01\nsample_every = 0.002\n"
             "images_at = 0.004\nvtk_at = 0.006\npng_width = 64\n%s",
             extra);
    return scratch("e2e.scene", scene);
}

/* Reads the CSV: counts data rows, checks the strain column. */
static int csv_rows(const char *path, double *strain, int cap)
{
    FILE *f = fopen(path, "rb");
    char line[2048];
    int n = -1;   /* the header */
    if (f == NULL)
        return -1;
    while (fgets(line, sizeof line, f) != NULL) {
        if (n >= 0 && n < cap) {
            char *c = strchr(line, ',');
            c = c ? strchr(c + 1, ',') : NULL;
            strain[n] = c ? strtod(c + 1, NULL) : -1;
        }
        n++;
    }
    fclose(f);
    return n;
}

static void run_end_to_end_tiny(void)
{
    char args[1400], path[1200], dir[600];
    double strain[64];
    const char *p = e2e_setup("");
    int n, i;
    ENSURE(p != NULL);
    snprintf(dir, sizeof dir, "%s/e2e_out", lce_test_tmp);
    snprintf(path, sizeof path, "%s/series.csv", dir);
    remove(path);
    snprintf(args, sizeof args, "run %s --quiet --out %s", p, dir);
    n = cli(args);
    if (n != 0)
        fprintf(stderr, "  %s", err_text);
    ENSURE(n == 0);
    /* rows at strain 0, 0.002, ..., 0.01: six */
    n = csv_rows(path, strain, 64);
    ENSURE(n == 6);
    for (i = 0; i < n; i++)
        ENSURE_NEAR(strain[i], 0.002 * i, 1e-3);
    ENSURE(strain[5] >= 0.01 - 1e-3);
    snprintf(path, sizeof path, "%s/stress_strain.svg", dir);
    ENSURE(file_exists(path));
    snprintf(path, sizeof path, "%s/polariser_e0.004.png", dir);
    ENSURE(file_exists(path));
    snprintf(path, sizeof path, "%s/state_e0.006.vtk", dir);
    ENSURE(file_exists(path));
    snprintf(path, sizeof path, "%s/summary.txt", dir);
    {
        FILE *f = fopen(path, "rb");
        char text[4096];
        size_t k;
        ENSURE(f != NULL);
        k = fread(text, 1, sizeof text - 1, f);
        fclose(f);
        text[k] = '\0';
        ENSURE(strstr(text, "status: ok\n") != NULL);
        ENSURE(strstr(text, "tets: 48\n") != NULL);
        ENSURE(strstr(text, "rows: 6\n") != NULL);
    }
    /* a second run into the same directory is refused */
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "exists") != NULL);
    /* the temporary files of a killed run go when a run next starts in
     * DIR; a file the run does not write stays */
    {
        static const char *const stale[] = {
            "series.csv.tmp", "summary.txt.tmp", "polariser_e0.004.png.tmp",
            "state_e0.006.vtk.tmp", "checkpoint.lcec.tmp", "mine.tmp"};
        size_t k;
        for (k = 0; k < sizeof stale / sizeof stale[0]; k++) {
            FILE *f;
            snprintf(path, sizeof path, "%s/%s", dir, stale[k]);
            f = fopen(path, "wb");
            ENSURE(f != NULL);
            if (f != NULL)
                fclose(f);
        }
        snprintf(args, sizeof args, "run %s --quiet --force --out %s", p,
                 dir);
        ENSURE(cli(args) == 0);
        for (k = 0; k < sizeof stale / sizeof stale[0]; k++) {
            snprintf(path, sizeof path, "%s/%s", dir, stale[k]);
            ENSURE(file_exists(path) == (k == 5));
            remove(path);
        }
    }
}

/* A grip on part of an end face (issue 23): with clamp_depth = 0 exactly
 * the tagged nodes are driven, with clamp_depth > 0 the slab across the
 * end.  The 4 x 2 x 1 box has 6 nodes on each end face; clamp_left keeps
 * the 4 with y < Ly (j = 0, 1), clamp_right the 4 with y > 0 (j = 1, 2).
 * Before the fix the untagged nodes at the extreme x were driven too
 * (6 and 6).  Then load = disk on a square 2 x 2 x 1 box whose rim is two
 * opposite corner edges (4 nodes): the other two corners lie at the same
 * radius from the rim's centre and were driven too (8). */
static int driven_line(const char *scene, const char *extra,
                       const char *want)
{
    char args[1400], path[700], line[128], text[4096];
    FILE *f;
    size_t k;
    int rc;
    snprintf(args, sizeof args, "run %s --quiet --force --out %s/grip_out "
             "%s", scene, lce_test_tmp, extra);
    rc = cli(args);
    if (rc != 0) {
        fprintf(stderr, "  exit %d: %s", rc, err_text);
        return 0;
    }
    snprintf(line, sizeof line, "driven nodes: %s\n", want);
    if (strstr(out_text, line) == NULL) {
        fprintf(stderr, "  stdout '%s', wanted '%s'\n", out_text, line);
        return 0;
    }
    snprintf(path, sizeof path, "%s/grip_out/summary.txt", lce_test_tmp);
    f = fopen(path, "rb");
    if (f == NULL)
        return 0;
    k = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[k] = '\0';
    snprintf(line, sizeof line, "\ndriven_nodes: %s\n", want);
    return strstr(text, line) != NULL;
}

/* Writes e2e_mesh as TAG.lcem and a scene TAG.scene pulling it with LOAD
 * to 0.2%; returns the scene's path, NULL on failure. */
static const char *grip_scene(const char *tag, const char *load)
{
    char keys[512];
    snprintf(keys, sizeof keys, "load = %s\nspeed = 1\n"
             "strain_end = 0.002\nsample_every = 0.002\nimages_at = none\n"
             "vtk_at = none\n", load);
    return lce_test_mesh_scene(&e2e_mesh, tag, keys);
}

static void run_partial_grip_tiny(void)
{
    const char *scn;
    int32_t i;
    ENSURE(lce_test_box(&e2e_mesh, 4, 2, 1, 200e-6, 100e-6, 50e-6, 0.2) ==
           0);
    for (i = 0; i < e2e_mesh.n_nodes; i++) {
        if (e2e_mesh.y[i] > 99e-6)
            e2e_mesh.node_tags[i] &= ~1u; /* clamp_left: j < 2 */
        if (e2e_mesh.y[i] < 1e-6)
            e2e_mesh.node_tags[i] &= ~2u; /* clamp_right: j > 0 */
    }
    scn = grip_scene("grip_box", "film");
    ENSURE(scn != NULL);
    ENSURE(driven_line(scn, "", "clamp_left 4, clamp_right 4"));
    /* clamp_depth 25 um (half a cell): the whole end faces, 6 + 6 */
    ENSURE(driven_line(scn, "clamp_depth=25e-6",
                       "clamp_left 6, clamp_right 6"));
    /* 75 um: the first interior layer (x within 20% of a cell of 50 um,
     * so at 40..60 um from the end) as well, 12 + 12 */
    ENSURE(driven_line(scn, "clamp_depth=75e-6",
                       "clamp_left 12, clamp_right 12"));

    /* the disk: group 0 renamed rim, on the corner edges (0,0) and (L,L) */
    ENSURE(lce_test_box(&e2e_mesh, 2, 2, 1, 100e-6, 100e-6, 50e-6, 0.0) ==
           0);
    strcpy(e2e_mesh.groups[0].name, "rim");
    for (i = 0; i < e2e_mesh.n_nodes; i++) {
        int lo = e2e_mesh.x[i] < 1e-6 && e2e_mesh.y[i] < 1e-6;
        int hi = e2e_mesh.x[i] > 99e-6 && e2e_mesh.y[i] > 99e-6;
        e2e_mesh.node_tags[i] = (lo || hi) ? 1u : 0u;
    }
    scn = grip_scene("grip_sq", "disk");
    ENSURE(scn != NULL);
    ENSURE(driven_line(scn, "", "rim 4"));
    /* clamp_depth 1 um: the annulus r >= r0 - 1 um holds all four corner
     * edges (r0 = 70.7 um; the edge midpoints are at 50 um) */
    ENSURE(driven_line(scn, "clamp_depth=1e-6", "rim 8"));
}

static void run_unstable_tiny(void)
{
    char args[1400], path[1200], dir[600];
    double strain[64];
    /* a step 50 times the limit, accepted on purpose */
    const char *p = e2e_setup("allow_unstable = 1\ncfl_fraction = 50\n");
    int n;
    ENSURE(p != NULL);
    snprintf(dir, sizeof dir, "%s/e2e_unstable", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "strain_end=2 sample_every=0.25", p, dir);
    n = cli(args);
    if (n != 1)
        fprintf(stderr, "  %s", err_text);
    ENSURE(n == 1);
    /* one line: the cause, then where the results so far are */
    ENSURE(strncmp(err_text, "lce run: run stopped at step ", 29) == 0);
    ENSURE(strstr(err_text, "; stopped at strain 0 after 0 steps, "
                  "results so far in ") != NULL);
    ENSURE(strchr(err_text, '\n') == err_text + strlen(err_text) - 1);
    snprintf(path, sizeof path, "%s/series.csv", dir);
    ENSURE(csv_rows(path, strain, 64) >= 1);
    ENSURE(strain[0] == 0);
    snprintf(path, sizeof path, "%s/last_good.vtk", dir);
    ENSURE(file_exists(path));
    /* summary.txt gives the status and the cause (lce report reads it) */
    snprintf(path, sizeof path, "%s/summary.txt", dir);
    {
        FILE *f = fopen(path, "rb");
        char text[4096];
        size_t k = 0;
        ENSURE(f != NULL);
        if (f != NULL) {
            k = fread(text, 1, sizeof text - 1, f);
            fclose(f);
        }
        text[k] = '\0';
        ENSURE(strstr(text, "\nstatus: unstable\nstop_reason: run stopped "
                      "at step ") != NULL);
        ENSURE(strstr(text, "det F <= 0 in tet ") != NULL);
    }
}

/* Warnings: legal runs that are probably not meant still run, with one
 * line each on the message stream (lce_run_set_messages). */
static void run_warnings_tiny(void)
{
    char args[1400], dir[600];
    const char *p = e2e_setup("");
    ENSURE(p != NULL);
    snprintf(dir, sizeof dir, "%s/e2e_warn", lce_test_tmp);
    /* files listed beyond strain_end */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "images_at=0.5 vtk_at=0.004", p, dir);
    ENSURE(cli(args) == 0);
    ENSURE(strcmp(err_text, "lce run: warning: images_at or vtk_at lists "
                  "strains beyond strain_end 0.01; those files are not "
                  "written\n") == 0);
    /* more than 1e5 quasi-static increments (each balanced at once here:
     * the secant guess of a linear response) */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "solver=fire strain_end=2e-4 qs_strain_step=1.9e-9 "
             "images_at=1e-4 vtk_at=1e-4", p, dir);
    ENSURE(cli(args) == 0);
    ENSURE(strstr(err_text, "lce run: warning: strain_end 0.0002 in "
                  "increments of qs_strain_step 1.9e-09 is 1.05e+05 "
                  "increments") == err_text);
    /* increments not balanced, director relaxation out of sweeps: the
     * run finishes, and says so after the results are written */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "solver=fire qs_max_iter=1", p, dir);
    ENSURE(cli(args) == 0);
    ENSURE(strcmp(err_text, "lce run: warning: 4 increments were not "
                  "balanced within qs_max_iter = 1 FIRE iterations\n") == 0);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "relax_sweeps=1 relax_tol=1e-12", p, dir);
    ENSURE(cli(args) == 0);
    ENSURE(strstr(err_text, "lce run: warning: director relaxation ran out "
                  "of its 1 sweeps in ") == err_text);
    /* a balance tolerance below the round-off of the forces */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "solver=fire qs_tol=1e-14 qs_max_iter=5", p, dir);
    ENSURE(cli(args) == 0);
    ENSURE(strstr(err_text, "lce run: warning: qs_tol = 1e-14 is near the "
                  "round-off floor of this build's ") == err_text);
    ENSURE(strstr(err_text, "increments may not balance; use qs_tol >= ") !=
           NULL);
    ENSURE(strstr(err_text, "\nlce run: warning: 4 increments were not "
                  "balanced within qs_max_iter = 5") != NULL);
    /* more than 1e9 steps (a very slow pull); dt 50x the limit makes it
     * blow up within a few steps, so the test is quick */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "speed=1e-11 allow_unstable=1 cfl_fraction=50", p, dir);
    ENSURE(cli(args) == 1);
    ENSURE(strstr(err_text, "lce run: warning: ") == err_text);
    ENSURE(strstr(err_text, "e2e_box.lcem: strain_end 0.01 needs ~") != NULL);
    ENSURE(strstr(err_text, "steps of dt = ") != NULL);
    ENSURE(strstr(err_text, "\nlce run: run stopped at step ") != NULL);
    /* a step that moves the clamps by less than 8 ulps of the coordinates
     * (here 1000x slower still: 0.8 ulps of a double; in float, the
     * paper's mesh at 0.1 m/s, tools/BENCH.md) */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "speed=1e-14 allow_unstable=1 cfl_fraction=50", p, dir);
    ENSURE(cli(args) == 1);
    ENSURE(strstr(err_text, "\nlce run: warning: a time step moves the "
                  "clamps by 3.6e-20 m, 0.8 ulps of this build's 8-byte "
                  "coordinates (up to 0.0002 m): rounding will drive the "
                  "motion, and the run may stop as a blow-up; pull faster "
                  "or raise cfl_fraction\n") != NULL);
}

/* Scales the end-to-end mesh (before it is written again). */
static void e2e_scale(double k)
{
    int32_t i;
    for (i = 0; i < e2e_mesh.n_nodes; i++) {
        e2e_mesh.x[i] *= k;
        e2e_mesh.y[i] *= k;
        e2e_mesh.z[i] *= k;
    }
}

/* Refusals of lce run that come after the scene is read, each before the
 * output directory is made, and a ramp the step budget allows for. */
static void run_refusals_tiny(void)
{
    char args[1400], dir[600];
    const char *p = e2e_setup("");
    ENSURE(p != NULL);
    snprintf(dir, sizeof dir, "%s/e2e_refused", lce_test_tmp);
    /* increments so small that they would never end (and overflow the
     * increment count's conversion) */
    snprintf(args, sizeof args, "run %s --quiet --out %s solver=fire "
             "qs_strain_step=1e-300", p, dir);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "is more than 1e8 increments") != NULL);
    ENSURE(!file_exists(dir));
    /* a polariser image larger than the buffer: refused at the start,
     * not at the first image */
    snprintf(args, sizeof args, "run %s --quiet --out %s png_width=2048", p,
             dir);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "e2e_box.lcem: png_width 2048 makes an image of "
                  "this mesh larger than LCE_MAX_IMAGE_PIXELS") != NULL);
    ENSURE(strstr(err_text, "use png_width <= ") != NULL);
    ENSURE(!file_exists(dir));
    /* quasi-static: the speed only maps strain to time, so a tiny one
     * runs (it was refused as "more than 9e15 steps") unless the time
     * overflows */
    {
        char csv[700];
        double st[64];
        int nr;
        snprintf(csv, sizeof csv, "%s/e2e_fire_slow", lce_test_tmp);
        snprintf(args, sizeof args, "run %s --quiet --force --out %s "
                 "solver=fire speed=1e-300 strain_end=0.01", p, csv);
        ENSURE(cli(args) == 0);
        snprintf(csv, sizeof csv, "%s/e2e_fire_slow/series.csv",
                 lce_test_tmp);
        nr = csv_rows(csv, st, 64);
        ENSURE(nr == 5); /* 0, then increments of qs_strain_step 0.0025 */
        ENSURE(nr == 5 && fabs(st[4] - 0.01) < 1e-9);
    }
    snprintf(args, sizeof args, "run %s --quiet --out %s relax_sweeps=0", p,
             dir);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "value 0 for key 'relax_sweeps' out of range "
                  "(must be [1, 100000])") != NULL);
    /* rollers are a film's clamps; a disk's rim has none */
    snprintf(args, sizeof args, "run %s --quiet --out %s load=disk roller=1",
             p, dir);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "roller = 1 applies to load = film only") !=
           NULL);
    /* masses that underflow: named as such, not "no free node" */
    snprintf(args, sizeof args, "run %s --quiet --out %s rho=1e-300", p, dir);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "the stability limit is out of double's range "
                  "(omega^2 = inf, 1/s^2): check rho 1e-300 kg/m^3") != NULL);
    ENSURE(!file_exists(dir));
    /* mu so large that bulk is lost in its round-off */
    snprintf(args, sizeof args, "run %s --quiet --out %s mu=1e300", p, dir);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "bulk 2.8e+07 Pa against mu 1e+300 Pa") != NULL);
    ENSURE(!file_exists(dir));
    /* a ramp as long as the run: the clamps take twice the steady steps
     * over it, and the budget allows for that (it stopped at 95%) */
    /* a film whose clamp_left group tags no node (it read as a gauge
     * length of ~1e308 m and "more than 9e15 steps") */
    {
        char mesh[512];
        lce_diag d;
        int g = lce_mesh_group_find(&e2e_mesh, "clamp_left");
        int32_t i;
        ENSURE(g >= 0);
        /* quasi-static at the smallest speed on a 100 m body: the time of
         * the end strain overflows */
        e2e_scale(1e5);
        snprintf(mesh, sizeof mesh, "%s/e2e_huge.lcem", lce_test_tmp);
        ENSURE(lce_mesh_write(&e2e_mesh, mesh, &d) == LCE_OK);
        snprintf(args, sizeof args, "run %s --quiet --out %s mesh=%s "
                 "solver=fire speed=1e-307 strain_end=10 sample_every=1", p, dir,
                 mesh);
        ENSURE(cli(args) == 2);
        ENSURE(strstr(err_text, "e2e_huge.lcem: speed 1e-307 m/s makes the "
                      "time of strain_end 10 overflow") != NULL);
        ENSURE(!file_exists(dir));
        e2e_scale(1e-5);
        for (i = 0; g >= 0 && i < e2e_mesh.n_nodes; i++)
            e2e_mesh.node_tags[i] &= ~(1u << g);
        snprintf(mesh, sizeof mesh, "%s/e2e_noleft.lcem", lce_test_tmp);
        ENSURE(lce_mesh_write(&e2e_mesh, mesh, &d) == LCE_OK);
        snprintf(args, sizeof args, "run %s --quiet --out %s mesh=%s", p,
                 dir, mesh);
        ENSURE(cli(args) == 2);
        ENSURE(strstr(err_text, "e2e_noleft.lcem: load = film: mesh group "
                      "'clamp_left' has no nodes") != NULL);
        ENSURE(!file_exists(dir));
        /* a mesh in the wrong unit, 1e-20 of the box: refused by size */
        e2e_scale(1e-20);
        snprintf(mesh, sizeof mesh, "%s/e2e_tiny.lcem", lce_test_tmp);
        ENSURE(lce_mesh_write(&e2e_mesh, mesh, &d) == LCE_OK);
        snprintf(args, sizeof args, "run %s --quiet --out %s mesh=%s", p,
                 dir, mesh);
        ENSURE(cli(args) == 2);
        ENSURE(strstr(err_text, "e2e_tiny.lcem: mesh size (bounding-box "
                      "diagonal) 2.29129e-24 m is outside 1e-09..1000 m") !=
               NULL);
    }
    /* DIR/new/.. is DIR, but only once DIR/new exists: the results check
     * is made again after the directory is */
    {
        char keep[600], line[64] = "";
        FILE *f;
        snprintf(keep, sizeof keep, "%s/e2e_keep", lce_test_tmp);
        ENSURE(lce_run_prepare_dir(keep, NULL) == LCE_OK);
        ENSURE(scratch("e2e_keep/series.csv", "old results\n") != NULL);
        snprintf(args, sizeof args, "run %s --quiet --out %s/new/..", p,
                 keep);
        ENSURE(cli(args) == 2);
        ENSURE(strstr(err_text, "e2e_keep/new/../series.csv exists") != NULL);
        snprintf(keep, sizeof keep, "%s/e2e_keep/series.csv", lce_test_tmp);
        f = fopen(keep, "rb");
        ENSURE(f != NULL);
        if (f != NULL) {
            if (fgets(line, sizeof line, f) == NULL)
                line[0] = '\0';
            fclose(f);
        }
        ENSURE(strcmp(line, "old results\n") == 0);
    }
    snprintf(dir, sizeof dir, "%s/e2e_ramp", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "strain_end=0.01 ramp_strain=0.01", p, dir);
    ENSURE(cli(args) == 0);
}

static void bench_and_info_tiny(void)
{
    char args[1400];
    const char *last;
    ENSURE(e2e_setup("") != NULL);
    snprintf(args, sizeof args, "bench %s/e2e_box.lcem steps=5 steps=6",
             lce_test_tmp);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "duplicate key 'steps=6'") != NULL);
    snprintf(args, sizeof args, "bench %s/e2e_box.lcem skeleton=2",
             lce_test_tmp);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "skeleton must be 0 or 1, got 'skeleton=2'") !=
           NULL);
    /* the access skeleton: its own rate, before the last line */
    snprintf(args, sizeof args, "bench %s/e2e_box.lcem steps=5 skeleton=1",
             lce_test_tmp);
    ENSURE(cli(args) == 0);
    last = strstr(out_text, "skeleton_element_steps_per_s: ");
    ENSURE(last != NULL && strtod(last + 30, NULL) > 0);
    last = strstr(out_text, "\nelement_steps_per_s: ");
    ENSURE(last != NULL && strchr(last + 1, '\n') ==
                               out_text + strlen(out_text) - 1);
    snprintf(args, sizeof args, "bench %s/e2e_box.lcem steps=5",
             lce_test_tmp);
    ENSURE(cli(args) == 0);
    ENSURE(strstr(out_text, "tets: 48\n") != NULL);
    ENSURE(strstr(out_text, "load: film\n") != NULL);
    last = strstr(out_text, "element_steps_per_s: ");
    ENSURE(last != NULL);
    ENSURE(strtod(last + 21, NULL) > 0);
    ENSURE(strchr(last, '\n') == out_text + strlen(out_text) - 1);
    {
        /* the roofline's inputs: the full step's counted flops (tools/
         * BENCH.md "Roofline": 659, of which the bare elastic step 256),
         * and its bytes = the blocked rows (14 reals), indices (8 int32),
         * the director read and written (6 reals) per tet plus 37 reals
         * per node of node passes; GFLOP/s = rate x flops */
        const char *fl = strstr(out_text, "flops_per_element_step: ");
        const char *by = strstr(out_text, "bytes_per_element_step: ");
        const char *gf = strstr(out_text, "gflops_per_s: ");
        const char *nn = strstr(out_text, "nodes: ");
        /* float: 13 more, the memory energy from n x n0 (hotloop.c) */
        const double full = PREC(659.0, 672.0);
        double rate = strtod(last + 21, NULL), nodes, want;
        ENSURE(fl != NULL && by != NULL && gf != NULL && nn != NULL);
        nodes = strtod(nn + 7, NULL);
        ENSURE(strtod(fl + 24, NULL) == full);
        want = (double)(20 * sizeof(lce_real) + 32) +
               (31.0 * sizeof(lce_real) + 6.0 * sizeof(lce_coord)) * nodes /
                   48.0;
        ENSURE_NEAR(strtod(by + 24, NULL), want, 0.5);
        ENSURE_NEAR(strtod(gf + 14, NULL), rate * full / 1e9,
                    0.006 + 1e-3 * rate * full / 1e9);
        snprintf(args, sizeof args,
                 "bench %s/e2e_box.lcem steps=5 nematic=0 eta=0",
                 lce_test_tmp);
        ENSURE(cli(args) == 0);
        fl = strstr(out_text, "flops_per_element_step: ");
        ENSURE(fl != NULL && strtod(fl + 24, NULL) == 256.0);
        /* the relaxation on one step in 2: half its 158 + 64 flops, printed to 3 digits */
        snprintf(args, sizeof args, "bench %s/e2e_box.lcem steps=5 "
                 "relax_every=2", lce_test_tmp);
        ENSURE(cli(args) == 0);
        fl = strstr(out_text, "flops_per_element_step: ");
        ENSURE(fl != NULL && strtod(fl + 24, NULL) == PREC(548.0, 561.0));
        /* the reference kernels: no counts */
        snprintf(args, sizeof args, "bench %s/e2e_box.lcem steps=5 "
                 "reference_kernels=1", lce_test_tmp);
        ENSURE(cli(args) == 0);
        ENSURE(strstr(out_text, "flops_per_element_step") == NULL);
    }
    snprintf(args, sizeof args, "info %s/e2e_box.lcem", lce_test_tmp);
    ENSURE(cli(args) == 0);
    ENSURE(strstr(out_text, "48") != NULL);
    {
        /* the neighbour term's Frank tensor, as lce_frank_tensor gives it
         * for the box written (src/frank.c) */
        double M[3][3];
        char want[200];
        lce_frank_tensor(&e2e_mesh, M);
        snprintf(want, sizeof want, "neighbour term (frank_mode = area): "
                 "effective K / frank_K along x, y, z %.4f, %.4f, %.4f "
                 "(off-diagonal xy %.3g, xz %.3g, yz %.3g)\n", M[0][0],
                 M[1][1], M[2][2], M[0][1], M[0][2], M[1][2]);
        ENSURE(strstr(out_text, want) != NULL);
        ENSURE(M[0][0] > 0.3 && M[0][0] < 1.5);
    }
}

/* Without a director the homogeneous stretch is St Venant-Kirchhoff:
 * P = E_Y e (1 + O(e)) with Young's modulus E_Y = 9 B mu / (3 B + mu). */
/* At 90 degrees (S = 1) the path jumps at 35% strain from det F = 0.109
 * to the collapsed branch (det F ~ 1e-12): a '# ' line says so before the
 * row, phi is nan from there, stderr warns; exit 0 (a result). */
static void homog_collapse_said(void)
{
    const char *note, *row;
    double e, P, J;
    char phi[16];
    ENSURE(cli("homog angle=90 S=1 emax=0.36 de=0.01") == 0);
    note = strstr(out_text, "# strain 0.35: the path jumps to a collapsed "
                            "branch: det F = ");
    ENSURE(note != NULL);
    ENSURE(strstr(note, "(0.109 at strain 0.34)") != NULL);
    /* the first mention of it is the note */
    ENSURE(strstr(out_text, "collapsed") == strstr(note, "collapsed"));
    row = strchr(note, '\n') + 1;
    ENSURE(sscanf(row, "%lf %lf %15s %lf", &e, &P, phi, &J) == 4);
    ENSURE_NEAR(e, 0.35, 1e-9);
    ENSURE(strcmp(phi, "nan") == 0 && J <= 1e-6);
    row = strchr(row, '\n') + 1;   /* 0.36: still collapsed, no new note */
    ENSURE(sscanf(row, "%lf %lf %15s", &e, &P, phi) == 3);
    ENSURE(strcmp(phi, "nan") == 0);
    /* the row before: finite phi, J = 0.109 */
    ENSURE(strstr(out_text, "0.340000  ") != NULL);
    ENSURE(sscanf(strstr(out_text, "0.340000  "), "%lf %lf %15s %lf", &e, &P,
                  phi, &J) == 4);
    ENSURE(strcmp(phi, "nan") != 0);
    ENSURE_NEAR(J, 0.109, 0.001);
    ENSURE(strstr(err_text, "lce homog: warning: det F <= 0 (collapsed: det "
                            "F = ") == err_text);
    ENSURE(strstr(err_text, "at strain 0.35;") != NULL);
}

/* src/lce.1 (man(7)) keeps step with --help: every subcommand that `lce
 * --help` lists has its own .TP entry, and every option and key= token of
 * `lce --help` and of each `lce SUBCOMMAND --help` appears in the page. */
static void man_pages_match_help(void)
{
    static char man[32768];
    static const char *const sub[] = {"run", "info", "homog", "bench",
                                      "report", "stripes", "mode"};
    char missing[64], args[64], entry[48];
    const char *p;
    int k, listed = 0;
    ENSURE(lce_test_man_text("src/lce.1", man, sizeof man) > 1000);
    ENSURE(strstr(man, ".TH LCE 1") != NULL);
    ENSURE(cli("--help") == 0);
    /* the subcommands --help lists: lines "  lce NAME" */
    for (p = strstr(out_text, "\n  lce "); p != NULL;
         p = strstr(p + 1, "\n  lce ")) {
        char name[32];
        if (sscanf(p + 7, "%31[a-z]", name) != 1 ||
            strcmp(name, "") == 0)
            continue;
        snprintf(entry, sizeof entry, ".TP\n.B %s\n", name);
        if (strstr(man, entry) == NULL)
            fprintf(stderr, "  lce.1 lacks subcommand '%s'\n", name);
        ENSURE(strstr(man, entry) != NULL);
        listed++;
    }
    ENSURE(listed == 7);
    ENSURE(lce_test_man_covers(out_text, man, missing, sizeof missing) > 0);
    for (k = 0; k < 7; k++) {
        int c;
        snprintf(args, sizeof args, "%s --help", sub[k]);
        ENSURE(cli(args) == 0);
        c = lce_test_man_covers(out_text, man, missing, sizeof missing);
        if (c < 0)
            fprintf(stderr, "  lce.1 lacks '%s' of lce %s\n", missing,
                    args);
        ENSURE(c >= 0);
    }
    /* and the page is not satisfied by anything: a made-up option fails */
    ENSURE(lce_test_man_covers("use --no-such-option", man, missing,
                               sizeof missing) == -1);
    ENSURE(strcmp(missing, "--no-such-option") == 0);
}

static void homog_table(void)
{
    double B = 2.8e7, mu = 5.7e5, EY = 9 * B * mu / (3 * B + mu);
    double e, P, phi;
    const char *row;
    ENSURE(cli("homog nematic=0 emax=0.01 de=0.005") == 0);
    ENSURE(strstr(out_text, "# strain  eng_stress_Pa  phi_deg  J  lambda1  "
                            "lambda2  lambda3\n") != NULL);
    ENSURE(strstr(out_text, "collapsed") == NULL);
    row = strstr(out_text, "lambda3\n") + 8;
    ENSURE(sscanf(row, "%lf %lf %lf", &e, &P, &phi) == 3);
    ENSURE(e == 0);
    ENSURE_NEAR(P, 0, 1e-6 * EY);
    row = strchr(row, '\n') + 1;
    row = strchr(row, '\n') + 1;
    ENSURE(sscanf(row, "%lf %lf %lf", &e, &P, &phi) == 3);
    ENSURE_NEAR(e, 0.01, 1e-9);
    ENSURE_REL(P, EY * 0.01, 0.03);
    /* J = (1 + e) l2 l3 and the stretches, after phi */
    {
        double J, l1, l2, l3;
        ENSURE(sscanf(row, "%lf %lf %lf %lf %lf %lf %lf", &e, &P, &phi, &J,
                      &l1, &l2, &l3) == 7);
        ENSURE_NEAR(l1, 1.01, 1e-6);
        ENSURE_NEAR(J, l1 * l2 * l3, 2e-6);
        ENSURE(l2 < 1 && l3 < 1);
    }
    ENSURE(cli("homog emax=1 de=1e-5") == 2);   /* 100001 points */
    ENSURE(strstr(err_text, "LCE_HOMOG_MAX_POINTS") != NULL);
    ENSURE(cli("homog de=1e-300") == 2);
    ENSURE(strstr(err_text, "gives 5e+299 points") != NULL);
    /* the checks of lce run on the material, and no keys it ignores */
    ENSURE(cli("homog B=1e-300") == 2);
    ENSURE(strstr(err_text, "lce homog: bulk 1e-300 Pa against mu") ==
           err_text);
    ENSURE(cli("homog mesh=x.lcem") == 2);
    ENSURE(strstr(err_text, "key not used by lce homog") != NULL);
    ENSURE(cli("homog speed=0.1") == 2);
    ENSURE(cli("homog emax=0.1 emax=0.2") == 2);
    ENSURE(strstr(err_text, "duplicate key 'emax=0.2'") != NULL);
}

/* A missing mesh: the message says from which directory the path was
 * resolved and why (mesh = in a scene: the scene's directory; mesh= on
 * the command line: the current directory), and names the other place
 * when the file is there.  The tests run in the repository's root, where
 * Makefile is. */
static void mesh_path_said(void)
{
    char args[1400], dir[600], want[900];
    const char *p = scratch("mp_box.lcem", "not read: only its name counts");
    ENSURE(p != NULL);
    p = scratch("mp.scene", "load = film\nmesh = Makefile\n");
    ENSURE(p != NULL);
    snprintf(dir, sizeof dir, "%s/mp_out", lce_test_tmp);
    /* in the scene: relative to the scene's directory, not to the current
     * one (which has a Makefile) */
    snprintf(args, sizeof args, "run %s --quiet --out %s", p, dir);
    ENSURE(cli(args) == 3);
    snprintf(want, sizeof want, "lce run: %s/Makefile: cannot open (mesh = "
             "Makefile at %s:2 is relative to the scene's directory %s; the "
             "current directory has a file of that name)\n", lce_test_tmp, p,
             lce_test_tmp);
    ENSURE(strcmp(err_text, want) == 0);
    /* on the command line: relative to the current directory, not to the
     * scene's (which has mp_box.lcem) */
    snprintf(args, sizeof args, "run %s --quiet --out %s mesh=mp_box.lcem", p,
             dir);
    ENSURE(cli(args) == 3);
    snprintf(want, sizeof want, "lce run: mp_box.lcem: cannot open (mesh= on "
             "the command line is relative to the current directory; "
             "relative to the scene's directory it is %s/mp_box.lcem, which "
             "exists)\n", lce_test_tmp);
    ENSURE(strcmp(err_text, want) == 0);
    /* neither: where it looked, no other place named */
    snprintf(args, sizeof args, "run %s --quiet --out %s mesh=none.lcem", p,
             dir);
    ENSURE(cli(args) == 3);
    ENSURE(strcmp(err_text, "lce run: none.lcem: cannot open (mesh= on the "
                  "command line is relative to the current directory)\n") ==
           0);
    ENSURE(!file_exists(dir));
}

const lce_test_case lce_suite_scene[] = {
    {"parse_every_key", parse_every_key},
    {"defaults_match_model", defaults_match_model},
    {"alpha_beta_follow_mu", alpha_beta_follow_mu},
    {"error_unknown_key_line3", error_unknown_key_line3},
    {"error_bad_number_line5", error_bad_number_line5},
    {"error_duplicate_key", error_duplicate_key},
    {"error_out_of_range", error_out_of_range},
    {"error_missing_equals", error_missing_equals},
    {"error_overlong_line", error_overlong_line},
    {"error_list_too_long", error_list_too_long},
    {"error_nul_and_control", error_nul_and_control},
    {"read_file_and_override", read_file_and_override},
    {"readme_documents_every_key", readme_documents_every_key},
    {"committed_scenes_parse", committed_scenes_parse},
    {"rows_needed_count", rows_needed_count},
    {"tiny_samples_capacity", tiny_samples_capacity},
    {"prepare_dir_checks", prepare_dir_checks},
    {"check_dir_parent_appears", check_dir_parent_appears},
    {"cli_stdout_full", cli_stdout_full},
    {"cli_exit_codes", cli_exit_codes},
    {"cli_refuses_existing_output", cli_refuses_existing_output},
    {"run_end_to_end_tiny", run_end_to_end_tiny},
    {"run_unstable_tiny", run_unstable_tiny},
    {"run_partial_grip_tiny", run_partial_grip_tiny},
    {"run_refusals_tiny", run_refusals_tiny},
    {"mesh_path_said", mesh_path_said},
    {"run_warnings_tiny", run_warnings_tiny},
    {"bench_and_info_tiny", bench_and_info_tiny},
    {"homog_table", homog_table},
    {"man_pages_match_help", man_pages_match_help},
    {"homog_collapse_said", homog_collapse_said},
    {NULL, NULL}};
