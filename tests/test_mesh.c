/*
 * test_mesh.c -- the mesh pipeline: .lcem format (round trip, committed
 * fixture against its byte layout, truncation / bit-flip sweeps, evil
 * files), adjacency against brute force, the gmsh 2.2 / 4.1 reader, node
 * reordering, `info`, and the capacity limits (tiny build).
 */
#include "test.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lce/mesh.h"
#include "lce/msh.h"
#include "test_util.h"

static lce_mesh ma, mb;
static unsigned char buf[1 << 16], evil[1 << 16];
static lce_diag diag;

static void path_of(char *out, size_t cap, const char *dir, const char *f)
{
    snprintf(out, cap, "%s/%s", dir, f);
}

/* Reads a whole file into b (cap bytes); returns its size or 0. */
static size_t slurp(const char *path, unsigned char *b, size_t cap)
{
    FILE *f = fopen(path, "rb");
    size_t n;
    if (f == NULL)
        return 0;
    n = fread(b, 1, cap, f);
    fclose(f);
    return n;
}

static int spit(const char *path, const void *b, size_t n)
{
    FILE *f = fopen(path, "wb");
    int ok;
    if (f == NULL)
        return 0;
    ok = fwrite(b, 1, n, f) == n;
    return fclose(f) == 0 && ok;
}

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static void set32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v & 0xFFu);
    p[1] = (unsigned char)((v >> 8) & 0xFFu);
    p[2] = (unsigned char)((v >> 16) & 0xFFu);
    p[3] = (unsigned char)((v >> 24) & 0xFFu);
}

/* Recomputes the header and whole-file CRCs of an n-byte image, so a
 * patched field reaches the check meant for it. */
static void fix_crcs(unsigned char *b, size_t n)
{
    set32(b + 60, lce_crc32(0, b, 60));
    set32(b + n - 4, lce_crc32(0, b, n - 4));
}

/* Field-by-field equality of two meshes (bitwise for coordinates). */
static int mesh_equal(const lce_mesh *a, const lce_mesh *b)
{
    size_t nn = (size_t)a->n_nodes, nt = (size_t)a->n_tets;
    int g;
    if (a->n_nodes != b->n_nodes || a->n_tets != b->n_tets ||
        a->n_groups != b->n_groups)
        return 0;
    if (memcmp(a->x, b->x, nn * sizeof(double)) != 0 ||
        memcmp(a->y, b->y, nn * sizeof(double)) != 0 ||
        memcmp(a->z, b->z, nn * sizeof(double)) != 0 ||
        memcmp(a->node_tags, b->node_tags, nn * 4) != 0 ||
        memcmp(a->tet, b->tet, nt * 16) != 0 ||
        memcmp(a->tet_group, b->tet_group, nt * 4) != 0 ||
        memcmp(a->adj, b->adj, nt * 16) != 0)
        return 0;
    for (g = 0; g < a->n_groups; g++)
        if (a->groups[g].id != b->groups[g].id ||
            a->groups[g].dim != b->groups[g].dim ||
            strcmp(a->groups[g].name, b->groups[g].name) != 0)
            return 0;
    return 1;
}

/* The two-tet mesh of tests/fixtures/two_tets.lcem (from odd_msh22.msh),
 * written out by hand from meshes/README.md. */
static void two_tets(lce_mesh *m)
{
    static const double X[5] = {0, 1e-3, 0, 0, 1e-3};
    static const double Y[5] = {0, 0, 1e-3, 0, 1e-3};
    static const double Z[5] = {0, 0, 0, 1e-3, 1e-3};
    static const char *names[4] = {"corner", "base", "soft", "hard"};
    static const int32_t ids[4] = {7, 1, 10, 11}, dims[4] = {0, 2, 3, 3};
    int i;
    memset(m, 0, sizeof *m);
    m->n_nodes = 5;
    m->n_tets = 2;
    m->n_groups = 4;
    for (i = 0; i < 5; i++) {
        m->x[i] = X[i];
        m->y[i] = Y[i];
        m->z[i] = Z[i];
    }
    m->node_tags[0] = 0xF;
    m->node_tags[1] = 0xE;
    m->node_tags[2] = 0xE;
    m->node_tags[3] = 0xC;
    m->node_tags[4] = 0x4;
    m->tet[0][0] = 0; m->tet[0][1] = 1; m->tet[0][2] = 2; m->tet[0][3] = 3;
    m->tet[1][0] = 1; m->tet[1][1] = 3; m->tet[1][2] = 4; m->tet[1][3] = 2;
    m->tet_group[0] = m->tet_group[1] = 2;
    for (i = 0; i < 4; i++)
        m->adj[0][i] = m->adj[1][i] = -1;
    m->adj[0][0] = 1;
    m->adj[1][2] = 0;
    for (i = 0; i < 4; i++) {
        m->groups[i].id = ids[i];
        m->groups[i].dim = dims[i];
        strcpy(m->groups[i].name, names[i]);
    }
}

static void test_two_tets_geometry(void)
{
    two_tets(&ma);
    /* tet 0: unit corner tet (1e-9/6); tet 1: det 2 -> 2e-9/6 */
    ENSURE_REL(lce_mesh_tet_volume(&ma, 0), 1e-9 / 6.0, 1e-12);
    ENSURE_REL(lce_mesh_tet_volume(&ma, 1), 2e-9 / 6.0, 1e-12);
    ENSURE_REL(lce_mesh_volume(&ma), 0.5e-9, 1e-12);
    ENSURE(lce_mesh_validate(&ma, "two", &diag) == LCE_OK);
    ENSURE(lce_mesh_group_find(&ma, "soft") == 2);
    ENSURE(lce_mesh_group_find(&ma, "hard") == 3);
    ENSURE(lce_mesh_group_find(&ma, "nope") == -1);
    ENSURE(lce_mesh_file_size(&ma) == 536);
    /* the CRC the format uses is the standard one (check value) */
    ENSURE(lce_crc32(0, "123456789", 9) == 0xCBF43926u);
}

static void test_round_trip(void)
{
    size_t n = 0;
    char p[512];
    two_tets(&ma);
    ENSURE(lce_mesh_write_buffer(&ma, buf, sizeof buf, &n, &diag) == LCE_OK);
    ENSURE(n == 536);
    memset(&mb, 0xA5, sizeof mb);
    ENSURE(lce_mesh_read_buffer(&mb, buf, n, "rt", &diag) == LCE_OK);
    ENSURE(mesh_equal(&ma, &mb));
    path_of(p, sizeof p, lce_test_tmp, "rt.lcem");
    ENSURE(lce_mesh_write(&ma, p, &diag) == LCE_OK);
    ENSURE(slurp(p, evil, sizeof evil) == n);
    ENSURE(memcmp(evil, buf, n) == 0);
    memset(&mb, 0, sizeof mb);
    ENSURE(lce_mesh_read(&mb, p, &diag) == LCE_OK);
    ENSURE(mesh_equal(&ma, &mb));
    /* a buffer one byte short is refused, nothing half-written matters */
    ENSURE(lce_mesh_write_buffer(&ma, buf, n - 1, &n, &diag) ==
           LCE_ERR_CAPACITY);
    /* a name with a control byte is not written */
    ma.groups[1].name[2] = '\n';
    ENSURE(lce_mesh_write_buffer(&ma, buf, sizeof buf, &n, &diag) ==
           LCE_ERR_FORMAT);
    ENSURE(strcmp(diag.msg, "mesh: group 1 name has byte 0x0a at 2 (names "
                  "are printable ASCII, 0x20..0x7e)") == 0);
}

