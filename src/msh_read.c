/*
 * msh_read.c -- gmsh MSH 2.2 and 4.1 ASCII reader (see include/lce/msh.h).
 *
 * Formats (gmsh reference manual, "MSH file format"):
 *   2.2  $Nodes: n, then "tag x y z" lines.  $Elements: n, then
 *        "tag type ntags tag1..tagN node..." with tag1 the physical group
 *        (0 = none); an element in several physical groups is written once
 *        per group.
 *   4.1  $Entities: "nP nC nS nV", then one line per entity with its
 *        physical tags.  $Nodes: "nBlocks nNodes minTag maxTag", per block
 *        "dim entity parametric n", n tag lines, n coordinate lines.
 *        $Elements: "nBlocks nElements minTag maxTag", per block
 *        "dim entity type n", n lines "tag node...".  Physical groups come
 *        from the entity of the block.
 * Group index = order of first appearance ($PhysicalNames, then unnamed
 * physical tags met later, named "physical_DIM_TAG").
 *
 * Fixed memory: file nodes go straight into the mesh arrays (file order),
 * their gmsh tags into a static table sorted by tag (binary search), so
 * sparse or huge tags cost nothing.  After the elements, nodes that no tet
 * uses are squeezed out.
 */
#include "lce/msh.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef unsigned long long ull;

typedef struct entity {
    int dim;
    long long tag;
    uint32_t mask;   /* groups of the entity */
    int32_t first;   /* first group, or -1 */
} entity;

/* Static state of one read (not re-entrant). */
static ull s_tag[LCE_MAX_NODES];       /* gmsh tag of file node i */
static uint64_t s_stag[LCE_MAX_NODES];      /* sorted tags ... */
static int32_t s_sidx[LCE_MAX_NODES];  /* ... and their file indices */
static int32_t s_new[LCE_MAX_NODES];   /* compacted index, or -1 */
static entity s_ent[LCE_MSH_MAX_ENTITIES];
static long s_phys_tag[LCE_MAX_GROUPS];
static long long s_tet_elem[LCE_MAX_TETS];  /* gmsh element of kept tet t */
static long s_tet_line[LCE_MAX_TETS];       /* ... and its line */

typedef struct reader {
    FILE *f;
    const char *path;
    long line;
    char buf[LCE_MSH_LINE];
    char *cur;              /* tokeniser position in buf */
    lce_mesh *m;
    lce_msh_report *r;
    lce_diag *d;
    int version;            /* 22 or 41 */
    int n_ent;
    long n_nodes;           /* file nodes */
    int sorted;             /* node tags strictly ascending as read */
    int have_nodes;
} reader;

/* Reads the next line into p->buf without its line end.  Returns 0, or 1 at
 * end of file, or an error code. */
static int next_line(reader *p)
{
    size_t n;
    if (fgets(p->buf, sizeof p->buf, p->f) == NULL) {
        if (ferror(p->f))
            return lce_diag_set(p->d, LCE_ERR_IO, "%s:%ld: read error",
                                p->path, p->line);
        return 1;
    }
    p->line++;
    n = strlen(p->buf);
    if (n > 0 && p->buf[n - 1] == '\n') {
        p->buf[--n] = 0;
    } else if (!feof(p->f)) {
        if (n + 1 < sizeof p->buf)
            return lce_diag_set(p->d, LCE_ERR_PARSE,
                                "%s:%ld: NUL byte in text", p->path, p->line);
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: line longer than %d bytes", p->path,
                            p->line, LCE_MSH_LINE - 1);
    }
    if (n > 0 && p->buf[n - 1] == '\r')
        p->buf[--n] = 0;
    p->cur = p->buf;
    return 0;
}

/* Like next_line, but the end of file is an error. */
static int need_line(reader *p, const char *what)
{
    int rc = next_line(p);
    if (rc == 1)
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: file ends inside %s", p->path, p->line,
                            what);
    return rc;
}

static void skip_space(reader *p)
{
    while (*p->cur == ' ' || *p->cur == '\t')
        p->cur++;
}

static int at_end(reader *p)
{
    skip_space(p);
    return *p->cur == 0;
}

static int end_of_token(char c)
{
    return c == 0 || c == ' ' || c == '\t';
}

/* Length of the token at p->cur for a message (at most 30 bytes). */
static int token_len(const reader *p)
{
    int n = 0;
    while (n < 30 && !end_of_token(p->cur[n]))
        n++;
    return n;
}

/* Next integer token in [lo, hi]. */
static int get_ll(reader *p, long long lo, long long hi, long long *v,
                  const char *what)
{
    char *end;
    long long x;
    skip_space(p);
    if (*p->cur == 0)
        return lce_diag_set(p->d, LCE_ERR_PARSE, "%s:%ld: missing %s",
                            p->path, p->line, what);
    errno = 0;
    x = strtoll(p->cur, &end, 10);
    if (end == p->cur || !end_of_token(*end))
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: %s is not an integer", p->path, p->line,
                            what);
    if (errno == ERANGE || x < lo || x > hi)
        return lce_diag_set(p->d, LCE_ERR_RANGE,
                            "%s:%ld: %s %.*s outside %lld..%lld", p->path,
                            p->line, what, token_len(p), p->cur, lo, hi);
    p->cur = end;
    *v = x;
    return LCE_OK;
}

