/*
 * checkpoint.c -- checkpoint and restart of a world (and of the run
 * driver's series).  The format is specified in include/lce/checkpoint.h.
 *
 * Like the mesh reader (src/mesh_io.c) the file is hostile: every field is
 * decoded byte by byte from little-endian, counts are checked against the
 * build's capacities and against the world before any array is read, the
 * whole file is checksummed in a first pass that changes nothing, and only
 * a second pass stores the state.  Both passes stream through one fixed
 * 64 KiB buffer; nothing is allocated.
 */
#include "lce/checkpoint.h"
#include "lce/branch.h"
#include "lce/output.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define HEADER_BYTES 64
#define NO_RUN 0xFFFFFFFFu
#define N_SCALARS 14     /* 8 f64 + 6 i64 world scalars */
#define BRANCH_SCALARS 6 /* qs_branch's 3 i64 counters + 3 f64 strains */
#define OBS_FIELDS 15    /* step, 13 f64, relax_sweeps */
/* A row of the run section: the series row and its analysis.csv values. */
#define ROW_FIELDS (OBS_FIELDS + LCE_ANALYSIS_VALUES)
#define RUN_SCALARS 6    /* 4 f64 + 2 i64 */
/* Largest step count (and count of unconverged relaxations) a checkpoint
 * may hold: far above any run (2^62 steps of 1e-9 s is ~150 years), far
 * enough below INT64_MAX that stepping on cannot overflow the counters
 * (w->step++ in sim.c and quasistatic.c, relax_unconverged++). */
#define MAX_STEP ((int64_t)1 << 62)

static const unsigned char magic[8] = {'L', 'C', 'E', 'C', 'K', 'P', 'T', 0};

/* --- the parameters, field by field --- */

typedef struct field {
    const char *name;
    size_t off;
    char kind;   /* 'd' double, 'i' int */
} field;

#define FD(f) {#f, offsetof(lce_params, f), 'd'}
#define FI(f) {#f, offsetof(lce_params, f), 'i'}
static const field params[] = {
    FD(mu), FD(bulk), FI(vol_mode), FD(rho), FD(mass_scale), FD(S),
    FD(alpha), FD(beta), FI(frank_mode), FD(frank_K), FD(gamma_pair),
    FI(nematic), FD(angle_deg), FI(relax_sweeps), FD(relax_tol),
    FI(relax_every), FI(relax_order), FI(reference_kernels), FD(eta),
    FI(load), FD(speed), FD(strain_end), FD(clamp_depth), FD(ramp_strain),
    FD(stress_rate), FI(roller), FD(dt), FD(cfl_fraction), FI(allow_unstable),
    FD(energy_guard), FI(threads), FI(dt_cutbacks), FI(solver),
    FD(qs_strain_step), FD(qs_tol), FI(qs_max_iter), FI(element),
    FI(svk_pass_inverted), FD(lbfgs_tangent), FI(qs_branch),
    FI(qs_branch_iters), FD(qs_branch_from)};
#define N_PARAMS ((int)(sizeof params / sizeof params[0]))

int lce_checkpoint_param_count(void) { return N_PARAMS; }

const char *lce_checkpoint_param_name(int i)
{
    return (i >= 0 && i < N_PARAMS) ? params[i].name : NULL;
}

/* The 8-byte code of parameter i of p. */
static uint64_t param_code(const lce_params *p, int i)
{
    const char *b = (const char *)p + params[i].off;
    uint64_t u;
    if (params[i].kind == 'd') {
        double x;
        memcpy(&x, b, sizeof x);
        memcpy(&u, &x, sizeof u);
    } else {
        int v;
        memcpy(&v, b, sizeof v);
        u = (uint64_t)(int64_t)v;
    }
    return u;
}

/* --- little-endian bytes --- */

static void put_u32(unsigned char *p, uint32_t v)
{
    int k;
    for (k = 0; k < 4; k++)
        p[k] = (unsigned char)((v >> (8 * k)) & 0xFFu);
}

static void put_u64(unsigned char *p, uint64_t v)
{
    int k;
    for (k = 0; k < 8; k++)
        p[k] = (unsigned char)((v >> (8 * k)) & 0xFFu);
}

static uint32_t get_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static uint64_t get_u64(const unsigned char *p)
{
    uint64_t v = 0;
    int k;
    for (k = 7; k >= 0; k--)
        v = (v << 8) | p[k];
    return v;
}

