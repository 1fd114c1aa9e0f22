/*
 * scene.c -- the scene-file parser: `key = value` lines into lce_scene,
 * with every value checked (end pointer, errno, finiteness, range) and every
 * error reported as "FILE:LINE: what".  The keys are one table (keys[]),
 * documented in meshes/scenes/README.md.
 */
#include "lce/scene.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* Kinds of value. */
enum {
    K_REAL,     /* double in a range */
    K_INT,      /* int in a range */
    K_ENUM,     /* one of a list of words, stored as int index */
    K_STRING,   /* text (title, out) */
    K_MESH,     /* path resolved against the scene directory */
    K_LIST      /* comma list of doubles in a range, sorted */
};

/* Range flags. */
#define LO_OPEN 1   /* lower bound exclusive */
#define HI_OPEN 2   /* upper bound exclusive */
#define NO_HI 4     /* no upper bound (any finite value) */

typedef struct key_def {
    const char *name;
    int kind;
    size_t off;                 /* offset of the value in lce_scene */
    double lo, hi;              /* range (K_REAL, K_INT, K_LIST) */
    int flags;                  /* LO_OPEN | HI_OPEN | NO_HI */
    const char *words;          /* K_ENUM: words separated by '|' */
    size_t cap;                 /* K_STRING/K_MESH: buffer size */
    size_t count_off;           /* K_LIST: offset of the int count */
} key_def;

#define P(f) offsetof(lce_scene, p.f)
#define S(f) offsetof(lce_scene, f)
#define REAL(n, f, lo, hi, fl) {n, K_REAL, P(f), lo, hi, fl, NULL, 0, 0}
#define INT(n, f, lo, hi) {n, K_INT, P(f), lo, hi, 0, NULL, 0, 0}
#define ENUM(n, off, w) {n, K_ENUM, off, 0, 0, 0, w, 0, 0}

/* The keys.  Ranges are physical sanity (positive moduli, S in (0, 1],
 * angle in [0, 180]), not tuning advice; meshes/scenes/README.md says the
 * same in words. */
