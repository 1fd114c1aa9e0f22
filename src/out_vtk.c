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
 *     TENSORS F double           deformation gradient dx/dX (row-major)
 *     SCALARS principal_stretch double 3
 *                                sqrt of the eigenvalues of C = F^T F,
 *                                descending (lce_principal_stretches)
 *   POINT_DATA n
 *     VECTORS displacement double   x - X, m
 *     VECTORS velocity double       m/s
 * Tensors are written row by row (VTK reads t[0..2] as the first row).
 * Per-cell fields come from lce_world_tet_fields, called once per section
 * so no per-tet buffer is needed.
 */
#include "lce/output.h"
#include "lce/director.h"

#include <inttypes.h>
#include <string.h>

/* The 8 bytes of v, big-endian (legacy VTK) or little-endian (VTK XML as
 * its header says): IEEE 754 double assumed, as everywhere the program
 * runs; the byte order is made explicit, not assumed. */
static void f64_bytes(double v, int big, unsigned char b[8])
{
    uint64_t u;
    int k;
    memcpy(&u, &v, 8);
    for (k = 0; k < 8; k++)
        b[k] = (unsigned char)(u >> (big ? 56 - 8 * k : 8 * k));
}

/* Appends v as 8 big-endian bytes. */
static int put_f64(FILE *f, double v)
{
    unsigned char b[8];
    f64_bytes(v, 1, b);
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

/* The per-cell fields of both writers, in file order. */
enum { CF_DIRECTOR, CF_Q, CF_E, CF_SIGMA, CF_DETF, CF_F, CF_STRETCH,
       CF_COUNT };
static const char *const cf_name[CF_COUNT] = {
    "director", "Q", "strain_E", "stress", "detF", "F", "principal_stretch"};
static const int cf_width[CF_COUNT] = {3, 9, 9, 9, 1, 9, 3};

/* The values of field `which` of tet t; returns a pointer into tf or buf. */
static const double *cell_values(const lce_world *w, int32_t t, int which,
                                 lce_tet_fields *tf, double buf[3])
{
    lce_world_tet_fields(w, t, tf);
    switch (which) {
    case CF_DIRECTOR: return tf->n_lab;
    case CF_Q: return tf->Q_lab;
    case CF_E: return tf->E;
    case CF_SIGMA: return tf->sigma;
    case CF_DETF: return &tf->J;
    case CF_F: return tf->F;
    default: lce_principal_stretches(tf->F, buf); return buf;
    }
}

/* One CELL_DATA section: header line, n values per tet, newline. */
static int vtk_cell_field(FILE *f, const lce_world *w, int which)
{
    static const char *const head[CF_COUNT] = {
        "VECTORS director double\n", "TENSORS Q double\n",
        "TENSORS strain_E double\n", "TENSORS stress double\n",
        "SCALARS detF double 1\nLOOKUP_TABLE default\n",
        "TENSORS F double\n",
        "SCALARS principal_stretch double 3\nLOOKUP_TABLE default\n"};
    int32_t t;
    if (fputs(head[which], f) < 0)
        return -1;
    for (t = 0; t < w->n_tets; t++) {
        lce_tet_fields tf;
        double buf[3];
        const double *v = cell_values(w, t, which, &tf, buf);
        int k;
        for (k = 0; k < cf_width[which]; k++)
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
    for (k = 0; k < CF_COUNT; k++)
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

/* The world must have a mesh and every tet's nodes in range. */
static int world_check(const char *path, const lce_world *w, lce_diag *d)
{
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
    return LCE_OK;
}

static int vtu_body(FILE *f, const lce_world *w, double strain);

/* Writes PATH (atomically): the legacy file (xml 0) or the .vtu frame. */
static int vtk_file(const char *path, const lce_world *w, int xml,
                    double strain, lce_diag *d)
{
    lce_outfile o;
    int r = world_check(path, w, d);
    if (r != LCE_OK)
        return r;
    r = lce_outfile_open(&o, path, "wb", d);
    if (r != LCE_OK)
        return r;
    if ((xml ? vtu_body(o.f, w, strain) : vtk_body(o.f, w)) != 0) {
        lce_outfile_abort(&o);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed", o.tmp);
    }
    return lce_outfile_commit(&o, d);
}

int lce_vtk_write(const char *path, const lce_world *w, lce_diag *d)
{
    return vtk_file(path, w, 0, 0.0, d);
}

/* ------------------------------------------------------------------
 * VTK XML UnstructuredGrid (.vtu), the frames of a ParaView time series:
 * the same fields as above, each DataArray format="binary" (inline
 * base64 of a UInt32 byte count followed by the little-endian values,
 * encoded as one stream: the uncompressed layout of the VTK XML format),
 * and FieldData TimeValue (s) and strain (applied, no unit).
 * ------------------------------------------------------------------ */

/* A base64 encoder writing to a stream, no line breaks. */
typedef struct b64 {
    FILE *f;
    unsigned char b[3];
    int n;      /* bytes waiting in b */
    int err;    /* a write failed */
} b64;

static void b64_emit(b64 *e, int n)
{
    static const char tab[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char out[4];
    unsigned v = ((unsigned)e->b[0] << 16) | ((unsigned)e->b[1] << 8) |
                 (unsigned)e->b[2];
    out[0] = tab[(v >> 18) & 63];
    out[1] = tab[(v >> 12) & 63];
    out[2] = n > 1 ? tab[(v >> 6) & 63] : '=';
    out[3] = n > 2 ? tab[v & 63] : '=';
    if (fwrite(out, 1, 4, e->f) != 4)
        e->err = 1;
}

static void b64_put(b64 *e, const unsigned char *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        e->b[e->n++] = p[i];
        if (e->n == 3) {
            b64_emit(e, 3);
            e->n = 0;
        }
    }
}

/* Pads the last group; returns -1 if any write failed. */
static int b64_end(b64 *e)
{
    if (e->n > 0) {
        int k;
        for (k = e->n; k < 3; k++)
            e->b[k] = 0;
        b64_emit(e, e->n);
        e->n = 0;
    }
    return e->err ? -1 : 0;
}

static void b64_u32(b64 *e, uint32_t u)
{
    unsigned char b[4];
    int k;
    for (k = 0; k < 4; k++)
        b[k] = (unsigned char)(u >> (8 * k));
    b64_put(e, b, 4);
}

static void b64_f64(b64 *e, double v)
{
    unsigned char b[8];
    f64_bytes(v, 0, b);
    b64_put(e, b, 8);
}

/* Opens a binary DataArray of n values of `bytes` each: the tag and the
 * base64 of the byte count. */
static int vtu_array_begin(FILE *f, b64 *e, const char *type,
                           const char *name, int ncomp, long n, int bytes)
{
    e->f = f;
    e->n = 0;
    e->err = 0;
    if (fprintf(f, "        <DataArray type=\"%s\" Name=\"%s\" "
                   "NumberOfComponents=\"%d\" format=\"binary\">",
                type, name, ncomp) < 0)
        return -1;
    b64_u32(e, (uint32_t)((unsigned long)n * (unsigned long)bytes));
    return 0;
}

static int vtu_array_end(FILE *f, b64 *e)
{
    if (b64_end(e) != 0)
        return -1;
    return fputs("</DataArray>\n", f) < 0 ? -1 : 0;
}

/* Node vectors: positions (which 0), displacement (1), velocity (2). */
static int vtu_node_vectors(FILE *f, const lce_world *w, const char *name,
                            int which)
{
    const lce_mesh *m = w->mesh;
    b64 e;
    int32_t i;
    if (vtu_array_begin(f, &e, "Float64", name, 3, 3L * w->n_nodes, 8))
        return -1;
    for (i = 0; i < w->n_nodes; i++) {
        double v[3];
        int k;
        if (which == 0 || which == 1) {
            v[0] = (double)w->x[i];
            v[1] = (double)w->y[i];
            v[2] = (double)w->z[i];
            if (which == 1) {
                v[0] -= m->x[i];
                v[1] -= m->y[i];
                v[2] -= m->z[i];
            }
        } else {
            v[0] = (double)w->vx[i];
            v[1] = (double)w->vy[i];
            v[2] = (double)w->vz[i];
        }
        for (k = 0; k < 3; k++)
            b64_f64(&e, v[k]);
    }
    return vtu_array_end(f, &e);
}

static int vtu_body(FILE *f, const lce_world *w, double strain)
{
    const lce_mesh *m = w->mesh;
    b64 e;
    int32_t t;
    int k, which;
    if (fprintf(f, "<?xml version=\"1.0\"?>\n"
                   "<!-- lce nematic elastomer: step %" PRId64 ", t = %.9g s, "
                   "strain %.9g -->\n"
                   "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                   "byte_order=\"LittleEndian\">\n"
                   "  <UnstructuredGrid>\n"
                   "    <FieldData>\n"
                   "      <DataArray type=\"Float64\" Name=\"TimeValue\" "
                   "NumberOfTuples=\"1\" format=\"ascii\">%.17g</DataArray>\n"
                   "      <DataArray type=\"Float64\" Name=\"strain\" "
                   "NumberOfTuples=\"1\" format=\"ascii\">%.17g</DataArray>\n"
                   "    </FieldData>\n"
                   "    <Piece NumberOfPoints=\"%" PRId32 "\" "
                   "NumberOfCells=\"%" PRId32 "\">\n"
                   "      <Points>\n",
                w->step, w->t, strain, w->t, strain, w->n_nodes,
                w->n_tets) < 0)
        return -1;
    if (vtu_node_vectors(f, w, "Points", 0) != 0 ||
        fputs("      </Points>\n      <Cells>\n", f) < 0)
        return -1;
    if (vtu_array_begin(f, &e, "Int32", "connectivity", 1, 4L * w->n_tets,
                        4))
        return -1;
    for (t = 0; t < w->n_tets; t++)
        for (k = 0; k < 4; k++)
            b64_u32(&e, (uint32_t)m->tet[t][k]);
    if (vtu_array_end(f, &e) != 0 ||
        vtu_array_begin(f, &e, "Int32", "offsets", 1, (long)w->n_tets, 4))
        return -1;
    for (t = 0; t < w->n_tets; t++)
        b64_u32(&e, (uint32_t)(4 * (t + 1)));
    if (vtu_array_end(f, &e) != 0 ||
        vtu_array_begin(f, &e, "UInt8", "types", 1, (long)w->n_tets, 1))
        return -1;
    for (t = 0; t < w->n_tets; t++) {
        static const unsigned char tetra = 10;   /* VTK_TETRA */
        b64_put(&e, &tetra, 1);
    }
    if (vtu_array_end(f, &e) != 0 ||
        fputs("      </Cells>\n      <CellData Vectors=\"director\" "
              "Tensors=\"F\" Scalars=\"detF\">\n", f) < 0)
        return -1;
    for (which = 0; which < CF_COUNT; which++) {
        if (vtu_array_begin(f, &e, "Float64", cf_name[which],
                            cf_width[which],
                            (long)cf_width[which] * w->n_tets, 8))
            return -1;
        for (t = 0; t < w->n_tets; t++) {
            lce_tet_fields tf;
            double buf[3];
            const double *v = cell_values(w, t, which, &tf, buf);
            for (k = 0; k < cf_width[which]; k++)
                b64_f64(&e, v[k]);
        }
        if (vtu_array_end(f, &e) != 0)
            return -1;
    }
    if (fputs("      </CellData>\n      <PointData "
              "Vectors=\"displacement\">\n", f) < 0 ||
        vtu_node_vectors(f, w, "displacement", 1) != 0 ||
        vtu_node_vectors(f, w, "velocity", 2) != 0)
        return -1;
    return fputs("      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n"
                 "</VTKFile>\n", f) < 0 ? -1 : 0;
}

int lce_vtu_write(const char *path, const lce_world *w, double strain,
                  lce_diag *d)
{
    return vtk_file(path, w, 1, strain, d);
}

void lce_vtu_frame_name(char *b, size_t n, int k)
{
    snprintf(b, n, "frame_%04d.vtu", k);
}

int lce_pvd_write(const char *path, int n_frames, double every,
                  lce_diag *d)
{
    lce_outfile o;
    char name[32];
    int k, r = lce_outfile_open(&o, path, "w", d);
    if (r != LCE_OK)
        return r;
    fputs("<?xml version=\"1.0\"?>\n"
          "<!-- lce run: the vtk_every frames; timestep = applied strain "
          "(no unit); each frame's FieldData has TimeValue (s) and strain "
          "-->\n"
          "<VTKFile type=\"Collection\" version=\"0.1\" "
          "byte_order=\"LittleEndian\">\n  <Collection>\n", o.f);
    for (k = 0; k < n_frames; k++) {
        lce_vtu_frame_name(name, sizeof name, k);
        fprintf(o.f, "    <DataSet timestep=\"%.10g\" group=\"\" part=\"0\" "
                "file=\"%s\"/>\n", (double)k * every, name);
    }
    fputs("  </Collection>\n</VTKFile>\n", o.f);
    return lce_outfile_commit(&o, d);
}
