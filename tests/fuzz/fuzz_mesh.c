/*
 * fuzz_mesh.c -- libFuzzer harness for the .lcem reader
 * (lce_mesh_read_buffer, include/lce/mesh.h).
 *
 * Each input is read twice: as given (exercises the magic, version, header
 * CRC and file CRC checks) and with both CRCs recomputed (so mutations reach
 * the structural checks behind the checksum: counts, indices, volumes,
 * adjacency, group names).  A mesh that reads must survive a write/read
 * round trip unchanged and build a world without crashing.
 * Built by `make fuzz` with small capacities (see the Makefile).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "lce/mesh.h"
#include "lce/sim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static lce_mesh m, m2;
static lce_world w;
static unsigned char img[1 << 20], out[1 << 20];

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static void check_ok_mesh(void)
{
    lce_diag d;
    lce_params p;
    size_t n = 0;
    if (lce_mesh_write_buffer(&m, out, sizeof out, &n, &d) != LCE_OK)
        abort();   /* a mesh that was read must serialise */
    if (lce_mesh_read_buffer(&m2, out, n, "again", &d) != LCE_OK)
        abort();   /* and read back */
    if (m2.n_nodes != m.n_nodes || m2.n_tets != m.n_tets ||
        memcmp(m2.tet, m.tet, (size_t)m.n_tets * 16) != 0 ||
        memcmp(m2.x, m.x, (size_t)m.n_nodes * 8) != 0)
        abort();
    lce_params_default(&p);
    if (lce_world_init(&w, &m, &p, &d) == LCE_OK)
        (void)lce_world_step(&w, 2, &d);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    lce_diag d;
    int rc;
    if (size > sizeof img)
        return 0;
    rc = lce_mesh_read_buffer(&m, data, size, "fuzz", &d);
    if (rc == LCE_OK)
        check_ok_mesh();
    else if (m.n_nodes != 0 || m.n_tets != 0 || d.msg[0] == '\0')
        abort();   /* failure must leave the mesh empty, with a message */
    if (size >= 68) {
        memcpy(img, data, size);
        put32(img + 60, lce_crc32(0, img, 60));
        put32(img + size - 4, lce_crc32(0, img, size - 4));
        rc = lce_mesh_read_buffer(&m, img, size, "fuzz", &d);
        if (rc == LCE_OK)
            check_ok_mesh();
        else if (m.n_nodes != 0 || m.n_tets != 0 || d.msg[0] == '\0')
            abort();
    }
    return 0;
}
