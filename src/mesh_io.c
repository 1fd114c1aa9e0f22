/*
 * mesh_io.c -- the .lcem mesh format (meshes/README.md): writer, hostile-
 * input reader, in-memory validation and face adjacency.
 *
 * Every field is written and read byte by byte with explicit shifts (little-
 * endian), never by copying structs, so files are the same on every host.
 * Doubles travel as their IEEE-754 binary64 bit patterns; the host's double
 * is assumed to be binary64 (checked at compile time by its size).
 *
 * Fixed memory only: the file reader streams through one static 64 KiB
 * chunk, and lce_mesh_build_adjacency uses a static node-to-tet incidence
 * table (4 * LCE_MAX_TETS + LCE_MAX_NODES + 1 int32).  Neither is
 * re-entrant: one reader / adjacency build at a time.
 */
#include "lce/mesh.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* A compile-time check that double is 8 bytes (binary64 on every platform
 * this code targets). */
typedef char lce_mesh_double_is_8_bytes[sizeof(double) == 8 ? 1 : -1];

#define HEADER_BYTES 64u
#define GROUP_BYTES 64u
#define GROUP_NAME_BYTES 56u
#define FLAG_ADJ 1u
static const unsigned char magic[8] = {'L', 'C', 'E', 'M', 'E', 'S', 'H', 0};

/* ---- little-endian primitives ---- */

static void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v & 0xFFu);
    p[1] = (unsigned char)((v >> 8) & 0xFFu);
    p[2] = (unsigned char)((v >> 16) & 0xFFu);
    p[3] = (unsigned char)((v >> 24) & 0xFFu);
}

static uint32_t get_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

/* Two's-complement int32 <-> its u32 bit pattern, without relying on
 * implementation-defined conversions. */
static uint32_t i32_bits(int32_t v)
{
    return v >= 0 ? (uint32_t)v : ~(uint32_t)(-(v + 1));
}

static int32_t bits_i32(uint32_t u)
{
    return u <= 0x7FFFFFFFu ? (int32_t)u : -(int32_t)(~u) - 1;
}

static void put_f64(unsigned char *p, double v)
{
    uint64_t u;
    int k;
    memcpy(&u, &v, 8);
    for (k = 0; k < 8; k++)
        p[k] = (unsigned char)((u >> (8 * k)) & 0xFFu);
}

static double get_f64(const unsigned char *p)
{
    uint64_t u = 0;
    double v;
    int k;
    for (k = 0; k < 8; k++)
        u |= (uint64_t)p[k] << (8 * k);
    memcpy(&v, &u, 8);
    return v;
}

/* ---- geometry ---- */

double lce_mesh_tet_volume(const lce_mesh *m, int32_t t)
{
    const int32_t *v = m->tet[t];
    double ax = m->x[v[1]] - m->x[v[0]], ay = m->y[v[1]] - m->y[v[0]],
           az = m->z[v[1]] - m->z[v[0]];
    double bx = m->x[v[2]] - m->x[v[0]], by = m->y[v[2]] - m->y[v[0]],
           bz = m->z[v[2]] - m->z[v[0]];
    double cx = m->x[v[3]] - m->x[v[0]], cy = m->y[v[3]] - m->y[v[0]],
           cz = m->z[v[3]] - m->z[v[0]];
    return (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) +
            az * (bx * cy - by * cx)) / 6.0;
}

double lce_mesh_volume(const lce_mesh *m)
{
    double s = 0.0;
    int32_t t;
    for (t = 0; t < m->n_tets; t++)
        s += lce_mesh_tet_volume(m, t);
    return s;
}

int lce_mesh_group_find(const lce_mesh *m, const char *name)
{
    int g;
    for (g = 0; g < m->n_groups; g++)
        if (strncmp(m->groups[g].name, name, LCE_GROUP_NAME) == 0)
            return g;
    return -1;
}

size_t lce_mesh_file_size(const lce_mesh *m)
{
    return HEADER_BYTES + GROUP_BYTES * (size_t)m->n_groups +
           28u * (size_t)m->n_nodes + 36u * (size_t)m->n_tets + 4u;
}

/* ---- validation ---- */

/* Node indices of the face of tet t opposite local vertex k, in an order
 * that does not matter (callers compare as sets). */
static void face_nodes(const lce_mesh *m, int32_t t, int k, int32_t f[3])
{
    int j, n = 0;
    for (j = 0; j < 4; j++)
        if (j != k)
            f[n++] = m->tet[t][j];
}

