/*
 * frank.c -- the neighbour term's face geometry and the mesh's effective
 * Frank tensor (include/lce/frank.h; src/README.md section 5).
 */
#include "lce/frank.h"

#include <math.h>

/* The vertices of the face opposite vertex k. */
static const int frank_face[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3},
                                     {0, 1, 2}};

static void centroid(const lce_mesh *m, int32_t t, double c[3])
{
    int a;
    c[0] = c[1] = c[2] = 0.0;
    for (a = 0; a < 4; a++) {
        const int32_t i = m->tet[t][a];
        c[0] += 0.25 * m->x[i];
        c[1] += 0.25 * m->y[i];
        c[2] += 0.25 * m->z[i];
    }
}

double lce_frank_face(const lce_mesh *m, int32_t t, int k, double *area,
                      double dc[3])
{
    const int32_t q = m->adj[t][k];
    const int32_t *f = m->tet[t];
    double cp[3], cq[3], u[3], v[3], cr[3];
    int j;
    dc[0] = dc[1] = dc[2] = 0.0;
    *area = 0.0;
    if (q < 0)
        return 0.0;
    centroid(m, t, cp);
    centroid(m, q, cq);
    for (j = 0; j < 3; j++) {
        const double *cx = j == 0 ? m->x : j == 1 ? m->y : m->z;
        u[j] = cx[f[frank_face[k][1]]] - cx[f[frank_face[k][0]]];
        v[j] = cx[f[frank_face[k][2]]] - cx[f[frank_face[k][0]]];
        dc[j] = cq[j] - cp[j];
    }
    cr[0] = u[1] * v[2] - u[2] * v[1];
    cr[1] = u[2] * v[0] - u[0] * v[2];
    cr[2] = u[0] * v[1] - u[1] * v[0];
    *area = 0.5 * sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    return sqrt(dc[0] * dc[0] + dc[1] * dc[1] + dc[2] * dc[2]);
}

double lce_frank_gain(double C[3][3], const double dc[3])
{
    const double l2 = dc[0] * dc[0] + dc[1] * dc[1] + dc[2] * dc[2];
    double g = 0.0;
    int i, j;
    if (!(l2 > 0.0))
        return 0.0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            g += C[i][j] * dc[i] * dc[j];
    return g / l2;
}

/* The tensor of the weights A/d times the gain of C (C NULL: 1). */
static void tensor(const lce_mesh *m, double C[3][3], double M[3][3])
{
    const double V = lce_mesh_volume(m);
    int32_t t;
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            M[i][j] = 0.0;
    if (!(V > 0.0))
        return;
    for (t = 0; t < m->n_tets; t++) {
        for (k = 0; k < 4; k++) {
            double dc[3], A, d, r;
            /* each interior face once: from its lower-numbered tet */
            if (m->adj[t][k] <= t)
                continue;
            d = lce_frank_face(m, t, k, &A, dc);
            r = d > 0.0 ? A / d : 0.0;
            if (C != NULL)
                r *= lce_frank_gain(C, dc);
            for (i = 0; i < 3; i++)
                for (j = i; j < 3; j++)
                    M[i][j] += r * dc[i] * dc[j];
        }
    }
    for (i = 0; i < 3; i++)
        for (j = i; j < 3; j++) {
            M[i][j] /= V;
            M[j][i] = M[i][j];
        }
}

void lce_frank_tensor(const lce_mesh *m, double M[3][3])
{
    tensor(m, NULL, M);
}

int lce_frank_tensor_off(double M[3][3])
{
    return fabs(M[0][0] - 1.0) > LCE_FRANK_TENSOR_TOL ||
           fabs(M[1][1] - 1.0) > LCE_FRANK_TENSOR_TOL;
}

int lce_frank_calibration(const lce_mesh *m, double C[3][3])
{
    /* C = [[a, b, 0], [b, d, 0], [0, 0, 1]]: the gain is a ex^2 + 2 b ex
     * ey + d ey^2 + ez^2.  Rows: M_xx = 1, M_yy = 1, M_xy = 0 of the
     * calibrated weights; columns: the coefficients of a, d, b; the last
     * column the target minus the ez^2 part. */
    static const int row[3][2] = {{0, 0}, {1, 1}, {0, 1}};
    const double V = lce_mesh_volume(m);
    double G[3][4];
    int32_t t;
    int k, r, c, i;
    if (!(V > 0.0))
        return -1;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 4; c++)
            G[r][c] = 0.0;
    for (t = 0; t < m->n_tets; t++) {
        for (k = 0; k < 4; k++) {
            double dc[3], A, d, w, e[3];
            if (m->adj[t][k] <= t)
                continue;
            d = lce_frank_face(m, t, k, &A, dc);
            if (!(d > 0.0))
                continue;
            w = A / d;
            for (i = 0; i < 3; i++)
                e[i] = dc[i] / d;
            for (r = 0; r < 3; r++) {
                const double mr = w * dc[row[r][0]] * dc[row[r][1]];
                G[r][0] += mr * e[0] * e[0];
                G[r][1] += mr * e[1] * e[1];
                G[r][2] += mr * 2.0 * e[0] * e[1];
                G[r][3] -= mr * e[2] * e[2];
            }
        }
    }
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 4; c++)
            G[r][c] /= V;
        if (r < 2)
            G[r][3] += 1.0;
    }
    /* Gaussian elimination with partial pivoting */
    for (c = 0; c < 3; c++) {
        int p = c;
        double piv;
        for (r = c + 1; r < 3; r++)
            if (fabs(G[r][c]) > fabs(G[p][c]))
                p = r;
        if (!(fabs(G[p][c]) > 1e-12))
            return -1;
        if (p != c)
            for (i = 0; i < 4; i++) {
                const double tmp = G[c][i];
                G[c][i] = G[p][i];
                G[p][i] = tmp;
            }
        piv = G[c][c];
        for (r = c + 1; r < 3; r++) {
            const double f = G[r][c] / piv;
            for (i = c; i < 4; i++)
                G[r][i] -= f * G[c][i];
        }
    }
    for (c = 2; c >= 0; c--) {
        double x = G[c][3];
        for (i = c + 1; i < 3; i++)
            x -= G[c][i] * G[i][3];
        G[c][3] = x / G[c][c];
    }
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            C[r][c] = 0.0;
    C[0][0] = G[0][3];
    C[1][1] = G[1][3];
    C[0][1] = C[1][0] = G[2][3];
    C[2][2] = 1.0;
    /* every gain positive: the in-plane block positive definite */
    return (C[0][0] > 0.0 && C[1][1] > 0.0 &&
            C[0][0] * C[1][1] > C[0][1] * C[0][1]) ? 0 : -1;
}

int lce_frank_tensor_calibrated(const lce_mesh *m, double M[3][3])
{
    double C[3][3];
    int i, j;
    if (lce_frank_calibration(m, C) != 0) {
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                M[i][j] = 0.0;
        return -1;
    }
    tensor(m, C, M);
    return 0;
}
