/*
 * test.h -- the one test runner's macros (after Box2D's ENSURE).
 * A failed ENSURE prints file:line and the expression, counts a failure and
 * returns from the test function.
 */
#ifndef LCE_TEST_H
#define LCE_TEST_H

#include <math.h>
#include <stdio.h>

extern int lce_test_failures;
extern int lce_test_checks;

#define ENSURE(c)                                                          \
    do {                                                                   \
        lce_test_checks++;                                                 \
        if (!(c)) {                                                        \
            fprintf(stderr, "%s:%d: ENSURE(%s) failed\n", __FILE__,        \
                    __LINE__, #c);                                         \
            lce_test_failures++;                                           \
            return;                                                        \
        }                                                                  \
    } while (0)

/* |a - b| <= tol, printing both numbers when it fails. */
#define ENSURE_NEAR(a, b, tol)                                             \
    do {                                                                   \
        double ensure_a_ = (double)(a), ensure_b_ = (double)(b);           \
        lce_test_checks++;                                                 \
        if (!(fabs(ensure_a_ - ensure_b_) <= (double)(tol))) {             \
            fprintf(stderr, "%s:%d: ENSURE_NEAR(%s, %s, %s): %.9g vs %.9g\n", \
                    __FILE__, __LINE__, #a, #b, #tol, ensure_a_, ensure_b_); \
            lce_test_failures++;                                           \
            return;                                                        \
        }                                                                  \
    } while (0)

/* |a - b| <= rel * |b| */
#define ENSURE_REL(a, b, rel)                                              \
    ENSURE_NEAR(a, b, (rel) * fabs((double)(b)))

/* A tolerance for this build's precision: D in a double build, F in a
 * `make REAL=float` build, whose element arithmetic rounds to FLT_EPSILON
 * (1.2e-7) instead of DBL_EPSILON (2.2e-16).  Each F is the float build's
 * measured error at that check with a margin, noted where it is set. */
#ifdef LCE_REAL_FLOAT
#define PREC(D, F) (F)
#else
#define PREC(D, F) (D)
#endif

/* A test is a function; a suite is a table of them (see test_main.c). */
typedef void (*lce_test_fn)(void);
typedef struct lce_test_case {
    const char *name;
    lce_test_fn fn;
} lce_test_case;

/* Each tests/test_*.c defines one suite: a NULL-terminated table. */
extern const lce_test_case lce_suite_mesh[];
extern const lce_test_case lce_suite_model[];
extern const lce_test_case lce_suite_output[];
extern const lce_test_case lce_suite_scene[];
extern const lce_test_case lce_suite_hard[];
extern const lce_test_case lce_suite_paper[];
extern const lce_test_case lce_suite_anp[];
extern const lce_test_case lce_suite_stripes[];
extern const lce_test_case lce_suite_chol[];

/* Directory holding the committed fixtures (set by test_main from argv). */
extern const char *lce_test_dir;
/* Directory for scratch files (made by the Makefile, under build/). */
extern const char *lce_test_tmp;

#endif
