/*
 * msh2lce.c -- gmsh MSH 2.2 / 4.1 ASCII -> .lcem (meshes/README.md).
 *
 *   msh2lce [--no-reorder] IN.msh OUT.lcem
 *   msh2lce --bench-order IN.msh [REPEATS]
 *
 * The work is in src/msh_read.c and src/mesh_order.c; this file is the
 * command line, the report on stdout, and the element-loop benchmark that
 * measures what the reordering buys (tools/README.md).
 */
#include "lce/msh.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static lce_mesh mesh;
static double fx[LCE_MAX_NODES], fy[LCE_MAX_NODES], fz[LCE_MAX_NODES];

static void usage(void)
{
    fprintf(stderr,
            "usage: msh2lce [--no-reorder] IN.msh OUT.lcem\n"
            "       msh2lce --bench-order IN.msh [REPEATS]\n");
}

static void print_report(const char *in, const lce_msh_report *r)
{
    int t;
    printf("%s: MSH %d.%d, %ld nodes, %ld elements\n", in, r->version / 10,
           r->version % 10, r->file_nodes, r->file_elements);
    printf("kept %ld linear tets (%ld reoriented to positive volume, %ld "
           "duplicate copies merged)\n", r->tets, r->flipped, r->duplicates);
    if (r->unused_nodes > 0)
        printf("dropped %ld nodes that no tet uses\n", r->unused_nodes);
    for (t = 1; t < LCE_MSH_MAX_TYPES; t++)
        if (r->skipped[t] > 0)
            printf("skipped %ld elements of gmsh type %d%s\n", r->skipped[t],
                   t,
                   t == 1 ? " (2-node line)"
                   : t == 2 ? " (3-node triangle)"
                   : t == 15 ? " (point)" : "");
    if (r->skipped[0] > 0)
        printf("skipped %ld elements of gmsh types >= %d\n", r->skipped[0],
               LCE_MSH_MAX_TYPES);
}

/* The element loop of an explicit step, stripped to its memory traffic:
 * gather the 4 nodes of each tet, a few flops, scatter-add 12 forces.
 * Returns seconds per pass. */
static double element_loop(const lce_mesh *m, int repeats, double *check)
{
    clock_t c0;
    int r;
    int32_t t, i;
    for (i = 0; i < m->n_nodes; i++)
        fx[i] = fy[i] = fz[i] = 0.0;
    c0 = clock();
    for (r = 0; r < repeats; r++) {
        for (t = 0; t < m->n_tets; t++) {
            const int32_t *v = m->tet[t];
            double cx = 0.25 * (m->x[v[0]] + m->x[v[1]] + m->x[v[2]] +
                                m->x[v[3]]);
            double cy = 0.25 * (m->y[v[0]] + m->y[v[1]] + m->y[v[2]] +
                                m->y[v[3]]);
            double cz = 0.25 * (m->z[v[0]] + m->z[v[1]] + m->z[v[2]] +
                                m->z[v[3]]);
            int k;
            for (k = 0; k < 4; k++) {
                fx[v[k]] += 1e-3 * (cx - m->x[v[k]]);
                fy[v[k]] += 1e-3 * (cy - m->y[v[k]]);
                fz[v[k]] += 1e-3 * (cz - m->z[v[k]]);
            }
        }
    }
    *check = 0.0;
    for (i = 0; i < m->n_nodes; i++)
        *check += fx[i] * fx[i] + fy[i] * fy[i] + fz[i] * fz[i];
    return (double)(clock() - c0) / CLOCKS_PER_SEC / repeats;
}

static int bench(const char *in, int repeats)
{
    lce_diag d;
    double chk, s;
    int rc = lce_msh_read(&mesh, in, NULL, &d);
    if (rc != LCE_OK) {
        fprintf(stderr, "msh2lce: %s\n", d.msg);
        return 1;
    }
    printf("%s: %ld nodes, %ld tets, %d passes per order\n", in,
           (long)mesh.n_nodes, (long)mesh.n_tets, repeats);
    printf("%-8s %12s %12s %14s\n", "order", "ns/tet", "Mtets/s",
           "mean |i-j|");
    s = element_loop(&mesh, repeats, &chk);
    printf("%-8s %12.2f %12.1f %14.0f\n", "gmsh",
           1e9 * s / mesh.n_tets, 1e-6 * mesh.n_tets / s, lce_mesh_mean_span(&mesh));
    rc = lce_mesh_reorder(&mesh, LCE_ORDER_RANDOM, 12345u, &d);
    if (rc == LCE_OK) {
        s = element_loop(&mesh, repeats, &chk);
        printf("%-8s %12.2f %12.1f %14.0f\n", "random",
               1e9 * s / mesh.n_tets, 1e-6 * mesh.n_tets / s,
               lce_mesh_mean_span(&mesh));
        rc = lce_mesh_reorder(&mesh, LCE_ORDER_HILBERT, 0u, &d);
    }
    if (rc == LCE_OK) {
        s = element_loop(&mesh, repeats, &chk);
        printf("%-8s %12.2f %12.1f %14.0f\n", "hilbert",
               1e9 * s / mesh.n_tets, 1e-6 * mesh.n_tets / s,
               lce_mesh_mean_span(&mesh));
    }
    if (rc != LCE_OK) {
        fprintf(stderr, "msh2lce: %s\n", d.msg);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    lce_msh_report r;
    lce_diag d;
    int reorder = 1, a = 1, rc;
    if (argc >= 3 && strcmp(argv[1], "--bench-order") == 0) {
        int repeats = 20;
        if (argc == 4) {
            char *end;
            long v = strtol(argv[3], &end, 10);
            if (*end != 0 || v < 1 || v > 100000) {
                usage();
                return 2;
            }
            repeats = (int)v;
        } else if (argc != 3) {
            usage();
            return 2;
        }
        return bench(argv[2], repeats);
    }
    if (argc > 1 && strcmp(argv[1], "--no-reorder") == 0) {
        reorder = 0;
        a = 2;
    }
    if (argc - a != 2) {
        usage();
        return 2;
    }
    rc = lce_msh_read(&mesh, argv[a], &r, &d);
    if (rc == LCE_OK && reorder)
        rc = lce_mesh_reorder(&mesh, LCE_ORDER_HILBERT, 0u, &d);
    if (rc == LCE_OK)
        rc = lce_mesh_write(&mesh, argv[a + 1], &d);
    if (rc != LCE_OK) {
        fprintf(stderr, "msh2lce: %s\n", d.msg);
        return 1;
    }
    print_report(argv[a], &r);
    printf("wrote %s: %ld nodes, %ld tets, %ld groups, volume %.9g m^3, %lu "
           "bytes%s\n", argv[a + 1], (long)mesh.n_nodes, (long)mesh.n_tets,
           (long)mesh.n_groups, lce_mesh_volume(&mesh),
           (unsigned long)lce_mesh_file_size(&mesh),
           reorder ? " (Hilbert node order)" : " (gmsh order)");
    return 0;
}