static int tet_has(const lce_mesh *m, int32_t t, int32_t node)
{
    return m->tet[t][0] == node || m->tet[t][1] == node ||
           m->tet[t][2] == node || m->tet[t][3] == node;
}

/* Local vertex of u opposite the face f (which must be a face of u), or -1. */
static int face_local(const lce_mesh *m, int32_t u, const int32_t f[3])
{
    int j;
    if (!tet_has(m, u, f[0]) || !tet_has(m, u, f[1]) || !tet_has(m, u, f[2]))
        return -1;
    for (j = 0; j < 4; j++)
        if (m->tet[u][j] != f[0] && m->tet[u][j] != f[1] &&
            m->tet[u][j] != f[2])
            return j;
    return -1;
}

/* Scratch for validation (node use counts) and adjacency (incidence). */
static int32_t s_start[LCE_MAX_NODES + 1];
static int32_t s_inc[4 * (size_t)LCE_MAX_TETS];

static int validate_counts(const lce_mesh *m, const char *name, lce_diag *d)
{
    if (m->n_nodes < 4 || m->n_nodes > LCE_MAX_NODES)
        return lce_diag_set(d, m->n_nodes > LCE_MAX_NODES ? LCE_ERR_CAPACITY
                                                          : LCE_ERR_RANGE,
                            "%s: %ld nodes, need 4..LCE_MAX_NODES=%ld "
                            "(rebuild with make MAX_NODES=N)",
                            name, (long)m->n_nodes, (long)LCE_MAX_NODES);
    if (m->n_tets < 1 || m->n_tets > LCE_MAX_TETS)
        return lce_diag_set(d, m->n_tets > LCE_MAX_TETS ? LCE_ERR_CAPACITY
                                                        : LCE_ERR_RANGE,
                            "%s: %ld tets, need 1..LCE_MAX_TETS=%ld "
                            "(rebuild with make MAX_TETS=N)",
                            name, (long)m->n_tets, (long)LCE_MAX_TETS);
    if (m->n_groups < 0 || m->n_groups > LCE_MAX_GROUPS)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "%s: %ld groups, need 0..LCE_MAX_GROUPS=%d", name,
                            (long)m->n_groups, LCE_MAX_GROUPS);
    return LCE_OK;
}

/* Index of the first byte of s outside printable ASCII (0x20..0x7E), or -1:
 * group names are printed in messages and `lce info`, and named in scenes. */
int lce_mesh_name_bad_byte(const char *s)
{
    int k;
    for (k = 0; s[k] != 0; k++)
        if ((unsigned char)s[k] < 0x20u || (unsigned char)s[k] > 0x7Eu)
            return k;
    return -1;
}

static int validate_groups(const lce_mesh *m, const char *name, lce_diag *d)
{
    int g, h, k;
    for (g = 0; g < m->n_groups; g++) {
        const lce_group *gr = &m->groups[g];
        if (memchr(gr->name, 0, LCE_GROUP_NAME) == NULL)
            return lce_diag_set(d, LCE_ERR_FORMAT,
                                "%s: group %d name not NUL-terminated within "
                                "%d bytes", name, g, LCE_GROUP_NAME);
        k = lce_mesh_name_bad_byte(gr->name);
        if (k >= 0)
            return lce_diag_set(d, LCE_ERR_FORMAT,
                                "%s: group %d name has byte 0x%02x at %d "
                                "(names are printable ASCII, 0x20..0x7e)",
                                name, g, (unsigned)(unsigned char)gr->name[k],
                                k);
        if (gr->dim < 0 || gr->dim > 3)
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "%s: group %d (%s) has dimension %ld, not 0..3",
                                name, g, gr->name, (long)gr->dim);
        for (h = 0; h < g; h++)
            if (strcmp(m->groups[h].name, gr->name) == 0)
                return lce_diag_set(d, LCE_ERR_FORMAT,
                                    "%s: groups %d and %d share the name '%s'",
                                    name, h, g, gr->name);
    }
    return LCE_OK;
}

