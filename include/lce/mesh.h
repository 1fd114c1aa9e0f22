/*
 * mesh.h -- the reference mesh: nodes, linear tetrahedra, physical-group
 * tags and face adjacency, held in caller-owned fixed arrays.
 *
 * On-disk form (.lcem): see meshes/README.md.  The reader treats the file as
 * hostile; see src/mesh_io.c.
 */
#ifndef LCE_MESH_H
#define LCE_MESH_H

#include <stdio.h>

#include "lce/lce.h"

/* One physical group (gmsh "physical" entity). */
typedef struct lce_group {
    int32_t id;                  /* gmsh physical tag */
    int32_t dim;                 /* 0 point, 1 curve, 2 surface, 3 volume */
    char name[LCE_GROUP_NAME];   /* NUL-terminated, e.g. "clamp_left" */
} lce_group;

/* The reference mesh.  Declare it static (it is large). */
typedef struct lce_mesh {
    int32_t n_nodes;
    int32_t n_tets;
    int32_t n_groups;
    double x[LCE_MAX_NODES];     /* reference coordinates, m */
    double y[LCE_MAX_NODES];
    double z[LCE_MAX_NODES];
    /* bit g set: the node lies on an entity of group g (index into groups) */
    uint32_t node_tags[LCE_MAX_NODES];
    /* node indices, ordered so the reference volume is positive */
    int32_t tet[LCE_MAX_TETS][4];
    /* index into groups of the tet's volume group, or -1 */
    int32_t tet_group[LCE_MAX_TETS];
    /* tet across the face opposite local vertex k, or -1 on the boundary */
    int32_t adj[LCE_MAX_TETS][4];
    lce_group groups[LCE_MAX_GROUPS];
} lce_mesh;

/* Reads and validates a .lcem file into m.  On failure m is left empty
 * (n_nodes = n_tets = 0) and d says "PATH: what (where)". */
int lce_mesh_read(lce_mesh *m, const char *path, lce_diag *d);

/* Same, from a memory buffer (for tests and fuzzing); name is used in
 * messages. */
int lce_mesh_read_buffer(lce_mesh *m, const unsigned char *buf, size_t n,
                         const char *name, lce_diag *d);

/* Writes m to path atomically (temporary file, then rename). */
int lce_mesh_write(const lce_mesh *m, const char *path, lce_diag *d);

/* Serialises m into buf (capacity cap bytes); *n gets the size. */
int lce_mesh_write_buffer(const lce_mesh *m, unsigned char *buf, size_t cap,
                          size_t *n, lce_diag *d);

/* Bytes the serialised form of m takes. */
size_t lce_mesh_file_size(const lce_mesh *m);

/* Checks m in memory: index ranges, finite coordinates, positive volumes,
 * adjacency symmetric.  Used by the reader and the converter. */
int lce_mesh_validate(const lce_mesh *m, const char *name, lce_diag *d);

/* Recomputes m->adj from the tets (face matching); refuses tets with the
 * same four nodes and faces shared by three tets.  Messages say "mesh: ". */
int lce_mesh_build_adjacency(lce_mesh *m, lce_diag *d);

/* The same with name in messages; on a duplicate (or non-manifold) tet,
 * bad (if not NULL) gets the two (three) tets involved, in the order of
 * the message, the unused entry -1 (for the converter's FILE:LINE). */
int lce_mesh_build_adjacency_named(lce_mesh *m, const char *name,
                                   int32_t bad[3], lce_diag *d);

/* Index of the first byte of the NUL-terminated s outside printable ASCII
 * (0x20..0x7E), or -1: the rule for group names (meshes/README.md). */
int lce_mesh_name_bad_byte(const char *s);

/* Index of the group called name, or -1. */
int lce_mesh_group_find(const lce_mesh *m, const char *name);

/* Signed reference volume of tet t, m^3. */
double lce_mesh_tet_volume(const lce_mesh *m, int32_t t);

/* Total reference volume, m^3. */
double lce_mesh_volume(const lce_mesh *m);

/* Prints a human-readable summary of m to f: "nodes: N", "tets: N",
 * "volume: V m^3", bounding box (m), edge-length range (m), radius-ratio
 * quality range (3 r_in / r_circ, 1 = regular), counts per group and the
 * memory the build reserves (sizeof(lce_mesh)) against what m uses.
 * Returns 0 or LCE_ERR_IO when writing fails.  src/mesh_info.c. */
int lce_mesh_info_print(FILE *f, const lce_mesh *m);

#endif