/* The committed fixture against hard-coded offsets of meshes/README.md. */
static void test_fixture_bytes(void)
{
    char p[512];
    size_t n;
    path_of(p, sizeof p, lce_test_dir, "fixtures/two_tets.lcem");
    n = slurp(p, buf, sizeof buf);
    ENSURE(n == 536);
    ENSURE(memcmp(buf, "LCEMESH", 8) == 0);
    ENSURE(le32(buf + 8) == 1);     /* version */
    ENSURE(le32(buf + 12) == 64);   /* header_bytes */
    ENSURE(le32(buf + 16) == 5);    /* n_nodes */
    ENSURE(le32(buf + 20) == 2);    /* n_tets */
    ENSURE(le32(buf + 24) == 4);    /* n_groups */
    ENSURE(le32(buf + 28) == 1);    /* flags: adjacency */
    ENSURE(le32(buf + 60) == lce_crc32(0, buf, 60));
    ENSURE(le32(buf + 532) == lce_crc32(0, buf, 532));
    /* group 2 at 64 + 2*64: id 10, dim 3, "soft" */
    ENSURE(le32(buf + 192) == 10 && le32(buf + 196) == 3);
    ENSURE(memcmp(buf + 200, "soft\0", 5) == 0);
    /* coordinates at 320: node 1 x = 1e-3 = 0x3F50624DD2F1A9FC */
    ENSURE(buf[344] == 0xFC && buf[345] == 0xA9 && buf[346] == 0xF1 &&
           buf[347] == 0xD2 && buf[348] == 0x4D && buf[349] == 0x62 &&
           buf[350] == 0x50 && buf[351] == 0x3F);
    /* node tags at 320 + 24*5 = 440 */
    ENSURE(le32(buf + 440) == 0xF && le32(buf + 456) == 0x4);
    /* tets at 460: tet 1 = 1 3 4 2 at 476 */
    ENSURE(le32(buf + 476) == 1 && le32(buf + 480) == 3 &&
           le32(buf + 484) == 4 && le32(buf + 488) == 2);
    /* tet groups at 492, adjacency at 500 */
    ENSURE(le32(buf + 492) == 2 && le32(buf + 496) == 2);
    ENSURE(le32(buf + 500) == 1 && le32(buf + 504) == 0xFFFFFFFFu);
    ENSURE(le32(buf + 524) == 0 && le32(buf + 528) == 0xFFFFFFFFu);
    ENSURE(lce_mesh_read(&mb, p, &diag) == LCE_OK);
    two_tets(&ma);
    ENSURE(mesh_equal(&ma, &mb));
}

/* Every truncation and every single-bit flip of a valid image must fail
 * cleanly and leave the mesh empty. */
static void sweep(const unsigned char *img, size_t n, size_t stride,
                  int *fails)
{
    size_t k;
    for (k = 0; k < n; k++) {
        *fails += lce_mesh_read_buffer(&mb, img, k, "cut", &diag) < 0 &&
                  mb.n_tets == 0;
    }
    for (k = 0; k < n; k += stride) {
        int bit;
        for (bit = 0; bit < 8; bit += 7) {
            memcpy(evil, img, n);
            evil[k] ^= (unsigned char)(1u << bit);
            *fails += lce_mesh_read_buffer(&mb, evil, n, "flip", &diag) < 0 &&
                      mb.n_tets == 0;
        }
    }
}

static void test_corruption_sweep(void)
{
    size_t n = 0, k;
    int fails = 0;
    char p[512];
    two_tets(&ma);
    ENSURE(lce_mesh_write_buffer(&ma, buf, sizeof buf, &n, &diag) == LCE_OK);
    sweep(buf, n, 1, &fails);
    ENSURE(fails == (int)(n + 2 * n));
    /* trailing bytes */
    memcpy(evil, buf, n);
    evil[n] = 0;
    ENSURE(lce_mesh_read_buffer(&mb, evil, n + 1, "long", &diag) ==
           LCE_ERR_CORRUPT);
    ENSURE(strstr(diag.msg, "trailing") != NULL);
    /* the file reader too: every truncated file, and one with a tail */
    path_of(p, sizeof p, lce_test_tmp, "cut.lcem");
    fails = 0;
    for (k = 0; k <= n + 1; k++) {
        ENSURE(spit(p, evil, k));
        fails += lce_mesh_read(&mb, p, &diag) < 0 && mb.n_tets == 0;
    }
    ENSURE(fails == (int)(n + 1));   /* all but k == n */
    ENSURE(strstr(diag.msg, "trailing") != NULL);
}

/* A bigger committed mesh, bytes flipped at a stride. */
static void test_corruption_sweep_box(void)
{
    static unsigned char img[65536];
    char p[512];
    size_t n, k;
    int fails = 0, tries = 0;
    if (LCE_MAX_TETS < 624 || LCE_MAX_NODES < 227)
        return;   /* the tiny build: see tiny_capacity */
    path_of(p, sizeof p, lce_test_dir, "../meshes/box_small.lcem");
    n = slurp(p, img, sizeof img);
    ENSURE(n > 1000 && n < sizeof img);
    ENSURE(lce_mesh_read_buffer(&mb, img, n, "box", &diag) == LCE_OK);
    for (k = 0; k < n; k += 13) {
        memcpy(evil, img, n);
        evil[k] ^= 0x10;
        tries++;
        fails += lce_mesh_read_buffer(&mb, evil, n, "flip", &diag) < 0;
    }
    ENSURE(tries > 1000 && fails == tries);
    for (k = 0; k < n; k += 97) {
        tries++;
        fails += lce_mesh_read_buffer(&mb, img, k, "cut", &diag) < 0;
    }
    ENSURE(fails == tries);
}

/* Patch the image of two_tets, fix the CRCs, expect code and message. */
static int evil_read(size_t n, int code, const char *needle)
{
    int rc = lce_mesh_read_buffer(&mb, evil, n, "evil", &diag);
    if (rc != code || strstr(diag.msg, needle) == NULL ||
        strncmp(diag.msg, "evil: ", 6) != 0) {
        fprintf(stderr, "  got %d '%s', wanted %d '%s'\n", rc, diag.msg, code,
                needle);
        return 0;
    }
    return mb.n_tets == 0 && mb.n_nodes == 0;
}