static const key_def keys[] = {
    REAL("mu", mu, 0, 0, LO_OPEN | NO_HI),
    REAL("bulk", bulk, 0, 0, LO_OPEN | NO_HI),
    ENUM("vol_mode", P(vol_mode), "svk|j"),
    ENUM("element", P(element), "plain|anp|anpf"),
    REAL("rho", rho, 0, 0, LO_OPEN | NO_HI),
    REAL("mass_scale", mass_scale, 0, 0, LO_OPEN | NO_HI),
    REAL("S", S, 0, 1, LO_OPEN),
    REAL("alpha", alpha, 0, 0, NO_HI),
    REAL("beta", beta, 0, 0, NO_HI),
    ENUM("frank_mode", P(frank_mode), "off|area|pair|calibrated"),
    REAL("frank_K", frank_K, 0, 0, NO_HI),
    REAL("gamma_pair", gamma_pair, 0, 0, NO_HI),
    INT("nematic", nematic, 0, 1),
    REAL("angle_deg", angle_deg, 0, 180, 0),
    INT("relax_sweeps", relax_sweeps, 1, 100000),
    REAL("relax_tol", relax_tol, 0, 0, LO_OPEN | NO_HI),
    INT("relax_every", relax_every, 1, 1000000),
    REAL("eta", eta, 0, 0, NO_HI),
    ENUM("load", P(load), "none|film|disk"),
    REAL("speed", speed, 0, 0, LO_OPEN | NO_HI),
    REAL("strain_end", strain_end, 0, 10, LO_OPEN),
    REAL("clamp_depth", clamp_depth, 0, 0, NO_HI),
    REAL("ramp_strain", ramp_strain, 0, 1, 0),
    INT("roller", roller, 0, 1),
    ENUM("relax_order", P(relax_order), "consistent|paper"),
    INT("reference_kernels", reference_kernels, 0, 1),
    REAL("dt", dt, 0, 1, 0),
    REAL("cfl_fraction", cfl_fraction, 0, 100, LO_OPEN),
    INT("allow_unstable", allow_unstable, 0, 1),
    REAL("energy_guard", energy_guard, 0, 0, LO_OPEN | NO_HI),
    INT("threads", threads, 1, LCE_MAX_THREADS),
    INT("dt_cutbacks", dt_cutbacks, 0, 30),
    INT("svk_pass_inverted", svk_pass_inverted, 0, 1),
    ENUM("solver", P(solver), "dynamic|fire|lbfgs"),
    REAL("qs_strain_step", qs_strain_step, 0, 0.1, LO_OPEN),
    REAL("qs_tol", qs_tol, 0, 0, LO_OPEN | NO_HI),
    INT("qs_max_iter", qs_max_iter, 1, 100000000),
    REAL("lbfgs_tangent", lbfgs_tangent, 0, 1e6, 0),
    ENUM("qs_branch", P(qs_branch), "none|mode"),
    INT("qs_branch_iters", qs_branch_iters, 1, 100000),
    REAL("qs_branch_from", qs_branch_from, 0, 10, 0),
    {"mesh", K_MESH, S(mesh), 0, 0, 0, NULL, LCE_SCENE_PATH, 0},
    {"title", K_STRING, S(title), 0, 0, 0, NULL, LCE_SCENE_TITLE, 0},
    {"out", K_STRING, S(out), 0, 0, 0, NULL, LCE_SCENE_PATH, 0},
    {"sample_every", K_REAL, S(sample_every), 0, 1, LO_OPEN, NULL, 0, 0},
    {"images_at", K_LIST, S(images_at), 0, 10, 0, NULL, 0, S(n_images)},
    {"vtk_at", K_LIST, S(vtk_at), 0, 10, 0, NULL, 0, S(n_vtk)},
    {"png_width", K_INT, S(png_width), 16, 2048, 0, NULL, 0, 0},
    {"movie_frames", K_INT, S(movie_frames), 0, 1000, 0, NULL, 0, 0},
    {"vtk_every", K_REAL, S(vtk_every), 0, 1, 0, NULL, 0, 0},
    {"perturb_amp", K_REAL, S(perturb_amp), 0, 0, NO_HI, NULL, 0, 0},
    {"perturb_seed", K_INT, S(perturb_seed), 0, 2147483647.0, 0, NULL, 0, 0},
    ENUM("progress", S(progress), "auto|on|off"),
};

#define N_KEYS ((int)(sizeof keys / sizeof keys[0]))

/* C99 has no static_assert: a negative array size fails the build. */
typedef char lce_scene_key_table_fits[N_KEYS <= LCE_SCENE_MAX_KEYS ? 1 : -1];

int lce_scene_key_count(void) { return N_KEYS; }

const char *lce_scene_key_name(int i)
{
    return (i >= 0 && i < N_KEYS) ? keys[i].name : NULL;
}

static int key_find(const char *name)
{
    int i;
    for (i = 0; i < N_KEYS; i++)
        if (strcmp(keys[i].name, name) == 0)
            return i;
    return -1;
}

int lce_scene_is_set(const lce_scene *s, const char *key)
{
    int k = key_find(key);
    return k >= 0 && s->set_by[k] != LCE_SET_DEFAULT;
}

void lce_scene_default(lce_scene *s)
{
    memset(s, 0, sizeof *s);
    lce_params_default(&s->p);
    s->sample_every = 0.0025;
    s->png_width = 600;
    s->progress = LCE_PROGRESS_AUTO;
}

/* --- value parsing --- */

static int is_space(int c) { return c == ' ' || c == '\t'; }

/* Copies src[0..n) into dst (capacity cap) with blanks trimmed at both
 * ends; returns 0, or -1 if it does not fit. */
static int copy_trim(char *dst, size_t cap, const char *src, size_t n)
{
    while (n > 0 && is_space((unsigned char)src[0])) {
        src++;
        n--;
    }
    while (n > 0 && is_space((unsigned char)src[n - 1]))
        n--;
    if (n + 1 > cap)
        return -1;
    memcpy(dst, src, n);
    dst[n] = '\0';
    return 0;
}

