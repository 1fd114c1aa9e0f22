/*
 * out_file.c -- the atomic output file every writer uses: data goes to
 * "PATH.tmp", which is renamed to PATH only once it is complete and every
 * write succeeded; on failure the tmp file is removed.  So a reader of PATH
 * sees the old file or the complete new one, never half of one.
 */
#include "lce/output.h"

#include <string.h>

int lce_outfile_open(lce_outfile *o, const char *path, const char *mode,
                     lce_diag *d)
{
    size_t n;
    o->f = NULL;
    o->path[0] = o->tmp[0] = '\0';
    if (path == NULL || path[0] == '\0')
        return lce_diag_set(d, LCE_ERR_RANGE, "(empty): output path is empty");
    n = strlen(path);
    if (n + 1 > sizeof o->path)
        return lce_diag_set(d, LCE_ERR_RANGE,
                            "%.60s...: output path longer than %u bytes",
                            path, (unsigned)(sizeof o->path - 1));
    memcpy(o->path, path, n + 1);
    memcpy(o->tmp, path, n);
    memcpy(o->tmp + n, ".tmp", 5);
    o->f = fopen(o->tmp, mode);
    if (o->f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot open for writing",
                            o->tmp);
    return LCE_OK;
}

int lce_outfile_commit(lce_outfile *o, lce_diag *d)
{
    int bad;
    if (o->f == NULL)
        return lce_diag_set(d, LCE_ERR_IO, "%s: not open", o->path);
    bad = fflush(o->f) != 0 || ferror(o->f);
    if (fclose(o->f) != 0)
        bad = 1;
    o->f = NULL;
    if (bad) {
        remove(o->tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: write failed", o->tmp);
    }
    if (rename(o->tmp, o->path) != 0) {
#ifdef _WIN32
        /* C99 leaves rename onto an existing file to the implementation,
         * and Windows refuses it: try once more without the old file.
         * (POSIX replaces the file; there a failure means PATH is
         * something else, e.g. a directory, which must not be removed.) */
        remove(o->path);
        if (rename(o->tmp, o->path) == 0)
            return LCE_OK;
#endif
        remove(o->tmp);
        return lce_diag_set(d, LCE_ERR_IO, "%s: cannot rename to %s",
                            o->tmp, o->path);
    }
    return LCE_OK;
}

void lce_outfile_abort(lce_outfile *o)
{
    if (o->f != NULL) {
        fclose(o->f);
        o->f = NULL;
    }
    if (o->tmp[0] != '\0')
        remove(o->tmp);
}