static void test_evil_files(void)
{
    size_t n = 0;
    double nan_bits;
    uint64_t u;
    int k;
    two_tets(&ma);
    ENSURE(lce_mesh_write_buffer(&ma, buf, sizeof buf, &n, &diag) == LCE_OK);

    memcpy(evil, buf, n); evil[0] = 'X'; fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "bad magic"));
    memcpy(evil, buf, n); set32(evil + 8, 2); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "version 2"));
    memcpy(evil, buf, n); set32(evil + 8, 2);   /* CRC not fixed: version first */
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "version"));
    memcpy(evil, buf, n); evil[17] ^= 1;       /* n_nodes, stale header CRC */
    ENSURE(evil_read(n, LCE_ERR_CORRUPT, "header checksum"));
    memcpy(evil, buf, n); set32(evil + 20, (uint32_t)LCE_MAX_TETS + 1u);
    fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_CAPACITY, "make MAX_TETS="));
    memcpy(evil, buf, n); set32(evil + 16, (uint32_t)LCE_MAX_NODES + 1u);
    fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_CAPACITY, "make MAX_NODES="));
    memcpy(evil, buf, n); set32(evil + 24, 33); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_CAPACITY, "LCE_MAX_GROUPS"));
    memcpy(evil, buf, n); set32(evil + 28, 3); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "flags"));
    memcpy(evil, buf, n); evil[40] = 1; fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "reserved"));
    memcpy(evil, buf, n); set32(evil + 16, 6); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_CORRUPT, "header says 564"));
    /* whole-file CRC */
    memcpy(evil, buf, n); evil[300] ^= 0x40;
    ENSURE(evil_read(n, LCE_ERR_CORRUPT, "checksum mismatch"));
    /* tet 1 vertex 2 := 5 (n_nodes) */
    memcpy(evil, buf, n); set32(evil + 484, 5); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_RANGE, "tet 1 vertex 2 is node 5"));
    memcpy(evil, buf, n); set32(evil + 484, 0xFFFFFFF0u); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_RANGE, "tet 1 vertex 2"));
    /* NaN y of node 3 */
    u = 0x7FF8000000000000ull;
    memcpy(&nan_bits, &u, 8);
    ENSURE(nan_bits != nan_bits);
    memcpy(evil, buf, n);
    for (k = 0; k < 8; k++)
        evil[320 + 3 * 24 + 8 + k] = (unsigned char)(u >> (8 * k));
    fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_CORRUPT, "node 3 has a non-finite"));
    /* inverted tet 0: swap vertices 2 and 3 (adjacency is on face 0) */
    memcpy(evil, buf, n); set32(evil + 468, 3); set32(evil + 472, 2);
    fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_GEOMETRY, "tet 0 has reference volume -1.6"));
    /* repeated node */
    memcpy(evil, buf, n); set32(evil + 468, 0); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_GEOMETRY, "tet 0 repeats node 0"));
    /* asymmetric adjacency: tet 1 face 2 forgets tet 0 */
    memcpy(evil, buf, n); set32(evil + 524, 0xFFFFFFFFu); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_CORRUPT, "not symmetric: tet 0 face 0"));
    memcpy(evil, buf, n); set32(evil + 504, 1); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_CORRUPT, "not symmetric"));
    /* both sides of the shared face marked boundary: symmetric, but the
     * tets do share it (it read as two free faces, and no neighbour
     * term) */
    memcpy(evil, buf, n); set32(evil + 500, 0xFFFFFFFFu);
    set32(evil + 524, 0xFFFFFFFFu); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_CORRUPT, "tet 0 face 0 is marked boundary "
                     "(-1), but tet 1 shares it"));
    memcpy(evil, buf, n); set32(evil + 504, 2); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_RANGE, "tet 0 adjacency 1 is 2"));
    /* tag bit 4 with 4 groups; tet group 4 */
    memcpy(evil, buf, n); set32(evil + 456, 0x14); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_RANGE, "node 4 tag 0x00000014"));
    memcpy(evil, buf, n); set32(evil + 496, 4); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_RANGE, "tet 1 group 4"));
    /* group name without NUL in 48 bytes; junk after the NUL; dim 7 */
    memcpy(evil, buf, n); memset(evil + 200, 'a', 56); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT,
                     "group 2 name is not NUL-terminated within 48 bytes"));
    memcpy(evil, buf, n); evil[250] = 'z'; fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "group 2 name is not NUL-padded "
                     "(byte 58 of the record is not zero)"));
    /* names are printable ASCII: 0xFF first (once taken for the reader's
     * own bad-name marker), an escape, DEL */
    memcpy(evil, buf, n); evil[200] = (unsigned char)0xFF; fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "evil: group 2 name has byte 0xff at "
                     "0 (names are printable ASCII, 0x20..0x7e)"));
    memcpy(evil, buf, n); evil[201] = 0x1B; fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "group 2 name has byte 0x1b at 1"));
    memcpy(evil, buf, n); evil[203] = 0x7F; fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "group 2 name has byte 0x7f at 3"));
    memcpy(evil, buf, n); set32(evil + 196, 7); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_RANGE, "dimension 7"));
    /* duplicate group names */
    memcpy(evil, buf, n); memcpy(evil + 200, "base", 4); fix_crcs(evil, n);
    ENSURE(evil_read(n, LCE_ERR_FORMAT, "share the name 'base'"));
    /* the unpatched image still reads */
    ENSURE(lce_mesh_read_buffer(&mb, buf, n, "ok", &diag) == LCE_OK);
    ENSURE(lce_mesh_read(&mb, "no/such/file.lcem", &diag) == LCE_ERR_IO);
    ENSURE(strstr(diag.msg, "no/such/file.lcem: cannot open") != NULL);
    /* a directory opens (POSIX fopen) but does not read: an I/O error,
     * not "shorter than its magic" */
    /* a file cut at byte 600 says so (the reader had said 592, the start
     * of the field it was reading) */
    {
        char cut[600];
        static unsigned char whole[700];
        FILE *f = fopen("meshes/box_small.lcem", "rb"), *g;
        size_t got = f != NULL ? fread(whole, 1, sizeof whole, f) : 0;
        if (f != NULL)
            fclose(f);
        ENSURE(got == sizeof whole);
        snprintf(cut, sizeof cut, "%s/cut600.lcem", lce_test_tmp);
        g = fopen(cut, "wb");
        ENSURE(g != NULL);
        if (g != NULL) {
            ENSURE(fwrite(whole, 1, 600, g) == 600);
            fclose(g);
        }
        ENSURE(lce_mesh_read(&mb, cut, &diag) == LCE_ERR_CORRUPT);
        ENSURE(strstr(diag.msg, "cut600.lcem: truncated: file ends at byte "
                      "600, header says 29080 bytes") != NULL);
    }
    ENSURE(lce_mesh_read(&mb, "meshes", &diag) == LCE_ERR_IO);
    ENSURE(strcmp(diag.msg, "meshes: read error (not a regular file, or "
                            "the device failed)") == 0);
}

