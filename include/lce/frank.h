/*
 * frank.h -- the geometry of the neighbour ("Frank-like") term of
 * frank_mode = area (src/README.md section 5): each face p|q shared by two
 * tets carries the weight K A_pq / (9 S^2 d_pq), A_pq the face's area (m^2)
 * and d_pq the distance between the tets' centroids (m).
 *
 * That two-point difference is exact only where the centroid link is
 * normal to the face.  On other meshes the energy of a director turning at
 * a uniform rate g (rad/m) along a unit direction e is not the continuum
 * (K/2) g^2 V but (K/2) g^2 V e^T M e, with the mesh's dimensionless
 * tensor
 *
 *     M = (1/V) sum over interior faces (A_pq / d_pq) dc dc^T,
 *
 * dc = c_q - c_p the centroid link (m), V the mesh's volume (m^3): the
 * term's effective Frank constant along e is K e^T M e.  M depends on the
 * elements' shapes, not on their size: it is the same at every resolution
 * of one mesh type, but it moves when a family is refined in some
 * directions only (an extruded film refined in plane, its layers kept:
 * film_thin2c / film_thin2 / film_thin2f have M_yy 0.98 / 0.77 / 0.60;
 * tools/BENCH.md "Why the families differ").  The faces on the boundary
 * carry no weight, so M also lacks the outer half cells (O(h / L)).
 */
#ifndef LCE_FRANK_H
#define LCE_FRANK_H

#include "lce/mesh.h"

/* Face k of tet t (the face opposite vertex k, shared with m->adj[t][k]):
 * its area A_pq (m^2) into *area and the link dc = c_q - c_p (m) into dc;
 * returns the centroids' distance d_pq (m).  All 0 when the face is on
 * the boundary. */
double lce_frank_face(const lce_mesh *m, int32_t t, int k, double *area,
                      double dc[3]);

/* The tensor M above (dimensionless, symmetric; V = lce_mesh_volume) into
 * M; all 0 for a mesh of zero volume. */
void lce_frank_tensor(const lce_mesh *m, double M[3][3]);

/* frank_mode = calibrated: each face's weight K A_pq / (9 S^2 d_pq) times
 * the gain e^T C e (e = dc / |dc|), C = [[a, b, 0], [b, d, 0], [0, 0, 1]]
 * with a, b, d such that the calibrated tensor (1/V) sum (A/d) (e^T C e)
 * dc dc^T has M_xx = M_yy = 1 and M_xy = 0: in the film plane (xy, where
 * the stripes' walls have their gradients) a uniformly turning director
 * has the continuum energy (K/2) g^2 V on the mesh as a whole, and
 * locally where the mesh is of one type throughout.  Through the
 * thickness nothing is calibrated (the full six-entry C is not positive
 * on the extruded films: their diagonal links carry both).  The stencil
 * is still two-point, so a non-uniform gradient is not exact.  C into C;
 * returns 0, or -1 when the equations are singular or the in-plane block
 * is not positive definite (some weights would not be positive). */
int lce_frank_calibration(const lce_mesh *m, double C[3][3]);

/* e^T C e for the link dc (dimensionless; 1 for C = I). */
double lce_frank_gain(double C[3][3], const double dc[3]);

/* The tensor of the calibrated weights into M (the identity up to
 * rounding); -1 (M all 0) when lce_frank_calibration fails. */
int lce_frank_tensor_calibrated(const lce_mesh *m, double M[3][3]);

/* A tensor is "off" when a diagonal entry in the film plane (xx or yy)
 * differs from 1 by more than this: the meshes of the stripe study whose
 * selected counts agree have 0.93-1.11 (structured film_s r = 2, 3, 4;
 * extruded film_thin2c; film_thin2 in 4 layers), those that disagree
 * 0.60-0.83 (tools/BENCH.md "Why the families differ"). */
#define LCE_FRANK_TENSOR_TOL 0.15

/* 1 when M's xx or yy entry is off by more than LCE_FRANK_TENSOR_TOL. */
int lce_frank_tensor_off(double M[3][3]);

/* Elements much taller than wide: M_zz above this (the neighbour term's
 * through-thickness K over frank_K, roughly the square of layer thickness
 * over in-plane size; lce run warns).  From tools/BENCH.md "The walls'
 * width", frank_K = 1e-5 N, calibrated in plane: the 2-layer extruded
 * film_thin2f (M_zz 3.87) and film_thin2ff (7.70) selected 7-8 stripes
 * where every mesh with M_zz <= 2.11 (film_s4z2; film_thin2fz4 2.01,
 * film_thin2 1.90) selected 4-6, 5 on the finest pair. */
#define LCE_FRANK_TALL_ZZ 3.0

#endif
