/*
 * fuzz_report.c -- libFuzzer harness for `lce report` (lce_report_write,
 * include/lce/report.h): the readers of a run's summary.txt, series.csv
 * and analysis.csv, and everything the report derives from their numbers.
 *
 * The input is one run directory in a buffer: the three files in that
 * order, separated by lines "==8<==" (tests/test_util.c
 * lce_test_report_run, which writes them to LCE_FUZZ_TMP or
 * build/fuzz/report, run film90; one fuzzer process at a time).  A report
 * that fails must say why and leave neither report.md nor rate.svg; one
 * that succeeds must leave both.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "lce/report.h"
#include "../test_util.c"

/* test_util.c's helpers refer to the suite's scratch directory, which
 * test_main.c (not linked here) defines. */
const char *lce_test_tmp = "build/fuzz";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static lce_report_work wk;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *dir = getenv("LCE_FUZZ_TMP");
    lce_diag d;
    int rc;
    if (dir == NULL)
        dir = "build/fuzz/report";
    if (lce_test_report_run(dir, data, size) != 0)
        abort();
    d.msg[0] = '\0';
    rc = lce_report_write(dir, &wk, &d);
    if (rc != LCE_OK) {
        if (d.msg[0] == '\0' || lce_test_exists(dir, "report.md") ||
            lce_test_exists(dir, "rate.svg"))
            abort();   /* failure: a message and nothing written */
        return 0;
    }
    if (!lce_test_exists(dir, "report.md") ||
        !lce_test_exists(dir, "rate.svg"))
        abort();
    return 0;
}
