/*
 * test_hard.c -- hostile input and hard numerical cases: checkpoint and
 * restart (bitwise), determinism, the checkpoint reader's refusals, the
 * fuzzers' regression inputs, near-incompressibility, fast pulling, element
 * inversion, slivers, rotation invariance, the director at the degenerate
 * 90 degrees, the time step around its limit and a long undamped run.
 * tests/README.md lists what each test checks.
 */
#include "test.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "lce/checkpoint.h"
#include "lce/msh.h"
#include "lce/output.h"
#include "lce/scene.h"
#include "test_util.h"

/* The worlds and meshes are heap-allocated (the tests, unlike src/, may
 * allocate): four more static ~400 MB worlds would push the test binary's
 * BSS past the 2 GB the default code model can address. */
static lce_world *wa, *wb;
static lce_mesh *hm, *hm2;
static lce_diag hd;
static unsigned char ck[1 << 20], ck2[1 << 20];

/* --- helpers --- */

/* Allocates the worlds and meshes once (kept to the end of the run). */
static int alloc_once(void)
{
    if (wa == NULL) {
        wa = (lce_world *)calloc(1, sizeof *wa);
        wb = (lce_world *)calloc(1, sizeof *wb);
        hm = (lce_mesh *)calloc(1, sizeof *hm);
        hm2 = (lce_mesh *)calloc(1, sizeof *hm2);
    }
    return wa != NULL && wb != NULL && hm != NULL && hm2 != NULL;
}

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v & 0xFFu);
    p[1] = (unsigned char)((v >> 8) & 0xFFu);
    p[2] = (unsigned char)((v >> 16) & 0xFFu);
    p[3] = (unsigned char)((v >> 24) & 0xFFu);
}

/* Little-endian 64-bit store, as the checkpoint writer does. */
static void put64(unsigned char *p, uint64_t v)
{
    put32(p, (uint32_t)v);
    put32(p + 4, (uint32_t)(v >> 32));
}

/* Offset of the int64 step count in a checkpoint: the 64-byte header, the
 * 36 parameters and the world's first 8 scalars (t, dt, 6 energies and
 * powers; src/checkpoint.c); relax_unconverged follows it. */
#define CK_STEP (64 + 8 * (size_t)lce_checkpoint_param_count() + 8 * 8)

/* Recomputes both CRCs of an n-byte checkpoint image. */
static void fix_crcs(unsigned char *b, size_t n)
{
    put32(b + 60, lce_crc32(0, b, 60));
    put32(b + n - 4, lce_crc32(0, b, n - 4));
}

/* CRC-32 over the bytes of every state array of w (the determinism hash). */
static uint32_t world_hash(const lce_world *w)
{
    size_t nc = sizeof w->x[0] * (size_t)w->n_nodes;   /* lce_coord */
    size_t nn = sizeof(lce_real) * (size_t)w->n_nodes;
    size_t nt = sizeof(lce_real) * (size_t)w->n_tets;
    uint32_t h = 0;
    h = lce_crc32(h, w->x, nc);
    h = lce_crc32(h, w->y, nc);
    h = lce_crc32(h, w->z, nc);
    h = lce_crc32(h, w->vx, nn);
    h = lce_crc32(h, w->vy, nn);
    h = lce_crc32(h, w->vz, nn);
    h = lce_crc32(h, w->fx, nn);
    h = lce_crc32(h, w->fy, nn);
    h = lce_crc32(h, w->fz, nn);
    h = lce_crc32(h, w->nx, nt);
    h = lce_crc32(h, w->ny, nt);
    h = lce_crc32(h, w->nz, nt);
    h = lce_crc32(h, &w->t, sizeof w->t);
    h = lce_crc32(h, &w->w_clamp, sizeof w->w_clamp);
    h = lce_crc32(h, &w->w_diss, sizeof w->w_diss);
    return h;
}

/* Bitwise equality of the dynamic state of two worlds. */
static int same_state(const lce_world *a, const lce_world *b)
{
    size_t nc = sizeof a->x[0] * (size_t)a->n_nodes;   /* lce_coord */
    size_t nn = sizeof(lce_real) * (size_t)a->n_nodes;
    size_t nt = sizeof(lce_real) * (size_t)a->n_tets;
    return a->n_nodes == b->n_nodes && a->n_tets == b->n_tets &&
           memcmp(a->x, b->x, nc) == 0 && memcmp(a->y, b->y, nc) == 0 &&
           memcmp(a->z, b->z, nc) == 0 && memcmp(a->vx, b->vx, nn) == 0 &&
           memcmp(a->vy, b->vy, nn) == 0 && memcmp(a->vz, b->vz, nn) == 0 &&
           memcmp(a->fx, b->fx, nn) == 0 && memcmp(a->fy, b->fy, nn) == 0 &&
           memcmp(a->fz, b->fz, nn) == 0 && memcmp(a->nx, b->nx, nt) == 0 &&
           memcmp(a->ny, b->ny, nt) == 0 && memcmp(a->nz, b->nz, nt) == 0 &&
           memcmp(&a->t, &b->t, sizeof a->t) == 0 && a->step == b->step &&
           memcmp(&a->w_clamp, &b->w_clamp, sizeof a->w_clamp) == 0 &&
           memcmp(&a->w_diss, &b->w_diss, sizeof a->w_diss) == 0 &&
           memcmp(&a->w_relax, &b->w_relax, sizeof a->w_relax) == 0 &&
           memcmp(&a->react, &b->react, sizeof a->react) == 0;
}

/* A small film: 4 x 2 x 1 cells (48 tets, 30 nodes; fits the tiny build),
 * 200 x 100 x 50 um, pulled at 1 m/s so a few hundred steps strain it. */
static int film_setup(lce_mesh *m, lce_params *p, double jitter)
{
    if (m == NULL)
        return 0;
    if (lce_test_box(m, 4, 2, 1, 200e-6, 100e-6, 50e-6, jitter) != 0)
        return 0;
    lce_params_default(p);
    p->load = LCE_LOAD_FILM;
    p->speed = 1.0;
    return 1;
}

static int read_text(const char *path, char *buf, size_t cap)
{
    return (int)lce_test_read(path, buf, cap);
}


/* `lce ARGS` in-process (tests/test_util.c); output in out_text/err_text. */
#define out_text lce_test_out
#define err_text lce_test_err
static int cli(const char *args) { return lce_test_cli(args, "hard"); }

/* Writes text to lce_test_tmp/name; returns the path (static, two slots). */
static const char *scratch(const char *name, const char *text)
{
    return lce_test_scratch(name, text);
}

/* --- checkpoint and restart --- */

/* N steps straight == N/2, checkpoint, load into a fresh world, N/2: every
 * position, velocity, force and director bitwise equal; both relaxation
 * orders (the paper order moves the director after the forces, which is why
 * the forces are stored). */
static void checkpoint_restart_bitwise_tiny(void)
{
    lce_params p;
    int order;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    for (order = 0; order < 2; order++) {
        size_t n = 0;
        char path[512];
        p.relax_order = order == 0 ? LCE_RELAX_CONSISTENT : LCE_RELAX_PAPER;
        ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
        ENSURE(lce_world_step(wa, 300, &hd) == LCE_OK);
        ENSURE(lce_world_strain(wa) > 1e-3);   /* the clamps moved */
        ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
        ENSURE(lce_world_step(wb, 150, &hd) == LCE_OK);
        ENSURE(lce_checkpoint_write_buffer(wb, NULL, NULL, ck, sizeof ck,
                                           &n, &hd) == LCE_OK);
        ENSURE(n == lce_checkpoint_size(wb, -1));
        /* through a file as well */
        snprintf(path, sizeof path, "%s/bitwise.lcec", lce_test_tmp);
        ENSURE(lce_checkpoint_write(wb, NULL, NULL, path, &hd) == LCE_OK);
        ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
        ENSURE(wb->step == 0);
        ENSURE(lce_checkpoint_read_buffer(wb, NULL, NULL, ck, n, "ck",
                                          &hd) == LCE_OK);
        ENSURE(wb->step == 150);
        ENSURE(lce_world_step(wb, 150, &hd) == LCE_OK);
        ENSURE(same_state(wa, wb));
        ENSURE(world_hash(wa) == world_hash(wb));
        ENSURE(memcmp(&wa->e_start, &wb->e_start, sizeof wa->e_start) == 0);
        ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
        ENSURE(lce_checkpoint_read(wb, NULL, NULL, path, &hd) == LCE_OK);
        ENSURE(lce_world_step(wb, 150, &hd) == LCE_OK);
        ENSURE(same_state(wa, wb));
        /* the .tmp was renamed away */
        strcat(path, ".tmp");
        ENSURE(fopen(path, "rb") == NULL);
    }
}

/* Expects the read of ck2[0..n) into wb to fail with code and needle,
 * leaving wb's state untouched (hash h). */