/* Parses a whole string as a finite double. */
static int parse_real(const char *v, double *out)
{
    char *end;
    double x;
    if (v[0] == '\0' || strpbrk(v, "xX") != NULL)
        return -1;   /* (strtod reads C99 hex floats: decimal only here) */
    errno = 0;
    x = strtod(v, &end);
    if (end == v || *end != '\0' || errno != 0 || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

/* Parses a whole string as a decimal integer within long range. */
static int parse_long(const char *v, long *out)
{
    char *end;
    long x;
    if (v[0] == '\0')
        return -1;
    errno = 0;
    x = strtol(v, &end, 10);
    if (end == v || *end != '\0' || errno != 0)
        return -1;
    *out = x;
    return 0;
}

/* Writes the range of k as text, e.g. "(0, 1]" or "> 0". */
static void range_text(const key_def *k, char *buf, size_t cap)
{
    if (k->flags & NO_HI)
        snprintf(buf, cap, "%s %g", (k->flags & LO_OPEN) ? ">" : ">=",
                 k->lo);
    else
        snprintf(buf, cap, "%c%g, %g%c", (k->flags & LO_OPEN) ? '(' : '[',
                 k->lo, k->hi, (k->flags & HI_OPEN) ? ')' : ']');
}

static int in_range(const key_def *k, double x)
{
    if ((k->flags & LO_OPEN) ? !(x > k->lo) : !(x >= k->lo))
        return 0;
    if (k->flags & NO_HI)
        return 1;
    return (k->flags & HI_OPEN) ? x < k->hi : x <= k->hi;
}

static int range_error(const key_def *k, const char *where, const char *v,
                       lce_diag *d)
{
    char r[64];
    range_text(k, r, sizeof r);
    return lce_diag_set(d, LCE_ERR_RANGE,
                        "%s: value %s for key '%s' out of range (must be %s)",
                        where, v, k->name, r);
}

/* Sorts x[0..n) ascending and drops repeats; returns the new count. */
static int sort_unique(double *x, int n)
{
    int i, j, m;
    for (i = 1; i < n; i++) {
        double t = x[i];
        for (j = i; j > 0 && x[j - 1] > t; j--)
            x[j] = x[j - 1];
        x[j] = t;
    }
    for (i = 0, m = 0; i < n; i++)
        if (m == 0 || x[i] != x[m - 1])
            x[m++] = x[i];
    return m;
}

static int set_list(lce_scene *s, const key_def *k, const char *v,
                    const char *where, lce_diag *d)
{
    double *x = (double *)((char *)s + k->off);
    int *count = (int *)((char *)s + k->count_off);
    int n = 0;
    const char *p = v;
    if (strcmp(v, "none") == 0) {
        *count = 0;
        return LCE_OK;
    }
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma != NULL ? (size_t)(comma - p) : strlen(p);
        char item[64];
        double val;
        if (n == LCE_SCENE_MAX_LIST)
            return lce_diag_set(d, LCE_ERR_CAPACITY,
                                "%s: list for key '%s' has more than %d "
                                "entries (LCE_SCENE_MAX_LIST)",
                                where, k->name, LCE_SCENE_MAX_LIST);
        if (copy_trim(item, sizeof item, p, len) != 0 ||
            parse_real(item, &val) != 0)
            return lce_diag_set(d, LCE_ERR_PARSE,
                                "%s: bad number '%.*s' in list for key '%s'",
                                where, (int)(len > 40 ? 40 : len), p,
                                k->name);
        if (!in_range(k, val))
            return range_error(k, where, item, d);
        x[n++] = val;
        if (comma == NULL)
            break;
        p = comma + 1;
    }
    *count = sort_unique(x, n);
    /* strains name output files with %g (polariser_e0.001.png): two
     * entries that print the same would write one file twice */
    for (n = 1; n < *count; n++) {
        char a[32], b[32];
        snprintf(a, sizeof a, "%g", x[n - 1]);
        snprintf(b, sizeof b, "%g", x[n]);
        if (strcmp(a, b) == 0)
            return lce_diag_set(d, LCE_ERR_PARSE, "%s: list for key '%s': "
                                "%.15g and %.15g are the same to 6 digits "
                                "(%s), which name output files", where,
                                k->name, x[n - 1], x[n], a);
    }
    return LCE_OK;
}

/* Joins dir and path (unless path is absolute or dir empty) into dst. */
static int set_mesh(lce_scene *s, const key_def *k, const char *v,
                    const char *where, const char *dir, lce_diag *d)
{
    int n;
    if (v[0] == '/' || dir == NULL || dir[0] == '\0')
        n = snprintf(s->mesh, sizeof s->mesh, "%s", v);
    else
        n = snprintf(s->mesh, sizeof s->mesh, "%s/%s", dir, v);
    if (n < 0 || (size_t)n >= sizeof s->mesh)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "%s: path for key '%s' longer than %d bytes",
                            where, k->name, LCE_SCENE_PATH - 1);
    return LCE_OK;
}