static uint64_t f64_bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static double bits_f64(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* --- the mesh fingerprint --- */

uint32_t lce_checkpoint_mesh_crc(const lce_mesh *m)
{
    unsigned char b[64];
    uint32_t crc = 0;
    int32_t i;
    int k;
    put_u32(b, (uint32_t)m->n_nodes);
    put_u32(b + 4, (uint32_t)m->n_tets);
    crc = lce_crc32(crc, b, 8);
    for (i = 0; i < m->n_nodes; i++) {
        put_u64(b, f64_bits(m->x[i]));
        put_u64(b + 8, f64_bits(m->y[i]));
        put_u64(b + 16, f64_bits(m->z[i]));
        put_u32(b + 24, m->node_tags[i]);
        crc = lce_crc32(crc, b, 28);
    }
    for (i = 0; i < m->n_tets; i++) {
        for (k = 0; k < 4; k++)
            put_u32(b + 4 * k, (uint32_t)m->tet[i][k]);
        put_u32(b + 16, (uint32_t)m->tet_group[i]);
        crc = lce_crc32(crc, b, 20);
    }
    return crc;
}

/* Nodes of the branch check's warm mode a checkpoint of w carries: all of
 * w's when qs_branch is on and the last check was on a world of its size,
 * else 0. */
static uint32_t mode_nodes(const lce_world *w)
{
    return w->p.qs_branch && lce_branch_mode_nodes() == w->n_nodes
               ? (uint32_t)w->n_nodes
               : 0u;
}

size_t lce_checkpoint_size(const lce_world *w, int n_rows)
{
    size_t s = HEADER_BYTES + 8u * (size_t)N_PARAMS + 8u * N_SCALARS +
               72u * (size_t)w->n_nodes + 24u * (size_t)w->n_tets +
               8u * BRANCH_SCALARS + 24u * (size_t)mode_nodes(w) + 4u;
    if (n_rows >= 0)
        s += 8u * RUN_SCALARS + 8u * ROW_FIELDS * (size_t)n_rows;
    return s;
}

/* --- writing: a sink streaming through a fixed buffer --- */

typedef struct sink {
    FILE *f;                 /* file, or NULL for memory */
    unsigned char *mem;      /* memory target */
    size_t cap, n;           /* memory capacity; bytes written so far */
    unsigned char buf[65536];
    size_t used;
    uint32_t crc;
    int err;
} sink;

static sink s_sink;

static void sink_flush(sink *k)
{
    if (k->used == 0 || k->err)
        return;
    if (k->f != NULL) {
        if (fwrite(k->buf, 1, k->used, k->f) != k->used)
            k->err = 1;
    } else if (k->n + k->used > k->cap) {
        k->err = 1;
    } else {
        memcpy(k->mem + k->n, k->buf, k->used);
    }
    k->n += k->used;
    k->used = 0;
}

static void sink_put(sink *k, const unsigned char *p, size_t n)
{
    k->crc = lce_crc32(k->crc, p, n);
    while (n > 0) {
        size_t c = sizeof k->buf - k->used;
        if (c > n)
            c = n;
        memcpy(k->buf + k->used, p, c);
        k->used += c;
        p += c;
        n -= c;
        if (k->used == sizeof k->buf)
            sink_flush(k);
    }
}

static void sink_u64(sink *k, uint64_t v)
{
    unsigned char b[8];
    put_u64(b, v);
    sink_put(k, b, 8);
}

static void sink_f64(sink *k, double x) { sink_u64(k, f64_bits(x)); }

static void sink_i64(sink *k, int64_t v) { sink_u64(k, (uint64_t)v); }

static void sink_reals(sink *k, const lce_real *a, int32_t n)
{
    int32_t i;
    for (i = 0; i < n; i++)
        sink_f64(k, (double)a[i]);
}

/* Positions are lce_coord, which may differ from lce_real. */
static void sink_coords(sink *k, const lce_coord *a, int32_t n)
{
    int32_t i;
    for (i = 0; i < n; i++)
        sink_f64(k, (double)a[i]);
}

static void encode_obs(sink *k, const lce_obs *o)
{
    sink_i64(k, o->step);
    sink_f64(k, o->t);
    sink_f64(k, o->strain);
    sink_f64(k, o->stress);
    sink_f64(k, o->sin2phi);
    sink_f64(k, o->e_elastic);
    sink_f64(k, o->e_nematic);
    sink_f64(k, o->e_frank);
    sink_f64(k, o->e_kinetic);
    sink_f64(k, o->w_clamp);
    sink_f64(k, o->w_diss);
    sink_f64(k, o->w_relax);
    sink_f64(k, o->min_detF);
    sink_f64(k, o->max_speed);
    sink_i64(k, o->relax_sweeps);
}

/* Encodes everything (the final CRC included) into k. */
static void encode(sink *k, const lce_world *w, const lce_run_result *r,
                   const lce_ckpt_cursor *c)
{
    unsigned char h[HEADER_BYTES], b[4];
    int i, run = r != NULL && c != NULL;
    const int n_mode = 3 * (int)mode_nodes(w);
    memset(h, 0, sizeof h);
    memcpy(h, magic, 8);
    put_u32(h + 8, LCE_CKPT_VERSION);
    put_u32(h + 12, HEADER_BYTES);
    put_u32(h + 16, (uint32_t)w->n_nodes);
    put_u32(h + 20, (uint32_t)w->n_tets);
    put_u32(h + 24, (uint32_t)sizeof(lce_real));
    put_u32(h + 28, (uint32_t)N_PARAMS);
    put_u32(h + 32, lce_checkpoint_mesh_crc(w->mesh));
    put_u32(h + 36, run ? (uint32_t)r->n_rows : NO_RUN);
    put_u32(h + 40, (uint32_t)sizeof(lce_coord));
    put_u32(h + 44, mode_nodes(w));
    put_u32(h + 60, lce_crc32(0, h, 60));
    k->crc = 0;
    sink_put(k, h, sizeof h);
    for (i = 0; i < N_PARAMS; i++)
        sink_u64(k, param_code(&w->p, i));
    sink_f64(k, w->t);
    sink_f64(k, w->dt);
    sink_f64(k, w->w_clamp);
    sink_f64(k, w->w_diss);
    sink_f64(k, w->w_relax);
    sink_f64(k, w->clamp_power);
    sink_f64(k, w->react);
    sink_f64(k, w->e_start);
    sink_i64(k, w->step);
    sink_i64(k, w->relax_unconverged);
    sink_i64(k, w->last_sweeps);
    sink_i64(k, w->qs_iters);
    sink_i64(k, (int64_t)w->qs_unconverged);
    sink_i64(k, (int64_t)w->qs_cuts);
    sink_coords(k, w->x, w->n_nodes);
    sink_coords(k, w->y, w->n_nodes);
    sink_coords(k, w->z, w->n_nodes);
    sink_reals(k, w->vx, w->n_nodes);
    sink_reals(k, w->vy, w->n_nodes);
    sink_reals(k, w->vz, w->n_nodes);
    sink_reals(k, w->fx, w->n_nodes);
    sink_reals(k, w->fy, w->n_nodes);
    sink_reals(k, w->fz, w->n_nodes);
    sink_reals(k, w->nx, w->n_tets);
    sink_reals(k, w->ny, w->n_tets);
    sink_reals(k, w->nz, w->n_tets);
    sink_i64(k, (int64_t)w->qs_checks);
    sink_i64(k, (int64_t)w->qs_switches);
    sink_i64(k, (int64_t)w->qs_unresolved);
    sink_f64(k, w->qs_switch_first);
    sink_f64(k, w->qs_unstable_first);
    sink_f64(k, w->qs_stable_last);
    for (i = 0; i < n_mode; i++)
        sink_f64(k, lce_branch_mode()[i]);
    if (run) {
        sink_f64(k, c->sample_every);
        sink_f64(k, c->next_sample);
        sink_f64(k, r->max_stress);
        sink_f64(k, r->strain_sin2phi);
        sink_i64(k, c->next_img);
        sink_i64(k, c->next_vtk);
        for (i = 0; i < r->n_rows; i++) {
            int j;
            encode_obs(k, &r->rows[i]);
            for (j = 0; j < LCE_ANALYSIS_VALUES; j++)
                sink_f64(k, r->ana[i][j]);
        }
    }
    put_u32(b, k->crc);
    sink_put(k, b, 4);
    sink_flush(k);
}

static int check_run_args(const lce_run_result *r, lce_diag *d)
{
    if (r != NULL && (r->n_rows < 0 || r->n_rows > LCE_MAX_SAMPLES))
        return lce_diag_set(d, LCE_ERR_RANGE, "checkpoint: %d rows out of "
                            "range", r->n_rows);
    return LCE_OK;
}

int lce_checkpoint_write_buffer(const lce_world *w, const lce_run_result *r,
                                const lce_ckpt_cursor *c, unsigned char *buf,
                                size_t cap, size_t *n, lce_diag *d)
{
    sink *k = &s_sink;
    int rc = check_run_args(r, d);
    if (rc != LCE_OK)
        return rc;
    k->f = NULL;
    k->mem = buf;
    k->cap = cap;
    k->n = k->used = 0;
    k->err = 0;
    encode(k, w, r, c);
    if (k->err)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "checkpoint: %lu bytes do "
                            "not fit the buffer of %lu",
                            (unsigned long)lce_checkpoint_size(
                                w, (r && c) ? r->n_rows : -1),
                            (unsigned long)cap);
    *n = k->n;
    return LCE_OK;
}