static int validate_nodes(const lce_mesh *m, const char *name, lce_diag *d)
{
    int32_t i;
    uint32_t allowed = m->n_groups >= 32 ? 0xFFFFFFFFu
                                         : ((uint32_t)1 << m->n_groups) - 1u;
    for (i = 0; i < m->n_nodes; i++) {
        if (!isfinite(m->x[i]) || !isfinite(m->y[i]) || !isfinite(m->z[i]))
            return lce_diag_set(d, LCE_ERR_CORRUPT,
                                "%s: node %ld has a non-finite coordinate",
                                name, (long)i);
        if ((m->node_tags[i] & ~allowed) != 0)
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "%s: node %ld tag 0x%08lx names a group >= "
                                "n_groups=%ld", name, (long)i,
                                (unsigned long)m->node_tags[i],
                                (long)m->n_groups);
    }
    return LCE_OK;
}

static int validate_tets(const lce_mesh *m, const char *name, lce_diag *d)
{
    int32_t t, i;
    for (i = 0; i < m->n_nodes; i++)
        s_start[i] = 0;
    for (t = 0; t < m->n_tets; t++) {
        const int32_t *v = m->tet[t];
        double vol;
        int j, k;
        for (j = 0; j < 4; j++) {
            if (v[j] < 0 || v[j] >= m->n_nodes)
                return lce_diag_set(d, LCE_ERR_RANGE,
                                    "%s: tet %ld vertex %d is node %ld, "
                                    "outside 0..%ld", name, (long)t, j,
                                    (long)v[j], (long)m->n_nodes - 1);
            for (k = 0; k < j; k++)
                if (v[k] == v[j])
                    return lce_diag_set(d, LCE_ERR_GEOMETRY,
                                        "%s: tet %ld repeats node %ld", name,
                                        (long)t, (long)v[j]);
        }
        for (j = 0; j < 4; j++)
            s_start[v[j]] = 1;
        vol = lce_mesh_tet_volume(m, t);
        if (!(vol > 0.0) || !isfinite(vol))
            return lce_diag_set(d, LCE_ERR_GEOMETRY,
                                "%s: tet %ld has reference volume %.6g m^3 "
                                "(must be finite and > 0)", name, (long)t,
                                vol);
        {
            /* The converter's degeneracy rule (src/msh_read.c): a volume
             * that is only rounding noise would give a step limit of
             * ~1e-22 s (tests/fuzz/FOUND.md). */
            double lmax = 0.0;
            int a, b;
            for (a = 0; a < 4; a++)
                for (b = a + 1; b < 4; b++) {
                    double dx = m->x[v[a]] - m->x[v[b]];
                    double dy = m->y[v[a]] - m->y[v[b]];
                    double dz = m->z[v[a]] - m->z[v[b]];
                    double l = sqrt(dx * dx + dy * dy + dz * dz);
                    if (l > lmax)
                        lmax = l;
                }
            if (!(vol > 1e-12 * lmax * lmax * lmax))
                return lce_diag_set(d, LCE_ERR_GEOMETRY,
                                    "%s: tet %ld is degenerate (volume %.6g "
                                    "m^3, longest edge %.3g m; must exceed "
                                    "1e-12 x edge^3)", name, (long)t, vol,
                                    lmax);
        }
        if (m->tet_group[t] < -1 || m->tet_group[t] >= m->n_groups)
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "%s: tet %ld group %ld outside -1..%ld", name,
                                (long)t, (long)m->tet_group[t],
                                (long)m->n_groups - 1);
    }
    for (i = 0; i < m->n_nodes; i++)
        if (!s_start[i])
            return lce_diag_set(d, LCE_ERR_FORMAT,
                                "%s: node %ld belongs to no tet", name,
                                (long)i);
    return LCE_OK;
}

/* The node-to-tet incidence table (CSR in s_start / s_inc). */
static int build_incidence(const lce_mesh *m, const char *name, lce_diag *d)
{
    int32_t t, i;
    for (i = 0; i <= m->n_nodes; i++)
        s_start[i] = 0;
    for (t = 0; t < m->n_tets; t++) {
        int j;
        for (j = 0; j < 4; j++) {
            int32_t v = m->tet[t][j];
            if (v < 0 || v >= m->n_nodes)
                return lce_diag_set(d, LCE_ERR_RANGE,
                                    "%s: tet %ld vertex %d is node %ld, "
                                    "outside 0..%ld", name, (long)t, j,
                                    (long)v, (long)m->n_nodes - 1);
            s_start[v + 1]++;
        }
    }
    for (i = 0; i < m->n_nodes; i++)
        s_start[i + 1] += s_start[i];
    for (t = 0; t < m->n_tets; t++) {
        int j;
        for (j = 0; j < 4; j++)
            s_inc[s_start[m->tet[t][j]]++] = t;
    }
    /* s_start[v] now points at the end of v's list; shift back. */
    for (i = m->n_nodes; i > 0; i--)
        s_start[i] = s_start[i - 1];
    s_start[0] = 0;
    return LCE_OK;
}