/* key for a message: bytes outside printable ASCII as \xHH (a second
 * byte-order mark, U+00A0 in place of a space: invisible otherwise); at
 * most 60 bytes of key. */
static const char *shown(char *b, size_t n, const char *key)
{
    size_t o = 0, i;
    for (i = 0; key[i] != '\0' && i < 60 && o + 5 < n; i++) {
        unsigned char c = (unsigned char)key[i];
        if (c >= 0x20 && c < 0x7F)
            b[o++] = (char)c;
        else
            o += (size_t)snprintf(b + o, n - o, "\\x%02X", c);
    }
    b[o] = '\0';
    return b;
}

int lce_scene_set(lce_scene *s, const char *key, const char *value,
                  const char *where, int source, const char *dir,
                  lce_diag *d)
{
    int ki = key_find(key);
    const key_def *k;
    char *base = (char *)s;
    if (ki < 0) {
        char b[256];
        return lce_diag_set(d, LCE_ERR_PARSE, "%s: unknown key '%s'", where,
                            shown(b, sizeof b, key));
    }
    k = &keys[ki];
    if (s->set_by[ki] == source) {
        if (source == LCE_SET_FILE)
            return lce_diag_set(d, LCE_ERR_PARSE,
                                "%s: duplicate key '%s' (first set at line "
                                "%d)", where, key, s->set_line[ki]);
        return lce_diag_set(d, LCE_ERR_PARSE, "%s: duplicate key '%s'",
                            where, key);
    }
    if (value[0] == '\0' && k->kind != K_STRING)
        return lce_diag_set(d, LCE_ERR_PARSE, "%s: missing value for key "
                            "'%s'", where, key);
    switch (k->kind) {
    case K_REAL: {
        double x;
        if (parse_real(value, &x) != 0)
            return lce_diag_set(d, LCE_ERR_PARSE,
                                "%s: bad number '%s' for key '%s'", where,
                                value, key);
        if (!in_range(k, x))
            return range_error(k, where, value, d);
        *(double *)(base + k->off) = x;
        break;
    }
    case K_INT: {
        long x;
        if (parse_long(value, &x) != 0)
            return lce_diag_set(d, LCE_ERR_PARSE,
                                "%s: bad integer '%s' for key '%s'", where,
                                value, key);
        if (!in_range(k, (double)x))
            return range_error(k, where, value, d);
        *(int *)(base + k->off) = (int)x;
        break;
    }
    case K_ENUM: {
        const char *w = k->words;
        int idx = 0;
        size_t vl = strlen(value);
        for (;;) {
            const char *bar = strchr(w, '|');
            size_t wl = bar != NULL ? (size_t)(bar - w) : strlen(w);
            if (wl == vl && strncmp(w, value, vl) == 0)
                break;
            if (bar == NULL)
                return lce_diag_set(d, LCE_ERR_PARSE,
                                    "%s: bad value '%s' for key '%s' "
                                    "(one of: %s)", where, value, key,
                                    k->words);
            w = bar + 1;
            idx++;
        }
        *(int *)(base + k->off) = idx;
        break;
    }
    case K_STRING: {
        if (strlen(value) + 1 > k->cap)
            return lce_diag_set(d, LCE_ERR_CAPACITY,
                                "%s: value for key '%s' longer than %d "
                                "bytes (UTF-8: a character may take up to "
                                "4)", where, key, (int)k->cap - 1);
        memcpy(base + k->off, value, strlen(value) + 1);
        break;
    }
    case K_MESH: {
        int rc = set_mesh(s, k, value, where, dir, d);
        if (rc != LCE_OK)
            return rc;
        break;
    }
    default: {
        int rc = set_list(s, k, value, where, d);
        if (rc != LCE_OK)
            return rc;
        break;
    }
    }
    s->set_by[ki] = (unsigned char)source;
    return LCE_OK;
}