static int refused(size_t n, int code, const char *needle, uint32_t h)
{
    int rc;
    hd.msg[0] = '\0';
    rc = lce_checkpoint_read_buffer(wb, NULL, NULL, ck2, n, "bad.lcec", &hd);
    if (rc != code || strstr(hd.msg, needle) == NULL ||
        strncmp(hd.msg, "bad.lcec: ", 10) != 0 || world_hash(wb) != h) {
        fprintf(stderr, "  got %d '%s', wanted %d '%s'\n", rc, hd.msg, code,
                needle);
        return 0;
    }
    return 1;
}

static void checkpoint_refuses_bad_tiny(void)
{
    lce_params p, q;
    size_t n = 0, n_run = 0;
    uint32_t h;
    static lce_run_result rr;
    lce_ckpt_cursor cur;
    char path[512];
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    ENSURE(lce_world_step(wa, 40, &hd) == LCE_OK);
    ENSURE(lce_checkpoint_write_buffer(wa, NULL, NULL, ck, sizeof ck, &n,
                                       &hd) == LCE_OK);
    ENSURE(n == 64 + 8 * (size_t)lce_checkpoint_param_count() + 8 * 14 +
                    72 * 30 + 24 * 48 + 8 * 6 + 4);
    ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
    ENSURE(lce_world_step(wb, 7, &hd) == LCE_OK);
    h = world_hash(wb);

    memcpy(ck2, ck, n); ck2[0] = 'X';
    ENSURE(refused(n, LCE_ERR_FORMAT, "bad magic", h));
    memcpy(ck2, ck, n); put32(ck2 + 8, 1); fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "checkpoint version 1; this build "
                   "reads version 4", h));
    memcpy(ck2, ck, n); put32(ck2 + 8, 2); fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "checkpoint version 2; this build "
                   "reads version 4", h));
    memcpy(ck2, ck, n); put32(ck2 + 8, 3); fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "checkpoint version 3; this build "
                   "reads version 4", h));
    memcpy(ck2, ck, n); ck2[17] ^= 1;
    ENSURE(refused(n, LCE_ERR_CORRUPT, "header checksum mismatch", h));
    memcpy(ck2, ck, n); ck2[n / 2] ^= 0x10;   /* inside the node arrays */
    ENSURE(refused(n, LCE_ERR_CORRUPT, "checksum mismatch (file corrupt)",
                   h));
    memcpy(ck2, ck, n);
    ENSURE(refused(n - 1, LCE_ERR_CORRUPT, "truncated", h));
    ENSURE(refused(100, LCE_ERR_CORRUPT, "truncated", h));
    ENSURE(refused(10, LCE_ERR_CORRUPT, "shorter than its 64-byte header",
                   h));
    ENSURE(refused(0, LCE_ERR_CORRUPT, "truncated", h));
    ck2[n] = 0;
    ENSURE(refused(n + 1, LCE_ERR_CORRUPT, "trailing bytes", h));
    memcpy(ck2, ck, n); put32(ck2 + 16, (uint32_t)LCE_MAX_NODES + 1u);
    fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_CAPACITY, "make MAX_NODES=", h));
    memcpy(ck2, ck, n); put32(ck2 + 20, (uint32_t)LCE_MAX_TETS + 1u);
    fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_CAPACITY, "make MAX_TETS=", h));
    memcpy(ck2, ck, n); put32(ck2 + 24, sizeof(lce_real) == 8 ? 4 : 8);
    fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "-byte reals", h));
    memcpy(ck2, ck, n); put32(ck2 + 40, sizeof(lce_coord) == 8 ? 4 : 8);
    fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "-byte coordinates", h));
    /* coord_bytes 0: a file from before the field, whose coordinates were
     * lce_real */
    memcpy(ck2, ck, n); put32(ck2 + 40, 0); fix_crcs(ck2, n);
    if (sizeof(lce_coord) == sizeof(lce_real)) {
        ENSURE(lce_checkpoint_read_buffer(wb, NULL, NULL, ck2, n, "old",
                                          &hd) == LCE_OK);
        ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
        ENSURE(lce_world_step(wb, 7, &hd) == LCE_OK);
    } else {
        ENSURE(refused(n, LCE_ERR_FORMAT, "-byte coordinates", h));
    }
    memcpy(ck2, ck, n); ck2[48] = 1; fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "reserved header byte 48", h));
    /* mode_nodes neither 0 nor n_nodes; n_nodes with the file too short
     * for the mode it announces */
    memcpy(ck2, ck, n); put32(ck2 + 44, 29); fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "mode_nodes 29 is neither 0 nor the "
                   "mesh's 30 nodes", h));
    memcpy(ck2, ck, n); put32(ck2 + 44, 30); fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_CORRUPT, "truncated", h));
    /* qs_branch counts: more switches than checks */
    {
        const size_t qb = 64 + 8 * (size_t)lce_checkpoint_param_count() +
                          8 * 14 + 72 * 30 + 24 * 48;
        memcpy(ck2, ck, n); put64(ck2 + qb + 8, 1); fix_crcs(ck2, n);
        ENSURE(refused(n, LCE_ERR_CORRUPT, "bad qs_branch counts (0 checks, "
                       "1 switches", h));
        memcpy(ck2, ck, n); memset(ck2 + qb + 24, 0xFF, 8); fix_crcs(ck2, n);
        ENSURE(refused(n, LCE_ERR_CORRUPT, "bad qs_branch counts", h));
    }
    /* a NaN position with correct checksums */
    memcpy(ck2, ck, n);
    memset(ck2 + 64 + 8 * (size_t)lce_checkpoint_param_count() + 8 * 14 + 8 * 3,
           0xFF, 8);
    fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_CORRUPT, "non-finite state value (entry 3",
                   h));
    /* step counts so large that stepping on would overflow w->step and
     * relax_unconverged (int64; found by hand in session 5's fuzz campaign:
     * UBSan's signed overflow at w->step++); 2^62 is still accepted and
     * steps on */
    memcpy(ck2, ck, n);
    put64(ck2 + CK_STEP, (uint64_t)INT64_MAX);
    fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_CORRUPT, "bad time, step count or energy", h));
    memcpy(ck2, ck, n);
    put64(ck2 + CK_STEP + 8, (uint64_t)INT64_MAX);   /* relax_unconverged */
    fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_CORRUPT, "bad time, step count or energy", h));
    memcpy(ck2, ck, n);
    put64(ck2 + CK_STEP, (uint64_t)1 << 62);
    fix_crcs(ck2, n);
    ENSURE(lce_checkpoint_read_buffer(wb, NULL, NULL, ck2, n, "big", &hd) ==
           LCE_OK);
    ENSURE(lce_world_step(wb, 7, &hd) == LCE_OK);
    ENSURE(wb->step == ((int64_t)1 << 62) + 7);
    /* a different mesh of the same size (other jitter) */
    ENSURE(film_setup(hm2, &q, 0.1));
    ENSURE(lce_world_init(wb, hm2, &p, &hd) == LCE_OK);
    h = world_hash(wb);
    memcpy(ck2, ck, n);
    ENSURE(refused(n, LCE_ERR_RANGE, "checkpoint of a different mesh", h));
    /* a different size */
    ENSURE(lce_test_box(hm2, 2, 2, 1, 200e-6, 100e-6, 50e-6, 0.2) == 0);
    ENSURE(lce_world_init(wb, hm2, &p, &hd) == LCE_OK);
    h = world_hash(wb);
    ENSURE(refused(n, LCE_ERR_RANGE, "checkpoint of a mesh with 30 nodes "
                   "and 48 tets; this mesh has 18 and 24", h));
    /* different parameters; strain_end may differ (a resumed run) */
    q = p;
    q.mu = 6e5;
    ENSURE(lce_world_init(wb, hm, &q, &hd) == LCE_OK);
    h = world_hash(wb);
    ENSURE(refused(n, LCE_ERR_RANGE, "parameter 'mu' differs (checkpoint "
                   "570000, this run 600000)", h));
    q = p;
    q.relax_every = 2;
    ENSURE(lce_world_init(wb, hm, &q, &hd) == LCE_OK);
    ENSURE(refused(n, LCE_ERR_RANGE, "parameter 'relax_every' differs "
                   "(checkpoint 1, this run 2)", world_hash(wb)));
    q = p;
    q.strain_end = 0.9;
    ENSURE(lce_world_init(wb, hm, &q, &hd) == LCE_OK);
    ENSURE(lce_checkpoint_read_buffer(wb, NULL, NULL, ck, n, "ok", &hd) ==
           LCE_OK);
    ENSURE(same_state(wa, wb));
    /* a bare world checkpoint has no run section for lce run */
    ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
    cur.sample_every = 0.0025;
    ENSURE(lce_checkpoint_read_buffer(wb, &rr, &cur, ck, n, "bad.lcec",
                                      &hd) == LCE_ERR_FORMAT);
    ENSURE(strstr(hd.msg, "no run section") != NULL);
    /* with a run section: sample_every must match; rows come back */
    memset(&rr, 0, sizeof rr);
    rr.n_rows = 2;
    lce_world_observe(wa, &rr.rows[0]);
    rr.rows[1] = rr.rows[0];
    rr.rows[1].stress = 123.5;
    rr.ana[1][8] = 3;        /* n_stripes */
    rr.ana[1][16] = 0.375;   /* radial_order */
    cur.next_sample = 0.005;
    cur.next_img = 1;
    cur.next_vtk = 0;
    wa->qs_iters = 1234;     /* the quasi-static counters (summary.txt) */
    wa->qs_unconverged = 2;
    wa->qs_cuts = 1;
    ENSURE(lce_checkpoint_write_buffer(wa, &rr, &cur, ck2, sizeof ck2,
                                       &n_run, &hd) == LCE_OK);
    wa->qs_iters = wa->qs_unconverged = wa->qs_cuts = 0;
    ENSURE(n_run == n + 48 + 2 * (120 + 8 * LCE_ANALYSIS_VALUES));
    cur.sample_every = 0.005;
    ENSURE(lce_checkpoint_read_buffer(wb, &rr, &cur, ck2, n_run,
                                      "bad.lcec", &hd) == LCE_ERR_RANGE);
    ENSURE(strstr(hd.msg, "sample_every differs") != NULL);
    memset(&rr, 0, sizeof rr);
    cur.sample_every = 0.0025;
    ENSURE(lce_checkpoint_read_buffer(wb, &rr, &cur, ck2, n_run, "run",
                                      &hd) == LCE_OK);
    ENSURE(rr.n_rows == 2 && rr.rows[1].stress == 123.5);
    ENSURE(rr.ana[1][8] == 3 && rr.ana[1][16] == 0.375 && rr.ana[0][8] == 0);
    ENSURE(wb->qs_iters == 1234 && wb->qs_unconverged == 2 &&
           wb->qs_cuts == 1);
    ENSURE(rr.steps == 40 && cur.next_img == 1 && cur.next_sample == 0.005);
    /* files: missing, and a write into a missing directory */
    ENSURE(lce_checkpoint_read(wb, NULL, NULL, "no/such/ck.lcec", &hd) ==
           LCE_ERR_IO);
    ENSURE(strcmp(hd.msg, "no/such/ck.lcec: cannot open checkpoint") == 0);
    ENSURE(lce_checkpoint_write(wa, NULL, NULL, "no/such/dir/ck.lcec",
                                &hd) == LCE_ERR_IO);
    ENSURE(strcmp(hd.msg, "no/such/dir/ck.lcec.tmp: cannot open for "
                          "writing") == 0);
    /* a truncated file */
    snprintf(path, sizeof path, "%s/trunc.lcec", lce_test_tmp);
    {
        FILE *f = fopen(path, "wb");
        ENSURE(f != NULL);
        ENSURE(fwrite(ck, 1, n - 9, f) == n - 9);
        fclose(f);
    }
    ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
    h = world_hash(wb);
    ENSURE(lce_checkpoint_read(wb, NULL, NULL, path, &hd) ==
           LCE_ERR_CORRUPT);
    ENSURE(strstr(hd.msg, "truncated checkpoint") != NULL);
    ENSURE(world_hash(wb) == h);
}

