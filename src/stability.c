/*
 * stability.c -- the explicit step's stability limit (src/README.md
 * section 8).  Velocity Verlet is stable for dt < 2 / omega_max, omega_max^2
 * the top eigenvalue of M^-1 K (lumped mass M, stiffness K at the reference
 * state); the viscous damping C lowers it to (2 / omega)(sqrt(1 + zeta^2) -
 * zeta), zeta = lambda_max(M^-1 C) / (2 omega).  Both eigenvalues come from
 * power iterations whose operator is the force kernel itself (a finite
 * difference of the forces), so the limit is that of the discretisation the
 * run integrates, and a per-element estimate (altitude / wave speed) sets
 * the finite difference's size.
 */
#include "lce/stability.h"

#include <float.h>
#include <math.h>

/* Power iterations for the stability limit. */
#define LIMIT_ITERS 120

/* Deterministic pseudo-random number in [-1, 1] (for the start vector). */
static double hash_unit(uint32_t i)
{
    uint32_t h = i * 2654435761u;
    h ^= h >> 15;
    h *= 2246822519u;
    h ^= h >> 13;
    return (double)(h & 0xFFFFFFu) / (double)0x7FFFFFu - 1.0;
}

/* The strain of top_eigenvalue's finite difference of the forces.  In
 * double 1e-6: linear to 1e-6, round-off ~1e-10 relative.  Float element
 * arithmetic resolves F = I + strain only to ~FLT_EPSILON (and float
 * positions, COORD=float, only to ~FLT_EPSILON |x| / h, ~2e-5 on the paper's
 * mesh), so there a 1e-6 strain was rounding noise and the limit came out
 * 2.4x too small; at 1e-3 the noise is below 2% and the nonlinearity ~0.1%. */
#ifdef LCE_REAL_FLOAT
#define LIMIT_STRAIN 1e-3
#else
#define LIMIT_STRAIN 1e-6
#endif

/* Largest eigenvalue of M^-1 K (kind 0, elastic stiffness at the reference
 * state) or M^-1 C (kind 1, viscous damping), by power iteration with the
 * Rayleigh quotient v.Kv / v.Mv; free nodes only.  Uses the velocity
 * arrays as the iteration vector and restores the reference state. */
static double top_eigenvalue(lce_world *w, int kind, double h_min)
{
    int32_t i, n = w->n_nodes;
    double lam = 0.0, eps;
    int it;
    const lce_mesh *m = w->mesh;
    for (i = 0; i < n; i++) {
        int free_ = w->minv[i] > 0;
        int freex = free_ && w->drive[i] == LCE_NODE_FREE; /* rollers: no x */
        w->vx[i] = (lce_real)(freex ? hash_unit(3u * (uint32_t)i) : 0.0);
        w->vy[i] = (lce_real)(free_ ? hash_unit(3u * (uint32_t)i + 1u) : 0.0);
        w->vz[i] = (lce_real)(free_ ? hash_unit(3u * (uint32_t)i + 2u) : 0.0);
    }
    for (it = 0; it < LIMIT_ITERS; it++) {
        double vmax = 0.0, vkv = 0.0, vmv = 0.0;
        for (i = 0; i < n; i++) {
            double a = fabs((double)w->vx[i]), b = fabs((double)w->vy[i]),
                   c = fabs((double)w->vz[i]);
            if (a > vmax) vmax = a;
            if (b > vmax) vmax = b;
            if (c > vmax) vmax = c;
        }
        if (!(vmax > 0.0))
            break;
        for (i = 0; i < n; i++) { /* normalise to max |v| = 1 */
            w->vx[i] = (lce_real)((double)w->vx[i] / vmax);
            w->vy[i] = (lce_real)((double)w->vy[i] / vmax);
            w->vz[i] = (lce_real)((double)w->vz[i] / vmax);
        }
        vmax = 1.0;
        /* strains ~LIMIT_STRAIN: linear to that, round-off small */
        eps = kind == 0 ? LIMIT_STRAIN * h_min / vmax : 1.0 / vmax;
        for (i = 0; i < n; i++) {
            if (kind == 0) {
                w->x[i] = (lce_coord)(m->x[i] + eps * (double)w->vx[i]);
                w->y[i] = (lce_coord)(m->y[i] + eps * (double)w->vy[i]);
                w->z[i] = (lce_coord)(m->z[i] + eps * (double)w->vz[i]);
            }
        }
        if (kind == 0) {
            lce_world_term_forces(w, LCE_TERM_ELASTIC);
        } else {
            for (i = 0; i < n; i++) {
                w->vx[i] = (lce_real)(eps * (double)w->vx[i]);
                w->vy[i] = (lce_real)(eps * (double)w->vy[i]);
                w->vz[i] = (lce_real)(eps * (double)w->vz[i]);
            }
            lce_world_term_forces(w, LCE_TERM_VISCOUS);
        }
        /* K v = -f / eps; next v = M^-1 K v */
        for (i = 0; i < n; i++) {
            double mi = (double)w->minv[i];
            double kx = -(double)w->fx[i] / eps, ky = -(double)w->fy[i] / eps,
                   kz = -(double)w->fz[i] / eps;
            double vx = (double)w->vx[i], vy = (double)w->vy[i],
                   vz = (double)w->vz[i];
            if (kind == 1) {
                vx /= eps;
                vy /= eps;
                vz /= eps;
            }
            if (mi > 0.0) {
                if (w->drive[i] != LCE_NODE_FREE)
                    vx = kx = 0.0;
                vkv += vx * kx + vy * ky + vz * kz;
                vmv += (vx * vx + vy * vy + vz * vz) / mi;
            }
            w->vx[i] = (lce_real)(w->drive[i] == LCE_NODE_FREE ? mi * kx : 0.0);
            w->vy[i] = (lce_real)(mi * ky);
            w->vz[i] = (lce_real)(mi * kz);
        }
        if (vmv > 0.0)
            lam = vkv / vmv;
    }
    for (i = 0; i < n; i++) {
        w->x[i] = (lce_coord)m->x[i];
        w->y[i] = (lce_coord)m->y[i];
        w->z[i] = (lce_coord)m->z[i];
        w->vx[i] = w->vy[i] = w->vz[i] = 0;
    }
    return lam;
}