/* --- lines --- */

/* A source of characters: a file or a NUL-terminated string. */
typedef struct src {
    FILE *f;
    const char *s;
} src;

static int src_getc(src *r)
{
    if (r->f != NULL)
        return getc(r->f);
    if (*r->s == '\0')
        return EOF;
    return (unsigned char)*r->s++;
}

/* Reads one line (without its newline, a trailing '\r' removed) into buf
 * of LCE_SCENE_MAX_LINE + 1 bytes.  Returns 1 for a line, 0 at the end,
 * or a negative code with d set. */
static int read_line(src *r, char *buf, const char *name, int line,
                     lce_diag *d)
{
    int n = 0, c;
    for (;;) {
        c = src_getc(r);
        if (c == EOF) {
            if (r->f != NULL && ferror(r->f))
                return lce_diag_set(d, LCE_ERR_IO, "%s:%d: read error (not "
                                    "a regular file, or the device failed)",
                                    name, line);
            if (n == 0)
                return 0;
            break;
        }
        if (c == '\n')
            break;
        if (c == '\0')
            return lce_diag_set(d, LCE_ERR_PARSE, "%s:%d: NUL byte (not a "
                                "text file?)", name, line);
        if (n == LCE_SCENE_MAX_LINE)
            return lce_diag_set(d, LCE_ERR_CAPACITY,
                                "%s:%d: line longer than %d bytes "
                                "(LCE_SCENE_MAX_LINE)", name, line,
                                LCE_SCENE_MAX_LINE);
        buf[n++] = (char)c;
    }
    if (n > 0 && buf[n - 1] == '\r')
        n--;
    buf[n] = '\0';
    return 1;
}

/* Length of the UTF-8 sequence at t (1..4), or 0 if it is not one that
 * XML and a text reader accept (RFC 3629): a stray continuation byte, a
 * missing continuation, an overlong form, a surrogate (U+D800..DFFF), a
 * code point above U+10FFFF, a C1 control (U+0080..009F) or one of the
 * noncharacters U+FFFE, U+FFFF. */
static int utf8_len(const unsigned char *t)
{
    int n, i;
    unsigned lo = 0x80, hi = 0xBF;  /* range of the second byte */
    if (t[0] < 0x80)
        return 1;
    if (t[0] >= 0xC2 && t[0] <= 0xDF) {
        n = 2;
        if (t[0] == 0xC2)
            lo = 0xA0;              /* C1 controls */
    } else if (t[0] >= 0xE0 && t[0] <= 0xEF) {
        n = 3;
        if (t[0] == 0xE0)
            lo = 0xA0;              /* overlong */
        if (t[0] == 0xED)
            hi = 0x9F;              /* surrogates */
    } else if (t[0] >= 0xF0 && t[0] <= 0xF4) {
        n = 4;
        if (t[0] == 0xF0)
            lo = 0x90;              /* overlong */
        if (t[0] == 0xF4)
            hi = 0x8F;              /* above U+10FFFF */
    } else {
        return 0;
    }
    if (t[1] < lo || t[1] > hi)
        return 0;
    for (i = 2; i < n; i++)
        if (t[i] < 0x80 || t[i] > 0xBF)
            return 0;
    if (n == 3 && t[0] == 0xEF && t[1] == 0xBF && t[2] >= 0xBE)
        return 0;                   /* U+FFFE, U+FFFF */
    return n;
}

