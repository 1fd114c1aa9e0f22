/*
 * fuzz_msh.c -- libFuzzer harness for the gmsh MSH 2.2/4.1 reader
 * (lce_msh_read, include/lce/msh.h).  The reader has only a file API, so
 * the input is written to a scratch file first: LCE_FUZZ_TMP or
 * build/fuzz/input.msh (one fuzzer process at a time).  A mesh that reads
 * must also reorder (Hilbert) and serialise without error.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "lce/msh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static lce_mesh m;
static unsigned char out[1 << 22];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = getenv("LCE_FUZZ_TMP");
    lce_msh_report r;
    lce_diag d;
    FILE *f;
    int rc;
    size_t n;
    if (path == NULL)
        path = "build/fuzz/input.msh";
    f = fopen(path, "wb");
    if (f == NULL)
        abort();
    if (fwrite(data, 1, size, f) != size)
        abort();
    if (fclose(f) != 0)
        abort();
    d.msg[0] = '\0';
    rc = lce_msh_read(&m, path, &r, &d);
    if (rc != LCE_OK) {
        if (m.n_nodes != 0 || m.n_tets != 0 || d.msg[0] == '\0')
            abort();   /* failure: empty mesh and a message */
        return 0;
    }
    if (lce_mesh_validate(&m, "fuzz", &d) != LCE_OK)
        abort();       /* the reader promises a valid mesh */
    if (lce_mesh_reorder(&m, LCE_ORDER_HILBERT, 1u, &d) != LCE_OK)
        abort();
    if (lce_mesh_write_buffer(&m, out, sizeof out, &n, &d) != LCE_OK)
        abort();
    return 0;
}