double lce_world_cfl_element(const lce_world *w, int32_t *tet)
{
    /* element estimate: min altitude / wave speed (altitude = 3V / face) */
    double c = lce_params_wave_speed(&w->p), best = DBL_MAX;
    int32_t t, bt = -1;
    for (t = 0; t < w->n_tets; t++) {
        double X[4][3], amax = 0.0, h;
        int a, k;
        static const int face[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
        for (a = 0; a < 4; a++) {
            int32_t i = w->mesh->tet[t][a];
            X[a][0] = w->mesh->x[i];
            X[a][1] = w->mesh->y[i];
            X[a][2] = w->mesh->z[i];
        }
        for (k = 0; k < 4; k++) {
            const double *p0 = X[face[k][0]], *p1 = X[face[k][1]],
                         *p2 = X[face[k][2]];
            double u[3], v[3], cr[3], ar;
            int j;
            for (j = 0; j < 3; j++) {
                u[j] = p1[j] - p0[j];
                v[j] = p2[j] - p0[j];
            }
            cr[0] = u[1] * v[2] - u[2] * v[1];
            cr[1] = u[2] * v[0] - u[0] * v[2];
            cr[2] = u[0] * v[1] - u[1] * v[0];
            ar = 0.5 * sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
            if (ar > amax)
                amax = ar;
        }
        h = amax > 0.0 ? 3.0 * (double)w->vol0[t] / amax : 0.0;
        if (h / c < best) {
            best = h / c;
            bt = t;
        }
    }
    if (tet != NULL)
        *tet = bt;
    return best;
}

/* The stability limit of w's mesh and parameters into w->dt_limit, s. */
int lce_stability_limit(lce_world *w, lce_diag *d)
{
    const lce_params *p = &w->p;
    const lce_mesh *m = w->mesh;
    double h_min, lam_k, lam_c, omega, zeta;
    int32_t i;
    /* stability limit: omega_max^2 = top eigenvalue of M^-1 K, damped by
     * zeta = lam_C / (2 omega): dt_c = (2/omega)(sqrt(1+zeta^2) - zeta) */
    h_min = lce_world_cfl_element(w, NULL) * lce_params_wave_speed(p);
    lam_k = top_eigenvalue(w, 0, h_min);
    lam_c = p->eta > 0.0 ? top_eigenvalue(w, 1, h_min) : 0.0;
    {
        int32_t nfree = 0;
        for (i = 0; i < m->n_nodes; i++)
            nfree += w->drive[i] == LCE_NODE_FREE;
        if (nfree > 0 && !(lam_k > 0.0))
            lam_k = HUGE_VAL; /* free nodes, but masses or stiffnesses
                                 left double's range */
    }
    if (!isfinite(lam_k) || !isfinite(lam_c))
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "the stability limit is out of double's range "
                            "(omega^2 = %g, 1/s^2): check rho %g kg/m^3, "
                            "mass_scale %g and the moduli", lam_k, p->rho,
                            p->mass_scale);
    if (!(lam_k > 0.0))
        return lce_diag_set(d, LCE_ERR_GEOMETRY,
                            "no free node: cannot find a stability limit");
    omega = sqrt(lam_k);
    zeta = lam_c / (2.0 * omega);
    w->dt_limit = (2.0 / omega) * (sqrt(1.0 + zeta * zeta) - zeta);
    return LCE_OK;
}