int lce_checkpoint_write(const lce_world *w, const lce_run_result *r,
                         const lce_ckpt_cursor *c, const char *path,
                         lce_diag *d)
{
    sink *k = &s_sink;
    lce_outfile o;
    int rc = check_run_args(r, d);
    if (rc != LCE_OK)
        return rc;
    rc = lce_outfile_open(&o, path, "wb", d);
    if (rc != LCE_OK)
        return rc;
    k->f = o.f;
    k->mem = NULL;
    k->cap = 0;
    k->n = k->used = 0;
    k->err = 0;
    encode(k, w, r, c);
    if (k->err) {
        lce_outfile_abort(&o);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed", path);
    }
    return lce_outfile_commit(&o, d);
}

/* --- reading: a source over memory or a file --- */

typedef struct source {
    FILE *f;
    const unsigned char *mem;
    size_t size;             /* memory size */
    size_t pos;              /* bytes consumed */
    unsigned char buf[65536];
    size_t have, at;         /* file buffer fill and read position */
    uint32_t crc;
    int short_read;          /* the data ended early */
} source;

static source s_src;

/* Copies the next n bytes into p (adding them to the CRC); on a short
 * read fills with zeros and sets short_read. */
static void src_get(source *s, unsigned char *p, size_t n)
{
    size_t n0 = n;
    unsigned char *p0 = p;
    if (s->short_read) {
        memset(p, 0, n);
        return;
    }
    if (s->f == NULL) {
        if (s->size - s->pos < n) {
            s->short_read = 1;
            memset(p, 0, n);
            return;
        }
        memcpy(p, s->mem + s->pos, n);
    } else {
        while (n > 0) {
            size_t c;
            if (s->at == s->have) {
                s->have = fread(s->buf, 1, sizeof s->buf, s->f);
                s->at = 0;
                if (s->have == 0) {
                    s->short_read = 1;
                    memset(p0, 0, n0);
                    return;
                }
            }
            c = s->have - s->at;
            if (c > n)
                c = n;
            memcpy(p, s->buf + s->at, c);
            s->at += c;
            p += c;
            n -= c;
        }
    }
    s->pos += n0;
    s->crc = lce_crc32(s->crc, p0, n0);
}