/* Independent O(n^2) face matching. */
static int brute_adjacency_matches(const lce_mesh *m)
{
    int32_t t, u;
    for (t = 0; t < m->n_tets; t++) {
        int k;
        for (k = 0; k < 4; k++) {
            int32_t want = -1;
            for (u = 0; u < m->n_tets; u++) {
                int j, shared = 0;
                if (u == t)
                    continue;
                for (j = 0; j < 4; j++) {
                    int i;
                    if (j == k)
                        continue;
                    for (i = 0; i < 4; i++)
                        shared += m->tet[u][i] == m->tet[t][j];
                }
                if (shared == 3)
                    want = u;
            }
            if (m->adj[t][k] != want)
                return 0;
        }
    }
    return 1;
}

static void read_fixture_msh(const char *name, lce_mesh *m,
                             lce_msh_report *r, int *rc)
{
    char p[512];
    path_of(p, sizeof p, lce_test_dir, name);
    *rc = lce_msh_read(m, p, r, &diag);
    if (*rc != LCE_OK)
        fprintf(stderr, "  %s\n", diag.msg);
}

/* Sum of boundary-face areas, and of those whose nodes all carry bit g. */
static double boundary_area(const lce_mesh *m, int g)
{
    double s = 0.0;
    int32_t t;
    for (t = 0; t < m->n_tets; t++) {
        int k;
        for (k = 0; k < 4; k++) {
            int32_t f[3];
            int j, n = 0;
            double ax, ay, az, bx, by, bz, cx, cy, cz;
            if (m->adj[t][k] >= 0)
                continue;
            for (j = 0; j < 4; j++)
                if (j != k)
                    f[n++] = m->tet[t][j];
            if (g >= 0 && !(m->node_tags[f[0]] & m->node_tags[f[1]] &
                            m->node_tags[f[2]] & (1u << g)))
                continue;
            ax = m->x[f[1]] - m->x[f[0]]; ay = m->y[f[1]] - m->y[f[0]];
            az = m->z[f[1]] - m->z[f[0]]; bx = m->x[f[2]] - m->x[f[0]];
            by = m->y[f[2]] - m->y[f[0]]; bz = m->z[f[2]] - m->z[f[0]];
            cx = ay * bz - az * by; cy = az * bx - ax * bz;
            cz = ax * by - ay * bx;
            s += 0.5 * sqrt(cx * cx + cy * cy + cz * cz);
        }
    }
    return s;
}

/* The gmsh cube (100 um, 14 nodes, 24 tets, 8 clamp triangles, counted in
 * tests/fixtures/cube_msh22.msh) in both formats. */
static void test_msh_cube_both_versions(void)
{
    lce_msh_report r;
    int rc, g, i, nl = 0;
    read_fixture_msh("fixtures/cube_msh22.msh", &ma, &r, &rc);
    ENSURE(rc == LCE_OK);
    ENSURE(r.version == 22);
    ENSURE(r.file_nodes == 14 && r.file_elements == 32);
    ENSURE(ma.n_nodes == 14 && ma.n_tets == 24 && r.tets == 24);
    ENSURE(r.skipped[2] == 8 && r.unused_nodes == 0);
    ENSURE_REL(lce_mesh_volume(&ma), 1e-12, 1e-12);   /* (100 um)^3 */
    ENSURE(ma.n_groups == 3);
    ENSURE(strcmp(ma.groups[0].name, "clamp_left") == 0);
    ENSURE(ma.groups[2].dim == 3 && ma.groups[2].id == 3);
    g = lce_mesh_group_find(&ma, "clamp_left");
    ENSURE(g == 0);
    for (i = 0; i < ma.n_nodes; i++) {
        int on = (ma.node_tags[i] >> g) & 1u;
        ENSURE(on == (ma.x[i] == -5e-5));
        nl += on;
        ENSURE(ma.node_tags[i] & 4u);   /* every node is in "cube" */
    }
    ENSURE(nl == 5);   /* 4 corners + the face centre */
    for (i = 0; i < ma.n_tets; i++) {
        ENSURE(lce_mesh_tet_volume(&ma, i) > 0.0);
        ENSURE(ma.tet_group[i] == 2);
    }
    ENSURE(brute_adjacency_matches(&ma));
    ENSURE_REL(boundary_area(&ma, -1), 6e-8, 1e-12);
    ENSURE_REL(boundary_area(&ma, 0), 1e-8, 1e-12);
    ENSURE_REL(boundary_area(&ma, 1), 1e-8, 1e-12);
    read_fixture_msh("fixtures/cube_msh41.msh", &mb, &r, &rc);
    ENSURE(rc == LCE_OK);
    ENSURE(r.version == 41 && r.tets == 24 && r.skipped[2] == 8);
    ENSURE(mesh_equal(&ma, &mb));
}

/* The hand-written 2.2 file: sparse, unsorted tags, an unused node, an
 * inverted tet, a doubled tet, CRLF lines, a $Comments section. */
static void test_msh_odd(void)
{
    lce_msh_report r;
    int rc;
    read_fixture_msh("fixtures/odd_msh22.msh", &ma, &r, &rc);
    ENSURE(rc == LCE_OK);
    ENSURE(r.file_nodes == 6 && r.file_elements == 6);
    ENSURE(r.tets == 2 && r.flipped == 1 && r.duplicates == 1);
    ENSURE(r.unused_nodes == 1);
    ENSURE(r.skipped[1] == 1 && r.skipped[2] == 1 && r.skipped[15] == 1);
    two_tets(&mb);
    ENSURE(mesh_equal(&ma, &mb));
    ENSURE_REL(lce_mesh_volume(&ma), 0.5e-9, 1e-12);
}

/* Writes text to a scratch .msh and converts it (report into r, which may
 * be NULL); returns the code. */
static int msh_text_r(const char *text, lce_msh_report *r)
{
    char p[512];
    path_of(p, sizeof p, lce_test_tmp, "t.msh");
    if (!spit(p, text, strlen(text)))
        return 99;
    return lce_msh_read(&ma, p, r, &diag);
}

static int msh_text(const char *text) { return msh_text_r(text, NULL); }

#define HEAD22 "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
#define NODES22 "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"

