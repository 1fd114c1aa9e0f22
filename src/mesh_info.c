/*
 * mesh_info.c -- a human-readable summary of a mesh (`lce info MESH`).
 *
 * Quality is the radius ratio q = 3 r_in / r_circ (1 for the regular tet,
 * -> 0 for slivers): r_in = 3V / (sum of face areas), and r_circ from the
 * circumcentre formula  |a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b)
 * = 12 V (c - x0)  with a, b, c the edges from vertex 0.
 */
#include "lce/mesh.h"
#include "lce/frank.h"

#include <math.h>
#include <stdio.h>

typedef struct vec3 {
    double x, y, z;
} vec3;

static vec3 sub(const lce_mesh *m, int32_t a, int32_t b)
{
    vec3 v;
    v.x = m->x[a] - m->x[b];
    v.y = m->y[a] - m->y[b];
    v.z = m->z[a] - m->z[b];
    return v;
}

static vec3 cross(vec3 a, vec3 b)
{
    vec3 c;
    c.x = a.y * b.z - a.z * b.y;
    c.y = a.z * b.x - a.x * b.z;
    c.z = a.x * b.y - a.y * b.x;
    return c;
}

static double dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static double norm(vec3 a) { return sqrt(dot(a, a)); }

/* Radius ratio 3 r_in / r_circ of tet t. */
static double radius_ratio(const lce_mesh *m, int32_t t)
{
    const int32_t *v = m->tet[t];
    vec3 a = sub(m, v[1], v[0]), b = sub(m, v[2], v[0]), c = sub(m, v[3], v[0]);
    vec3 bc = cross(b, c), ca = cross(c, a), ab = cross(a, b), w;
    double vol6 = dot(a, bc), area2, rin, rcirc;
    area2 = norm(bc) + norm(ca) + norm(ab) +
            norm(cross(sub(m, v[2], v[1]), sub(m, v[3], v[1])));
    if (vol6 == 0.0 || area2 == 0.0)
        return 0.0;
    rin = fabs(vol6) / area2;   /* 3V / A = (vol6/2) / (area2/2) */
    w.x = dot(a, a) * bc.x + dot(b, b) * ca.x + dot(c, c) * ab.x;
    w.y = dot(a, a) * bc.y + dot(b, b) * ca.y + dot(c, c) * ab.y;
    w.z = dot(a, a) * bc.z + dot(b, b) * ca.z + dot(c, c) * ab.z;
    rcirc = norm(w) / (2.0 * fabs(vol6));
    return 3.0 * rin / rcirc;
}

/* Area of the face of tet t opposite local vertex k, m^2. */
static double face_area(const lce_mesh *m, int32_t t, int k)
{
    int32_t f[3];
    int j, n = 0;
    for (j = 0; j < 4; j++)
        if (j != k)
            f[n++] = m->tet[t][j];
    return 0.5 * norm(cross(sub(m, f[1], f[0]), sub(m, f[2], f[0])));
}

