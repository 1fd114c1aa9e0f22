/* test_util.h -- helpers shared by the test suites. */
#ifndef LCE_TEST_UTIL_H
#define LCE_TEST_UTIL_H

#include "lce/mesh.h"

/* Builds a box [0,Lx]x[0,Ly]x[0,Lz] of nx*ny*nz cells, 6 tets each
 * (Kuhn split), interior nodes displaced by jitter * cell size (a
 * deterministic pseudo-random field) so the mesh is unstructured; groups
 * "clamp_left" (x = 0) and "clamp_right" (x = Lx) tag the end-face nodes.
 * Returns 0 or an error code (capacity). */
int lce_test_box(lce_mesh *m, int nx, int ny, int nz, double Lx, double Ly,
                 double Lz, double jitter);

/* Runs `lce ARGS` in-process (ARGS split at spaces) through
 * lce_cli_main_io, capturing its standard output and message stream into
 * lce_test_out / lce_test_err (scratch files under lce_test_tmp named after
 * tag); returns the exit code, or -1000 if the scratch files cannot be
 * opened. */
int lce_test_cli(const char *args, const char *tag);

/* Reads the man(7) page at path into b (cap bytes) as plain text: the
 * escapes \- (a hyphen), \fB \fI \fR \fP and \c removed.  Returns
 * its length, or -1. */
long lce_test_man_text(const char *path, char *b, size_t cap);
/* Every option (--word, -x) and every key= token of help must appear in
 * man; the first one that does not goes into missing (n bytes).  Returns
 * the number of tokens checked, or -1 if one is missing. */
int lce_test_man_covers(const char *help, const char *man, char *missing,
                        size_t n);
extern char lce_test_out[16384];
extern char lce_test_err[4096];

/* Deterministic pseudo-random number in [-1, 1]. */
double lce_test_rand(unsigned *state);

/* Writes text to lce_test_tmp/name; returns the path (static, two
 * alternate slots), NULL if it cannot be written. */
const char *lce_test_scratch(const char *name, const char *text);

/* Writes mesh m as lce_test_tmp/TAG.lcem and a scene TAG.scene beside it
 * whose text is "mesh = TAG.lcem" and then keys (key = value lines);
 * returns the scene's path (lce_test_scratch), NULL on failure (the
 * mesh writer's message on stderr). */
const char *lce_test_mesh_scene(const lce_mesh *m, const char *tag,
                                const char *keys);

/* Reads the file at path into b (cap bytes, NUL-terminated, the rest cut);
 * its length, or -1 if it cannot be opened. */
long lce_test_read(const char *path, char *b, size_t cap);

/* 1 if the file dir/name can be opened for reading, else 0. */
int lce_test_exists(const char *dir, const char *name);

/* The separator line of a made-up run directory (lce_test_report_run). */
#define LCE_TEST_REPORT_SEP "==8<==\n"

/* Lays out a run directory DIR/film90 for lce_report_write from one buffer
 * (tests/fuzz/fuzz_report.c, the corpus replay): summary.txt, series.csv
 * and analysis.csv in that order, separated by lines LCE_TEST_REPORT_SEP; a
 * file past the last separator is left out (a run with files missing).
 * Removes what an earlier call or report left first.  0, or -1 if a file
 * cannot be written. */
int lce_test_report_run(const char *dir, const unsigned char *data,
                        size_t n);

#endif
