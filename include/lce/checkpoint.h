/*
 * checkpoint.h -- checkpoint and restart: the dynamic state of a world (and
 * optionally of the run driver) in a binary file, so a run killed part-way
 * can be resumed and finishes bitwise identical to an uninterrupted run.
 *
 * File format (.lcec), version 4; every field little-endian, written and
 * read byte by byte (never a struct dump):
 *
 *   header, 64 bytes
 *     0  8  magic "LCECKPT" and a NUL
 *     8  4  u32 version (4; version 3 lacked the qs_branch block,
 *                                version 2 held 17 analysis values a
 *                                row, version 1 lacked the qs counters and
 *                                the analysis values: all are refused)
 *    12  4  u32 header_bytes (64)
 *    16  4  u32 n_nodes          20  4  u32 n_tets
 *    24  4  u32 real_bytes       sizeof(lce_real) of the writing build (4 or 8)
 *    28  4  u32 n_params         fields of lce_params that follow
 *    32  4  u32 mesh_crc         lce_checkpoint_mesh_crc of the mesh
 *    36  4  u32 n_rows           rows of the run section, or 0xFFFFFFFF when
 *                                the file has no run section
 *    40  4  u32 coord_bytes      sizeof(lce_coord) of the writing build (4 or
 *                                8); 0 in files written before the field
 *                                existed, meaning "equal to real_bytes"
 *    44  4  u32 mode_nodes       0, or n_nodes when the qs_branch block
 *                                carries the stability check's warm mode
 *    48 12  reserved, zero
 *    60  4  u32 CRC-32 of bytes 0..59
 *   params: n_params x 8 bytes (f64 bit patterns; int fields as i64), in the
 *     order of lce_checkpoint_param_name
 *   world scalars: t, dt, w_clamp, w_diss, w_relax, clamp_power, react,
 *     e_start (f64); step, relax_unconverged, last_sweeps, qs_iters,
 *     qs_unconverged, qs_cuts (i64)
 *   node arrays x, y, z, vx, vy, vz, fx, fy, fz: 9 x n_nodes f64 (the forces
 *     are stored because the running world carries forces computed inside
 *     the step, e.g. before the paper-order relaxation moved the director)
 *   tet arrays nx, ny, nz: 3 x n_tets f64
 *   qs_branch block: qs_checks, qs_switches, qs_unresolved (i64);
 *     qs_switch_first, qs_unstable_first, qs_stable_last (f64, -1: none);
 *     then 3 x mode_nodes f64, the last check's mode (x, y, z per node in
 *     node order: src/branch.c's warm start, so that the first check
 *     after a restart is the one the uninterrupted run makes)
 *   run section (only when n_rows != 0xFFFFFFFF): sample_every, next_sample,
 *     max_stress, strain_sin2phi (f64); next_img, next_vtk (i64); n_rows
 *     rows, each a row of lce_obs (step i64, then 13 f64 in the order of
 *     lce_obs, then relax_sweeps as i64) followed by its analysis.csv
 *     values (LCE_ANALYSIS_VALUES = 27 f64, lce_analysis_pack's order):
 *     what series.csv and analysis.csv held up to the checkpoint
 *   u32 CRC-32 of every byte before it
 *
 * A reader refuses, with a one-line message and without touching the world,
 * a file with a bad magic or version, a header or file CRC mismatch, a
 * truncated or overlong file, counts over this build's capacities, a
 * different lce_real or lce_coord, a different mesh (counts or CRC), different
 * parameters (every field except strain_end, which a resumed run may raise),
 * a different time step (other than the run's dt halved k <= dt_cutbacks
 * times by lce run's cutbacks, which it takes over), non-finite state or a run section that does not fit
 * LCE_MAX_SAMPLES.  Files are written to PATH.tmp and renamed over PATH.
 */
#ifndef LCE_CHECKPOINT_H
#define LCE_CHECKPOINT_H

#include "lce/scene.h"

#define LCE_CKPT_VERSION 4

/* Where the run driver is between chunks (saved with the run section). */
typedef struct lce_ckpt_cursor {
    double sample_every;    /* the scene's sample_every (checked on load) */
    double next_sample;     /* strain of the next CSV row */
    int next_img, next_vtk; /* next entries of images_at / vtk_at */
} lce_ckpt_cursor;

/* CRC-32 of a mesh's counts, coordinates (f64 LE), tets, node tags and
 * tet groups (i32/u32 LE): what ties a checkpoint to its mesh. */
uint32_t lce_checkpoint_mesh_crc(const lce_mesh *m);

/* Number of lce_params fields a checkpoint stores, and the name of field i
 * (as spelled in include/lce/model.h; tests check the list is complete). */
int lce_checkpoint_param_count(void);
const char *lce_checkpoint_param_name(int i);

/* Bytes the checkpoint of w takes (n_rows < 0: no run section). */
size_t lce_checkpoint_size(const lce_world *w, int n_rows);

/* Writes the state of w, and when r and c are not NULL the run section
 * (r->rows[0..n_rows), r->ana[0..n_rows), max_stress, strain_sin2phi and
 * the cursor), to path
 * atomically (PATH.tmp, then rename). */
int lce_checkpoint_write(const lce_world *w, const lce_run_result *r,
                         const lce_ckpt_cursor *c, const char *path,
                         lce_diag *d);

/* The same into a buffer of cap bytes; *n gets the size. */
int lce_checkpoint_write_buffer(const lce_world *w, const lce_run_result *r,
                                const lce_ckpt_cursor *c, unsigned char *buf,
                                size_t cap, size_t *n, lce_diag *d);

/* Loads a checkpoint into w, which the caller has built with
 * lce_world_init on the same mesh and parameters.  Everything is checked
 * before w is touched; then the state is restored, the forces recomputed
 * (lce_world_rebase) and overwritten with the stored ones, and e_start, the
 * clamp power and reaction restored.  If r and c are not NULL the file must
 * hold a run section, which fills r (rows, ana, n_rows, steps, max_stress,
 * strain_sin2phi) and c; if they are NULL a run section is ignored. */
int lce_checkpoint_read(lce_world *w, lce_run_result *r, lce_ckpt_cursor *c,
                        const char *path, lce_diag *d);

/* The same from memory; name is used in messages. */
int lce_checkpoint_read_buffer(lce_world *w, lce_run_result *r,
                               lce_ckpt_cursor *c, const unsigned char *buf,
                               size_t n, const char *name, lce_diag *d);

/* The run driver with checkpoints (src/run.c): as lce_run, and every
 * checkpoint_every of applied strain (0 = never) it writes
 * DIR/checkpoint.lcec; when restart is not NULL the run resumes from that
 * checkpoint (its run section), rewriting DIR/series.csv and
 * DIR/analysis.csv with the rows so far and continuing to the scene's
 * strain_end (an existing series.csv is then expected and replaced).  A final checkpoint is written at the end
 * when checkpoint_every > 0. */
int lce_run_checkpointed(const lce_scene *s, int force,
                         double checkpoint_every, const char *restart,
                         lce_world *w, lce_mesh *m, lce_run_result *r,
                         lce_diag *d);

#endif