/* The text rules of a scene line or a command-line key=value (everything
 * a value can hold ends up in summary.txt, the SVG title, the CSV
 * header): no control characters but tab, valid UTF-8; and, on the
 * command line, no '#' (in a file it starts a comment, so no value has
 * one). */
static int text_check(const char *t, const char *where, int cli,
                      lce_diag *d)
{
    const unsigned char *u = (const unsigned char *)t;
    size_t i = 0;
    while (u[i] != '\0') {
        int n;
        if ((u[i] < 32 && u[i] != '\t') || u[i] == 0x7F)
            return lce_diag_set(d, LCE_ERR_PARSE, "%s: control character "
                                "0x%02x", where, u[i]);
        if (cli && u[i] == '#')
            return lce_diag_set(d, LCE_ERR_PARSE, "%s: '#' in a value (it "
                                "starts a comment in a scene file, so no "
                                "value has one)", where);
        n = utf8_len(u + i);
        if (n == 0)
            return lce_diag_set(d, LCE_ERR_PARSE, "%s: byte 0x%02x at "
                                "column %d is not UTF-8 text", where, u[i],
                                (int)i + 1);
        i += (size_t)n;
    }
    return LCE_OK;
}

/* Parses one line; where is "NAME:LINE". */
static int parse_line(lce_scene *s, char *line, const char *where,
                      int line_no, const char *dir, lce_diag *d)
{
    char key[64], value[LCE_SCENE_MAX_LINE + 1];
    char *hash = strchr(line, '#');
    char *eq;
    size_t i, n;
    int rc, ki;
    /* a UTF-8 byte-order mark some editors write is skipped */
    if (line_no == 1 && (unsigned char)line[0] == 0xEF &&
        (unsigned char)line[1] == 0xBB && (unsigned char)line[2] == 0xBF) {
        line += 3;
        hash = strchr(line, '#');
    }
    if (hash != NULL)
        *hash = '\0';
    n = strlen(line);
    rc = text_check(line, where, 0, d);
    if (rc != LCE_OK)
        return rc;
    for (i = 0; i < n && is_space((unsigned char)line[i]); i++)
        ;
    if (i == n)
        return LCE_OK;  /* blank or comment */
    eq = strchr(line, '=');
    if (eq == NULL)
        return lce_diag_set(d, LCE_ERR_PARSE, "%s: expected 'key = value', "
                            "no '=' in '%.60s'", where, line + i);
    if (copy_trim(key, sizeof key, line, (size_t)(eq - line)) != 0)
        return lce_diag_set(d, LCE_ERR_PARSE, "%s: unknown key '%.60s'",
                            where, line + i);
    if (key[0] == '\0')
        return lce_diag_set(d, LCE_ERR_PARSE, "%s: missing key before '='",
                            where);
    (void)copy_trim(value, sizeof value, eq + 1, strlen(eq + 1));
    rc = lce_scene_set(s, key, value, where, LCE_SET_FILE, dir, d);
    if (rc != LCE_OK)
        return rc;
    ki = key_find(key);
    s->set_line[ki] = line_no;
    return LCE_OK;
}

static int parse_src(lce_scene *s, src *r, const char *name,
                     const char *dir, lce_diag *d)
{
    char buf[LCE_SCENE_MAX_LINE + 1];
    char where[LCE_SCENE_PATH + 16];
    int line;
    /* Bounded: a line per iteration and at most INT_MAX / 2 lines. */
    for (line = 1; line < 1 << 30; line++) {
        int rc = read_line(r, buf, name, line, d);
        if (rc < 0)
            return rc;
        if (rc == 0)
            return LCE_OK;
        snprintf(where, sizeof where, "%s:%d", name, line);
        rc = parse_line(s, buf, where, line, dir, d);
        if (rc != LCE_OK)
            return rc;
    }
    return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: too many lines", name);
}

