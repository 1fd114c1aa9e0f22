/*
 * fuzz_checkpoint.c -- libFuzzer harness for the checkpoint reader
 * (lce_checkpoint_read_buffer, include/lce/checkpoint.h).
 *
 * The world is a 2 x 2 x 1 box film (tests/test_util.c), restored from a
 * pristine copy after every input that loaded (a refused input must leave it untouched, which
 * is checked).  Each input is read as given and with both CRCs recomputed (so
 * mutations get past the checksums to the count, mesh, parameter and value
 * checks); a failed read must leave the world untouched, a good one must
 * step.  With LCE_FUZZ_SEED_DIR set, the initialiser writes two seeds (a
 * bare world checkpoint and one with a run section) into that directory.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lce/checkpoint.h"
#include "../test_util.c"

/* test_util.c's helpers refer to the suite's scratch directory, which
 * test_main.c (not linked here) defines. */
const char *lce_test_tmp = "build/fuzz";

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static lce_mesh m;
static lce_world w, w0;   /* the world, and its pristine copy */
static lce_params p;
static lce_run_result r;
static unsigned char img[1 << 20];
static lce_real x0[LCE_MAX_NODES];

/* Restores the pristine world (a copy: lce_world_init under ASan costs
 * ~30 ms, the copy of this small-capacity world well under 1 ms). */
static void fresh(void)
{
    memcpy(&w, &w0, sizeof w);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *dir = getenv("LCE_FUZZ_SEED_DIR");
    lce_diag d;
    (void)argc;
    (void)argv;
    if (lce_test_box(&m, 2, 2, 1, 100e-6, 100e-6, 50e-6, 0.2) != 0)
        abort();
    lce_params_default(&p);
    p.load = LCE_LOAD_FILM;
    p.speed = 1.0;
    if (lce_world_init(&w0, &m, &p, &d) != LCE_OK)
        abort();
    fresh();
    memcpy(x0, w.x, sizeof(lce_real) * (size_t)w.n_nodes);
    if (dir != NULL) {
        char path[512];
        lce_ckpt_cursor c;
        if (lce_world_step(&w, 30, &d) != LCE_OK)
            abort();
        snprintf(path, sizeof path, "%s/bare.lcec", dir);
        if (lce_checkpoint_write(&w, NULL, NULL, path, &d) != LCE_OK)
            abort();
        r.n_rows = 2;
        lce_world_observe(&w, &r.rows[0]);
        r.rows[1] = r.rows[0];
        c.sample_every = 0.0025;
        c.next_sample = 0.005;
        c.next_img = 1;
        c.next_vtk = 0;
        snprintf(path, sizeof path, "%s/run.lcec", dir);
        if (lce_checkpoint_write(&w, &r, &c, path, &d) != LCE_OK)
            abort();
        fresh();
    }
    return 0;
}

static void one(const uint8_t *data, size_t size)
{
    lce_diag d;
    lce_ckpt_cursor c;
    int rc, with_run = size > 0 && (data[size - 1] & 1);
    c.sample_every = 0.0025;
    d.msg[0] = '\0';
    rc = lce_checkpoint_read_buffer(&w, with_run ? &r : NULL,
                                    with_run ? &c : NULL, data, size,
                                    "fuzz", &d);
    if (rc != LCE_OK) {
        if (d.msg[0] == '\0' || w.step != 0 ||
            memcmp(x0, w.x, sizeof(lce_real) * (size_t)w.n_nodes) != 0)
            abort();   /* refused: a message, and the world untouched */
        return;
    }
    (void)lce_world_step(&w, 3, &d);
    fresh();
}

static void put32(unsigned char *q, uint32_t v)
{
    q[0] = (unsigned char)v;
    q[1] = (unsigned char)(v >> 8);
    q[2] = (unsigned char)(v >> 16);
    q[3] = (unsigned char)(v >> 24);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > sizeof img)
        return 0;
    one(data, size);
    if (size >= 68) {
        memcpy(img, data, size);
        put32(img + 60, lce_crc32(0, img, 60));
        put32(img + size - 4, lce_crc32(0, img, size - 4));
        one(img, size);
    }
    return 0;
}
