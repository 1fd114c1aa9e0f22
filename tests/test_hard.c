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

/* Recomputes both CRCs of an n-byte checkpoint image. */
static void fix_crcs(unsigned char *b, size_t n)
{
    put32(b + 60, lce_crc32(0, b, 60));
    put32(b + n - 4, lce_crc32(0, b, n - 4));
}

/* CRC-32 over the bytes of every state array of w (the determinism hash). */
static uint32_t world_hash(const lce_world *w)
{
    size_t nn = sizeof(lce_real) * (size_t)w->n_nodes;
    size_t nt = sizeof(lce_real) * (size_t)w->n_tets;
    uint32_t h = 0;
    h = lce_crc32(h, w->x, nn);
    h = lce_crc32(h, w->y, nn);
    h = lce_crc32(h, w->z, nn);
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
    size_t nn = sizeof(lce_real) * (size_t)a->n_nodes;
    size_t nt = sizeof(lce_real) * (size_t)a->n_tets;
    return a->n_nodes == b->n_nodes && a->n_tets == b->n_tets &&
           memcmp(a->x, b->x, nn) == 0 && memcmp(a->y, b->y, nn) == 0 &&
           memcmp(a->z, b->z, nn) == 0 && memcmp(a->vx, b->vx, nn) == 0 &&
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
    FILE *f = fopen(path, "rb");
    size_t n;
    if (f == NULL)
        return -1;
    n = fread(buf, 1, cap - 1, f);
    fclose(f);
    buf[n] = '\0';
    return (int)n;
}


/* --- the command line, in-process (as tests/test_scene.c does) --- */

static char err_text[4096], out_text[16384];

/* Runs `lce ARGS` (ARGS split at spaces); returns the exit code. */
static int cli(const char *args)
{
    static char buf[2048];
    char *argv[64];
    int argc = 0, code;
    char *p;
    char op[512], ep[512];
    FILE *out, *err;
    size_t n;
    snprintf(buf, sizeof buf, "lce %s", args);
    for (p = strtok(buf, " "); p != NULL && argc < 63; p = strtok(NULL, " "))
        argv[argc++] = p;
    argv[argc] = NULL;
    snprintf(op, sizeof op, "%s/hard_out.txt", lce_test_tmp);
    snprintf(ep, sizeof ep, "%s/hard_err.txt", lce_test_tmp);
    out = fopen(op, "w+b");
    err = fopen(ep, "w+b");
    if (out == NULL || err == NULL) {
        if (out)
            fclose(out);
        if (err)
            fclose(err);
        return -1000;
    }
    code = lce_cli_main_io(argc, argv, out, err);
    rewind(out);
    rewind(err);
    n = fread(out_text, 1, sizeof out_text - 1, out);
    out_text[n] = '\0';
    n = fread(err_text, 1, sizeof err_text - 1, err);
    err_text[n] = '\0';
    fclose(out);
    fclose(err);
    return code;
}