/* Every field of lce_params in include/lce/model.h is stored in a
 * checkpoint (a field added later without a checkpoint entry fails here,
 * naming it). */
static void checkpoint_params_complete(void)
{
    static char text[32768];
    char *a, *b, *line;
    int found = 0, i;
    ENSURE(read_text("include/lce/model.h", text, sizeof text) > 0);
    a = strstr(text, "typedef struct lce_params {");
    ENSURE(a != NULL);
    b = strstr(a, "} lce_params;");
    ENSURE(b != NULL);
    *b = '\0';
    for (line = strtok(a, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        char name[64];
        int known = 0;
        if (sscanf(line, " double %63[A-Za-z0-9_];", name) != 1 &&
            sscanf(line, " int %63[A-Za-z0-9_];", name) != 1)
            continue;
        found++;
        for (i = 0; i < lce_checkpoint_param_count(); i++)
            known |= strcmp(name, lce_checkpoint_param_name(i)) == 0;
        if (!known)
            fprintf(stderr, "  src/checkpoint.c does not store lce_params."
                    "%s\n", name);
        ENSURE(known);
    }
    ENSURE(found == lce_checkpoint_param_count());
    ENSURE(found >= 30);
}


/* lce run with checkpoints: a run "killed" at strain 0.01 (run to
 * strain_end = 0.01 with --checkpoint-every) and resumed with --restart to
 * the scene's 0.02 writes a series.csv identical, byte for byte, to the
 * uninterrupted run's, and the same image after the restart point. */
static char txt_a[65536], txt_b[65536];
/* Writes hm as TAG_box.lcem and a film scene TAG.scene on it (pulled at
 * 1 m/s to 2%, a row every 0.2%) with EXTRA appended; returns its path. */
static const char *film_scene(const char *tag, const char *extra)
{
    char path[700], text[1024], name[64];
    snprintf(path, sizeof path, "%s/%s_box.lcem", lce_test_tmp, tag);
    if (lce_mesh_write(hm, path, &hd) != LCE_OK)
        return NULL;
    snprintf(text, sizeof text, "mesh = %s_box.lcem\nload = film\nspeed = 1\n"
             "strain_end = 0.02\nsample_every = 0.002\n%s", tag, extra);
    snprintf(name, sizeof name, "%s.scene", tag);
    return scratch(name, text);
}

/* Reads DIR_A/NAME and DIR_B/NAME into txt_a, txt_b: whether they hold
 * the same text (longer than min bytes). */
static int same_text(const char *dir_a, const char *dir_b, const char *name,
                     int min)
{
    char path[700];
    int na, nb;
    snprintf(path, sizeof path, "%s/%s", dir_a, name);
    na = read_text(path, txt_a, sizeof txt_a);
    snprintf(path, sizeof path, "%s/%s", dir_b, name);
    nb = read_text(path, txt_b, sizeof txt_b);
    return na > min && na == nb && strcmp(txt_a, txt_b) == 0;
}

static int same_series(const char *dir_a, const char *dir_b)
{
    return same_text(dir_a, dir_b, "series.csv", 200);
}

/* Drops the lines of text that start with a wall- or processor-time key
 * of summary.txt (cpu_time_s, wall_time_s, element_steps_per_s: the only
 * lines a restart may change), in place. */
static void drop_timing(char *text)
{
    static const char *const keys[] = {"cpu_time_s:", "wall_time_s:",
                                        "element_steps_per_s:"};
    char *p = text, *q = text;
    while (*p != '\0') {
        char *e = strchr(p, '\n');
        size_t n = e != NULL ? (size_t)(e - p) + 1 : strlen(p), k;
        int drop = 0;
        for (k = 0; k < sizeof keys / sizeof keys[0]; k++)
            drop |= strncmp(p, keys[k], strlen(keys[k])) == 0;
        if (!drop) {
            memmove(q, p, n);
            q += n;
        }
        p += n;
    }
    *q = '\0';
}

/* Every output of a run in dir_b is dir_a's, byte for byte: series.csv,
 * analysis.csv, stress_strain.svg, summary.txt (the timing lines aside),
 * and the n files names[] (images, VTK frames); says which differs. */
static int same_outputs(const char *dir_a, const char *dir_b,
                        const char *const *names, int n)
{
    char path[700];
    int k, na, nb;
    if (!same_text(dir_a, dir_b, "series.csv", 200) ||
        !same_text(dir_a, dir_b, "analysis.csv", 400) ||
        !same_text(dir_a, dir_b, "stress_strain.svg", 400)) {
        fprintf(stderr, "  a CSV or the SVG differs (%d vs %d bytes)\n",
                (int)strlen(txt_a), (int)strlen(txt_b));
        return 0;
    }
    snprintf(path, sizeof path, "%s/summary.txt", dir_a);
    if (read_text(path, txt_a, sizeof txt_a) < 200)
        return 0;
    snprintf(path, sizeof path, "%s/summary.txt", dir_b);
    if (read_text(path, txt_b, sizeof txt_b) < 200)
        return 0;
    drop_timing(txt_a);
    drop_timing(txt_b);
    if (strcmp(txt_a, txt_b) != 0) {
        fprintf(stderr, "  summary.txt differs:\n%s---\n%s", txt_a, txt_b);
        return 0;
    }
    for (k = 0; k < n; k++) {
        snprintf(path, sizeof path, "%s/%s", dir_a, names[k]);
        na = read_text(path, txt_a, sizeof txt_a);
        snprintf(path, sizeof path, "%s/%s", dir_b, names[k]);
        nb = read_text(path, txt_b, sizeof txt_b);
        if (na < 50 || na != nb || memcmp(txt_a, txt_b, (size_t)na) != 0 ||
            na >= (int)sizeof txt_a - 1) {
            fprintf(stderr, "  %s differs (%d vs %d bytes)\n", names[k], na,
                    nb);
            return 0;
        }
    }
    return 1;
}

/* What SIGKILL leaves in DIR: no series.csv, analysis.csv, summary.txt or
 * plot (written at the end, atomically), only the partial PATH.tmp files
 * of the CSVs, and the files the run had finished (checkpoint, images,
 * VTK frames).  Made from a finished run by removing what the killed one
 * would not have written. */
static int as_if_killed(const char *dir)
{
    static const char *const gone[] = {"series.csv", "analysis.csv",
                                       "summary.txt", "stress_strain.svg"};
    static const char *const cut[] = {"series.csv.tmp", "analysis.csv.tmp"};
    char path[700];
    size_t k;
    for (k = 0; k < sizeof gone / sizeof gone[0]; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, gone[k]);
        if (remove(path) != 0)
            return 0;
    }
    for (k = 0; k < sizeof cut / sizeof cut[0]; k++) {
        FILE *f;
        snprintf(path, sizeof path, "%s/%s", dir, cut[k]);
        f = fopen(path, "wb");
        if (f == NULL)
            return 0;
        fputs("step,strain\n0,0\n12,0.00", f);   /* cut mid-row */
        fclose(f);
    }
    return 1;
}

