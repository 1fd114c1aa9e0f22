/*
 * msh.h -- the converter's core: gmsh MSH 2.2 / 4.1 ASCII files into an
 * lce_mesh (src/msh_read.c), and node/tet renumbering for memory locality
 * (src/mesh_order.c).  tools/msh2lce.c is a thin command line around it.
 *
 * The text is treated as hostile: lines are bounded (LCE_MSH_LINE), every
 * number is parsed with strtod/strtoll and an end-pointer and errno check,
 * every count is checked against a capacity before it is used as a loop
 * bound, and errors read "FILE:LINE: what".
 */
#ifndef LCE_MSH_H
#define LCE_MSH_H

#include "lce/mesh.h"

/* Longest text line the reader accepts, bytes including the newline. */
#ifndef LCE_MSH_LINE
#define LCE_MSH_LINE 16384
#endif

/* Geometric entities ($Entities, MSH 4.1) the reader can hold. */
#ifndef LCE_MSH_MAX_ENTITIES
#define LCE_MSH_MAX_ENTITIES 4096
#endif

/* gmsh element types are 1..LCE_MSH_GMSH_TYPES (gmsh 4.x, GmshDefines.h;
 * 76..78 are unused); any other type number in a file is refused. */
#define LCE_MSH_GMSH_TYPES 140

/* Size of lce_msh_report.skipped: one counter per type number. */
#define LCE_MSH_MAX_TYPES (LCE_MSH_GMSH_TYPES + 1)

/* What the reader found and did (for the converter's report). */
typedef struct lce_msh_report {
    int version;           /* 22 (MSH 2.2) or 41 (MSH 4.1) */
    long file_nodes;       /* nodes listed in $Nodes */
    long file_elements;    /* elements listed in $Elements (all types) */
    long tets;             /* linear tetrahedra kept (gmsh type 4) */
    long flipped;          /* tets whose vertex order was swapped to make the
                              reference volume positive */
    long duplicates;       /* tets repeated with the same four nodes (MSH 2.2
                              writes one copy per physical group), merged */
    long unused_nodes;     /* nodes no tet uses, dropped */
    long skipped[LCE_MSH_MAX_TYPES]; /* non-tet elements by gmsh type number
                              (their nodes still get their groups' tags);
                              skipped[0] is unused */
} lce_msh_report;

/* Reads a gmsh ASCII file (MSH 2.2 or 4.1) into m: keeps linear tets,
 * orients each to positive volume, rejects degenerate tets (|V| <= 1e-12
 * Lmax^3, naming the gmsh element number), tags nodes with the physical
 * groups of every element that holds them, drops nodes no tet uses, builds
 * the adjacency and validates.  Node and tet order is gmsh's.  Capacities:
 * nodes + elements of the file <= LCE_MAX_MSH_ENTRIES, nodes <=
 * LCE_MAX_NODES, tets <= LCE_MAX_TETS, physical groups <= LCE_MAX_GROUPS.
 * r may be NULL.  On failure m is empty and d says "FILE:LINE: what". */
int lce_msh_read(lce_mesh *m, const char *path, lce_msh_report *r,
                 lce_diag *d);

/* Sorts the pairs (key[i], idx[i]), i < n, by key: in-place heap sort, no
 * recursion, O(n log n). */
void lce_sort_pairs(uint64_t *key, int32_t *idx, int32_t n);

/* Mean |i - j| over the node pairs of every tet edge: a locality figure of
 * the numbering that does not depend on the machine. */
double lce_mesh_mean_span(const lce_mesh *m);

/* Node orderings for lce_mesh_reorder. */
enum {
    LCE_ORDER_HILBERT = 1, /* nodes along a 3-D Hilbert curve (21 bits per
                              axis over the cubic bounding box); tets by their
                              smallest new node index */
    LCE_ORDER_RANDOM = 2   /* nodes and tets shuffled (xorshift from seed):
                              the worst case, for benchmarks */
};

/* Renumbers the nodes and tets of m (tags, groups and orientation travel
 * with them) and rebuilds the adjacency.  Fixed static scratch of
 * (LCE_MAX_NODES + LCE_MAX_TETS) x 12 bytes; not re-entrant. */
int lce_mesh_reorder(lce_mesh *m, int order, uint32_t seed, lce_diag *d);

#endif
