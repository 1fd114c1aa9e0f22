/*
 * test_main.c -- the single test executable.  Usage:
 *     build/lce_test [FILTER]
 * runs every test whose "suite/name" contains FILTER (all by default) and
 * ends with the line "N passed, N failed".
 */
#include "test.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

int lce_test_failures;
int lce_test_checks;
const char *lce_test_dir = "tests";
const char *lce_test_tmp = "build/test_tmp";

typedef struct suite {
    const char *name;
    const lce_test_case *cases;
} suite;

static const suite suites[] = {
    {"mesh", lce_suite_mesh},     {"model", lce_suite_model},
    {"output", lce_suite_output}, {"scene", lce_suite_scene},
    {"hard", lce_suite_hard},     {"paper", lce_suite_paper},
    {"anp", lce_suite_anp},       {"stripes", lce_suite_stripes},
    {"chol", lce_suite_chol},
};

int main(int argc, char **argv)
{
    const char *filter = argc > 1 ? argv[1] : "";
    int passed = 0, failed = 0;
    size_t s;
    const char *env = getenv("LCE_TEST_TMP");
    if (env != NULL)
        lce_test_tmp = env;
    for (s = 0; s < sizeof suites / sizeof suites[0]; s++) {
        const lce_test_case *c;
        for (c = suites[s].cases; c->name != NULL; c++) {
            char full[256];
            int before = lce_test_failures;
            clock_t t0;
            snprintf(full, sizeof full, "%s/%s", suites[s].name, c->name);
            if (strstr(full, filter) == NULL)
                continue;
            t0 = clock();
            c->fn();
            if (lce_test_failures == before) {
                passed++;
                printf("ok   %-40s %6.2f s\n", full,
                       (double)(clock() - t0) / CLOCKS_PER_SEC);
            } else {
                failed++;
                printf("FAIL %s\n", full);
            }
            fflush(stdout);
        }
    }
    printf("%d checks\n", lce_test_checks);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