/* A tet other than t holding face k of t (from the incidence table), or
 * -1. */
static int32_t face_partner(const lce_mesh *m, int32_t t, int k)
{
    int32_t f[3], p;
    face_nodes(m, t, k, f);
    for (p = s_start[f[0]]; p < s_start[f[0] + 1]; p++) {
        int32_t u = s_inc[p];
        if (u != t && face_local(m, u, f) >= 0)
            return u;
    }
    return -1;
}

static int validate_adjacency(const lce_mesh *m, const char *name,
                              lce_diag *d)
{
    /* a face marked boundary (-1) must be on the boundary: the tet across
     * it would otherwise lose its neighbour term and the boundary area
     * would be wrong */
    int rc = build_incidence(m, name, d);
    if (rc != LCE_OK)
        return rc;
    int32_t t;
    for (t = 0; t < m->n_tets; t++) {
        int k;
        for (k = 0; k < 4; k++) {
            int32_t u = m->adj[t][k], f[3];
            int j;
            if (u == -1) {
                int32_t q = face_partner(m, t, k);
                if (q >= 0)
                    return lce_diag_set(d, LCE_ERR_CORRUPT,
                                        "%s: tet %ld face %d is marked "
                                        "boundary (-1), but tet %ld shares "
                                        "it", name, (long)t, k, (long)q);
                continue;
            }
            if (u < 0 || u >= m->n_tets || u == t)
                return lce_diag_set(d, LCE_ERR_RANGE,
                                    "%s: tet %ld adjacency %d is %ld, outside "
                                    "-1..%ld (or itself)", name, (long)t, k,
                                    (long)u, (long)m->n_tets - 1);
            face_nodes(m, t, k, f);
            j = face_local(m, u, f);
            if (j < 0 || m->adj[u][j] != t)
                return lce_diag_set(d, LCE_ERR_CORRUPT,
                                    "%s: adjacency not symmetric: tet %ld face "
                                    "%d -> tet %ld, which does not point back "
                                    "across that face", name, (long)t, k,
                                    (long)u);
        }
    }
    return LCE_OK;
}

int lce_mesh_validate(const lce_mesh *m, const char *name, lce_diag *d)
{
    int rc = validate_counts(m, name, d);
    if (rc == LCE_OK)
        rc = validate_groups(m, name, d);
    if (rc == LCE_OK)
        rc = validate_nodes(m, name, d);
    if (rc == LCE_OK)
        rc = validate_tets(m, name, d);
    if (rc == LCE_OK)
        rc = validate_adjacency(m, name, d);
    return rc;
}

/* ---- adjacency ----
 * Face matching through node-to-tet incidence (a CSR table built by a
 * counting pass): the tets across face {a,b,c} of t are the other tets in
 * the incidence list of a that also hold b and c.  Lists hold ~20-25 tets,
 * so this is linear in n_tets, needs no sort, and detects faces shared by
 * three or more tets (non-manifold) and duplicated tets. */
int lce_mesh_build_adjacency(lce_mesh *m, lce_diag *d)
{
    return lce_mesh_build_adjacency_named(m, "mesh", NULL, d);
}