/* Next integer as long (counts, types). */
static int get_l(reader *p, long lo, long hi, long *v, const char *what)
{
    long long x = 0;
    int rc = get_ll(p, lo, hi, &x, what);
    if (rc == LCE_OK)
        *v = (long)x;
    return rc;
}

/* Next finite real. */
static int get_d(reader *p, double *v, const char *what)
{
    char *end;
    double x;
    skip_space(p);
    if (*p->cur == 0)
        return lce_diag_set(p->d, LCE_ERR_PARSE, "%s:%ld: missing %s",
                            p->path, p->line, what);
    errno = 0;
    x = strtod(p->cur, &end);
    if (end == p->cur || !end_of_token(*end))
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: %s is not a number", p->path, p->line,
                            what);
    /* ERANGE on underflow leaves a tiny value: harmless; overflow is not */
    if (!isfinite(x) || (errno == ERANGE && fabs(x) > 1.0))
        return lce_diag_set(p->d, LCE_ERR_RANGE,
                            "%s:%ld: %s %.*s is not a finite number",
                            p->path, p->line, what, token_len(p), p->cur);
    p->cur = end;
    *v = x;
    return LCE_OK;
}

static int expect_end(reader *p)
{
    if (!at_end(p))
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: unexpected text '%.40s'", p->path,
                            p->line, p->cur);
    return LCE_OK;
}

/* Reads a line that must be exactly s (e.g. "$EndNodes"). */
static int expect_line(reader *p, const char *s)
{
    int rc = need_line(p, s);
    if (rc != LCE_OK)
        return rc;
    if (strcmp(p->buf, s) != 0)
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: expected %s, found '%.40s'", p->path,
                            p->line, s, p->buf);
    return LCE_OK;
}

/* ---- groups ---- */

/* Group index of physical (dim, tag), or -1. */
static int group_of(reader *p, long dim, long tag)
{
    int g;
    for (g = 0; g < p->m->n_groups; g++)
        if (p->m->groups[g].dim == dim && s_phys_tag[g] == tag)
            return g;
    return -1;
}

/* Group index of physical (dim, tag), created unnamed if new. */
static int group_get(reader *p, long dim, long tag, int *g)
{
    lce_mesh *m = p->m;
    *g = group_of(p, dim, tag);
    if (*g >= 0)
        return LCE_OK;
    if (m->n_groups >= LCE_MAX_GROUPS)
        return lce_diag_set(p->d, LCE_ERR_CAPACITY,
                            "%s:%ld: more than LCE_MAX_GROUPS=%d physical "
                            "groups", p->path, p->line, LCE_MAX_GROUPS);
    *g = m->n_groups++;
    m->groups[*g].id = (int32_t)tag;
    m->groups[*g].dim = (int32_t)dim;
    s_phys_tag[*g] = tag;
    sprintf(m->groups[*g].name, "physical_%ld_%ld", dim, tag);
    return LCE_OK;
}

static int read_physical_names(reader *p)
{
    long n, i;
    int rc = need_line(p, "$PhysicalNames");
    if (rc == LCE_OK)
        rc = get_l(p, 0, LCE_MAX_GROUPS, &n, "number of physical names");
    if (rc == LCE_OK && p->m->n_groups > 0)
        rc = lce_diag_set(p->d, LCE_ERR_PARSE,
                          "%s:%ld: $PhysicalNames after elements or twice",
                          p->path, p->line);
    if (rc == LCE_OK)
        rc = expect_end(p);
    for (i = 0; rc == LCE_OK && i < n; i++) {
        long dim, tag;
        char *q, *e;
        int g, k;
        rc = need_line(p, "$PhysicalNames");
        if (rc == LCE_OK)
            rc = get_l(p, 0, 3, &dim, "physical dimension");
        if (rc == LCE_OK)
            rc = get_l(p, -2147483647L, 2147483647L, &tag, "physical tag");
        if (rc != LCE_OK)
            break;
        if (group_of(p, dim, tag) >= 0)
            return lce_diag_set(p->d, LCE_ERR_PARSE,
                                "%s:%ld: physical %ld of dimension %ld named "
                                "twice", p->path, p->line, tag, dim);
        skip_space(p);
        q = p->cur;
        if (*q != '"' || (e = strchr(q + 1, '"')) == NULL)
            return lce_diag_set(p->d, LCE_ERR_PARSE,
                                "%s:%ld: physical name must be in double "
                                "quotes", p->path, p->line);
        if (e - (q + 1) >= LCE_GROUP_NAME || e == q + 1)
            return lce_diag_set(p->d, LCE_ERR_RANGE,
                                "%s:%ld: physical name must be 1..%d "
                                "characters", p->path, p->line,
                                LCE_GROUP_NAME - 1);
        rc = group_get(p, dim, tag, &g);
        if (rc != LCE_OK)
            break;
        memset(p->m->groups[g].name, 0, LCE_GROUP_NAME);
        memcpy(p->m->groups[g].name, q + 1, (size_t)(e - (q + 1)));
        k = lce_mesh_name_bad_byte(p->m->groups[g].name);
        if (k >= 0)
            return lce_diag_set(p->d, LCE_ERR_PARSE,
                                "%s:%ld: physical name has byte 0x%02x at %d "
                                "(names are printable ASCII, 0x20..0x7e)",
                                p->path, p->line,
                                (unsigned)(unsigned char)q[1 + k], k);
        p->cur = e + 1;
        rc = expect_end(p);
    }
    if (rc == LCE_OK)
        rc = expect_line(p, "$EndPhysicalNames");
    return rc;
}

