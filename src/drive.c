/*
 * drive.c -- the boundary conditions (src/README.md section 9): which nodes
 * are driven (from the mesh groups), the path each driven node follows, the
 * end-face traction of load = traction, and what the clamps measure (their
 * power and the reaction along the pull axis).
 *
 * load = film: the nodes of clamp_left / clamp_right (extended clamp_depth
 * into the body) move apart along x, each at speed/2, after a uniform
 * acceleration over the ramp; roller = 1 prescribes their x motion only.
 * load = disk: the rim moves radially outward at speed.  load = traction:
 * uniform traction stress_rate * t on both end faces, no node driven.
 *
 * With clamp_depth = 0 exactly the tagged nodes are driven: a grip that
 * covers only part of an end face (or of the rim) drives only its own
 * nodes.  With clamp_depth > 0 the clamp is a slab across the whole end
 * (film: x <= the largest x of clamp_left + clamp_depth, and mirrored for
 * clamp_right; disk: an annulus, r >= the largest rim radius -
 * clamp_depth), tagged or not, as a clamp's jaws reaching into the body.
 * (Before, the slab test ran at depth 0 too, so an untagged node at the
 * extreme x or rim radius was driven: 0 <= 0.)
 */
#include "lce/drive.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static int group_bit(const lce_mesh *m, const char *name, uint32_t *bit)
{
    int g = lce_mesh_group_find(m, name);
    if (g < 0)
        return 0;
    *bit = 1u << g;
    return 1;
}

/* Drive flags from the mesh groups (film: clamp_left/right, disk: rim),
 * extended by clamp_depth into the body. */
int lce_drive_setup(lce_world *w, lce_diag *d)
{
    const lce_mesh *m = w->mesh;
    uint32_t bl = 0, br = 0, brim = 0;
    int32_t i;
    double xl = -DBL_MAX, xr = DBL_MAX, depth = w->p.clamp_depth;
    memset(w->drive, 0, sizeof w->drive[0] * (size_t)w->n_nodes);
    w->has_left = w->has_right = w->has_rim = 0;
    if (w->p.load == LCE_LOAD_FILM) {
        if (!group_bit(m, "clamp_left", &bl) || !group_bit(m, "clamp_right", &br))
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "load = film needs mesh groups 'clamp_left' and "
                                "'clamp_right'");
        for (i = 0; i < w->n_nodes; i++) {
            if ((m->node_tags[i] & bl) && m->x[i] > xl) xl = m->x[i];
            if ((m->node_tags[i] & br) && m->x[i] < xr) xr = m->x[i];
        }
        if (xl == -DBL_MAX || xr == DBL_MAX)
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "load = film: mesh group '%s' has no nodes",
                                xl == -DBL_MAX ? "clamp_left" : "clamp_right");
        for (i = 0; i < w->n_nodes; i++) {
            if ((m->node_tags[i] & bl) ||
                (depth > 0 && m->x[i] <= xl + depth))
                w->drive[i] = LCE_NODE_CLAMP_LEFT;
            else if ((m->node_tags[i] & br) ||
                     (depth > 0 && m->x[i] >= xr - depth))
                w->drive[i] = LCE_NODE_CLAMP_RIGHT;
        }
        w->has_left = w->has_right = 1;
        w->gauge0 = (xr - depth) - (xl + depth);
        if (!(w->gauge0 > 0.0))
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "clamps overlap: gauge length %g m <= 0",
                                w->gauge0);
    } else if (w->p.load == LCE_LOAD_TRACTION) {
        static double share[LCE_MAX_NODES];
        static const int face[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
        double sx[2] = {0, 0}, cnt[2] = {0, 0}, aright = 0.0;
        int32_t t;
        int k;
        if (!group_bit(m, "clamp_left", &bl) || !group_bit(m, "clamp_right", &br))
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "load = traction needs mesh groups "
                                "'clamp_left' and 'clamp_right'");
        memset(share, 0, sizeof share[0] * (size_t)w->n_nodes);
        for (t = 0; t < w->n_tets; t++)
            for (k = 0; k < 4; k++) {
                const int32_t *v = m->tet[t];
                int32_t a = v[face[k][0]], b = v[face[k][1]], c = v[face[k][2]];
                uint32_t tags = m->node_tags[a] & m->node_tags[b] & m->node_tags[c];
                double u[3], q[3], ax;
                if (m->adj[t][k] >= 0 || !(tags & (bl | br)))
                    continue;
                u[0] = m->x[b] - m->x[a]; u[1] = m->y[b] - m->y[a]; u[2] = m->z[b] - m->z[a];
                q[0] = m->x[c] - m->x[a]; q[1] = m->y[c] - m->y[a]; q[2] = m->z[c] - m->z[a];
                ax = 0.5 * fabs(u[1] * q[2] - u[2] * q[1]); /* area projected on x */
                if (tags & br)
                    aright += ax;
                else
                    ax = -ax;
                share[a] += ax / 3.0;
                share[b] += ax / 3.0;
                share[c] += ax / 3.0;
            }
        w->n_trac = 0;
        for (i = 0; i < w->n_nodes; i++)
            if (share[i] != 0.0) {
                int side = share[i] > 0.0;
                w->trac_node[w->n_trac] = i;
                w->trac_area[w->n_trac] = share[i];
                w->n_trac++;
                sx[side] += m->x[i];
                cnt[side] += 1.0;
            }
        if (cnt[0] == 0.0 || cnt[1] == 0.0)
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "load = traction: no boundary faces in the "
                                "clamp groups");
        w->trac_x0[0] = sx[0] / cnt[0];
        w->trac_x0[1] = sx[1] / cnt[1];
        w->gauge0 = w->trac_x0[1] - w->trac_x0[0];
        w->area0 = aright;
    } else if (w->p.load == LCE_LOAD_DISK) {
        double cx = 0.0, cy = 0.0, r0 = 0.0, zmin = DBL_MAX, zmax = -DBL_MAX;
        int32_t cnt = 0;
        if (!group_bit(m, "rim", &brim))
            return lce_diag_set(d, LCE_ERR_RANGE,
                                "load = disk needs a mesh group 'rim'");
        for (i = 0; i < w->n_nodes; i++) {
            if (m->node_tags[i] & brim) {
                cx += m->x[i];
                cy += m->y[i];
                cnt++;
            }
            if (m->z[i] < zmin) zmin = m->z[i];
            if (m->z[i] > zmax) zmax = m->z[i];
        }
        if (cnt == 0)
            return lce_diag_set(d, LCE_ERR_RANGE, "group 'rim' has no nodes");
        cx /= cnt;
        cy /= cnt;
        for (i = 0; i < w->n_nodes; i++)
            if (m->node_tags[i] & brim) {
                double r = sqrt((m->x[i] - cx) * (m->x[i] - cx) +
                                (m->y[i] - cy) * (m->y[i] - cy));
                if (r > r0) r0 = r;
            }
        for (i = 0; i < w->n_nodes; i++) {
            double r = sqrt((m->x[i] - cx) * (m->x[i] - cx) +
                            (m->y[i] - cy) * (m->y[i] - cy));
            if ((m->node_tags[i] & brim) || (depth > 0 && r >= r0 - depth))
                w->drive[i] = LCE_NODE_RIM;
        }
        w->has_rim = 1;
        w->disk_center[0] = cx;
        w->disk_center[1] = cy;
        w->disk_thick = zmax - zmin;
        w->gauge0 = r0;
        w->area0 = 2.0 * LCE_PI * r0 * (zmax - zmin);
    }
    return LCE_OK;
}