/* Whether the source has bytes after the current position. */
static int src_more(source *s)
{
    if (s->f == NULL)
        return s->pos < s->size;
    if (s->at < s->have)
        return 1;
    return fgetc(s->f) != EOF;
}

static uint64_t src_u64(source *s)
{
    unsigned char b[8];
    src_get(s, b, 8);
    return get_u64(b);
}

static double src_f64(source *s) { return bits_f64(src_u64(s)); }

/* Entry i of an array: a double, whose index is kept in *bad (if still -1)
 * when it is not finite. */
static double src_entry(source *s, int32_t i, int32_t *bad)
{
    double x = src_f64(s);
    if (!isfinite(x) && *bad < 0)
        *bad = i;
    return x;
}

/* Reads n doubles into a (when a is not NULL); keeps the first non-finite
 * one's index in *bad (if still -1). */
static void src_reals(source *s, lce_real *a, int32_t n, int32_t *bad)
{
    int32_t i;
    for (i = 0; i < n; i++) {
        double x = src_entry(s, i, bad);
        if (a != NULL)
            a[i] = (lce_real)x;
    }
}

/* src_reals for positions (lce_coord, which may differ from lce_real). */
static void src_coords(source *s, lce_coord *a, int32_t n, int32_t *bad)
{
    int32_t i;
    for (i = 0; i < n; i++) {
        double x = src_entry(s, i, bad);
        if (a != NULL)
            a[i] = (lce_coord)x;
    }
}

static void decode_obs(source *s, lce_obs *o)
{
    o->step = (int64_t)src_u64(s);
    o->t = src_f64(s);
    o->strain = src_f64(s);
    o->stress = src_f64(s);
    o->sin2phi = src_f64(s);
    o->e_elastic = src_f64(s);
    o->e_nematic = src_f64(s);
    o->e_frank = src_f64(s);
    o->e_kinetic = src_f64(s);
    o->w_clamp = src_f64(s);
    o->w_diss = src_f64(s);
    o->w_relax = src_f64(s);
    o->min_detF = src_f64(s);
    o->max_speed = src_f64(s);
    o->relax_sweeps = (int32_t)(int64_t)src_u64(s);
}

/* What the header says. */
typedef struct header {
    uint32_t n_nodes, n_tets, n_rows, mode_nodes;
    size_t size;
} header;