/* ---- entities (4.1) ---- */

static const entity *entity_find(reader *p, long dim, long long tag)
{
    int i;
    for (i = 0; i < p->n_ent; i++)
        if (s_ent[i].dim == dim && s_ent[i].tag == tag)
            return &s_ent[i];
    return NULL;
}

static int read_entities(reader *p)
{
    long cnt[4], total = 0, dim, i;
    int rc = need_line(p, "$Entities");
    for (dim = 0; rc == LCE_OK && dim < 4; dim++) {
        rc = get_l(p, 0, LCE_MSH_MAX_ENTITIES, &cnt[dim], "entity count");
        total += rc == LCE_OK ? cnt[dim] : 0;
    }
    if (rc == LCE_OK)
        rc = expect_end(p);
    if (rc == LCE_OK && total > LCE_MSH_MAX_ENTITIES)
        return lce_diag_set(p->d, LCE_ERR_CAPACITY,
                            "%s:%ld: %ld entities exceed "
                            "LCE_MSH_MAX_ENTITIES=%d (rebuild with "
                            "EXTRA_CFLAGS=-DLCE_MSH_MAX_ENTITIES=N)",
                            p->path, p->line, total, LCE_MSH_MAX_ENTITIES);
    p->n_ent = 0;
    for (dim = 0; rc == LCE_OK && dim < 4; dim++) {
        for (i = 0; rc == LCE_OK && i < cnt[dim]; i++) {
            entity *e = &s_ent[p->n_ent];
            long long tag;
            long np, j;
            double v;
            int k;
            rc = need_line(p, "$Entities");
            if (rc == LCE_OK)
                rc = get_ll(p, 1, 0x7FFFFFFFFFFFFFFFLL, &tag, "entity tag");
            for (k = 0; rc == LCE_OK && k < (dim == 0 ? 3 : 6); k++)
                rc = get_d(p, &v, "entity coordinate");
            if (rc == LCE_OK)
                rc = get_l(p, 0, LCE_MAX_GROUPS, &np,
                           "number of physical tags");
            e->dim = (int)dim;
            e->tag = tag;
            e->mask = 0;
            e->first = -1;
            for (j = 0; rc == LCE_OK && j < np; j++) {
                long ptag;
                int g;
                rc = get_l(p, -2147483647L, 2147483647L, &ptag,
                           "physical tag");
                if (rc == LCE_OK)
                    rc = group_get(p, dim, ptag < 0 ? -ptag : ptag, &g);
                if (rc == LCE_OK) {
                    e->mask |= (uint32_t)1 << g;
                    if (e->first < 0)
                        e->first = g;
                }
            }
            /* the bounding entities that follow are not needed */
            p->n_ent++;
        }
    }
    if (rc == LCE_OK)
        rc = expect_line(p, "$EndEntities");
    return rc;
}

/* ---- nodes ---- */

static int node_capacity(reader *p, long n)
{
    if (n > LCE_MAX_MSH_ENTRIES)
        return lce_diag_set(p->d, LCE_ERR_CAPACITY,
                            "%s:%ld: %ld nodes exceed LCE_MAX_MSH_ENTRIES=%ld "
                            "(rebuild with make MAX_MSH_ENTRIES=N)", p->path,
                            p->line, n, (long)LCE_MAX_MSH_ENTRIES);
    if (n > LCE_MAX_NODES)
        return lce_diag_set(p->d, LCE_ERR_CAPACITY,
                            "%s:%ld: %ld nodes exceed LCE_MAX_NODES=%ld "
                            "(rebuild with make MAX_NODES=%ld)", p->path,
                            p->line, n, (long)LCE_MAX_NODES, n);
    return LCE_OK;
}

/* Stores node i's tag (1 .. 2^63-1). */
static int node_tag(reader *p, long i)
{
    long long tag;
    int rc = get_ll(p, 1, 0x7FFFFFFFFFFFFFFFLL, &tag, "node tag");
    if (rc != LCE_OK)
        return rc;
    s_tag[i] = (ull)tag;
    if (i > 0 && s_tag[i] <= s_tag[i - 1])
        p->sorted = 0;
    return LCE_OK;
}