static void test_msh_errors(void)
{
    static char big[LCE_MSH_LINE + 200];
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 4 2 0 1 1 2 3 4\n"
                    "$EndElements\n") == LCE_OK);
    ENSURE(ma.n_tets == 1 && ma.n_groups == 0 && ma.tet_group[0] == -1);
    ENSURE_REL(lce_mesh_volume(&ma), 1.0 / 6.0, 1e-14);
    /* degenerate: node 4 in the plane of 1-2-3 */
    ENSURE(msh_text(HEAD22 "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 1 1 0\n"
                    "$EndNodes\n$Elements\n1\n9 4 2 0 1 1 2 3 4\n"
                    "$EndElements\n") == LCE_ERR_GEOMETRY);
    ENSURE(strstr(diag.msg, "t.msh:13: element 9 is a degenerate") != NULL);
    ENSURE(ma.n_tets == 0);
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 4 2 0 1 1 2 3 5\n"
                    "$EndElements\n") == LCE_ERR_RANGE);
    ENSURE(strstr(diag.msg, "undefined node 5") != NULL);
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 4 2 0 1 1 2 3\n"
                    "$EndElements\n") == LCE_ERR_PARSE);
    ENSURE(strstr(diag.msg, "has 3 nodes") != NULL);
    ENSURE(msh_text("$MeshFormat\n4.1 1 8\n$EndMeshFormat\n") ==
           LCE_ERR_FORMAT);
    ENSURE(strstr(diag.msg, "binary") != NULL);
    ENSURE(msh_text("$MeshFormat\n3 0 8\n$EndMeshFormat\n") ==
           LCE_ERR_FORMAT);
    ENSURE(strstr(diag.msg, "t.msh:2: MSH version 3") != NULL);
    ENSURE(msh_text("hello\n") == LCE_ERR_FORMAT);
    ENSURE(msh_text("") == LCE_ERR_FORMAT);
    ENSURE(msh_text(HEAD22 "$Nodes\n4\n1 0 0 0\n2 1x 0 0\n") ==
           LCE_ERR_PARSE);
    ENSURE(strstr(diag.msg, "t.msh:7: x coordinate is not a number") != NULL);
    ENSURE(msh_text(HEAD22 "$Nodes\n1\n1 0 0 1e999\n$EndNodes\n") ==
           LCE_ERR_RANGE);
    ENSURE(msh_text(HEAD22 "$Nodes\n1\n1 0 0 nan\n$EndNodes\n") ==
           LCE_ERR_RANGE);
    ENSURE(msh_text(HEAD22 "$Nodes\n2\n1 0 0 0\n1 1 0 0\n$EndNodes\n") ==
           LCE_ERR_PARSE);
    ENSURE(strstr(diag.msg, "node tag 1 defined twice") != NULL);
    ENSURE(msh_text(HEAD22 "$Nodes\n99999999999\n") == LCE_ERR_RANGE);
    ENSURE(msh_text(HEAD22 "$Nodes\n2000000000\n") == LCE_ERR_CAPACITY);
    ENSURE(strstr(diag.msg, "MAX_MSH_ENTRIES") != NULL);
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 4 2 0 1 1 2 3 4\n") ==
           LCE_ERR_PARSE);
    ENSURE(strstr(diag.msg, "ends inside $EndElements") != NULL);
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 77 2 0 1 1 2 3 4\n"
                    "$EndElements\n") == LCE_ERR_PARSE);
    ENSURE(strstr(diag.msg, "unknown type 77") != NULL);
    ENSURE(msh_text(HEAD22 "$Elements\n0\n$EndElements\n") == LCE_ERR_PARSE);
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n0\n$EndElements\n") ==
           LCE_ERR_FORMAT);
    ENSURE(strstr(diag.msg, "no linear tetrahedra") != NULL);
    ENSURE(msh_text(HEAD22 "garbage\n") == LCE_ERR_PARSE);
    ENSURE(msh_text(HEAD22 "$PhysicalNames\n1\n3 1 \"" "abcdefghijabcdefghij"
                    "abcdefghijabcdefghijabcdefghij\"\n$EndPhysicalNames\n") ==
           LCE_ERR_RANGE);
    ENSURE(strstr(diag.msg, "1..47 characters") != NULL);
    /* a line longer than LCE_MSH_LINE */
    strcpy(big, HEAD22 "$Comments\n");
    memset(big + strlen(big), 'a', LCE_MSH_LINE + 10);
    big[sizeof big - 1] = 0;
    ENSURE(msh_text(big) == LCE_ERR_PARSE);
    ENSURE(strstr(diag.msg, "t.msh:5: line longer than") != NULL);
    /* every prefix (by lines) of the 4.1 cube fails cleanly or is whole */
    {
        static char text[16384];
        char p[512];
        size_t n, k;
        int ok = 0, bad = 0;
        path_of(p, sizeof p, lce_test_dir, "fixtures/cube_msh41.msh");
        n = slurp(p, (unsigned char *)text, sizeof text - 1);
        ENSURE(n > 1000);
        for (k = 0; k < n; k++) {
            char c;
            if (text[k] != '\n')
                continue;
            c = text[k + 1];
            text[k + 1] = 0;
            if (msh_text(text) == LCE_OK)
                ok++;
            else
                bad += ma.n_tets == 0;
            text[k + 1] = c;
        }
        ENSURE(ok == 1);      /* only the complete file ($EndElements ...) */
        ENSURE(bad == 122);   /* 123 lines in the file */
    }
}

/* diag.msg ends with "/t.msh" + tail: the whole message after the path. */
static int msg_is(const char *tail)
{
    size_t n = strlen(diag.msg), k = strlen(tail);
    if (n >= k + 6 && strcmp(diag.msg + n - k, tail) == 0 &&
        strncmp(diag.msg + n - k - 6, "/t.msh", 6) == 0)
        return 1;
    fprintf(stderr, "  got '%s', wanted '.../t.msh%s'\n", diag.msg, tail);
    return 0;
}

/* A one-tet MSH 4.1 file; BLOCK is its element block header (line 22). */
#define MSH41(BLOCK)                                                       \
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"                               \
    "$Entities\n0 0 0 1\n1 0 0 0 1 1 1 1 3 0\n$EndEntities\n"             \
    "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"  \
    "$EndNodes\n$Elements\n1 1 1 1\n" BLOCK "\n1 1 2 3 4\n$EndElements\n"
#define NODES22_6 "$Nodes\n6\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"       \
    "5 1 1 1\n6 2 2 2\n$EndNodes\n"

/* The refusals added after the review of the converter: every message
 * names the file and line and quotes only the offending token. */
