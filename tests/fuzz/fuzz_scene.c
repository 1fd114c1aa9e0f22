/*
 * fuzz_scene.c -- libFuzzer harness for the scene parser
 * (lce_scene_parse / lce_scene_finish / lce_scene_override,
 * include/lce/scene.h).  The input is made NUL-terminated (the parser takes
 * a C string; an embedded NUL ends it early).  If the text parses, each of
 * its lines is also applied as a command-line override on a fresh scene.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "lce/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static lce_scene s;
static char text[1 << 16];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    lce_diag d;
    int rc;
    char *line;
    if (size >= sizeof text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    lce_scene_default(&s);
    d.msg[0] = '\0';
    rc = lce_scene_parse(&s, text, "fuzz.scene", "dir", &d);
    if (rc != LCE_OK) {
        if (d.msg[0] == '\0' || strncmp(d.msg, "fuzz.scene", 10) != 0)
            abort();   /* every error names the file */
        return 0;
    }
    if (lce_scene_finish(&s, &d) == LCE_OK)
        (void)lce_run_rows_needed(&s);
    lce_scene_default(&s);
    for (line = strtok(text, "\n"); line != NULL; line = strtok(NULL, "\n"))
        if (lce_scene_override(&s, line, &d) != LCE_OK &&
            strncmp(d.msg, "command line", 12) != 0)
            abort();
    (void)lce_scene_finish(&s, &d);
    return 0;
}