static int node_xyz(reader *p, long i, int extra)
{
    int rc = get_d(p, &p->m->x[i], "x coordinate");
    if (rc == LCE_OK)
        rc = get_d(p, &p->m->y[i], "y coordinate");
    if (rc == LCE_OK)
        rc = get_d(p, &p->m->z[i], "z coordinate");
    while (rc == LCE_OK && extra-- > 0 && !at_end(p)) {
        double uvw;
        rc = get_d(p, &uvw, "parametric coordinate");
    }
    if (rc == LCE_OK)
        rc = expect_end(p);
    p->m->node_tags[i] = 0;
    return rc;
}

static int build_tag_map(reader *p)
{
    long i, n = p->n_nodes;
    for (i = 0; i < n; i++) {
        s_stag[i] = s_tag[i];
        s_sidx[i] = (int32_t)i;
    }
    if (!p->sorted) /* n <= LCE_MAX_NODES */
        lce_sort_pairs(s_stag, s_sidx, (int32_t)n);
    for (i = 1; i < n; i++)
        if (s_stag[i] == s_stag[i - 1])
            return lce_diag_set(p->d, LCE_ERR_PARSE,
                                "%s: node tag %llu defined twice", p->path,
                                (ull)s_stag[i]);
    p->have_nodes = 1;
    return LCE_OK;
}