void lce_drive_count(const lce_world *w, int32_t count[4])
{
    int32_t i;
    count[0] = count[1] = count[2] = count[3] = 0;
    for (i = 0; i < w->n_nodes; i++)
        if (w->drive[i] <= LCE_NODE_RIM)
            count[w->drive[i]]++;
}

void lce_drive_describe(const lce_world *w, char *buf, size_t n)
{
    int32_t c[4];
    lce_drive_count(w, c);
    if (w->p.load == LCE_LOAD_FILM)
        snprintf(buf, n, "clamp_left %ld, clamp_right %ld",
                 (long)c[LCE_NODE_CLAMP_LEFT], (long)c[LCE_NODE_CLAMP_RIGHT]);
    else if (w->p.load == LCE_LOAD_DISK)
        snprintf(buf, n, "rim %ld", (long)c[LCE_NODE_RIM]);
    else if (w->p.load == LCE_LOAD_TRACTION)
        snprintf(buf, n, "none (traction on %ld end-face nodes)",
                 (long)w->n_trac);
    else
        snprintf(buf, n, "none");
}

/* load = traction: adds the applied end-face forces (traction rate * t
 * times each node's share of its face's area) to the nodal forces. */
void lce_drive_apply_traction(lce_world *w)
{
    double P = w->p.stress_rate * w->t;
    int32_t k;
    if (w->p.load != LCE_LOAD_TRACTION)
        return;
    for (k = 0; k < w->n_trac; k++)
        w->fx[w->trac_node[k]] += (lce_real)(P * w->trac_area[k]);
}