int lce_mesh_build_adjacency_named(lce_mesh *m, const char *name,
                                   int32_t bad[3], lce_diag *d)
{
    int32_t t;
    int rc = validate_counts(m, name, d);
    if (bad != NULL)
        bad[0] = bad[1] = bad[2] = -1;
    if (rc != LCE_OK)
        return rc;
    rc = build_incidence(m, name, d);
    if (rc != LCE_OK)
        return rc;
    for (t = 0; t < m->n_tets; t++) {
        int k;
        for (k = 0; k < 4; k++) {
            int32_t f[3], a, found = -1, p;
            face_nodes(m, t, k, f);
            a = f[0];
            if (s_start[f[1] + 1] - s_start[f[1]] < s_start[a + 1] - s_start[a])
                a = f[1];
            if (s_start[f[2] + 1] - s_start[f[2]] < s_start[a + 1] - s_start[a])
                a = f[2];
            for (p = s_start[a]; p < s_start[a + 1]; p++) {
                int32_t u = s_inc[p];
                if (u == t || face_local(m, u, f) < 0)
                    continue;
                if (tet_has(m, u, m->tet[t][k])) {
                    if (bad != NULL) {
                        bad[0] = t;
                        bad[1] = u;
                    }
                    return lce_diag_set(d, LCE_ERR_GEOMETRY,
                                        "%s: tets %ld and %ld have the same "
                                        "four nodes", name, (long)t, (long)u);
                }
                if (found >= 0) {
                    if (bad != NULL) {
                        bad[0] = t;
                        bad[1] = found;
                        bad[2] = u;
                    }
                    return lce_diag_set(d, LCE_ERR_GEOMETRY,
                                        "%s: face %d of tet %ld is shared by "
                                        "tets %ld and %ld (non-manifold)",
                                        name, k, (long)t, (long)found,
                                        (long)u);
                }
                found = u;
            }
            m->adj[t][k] = found;
        }
    }
    return LCE_OK;
}

/* ---- byte streams ----
 * One sink/source type for buffers and files; every byte that passes is
 * counted and fed to the running CRC. */

#define CHUNK 65536u
static unsigned char s_chunk[CHUNK];

typedef struct stream {
    unsigned char *wbuf;        /* writer into memory, or NULL */
    const unsigned char *rbuf;  /* reader from memory, or NULL */
    size_t cap;                 /* bytes of wbuf / rbuf */
    FILE *f;                    /* file (when both buffers are NULL) */
    size_t fill, pos;           /* file chunk: bytes held, bytes used */
    size_t off;                 /* bytes passed so far */
    uint32_t crc;               /* CRC-32 of those bytes */
    int err;                    /* write error, sticky */
} stream;

/* Appends n (<= 64) bytes to the sink; sets s->err when it cannot. */
static void out(stream *s, const unsigned char *p, size_t n)
{
    s->crc = lce_crc32(s->crc, p, n);
    if (s->wbuf != NULL) {
        if (s->off + n > s->cap) {
            s->err = 1;
            return;
        }
        memcpy(s->wbuf + s->off, p, n);
    } else {
        if (s->fill + n > CHUNK) {
            if (fwrite(s_chunk, 1, s->fill, s->f) != s->fill)
                s->err = 1;
            s->fill = 0;
        }
        memcpy(s_chunk + s->fill, p, n);
        s->fill += n;
    }
    s->off += n;
}

static void out_u32(stream *s, uint32_t v)
{
    unsigned char b[4];
    put_u32(b, v);
    out(s, b, 4);
}

/* Takes n (<= 64) bytes from the source into p.  Returns 0, or -1 at end of
 * data (nothing consumed). */
static int in(stream *s, unsigned char *p, size_t n)
{
    if (s->rbuf != NULL) {
        if (s->off + n > s->cap) {
            s->off = s->cap;   /* where the data ends, for the message */
            return -1;
        }
        memcpy(p, s->rbuf + s->off, n);
    } else {
        size_t got = 0;
        while (got < n) {
            size_t take;
            if (s->pos == s->fill) {
                s->fill = fread(s_chunk, 1, CHUNK, s->f);
                s->pos = 0;
                if (s->fill == 0) {
                    s->off += got;   /* the file's size, for the message */
                    return -1;
                }
            }
            take = s->fill - s->pos;
            if (take > n - got)
                take = n - got;
            memcpy(p + got, s_chunk + s->pos, take);
            s->pos += take;
            got += take;
        }
    }
    s->crc = lce_crc32(s->crc, p, n);
    s->off += n;
    return 0;
}

/* ---- writer ---- */

