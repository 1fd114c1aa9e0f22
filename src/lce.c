/*
 * lce.c -- diagnostics and the CRC-32 shared by every file format.
 */
#include "lce/lce.h"

#include <stdarg.h>
#include <stdio.h>

int lce_diag_set(lce_diag *d, int code, const char *fmt, ...)
{
    if (d != NULL) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(d->msg, sizeof d->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

const char *lce_err_name(int code)
{
    switch (code) {
    case LCE_OK: return "ok";
    case LCE_ERR_IO: return "i/o error";
    case LCE_ERR_FORMAT: return "bad format";
    case LCE_ERR_CORRUPT: return "corrupt";
    case LCE_ERR_RANGE: return "out of range";
    case LCE_ERR_CAPACITY: return "capacity exceeded";
    case LCE_ERR_GEOMETRY: return "bad geometry";
    case LCE_ERR_PARSE: return "parse error";
    case LCE_ERR_UNSTABLE: return "unstable";
    case LCE_ERR_NOCONV: return "no convergence";
    case LCE_ERR_USAGE: return "usage";
    default: return "unknown error";
    }
}

/* Table-free bitwise CRC-32 would be slow for 50 MB meshes; the table is
 * computed once into a const-after-init array on first use. */
static uint32_t crc_table[256];
static int crc_ready;

static void crc_init(void)
{
    uint32_t i;
    for (i = 0; i < 256; i++) {
        uint32_t c = i;
        int k;
        for (k = 0; k < 8; k++)
            c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        crc_table[i] = c;
    }
    crc_ready = 1;
}

uint32_t lce_crc32(uint32_t crc, const void *buf, size_t n)
{
    const unsigned char *p = (const unsigned char *)buf;
    size_t i;
    if (!crc_ready)
        crc_init();
    crc = ~crc;
    for (i = 0; i < n; i++)
        crc = crc_table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}