int lce_mesh_info_print(FILE *f, const lce_mesh *m)
{
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    double emin = HUGE_VAL, emax = 0.0, qmin = HUGE_VAL, qmax = 0.0,
           qsum = 0.0, vmin = HUGE_VAL, vmax = 0.0;
    double gvol[LCE_MAX_GROUPS], garea[LCE_MAX_GROUPS], barea = 0.0;
    long gnodes[LCE_MAX_GROUPS], gtets[LCE_MAX_GROUPS], nbface = 0;
    int32_t i, t;
    int g, k;
    size_t used;
    for (g = 0; g < LCE_MAX_GROUPS; g++) {
        gvol[g] = garea[g] = 0.0;
        gnodes[g] = gtets[g] = 0;
    }
    for (i = 0; i < m->n_nodes; i++) {
        double p[3];
        p[0] = m->x[i];
        p[1] = m->y[i];
        p[2] = m->z[i];
        for (k = 0; k < 3; k++) {
            if (i == 0 || p[k] < lo[k])
                lo[k] = p[k];
            if (i == 0 || p[k] > hi[k])
                hi[k] = p[k];
        }
        for (g = 0; g < m->n_groups; g++)
            if (m->node_tags[i] & ((uint32_t)1 << g))
                gnodes[g]++;
    }
    for (t = 0; t < m->n_tets; t++) {
        const int32_t *v = m->tet[t];
        double vol = lce_mesh_tet_volume(m, t), q = radius_ratio(m, t);
        int a, b;
        for (a = 0; a < 4; a++)
            for (b = a + 1; b < 4; b++) {
                double l = norm(sub(m, v[a], v[b]));
                if (l < emin)
                    emin = l;
                if (l > emax)
                    emax = l;
            }
        if (q < qmin)
            qmin = q;
        if (q > qmax)
            qmax = q;
        qsum += q;
        if (vol < vmin)
            vmin = vol;
        if (vol > vmax)
            vmax = vol;
        if (m->tet_group[t] >= 0 && m->tet_group[t] < m->n_groups) {
            gtets[m->tet_group[t]]++;
            gvol[m->tet_group[t]] += vol;
        }
        /* boundary faces whose three nodes all carry a group's tag */
        for (k = 0; k < 4; k++) {
            uint32_t common = 0xFFFFFFFFu;
            double area;
            if (m->adj[t][k] >= 0)
                continue;
            area = face_area(m, t, k);
            barea += area;
            nbface++;
            for (a = 0; a < 4; a++)
                if (a != k)
                    common &= m->node_tags[v[a]];
            for (g = 0; g < m->n_groups; g++)
                if (common & ((uint32_t)1 << g))
                    garea[g] += area;
        }
    }
    used = (size_t)m->n_nodes * (3 * sizeof(double) + sizeof(uint32_t)) +
           (size_t)m->n_tets * (9 * sizeof(int32_t)) +
           (size_t)m->n_groups * sizeof(lce_group);
    if (m->n_tets == 0) {
        emin = emax = qmin = qmax = vmin = vmax = 0.0;
        qsum = 0.0;
    }
    fprintf(f, "nodes: %ld\n", (long)m->n_nodes);
    fprintf(f, "tets: %ld\n", (long)m->n_tets);
    fprintf(f, "volume: %.9g m^3\n", lce_mesh_volume(m));
    fprintf(f, "bbox: x [%.6g, %.6g] y [%.6g, %.6g] z [%.6g, %.6g] m\n",
            lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    fprintf(f, "size: %.6g x %.6g x %.6g m\n", hi[0] - lo[0], hi[1] - lo[1],
            hi[2] - lo[2]);
    fprintf(f, "edge length: min %.4g max %.4g m\n", emin, emax);
    fprintf(f, "tet volume: min %.4g max %.4g m^3\n", vmin, vmax);
    fprintf(f, "radius ratio (3 r_in/r_circ, 1 = regular): min %.4f mean "
            "%.4f max %.4f\n", qmin,
            m->n_tets > 0 ? qsum / (double)m->n_tets : 0.0, qmax);
    fprintf(f, "boundary: %ld faces, %.6g m^2\n", nbface, barea);
    {
        /* the neighbour term's effective Frank constant per direction
         * (frank.h): 1 where the two-point differences are consistent */
        double M[3][3];
        lce_frank_tensor(m, M);
        fprintf(f, "neighbour term (frank_mode = area): effective K / "
                "frank_K along x, y, z %.4f, %.4f, %.4f (off-diagonal xy "
                "%.3g, xz %.3g, yz %.3g)\n", M[0][0], M[1][1], M[2][2],
                M[0][1], M[0][2], M[1][2]);
    }
    fprintf(f, "groups: %ld\n", (long)m->n_groups);
    for (g = 0; g < m->n_groups; g++) {
        const lce_group *gr = &m->groups[g];
        fprintf(f, "  group %d '%s' (dim %ld, gmsh tag %ld): %ld nodes",
                g, gr->name, (long)gr->dim, (long)gr->id, gnodes[g]);
        if (gr->dim == 3)
            fprintf(f, ", %ld tets, %.6g m^3\n", gtets[g], gvol[g]);
        else
            fprintf(f, ", boundary area %.6g m^2\n", garea[g]);
    }
    fprintf(f, "memory: this build reserves %lu bytes per mesh "
            "(sizeof(lce_mesh); LCE_MAX_NODES=%ld LCE_MAX_TETS=%ld), "
            "this mesh uses %lu (%.1f%%)\n",
            (unsigned long)sizeof(lce_mesh), (long)LCE_MAX_NODES,
            (long)LCE_MAX_TETS, (unsigned long)used,
            100.0 * (double)used / (double)sizeof(lce_mesh));
    return ferror(f) ? LCE_ERR_IO : LCE_OK;
}