static void encode(const lce_mesh *m, stream *s)
{
    unsigned char h[HEADER_BYTES], b[GROUP_BYTES];
    int32_t i;
    int g;
    memset(h, 0, sizeof h);
    memcpy(h, magic, 8);
    put_u32(h + 8, 1u);
    put_u32(h + 12, HEADER_BYTES);
    put_u32(h + 16, (uint32_t)m->n_nodes);
    put_u32(h + 20, (uint32_t)m->n_tets);
    put_u32(h + 24, (uint32_t)m->n_groups);
    put_u32(h + 28, FLAG_ADJ);
    put_u32(h + 60, lce_crc32(0, h, 60));
    out(s, h, HEADER_BYTES);
    for (g = 0; g < m->n_groups; g++) {
        memset(b, 0, sizeof b);
        put_u32(b, i32_bits(m->groups[g].id));
        put_u32(b + 4, i32_bits(m->groups[g].dim));
        /* validated: NUL within LCE_GROUP_NAME; the rest stays zero */
        memcpy(b + 8, m->groups[g].name, strlen(m->groups[g].name));
        out(s, b, GROUP_BYTES);
    }
    for (i = 0; i < m->n_nodes; i++) {
        put_f64(b, m->x[i]);
        put_f64(b + 8, m->y[i]);
        put_f64(b + 16, m->z[i]);
        out(s, b, 24);
    }
    for (i = 0; i < m->n_nodes; i++)
        out_u32(s, m->node_tags[i]);
    for (i = 0; i < m->n_tets; i++) {
        int k;
        for (k = 0; k < 4; k++)
            put_u32(b + 4 * k, (uint32_t)m->tet[i][k]);
        out(s, b, 16);
    }
    for (i = 0; i < m->n_tets; i++)
        out_u32(s, i32_bits(m->tet_group[i]));
    for (i = 0; i < m->n_tets; i++) {
        int k;
        for (k = 0; k < 4; k++)
            put_u32(b + 4 * k, i32_bits(m->adj[i][k]));
        out(s, b, 16);
    }
    out_u32(s, s->crc);
}

int lce_mesh_write_buffer(const lce_mesh *m, unsigned char *buf, size_t cap,
                          size_t *n, lce_diag *d)
{
    stream s;
    int rc = lce_mesh_validate(m, "mesh", d);
    if (rc != LCE_OK)
        return rc;
    if (lce_mesh_file_size(m) > cap)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "mesh: needs %lu bytes, buffer holds %lu",
                            (unsigned long)lce_mesh_file_size(m),
                            (unsigned long)cap);
    memset(&s, 0, sizeof s);
    s.wbuf = buf;
    s.cap = cap;
    encode(m, &s);
    if (n != NULL)
        *n = s.off;
    return s.err ? lce_diag_set(d, LCE_ERR_IO, "mesh: buffer overflow")
                 : LCE_OK;
}