/* File index of gmsh node tag, or -1. */
static int32_t node_find(const reader *p, ull tag)
{
    long lo = 0, hi = p->n_nodes - 1;
    while (lo <= hi) {
        long mid = lo + (hi - lo) / 2;
        if (s_stag[mid] == tag)
            return s_sidx[mid];
        if (s_stag[mid] < tag)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

static int read_nodes(reader *p)
{
    long n = 0, i;
    int rc;
    if (p->have_nodes)
        return lce_diag_set(p->d, LCE_ERR_PARSE, "%s:%ld: second $Nodes",
                            p->path, p->line);
    rc = need_line(p, "$Nodes");
    p->sorted = 1;
    if (p->version == 22) {
        if (rc == LCE_OK)
            rc = get_l(p, 0, 0x7FFFFFFFL, &n, "number of nodes");
        if (rc == LCE_OK)
            rc = expect_end(p);
        if (rc == LCE_OK)
            rc = node_capacity(p, n);
        for (i = 0; rc == LCE_OK && i < n; i++) {
            rc = need_line(p, "$Nodes");
            if (rc == LCE_OK)
                rc = node_tag(p, i);
            if (rc == LCE_OK)
                rc = node_xyz(p, i, 0);
        }
    } else {
        long blocks, b, done = 0;
        long long lo, hi;
        if (rc == LCE_OK)
            rc = get_l(p, 0, 0x7FFFFFFFL, &blocks, "number of node blocks");
        if (rc == LCE_OK)
            rc = get_l(p, 0, 0x7FFFFFFFL, &n, "number of nodes");
        if (rc == LCE_OK)
            rc = get_ll(p, 0, 0x7FFFFFFFFFFFFFFFLL, &lo, "minimum node tag");
        if (rc == LCE_OK)
            rc = get_ll(p, 0, 0x7FFFFFFFFFFFFFFFLL, &hi, "maximum node tag");
        if (rc == LCE_OK)
            rc = expect_end(p);
        if (rc == LCE_OK)
            rc = node_capacity(p, n);
        /* blocks may be empty; each costs a line, so the file bounds them */
        for (b = 0; rc == LCE_OK && b < blocks; b++) {
            long edim, param, cnt;
            long long etag;
            rc = need_line(p, "$Nodes");
            if (rc == LCE_OK)
                rc = get_l(p, 0, 3, &edim, "entity dimension");
            if (rc == LCE_OK)
                rc = get_ll(p, 0, 0x7FFFFFFFFFFFFFFFLL, &etag, "entity tag");
            if (rc == LCE_OK)
                rc = get_l(p, 0, 1, &param, "parametric flag");
            if (rc == LCE_OK)
                rc = get_l(p, 0, n - done, &cnt, "nodes in block");
            if (rc == LCE_OK)
                rc = expect_end(p);
            for (i = 0; rc == LCE_OK && i < cnt; i++) {
                rc = need_line(p, "$Nodes");
                if (rc == LCE_OK)
                    rc = node_tag(p, done + i);
                if (rc == LCE_OK)
                    rc = expect_end(p);
            }
            for (i = 0; rc == LCE_OK && i < cnt; i++) {
                rc = need_line(p, "$Nodes");
                if (rc == LCE_OK)
                    rc = node_xyz(p, done + i, param ? (int)edim : 0);
            }
            done += cnt;
        }
        if (rc == LCE_OK && done != n)
            rc = lce_diag_set(p->d, LCE_ERR_PARSE,
                              "%s:%ld: node blocks hold %ld nodes, header "
                              "says %ld", p->path, p->line, done, n);
        (void)lo;
        (void)hi;
    }
    if (rc == LCE_OK)
        rc = expect_line(p, "$EndNodes");
    p->n_nodes = n;
    if (p->r != NULL)
        p->r->file_nodes = n;
    if (rc == LCE_OK)
        rc = build_tag_map(p);
    return rc;
}

/* ---- elements ---- */

/* Dimension of gmsh element type t (MSH 2.2 needs it to find the physical
 * group), or -1 if gmsh defines no such type: the MSH_* numbers 1..140 of
 * gmsh's GmshDefines.h (4.x), which leaves 76..78 unused. */
static int type_dim(long t)
{
    static const signed char dim[LCE_MSH_GMSH_TYPES + 1] = {
        -1, 1, 2, 2, 3, 3, 3, 3, 1, 2, 2, 3, 3, 3, 3, 0,   /* 0..15 */
        2,  3, 3, 3, 2, 2, 2, 2, 2, 2, 1, 1, 1, 3, 3, 3,   /* 16..31 */
        3,  3, 2, 3, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,   /* 32..47 */
        2,  2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 1, 1,   /* 48..63 */
        1,  1, 1, 1, 2, 2, 1, 3, 3, 3, 3, 3, -1, -1, -1, 3, /* 64..79 */
        3,  3, 3, 3, 1, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3, 3,   /* 80..95 */
        3,  3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3,   /* 96..111 */
        3,  3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3,   /* 112..127 */
        3,  3, 3, 3, 3, 0, 1, 2, 3, 3, 2, 3, 3};           /* 128..140 */
    return t >= 0 && t <= LCE_MSH_GMSH_TYPES ? dim[t] : -1;
}

/* Refuses a type number gmsh does not define, in both formats: element
 * etag (MSH 2.2), or the element block on this line (etag 0, MSH 4.1). */
static int type_known(reader *p, long type, long long etag)
{
    if (type_dim(type) >= 0)
        return LCE_OK;
    if (etag > 0)
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: element %lld has unknown type %ld",
                            p->path, p->line, etag, type);
    return lce_diag_set(p->d, LCE_ERR_PARSE,
                        "%s:%ld: element block has unknown type %ld",
                        p->path, p->line, type);
}

/* Keeps one tet: node tags, orientation, degeneracy, 2.2 duplicates. */
static int add_tet(reader *p, long long etag, const int32_t v[4], int group,
                   uint32_t mask)
{
    lce_mesh *m = p->m;
    int32_t *t;
    double vol, lmax = 0.0;
    int a, b;
    for (a = 0; a < 4; a++)
        m->node_tags[v[a]] |= mask;
    if (m->n_tets > 0) {
        const int32_t *q = m->tet[m->n_tets - 1];
        int same = 1;
        for (a = 0; a < 4 && same; a++)
            same = q[0] == v[a] || q[1] == v[a] || q[2] == v[a] ||
                   q[3] == v[a];
        if (same) {
            if (p->r != NULL)
                p->r->duplicates++;
            return LCE_OK;
        }
    }
    if (m->n_tets >= LCE_MAX_TETS)
        return lce_diag_set(p->d, LCE_ERR_CAPACITY,
                            "%s:%ld: more than LCE_MAX_TETS=%ld tets (rebuild "
                            "with make MAX_TETS=N)", p->path, p->line,
                            (long)LCE_MAX_TETS);
    t = m->tet[m->n_tets];
    for (a = 0; a < 4; a++)
        t[a] = v[a];
    for (a = 0; a < 4; a++)
        for (b = a + 1; b < 4; b++) {
            double dx = m->x[v[a]] - m->x[v[b]], dy = m->y[v[a]] - m->y[v[b]],
                   dz = m->z[v[a]] - m->z[v[b]];
            double l = sqrt(dx * dx + dy * dy + dz * dz);
            if (l > lmax)
                lmax = l;
        }
    vol = lce_mesh_tet_volume(m, m->n_tets);
    if (!(fabs(vol) > 1e-12 * lmax * lmax * lmax))
        return lce_diag_set(p->d, LCE_ERR_GEOMETRY,
                            "%s:%ld: element %lld is a degenerate tet "
                            "(volume %.3g m^3, longest edge %.3g m)",
                            p->path, p->line, etag, vol, lmax);
    if (vol < 0.0) {
        int32_t s = t[2];
        t[2] = t[3];
        t[3] = s;
        if (p->r != NULL)
            p->r->flipped++;
    }
    m->tet_group[m->n_tets] = group;
    s_tet_elem[m->n_tets] = etag;
    s_tet_line[m->n_tets] = p->line;
    m->n_tets++;
    if (p->r != NULL)
        p->r->tets++;
    return LCE_OK;
}

/* Nodes of gmsh element types 1..31 (GmshDefines.h: line, triangle,
 * quadrangle, tet, hex, prism, pyramid and their higher orders), so that
 * a skipped element's node list, which still tags nodes for the groups,
 * is checked too; 0 for the types above, which are not checked. */
static int type_nodes(long t)
{
    static const unsigned char n[32] = {
        0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1,  /* 0..15 */
        8, 20, 15, 13, 9, 10, 12, 15, 15, 21, 4, 5, 6, 20, 35, 56}; /* ..31 */
    return t >= 1 && t <= 31 ? n[t] : 0;
}

/* Parses the node list of one element (rest of the line) and applies it. */
static int element_nodes(reader *p, long long etag, long type, int group,
                         uint32_t mask)
{
    int32_t v[4];
    int k = 0;
    int rc = LCE_OK;
    while (rc == LCE_OK && !at_end(p)) {
        long long tag;
        int32_t i;
        rc = get_ll(p, 1, 0x7FFFFFFFFFFFFFFFLL, &tag, "element node tag");
        if (rc != LCE_OK)
            break;
        i = node_find(p, (ull)tag);
        if (i < 0)
            return lce_diag_set(p->d, LCE_ERR_RANGE,
                                "%s:%ld: element %lld uses undefined node "
                                "%lld", p->path, p->line, etag, tag);
        if (type == 4) {
            if (k >= 4)
                return lce_diag_set(p->d, LCE_ERR_PARSE,
                                    "%s:%ld: element %lld (4-node tet) has "
                                    "more than 4 nodes", p->path, p->line,
                                    etag);
            v[k] = i;
        } else {
            p->m->node_tags[i] |= mask;
        }
        k++;
    }
    if (rc != LCE_OK)
        return rc;
    if (k == 0)
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: element %lld has no nodes", p->path,
                            p->line, etag);
    if (type != 4 && type_nodes(type) > 0 && k != type_nodes(type))
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: element %lld (gmsh type %ld, %d nodes) "
                            "has %d nodes", p->path, p->line, etag, type,
                            type_nodes(type), k);
    if (type != 4 && type_dim(type) == 3)
        /* a volume element the model has no use for: dropping it would
         * leave a hole in the body */
        return lce_diag_set(p->d, LCE_ERR_FORMAT,
                            "%s:%ld: element %lld is a volume element of "
                            "gmsh type %ld; only 4-node tets (type 4) are "
                            "read (mesh with Mesh.ElementOrder = 1 and no "
                            "recombination)", p->path, p->line, etag, type);
    if (type == 4) {
        if (k != 4)
            return lce_diag_set(p->d, LCE_ERR_PARSE,
                                "%s:%ld: element %lld (4-node tet) has %d "
                                "nodes", p->path, p->line, etag, k);
        return add_tet(p, etag, v, group, mask);
    }
    if (p->r != NULL)
        p->r->skipped[type]++;   /* type_known: 1..LCE_MSH_GMSH_TYPES */
    return LCE_OK;
}