static void test_msh_refusals(void)
{
    lce_msh_report r;
    /* the 4.1 file itself is good: the group comes from entity 1 */
    ENSURE(msh_text(MSH41("3 1 4 1")) == LCE_OK);
    ENSURE(ma.n_tets == 1 && ma.n_groups == 1 && ma.tet_group[0] == 0);
    ENSURE(strcmp(ma.groups[0].name, "physical_3_3") == 0);
    /* an unknown type is refused in 4.1 as in 2.2 (76..78: unused) */
    ENSURE(msh_text(MSH41("3 1 77 1")) == LCE_ERR_PARSE);
    ENSURE(msg_is(":22: element block has unknown type 77"));
    ENSURE(ma.n_tets == 0);
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 76 2 0 1 1 2 3 4\n"
                    "$EndElements\n") == LCE_ERR_PARSE);
    ENSURE(msg_is(":13: element 1 has unknown type 76"));
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 141 2 0 1 1\n"
                    "$EndElements\n") == LCE_ERR_PARSE);
    ENSURE(msg_is(":13: element 1 has unknown type 141"));
    /* a known type above 31 (84, a 1-node line of dimension 1) is skipped
     * in both, its node tagged with its group of dimension 1 */
    ENSURE(msh_text_r(HEAD22 NODES22 "$Elements\n2\n1 4 2 0 1 1 2 3 4\n"
                      "2 84 2 5 1 2\n$EndElements\n", &r) == LCE_OK);
    ENSURE(r.skipped[84] == 1 && ma.n_groups == 1 && ma.groups[0].dim == 1);
    ENSURE(strcmp(ma.groups[0].name, "physical_1_5") == 0);
    ENSURE(ma.node_tags[1] == 1u && ma.node_tags[0] == 0u);
    /* a skipped element still tags its nodes, so its node count is
     * checked (a 3-node triangle with 6 nodes tagged 3 nodes too many) */
    ENSURE(msh_text(HEAD22 NODES22_6 "$Elements\n2\n1 4 2 0 1 1 2 3 4\n"
                    "2 2 2 5 1 1 2 3 4 5 6\n$EndElements\n") == LCE_ERR_PARSE);
    ENSURE(msg_is(":16: element 2 (gmsh type 2, 3 nodes) has 6 nodes"));
    /* volume elements other than the linear tet would leave holes */
    ENSURE(msh_text(HEAD22 NODES22_6 "$Elements\n2\n1 4 2 0 1 1 2 3 4\n"
                    "2 6 2 0 1 1 2 3 4 5 6\n$EndElements\n") ==
           LCE_ERR_FORMAT);
    ENSURE(msg_is(":16: element 2 is a volume element of gmsh type 6; only "
                  "4-node tets (type 4) are read (mesh with Mesh.ElementOrder"
                  " = 1 and no recombination)"));
    /* a block whose entity $Entities does not list would lose its groups */
    ENSURE(msh_text(MSH41("3 2 4 1")) == LCE_ERR_PARSE);
    ENSURE(msg_is(":22: element block entity 2 of dimension 3 is not in "
                  "$Entities"));
    ENSURE(msh_text(MSH41("2 1 4 1")) == LCE_ERR_PARSE);
    ENSURE(msg_is(":22: element block entity 1 of dimension 2 is not in "
                  "$Entities"));
    /* range errors quote the token, not the rest of the line */
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 0 2 0 1 1 2 3 4\n"
                    "$EndElements\n") == LCE_ERR_RANGE);
    ENSURE(msg_is(":13: element type 0 outside 1..1000"));
    ENSURE(msh_text(HEAD22 "$Nodes\n1\n1 0 0 1e999 7\n$EndNodes\n") ==
           LCE_ERR_RANGE);
    ENSURE(msg_is(":6: z coordinate 1e999 is not a finite number"));
    /* a tet repeated later, three tets on one face: gmsh element and line */
    ENSURE(msh_text(HEAD22 NODES22_6 "$Elements\n3\n1 4 2 0 1 1 2 3 4\n"
                    "2 4 2 0 1 2 3 4 5\n3 4 2 0 1 4 3 2 1\n$EndElements\n")
           == LCE_ERR_GEOMETRY);
    ENSURE(msg_is(":17: element 3 has the same four nodes as element 1 "
                  "(line 15)"));
    ENSURE(ma.n_tets == 0);
    ENSURE(msh_text(HEAD22 NODES22_6 "$Elements\n3\n1 4 2 0 1 1 2 3 4\n"
                    "2 4 2 0 1 2 3 4 5\n3 4 2 0 1 2 3 4 6\n$EndElements\n")
           == LCE_ERR_GEOMETRY);
    ENSURE(msg_is(":17: element 3 shares a face with elements 1 (line 15) "
                  "and 2 (line 16): three tets on one face (non-manifold)"));
    /* group names: printable ASCII (lce info prints them; 0xFF once
     * converted and then read as the reader's bad-name marker) */
    ENSURE(msh_text(HEAD22 "$PhysicalNames\n1\n3 1 \"\xff" "cube\"\n"
                    "$EndPhysicalNames\n") == LCE_ERR_PARSE);
    ENSURE(msg_is(":6: physical name has byte 0xff at 0 (names are "
                  "printable ASCII, 0x20..0x7e)"));
    ENSURE(msh_text(HEAD22 "$PhysicalNames\n1\n3 1 \"a\tb\"\n"
                    "$EndPhysicalNames\n") == LCE_ERR_PARSE);
    ENSURE(msg_is(":6: physical name has byte 0x09 at 1 (names are "
                  "printable ASCII, 0x20..0x7e)"));
    ENSURE(msh_text(HEAD22 "$PhysicalNames\n1\n3 1 \"caf\xc3\xa9\"\n"
                    "$EndPhysicalNames\n") == LCE_ERR_PARSE);
    ENSURE(msg_is(":6: physical name has byte 0xc3 at 3 (names are "
                  "printable ASCII, 0x20..0x7e)"));
}

/* --- the msh2lce program itself (exit codes, stdout) --- */

static char m2l_out[4096], m2l_err[2048];

/* Reads a scratch file of lce_test_tmp into b (a string). */
static void slurp_tmp(const char *name, char *b, size_t cap)
{
    char p[512];
    size_t n;
    path_of(p, sizeof p, lce_test_tmp, name);
    n = slurp(p, (unsigned char *)b, cap - 1);
    b[n] = 0;
}

/* Runs the built converter (BUILD/msh2lce, next to lce_test_tmp) through
 * the shell with ARGS, stdout into m2l_out (or to stdout_to if not NULL),
 * stderr into m2l_err.  Returns its exit code; -1 where there is no
 * msh2lce (the asan / valgrind builds make lce_test alone) or no shell. */
static int msh2lce(const char *args, const char *stdout_to)
{
    char exe[512], cmd[2048], rc[32];
    FILE *f;
    snprintf(exe, sizeof exe, "%s/../msh2lce", lce_test_tmp);
    f = fopen(exe, "rb");
    if (f == NULL || system(NULL) == 0) {
        if (f != NULL)
            fclose(f);
        fprintf(stderr, "  (no %s: msh2lce checks skipped)\n", exe);
        return -1;
    }
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "%s %s >%s%s 2>%s/m2l_err.txt; echo $? >%s/m2l_rc.txt", exe,
             args, stdout_to != NULL ? "" : lce_test_tmp,
             stdout_to != NULL ? stdout_to : "/m2l_out.txt", lce_test_tmp,
             lce_test_tmp);
    (void)system(cmd);
    slurp_tmp("m2l_out.txt", m2l_out, sizeof m2l_out);
    slurp_tmp("m2l_err.txt", m2l_err, sizeof m2l_err);
    slurp_tmp("m2l_rc.txt", rc, sizeof rc);
    return rc[0] >= '0' && rc[0] <= '9' ? atoi(rc) : -2;
}

/* tools/msh2lce.1 keeps step with `msh2lce --help`: every option and
 * key= token of the help appears in the page. */