int lce_mesh_write(const lce_mesh *m, const char *path, lce_diag *d)
{
    char tmp[1024];
    stream s;
    int rc = lce_mesh_validate(m, path, d);
    if (rc != LCE_OK)
        return rc;
    if (strlen(path) + 5 > sizeof tmp)
        return lce_diag_set(d, LCE_ERR_IO, "%s: path too long", path);
    sprintf(tmp, "%s.tmp", path);
    memset(&s, 0, sizeof s);
    s.f = fopen(tmp, "wb");
    if (s.f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open for writing",
                            tmp);
    encode(m, &s);
    if (s.fill > 0 && fwrite(s_chunk, 1, s.fill, s.f) != s.fill)
        s.err = 1;
    if (fclose(s.f) != 0)
        s.err = 1;
    if (s.err) {
        remove(tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed (disk full?)",
                            tmp);
    }
    if (rename(tmp, path) != 0) {
#ifdef _WIN32
        /* Windows refuses to rename over an existing file; POSIX replaces
         * it atomically, and there a failure (PATH a directory, say) must
         * not remove PATH. */
        remove(path);
        if (rename(tmp, path) == 0)
            return LCE_OK;
#endif
        remove(tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot rename %s to it (a "
                            "directory, or not writable?)", path, tmp);
    }
    return LCE_OK;
}

/* ---- reader ---- */

static int truncated(const stream *s, const char *name, size_t want,
                     lce_diag *d)
{
    return lce_diag_set(d, LCE_ERR_CORRUPT,
                        "%s: truncated: file ends at byte %lu, header says "
                        "%lu bytes", name, (unsigned long)s->off,
                        (unsigned long)want);
}

/* Reads and checks the header; sets counts in m. */
static int decode_header(lce_mesh *m, stream *s, const char *name,
                         size_t *want, lce_diag *d)
{
    unsigned char h[HEADER_BYTES];
    uint32_t nn, nt, ng, flags;
    int k;
    /* Read the magic first so a short non-mesh file says "bad magic". */
    if (in(s, h, 8) != 0)
        return lce_diag_set(d, LCE_ERR_FORMAT,
                            "%s: not an .lcem mesh (shorter than its 8-byte "
                            "magic)", name);
    if (memcmp(h, magic, 8) != 0)
        return lce_diag_set(d, LCE_ERR_FORMAT,
                            "%s: not an .lcem mesh (bad magic)", name);
    if (in(s, h + 8, HEADER_BYTES - 8) != 0)
        return lce_diag_set(d, LCE_ERR_CORRUPT,
                            "%s: truncated inside the 64-byte header", name);
    if (get_u32(h + 8) != 1u)
        return lce_diag_set(d, LCE_ERR_FORMAT,
                            "%s: format version %lu, this build reads 1",
                            name, (unsigned long)get_u32(h + 8));
    if (get_u32(h + 60) != lce_crc32(0, h, 60))
        return lce_diag_set(d, LCE_ERR_CORRUPT,
                            "%s: header checksum mismatch (offset 60)", name);
    if (get_u32(h + 12) != HEADER_BYTES)
        return lce_diag_set(d, LCE_ERR_FORMAT,
                            "%s: header_bytes %lu, expected 64", name,
                            (unsigned long)get_u32(h + 12));
    nn = get_u32(h + 16);
    nt = get_u32(h + 20);
    ng = get_u32(h + 24);
    flags = get_u32(h + 28);
    if (flags != FLAG_ADJ)
        return lce_diag_set(d, LCE_ERR_FORMAT,
                            "%s: flags 0x%08lx, expected 0x00000001", name,
                            (unsigned long)flags);
    for (k = 32; k < 60; k++)
        if (h[k] != 0)
            return lce_diag_set(d, LCE_ERR_FORMAT,
                                "%s: reserved header byte %d is not zero",
                                name, k);
    if (nn > (uint32_t)LCE_MAX_NODES)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "%s: %lu nodes exceed LCE_MAX_NODES=%ld (rebuild "
                            "with make MAX_NODES=%lu)", name,
                            (unsigned long)nn, (long)LCE_MAX_NODES,
                            (unsigned long)nn);
    if (nt > (uint32_t)LCE_MAX_TETS)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "%s: %lu tets exceed LCE_MAX_TETS=%ld (rebuild "
                            "with make MAX_TETS=%lu)", name,
                            (unsigned long)nt, (long)LCE_MAX_TETS,
                            (unsigned long)nt);
    if (ng > (uint32_t)LCE_MAX_GROUPS)
        return lce_diag_set(d, LCE_ERR_CAPACITY,
                            "%s: %lu groups exceed LCE_MAX_GROUPS=%d", name,
                            (unsigned long)ng, LCE_MAX_GROUPS);
    if (nn < 4 || nt < 1)
        return lce_diag_set(d, LCE_ERR_FORMAT,
                            "%s: %lu nodes and %lu tets (need >= 4 and >= 1)",
                            name, (unsigned long)nn, (unsigned long)nt);
    m->n_nodes = (int32_t)nn;
    m->n_tets = (int32_t)nt;
    m->n_groups = (int32_t)ng;
    *want = lce_mesh_file_size(m);
    return LCE_OK;
}