/* Writes text to lce_test_tmp/name; returns the path (static, two slots). */
static const char *scratch(const char *name, const char *text)
{
    static char path[2][512];
    static int k;
    FILE *f;
    char *p = path[k];
    k ^= 1;
    snprintf(p, 512, "%s/%s", lce_test_tmp, name);
    f = fopen(p, "wb");
    if (f == NULL)
        return NULL;
    fputs(text, f);
    fclose(f);
    return p;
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
    ENSURE(n == 64 + 8 * 30 + 8 * 11 + 72 * 30 + 24 * 48 + 4);
    ENSURE(lce_world_init(wb, hm, &p, &hd) == LCE_OK);
    ENSURE(lce_world_step(wb, 7, &hd) == LCE_OK);
    h = world_hash(wb);

    memcpy(ck2, ck, n); ck2[0] = 'X';
    ENSURE(refused(n, LCE_ERR_FORMAT, "bad magic", h));
    memcpy(ck2, ck, n); put32(ck2 + 8, 2); fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "checkpoint version 2; this build "
                   "reads version 1", h));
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
    memcpy(ck2, ck, n); ck2[44] = 1; fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_FORMAT, "reserved header byte 44", h));
    /* a NaN position with correct checksums */
    memcpy(ck2, ck, n);
    memset(ck2 + 64 + 8 * 30 + 8 * 11 + 8 * 3, 0xFF, 8);
    fix_crcs(ck2, n);
    ENSURE(refused(n, LCE_ERR_CORRUPT, "non-finite state value (entry 3",
                   h));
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
    cur.next_sample = 0.005;
    cur.next_img = 1;
    cur.next_vtk = 0;
    ENSURE(lce_checkpoint_write_buffer(wa, &rr, &cur, ck2, sizeof ck2,
                                       &n_run, &hd) == LCE_OK);
    ENSURE(n_run == n + 48 + 2 * 120);
    cur.sample_every = 0.005;
    ENSURE(lce_checkpoint_read_buffer(wb, &rr, &cur, ck2, n_run,
                                      "bad.lcec", &hd) == LCE_ERR_RANGE);
    ENSURE(strstr(hd.msg, "sample_every differs") != NULL);
    memset(&rr, 0, sizeof rr);
    cur.sample_every = 0.0025;
    ENSURE(lce_checkpoint_read_buffer(wb, &rr, &cur, ck2, n_run, "run",
                                      &hd) == LCE_OK);
    ENSURE(rr.n_rows == 2 && rr.rows[1].stress == 123.5);
    ENSURE(rr.steps == 40 && cur.next_img == 1 && cur.next_sample == 0.005);
    /* files: missing, and a write into a missing directory */
    ENSURE(lce_checkpoint_read(wb, NULL, NULL, "no/such/ck.lcec", &hd) ==
           LCE_ERR_IO);
    ENSURE(strcmp(hd.msg, "no/such/ck.lcec: cannot open checkpoint") == 0);
    ENSURE(lce_checkpoint_write(wa, NULL, NULL, "no/such/dir/ck.lcec",
                                &hd) == LCE_ERR_IO);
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
static void restart_series_bitwise_tiny(void)
{
    char args[2048], dir_a[600], dir_b[600], path[700];
    const char *sc;
    lce_params p;
    int na, nb, rows = 0, i;
    ENSURE(alloc_once());
    ENSURE(film_setup(hm, &p, 0.2));
    snprintf(path, sizeof path, "%s/rs_box.lcem", lce_test_tmp);
    ENSURE(lce_mesh_write(hm, path, &hd) == LCE_OK);
    sc = scratch("rs.scene", "mesh = rs_box.lcem\nload = film\nspeed = 1\n"
                 "strain_end = 0.02\nsample_every = 0.002\n"
                 "images_at = 0.004, 0.014\npng_width = 32\n");
    ENSURE(sc != NULL);
    snprintf(dir_a, sizeof dir_a, "%s/rs_a", lce_test_tmp);
    snprintf(dir_b, sizeof dir_b, "%s/rs_b", lce_test_tmp);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s", sc, dir_a);
    ENSURE(cli(args) == 0);
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "strain_end=0.01 --checkpoint-every 0.003", sc, dir_b);
    ENSURE(cli(args) == 0);
    /* resume into the same directory (its series.csv is expected) */
    snprintf(args, sizeof args, "run %s --quiet --out %s --restart "
             "%s/checkpoint.lcec", sc, dir_b, dir_b);
    i = cli(args);
    if (i != 0)
        fprintf(stderr, "  %s", err_text);
    ENSURE(i == 0);
    snprintf(path, sizeof path, "%s/series.csv", dir_a);
    na = read_text(path, txt_a, sizeof txt_a);
    snprintf(path, sizeof path, "%s/series.csv", dir_b);
    nb = read_text(path, txt_b, sizeof txt_b);
    ENSURE(na > 200 && na == nb);
    ENSURE(strcmp(txt_a, txt_b) == 0);
    for (i = 0; txt_a[i] != '\0'; i++)
        rows += txt_a[i] == '\n';
    ENSURE(rows == 12);   /* header + strains 0, 0.002, ..., 0.02 */
    snprintf(path, sizeof path, "%s/polariser_e0.014.png", dir_a);
    na = read_text(path, txt_a, sizeof txt_a);
    snprintf(path, sizeof path, "%s/polariser_e0.014.png", dir_b);
    nb = read_text(path, txt_b, sizeof txt_b);
    ENSURE(na > 50 && na == nb && memcmp(txt_a, txt_b, (size_t)na) == 0);
    /* checkpoints do not change a run: with them all the way, same CSV */
    snprintf(args, sizeof args, "run %s --quiet --force --out %s "
             "--checkpoint-every 0.0007", sc, dir_b);
    ENSURE(cli(args) == 0);
    snprintf(path, sizeof path, "%s/series.csv", dir_a);
    na = read_text(path, txt_a, sizeof txt_a);
    snprintf(path, sizeof path, "%s/series.csv", dir_b);
    nb = read_text(path, txt_b, sizeof txt_b);
    ENSURE(na == nb && strcmp(txt_a, txt_b) == 0);
    /* refusals: other parameters, a corrupt or missing checkpoint */
    snprintf(args, sizeof args, "run %s --quiet --out %s mu=6e5 --restart "
             "%s/checkpoint.lcec", sc, dir_b, dir_b);
    ENSURE(cli(args) == 2);
    ENSURE(strstr(err_text, "parameter 'mu' differs") != NULL);
    snprintf(args, sizeof args, "run %s --quiet --out %s --restart "
             "%s/none.lcec", sc, dir_b, dir_b);
    ENSURE(cli(args) == 3);
    ENSURE(strstr(err_text, "none.lcec: cannot open checkpoint") != NULL);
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
    ENSURE(strstr(err_text, "--checkpoint-every must be a number") != NULL);
    ENSURE(cli("run x.scene --restart") == 2);
    ENSURE(strstr(err_text, "--restart needs a checkpoint file") != NULL);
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
    wa->x[12] = (lce_real)nextafter((double)wa->x[12], 1.0);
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
    {"determinism_hash_tiny", determinism_hash_tiny},
    {NULL, NULL}};
