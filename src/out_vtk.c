/*
 * out_vtk.c -- the deformed mesh and its fields as a legacy VTK file
 * ("Simple Legacy Formats" of the VTK file-format document, version 3.0),
 * BINARY: keywords in ASCII, numbers in big-endian binary (the only byte
 * order the legacy format knows), a newline after each binary block.
 *
 *   POINTS n double              deformed positions, m
 *   CELLS n 5n / CELL_TYPES n    int: 4 i0 i1 i2 i3 / 10 (VTK_TETRA)
 *   CELL_DATA n
 *     VECTORS director double    lab-frame director R n_body (unit)
 *     TENSORS Q double           lab-frame order tensor S/2 (3nn - I)
 *     TENSORS strain_E double    Green-Lagrange strain (reference frame)
 *     TENSORS stress double      Cauchy stress, Pa
 *     SCALARS detF double 1      det F
 *   POINT_DATA n
 *     VECTORS displacement double   x - X, m
 *     VECTORS velocity double       m/s
 * Tensors are written row by row (VTK reads t[0..2] as the first row).
 * Per-cell fields come from lce_world_tet_fields, called once per section
 * so no per-tet buffer is needed.
 */
#include "lce/output.h"

#include <inttypes.h>
#include <string.h>

/* Appends v as 8 big-endian bytes (IEEE 754 double assumed, as everywhere
 * the program runs; the byte order is made explicit, not assumed). */
static int put_f64(FILE *f, double v)
{
    unsigned char b[8];
    uint64_t u;
    int k;
    memcpy(&u, &v, 8);
    for (k = 0; k < 8; k++)
        b[k] = (unsigned char)(u >> (56 - 8 * k));
    return fwrite(b, 1, 8, f) == 8 ? 0 : -1;
}

static int put_i32(FILE *f, int32_t v)
{
    unsigned char b[4];
    uint32_t u = (uint32_t)v;
    b[0] = (unsigned char)(u >> 24);
    b[1] = (unsigned char)(u >> 16);
    b[2] = (unsigned char)(u >> 8);
    b[3] = (unsigned char)u;
    return fwrite(b, 1, 4, f) == 4 ? 0 : -1;
}

enum { CF_DIRECTOR, CF_Q, CF_E, CF_SIGMA, CF_DETF };

/* One CELL_DATA section: header line, n values per tet, newline. */
static int vtk_cell_field(FILE *f, const lce_world *w, int which)
{
    static const char *const head[] = {
        "VECTORS director double\n", "TENSORS Q double\n",
        "TENSORS strain_E double\n", "TENSORS stress double\n",
        "SCALARS detF double 1\nLOOKUP_TABLE default\n"};
    int32_t t;
    if (fputs(head[which], f) < 0)
        return -1;
    for (t = 0; t < w->n_tets; t++) {
        lce_tet_fields tf;
        const double *v;
        int n, k;
        lce_world_tet_fields(w, t, &tf);
        switch (which) {
        case CF_DIRECTOR: v = tf.n_lab; n = 3; break;
        case CF_Q: v = tf.Q_lab; n = 9; break;
        case CF_E: v = tf.E; n = 9; break;
        case CF_SIGMA: v = tf.sigma; n = 9; break;
        default: v = &tf.J; n = 1; break;
        }
        for (k = 0; k < n; k++)
            if (put_f64(f, v[k]) != 0)
                return -1;
    }
    return fputc('\n', f) == EOF ? -1 : 0;
}

static int vtk_body(FILE *f, const lce_world *w)
{
    const lce_mesh *m = w->mesh;
    int32_t i, t;
    int k;
    if (fprintf(f, "# vtk DataFile Version 3.0\n"
                   "lce nematic elastomer: step %" PRId64 ", t = %.9g s\n"
                   "BINARY\nDATASET UNSTRUCTURED_GRID\n"
                   "POINTS %" PRId32 " double\n",
                w->step, w->t, w->n_nodes) < 0)
        return -1;
    for (i = 0; i < w->n_nodes; i++)
        if (put_f64(f, (double)w->x[i]) || put_f64(f, (double)w->y[i])
            || put_f64(f, (double)w->z[i]))
            return -1;
    if (fprintf(f, "\nCELLS %" PRId32 " %ld\n", w->n_tets,
                5L * (long)w->n_tets) < 0)
        return -1;
    for (t = 0; t < w->n_tets; t++) {
        if (put_i32(f, 4))
            return -1;
        for (k = 0; k < 4; k++)
            if (put_i32(f, m->tet[t][k]))
                return -1;
    }
    if (fprintf(f, "\nCELL_TYPES %" PRId32 "\n", w->n_tets) < 0)
        return -1;
    for (t = 0; t < w->n_tets; t++)
        if (put_i32(f, 10))   /* VTK_TETRA */
            return -1;
    if (fprintf(f, "\nCELL_DATA %" PRId32 "\n", w->n_tets) < 0)
        return -1;
    for (k = CF_DIRECTOR; k <= CF_DETF; k++)
        if (vtk_cell_field(f, w, k) != 0)
            return -1;
    if (fprintf(f, "POINT_DATA %" PRId32 "\nVECTORS displacement double\n",
                w->n_nodes) < 0)
        return -1;
    for (i = 0; i < w->n_nodes; i++)
        if (put_f64(f, (double)w->x[i] - m->x[i])
            || put_f64(f, (double)w->y[i] - m->y[i])
            || put_f64(f, (double)w->z[i] - m->z[i]))
            return -1;
    if (fputs("\nVECTORS velocity double\n", f) < 0)
        return -1;
    for (i = 0; i < w->n_nodes; i++)
        if (put_f64(f, (double)w->vx[i]) || put_f64(f, (double)w->vy[i])
            || put_f64(f, (double)w->vz[i]))
            return -1;
    return fputc('\n', f) == EOF ? -1 : 0;
}

int lce_vtk_write(const char *path, const lce_world *w, lce_diag *d)
{
    lce_outfile o;
    int r;
    int32_t t;
    if (w->mesh == NULL || w->n_nodes <= 0 || w->n_tets <= 0
        || w->n_nodes > w->mesh->n_nodes || w->n_tets > w->mesh->n_tets)
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "%s: world has no mesh or inconsistent counts",
                            path != NULL ? path : "(null)");
    for (t = 0; t < w->n_tets; t++) {
        int k;
        for (k = 0; k < 4; k++)
            if (w->mesh->tet[t][k] < 0 || w->mesh->tet[t][k] >= w->n_nodes)
                return lce_diag_set(d, LCE_ERR_RANGE,
                                    "%s: tet %ld node out of range", path,
                                    (long)t);
    }
    r = lce_outfile_open(&o, path, "wb", d);
    if (r != LCE_OK)
        return r;
    if (vtk_body(o.f, w) != 0) {
        lce_outfile_abort(&o);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed", o.tmp);
    }
    return lce_outfile_commit(&o, d);
}