/* Reads and checks the header against this build and the world. */
static int read_header(source *s, const lce_world *w, int want_run,
                       const char *name, header *hd, lce_diag *d)
{
    unsigned char h[HEADER_BYTES];
    uint32_t v, crc;
    int k;
    src_get(s, h, sizeof h);
    if (s->short_read)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: truncated checkpoint "
                            "(shorter than its %d-byte header)", name,
                            HEADER_BYTES);
    if (memcmp(h, magic, 8) != 0)
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: bad magic (not an lce "
                            "checkpoint)", name);
    v = get_u32(h + 8);
    if (v != LCE_CKPT_VERSION)
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: checkpoint version %lu; "
                            "this build reads version %d", name,
                            (unsigned long)v, LCE_CKPT_VERSION);
    crc = lce_crc32(0, h, 60);
    if (crc != get_u32(h + 60))
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: header checksum "
                            "mismatch (file corrupt)", name);
    if (get_u32(h + 12) != HEADER_BYTES)
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: header_bytes %lu, "
                            "expected %d", name,
                            (unsigned long)get_u32(h + 12), HEADER_BYTES);
    for (k = 48; k < 60; k++)
        if (h[k] != 0)
            return lce_diag_set(d, LCE_ERR_FORMAT, "%s: reserved header "
                                "byte %d is not zero", name, k);
    hd->n_nodes = get_u32(h + 16);
    hd->n_tets = get_u32(h + 20);
    hd->n_rows = get_u32(h + 36);
    hd->mode_nodes = get_u32(h + 44);
    if (hd->n_nodes > (uint32_t)LCE_MAX_NODES)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: %lu nodes exceed "
                            "LCE_MAX_NODES=%d (rebuild with make "
                            "MAX_NODES=%lu)", name,
                            (unsigned long)hd->n_nodes, LCE_MAX_NODES,
                            (unsigned long)hd->n_nodes);
    if (hd->n_tets > (uint32_t)LCE_MAX_TETS)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: %lu tets exceed "
                            "LCE_MAX_TETS=%d (rebuild with make "
                            "MAX_TETS=%lu)", name, (unsigned long)hd->n_tets,
                            LCE_MAX_TETS, (unsigned long)hd->n_tets);
    if (hd->n_rows != NO_RUN && hd->n_rows > (uint32_t)LCE_MAX_SAMPLES)
        return lce_diag_set(d, LCE_ERR_CAPACITY, "%s: %lu series rows "
                            "exceed LCE_MAX_SAMPLES=%d (rebuild with make "
                            "MAX_SAMPLES=%lu)", name,
                            (unsigned long)hd->n_rows, LCE_MAX_SAMPLES,
                            (unsigned long)hd->n_rows);
    if (get_u32(h + 24) != (uint32_t)sizeof(lce_real))
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: written by a build with "
                            "%lu-byte reals, this build has %d (REAL=%s)",
                            name, (unsigned long)get_u32(h + 24),
                            (int)sizeof(lce_real),
                            sizeof(lce_real) == 4 ? "float" : "double");
    /* coord_bytes: 0 in files from before the field, whose positions were
     * lce_real */
    v = get_u32(h + 40) != 0 ? get_u32(h + 40) : get_u32(h + 24);
    if (v != (uint32_t)sizeof(lce_coord))
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: written by a build with "
                            "%lu-byte coordinates, this build has %d "
                            "(COORD=%s)", name, (unsigned long)v,
                            (int)sizeof(lce_coord),
                            sizeof(lce_coord) == 4 ? "float" : "double");
    if (get_u32(h + 28) != (uint32_t)N_PARAMS)
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: stores %lu parameters, "
                            "this build %d", name,
                            (unsigned long)get_u32(h + 28), N_PARAMS);
    if (hd->n_nodes != (uint32_t)w->n_nodes ||
        hd->n_tets != (uint32_t)w->n_tets)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: checkpoint of a mesh with "
                            "%lu nodes and %lu tets; this mesh has %ld and "
                            "%ld", name, (unsigned long)hd->n_nodes,
                            (unsigned long)hd->n_tets, (long)w->n_nodes,
                            (long)w->n_tets);
    crc = lce_checkpoint_mesh_crc(w->mesh);
    if (get_u32(h + 32) != crc)
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: checkpoint of a different "
                            "mesh (mesh CRC 0x%08lx, this mesh 0x%08lx)",
                            name, (unsigned long)get_u32(h + 32),
                            (unsigned long)crc);
    if (hd->mode_nodes != 0 && hd->mode_nodes != hd->n_nodes)
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: mode_nodes %lu is "
                            "neither 0 nor the mesh's %lu nodes", name,
                            (unsigned long)hd->mode_nodes,
                            (unsigned long)hd->n_nodes);
    if (want_run && hd->n_rows == NO_RUN)
        return lce_diag_set(d, LCE_ERR_FORMAT, "%s: checkpoint has no run "
                            "section (not written by lce run)", name);
    hd->size = HEADER_BYTES + 8u * (size_t)N_PARAMS + 8u * N_SCALARS +
               72u * (size_t)hd->n_nodes + 24u * (size_t)hd->n_tets +
               8u * BRANCH_SCALARS + 24u * (size_t)hd->mode_nodes + 4u;
    if (hd->n_rows != NO_RUN)
        hd->size += 8u * RUN_SCALARS + 8u * ROW_FIELDS * (size_t)hd->n_rows;
    return LCE_OK;
}

