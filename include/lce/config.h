/*
 * config.h -- compile-time capacities.  Every array in the simulator is
 * sized by one of these; override any from make, e.g.
 *     make MAX_TETS=2000000 MAX_NODES=400000
 * (the Makefile turns MAX_X=... into -DLCE_MAX_X=...).
 */
#ifndef LCE_CONFIG_H
#define LCE_CONFIG_H

/* Nodes of one mesh. */
#ifndef LCE_MAX_NODES
#define LCE_MAX_NODES 262144
#endif

/* Tetrahedra of one mesh. */
#ifndef LCE_MAX_TETS
#define LCE_MAX_TETS 1048576
#endif

/* Named physical groups of one mesh (node tags are a 32-bit mask). */
#ifndef LCE_MAX_GROUPS
#define LCE_MAX_GROUPS 32
#endif

/* Length of a group name, including the terminating NUL. */
#define LCE_GROUP_NAME 48

/* Entities (nodes + elements) of a gmsh file the converter can hold. */
#ifndef LCE_MAX_MSH_ENTRIES
#define LCE_MAX_MSH_ENTRIES 4194304
#endif

/* Rungs of `lce stripes` (largest nmax: stripe counts 0..N; each rung
 * keeps its measure, ~0.6 kB). */
#ifndef LCE_STRIPES_MAX
#define LCE_STRIPES_MAX 32
#endif

/* Rows of the observable time series kept in memory for the plots. */
#ifndef LCE_MAX_SAMPLES
#define LCE_MAX_SAMPLES 4096
#endif

/* Partitions of the element pass (scene key `threads`; src/hotloop.c).
 * Each one beyond the first reserves a force accumulator of
 * LCE_MAX_NODES x 32 bytes. */
#ifndef LCE_MAX_THREADS
#define LCE_MAX_THREADS 4
#endif

/* Neighbour faces that cross between partitions (each holds a copy of the
 * neighbour's director taken at the start of the pass). */
#ifndef LCE_MAX_GHOSTS
#define LCE_MAX_GHOSTS (LCE_MAX_TETS / 16 + 64)
#endif

/* Correction pairs (s, y) kept by the L-BFGS quasi-static solver (scene
 * key solver = lbfgs, src/lbfgs.c): three vectors of 3 doubles per node
 * each (s, y and P^-1 y), i.e. LCE_MAX_NODES x 72 bytes per pair in the
 * world, plus 15 doubles per node of other work arrays and the factor
 * below (tools/BENCH.md). */
#ifndef LCE_LBFGS_M
#define LCE_LBFGS_M 8
#endif

/* Off-diagonal 3x3 blocks (40 bytes each: 9 floats and a row index) of
 * the sparse Cholesky factor of the rest-state stiffness, solver =
 * lbfgs's preconditioner (include/lce/chol.h, src/chol.c; nested
 * dissection order): film_paper needs 1.71e6, film_big 2.07e7 (make
 * CHOL_BLOCKS=24000000: 960 MB); the default, 8.4e6 blocks, is 335 MB
 * (tools/BENCH.md "The sparse factor").  A mesh whose factor does not
 * fit is refused, before a run writes anything, with the make command
 * that fits it. */
#ifndef LCE_CHOL_BLOCKS
#define LCE_CHOL_BLOCKS ((long)LCE_MAX_NODES * 32L)
#endif

/* Not capacities: tuning thresholds of the fast loop (src/hotloop.c,
 * tools/BENCH.md "Prefetching the gathers").  When the node and director
 * arrays its gathers and scatter touch (10 reals per node, 3 per tet)
 * exceed LCE_GATHER_PREFETCH_BYTES, each block prefetches all of the next
 * block's gathered lines; above LCE_DIRECTOR_PREFETCH_BYTES, the
 * neighbours' directors only.  Below them the arrays sit in cache and the
 * prefetches cost more than they save.  make GATHER_PREFETCH_BYTES=0:
 * always all. */
#ifndef LCE_GATHER_PREFETCH_BYTES
#define LCE_GATHER_PREFETCH_BYTES (8L << 20)
#endif
#ifndef LCE_DIRECTOR_PREFETCH_BYTES
#define LCE_DIRECTOR_PREFETCH_BYTES (1L << 20)
#endif

#if LCE_MAX_THREADS < 1
#error "LCE_MAX_THREADS must be >= 1"
#endif

#if LCE_LBFGS_M < 1
#error "LCE_LBFGS_M must be >= 1"
#endif

#if LCE_MAX_GROUPS > 32
#error "LCE_MAX_GROUPS must be <= 32: node tags are a 32-bit mask"
#endif

#endif