static int elem_capacity(reader *p, long n)
{
    if (n > LCE_MAX_MSH_ENTRIES - p->n_nodes)
        return lce_diag_set(p->d, LCE_ERR_CAPACITY,
                            "%s:%ld: %ld nodes + %ld elements exceed "
                            "LCE_MAX_MSH_ENTRIES=%ld (rebuild with make "
                            "MAX_MSH_ENTRIES=%ld)", p->path, p->line,
                            p->n_nodes, n, (long)LCE_MAX_MSH_ENTRIES,
                            p->n_nodes + n);
    if (p->r != NULL)
        p->r->file_elements = n;
    return LCE_OK;
}

static int read_elements(reader *p)
{
    long n = 0, i;
    int rc;
    if (!p->have_nodes)
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: $Elements before $Nodes", p->path,
                            p->line);
    rc = need_line(p, "$Elements");
    if (p->version == 22) {
        if (rc == LCE_OK)
            rc = get_l(p, 0, 0x7FFFFFFFL, &n, "number of elements");
        if (rc == LCE_OK)
            rc = expect_end(p);
        if (rc == LCE_OK)
            rc = elem_capacity(p, n);
        for (i = 0; rc == LCE_OK && i < n; i++) {
            long long etag;
            long type, ntags, j, phys = 0;
            int g = -1;
            rc = need_line(p, "$Elements");
            if (rc == LCE_OK)
                rc = get_ll(p, 1, 0x7FFFFFFFFFFFFFFFLL, &etag,
                            "element tag");
            if (rc == LCE_OK)
                rc = get_l(p, 1, 1000, &type, "element type");
            if (rc == LCE_OK)
                rc = type_known(p, type, etag);
            if (rc == LCE_OK)
                rc = get_l(p, 0, 64, &ntags, "number of tags");
            for (j = 0; rc == LCE_OK && j < ntags; j++) {
                long t = 0;
                rc = get_l(p, -2147483647L, 2147483647L, &t, "element tag");
                if (j == 0)
                    phys = t;
            }
            if (rc == LCE_OK && phys != 0)
                rc = group_get(p, type_dim(type), phys < 0 ? -phys : phys,
                               &g);
            if (rc == LCE_OK)
                rc = element_nodes(p, etag, type, g,
                                   g >= 0 ? (uint32_t)1 << g : 0u);
        }
    } else {
        long blocks, b, done = 0;
        long long lo, hi;
        if (rc == LCE_OK)
            rc = get_l(p, 0, 0x7FFFFFFFL, &blocks,
                       "number of element blocks");
        if (rc == LCE_OK)
            rc = get_l(p, 0, 0x7FFFFFFFL, &n, "number of elements");
        if (rc == LCE_OK)
            rc = get_ll(p, 0, 0x7FFFFFFFFFFFFFFFLL, &lo,
                        "minimum element tag");
        if (rc == LCE_OK)
            rc = get_ll(p, 0, 0x7FFFFFFFFFFFFFFFLL, &hi,
                        "maximum element tag");
        if (rc == LCE_OK)
            rc = expect_end(p);
        if (rc == LCE_OK)
            rc = elem_capacity(p, n);
        /* blocks may be empty; each costs a line, so the file bounds them */
        for (b = 0; rc == LCE_OK && b < blocks; b++) {
            long edim, type, cnt;
            long long etag;
            const entity *e;
            rc = need_line(p, "$Elements");
            if (rc == LCE_OK)
                rc = get_l(p, 0, 3, &edim, "entity dimension");
            if (rc == LCE_OK)
                rc = get_ll(p, 0, 0x7FFFFFFFFFFFFFFFLL, &etag, "entity tag");
            if (rc == LCE_OK)
                rc = get_l(p, 1, 1000, &type, "element type");
            if (rc == LCE_OK)
                rc = type_known(p, type, 0);
            if (rc == LCE_OK)
                rc = get_l(p, 0, n - done, &cnt, "elements in block");
            if (rc == LCE_OK)
                rc = expect_end(p);
            if (rc != LCE_OK)
                break;
            /* its physical groups come from the entity: without it they
             * would be lost without a word */
            e = entity_find(p, edim, etag);
            if (e == NULL)
                return lce_diag_set(p->d, LCE_ERR_PARSE,
                                    "%s:%ld: element block entity %lld of "
                                    "dimension %ld is not in $Entities",
                                    p->path, p->line, etag, edim);
            for (i = 0; rc == LCE_OK && i < cnt; i++) {
                long long el;
                rc = need_line(p, "$Elements");
                if (rc == LCE_OK)
                    rc = get_ll(p, 1, 0x7FFFFFFFFFFFFFFFLL, &el,
                                "element tag");
                if (rc == LCE_OK)
                    rc = element_nodes(p, el, type, e->first, e->mask);
            }
            done += cnt;
        }
        if (rc == LCE_OK && done != n)
            rc = lce_diag_set(p->d, LCE_ERR_PARSE,
                              "%s:%ld: element blocks hold %ld elements, "
                              "header says %ld", p->path, p->line, done, n);
        (void)lo;
        (void)hi;
    }
    if (rc == LCE_OK)
        rc = expect_line(p, "$EndElements");
    return rc;
}