static void restart_series_bitwise_tiny(void)
{
    char args[2048], dir_a[600], dir_b[600], path[700];
    static const char *const files[] = {
        "polariser_e0.004.png", "polariser_e0.014.png", "state_e0.004.vtk",
        "state_e0.014.vtk", "frames.pvd", "frame_0000.vtu", "frame_0001.vtu",
        "frame_0002.vtu", "frame_0003.vtu", "frame_0004.vtu",
        "frame_0005.vtu"};
    const int n_files = (int)(sizeof files / sizeof files[0]);
    const char *sc;
    lce_params p;
    int rows = 0, i;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    sc = film_scene("rs", "images_at = 0.004, 0.014\npng_width = 32\n"
                    "vtk_at = 0.004, 0.014\nvtk_every = 0.004\n");
    ENSURE(sc != NULL);
    snprintf(dir_a, sizeof dir_a, "%s/rs_a", lce_test_tmp);
    snprintf(dir_b, sizeof dir_b, "%s/rs_b", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s", sc, dir_a);
    ENSURE(cli(args) == 0);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "strain_end=0.01 --checkpoint-every 0.003", sc, dir_b);
    ENSURE(cli(args) == 0);
    /* killed (what SIGKILL leaves: no series.csv or analysis.csv, only
     * their cut .tmp files; issue 23: analysis.csv then held only the rows
     * after the restart), resumed into the same directory: every output
     * of the uninterrupted run, byte for byte (summary.txt's timing lines
     * aside) */
    ENSURE(as_if_killed(dir_b));
    snprintf(args, sizeof args, "run %s --quiet --out %s --restart "
             "%s/checkpoint.lcec", sc, dir_b, dir_b);
    i = cli(args);
    if (i != 0)
        fprintf(stderr, "  %s", err_text);
    ENSURE(i == 0);
    ENSURE(same_outputs(dir_a, dir_b, files, n_files));
    ENSURE(same_series(dir_a, dir_b));
    for (i = 0; txt_a[i] != '\0'; i++)
        rows += txt_a[i] == '\n';
    ENSURE(rows == 12);   /* header + strains 0, 0.002, ..., 0.02 */
    ENSURE(same_text(dir_a, dir_b, "analysis.csv", 400));
    for (i = 0, rows = 0; txt_b[i] != '\0'; i++)
        rows += txt_b[i] == '\n';
    ENSURE(rows == 12);
    /* the checkpoint copied into a new directory (--force), the run
     * resumed there: the same series, analysis and summary (the images
     * and frames before the checkpoint stay where they were written) */
    snprintf(path, sizeof path, "%s/rs_c", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "strain_end=0.01 --checkpoint-every 0.003", sc, path);
    ENSURE(cli(args) == 0);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s/copy "
             "--restart %s/checkpoint.lcec", sc, path, path);
    ENSURE(cli(args) == 0);
    {
        char copy[720];
        snprintf(copy, sizeof copy, "%s/copy", path);
        ENSURE(same_outputs(dir_a, copy, files + 1, 1));   /* e0.014 */
    }
    /* checkpoints do not change a run: with them all the way, same CSV */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "--checkpoint-every 0.0007", sc, dir_b);
    ENSURE(cli(args) == 0);
    ENSURE(same_series(dir_a, dir_b));
    /* the same directory spelt another way is the same directory */
    snprintf(args, sizeof args, "run %s --quiet --out ./%s/ --restart "
             "./%s//checkpoint.lcec", sc, dir_b, dir_b);
    i = cli(args);
    if (i != 0)
        fprintf(stderr, "  %s", err_text);
    ENSURE(i == 0);
    ENSURE(same_outputs(dir_a, dir_b, files, n_files));
    /* that checkpoint was the last (at strain_end): nothing was left to
     * do, and the rate counts this call's steps only (it gave tets x all
     * the steps over ~0 s) */
    ENSURE(strstr(out_text, "(0 element-steps/s)") != NULL);
    /* a checkpoint beyond strain_end (0.01 here, the run ends at 0.005) */
    snprintf(args, sizeof args, "run %s --quiet --out %s strain_end=0.005 "
             "--restart %s/checkpoint.lcec", sc, dir_b, dir_b);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "beyond strain_end 0.005") != NULL);
    ENSURE(strchr(err_text, '\n') == err_text + strlen(err_text) - 1);
    ENSURE(same_series(dir_a, dir_b));
    /* a checkpoint from another directory does not overwrite results it
     * did not write, unless --force */
    snprintf(args, sizeof args, "run %s --quiet --out %s --restart "
             "%s/checkpoint.lcec", sc, dir_a, dir_b);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "rs_a/series.csv exists: results are not "
                  "overwritten") != NULL);
    ENSURE(same_series(dir_a, dir_b));
    /* refusals: other parameters, a corrupt or missing checkpoint */
    snprintf(args, sizeof args, "run %s --quiet --out %s mu=6e5 --restart "
             "%s/checkpoint.lcec", sc, dir_b, dir_b);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "parameter 'mu' differs") != NULL);
    snprintf(args, sizeof args, "run %s --quiet --out %s --restart "
             "%s/none.lcec", sc, dir_b, dir_b);
    ENSURE(cli(args) == 3);
    ENSURE(strstr(err_text, "none.lcec: cannot open checkpoint") != NULL);
    /* a directory opens (POSIX fopen) but does not read: an I/O error,
     * not a "truncated" checkpoint */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "--restart %s", sc, dir_b, dir_b);
    ENSURE(cli(args) == 3);
    ENSURE(strstr(err_text, "rs_b: read error (not a regular file") != NULL);
    snprintf(path, sizeof path, "%s/checkpoint.lcec", dir_b);
    {
        FILE *f = fopen(path, "r+b");
        ENSURE(f != NULL);
        ENSURE(fseek(f, 300, SEEK_SET) == 0);
        ENSURE(fputc(0x5A, f) != EOF);
        fclose(f);
    }
    snprintf(args, sizeof args, "run %s --quiet --out %s --restart %s", sc,
             dir_b, path);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "checksum mismatch") != NULL);
    ENSURE(cli("run x.scene --checkpoint-every -1") == 2);
    ENSURE(strstr(err_text, "--checkpoint-every must be 0 or a decimal "
                  "number in [1e-9, 10]") != NULL);
    ENSURE(cli("run x.scene --checkpoint-every 0x1") == 2);
    ENSURE(cli("run x.scene --checkpoint-every 1e-320") == 2);
    ENSURE(cli("run x.scene --restart") == 2);
    ENSURE(strstr(err_text, "--restart needs a checkpoint file") != NULL);
}

/* `lce ARGS`; prints the message stream when the exit code is not 0. */
static int cli_ok(const char *args)
{
    int i = cli(args);
    if (i != 0)
        fprintf(stderr, "  %s", err_text);
    return i == 0;
}

/* Scene sc with EXTRA run to strain_end = 0.01 with checkpoints every
 * 0.004 into dir_b, then restarted from the last one to the scene's 0.02:
 * 1 if that worked and gave dir_a's series.csv, analysis.csv, plot and
 * summary (timing aside: the quasi-static counters, the cutbacks) byte for
 * byte. */
static int split_matches(const char *sc, const char *extra,
                         const char *dir_a, const char *dir_b)
{
    char args[2048];
    snprintf(args, sizeof args, "run %s --quiet --force --out %s %s "
             "strain_end=0.01 --checkpoint-every 0.004", sc, dir_b, extra);
    if (!cli_ok(args))
        return 0;
    snprintf(args, sizeof args, "run %s --quiet --out %s %s --restart "
             "%s/checkpoint.lcec", sc, dir_b, extra, dir_b);
    return cli_ok(args) && same_outputs(dir_a, dir_b, NULL, 0);
}

