/*
 * lce.h -- common definitions of the nematic-elastomer simulator.
 *
 * Everything public carries the prefix lce_ / LCE_.  Units are SI throughout
 * (metres, seconds, kilograms, pascals, joules) unless a name's doc says
 * otherwise.
 */
#ifndef LCE_LCE_H
#define LCE_LCE_H

#include <float.h>
#include <stddef.h>
#include <stdint.h>
#include "lce/config.h"

/* pi (C99's math.h has no M_PI). */
#define LCE_PI 3.14159265358979323846

/* Floating-point type of the hot simulation state (positions, velocities,
 * forces, element kernels).  `make REAL=float` switches it; files on disk
 * always hold doubles. */
#ifdef LCE_REAL_FLOAT
typedef float lce_real;
#define LCE_REAL_EPS FLT_EPSILON    /* relative rounding of an lce_real */
#else
typedef double lce_real;
#define LCE_REAL_EPS DBL_EPSILON
#endif

/* Floating-point type of the node positions, m.  Double in every build,
 * float builds included, unless `make REAL=float COORD=float`.  A float
 * coordinate near 1 mm resolves only ~1e-10 m, about what one time step
 * moves a clamp on the paper's mesh, so an all-float run is driven by
 * rounding there (tools/BENCH.md, "Speed against error").  With positions in
 * double, the element loop forms a tet's edge vectors x_j - x_0 in double
 * and rounds only those (small, well resolved) differences to lce_real. */
#ifdef LCE_COORD_FLOAT
typedef float lce_coord;
#define LCE_COORD_EPS FLT_EPSILON   /* relative rounding of an lce_coord */
#else
typedef double lce_coord;
#define LCE_COORD_EPS DBL_EPSILON
#endif

/* Error codes: every fallible function returns 0 or one of these. */
enum {
    LCE_OK = 0,
    LCE_ERR_IO = -1,        /* cannot open / read / write a file */
    LCE_ERR_FORMAT = -2,    /* bad magic, version or structure */
    LCE_ERR_CORRUPT = -3,   /* checksum mismatch, truncation, bad value */
    LCE_ERR_RANGE = -4,     /* an index or value out of its range */
    LCE_ERR_CAPACITY = -5,  /* exceeds a compile-time capacity */
    LCE_ERR_GEOMETRY = -6,  /* inverted or degenerate element */
    LCE_ERR_PARSE = -7,     /* bad text input (scene, command line) */
    LCE_ERR_UNSTABLE = -8,  /* numerical blow-up / stability refusal */
    LCE_ERR_NOCONV = -9,    /* an iteration ran out of its bound */
    LCE_ERR_USAGE = -10     /* bad command-line usage */
};

/* A diagnostic: the one-line message that goes with an error code.  The
 * caller owns it; functions fill it when they fail. */
typedef struct lce_diag {
    char msg[512];
} lce_diag;

/* Formats a message into d (if d is not NULL) and returns code. */
int lce_diag_set(lce_diag *d, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Short name of an error code ("corrupt", "capacity", ...). */
const char *lce_err_name(int code);

/* CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), continued from crc
 * (start with 0). */
uint32_t lce_crc32(uint32_t crc, const void *buf, size_t n);

#endif