/* ---- top level ---- */

static int read_format(reader *p)
{
    double v;
    long type, size;
    int rc = need_line(p, "$MeshFormat");
    if (rc == LCE_OK)
        rc = get_d(p, &v, "format version");
    if (rc == LCE_OK)
        rc = get_l(p, 0, 1, &type, "file type (0 = ASCII)");
    if (rc == LCE_OK && type != 0)
        return lce_diag_set(p->d, LCE_ERR_FORMAT,
                            "%s:%ld: binary MSH is not supported; export "
                            "ASCII (gmsh -format msh41 or msh22, "
                            "Mesh.Binary=0)", p->path, p->line);
    if (rc == LCE_OK)
        rc = get_l(p, 0, 64, &size, "data size");
    if (rc == LCE_OK)
        rc = expect_end(p);
    if (rc != LCE_OK)
        return rc;
    if (v == 2.2)
        p->version = 22;
    else if (v == 4.1)
        p->version = 41;
    else
        return lce_diag_set(p->d, LCE_ERR_FORMAT,
                            "%s:%ld: MSH version %g; this reader takes 2.2 "
                            "and 4.1 (gmsh -format msh41)", p->path, p->line,
                            v);
    if (p->r != NULL)
        p->r->version = p->version;
    return expect_line(p, "$EndMeshFormat");
}

/* Skips an unknown section up to its $End line. */
static int skip_section(reader *p)
{
    char end[80];
    int rc;
    if (strlen(p->buf) > 60)
        return lce_diag_set(p->d, LCE_ERR_PARSE,
                            "%s:%ld: section name too long", p->path,
                            p->line);
    sprintf(end, "$End%s", p->buf + 1);
    for (;;) {
        rc = need_line(p, end);
        if (rc != LCE_OK)
            return rc;
        if (strcmp(p->buf, end) == 0)
            return LCE_OK;
    }
}