/* Reads the sections after the header and the trailing CRC. */
static int decode_body(lce_mesh *m, stream *s, const char *name, size_t want,
                       lce_diag *d)
{
    unsigned char b[GROUP_BYTES];
    int32_t i;
    int g, bad_g = -1;
    size_t bad_at = 0;   /* offset in the record of the first bad byte */
    uint32_t crc;
    for (g = 0; g < m->n_groups; g++) {
        size_t k, len;
        if (in(s, b, GROUP_BYTES) != 0)
            return truncated(s, name, want, d);
        m->groups[g].id = bits_i32(get_u32(b));
        m->groups[g].dim = bits_i32(get_u32(b + 4));
        len = GROUP_NAME_BYTES;
        for (k = 0; k < GROUP_NAME_BYTES; k++)
            if (b[8 + k] == 0) {
                len = k;
                break;
            }
        memset(m->groups[g].name, 0, LCE_GROUP_NAME);
        /* Reported after the CRC (the first bad record): no NUL in the
         * first 48 bytes (bad_at 0), or a non-zero pad byte. */
        if (len >= LCE_GROUP_NAME) {
            if (bad_g < 0)
                bad_g = g;
            continue;
        }
        memcpy(m->groups[g].name, b + 8, len);
        for (k = len; k < GROUP_NAME_BYTES; k++)
            if (b[8 + k] != 0 && bad_g < 0) {
                bad_g = g;
                bad_at = 8 + k;
            }
    }
    for (i = 0; i < m->n_nodes; i++) {
        if (in(s, b, 24) != 0)
            return truncated(s, name, want, d);
        m->x[i] = get_f64(b);
        m->y[i] = get_f64(b + 8);
        m->z[i] = get_f64(b + 16);
    }
    for (i = 0; i < m->n_nodes; i++) {
        if (in(s, b, 4) != 0)
            return truncated(s, name, want, d);
        m->node_tags[i] = get_u32(b);
    }
    for (i = 0; i < m->n_tets; i++) {
        int k;
        if (in(s, b, 16) != 0)
            return truncated(s, name, want, d);
        for (k = 0; k < 4; k++) {
            uint32_t v = get_u32(b + 4 * k);
            /* kept out of range (validate reports it after the CRC) */
            m->tet[i][k] = v > 0x7FFFFFFFu ? -1 : (int32_t)v;
        }
    }
    for (i = 0; i < m->n_tets; i++) {
        if (in(s, b, 4) != 0)
            return truncated(s, name, want, d);
        m->tet_group[i] = bits_i32(get_u32(b));
    }
    for (i = 0; i < m->n_tets; i++) {
        int k;
        if (in(s, b, 16) != 0)
            return truncated(s, name, want, d);
        for (k = 0; k < 4; k++)
            m->adj[i][k] = bits_i32(get_u32(b + 4 * k));
    }
    crc = s->crc;
    if (in(s, b, 4) != 0)
        return truncated(s, name, want, d);
    if (get_u32(b) != crc)
        return lce_diag_set(d, LCE_ERR_CORRUPT,
                            "%s: checksum mismatch (file CRC-32 at offset "
                            "%lu)", name, (unsigned long)(want - 4));
    if (bad_g >= 0 && bad_at == 0)
        return lce_diag_set(d, LCE_ERR_FORMAT,
                            "%s: group %d name is not NUL-terminated within "
                            "%d bytes", name, bad_g, LCE_GROUP_NAME);
    if (bad_g >= 0)
        return lce_diag_set(d, LCE_ERR_FORMAT,
                            "%s: group %d name is not NUL-padded (byte %lu "
                            "of the record is not zero)", name, bad_g,
                            (unsigned long)bad_at);
    return lce_mesh_validate(m, name, d);
}

static void mesh_clear(lce_mesh *m)
{
    m->n_nodes = 0;
    m->n_tets = 0;
    m->n_groups = 0;
}

int lce_mesh_read_buffer(lce_mesh *m, const unsigned char *buf, size_t n,
                         const char *name, lce_diag *d)
{
    stream s;
    size_t want = 0;
    int rc;
    memset(&s, 0, sizeof s);
    s.rbuf = buf;
    s.cap = buf == NULL ? 0 : n;
    rc = decode_header(m, &s, name, &want, d);
    if (rc == LCE_OK && n != want)
        rc = lce_diag_set(d, LCE_ERR_CORRUPT,
                          "%s: %s: %lu bytes, header says %lu", name,
                          n < want ? "truncated" : "trailing bytes",
                          (unsigned long)n, (unsigned long)want);
    if (rc == LCE_OK)
        rc = decode_body(m, &s, name, want, d);
    if (rc != LCE_OK)
        mesh_clear(m);
    return rc;
}

int lce_mesh_read(lce_mesh *m, const char *path, lce_diag *d)
{
    stream s;
    size_t want = 0;
    unsigned char extra;
    int rc;
    memset(&s, 0, sizeof s);
    s.f = fopen(path, "rb");
    if (s.f == NULL) {
        mesh_clear(m);
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open", path);
    }
    rc = decode_header(m, &s, path, &want, d);
    if (rc == LCE_OK)
        rc = decode_body(m, &s, path, want, d);
    if (rc == LCE_OK && in(&s, &extra, 1) == 0)
        rc = lce_diag_set(d, LCE_ERR_CORRUPT,
                          "%s: trailing bytes after the %lu the header "
                          "describes", path, (unsigned long)want);
    if (ferror(s.f)) /* before "truncated": e.g. a directory (EISDIR) */
        rc = lce_diag_set(d, LCE_ERR_IO, "%s: read error (not a regular "
                          "file, or the device failed)", path);
    fclose(s.f);
    if (rc != LCE_OK)
        mesh_clear(m);
    return rc;
}