static void test_man_page_msh2lce(void)
{
    static char man[16384];
    char missing[64];
    int c;
    if (msh2lce("--help", NULL) < 0)
        return;
    ENSURE(lce_test_man_text("tools/msh2lce.1", man, sizeof man) > 500);
    ENSURE(strstr(man, ".TH MSH2LCE 1") != NULL);
    c = lce_test_man_covers(m2l_out, man, missing, sizeof missing);
    if (c < 0)
        fprintf(stderr, "  msh2lce.1 lacks '%s'\n", missing);
    ENSURE(c >= 3);   /* --no-reorder, --bench-order, --help */
}

/* m2l_err is exactly "msh2lce: " + tail + newline: one line. */
static int err_is(const char *tail)
{
    size_t k = strlen(tail);
    if (strncmp(m2l_err, "msh2lce: ", 9) == 0 &&
        strncmp(m2l_err + 9, tail, k) == 0 && strcmp(m2l_err + 9 + k, "\n")
        == 0)
        return 1;
    fprintf(stderr, "  got '%s', wanted 'msh2lce: %s'\n", m2l_err, tail);
    return 0;
}

static int exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f != NULL)
        fclose(f);
    return f != NULL;
}

/* Exit codes as lce's (0, 2 bad input or usage, 3 I/O); one-line errors
 * naming the argument; nothing replaced or half-written on failure. */
static void test_msh2lce_cli(void)
{
    char args[1400], out[512], dir[512], probe[1200];
    const char *cube = "tests/fixtures/cube_msh41.msh";
    if (msh2lce("--help", NULL) < 0)
        return;
    ENSURE(msh2lce("--help", NULL) == 0);
    ENSURE(strncmp(m2l_out, "usage: msh2lce [--no-reorder] IN.msh OUT.lcem",
                   45) == 0 && m2l_err[0] == 0);
    path_of(out, sizeof out, lce_test_tmp, "cli.lcem");
    snprintf(args, sizeof args, "%s %s", cube, out);
    ENSURE(msh2lce(args, NULL) == 0);
    ENSURE(strstr(m2l_out, "kept 24 linear tets") != NULL && m2l_err[0] == 0);
    ENSURE(lce_mesh_read(&mb, out, &diag) == LCE_OK && mb.n_tets == 24);
    /* usage: one line naming the argument */
    ENSURE(msh2lce("-x a b", NULL) == 2);
    ENSURE(err_is("unknown option '-x' (see msh2lce --help)"));
    snprintf(args, sizeof args, "%s -o", cube);
    ENSURE(msh2lce(args, NULL) == 2);
    ENSURE(err_is("unknown option '-o' (see msh2lce --help)"));
    ENSURE(!exists("-o"));
    ENSURE(msh2lce("a b c", NULL) == 2);
    ENSURE(err_is("unexpected argument 'c' (see msh2lce --help)"));
    ENSURE(msh2lce(cube, NULL) == 2);
    ENSURE(err_is("no OUT.lcem given (see msh2lce --help)"));
    ENSURE(msh2lce("--bench-order x.msh 0", NULL) == 2);
    ENSURE(err_is("REPEATS must be an integer in 1..100000, not '0' (see "
                  "msh2lce --help)"));
    /* bad input 2, a file that cannot be read or written 3 */
    snprintf(args, sizeof args, "no/such.msh %s", out);
    ENSURE(msh2lce(args, NULL) == 3);
    ENSURE(err_is("no/such.msh: cannot open"));
    ENSURE(msh_text(HEAD22 NODES22 "$Elements\n1\n1 77 2 0 1 1 2 3 4\n"
                    "$EndElements\n") == LCE_ERR_PARSE);
    snprintf(args, sizeof args, "%s/t.msh %s", lce_test_tmp, out);
    ENSURE(msh2lce(args, NULL) == 2);
    ENSURE(strstr(m2l_err, "/t.msh:13: element 1 has unknown type 77\n") !=
           NULL && strchr(m2l_err, '\n') == strrchr(m2l_err, '\n'));
    snprintf(args, sizeof args, "%s %s/no/such/dir/x.lcem", cube,
             lce_test_tmp);
    ENSURE(msh2lce(args, NULL) == 3);
    ENSURE(strstr(m2l_err, "/no/such/dir/x.lcem.tmp: cannot open for "
                  "writing\n") != NULL);
    /* an existing directory as OUT: refused, the directory stays, no .tmp
     * (the rename fallback used to remove it and put the mesh there) */
    path_of(dir, sizeof dir, lce_test_tmp, "emptyd");
    snprintf(args, sizeof args, "mkdir -p %s", dir);
    (void)system(args);
    snprintf(args, sizeof args, "%s %s", cube, dir);
    ENSURE(msh2lce(args, NULL) == 3);
    snprintf(probe, sizeof probe, "%s: cannot rename %s.tmp to it (a "
             "directory, or not writable?)", dir, dir);
    ENSURE(err_is(probe));
    snprintf(probe, sizeof probe, "%s/probe", dir);
    ENSURE(spit(probe, "x", 1) && remove(probe) == 0);   /* still a dir */
    snprintf(probe, sizeof probe, "%s.tmp", dir);
    ENSURE(!exists(probe));
    /* a report that cannot be written is an I/O error */
    if (exists("/dev/full")) {
        snprintf(args, sizeof args, "%s %s", cube, out);
        ENSURE(msh2lce(args, "/dev/full") == 3);
        ENSURE(err_is("cannot write to standard output"));
        ENSURE(msh2lce("--help", "/dev/full") == 3);
    }
}

/* Hilbert order: same mesh (volume, groups, validity), much better locality
 * than a shuffle; a shuffle keeps it valid too. */
static void test_reorder(void)
{
    char p[512];
    double v0, sx = 0.0, sx2 = 0.0, span_r, span_h;
    long nl0 = 0, nl = 0;
    int32_t i;
    int rc;
    if (LCE_MAX_TETS < 624 || LCE_MAX_NODES < 227)
        return;
    path_of(p, sizeof p, lce_test_dir, "fixtures/box_small_msh41.msh");
    rc = lce_msh_read(&ma, p, NULL, &diag);
    ENSURE(rc == LCE_OK);
    ENSURE(ma.n_nodes == 227 && ma.n_tets == 624);
    ENSURE_REL(lce_mesh_volume(&ma), 1e-12, 1e-12);  /* 200x100x50 um */
    v0 = lce_mesh_volume(&ma);
    for (i = 0; i < ma.n_nodes; i++) {
        sx += ma.x[i];
        nl0 += (long)(ma.node_tags[i] & 1u);
    }
    ENSURE(lce_mesh_reorder(&ma, LCE_ORDER_RANDOM, 7u, &diag) == LCE_OK);
    ENSURE(lce_mesh_validate(&ma, "random", &diag) == LCE_OK);
    span_r = lce_mesh_mean_span(&ma);
    ENSURE(lce_mesh_reorder(&ma, LCE_ORDER_HILBERT, 0u, &diag) == LCE_OK);
    ENSURE(lce_mesh_validate(&ma, "hilbert", &diag) == LCE_OK);
    span_h = lce_mesh_mean_span(&ma);
    ENSURE(brute_adjacency_matches(&ma));
    for (i = 0; i < ma.n_nodes; i++) {
        sx2 += ma.x[i];
        nl += (long)(ma.node_tags[i] & 1u);
    }
    ENSURE_REL(lce_mesh_volume(&ma), v0, 1e-12);
    ENSURE_NEAR(sx2, sx, 1e-15);
    ENSURE(nl == nl0 && nl0 > 10);
    /* a random order scatters neighbours ~n/3 apart; Hilbert keeps them close */
    ENSURE(span_r > 50.0);
    ENSURE(span_h < span_r / 2.0);
    /* tets are sorted by their smallest node index */
    for (i = 1; i < ma.n_tets; i++) {
        int32_t a = ma.tet[i - 1][0], b = ma.tet[i][0];
        int k;
        for (k = 1; k < 4; k++) {
            if (ma.tet[i - 1][k] < a) a = ma.tet[i - 1][k];
            if (ma.tet[i][k] < b) b = ma.tet[i][k];
        }
        ENSURE(a <= b);
    }
}