/* Drops nodes no tet uses (keeping file order) and renumbers the tets. */
static int compact(reader *p)
{
    lce_mesh *m = p->m;
    int32_t i, t, n = 0;
    for (i = 0; i < (int32_t)p->n_nodes; i++)
        s_new[i] = -1;
    for (t = 0; t < m->n_tets; t++) {
        int k;
        for (k = 0; k < 4; k++)
            s_new[m->tet[t][k]] = 0;
    }
    for (i = 0; i < (int32_t)p->n_nodes; i++) {
        if (s_new[i] < 0)
            continue;
        s_new[i] = n;
        m->x[n] = m->x[i];
        m->y[n] = m->y[i];
        m->z[n] = m->z[i];
        m->node_tags[n] = m->node_tags[i];
        n++;
    }
    for (t = 0; t < m->n_tets; t++) {
        int k;
        for (k = 0; k < 4; k++)
            m->tet[t][k] = s_new[m->tet[t][k]];
    }
    if (p->r != NULL)
        p->r->unused_nodes = p->n_nodes - n;
    m->n_nodes = n;
    return LCE_OK;
}

/* Builds the adjacency; a duplicated or non-manifold tet is named by its
 * gmsh element and line (the last of the tets involved, in file order). */
static int adjacency(reader *p)
{
    int32_t bad[3], s;
    int n, i, j;
    int rc = lce_mesh_build_adjacency_named(p->m, p->path, bad, p->d);
    if (rc == LCE_OK || bad[0] < 0)
        return rc;
    n = bad[2] < 0 ? 2 : 3;
    for (i = 1; i < n; i++)   /* kept tets are in file order: sort */
        for (j = i; j > 0 && bad[j - 1] > bad[j]; j--) {
            s = bad[j];
            bad[j] = bad[j - 1];
            bad[j - 1] = s;
        }
    if (n == 2)
        return lce_diag_set(p->d, rc, "%s:%ld: element %lld has the same "
                            "four nodes as element %lld (line %ld)", p->path,
                            s_tet_line[bad[1]], s_tet_elem[bad[1]],
                            s_tet_elem[bad[0]], s_tet_line[bad[0]]);
    return lce_diag_set(p->d, rc, "%s:%ld: element %lld shares a face with "
                        "elements %lld (line %ld) and %lld (line %ld): three "
                        "tets on one face (non-manifold)", p->path,
                        s_tet_line[bad[2]], s_tet_elem[bad[2]],
                        s_tet_elem[bad[0]], s_tet_line[bad[0]],
                        s_tet_elem[bad[1]], s_tet_line[bad[1]]);
}

static int read_all(reader *p)
{
    int rc = next_line(p);
    if (rc == 1 || (rc == LCE_OK && strcmp(p->buf, "$MeshFormat") != 0))
        return lce_diag_set(p->d, LCE_ERR_FORMAT,
                            "%s:%ld: not a gmsh MSH file (no $MeshFormat on "
                            "the first line)", p->path, p->line);
    if (rc == LCE_OK)
        rc = read_format(p);
    while (rc == LCE_OK) {
        rc = next_line(p);
        if (rc == 1) {
            rc = LCE_OK;
            break;
        }
        if (rc != LCE_OK)
            break;
        if (p->buf[0] == 0)
            continue;
        if (strcmp(p->buf, "$PhysicalNames") == 0)
            rc = read_physical_names(p);
        else if (strcmp(p->buf, "$Entities") == 0 && p->version == 41)
            rc = read_entities(p);
        else if (strcmp(p->buf, "$Nodes") == 0)
            rc = read_nodes(p);
        else if (strcmp(p->buf, "$Elements") == 0)
            rc = read_elements(p);
        else if (p->buf[0] == '$' && strncmp(p->buf, "$End", 4) != 0)
            rc = skip_section(p);
        else
            rc = lce_diag_set(p->d, LCE_ERR_PARSE,
                              "%s:%ld: expected a $Section line, found "
                              "'%.40s'", p->path, p->line, p->buf);
    }
    if (rc != LCE_OK)
        return rc;
    if (p->m->n_tets == 0)
        return lce_diag_set(p->d, LCE_ERR_FORMAT,
                            "%s: no linear tetrahedra (gmsh type 4) in the "
                            "file", p->path);
    rc = compact(p);
    if (rc == LCE_OK)
        rc = adjacency(p);
    if (rc == LCE_OK)
        rc = lce_mesh_validate(p->m, p->path, p->d);
    return rc;
}

static reader s_reader;

int lce_msh_read(lce_mesh *m, const char *path, lce_msh_report *r,
                 lce_diag *d)
{
    reader *p = &s_reader;
    int rc;
    memset(p, 0, sizeof *p);
    if (r != NULL)
        memset(r, 0, sizeof *r);
    m->n_nodes = m->n_tets = m->n_groups = 0;
    p->path = path;
    p->m = m;
    p->r = r;
    p->d = d;
    p->f = fopen(path, "r");
    if (p->f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open", path);
    rc = read_all(p);
    fclose(p->f);
    if (rc != LCE_OK)
        m->n_nodes = m->n_tets = m->n_groups = 0;
    return rc;
}