/* The world scalars of a checkpoint. */
typedef struct scalars {
    double t, dt, w_clamp, w_diss, w_relax, clamp_power, react, e_start;
    int64_t step, relax_unconverged, last_sweeps;
    int64_t qs_iters, qs_unconverged, qs_cuts;
    int64_t qs_checks, qs_switches, qs_unresolved;
    double qs_switch_first, qs_unstable_first, qs_stable_last;
    double sample_every, next_sample, max_stress, strain_sin2phi;
    int64_t next_img, next_vtk;
} scalars;

/* Checks the decoded values of a checksummed file. */
static int check_values(const lce_world *w, const uint64_t *code,
                        const scalars *v, const header *hd,
                        const lce_ckpt_cursor *c, int32_t bad,
                        const char *name, lce_diag *d)
{
    int i;
    for (i = 0; i < N_PARAMS; i++) {
        uint64_t mine = param_code(&w->p, i);
        if (strcmp(params[i].name, "strain_end") == 0 || code[i] == mine)
            continue;
        if (params[i].kind == 'd')
            return lce_diag_set(d, LCE_ERR_RANGE, "%s: parameter '%s' "
                                "differs (checkpoint %.17g, this run %.17g)",
                                name, params[i].name, bits_f64(code[i]),
                                bits_f64(mine));
        return lce_diag_set(d, LCE_ERR_RANGE, "%s: parameter '%s' differs "
                            "(checkpoint %lld, this run %lld)", name,
                            params[i].name, (long long)(int64_t)code[i],
                            (long long)(int64_t)mine);
    }
    {
        /* the run's dt, or (after cutbacks, run.c) dt / 2^k, k <= the
         * allowed cutbacks: halving is exact, so the bits match */
        int k = 0;
        while (k <= w->p.dt_cutbacks &&
               f64_bits(v->dt) != f64_bits(ldexp(w->dt, -k)))
            k++;
        if (k > w->p.dt_cutbacks)
            return lce_diag_set(d, LCE_ERR_RANGE, "%s: time step differs "
                                "(checkpoint %.17g s, this run %.17g s)",
                                name, v->dt, w->dt);
    }
    if (bad >= 0)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: non-finite state value "
                            "(entry %ld of an array)", name, (long)bad);
    if (!isfinite(v->t) || !(v->t >= 0) || v->step < 0 ||
        v->step > MAX_STEP || v->relax_unconverged < 0 ||
        v->relax_unconverged > MAX_STEP || v->last_sweeps < 0 ||
        v->last_sweeps > 1000000000 || v->qs_iters < 0 ||
        v->qs_iters > MAX_STEP || v->qs_unconverged < 0 ||
        v->qs_unconverged > INT32_MAX || v->qs_cuts < 0 ||
        v->qs_cuts > INT32_MAX || !isfinite(v->w_clamp) ||
        !isfinite(v->w_diss) || !isfinite(v->w_relax) ||
        !isfinite(v->clamp_power) || !isfinite(v->react) ||
        !isfinite(v->e_start))
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: bad time, step count or "
                            "energy (t = %g s, step %lld)", name, v->t,
                            (long long)v->step);
    /* qs_branch's counters and strains (-1: none) */
    if (v->qs_checks < 0 || v->qs_checks > INT32_MAX || v->qs_switches < 0 ||
        v->qs_switches > v->qs_checks || v->qs_unresolved < 0 ||
        v->qs_unresolved > v->qs_checks || !(v->qs_switch_first >= -1.0) ||
        !(v->qs_unstable_first >= -1.0) || !(v->qs_stable_last >= -1.0) ||
        !isfinite(v->qs_switch_first) || !isfinite(v->qs_unstable_first) ||
        !isfinite(v->qs_stable_last))
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: bad qs_branch counts "
                            "(%lld checks, %lld switches, %lld unresolved)",
                            name, (long long)v->qs_checks,
                            (long long)v->qs_switches,
                            (long long)v->qs_unresolved);
    if (hd->n_rows != NO_RUN && c != NULL) {
        if (f64_bits(v->sample_every) != f64_bits(c->sample_every))
            return lce_diag_set(d, LCE_ERR_RANGE, "%s: sample_every differs "
                                "(checkpoint %.17g, this run %.17g)", name,
                                v->sample_every, c->sample_every);
        if (hd->n_rows < 1 || v->next_img < 0 || v->next_vtk < 0 ||
            v->next_img > LCE_SCENE_MAX_LIST ||
            v->next_vtk > LCE_SCENE_MAX_LIST || !isfinite(v->next_sample))
            return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: bad run section "
                                "(%lu rows, next image %lld, next VTK %lld)",
                                name, (unsigned long)hd->n_rows,
                                (long long)v->next_img,
                                (long long)v->next_vtk);
    }
    return LCE_OK;
}