/* dt_cutbacks: a step 1.6x the stability limit (forced) blows up within a
 * few steps; the run halves dt, goes on from the restored state and
 * finishes, and says so.  A checkpoint after the cutback carries the halved
 * dt: run to 0.01 + restart to 0.02 gives the straight run's CSV bit for
 * bit.  Without cutbacks the same run stops as unstable. */
static void cutback_restart_tiny(void)
{
    char args[2048], dir_a[600], dir_b[600], path[700];
    const char *sc;
    lce_params p;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    sc = film_scene("cb", "images_at = none\nvtk_at = none\n"
                    "allow_unstable = 1\ncfl_fraction = 1.6\n");
    ENSURE(sc != NULL);
    snprintf(dir_a, sizeof dir_a, "%s/cb_a", lce_test_tmp);
    snprintf(dir_b, sizeof dir_b, "%s/cb_b", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s", sc, dir_a);
    ENSURE(cli(args) == 1);
    ENSURE(strstr(err_text, "run stopped at step") != NULL);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "dt_cutbacks=3", sc, dir_a);
    ENSURE(cli_ok(args));
    snprintf(path, sizeof path, "%s/summary.txt", dir_a);
    ENSURE(read_text(path, txt_a, sizeof txt_a) > 0);
    ENSURE(strstr(txt_a, "status: ok") != NULL);
    ENSURE(strstr(txt_a, "dt_cutbacks: 1\n") != NULL);
    ENSURE(split_matches(sc, "dt_cutbacks=3", dir_a, dir_b));
}

/* solver = fire through the CLI: the run balances every increment (summary
 * says so), the series has a row per sample, and run to 0.01 with
 * checkpoints + restart to 0.02 gives the straight run's CSV bit for bit
 * (an increment depends only on the state a checkpoint holds). */
