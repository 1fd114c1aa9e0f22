/* test_util.c -- a structured-then-jittered box mesh for the model tests,
 * built independently of the gmsh converter. */
#include "test_util.h"

#include "test.h"
#include "lce/scene.h"

#include <stdio.h>
#include <string.h>

char lce_test_out[16384];
char lce_test_err[4096];

int lce_test_cli(const char *args, const char *tag)
{
    static char buf[2048];
    char *argv[64];
    int argc = 0, code;
    char *p;
    char op[512], ep[512];
    FILE *out, *err;
    size_t n;
    snprintf(buf, sizeof buf, "lce %s", args);
    for (p = strtok(buf, " "); p != NULL && argc < 63; p = strtok(NULL, " "))
        argv[argc++] = p;
    argv[argc] = NULL;
    snprintf(op, sizeof op, "%s/%s_out.txt", lce_test_tmp, tag);
    snprintf(ep, sizeof ep, "%s/%s_err.txt", lce_test_tmp, tag);
    out = fopen(op, "w+b");
    err = fopen(ep, "w+b");
    if (out == NULL || err == NULL) {
        if (out)
            fclose(out);
        if (err)
            fclose(err);
        return -1000;
    }
    code = lce_cli_main_io(argc, argv, out, err);
    rewind(out);
    rewind(err);
    n = fread(lce_test_out, 1, sizeof lce_test_out - 1, out);
    lce_test_out[n] = '\0';
    n = fread(lce_test_err, 1, sizeof lce_test_err - 1, err);
    lce_test_err[n] = '\0';
    fclose(out);
    fclose(err);
    return code;
}

const char *lce_test_scratch(const char *name, const char *text)
{
    static char path[2][512];
    static int k;
    FILE *f;
    char *p = path[k];
    k ^= 1;
    snprintf(p, 512, "%s/%s", lce_test_tmp, name);
    f = fopen(p, "wb");
    if (f == NULL)
        return NULL;
    fputs(text, f);
    return fclose(f) == 0 ? p : NULL;
}

const char *lce_test_mesh_scene(const lce_mesh *m, const char *tag,
                                const char *keys)
{
    char path[600], text[1024], name[64];
    lce_diag d;
    snprintf(path, sizeof path, "%s/%s.lcem", lce_test_tmp, tag);
    if (lce_mesh_write(m, path, &d) != LCE_OK) {
        fprintf(stderr, "  %s\n", d.msg);
        return NULL;
    }
    snprintf(text, sizeof text, "mesh = %s.lcem\n%s", tag, keys);
    snprintf(name, sizeof name, "%s.scene", tag);
    return lce_test_scratch(name, text);
}

long lce_test_read(const char *path, char *b, size_t cap)
{
    FILE *f = fopen(path, "rb");
    size_t n;
    if (f == NULL)
        return -1;
    n = fread(b, 1, cap - 1, f);
    fclose(f);
    b[n] = '\0';
    return (long)n;
}

double lce_test_rand(unsigned *state)
{
    *state = *state * 1103515245u + 12345u;
    return (double)((*state >> 8) & 0xFFFFu) / 32767.5 - 1.0;
}