/* One pass over the file.  apply = 0: decode and check everything, store
 * nothing.  apply = 1 (only after a clean first pass): store the state into
 * w (forces staged in the last-good arrays) and the run section into r, c. */
static int decode(source *s, lce_world *w, lce_run_result *r,
                  lce_ckpt_cursor *c, int apply, const char *name,
                  scalars *v, lce_diag *d)
{
    static uint64_t code[N_PARAMS];
    header hd = {0, 0, 0, 0, 0};
    int32_t bad = -1, i;
    int32_t nn = w->n_nodes, nt = w->n_tets;
    uint32_t crc;
    unsigned char b[4];
    int rc = read_header(s, w, r != NULL && c != NULL, name, &hd, d);
    if (rc != LCE_OK)
        return rc;
    if (s->f == NULL && s->size != hd.size)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: %lu bytes, the header "
                            "says %lu (%s)", name, (unsigned long)s->size,
                            (unsigned long)hd.size,
                            s->size < hd.size ? "truncated" : "trailing "
                            "bytes");
    for (i = 0; i < N_PARAMS; i++)
        code[i] = src_u64(s);
    v->t = src_f64(s);
    v->dt = src_f64(s);
    v->w_clamp = src_f64(s);
    v->w_diss = src_f64(s);
    v->w_relax = src_f64(s);
    v->clamp_power = src_f64(s);
    v->react = src_f64(s);
    v->e_start = src_f64(s);
    v->step = (int64_t)src_u64(s);
    v->relax_unconverged = (int64_t)src_u64(s);
    v->last_sweeps = (int64_t)src_u64(s);
    v->qs_iters = (int64_t)src_u64(s);
    v->qs_unconverged = (int64_t)src_u64(s);
    v->qs_cuts = (int64_t)src_u64(s);
    src_coords(s, apply ? w->x : NULL, nn, &bad);
    src_coords(s, apply ? w->y : NULL, nn, &bad);
    src_coords(s, apply ? w->z : NULL, nn, &bad);
    src_reals(s, apply ? w->vx : NULL, nn, &bad);
    src_reals(s, apply ? w->vy : NULL, nn, &bad);
    src_reals(s, apply ? w->vz : NULL, nn, &bad);
    src_coords(s, apply ? w->gx : NULL, nn, &bad);   /* forces, staged */
    src_coords(s, apply ? w->gy : NULL, nn, &bad);
    src_coords(s, apply ? w->gz : NULL, nn, &bad);
    src_reals(s, apply ? w->nx : NULL, nt, &bad);
    src_reals(s, apply ? w->ny : NULL, nt, &bad);
    src_reals(s, apply ? w->nz : NULL, nt, &bad);
    v->qs_checks = (int64_t)src_u64(s);
    v->qs_switches = (int64_t)src_u64(s);
    v->qs_unresolved = (int64_t)src_u64(s);
    v->qs_switch_first = src_f64(s);
    v->qs_unstable_first = src_f64(s);
    v->qs_stable_last = src_f64(s);
    {   /* the warm mode, into the branch check's buffer on the second
           pass (the first found the file whole and sound) */
        double *mv = apply && hd.mode_nodes > 0
                         ? lce_branch_mode_restore((int32_t)hd.mode_nodes)
                         : NULL;
        for (i = 0; i < 3 * (int32_t)hd.mode_nodes; i++) {
            const double x = src_entry(s, i, &bad);
            if (mv != NULL)
                mv[i] = x;
        }
        if (apply && hd.mode_nodes == 0)
            lce_branch_reset();
    }
    v->sample_every = v->next_sample = 0;
    v->max_stress = v->strain_sin2phi = 0;
    v->next_img = v->next_vtk = 0;
    if (hd.n_rows != NO_RUN) {
        int keep = apply && r != NULL && c != NULL;
        v->sample_every = src_f64(s);
        v->next_sample = src_f64(s);
        v->max_stress = src_f64(s);
        v->strain_sin2phi = src_f64(s);
        v->next_img = (int64_t)src_u64(s);
        v->next_vtk = (int64_t)src_u64(s);
        for (i = 0; i < (int32_t)hd.n_rows; i++) {
            lce_obs o;
            double a[LCE_ANALYSIS_VALUES];
            int j;
            decode_obs(s, keep ? &r->rows[i] : &o);
            for (j = 0; j < LCE_ANALYSIS_VALUES; j++)
                a[j] = src_f64(s);
            if (keep)
                memcpy(r->ana[i], a, sizeof a);
        }
        if (keep)
            r->n_rows = (int)hd.n_rows;
    }
    crc = s->crc;
    src_get(s, b, 4);
    if (s->short_read)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: truncated checkpoint "
                            "(the header says %lu bytes)", name,
                            (unsigned long)hd.size);
    if (src_more(s))
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: trailing bytes after "
                            "the %lu bytes the header gives", name,
                            (unsigned long)hd.size);
    if (get_u32(b) != crc)
        return lce_diag_set(d, LCE_ERR_CORRUPT, "%s: checksum mismatch "
                            "(file corrupt)", name);
    return check_values(w, code, v, &hd, c, bad, name, d);
}