static void qs_restart_tiny(void)
{
    char args[2048], dir_a[600], dir_b[600], path[700];
    const char *sc, *q;
    lce_params p;
    int rows = 0;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    sc = film_scene("qs", "images_at = none\nvtk_at = none\nsolver = fire\n"
                    "qs_strain_step = 0.002\n");
    ENSURE(sc != NULL);
    snprintf(dir_a, sizeof dir_a, "%s/qs_a", lce_test_tmp);
    snprintf(dir_b, sizeof dir_b, "%s/qs_b", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s", sc, dir_a);
    ENSURE(cli_ok(args));
    snprintf(path, sizeof path, "%s/summary.txt", dir_a);
    ENSURE(read_text(path, txt_a, sizeof txt_a) > 0);
    ENSURE(strstr(txt_a, "status: ok") != NULL);
    ENSURE(strstr(txt_a, "solver: fire\n") != NULL);
    ENSURE(strstr(txt_a, "steps: 10\n") != NULL);
    ENSURE(strstr(txt_a, "qs_increments_unconverged: 0\n") != NULL);
    ENSURE(split_matches(sc, "", dir_a, dir_b));
    ENSURE(same_series(dir_a, dir_b));
    /* header + 11 rows: strain 0, 0.002, ..., 0.02 */
    for (q = txt_a; *q; q++)
        rows += *q == '\n';
    ENSURE(rows == 12);
}

/* --- hard numerical cases --- */

/* Runs w until its applied strain reaches e (bounded); returns the stress
 * there, or NaN on failure. */
static double stress_at(lce_world *w, double e, int64_t max_steps)
{
    lce_obs o;
    int64_t k;
    for (k = 0; k < max_steps && lce_world_strain(w) < e; k++)
        if (lce_world_step(w, 1, &hd) != LCE_OK)
            return NAN;
    if (lce_world_strain(w) < e)
        return NAN;
    lce_world_observe(w, &o);
    return o.stress;
}

/* Whether every position, velocity and director of w is finite. */
static int all_finite(const lce_world *w)
{
    int32_t i;
    for (i = 0; i < w->n_nodes; i++)
        if (!isfinite((double)w->x[i]) || !isfinite((double)w->y[i]) ||
            !isfinite((double)w->z[i]) || !isfinite((double)w->vx[i]) ||
            !isfinite((double)w->vy[i]) || !isfinite((double)w->vz[i]))
            return 0;
    for (i = 0; i < w->n_tets; i++)
        if (!isfinite((double)w->nx[i]) || !isfinite((double)w->ny[i]) ||
            !isfinite((double)w->nz[i]))
            return 0;
    return 1;
}

/* B/mu = 1000: the step limit shrinks as the P-wave speed grows,
 * dt(49 mu) / dt(1000 mu) = sqrt((1000 + 4/3) / (49 + 4/3)) = 4.46 within
 * 10% (undamped, so the limit is 2 / omega_max), and a pull stays stable
 * with the volume held to |J - 1| < 1e-3 at 1% strain. */
static void near_incompressible(void)
{
    lce_params p;
    double mu = 5.7e5, dt49, dt1000, want;
    lce_obs o;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    p.eta = 0;
    p.bulk = 49 * mu;
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    dt49 = wa->dt_limit;
    p.bulk = 1000 * mu;
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    dt1000 = wa->dt_limit;
    want = sqrt((1000 + 4.0 / 3) / (49 + 4.0 / 3));
    ENSURE_REL(dt49 / dt1000, want, 0.10);
    p.eta = 0.5;
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    ENSURE(isfinite(stress_at(wa, 0.01, 200000)));
    lce_world_observe(wa, &o);
    ENSURE(all_finite(wa));
    ENSURE(o.min_detF > 0.999 && o.min_detF < 1.001);
    ENSURE(o.stress > 0);
}


/* Pulling at 10x and 100x the paper's 1 mm/s: the stress at 0.5% strain
 * (measured 12824 Pa at 1 mm/s, 12925 at 1 cm/s, 13992 at 10 cm/s on this
 * 48-tet film) stays within 2% and 15% of the slow (quasi-static) value and
 * grows with the speed (viscous damping and inertia). */
static void fast_pulling(void)
{
    lce_params p;
    double sp[3] = {1e-3, 1e-2, 1e-1}, st[3];
    int i;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    for (i = 0; i < 3; i++) {
        p.speed = sp[i];
        ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
        st[i] = stress_at(wa, 0.005, 1000000);
        ENSURE(isfinite(st[i]) && all_finite(wa));
    }
    ENSURE(st[0] > 1e4 && st[0] < 2e4);
    ENSURE_REL(st[1], st[0], 0.02);
    ENSURE_REL(st[2], st[0], 0.15);
    ENSURE(st[0] < st[1] && st[1] < st[2]);
}

/* One node pushed through the opposite faces of its tets (1.5 cells along
 * x): the next step stops with LCE_ERR_UNSTABLE naming det F and a tet that
 * holds the node, and the state is restored to the last good one (here the
 * initial state, bitwise). */
static void inversion_caught_tiny(void)
{
    lce_params p;
    int32_t node = 13, t;   /* the centre node of a 2 x 2 x 2 box */
    int holds = 0, k;
    char want[64];
    ENSURE(alloc_once());
    ENSURE(lce_test_box(hm, 2, 2, 2, 100e-6, 100e-6, 100e-6, 0.0) == 0);
    ENSURE(hm->x[node] == 50e-6 && hm->y[node] == 50e-6);
    lce_params_default(&p);
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    wa->x[node] += (lce_coord)75e-6;   /* edited without rebase: the last
                                          good state stays the initial one */
    hd.msg[0] = '\0';
    ENSURE(lce_world_step(wa, 10, &hd) == LCE_ERR_UNSTABLE);
    ENSURE(strstr(hd.msg, "det F <= 0 in tet ") != NULL);
    ENSURE(strstr(hd.msg, "run stopped at step 1 ") != NULL);
    ENSURE(strstr(hd.msg, "state restored to step 0") != NULL);
    t = wa->bad_tet;
    ENSURE(t >= 0 && t < wa->n_tets);
    snprintf(want, sizeof want, "in tet %ld;", (long)t);
    ENSURE(strstr(hd.msg, want) != NULL);
    for (k = 0; k < 4; k++)
        holds |= hm->tet[t][k] == node;
    ENSURE(holds);
    ENSURE(wa->step == 0 && all_finite(wa));
    for (k = 0; k < wa->n_nodes; k++)
        ENSURE((double)wa->x[k] == hm->x[k] && (double)wa->vx[k] == 0);
}

/* Slivers: one interior node moved 0.95 cells along (1,1,1) leaves tets of
 * 5% of the regular volume (all positive).  The step limit falls (measured
 * 2.8e-8 s against 1.7e-7 s) and a pull at the default cfl stays stable. */
static void sliver_mesh(void)
{
    lce_params p;
    double h = 50e-6, v0 = h * h * h / 6, vmin = 1, dt_reg;
    int32_t node = 2 + 5 * (1 + 3 * 1), t;
    lce_obs o;
    ENSURE(alloc_once());
    ENSURE(lce_test_box(hm, 4, 2, 2, 200e-6, 100e-6, 100e-6, 0.0) == 0);
    lce_params_default(&p);
    p.load = LCE_LOAD_FILM;
    p.speed = 1.0;
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    dt_reg = wa->dt_limit;
    hm->x[node] += 0.95 * h;
    hm->y[node] += 0.95 * h;
    hm->z[node] += 0.95 * h;
    ENSURE(lce_mesh_validate(hm, "sliver", &hd) == LCE_OK);
    for (t = 0; t < hm->n_tets; t++) {
        double v = lce_mesh_tet_volume(hm, t) / v0;
        ENSURE(v > 0);
        if (v < vmin)
            vmin = v;
    }
    ENSURE_NEAR(vmin, 0.05, 1e-9);
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    ENSURE(wa->dt_limit < 0.3 * dt_reg);
    ENSURE(wa->dt == 0.5 * wa->dt_limit);
    ENSURE(isfinite(stress_at(wa, 0.02, 100000)));
    lce_world_observe(wa, &o);
    ENSURE(all_finite(wa) && o.min_detF > 0.5 && o.stress > 0);
}

/* Frame indifference: x = R U X with a large rotation (1.1 rad about
 * (1,2,3)) has the energy of the stretch U alone to 1e-10 relative, before
 * and after relaxing the body-frame director. */
static void rotation_invariance_tiny(void)
{
    lce_params p;
    double U[3] = {1.1, 0.95, 1.02}, R[9], ax[3] = {1, 2, 3}, c, sn, nrm;
    double e_u, e_ru;
    int32_t i;
    int pass;
    ENSURE(alloc_once());
    ENSURE(lce_test_box(hm, 2, 2, 1, 100e-6, 100e-6, 50e-6, 0.2) == 0);
    nrm = sqrt(14.0);
    for (i = 0; i < 3; i++)
        ax[i] /= nrm;
    c = cos(1.1);
    sn = sin(1.1);
    for (i = 0; i < 9; i++) {
        int a = i / 3, b = i % 3;
        R[i] = (a == b ? c : 0) + (1 - c) * ax[a] * ax[b];
    }
    R[1] -= sn * ax[2]; R[2] += sn * ax[1]; R[3] += sn * ax[2];
    R[5] -= sn * ax[0]; R[6] -= sn * ax[1]; R[7] += sn * ax[0];
    lce_params_default(&p);
    p.angle_deg = 60;   /* a director neither along nor across the stretch */
    for (pass = 0; pass < 2; pass++) {
        ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
        ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
        for (i = 0; i < hm->n_nodes; i++) {
            double X[3], u[3];
            int a;
            X[0] = hm->x[i]; X[1] = hm->y[i]; X[2] = hm->z[i];
            for (a = 0; a < 3; a++)
                u[a] = U[a] * X[a];
            wa->x[i] = (lce_coord)u[0];
            wa->y[i] = (lce_coord)u[1];
            wa->z[i] = (lce_coord)u[2];
            wb->x[i] = (lce_coord)(R[0] * u[0] + R[1] * u[1] + R[2] * u[2]);
            wb->y[i] = (lce_coord)(R[3] * u[0] + R[4] * u[1] + R[5] * u[2]);
            wb->z[i] = (lce_coord)(R[6] * u[0] + R[7] * u[1] + R[8] * u[2]);
        }
        if (pass == 1) {
            ENSURE(lce_world_relax(wa, 200, 1e-12, &hd) == LCE_OK);
            ENSURE(lce_world_relax(wb, 200, 1e-12, &hd) == LCE_OK);
            for (i = 0; i < wa->n_tets; i++)
                ENSURE_NEAR(fabs((double)(wa->nx[i] * wb->nx[i] +
                                          wa->ny[i] * wb->ny[i] +
                                          wa->nz[i] * wb->nz[i])), 1,
                            PREC(1e-9, 1e-6)); /* float: norms to 6e-8 */
        }
        e_u = lce_world_energy(wa);
        e_ru = lce_world_energy(wb);
        ENSURE(e_u > 0);
        ENSURE_REL(e_ru, e_u, 1e-10);
    }
}

/* The director exactly across the pull (90 degrees: the top eigenvalue of
 * the director problem is degenerate at the threshold) and 0.01 degree off
 * it give the same stress curve to 0.5% up to 38% strain, through the
 * rotation (measured: the largest difference is 0.1%), with no NaN. */
static void director_90_degenerate_tiny(void)
{
    lce_params p;
    double st[2][10], s2[2][10];
    int k, j;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    for (k = 0; k < 2; k++) {
        p.angle_deg = k == 0 ? 90.0 : 89.99;
        ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
        for (j = 0; j < 10; j++) {
            lce_obs o;
            st[k][j] = stress_at(wa, 0.02 + 0.04 * j, 10000000);
            ENSURE(isfinite(st[k][j]) && all_finite(wa));
            lce_world_observe(wa, &o);
            s2[k][j] = o.sin2phi;
            ENSURE(isfinite(o.sin2phi));
        }
    }
    for (j = 0; j < 10; j++) {
        ENSURE_REL(st[1][j], st[0][j], 5e-3);
        ENSURE_NEAR(s2[1][j], s2[0][j], 5e-3);
    }
    ENSURE(s2[0][9] > 0.3);   /* the director did rotate */
}

/* The time step around its limit: 0.95 x the limit runs 20000 steps with
 * the energy bounded; 1.3 x is refused by lce_world_init, and with
 * allow_unstable = 1 the blow-up guard stops the run (finite state). */
static void dt_around_limit_tiny(void)
{
    lce_params p;
    unsigned seed = 7u;
    double lim, e0;
    int32_t i;
    lce_obs o;
    int rc;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    p.load = LCE_LOAD_NONE;
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    lim = wa->dt_limit;
    p.dt = 0.95 * lim;
    for (rc = 0; rc < 2; rc++) {
        ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
        ENSURE(wa->dt == p.dt);
        for (i = 0; i < wa->n_nodes; i++) {
            wa->vx[i] = (lce_real)(0.01 * lce_test_rand(&seed));
            wa->vy[i] = (lce_real)(0.01 * lce_test_rand(&seed));
            wa->vz[i] = (lce_real)(0.01 * lce_test_rand(&seed));
        }
        lce_world_rebase(wa);
        lce_world_observe(wa, &o);
        e0 = o.e_kinetic + o.e_elastic + o.e_nematic + o.e_frank;
        if (rc == 0) {
            ENSURE(lce_world_step(wa, 20000, &hd) == LCE_OK);
            lce_world_observe(wa, &o);
            ENSURE(o.e_kinetic + o.e_elastic + o.e_nematic + o.e_frank <
                   e0);   /* damped, eta = 0.5 Pa s */
            ENSURE(all_finite(wa));
            p.dt = 1.3 * lim;
            hd.msg[0] = '\0';
            ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_ERR_UNSTABLE);
            ENSURE(strstr(hd.msg, "above the stability limit") != NULL);
            /* the same through cfl_fraction (it used to pass unasked) */
            p.dt = 0.0;
            p.cfl_fraction = 1.3;
            ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_ERR_UNSTABLE);
            ENSURE(strstr(hd.msg, "cfl_fraction = 1.3 puts dt above the "
                          "stability limit") != NULL);
            p.cfl_fraction = 0.5;
            p.dt = 1.3 * lim;
            p.allow_unstable = 1;
        } else {
            ENSURE(lce_world_step(wa, 20000, &hd) == LCE_ERR_UNSTABLE);
            ENSURE(strstr(hd.msg, "run stopped at step") != NULL);
            ENSURE(wa->step < 20000);
            ENSURE(all_finite(wa));
        }
    }
}

/* The energy of an undamped free vibration (12 tets, eta = 0, released
 * from a 1% stretch) over n steps at cfl_fraction cfl, the neighbour term
 * on or off: the change of the mean total energy from the first 2e4 steps
 * to the last 2e4, the largest |e - e0| overall and in the first 2e4
 * steps, all in units of e0. */
typedef struct vib_energy {
    double drift, dev, dev_first;
} vib_energy;

