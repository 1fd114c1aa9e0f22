/*
 * msh2lce.c -- gmsh MSH 2.2 / 4.1 ASCII -> .lcem (meshes/README.md).
 *
 *   msh2lce [--no-reorder] IN.msh OUT.lcem
 *   msh2lce --bench-order IN.msh [REPEATS]
 *
 * The work is in src/msh_read.c and src/mesh_order.c; this file is the
 * command line, the report on stdout, and the element-loop benchmark that
 * measures what the reordering buys (tools/README.md).  Exit codes are
 * lce's (meshes/scenes/README.md): 0 done, 2 usage or bad input, 3 a file
 * (or stdout) cannot be read or written.
 */
#include "lce/msh.h"
#include "lce/scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static lce_mesh mesh;
static double fx[LCE_MAX_NODES], fy[LCE_MAX_NODES], fz[LCE_MAX_NODES];

static const char help_text[] =
    "usage: msh2lce [--no-reorder] IN.msh OUT.lcem\n"
    "       msh2lce --bench-order IN.msh [REPEATS]\n"
    "       msh2lce --help\n"
    "converts a gmsh MSH 2.2 / 4.1 ASCII mesh to .lcem (tools/README.md);\n"
    "exit codes: 0 done, 2 usage or bad input, 3 a file cannot be read or "
    "written\n";

/* A usage error: one line naming what is wrong; exit code 2. */
static int usage_error(const char *fmt, const char *arg)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 0)))
#endif
    ;
static int usage_error(const char *fmt, const char *arg)
{
    fputs("msh2lce: ", stderr);
    fprintf(stderr, fmt, arg);
    fputs(" (see msh2lce --help)\n", stderr);
    return LCE_EXIT_USAGE;
}

/* The exit code, after checking that the report reached stdout. */
static int finish(int code)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "msh2lce: cannot write to standard output\n");
        return code == LCE_EXIT_OK ? LCE_EXIT_IO : code;
    }
    return code;
}

/* Refuses rc with its one-line message; the exit code. */
static int fail(int rc, const lce_diag *d)
{
    fprintf(stderr, "msh2lce: %s\n", d->msg);
    return lce_cli_exit_code(rc);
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
    if (rc != LCE_OK)
        return fail(rc, &d);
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
    if (rc != LCE_OK)
        return fail(rc, &d);
    return LCE_EXIT_OK;
}

int main(int argc, char **argv)
{
    lce_msh_report r;
    lce_diag d;
    const char *arg[2];
    int reorder = 1, bench_mode = 0, n = 0, a, rc;
    for (a = 1; a < argc; a++) {
        const char *s = argv[a];
        if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
            fputs(help_text, stdout);
            return finish(LCE_EXIT_OK);
        } else if (strcmp(s, "--no-reorder") == 0) {
            reorder = 0;
        } else if (strcmp(s, "--bench-order") == 0) {
            bench_mode = 1;
        } else if (s[0] == '-') {
            /* also keeps "msh2lce in.msh -o" from writing a file "-o" */
            return usage_error("unknown option '%s'", s);
        } else if (n == 2) {
            return usage_error("unexpected argument '%s'", s);
        } else {
            arg[n++] = s;
        }
    }
    if (bench_mode) {
        int repeats = 20;
        if (!reorder)
            return usage_error("%s does not go with --bench-order",
                               "--no-reorder");
        if (n == 0)
            return usage_error("no IN.msh given after %s", "--bench-order");
        if (n == 2) {
            char *end;
            long v = strtol(arg[1], &end, 10);
            if (end == arg[1] || *end != 0 || v < 1 || v > 100000)
                return usage_error("REPEATS must be an integer in 1..100000, "
                                   "not '%s'", arg[1]);
            repeats = (int)v;
        }
        return finish(bench(arg[0], repeats));
    }
    if (n < 2)
        return usage_error("%s", n == 0 ? "no IN.msh and OUT.lcem given"
                                        : "no OUT.lcem given");
    rc = lce_msh_read(&mesh, arg[0], &r, &d);
    if (rc == LCE_OK && reorder)
        rc = lce_mesh_reorder(&mesh, LCE_ORDER_HILBERT, 0u, &d);
    if (rc == LCE_OK)
        rc = lce_mesh_write(&mesh, arg[1], &d);
    if (rc != LCE_OK)
        return fail(rc, &d);
    print_report(arg[0], &r);
    printf("wrote %s: %ld nodes, %ld tets, %ld groups, volume %.9g m^3, %lu "
           "bytes%s\n", arg[1], (long)mesh.n_nodes, (long)mesh.n_tets,
           (long)mesh.n_groups, lce_mesh_volume(&mesh),
           (unsigned long)lce_mesh_file_size(&mesh),
           reorder ? " (Hilbert node order)" : " (gmsh order)");
    return finish(LCE_EXIT_OK);
}