/* Direction (times speed) of a driven node's prescribed motion, m/s. */
void lce_drive_direction(const lce_world *w, int32_t i, double v[3])
{
    v[0] = v[1] = v[2] = 0.0;
    switch (w->drive[i]) {
    case LCE_NODE_CLAMP_LEFT: v[0] = -0.5 * w->p.speed; break;
    case LCE_NODE_CLAMP_RIGHT: v[0] = 0.5 * w->p.speed; break;
    case LCE_NODE_RIM: {
        double dx = w->mesh->x[i] - w->disk_center[0];
        double dy = w->mesh->y[i] - w->disk_center[1];
        double r = sqrt(dx * dx + dy * dy);
        if (r > 0.0) {
            v[0] = w->p.speed * dx / r;
            v[1] = w->p.speed * dy / r;
        }
        break;
    }
    default: break;
    }
}

/* The clamps start from rest and reach full speed over the ramp time T
 * (a sudden start sends a shock through the sample): velocity factor
 * min(t/T, 1), travelled "time" s(t) = t^2/(2T) for t < T, t - T/2 after. */
static double ramp_rate(const lce_world *w, double t)
{
    double T = w->ramp_time;
    return (T > 0.0 && t < T) ? t / T : 1.0;
}

double lce_world_drive_time(const lce_world *w, double t)
{
    double T = w->ramp_time;
    if (T > 0.0 && t < T)
        return 0.5 * t * t / T;
    return T > 0.0 ? t - 0.5 * T : t;
}

/* Prescribed velocity of a driven node at time t, m/s. */
void lce_drive_velocity(const lce_world *w, int32_t i, double t, double v[3])
{
    double r = ramp_rate(w, t);
    lce_drive_direction(w, i, v);
    v[0] *= r;
    v[1] *= r;
    v[2] *= r;
}

/* Clamp power sum_driven (-f) . v and the reaction along the pull axis. */
void lce_drive_measure(lce_world *w)
{
    double pw = 0.0, rl = 0.0, rr = 0.0, rim = 0.0;
    int32_t i;
    for (i = 0; i < w->n_nodes; i++) {
        double v[3], f0, f1, f2;
        if (w->drive[i] == LCE_NODE_FREE)
            continue;
        lce_drive_velocity(w, i, w->t, v);
        if (w->p.roller)
            v[1] = v[2] = 0.0; /* rollers act along the pull axis only */
        f0 = -(double)w->fx[i];
        f1 = -(double)w->fy[i];
        f2 = -(double)w->fz[i];
        pw += f0 * v[0] + f1 * v[1] + f2 * v[2];
        if (w->drive[i] == LCE_NODE_CLAMP_LEFT)
            rl += f0;
        else if (w->drive[i] == LCE_NODE_CLAMP_RIGHT)
            rr += f0;
        else {
            double dx = w->mesh->x[i] - w->disk_center[0];
            double dy = w->mesh->y[i] - w->disk_center[1];
            double r = sqrt(dx * dx + dy * dy);
            if (r > 0.0)
                rim += (f0 * dx + f1 * dy) / r;
        }
    }
    if (w->p.load == LCE_LOAD_TRACTION) {
        double P = w->p.stress_rate * w->t;
        int32_t k;
        pw = 0.0;
        for (k = 0; k < w->n_trac; k++)
            pw += P * w->trac_area[k] * (double)w->vx[w->trac_node[k]];
        w->clamp_power = pw;
        w->react = P * w->area0;
        return;
    }
    w->clamp_power = pw;
    w->react = w->p.load == LCE_LOAD_DISK ? rim : 0.5 * (rr - rl);
}

void lce_world_drive_to(lce_world *w, double t)
{
    const double sd = lce_world_drive_time(w, t);
    int32_t i;
    w->t = t;
    for (i = 0; i < w->n_nodes; i++) {
        double u[3];
        if (w->drive[i] == LCE_NODE_FREE)
            continue;
        lce_drive_direction(w, i, u);
        w->x[i] = (lce_coord)(w->mesh->x[i] + u[0] * sd);
        w->vx[i] = 0;
        if (!(w->minv[i] > 0)) { /* fully clamped (not a roller) */
            w->y[i] = (lce_coord)(w->mesh->y[i] + u[1] * sd);
            w->z[i] = (lce_coord)(w->mesh->z[i] + u[2] * sd);
            w->vy[i] = w->vz[i] = 0;
        }
    }
}

double lce_world_drive_time_inverse(const lce_world *w, double s)
{
    double T = w->ramp_time;
    if (!(s > 0.0))
        return 0.0;
    if (T > 0.0 && s < 0.5 * T)
        return sqrt(2.0 * T * s);
    return T > 0.0 ? s + 0.5 * T : s;
}