static int undamped_vibration(int64_t n, double cfl, int frank,
                              vib_energy *r)
{
    lce_params p;
    double e0, first = 0, last = 0, dev_first = 0, dev = 0;
    int64_t k, every = 20;
    int nf = 0, nl = 0;
    int32_t i;
    lce_obs o;
    if (lce_test_box(hm, 2, 1, 1, 200e-6, 100e-6, 100e-6, 0.2) != 0 ||
        hm->n_tets != 12)
        return 0;
    lce_params_default(&p);
    p.eta = 0;
    p.cfl_fraction = cfl;
    if (!frank)
        p.frank_mode = LCE_FRANK_OFF;
    if (lce_world_init(wa, hm, &p, &hd) != LCE_OK)
        return 0;
    for (i = 0; i < wa->n_nodes; i++)
        wa->x[i] *= (lce_coord)1.01;
    lce_world_rebase(wa);
    lce_world_observe(wa, &o);
    e0 = o.e_elastic + o.e_nematic + o.e_frank + o.e_kinetic;
    if (!(e0 > 0))
        return 0;
    for (k = 0; k < n; k += every) {
        double e;
        if (lce_world_step(wa, every, &hd) != LCE_OK)
            return 0;
        lce_world_observe(wa, &o);
        e = o.e_elastic + o.e_nematic + o.e_frank + o.e_kinetic;
        if (fabs(e - e0) > dev)
            dev = fabs(e - e0);
        if (k < 20000) {
            first += e;
            nf++;
            dev_first = dev;
        }
        if (k >= n - 20000) {
            last += e;
            nl++;
        }
    }
    if (wa->step != n)
        return 0;
    r->drift = (last / nl - first / nf) / e0;
    r->dev = dev / e0;
    r->dev_first = dev_first / e0;
    return 1;
}

/* Velocity Verlet on the relaxed energy, measured.  Without the neighbour
 * term (each director is then exactly at its own minimum after the step,
 * so the force is the gradient of W*(x) = min_n W and the system is
 * conservative; src/README.md section 7) and at cfl 0.1, 1e6 steps: the
 * mean energy moves by less than 1e-3 of e0 (measured 5e-5 in double, and
 * at most 5.5e-4 over 7 initial stretches from 0.993 to 1.015; float 1e-4
 * here, at most 5.2e-3 over the same 7), and the energy error is O(dt^2):
 * its largest excursion at cfl 0.5 is ~25 = (0.5/0.1)^2 times that at cfl
 * 0.1 (measured 0.195 against 0.0078, ratio 24-26 over the 7 stretches,
 * both builds).  With the neighbour term, relaxed by one sweep per step,
 * the directors lag their joint minimum by the neighbours' motion in one
 * step and the vibration loses energy: 5.5e-3 of e0 in the same run, and
 * the same from the other 6 stretches.  Sweeping every step to 1e-9 rad
 * (relax_tol) cut that to 2.3e-4 from this stretch but not from 4 of the
 * other 6 (3e-3 to 5.6e-3), and the float build loses up to 5.2e-3 from
 * one stretch without the neighbour term: moves below the gain threshold
 * (LCE_RELAX_GAIN_EPS, or float's round-off) are not made, so a slowly
 * moving director sticks and slips (with the threshold 0 those 4 losses
 * were 2e-4 to 2.3e-3; src/README.md section 7).  This test's bounds allow
 * for that weak dissipation.  hard/undamped_million_steps
 * runs the neighbour term at the default step.  ~2 s. */
static void verlet_energy_second_order(void)
{
    vib_energy a, b;
    ENSURE(alloc_once());
    ENSURE(undamped_vibration(1000000, 0.1, 0, &b));
    ENSURE(fabs(b.drift) < PREC(1e-3, 1e-2));
    ENSURE(b.dev < 0.02);
    ENSURE(undamped_vibration(100000, 0.5, 0, &a));
    ENSURE(a.dev > 15 * b.dev && a.dev < 35 * b.dev);
}

/* The default scene's step (cfl 0.5) and neighbour term, undamped, 1e6
 * steps: velocity Verlet's energy error oscillates (its largest excursion,
 * ~20% at cfl 0.5, is already reached in the first 2e4 steps) and stays
 * bounded.  Over 1e6 steps the mean moves as the vibration's energy passes
 * between modes whose O(dt^2) errors differ, and the lagging neighbour term
 * dissipates (verlet_energy_second_order above): over 14 initial stretches
 * from 0.993 to 1.015 the mean moved by -13% to +1.9% of e0 and the
 * excursion grew by up to 1.8x (the large losses from stretches within
 * 0.2% of 1, whose e0 is small); from 1.01 (here) +4.6e-4 in double and
 * +5.0e-3 in float, and within 1.9% and 1.17x from every stretch beyond
 * 0.4%, both builds.  So this run's mean is chaotic at the round-off level
 * (a change of the last bits moved the float one from 0.5% to 1.8%), and
 * the bounds below are the measured spread with a margin: what the test
 * guards is a run that gains energy without bound or blows up.  ~5 s. */
static void undamped_million_steps(void)
{
    vib_energy r;
    ENSURE(alloc_once());
    ENSURE(undamped_vibration(1000000, 0.5, 1, &r));
    ENSURE(fabs(r.drift) < 0.04);
    ENSURE(r.dev < 0.3);
    ENSURE(r.dev <= 1.3 * r.dev_first);   /* bounded: no growth after 2e4 */
}


/* --- outputs: atomic, and refused before any work --- */

static int exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return 0;
    fclose(f);
    return 1;
}

/* An output directory that cannot be made (its parent is a regular file)
 * stops lce run before the mesh is read (the scene's mesh does not even
 * exist) with exit 3 and the directory's name. */