/* After the second pass: forces from the file, scalars, a fresh last-good
 * snapshot. */
static void install(lce_world *w, lce_run_result *r, lce_ckpt_cursor *c,
                    const scalars *v)
{
    int32_t i;
    /* a time step halved by cutbacks (checked in check_values) */
    while (f64_bits(w->dt) != f64_bits(v->dt) && w->n_cutbacks < 64) {
        w->dt *= 0.5;
        w->n_cutbacks++;
    }
    w->t = v->t;
    w->step = v->step;
    w->w_clamp = v->w_clamp;
    w->w_diss = v->w_diss;
    w->w_relax = v->w_relax;
    w->relax_unconverged = v->relax_unconverged;
    w->last_sweeps = (int32_t)v->last_sweeps;
    w->qs_iters = v->qs_iters;
    w->qs_unconverged = (int32_t)v->qs_unconverged;
    w->qs_cuts = (int32_t)v->qs_cuts;
    w->qs_checks = (int32_t)v->qs_checks;
    w->qs_switches = (int32_t)v->qs_switches;
    w->qs_unresolved = (int32_t)v->qs_unresolved;
    w->qs_switch_first = v->qs_switch_first;
    w->qs_unstable_first = v->qs_unstable_first;
    w->qs_stable_last = v->qs_stable_last;
    w->bad_tet = -1;
    /* Recompute what the forces pass derives (so nothing stale survives),
     * then put back the forces the running world carried. */
    (void)lce_world_forces(w);
    for (i = 0; i < w->n_nodes; i++) {  /* staged in lce_coord arrays */
        w->fx[i] = (lce_real)w->gx[i];
        w->fy[i] = (lce_real)w->gy[i];
        w->fz[i] = (lce_real)w->gz[i];
    }
    w->clamp_power = v->clamp_power;
    w->react = v->react;
    w->e_start = v->e_start;
    /* the last good state is this one */
    lce_world_snapshot(w);
    if (r != NULL && c != NULL) {
        r->steps = w->step;
        r->max_stress = v->max_stress;
        r->strain_sin2phi = v->strain_sin2phi;
        c->next_sample = v->next_sample;
        c->next_img = (int)v->next_img;
        c->next_vtk = (int)v->next_vtk;
    }
}

static void src_reset(source *s)
{
    s->pos = s->have = s->at = 0;
    s->crc = 0;
    s->short_read = 0;
}

int lce_checkpoint_read_buffer(lce_world *w, lce_run_result *r,
                               lce_ckpt_cursor *c, const unsigned char *buf,
                               size_t n, const char *name, lce_diag *d)
{
    source *s = &s_src;
    scalars v;
    int rc;
    s->f = NULL;
    s->mem = buf;
    s->size = n;
    src_reset(s);
    rc = decode(s, w, r, c, 0, name, &v, d);
    if (rc != LCE_OK)
        return rc;
    src_reset(s);
    rc = decode(s, w, r, c, 1, name, &v, d);
    if (rc != LCE_OK)
        return rc;
    install(w, r, c, &v);
    return LCE_OK;
}

int lce_checkpoint_read(lce_world *w, lce_run_result *r, lce_ckpt_cursor *c,
                        const char *path, lce_diag *d)
{
    source *s = &s_src;
    scalars v;
    int rc;
    s->f = fopen(path, "rb");
    if (s->f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open checkpoint",
                            path);
    s->mem = NULL;
    s->size = 0;
    src_reset(s);
    rc = decode(s, w, r, c, 0, path, &v, d);
    if (ferror(s->f)) /* before "truncated": e.g. a directory (EISDIR) */
        rc = lce_diag_set(d, LCE_ERR_IO, "%s: read error (not a regular "
                          "file, or the device failed)", path);
    if (rc == LCE_OK) {
        /* The second pass stores; the file was checked, but if it changed
         * in between the world is half-loaded: say so. */
        rewind(s->f);
        src_reset(s);
        rc = decode(s, w, r, c, 1, path, &v, d);
        if (rc != LCE_OK)
            rc = lce_diag_set(d, LCE_ERR_IO, "%s: changed while being read;"
                              " the world must be rebuilt", path);
    }
    fclose(s->f);
    s->f = NULL;
    if (rc == LCE_OK)
        install(w, r, c, &v);
    return rc;
}