int lce_test_box(lce_mesh *m, int nx, int ny, int nz, double Lx, double Ly,
                 double Lz, double jitter)
{
    /* Kuhn (Freudenthal) split of the unit cube into 6 tets along the main
     * diagonal 0-7; vertex k of the cube is (k&1, (k>>1)&1, (k>>2)&1). */
    static const int kuhn[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                   {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
    int i, j, k, c;
    unsigned seed = 12345u;
    int32_t nn = (nx + 1) * (ny + 1) * (nz + 1), nt = 6 * nx * ny * nz;
    lce_diag d;
    if (nn > LCE_MAX_NODES || nt > LCE_MAX_TETS)
        return LCE_ERR_CAPACITY;
    memset(m->groups, 0, sizeof m->groups);
    m->n_nodes = nn;
    m->n_tets = nt;
    m->n_groups = 3;
    strcpy(m->groups[0].name, "clamp_left");
    m->groups[0].id = 1;
    m->groups[0].dim = 2;
    strcpy(m->groups[1].name, "clamp_right");
    m->groups[1].id = 2;
    m->groups[1].dim = 2;
    strcpy(m->groups[2].name, "film");
    m->groups[2].id = 3;
    m->groups[2].dim = 3;
    for (k = 0; k <= nz; k++)
        for (j = 0; j <= ny; j++)
            for (i = 0; i <= nx; i++) {
                int32_t n = i + (nx + 1) * (j + (ny + 1) * k);
                double hx = Lx / nx, hy = Ly / ny, hz = Lz / nz;
                double dx = 0, dy = 0, dz = 0;
                if (i > 0 && i < nx) dx = jitter * hx * lce_test_rand(&seed);
                if (j > 0 && j < ny) dy = jitter * hy * lce_test_rand(&seed);
                if (k > 0 && k < nz) dz = jitter * hz * lce_test_rand(&seed);
                /* the grid point through a volatile, so that no build
                 * fuses i * hx + dx into one FMA: the box must be the
                 * same to the bit in every build (-ffp-contract=fast under
                 * FAST=1 did, and the checkpoint seeds of tests/fuzz,
                 * which carry this mesh's CRC, were refused there) */
                {
                    volatile double gx = i * hx, gy = j * hy, gz = k * hz;
                    m->x[n] = gx + dx;
                    m->y[n] = gy + dy;
                    m->z[n] = gz + dz;
                }
                m->node_tags[n] = (i == 0 ? 1u : 0u) | (i == nx ? 2u : 0u);
            }
    c = 0;
    for (k = 0; k < nz; k++)
        for (j = 0; j < ny; j++)
            for (i = 0; i < nx; i++) {
                int32_t v[8];
                int q, a;
                for (q = 0; q < 8; q++)
                    v[q] = (i + (q & 1)) +
                           (nx + 1) * ((j + ((q >> 1) & 1)) +
                                       (ny + 1) * (k + ((q >> 2) & 1)));
                for (q = 0; q < 6; q++) {
                    for (a = 0; a < 4; a++)
                        m->tet[c][a] = v[kuhn[q][a]];
                    if (lce_mesh_tet_volume(m, c) < 0.0) {
                        int32_t s = m->tet[c][1];
                        m->tet[c][1] = m->tet[c][2];
                        m->tet[c][2] = s;
                    }
                    m->tet_group[c] = 2;
                    c++;
                }
            }
    return lce_mesh_build_adjacency(m, &d);
}

int lce_test_report_run(const char *dir, const unsigned char *data,
                        size_t n)
{
    static const char *const file[3] = {"summary.txt", "series.csv",
                                        "analysis.csv"};
    static const char *const out[4] = {"report.md", "rate.svg",
                                       "report.md.tmp", "rate.svg.tmp"};
    const size_t ns = strlen(LCE_TEST_REPORT_SEP);
    char path[600];
    size_t start = 0, i = 0;
    lce_diag d;
    int k;
    for (k = 0; k < 4; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, out[k]);
        remove(path);
    }
    for (k = 0; k < 3; k++) {
        snprintf(path, sizeof path, "%s/film90/%s", dir, file[k]);
        remove(path);
    }
    snprintf(path, sizeof path, "%s/film90", dir);
    if (lce_run_prepare_dir(path, &d) != LCE_OK)
        return -1;
    for (k = 0; k < 3 && start <= n; k++) {
        size_t end = n;
        FILE *f;
        /* the next separator at the start of a line */
        for (i = start; i + ns <= n; i++)
            if ((i == 0 || data[i - 1] == '\n') &&
                memcmp(data + i, LCE_TEST_REPORT_SEP, ns) == 0) {
                end = i;
                break;
            }
        snprintf(path, sizeof path, "%s/film90/%s", dir, file[k]);
        f = fopen(path, "wb");
        if (f == NULL)
            return -1;
        if (fwrite(data + start, 1, end - start, f) != end - start) {
            fclose(f);
            return -1;
        }
        if (fclose(f) != 0)
            return -1;
        if (end == n)
            break;       /* no separator: the later files are missing */
        start = end + ns;
    }
    return 0;
}

int lce_test_exists(const char *dir, const char *name)
{
    char path[600];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "rb");
    if (f != NULL)
        fclose(f);
    return f != NULL;
}

long lce_test_man_text(const char *path, char *b, size_t cap)
{
    FILE *f = fopen(path, "rb");
    long n = 0;
    int c, e;
    if (f == NULL || cap < 2)
        return -1;
    while ((c = fgetc(f)) != EOF && n + 1 < (long)cap) {
        if (c != '\\') {
            b[n++] = (char)c;
            continue;
        }
        e = fgetc(f);
        if (e == '-' || e == '\\')
            b[n++] = (char)e;
        else if (e == 'f')
            (void)fgetc(f);   /* \fB, \fI, \fR, \fP: the font letter */
        /* \c (no break) and others: dropped */
    }
    fclose(f);
    b[n] = '\0';
    return n;
}

/* Whether c may be part of an option or key name. */
static int man_name_char(int c)
{
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_';
}

int lce_test_man_covers(const char *help, const char *man, char *missing,
                        size_t n)
{
    const char *p;
    int count = 0;
    for (p = help; *p != '\0'; p++) {
        char tok[64];
        size_t k = 0;
        const char *q = p;
        int start = p == help || !(man_name_char((unsigned char)p[-1]) ||
                                   (p[-1] >= 'A' && p[-1] <= 'Z'));
        if (!start)
            continue;
        if (*q == '-' && (q[1] == '-' || (q[1] >= 'a' && q[1] <= 'z'))) {
            /* --option or -x */
            while (man_name_char((unsigned char)*q) && k + 1 < sizeof tok)
                tok[k++] = *q++;
            if (k < 2 || tok[k - 1] == '-')
                continue;
        } else if (*q >= 'a' && *q <= 'z') {
            /* key=, as in steps=N */
            while (man_name_char((unsigned char)*q) && k + 1 < sizeof tok)
                tok[k++] = *q++;
            if (*q != '=' || k + 2 >= sizeof tok)
                continue;
            tok[k++] = '=';
        } else {
            continue;
        }
        tok[k] = '\0';
        count++;
        if (strstr(man, tok) == NULL) {
            snprintf(missing, n, "%s", tok);
            return -1;
        }
    }
    return count;
}