static void output_dir_unwritable_tiny(void)
{
    char args[1400], dir[600];
    const char *sc = scratch("uw.scene", "mesh = missing.lcem\nload = film\n"
                             "sample_every = 0.1\n");
    ENSURE(sc != NULL);
    ENSURE(scratch("uw_plain", "a file\n") != NULL);
    snprintf(dir, sizeof dir, "%s/uw_plain/out", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --out %s", sc, dir);
    ENSURE(cli(args) == 3);
    ENSURE(strstr(err_text, "uw_plain/out: output directory cannot be "
                  "created or is not writable") != NULL);
    ENSURE(strstr(err_text, "missing.lcem") == NULL);
    /* --out naming the regular file itself */
    snprintf(dir, sizeof dir, "%s/uw_plain", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --out %s", sc, dir);
    ENSURE(cli(args) == 3);
    ENSURE(strstr(err_text, "uw_plain: output directory cannot be "
                  "created or is not writable") != NULL);
    /* a directory that can be made is made only when the run starts: a
     * run refused before (here: the mesh is missing) leaves none of it */
    snprintf(dir, sizeof dir, "%s/uw_new/deep/er", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --out %s", sc, dir);
    ENSURE(cli(args) == 3);
    ENSURE(strstr(err_text, "missing.lcem") != NULL);
    snprintf(dir, sizeof dir, "%s/uw_new", lce_test_tmp);
    ENSURE(!exists(dir));
}

/* Writers go through PATH.tmp: while a CSV is open only the .tmp exists,
 * an abort leaves neither, a close leaves only PATH; a checkpoint write
 * leaves no .tmp behind. */
static void outputs_atomic_tiny(void)
{
    char path[600], tmp[700];
    lce_csv c;
    lce_obs o;
    lce_params p;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    lce_world_observe(wa, &o);
    snprintf(path, sizeof path, "%s/atomic.csv", lce_test_tmp);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    remove(path);
    ENSURE(lce_csv_open(&c, path, &hd) == LCE_OK);
    ENSURE(lce_csv_row(&c, &o, &hd) == LCE_OK);
    ENSURE(exists(tmp) && !exists(path));
    lce_csv_abort(&c);
    ENSURE(!exists(tmp) && !exists(path));
    ENSURE(lce_csv_open(&c, path, &hd) == LCE_OK);
    ENSURE(lce_csv_row(&c, &o, &hd) == LCE_OK);
    ENSURE(lce_csv_close(&c, &hd) == LCE_OK);
    ENSURE(!exists(tmp) && exists(path));
    /* PATH is a directory: the commit fails, and the directory stays
     * (an empty one too: no remove-and-retry on POSIX) */
    snprintf(path, sizeof path, "%s/atomic_dir", lce_test_tmp);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    ENSURE(lce_run_prepare_dir(path, &hd) == LCE_OK);
    ENSURE(lce_csv_open(&c, path, &hd) == LCE_OK);
    ENSURE(lce_csv_row(&c, &o, &hd) == LCE_OK);
    ENSURE(lce_csv_close(&c, &hd) == LCE_ERR_IO);
    ENSURE(strstr(hd.msg, "cannot rename to") != NULL);
    ENSURE(!exists(tmp) && exists(path));
    ENSURE(lce_run_prepare_dir(path, &hd) == LCE_OK); /* still a directory */
    snprintf(path, sizeof path, "%s/atomic.lcec", lce_test_tmp);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    ENSURE(lce_checkpoint_write(wa, NULL, NULL, path, &hd) == LCE_OK);
    ENSURE(exists(path) && !exists(tmp));
}

/* --- the fuzzers' corpora and regression inputs --- */

/* Feeds one file to its reader; returns the code (message in hd). */
static int feed(const char *kind, const char *path)
{
    static unsigned char buf[1 << 20];
    static lce_scene sc;
    FILE *f;
    size_t n;
    hd.msg[0] = '\0';
    if (strcmp(kind, "msh") == 0)
        return lce_msh_read(hm, path, NULL, &hd);
    f = fopen(path, "rb");
    if (f == NULL)
        return 1000;
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    if (strcmp(kind, "lcem") == 0)
        return lce_mesh_read_buffer(hm, buf, n, "regress", &hd);
    if (strcmp(kind, "scene") == 0) {
        buf[n] = 0;
        lce_scene_default(&sc);
        return lce_scene_parse(&sc, (const char *)buf, "regress", "", &hd);
    }
    if (strcmp(kind, "lcec") == 0) {
        /* the world of tests/fuzz/fuzz_checkpoint.c */
        lce_params p;
        int rc;
        if (lce_test_box(hm2, 2, 2, 1, 100e-6, 100e-6, 50e-6, 0.2) != 0)
            return 1001;
        lce_params_default(&p);
        p.load = LCE_LOAD_FILM;
        p.speed = 1.0;
        rc = lce_world_init(wa, hm2, &p, &hd);
        if (rc != LCE_OK)
            return 1002;
        return lce_checkpoint_read_buffer(wa, NULL, NULL, buf, n, "regress",
                                          &hd);
    }
    if (strcmp(kind, "report") == 0) {
        /* a run directory in one file (tests/fuzz/fuzz_report.c), through
         * `lce report`: its exit code as LCE_OK or an error, its message
         * into hd */
        char dir[300], args[400];
        int code;
        snprintf(dir, sizeof dir, "%s/fuzz_report", lce_test_tmp);
        if (lce_test_report_run(dir, buf, n) != 0)
            return 1004;
        snprintf(args, sizeof args, "report %s", dir);
        code = lce_test_cli(args, "fuzz_report");
        if (code < 0)
            return 1005;
        snprintf(hd.msg, sizeof hd.msg, "%.500s", lce_test_err);
        return code == 0 ? LCE_OK : code == 3 ? LCE_ERR_IO : LCE_ERR_PARSE;
    }
    return 1003;
}

/* tests/fuzz/LIST names every seed (expected to read: "ok") and every
 * regression input (a crash or hang the fuzzers found: expected to fail
 * cleanly, "err"), with its reader; "any" must read or fail with a
 * message; "seed" (the checkpoint seeds, which store lce_params_default)
 * must read or be refused only for the build-dependent last bits of the
 * time step, so a new parameter or default fails here until they are
 * regenerated. */
static void fuzz_corpus_replay(void)
{
    static char text[16384];
    char *line, *next;
    int n_ok = 0, n_err = 0, n_lines = 0;
    ENSURE(alloc_once());
    ENSURE(read_text("tests/fuzz/LIST", text, sizeof text) > 0);
    /* lines split by hand: feed() runs lce_test_cli, whose strtok would
     * restart a strtok here (it ended the loop after the first report) */
    for (line = text; line != NULL && *line != '\0'; line = next) {
        char want[8], kind[8], file[256], path[300];
        int rc;
        next = strchr(line, '\n');
        if (next != NULL)
            *next++ = '\0';
        if (line[0] == '#' || line[0] == '\0')
            continue;
        n_lines++;
        ENSURE(sscanf(line, "%7s %7s %255s", want, kind, file) == 3);
        snprintf(path, sizeof path, "tests/fuzz/%s", file);
        rc = feed(kind, path);
        ENSURE(rc < 1000);   /* the file exists and the kind is known */
        if (strcmp(want, "ok") == 0) {
            if (rc != LCE_OK)
                fprintf(stderr, "  %s: %s\n", path, hd.msg);
            ENSURE(rc == LCE_OK);
            n_ok++;
        } else if (strcmp(want, "err") == 0) {
            ENSURE(rc < 0 && hd.msg[0] != '\0');
            n_err++;
        } else if (strcmp(want, "seed") == 0) {
            /* a checkpoint seed: reads, or is refused only for the time
             * step, whose last bits depend on the build (the seeds are
             * written by the clang -O1 fuzz harness); a stale seed (a
             * parameter added or a default changed) fails here.  The
             * seeds hold 8-byte reals: a float build refuses them for
             * that, which is its right answer. */
            const int fine =
                rc == LCE_OK || strstr(hd.msg, "time step differs") != NULL ||
                (sizeof(lce_real) != 8 &&
                 strstr(hd.msg, "-byte reals, this build has 4") != NULL);
            if (!fine)
                fprintf(stderr, "  %s: %s (a stale checkpoint seed: "
                        "regenerate with LCE_FUZZ_SEED_DIR, "
                        "tests/fuzz/README.md)\n", path, hd.msg);
            ENSURE(fine);
        } else {   /* "any": reads, or fails with a message */
            ENSURE(strcmp(want, "any") == 0);
            ENSURE(rc == LCE_OK || (rc < 0 && hd.msg[0] != '\0'));
        }
    }
    ENSURE(n_ok >= 10);
    ENSURE(n_err >= 2);
    ENSURE(n_lines >= n_ok + n_err + 2);   /* and the two checkpoint seeds */
}


/* A tet whose volume is rounding noise (relative 1e-16: one node moved
 * onto the plane of a face) used to pass lce_mesh_validate and give a step
 * limit of 3.7e-22 s, after which lce run said only "needs more than 9e15
 * steps" (tests/fuzz/FOUND.md).  The reader now refuses it, naming the tet,
 * as the converter does. */
static void flat_tet_refused_tiny(void)
{
    size_t n = 0;
    double h = 50e-6;
    int32_t node = 2 + 5 * (1 + 3 * 1);
    ENSURE(alloc_once());
    ENSURE(lce_test_box(hm, 4, 2, 2, 200e-6, 100e-6, 100e-6, 0.0) == 0);
    ENSURE(lce_mesh_validate(hm, "flat", &hd) == LCE_OK);
    hm->x[node] += 0.5 * h;
    hm->y[node] -= 0.5 * h;
    ENSURE(lce_mesh_tet_volume(hm, 17) > 0);
    ENSURE(lce_mesh_tet_volume(hm, 17) < 1e-15 * h * h * h);
    ENSURE(lce_mesh_validate(hm, "flat", &hd) == LCE_ERR_GEOMETRY);
    ENSURE(strncmp(hd.msg, "flat: tet 17 is degenerate (volume ", 35) == 0);
    ENSURE(lce_mesh_write_buffer(hm, ck, sizeof ck, &n, &hd) != LCE_OK ||
           lce_mesh_read_buffer(hm2, ck, n, "flat", &hd) ==
               LCE_ERR_GEOMETRY);
    ENSURE(feed("lcem", "tests/fuzz/regress/flat_tet.lcem") ==
           LCE_ERR_GEOMETRY);
    ENSURE(strstr(hd.msg, "regress: tet 17 is degenerate") == hd.msg);
}

/* --- determinism --- */

/* The same world run twice gives the same hash; a change of one node by
 * one ulp gives another (so the hash can tell). */
static void determinism_hash_tiny(void)
{
    lce_params p;
    uint32_t h1, h2, h3;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    ENSURE(lce_world_step(wa, 500, &hd) == LCE_OK);
    h1 = world_hash(wa);
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    ENSURE(lce_world_step(wa, 500, &hd) == LCE_OK);
    h2 = world_hash(wa);
    ENSURE(h1 == h2);
    ENSURE(lce_world_init(wa, hm, &p, &hd) == LCE_OK);
    wa->x[12] = (lce_coord)nextafter((double)wa->x[12], 1.0);
    lce_world_rebase(wa);
    ENSURE(lce_world_step(wa, 500, &hd) == LCE_OK);
    h3 = world_hash(wa);
    ENSURE(h3 != h1);
}

const lce_test_case lce_suite_hard[] = {
    {"checkpoint_restart_bitwise_tiny", checkpoint_restart_bitwise_tiny},
    {"checkpoint_refuses_bad_tiny", checkpoint_refuses_bad_tiny},
    {"checkpoint_params_complete", checkpoint_params_complete},
    {"restart_series_bitwise_tiny", restart_series_bitwise_tiny},
    {"cutback_restart_tiny", cutback_restart_tiny},
    {"qs_restart_tiny", qs_restart_tiny},
    {"determinism_hash_tiny", determinism_hash_tiny},
    {"near_incompressible", near_incompressible},
    {"fast_pulling", fast_pulling},
    {"inversion_caught_tiny", inversion_caught_tiny},
    {"sliver_mesh", sliver_mesh},
    {"rotation_invariance_tiny", rotation_invariance_tiny},
    {"director_90_degenerate_tiny", director_90_degenerate_tiny},
    {"dt_around_limit_tiny", dt_around_limit_tiny},
    {"undamped_million_steps", undamped_million_steps},
    {"verlet_energy_second_order", verlet_energy_second_order},
    {"output_dir_unwritable_tiny", output_dir_unwritable_tiny},
    {"outputs_atomic_tiny", outputs_atomic_tiny},
    {"fuzz_corpus_replay", fuzz_corpus_replay},
    {"flat_tet_refused_tiny", flat_tet_refused_tiny},
    {NULL, NULL}};