int lce_scene_parse(lce_scene *s, const char *text, const char *name,
                    const char *dir, lce_diag *d)
{
    src r;
    r.f = NULL;
    r.s = text;
    return parse_src(s, &r, name, dir, d);
}

/* Directory part of path ("" if none) into dir. */
static void dir_of(const char *path, char *dir, size_t cap)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash != NULL ? (size_t)(slash - path) : 0;
    if (slash == path)
        n = 1;   /* "/x.scene": the root */
    if (n + 1 > cap)
        n = cap - 1;
    memcpy(dir, path, n);
    dir[n] = '\0';
}

/* Basename of path without a ".scene" suffix into name. */
static void name_of(const char *path, char *name, size_t cap)
{
    const char *slash = strrchr(path, '/');
    const char *b = slash != NULL ? slash + 1 : path;
    size_t n = strlen(b);
    if (n > 6 && strcmp(b + n - 6, ".scene") == 0)
        n -= 6;
    if (n + 1 > cap)
        n = cap - 1;
    memcpy(name, b, n);
    name[n] = '\0';
}

int lce_scene_read(lce_scene *s, const char *path, lce_diag *d)
{
    char dir[LCE_SCENE_PATH];
    src r;
    int rc;
    if (strlen(path) + 1 > sizeof s->path)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: scene path longer than "
                            "%d bytes", path, LCE_SCENE_PATH - 1);
    r.f = fopen(path, "rb");
    r.s = NULL;
    if (r.f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open scene file",
                            path);
    memcpy(s->path, path, strlen(path) + 1);
    name_of(path, s->name, sizeof s->name);
    dir_of(path, dir, sizeof dir);
    rc = parse_src(s, &r, path, dir, d);
    fclose(r.f);
    return rc;
}

int lce_scene_override(lce_scene *s, const char *arg, lce_diag *d)
{
    char key[64], value[LCE_SCENE_MAX_LINE + 1];
    const char *eq = strchr(arg, '=');
    int rc = text_check(arg, "command line", 1, d);
    if (rc != LCE_OK)
        return rc;
    if (eq == NULL)
        return lce_diag_set(d, LCE_ERR_USAGE, "command line: expected "
                            "key=value, got '%.60s'", arg);
    if (copy_trim(key, sizeof key, arg, (size_t)(eq - arg)) != 0)
        return lce_diag_set(d, LCE_ERR_PARSE, "command line: unknown key "
                            "'%.60s'", arg);
    if (copy_trim(value, sizeof value, eq + 1, strlen(eq + 1)) != 0)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "command line: value of "
                            "'%s' longer than %d characters (LCE_SCENE_MAX_"
                            "LINE)", key, LCE_SCENE_MAX_LINE);
    /* Command-line paths are relative to the current directory. */
    return lce_scene_set(s, key, value, "command line", LCE_SET_CLI, "", d);
}

int lce_scene_finish(lce_scene *s, lce_diag *d)
{
    /* The paper gives alpha = mu and beta = 0.3 mu: keep those relations
     * for a changed mu unless the scene sets alpha or beta itself. */
    if (!lce_scene_is_set(s, "alpha"))
        s->p.alpha = s->p.mu;
    if (!lce_scene_is_set(s, "beta"))
        s->p.beta = 0.3 * s->p.mu;
    /* through det F = 0 only SVK's energy (a function of C) is defined;
     * the J term's C^-1 is not */
    if (s->p.svk_pass_inverted && s->p.vol_mode != LCE_VOL_SVK)
        return lce_diag_set(d, LCE_ERR_RANGE, "svk_pass_inverted = 1 needs "
                            "vol_mode = svk (the J-based volume term is not "
                            "defined through det F = 0)");
    if (s->name[0] == '\0')
        memcpy(s->name, "scene", 6);
    if (s->title[0] == '\0') {
        size_t n = strlen(s->name);
        if (n + 1 > sizeof s->title)
            n = sizeof s->title - 1;   /* a long name makes a cut title */
        memcpy(s->title, s->name, n);
        s->title[n] = '\0';
    }
    return LCE_OK;
}