static void test_adjacency_rebuild(void)
{
    int32_t t;
    int rc;
    read_fixture_msh("fixtures/cube_msh22.msh", &ma, NULL, &rc);
    ENSURE(rc == LCE_OK);
    for (t = 0; t < ma.n_tets; t++)
        ma.adj[t][0] = ma.adj[t][1] = ma.adj[t][2] = ma.adj[t][3] = 7;
    ENSURE(lce_mesh_build_adjacency(&ma, &diag) == LCE_OK);
    ENSURE(brute_adjacency_matches(&ma));
    /* a duplicated tet is refused */
    memcpy(ma.tet[ma.n_tets], ma.tet[3], sizeof ma.tet[3]);
    ma.n_tets++;
    ENSURE(lce_mesh_build_adjacency(&ma, &diag) == LCE_ERR_GEOMETRY);
    ENSURE(strstr(diag.msg, "same four nodes") != NULL ||
           strstr(diag.msg, "non-manifold") != NULL);
    /* two copies of one tet: each face is matched to the copy */
    two_tets(&mb);
    memcpy(mb.tet[1], mb.tet[0], sizeof mb.tet[0]);
    ENSURE(lce_mesh_build_adjacency(&mb, &diag) == LCE_ERR_GEOMETRY);
    ENSURE(strstr(diag.msg, "tets 0 and 1 have the same four nodes") != NULL);
}

static void test_info(void)
{
    char p[512], text[4096];
    FILE *f;
    size_t n;
    int rc;
    read_fixture_msh("fixtures/cube_msh41.msh", &ma, NULL, &rc);
    ENSURE(rc == LCE_OK);
    path_of(p, sizeof p, lce_test_tmp, "info.txt");
    f = fopen(p, "w");
    ENSURE(f != NULL);
    ENSURE(lce_mesh_info_print(f, &ma) == LCE_OK);
    fclose(f);
    n = slurp(p, (unsigned char *)text, sizeof text - 1);
    text[n] = 0;
    ENSURE(strstr(text, "nodes: 14\n") != NULL);
    ENSURE(strstr(text, "tets: 24\n") != NULL);
    ENSURE(strstr(text, "volume: 1e-12 m^3\n") != NULL);
    ENSURE(strstr(text, "size: 0.0001 x 0.0001 x 0.0001 m") != NULL);
    ENSURE(strstr(text, "boundary: 24 faces, 6e-08 m^2") != NULL);
    ENSURE(strstr(text, "'clamp_left' (dim 2, gmsh tag 1): 5 nodes, "
                        "boundary area 1e-08 m^2") != NULL);
    ENSURE(strstr(text, "'cube' (dim 3, gmsh tag 3): 14 nodes, 24 tets, "
                        "1e-12 m^3") != NULL);
    ENSURE(strstr(text, "memory: this build reserves") != NULL);
}

/* Both capacity limits: a committed .lcem and .msh bigger than the tiny
 * build (227 nodes, 624 tets, 700 elements) must be refused there with the
 * knob named, and read in a normal build. */
static void test_tiny_capacity(void)
{
    char p[512];
    int rc;
    path_of(p, sizeof p, lce_test_dir, "../meshes/box_small.lcem");
    rc = lce_mesh_read(&ma, p, &diag);
    if (LCE_MAX_NODES < 227 || LCE_MAX_TETS < 624) {
        ENSURE(rc == LCE_ERR_CAPACITY);
        ENSURE(strstr(diag.msg, "make MAX_NODES=227") != NULL ||
               strstr(diag.msg, "make MAX_TETS=624") != NULL);
        ENSURE(ma.n_tets == 0);
    } else {
        ENSURE(rc == LCE_OK);
        ENSURE(ma.n_nodes == 227 && ma.n_tets == 624);
        ENSURE_REL(lce_mesh_volume(&ma), 1e-12, 1e-12);
    }
    path_of(p, sizeof p, lce_test_dir, "fixtures/box_small_msh41.msh");
    rc = lce_msh_read(&ma, p, NULL, &diag);
    if (LCE_MAX_NODES < 227 || LCE_MAX_TETS < 624 ||
        LCE_MAX_MSH_ENTRIES < 927) {
        ENSURE(rc == LCE_ERR_CAPACITY);
        ENSURE(strstr(diag.msg, "MAX_NODES") != NULL ||
               strstr(diag.msg, "MAX_TETS") != NULL ||
               strstr(diag.msg, "MAX_MSH_ENTRIES") != NULL);
    } else {
        ENSURE(rc == LCE_OK && ma.n_tets == 624);
    }
    /* the small fixtures fit even the tiny build */
    read_fixture_msh("fixtures/cube_msh41.msh", &ma, NULL, &rc);
    ENSURE(rc == LCE_OK && ma.n_tets == 24);
}

const lce_test_case lce_suite_mesh[] = {
    {"two_tets_geometry", test_two_tets_geometry},
    {"round_trip", test_round_trip},
    {"fixture_bytes", test_fixture_bytes},
    {"corruption_sweep", test_corruption_sweep},
    {"corruption_sweep_box", test_corruption_sweep_box},
    {"evil_files", test_evil_files},
    {"msh_cube_both_versions", test_msh_cube_both_versions},
    {"msh_odd", test_msh_odd},
    {"msh_errors", test_msh_errors},
    {"msh_refusals", test_msh_refusals},
    {"msh2lce_cli", test_msh2lce_cli},
    {"man_page_msh2lce", test_man_page_msh2lce},
    {"reorder", test_reorder},
    {"adjacency_rebuild", test_adjacency_rebuild},
    {"info", test_info},
    {"tiny_capacity", test_tiny_capacity},
    {NULL, NULL}};
