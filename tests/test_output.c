/*
 * test_output.c -- the writers: CSV round trip, SVG structure and pixel
 * mapping, PNG decoded independently (chunk CRCs, zlib stored blocks,
 * Adler-32, pixels of a known director field), VTK read back big-endian.
 * The decoders here are written from the format specs, not from the
 * writers: CRC-32 bit by bit, Adler-32 by its definition.
 */
#include "test.h"

#include "lce/output.h"
#include "lce/gif.h"
#include "lce/font.h"
#include "lce/figure.h"
#include "lce/scene.h"
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------------- */
/* Helpers */

static void tmp_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", lce_test_tmp, name);
}

static int file_exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return 0;
    fclose(f);
    return 1;
}

/* Whole file into a static buffer; returns its size or -1. */
static unsigned char file_buf[4 << 20];
static long read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    size_t n;
    if (f == NULL)
        return -1;
    n = fread(file_buf, 1, sizeof file_buf - 1, f);
    fclose(f);
    file_buf[n] = 0;
    return (long)n;
}

static long count_str(const char *hay, const char *needle)
{
    long c = 0;
    const char *p = hay;
    size_t n = strlen(needle);
    while ((p = strstr(p, needle)) != NULL) {
        c++;
        p += n;
    }
    return c;
}

/* CRC-32 by the definition: reflected polynomial 0xEDB88320, bit by bit. */
static uint32_t crc_bitwise(const unsigned char *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        c ^= p[i];
        for (k = 0; k < 8; k++)
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}

static uint32_t be32(const unsigned char *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16)
           | ((uint32_t)p[2] << 8) | p[3];
}

static double be_f64(const unsigned char *p)
{
    uint64_t u = 0;
    double v;
    int k;
    for (k = 0; k < 8; k++)
        u = (u << 8) | p[k];
    memcpy(&v, &u, 8);
    return v;
}

/* ---------------------------------------------------------------------- */
/* CSV */

static void fill_obs(lce_obs *o, int i)
{
    memset(o, 0, sizeof *o);
    o->step = 1000000000000LL + i;
    o->t = 1e-8 * (i + 1) / 3.0;
    o->strain = 0.001234567891 * i;
    o->stress = -12345.678901 + 1e5 * i;
    o->sin2phi = 1.0 / 7 * i;
    o->e_elastic = 3.14159265358979e-9 * (i + 1);
    o->e_nematic = -2.5e-10;
    o->e_frank = 1e-300;
    o->e_kinetic = 6.02214076e-15;
    o->w_clamp = 1.0 / 3;
    o->w_diss = 2.0 / 3;
    o->w_relax = 1e-20;
    o->min_detF = 0.987654321;
    o->max_speed = 1e-3 * i;
    o->relax_sweeps = 17 + i;
}

static void test_csv_roundtrip(void)
{
    char path[512], line[1024];
    lce_csv c;
    lce_diag d;
    lce_obs o[3];
    FILE *f;
    int i;
    tmp_path(path, sizeof path, "out.csv");
    remove(path);
    ENSURE(lce_csv_open(&c, path, &d) == LCE_OK);
    for (i = 0; i < 3; i++) {
        long n;
        int k, rows = 0;
        fill_obs(&o[i], i);
        ENSURE(lce_csv_row(&c, &o[i], &d) == LCE_OK);
        /* flushed at each row: the tmp file holds the header and every row
         * so far, the last one whole */
        n = read_file(c.tmp);
        for (k = 0; k < n; k++)
            rows += file_buf[k] == '\n';
        ENSURE(rows == i + 2 && n > 0 && file_buf[n - 1] == '\n');
    }
    /* Until closed only the tmp file exists. */
    ENSURE(!file_exists(path));
    ENSURE(lce_csv_close(&c, &d) == LCE_OK);
    ENSURE(file_exists(path));
    ENSURE(!file_exists(c.tmp));
    f = fopen(path, "r");
    ENSURE(f != NULL);
    ENSURE(fgets(line, sizeof line, f) != NULL);
    ENSURE(strcmp(line, "step,t_s,strain,stress_Pa,sin2phi,e_elastic_J,"
                        "e_nematic_J,e_frank_J,e_kinetic_J,w_clamp_J,"
                        "w_diss_J,w_relax_J,min_detF,max_speed_m_s,"
                        "relax_sweeps\n") == 0);
    for (i = 0; i < 3; i++) {
        double v[15], want[15];
        char *p, *end;
        int k;
        if (fgets(line, sizeof line, f) == NULL) {
            fclose(f);
            ENSURE(0);
        }
        p = line;
        for (k = 0; k < 15; k++) {
            v[k] = strtod(p, &end);
            if (end == p || (k < 14 && *end != ',') || (k == 14 && *end != '\n')) {
                fclose(f);
                ENSURE(0);
            }
            p = end + 1;
        }
        want[0] = (double)o[i].step; want[1] = o[i].t;
        want[2] = o[i].strain; want[3] = o[i].stress;
        want[4] = o[i].sin2phi; want[5] = o[i].e_elastic;
        want[6] = o[i].e_nematic; want[7] = o[i].e_frank;
        want[8] = o[i].e_kinetic; want[9] = o[i].w_clamp;
        want[10] = o[i].w_diss; want[11] = o[i].w_relax;
        want[12] = o[i].min_detF; want[13] = o[i].max_speed;
        want[14] = o[i].relax_sweeps;
        for (k = 0; k < 15; k++) {
            if (!(fabs(v[k] - want[k]) <= 1e-8 * fabs(want[k]))) {
                fprintf(stderr, "row %d col %d: %.17g vs %.17g\n", i, k,
                        v[k], want[k]);
                fclose(f);
                ENSURE(0);
            }
        }
    }
    ENSURE(fgets(line, sizeof line, f) == NULL);   /* exactly 3 rows */
    fclose(f);
    /* The integer columns are exact. */
    ENSURE(read_file(path) > 0);
    ENSURE(strstr((const char *)file_buf, "\n1000000000002,") != NULL);
    ENSURE(strstr((const char *)file_buf, ",19\n") != NULL);
}

static void test_csv_abort_and_bad_path(void)
{
    char path[512];
    lce_csv c;
    lce_diag d;
    lce_obs o;
    tmp_path(path, sizeof path, "aborted.csv");
    remove(path);
    ENSURE(lce_csv_open(&c, path, &d) == LCE_OK);
    fill_obs(&o, 1);
    ENSURE(lce_csv_row(&c, &o, &d) == LCE_OK);
    ENSURE(file_exists(c.tmp));
    lce_csv_abort(&c);
    ENSURE(!file_exists(c.tmp));
    ENSURE(!file_exists(path));
    /* A directory that does not exist: a clear error naming the file. */
    tmp_path(path, sizeof path, "no_such_dir/x.csv");
    d.msg[0] = 0;
    ENSURE(lce_csv_open(&c, path, &d) == LCE_ERR_IO);
    ENSURE(strstr(d.msg, "no_such_dir/x.csv") != NULL);
    ENSURE(strchr(d.msg, '\n') == NULL);
    lce_csv_abort(&c);   /* harmless after a failed open */
    ENSURE(lce_csv_open(&c, "", &d) == LCE_ERR_RANGE);
}

/* ---------------------------------------------------------------------- */
/* SVG */

static void test_nice_axis(void)
{
    double lo, hi;
    ENSURE_NEAR(lce_nice_axis(0, 40, &lo, &hi), 10, 1e-12);
    ENSURE_NEAR(lo, 0, 1e-12);
    ENSURE_NEAR(hi, 40, 1e-12);
    ENSURE_NEAR(lce_nice_axis(0, 123, &lo, &hi), 50, 1e-12);
    ENSURE_NEAR(hi, 150, 1e-12);
    ENSURE_NEAR(lce_nice_axis(0, 0.37, &lo, &hi), 0.1, 1e-15);
    ENSURE_NEAR(hi, 0.4, 1e-15);
    ENSURE_NEAR(lce_nice_axis(-3, 17, &lo, &hi), 5, 1e-12);
    ENSURE_NEAR(lo, -5, 1e-12);
    ENSURE_NEAR(hi, 20, 1e-12);
    ENSURE_NEAR(lce_nice_axis(0, 1, &lo, &hi), 0.2, 1e-15);
    ENSURE_NEAR(hi, 1, 1e-15);
    ENSURE_NEAR(lce_nice_axis(0, 0, &lo, &hi), 0.5, 1e-15);   /* [-1, 1] */
    ENSURE_NEAR(lo, -1, 1e-15);
    ENSURE_NEAR(hi, 1, 1e-15);
}

/* Minimal XML well-formedness: tags nest and match, attribute values are
 * quoted, '&' starts an entity or character reference. */
static int xml_well_formed(const char *s)
{
    char stack[32][32];
    int depth = 0, root_seen = 0;
    const char *p = s;
    if (strncmp(p, "<?xml", 5) == 0) {
        p = strstr(p, "?>");
        if (p == NULL)
            return 0;
        p += 2;
    }
    while (*p != '\0') {
        if (*p == '&') {
            const char *e = strchr(p, ';');
            if (e == NULL || e - p > 10)
                return 0;
            if (p[1] != '#' && strncmp(p, "&amp;", 5) && strncmp(p, "&lt;", 4)
                && strncmp(p, "&gt;", 4) && strncmp(p, "&quot;", 6)
                && strncmp(p, "&apos;", 6))
                return 0;
            p = e + 1;
        } else if (*p == '<') {
            int close = p[1] == '/';
            char name[32];
            int n = 0, selfc = 0;
            p += close ? 2 : 1;
            while ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z')
                   || *p == '-' || *p == ':') {
                if (n < 31)
                    name[n++] = *p;
                p++;
            }
            name[n] = 0;
            if (n == 0)
                return 0;
            /* attributes */
            for (;;) {
                while (*p == ' ' || *p == '\n')
                    p++;
                if (*p == '>' ) { p++; break; }
                if (*p == '/' && p[1] == '>') { selfc = 1; p += 2; break; }
                if (close)
                    return 0;
                while (*p != '=' && *p != '\0' && *p != '>' && *p != ' ')
                    p++;
                if (*p != '=' || p[1] != '"')
                    return 0;
                p += 2;
                while (*p != '"' && *p != '\0') {
                    if (*p == '<')
                        return 0;
                    p++;
                }
                if (*p != '"')
                    return 0;
                p++;
            }
            if (close) {
                if (depth == 0 || strcmp(stack[depth - 1], name) != 0)
                    return 0;
                depth--;
            } else if (!selfc) {
                if (depth == 0 && root_seen)
                    return 0;
                if (depth >= 32)
                    return 0;
                strcpy(stack[depth++], name);
                root_seen = 1;
            }
        } else if (*p == '>') {
            return 0;
        } else {
            p++;
        }
    }
    return depth == 0 && root_seen;
}

/* Reads attribute name="number" of the k-th occurrence of tag prefix. */
static double svg_attr(const char *s, const char *prefix, int k,
                       const char *attr)
{
    const char *p = s, *e;
    char key[40];
    int i;
    for (i = 0; i <= k; i++) {
        p = strstr(p, prefix);
        if (p == NULL)
            return -1e300;
        if (i < k)
            p += strlen(prefix);
    }
    e = strstr(p, "/>");
    snprintf(key, sizeof key, " %s=\"", attr);
    p = strstr(p, key);
    if (p == NULL || (e != NULL && p > e))
        return -1e300;
    return strtod(p + strlen(key), NULL);
}

static lce_obs svg_a[5], svg_b[3], svg_c[200];

static void test_svg_structure_and_mapping(void)
{
    char path[512];
    const lce_obs *series[2];
    int n[2] = {5, 3}, i;
    const char *labels[2] = {"1 mm/s", "5 mm/s & <fast>"};
    lce_diag d;
    long len;
    const char *s = (const char *)file_buf;
    double px, py;
    memset(svg_a, 0, sizeof svg_a);
    memset(svg_b, 0, sizeof svg_b);
    /* Series a: strain 0..0.4, stress up to 123 kPa -> axes 0..40 %,
     * 0..150 kPa (step 50, by lce_nice_axis's rule checked above). */
    for (i = 0; i < 5; i++) {
        svg_a[i].strain = 0.1 * i;
        svg_a[i].stress = 30e3 * i;
        svg_a[i].sin2phi = 0.25 * i;
    }
    svg_a[4].stress = 123e3;
    svg_a[2].stress = 60e3;
    for (i = 0; i < 3; i++) {
        svg_b[i].strain = 0.15 * i;
        svg_b[i].stress = 20e3 * i;
        svg_b[i].sin2phi = 0.5;
    }
    svg_b[1].stress = NAN;
    series[0] = svg_a;
    series[1] = svg_b;
    tmp_path(path, sizeof path, "curves.svg");
    remove(path);
    ENSURE(lce_svg_write_curves(path, "Stress & rotation <test>", series, n,
                                labels, 2, &d) == LCE_OK);
    len = read_file(path);
    ENSURE(len > 0);
    ENSURE(xml_well_formed(s));
    ENSURE(strstr(s, "<svg xmlns=\"http://www.w3.org/2000/svg\"") != NULL);
    ENSURE(strstr(s, "Strain (%)") != NULL);
    ENSURE(strstr(s, "Engineering stress (kPa)") != NULL);
    ENSURE(strstr(s, "sin&#xB2;&#x3C6;") != NULL);
    ENSURE(strstr(s, "Stress &amp; rotation &lt;test&gt;") != NULL);
    ENSURE(strstr(s, "5 mm/s &amp; &lt;fast&gt;") != NULL);
    /* One circle per finite stress row (5 + 2), one square per row. */
    ENSURE(count_str(s, "<circle class=\"mk\"") == 7);
    ENSURE(count_str(s, "<rect class=\"mk\"") == 8);
    /* Tick labels of the nice axes. */
    ENSURE(strstr(s, ">40</text>") != NULL);
    ENSURE(strstr(s, ">150</text>") != NULL);
    ENSURE(strstr(s, ">0.8</text>") != NULL);
    /* Row 2 of series a: strain 20 %, stress 60 kPa, sin2phi 0.5. */
    px = LCE_SVG_LEFT + 20.0 / 40.0 * LCE_SVG_PW;
    py = LCE_SVG_TOP + LCE_SVG_PH - 60.0 / 150.0 * LCE_SVG_PH;
    ENSURE_NEAR(svg_attr(s, "<circle class=\"mk\"", 2, "cx"), px, 1e-3);
    ENSURE_NEAR(svg_attr(s, "<circle class=\"mk\"", 2, "cy"), py, 1e-3);
    ENSURE_NEAR(svg_attr(s, "<rect class=\"mk\"", 2, "x"), px - 3, 1e-3);
    ENSURE_NEAR(svg_attr(s, "<rect class=\"mk\"", 2, "y"),
                LCE_SVG_TOP + 0.5 * LCE_SVG_PH - 3, 1e-3);
    /* Series b's second circle is its row 2 (row 1 is NaN): 30 %, 40 kPa. */
    ENSURE_NEAR(svg_attr(s, "<circle class=\"mk\"", 6, "cx"),
                LCE_SVG_LEFT + 30.0 / 40.0 * LCE_SVG_PW, 1e-3);
    ENSURE_NEAR(svg_attr(s, "<circle class=\"mk\"", 6, "cy"),
                LCE_SVG_TOP + LCE_SVG_PH - 40.0 / 150.0 * LCE_SVG_PH, 1e-3);
    /* The NaN splits series b's stress path in two. */
    ENSURE(count_str(s, " M") == 1);
    ENSURE(!file_exists("build/test_tmp/curves.svg.tmp"));
}

static void test_svg_thinning_and_errors(void)
{
    char path[512];
    const lce_obs *series[1];
    int n[1] = {200}, i;
    lce_diag d;
    const char *s = (const char *)file_buf;
    for (i = 0; i < 200; i++) {
        memset(&svg_c[i], 0, sizeof svg_c[i]);
        svg_c[i].strain = 0.002 * i;
        svg_c[i].stress = 100.0 * i;
        svg_c[i].sin2phi = i / 200.0;
    }
    series[0] = svg_c;
    tmp_path(path, sizeof path, "thin.svg");
    ENSURE(lce_svg_write_curves(path, "thin", series, n, NULL, 1, &d) == 0);
    ENSURE(read_file(path) > 0);
    ENSURE(xml_well_formed(s));
    /* stride ceil(200 / 80) = 3: rows 0, 3, ..., 198 -> 67 markers. */
    ENSURE(count_str(s, "<circle class=\"mk\"") == 67);
    ENSURE(count_str(s, "<rect class=\"mk\"") == 67);
    ENSURE(lce_svg_write_curves(path, "x", series, n, NULL, 5, &d)
           == LCE_ERR_RANGE);
    tmp_path(path, sizeof path, "no_such_dir/c.svg");
    ENSURE(lce_svg_write_curves(path, "x", series, n, NULL, 1, &d)
           == LCE_ERR_IO);
    ENSURE(strstr(d.msg, "no_such_dir/c.svg") != NULL);
}

/* Checks file_buf (an SVG of lce_svg_write_curves): the legend box
 * (rect class="lg") keeps clear of every plotted thing: each path's
 * segments sampled every 0.25 px, each circle (r = 3) and square marker
 * (6 x 6) by its bounding box.  Returns the number of intrusions, -1 if
 * the legend is missing; *lx, *ly, *svg_h get its corner and the canvas
 * height. */
static int svg_legend_intrusions(double *lx, double *ly, double *svg_h)
{
    const char *s = (const char *)file_buf, *p;
    double x0 = svg_attr(s, "<rect class=\"lg\"", 0, "x");
    double y0 = svg_attr(s, "<rect class=\"lg\"", 0, "y");
    double x1 = x0 + svg_attr(s, "<rect class=\"lg\"", 0, "width");
    double y1 = y0 + svg_attr(s, "<rect class=\"lg\"", 0, "height");
    int bad = 0, k;
    *lx = x0;
    *ly = y0;
    p = strstr(s, "<svg ");
    *svg_h = p != NULL ? strtod(strstr(p, "height=\"") + 8, NULL) : -1;
    if (x0 < -1e299 || y0 < -1e299)
        return -1;
    for (p = strstr(s, "<path "); p != NULL; p = strstr(p + 1, "<path ")) {
        const char *q = strstr(p, " d=\"") + 4;
        double ax = 0, ay = 0;
        int have = 0;
        while (*q != '"') {
            char *e;
            double bx, by;
            int pen;
            while (*q == ' ')
                q++;
            pen = *q == 'L';
            if (*q == 'M' || *q == 'L')
                q++;
            bx = strtod(q, &e);
            by = strtod(e, &e);
            q = e;
            if (pen && have) {
                int j, nseg = (int)(4 * (fabs(bx - ax) + fabs(by - ay))) + 1;
                for (j = 0; j <= nseg; j++) {
                    double t = (double)j / nseg, x = ax + t * (bx - ax),
                           y = ay + t * (by - ay);
                    if (x >= x0 && x <= x1 && y >= y0 && y <= y1)
                        bad++;
                }
            } else if (bx >= x0 && bx <= x1 && by >= y0 && by <= y1) {
                bad++;
            }
            ax = bx;
            ay = by;
            have = 1;
        }
    }
    for (k = 0; svg_attr(s, "<circle class=\"mk\"", k, "cx") > -1e299; k++) {
        double cx = svg_attr(s, "<circle class=\"mk\"", k, "cx"),
               cy = svg_attr(s, "<circle class=\"mk\"", k, "cy");
        if (cx + 3 >= x0 && cx - 3 <= x1 && cy + 3 >= y0 && cy - 3 <= y1)
            bad++;
    }
    for (k = 0; svg_attr(s, "<rect class=\"mk\"", k, "x") > -1e299; k++) {
        double rx0 = svg_attr(s, "<rect class=\"mk\"", k, "x"),
               ry0 = svg_attr(s, "<rect class=\"mk\"", k, "y");
        if (rx0 + 6 >= x0 && rx0 <= x1 && ry0 + 6 >= y0 && ry0 <= y1)
            bad++;
    }
    return bad;
}

static lce_obs lg_rows[4][60];

/* The legend never covers a plotted point: (1) the paper's Fig. 5 layout
 * (report/rate.svg), two speeds whose stress overshoots to 300 kPa
 * between 10 and 18% strain, under the top-left corner where the legend
 * used to sit: it moves to a clear corner; (2) curves that fill every
 * corner: it goes below the axes and the canvas grows; (3) 40 random sets
 * of 1-4 series. */
static void test_svg_legend_clear(void)
{
    const lce_obs *series[4];
    const char *labels[4] = {"a", "b", "c", "d"};
    int n[4], i, s, trial;
    char path[512];
    lce_diag d;
    double lx, ly, h;
    uint32_t x = 777;
    tmp_path(path, sizeof path, "legend.svg");
    for (s = 0; s < 2; s++) {   /* (1) */
        for (i = 0; i < 60; i++) {
            double e = 0.005 * i, peak = s ? 300e3 : 260e3;
            lce_obs *o = &lg_rows[s][i];
            memset(o, 0, sizeof *o);
            o->strain = e;
            o->stress = e < 0.1 ? peak * e / 0.1
                        : e < 0.18 ? peak
                                   : 230e3 + 100e3 * (e - 0.18);
            o->sin2phi = e < 0.08 ? 0 : 0.9 * (e - 0.08) / 0.22;
        }
        series[s] = lg_rows[s];
        n[s] = 60;
    }
    ENSURE(lce_svg_write_curves(path, "rate", series, n, labels, 2, &d) == 0);
    ENSURE(read_file(path) > 0);
    ENSURE(svg_legend_intrusions(&lx, &ly, &h) == 0);
    ENSURE(!(lx == LCE_SVG_LEFT + 12 && ly == LCE_SVG_TOP + 12));
    /* (1b) one straight rise, sin^2 phi flat at 0.5: the top-left corner
     * is free and is the first choice; the canvas keeps its size */
    for (i = 0; i < 60; i++) {
        lce_obs *o = &lg_rows[0][i];
        o->stress = 5e3 * i;
        o->sin2phi = 0.5;
    }
    ENSURE(lce_svg_write_curves(path, "rise", series, n, labels, 1, &d) == 0);
    ENSURE(read_file(path) > 0);
    ENSURE(svg_legend_intrusions(&lx, &ly, &h) == 0);
    ENSURE(lx == LCE_SVG_LEFT + 12 && ly == LCE_SVG_TOP + 12);
    ENSURE(h == LCE_SVG_HEIGHT);
    for (i = 0; i < 60; i++) {   /* (2) a zigzag over the whole area */
        lce_obs *o = &lg_rows[0][i];
        memset(o, 0, sizeof *o);
        o->strain = 0.005 * i;
        o->stress = (i % 2) * 100e3;
        o->sin2phi = (i % 3) * 0.5;
    }
    n[0] = 60;
    ENSURE(lce_svg_write_curves(path, "full", series, n, labels, 1, &d) == 0);
    ENSURE(read_file(path) > 0);
    ENSURE(svg_legend_intrusions(&lx, &ly, &h) == 0);
    ENSURE(ly > LCE_SVG_TOP + LCE_SVG_PH + 42);   /* below the axis title */
    ENSURE(h >= ly + 44 && h > LCE_SVG_HEIGHT);
    ENSURE(xml_well_formed((const char *)file_buf));
    for (trial = 0; trial < 40; trial++) {   /* (3) */
        int k = 1 + trial % 4;
        for (s = 0; s < k; s++) {
            double a = 0, b = 0;
            n[s] = 5 + (int)((x >> 20) % 50);
            for (i = 0; i < n[s]; i++) {
                lce_obs *o = &lg_rows[s][i];
                x = x * 1664525u + 1013904223u;
                a += (double)(x >> 8) / 16777216.0 * 40e3 - 10e3;
                x = x * 1664525u + 1013904223u;
                b += (double)(x >> 8) / 16777216.0 * 0.1 - 0.03;
                memset(o, 0, sizeof *o);
                o->strain = 0.004 * i;
                o->stress = a;
                o->sin2phi = b < 0 ? 0 : b > 1 ? 1 : b;
            }
            series[s] = lg_rows[s];
        }
        ENSURE(lce_svg_write_curves(path, "r", series, n, labels, k, &d) == 0);
        ENSURE(read_file(path) > 0);
        ENSURE(svg_legend_intrusions(&lx, &ly, &h) == 0);
    }
}

/* ---------------------------------------------------------------------- */
/* PNG: an independent decoder of what the writer promises */

static unsigned char png_raw[4 << 20];
static unsigned char png_img[4 << 20];

/* Decodes file_buf[0..n): checks signature, chunk CRCs, IHDR, the zlib
 * header, stored blocks, Adler-32 and filter bytes; fills png_img (RGB) and
 * *w, *h.  Returns 0 or the number of the failed check. */
static int png_decode(long n, int *w, int *h)
{
    static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    const unsigned char *b = file_buf;
    long pos = 8, zn = 0, rn = 0, i, zp;
    int seen_ihdr = 0, seen_iend = 0, bfinal = 0;
    uint32_t s1 = 1, s2 = 0, ad;
    static unsigned char zbuf_static[4 << 20];
    if (n < 8 || memcmp(b, sig, 8) != 0)
        return 1;
    while (pos + 12 <= n && !seen_iend) {
        uint32_t len = be32(b + pos);
        const unsigned char *type = b + pos + 4;
        if (pos + 12 + (long)len > n)
            return 2;
        if (crc_bitwise(type, 4 + (size_t)len) != be32(b + pos + 8 + len))
            return 3;
        if (memcmp(type, "IHDR", 4) == 0) {
            if (seen_ihdr || pos != 8 || len != 13)
                return 4;
            *w = (int)be32(b + pos + 8);
            *h = (int)be32(b + pos + 12);
            if (b[pos + 16] != 8 || b[pos + 17] != 2 || b[pos + 18] != 0
                || b[pos + 19] != 0 || b[pos + 20] != 0)
                return 5;
            seen_ihdr = 1;
        } else if (memcmp(type, "IDAT", 4) == 0) {
            if (!seen_ihdr || zn + (long)len > (long)sizeof zbuf_static)
                return 6;
            memcpy(zbuf_static + zn, b + pos + 8, len);
            zn += len;
        } else if (memcmp(type, "IEND", 4) == 0) {
            if (len != 0)
                return 7;
            seen_iend = 1;
        }
        pos += 12 + (long)len;
    }
    if (!seen_iend || pos != n)
        return 8;
    /* zlib (RFC 1950): CM 8, CINFO <= 7, FCHECK, no preset dictionary. */
    if (zn < 6 || (zbuf_static[0] & 15) != 8 || (zbuf_static[0] >> 4) > 7
        || ((zbuf_static[0] << 8) | zbuf_static[1]) % 31 != 0
        || (zbuf_static[1] & 0x20))
        return 9;
    zp = 2;
    while (!bfinal) {
        unsigned len, nlen;
        if (zp + 5 > zn - 4)
            return 10;
        bfinal = zbuf_static[zp] & 1;
        if (((zbuf_static[zp] >> 1) & 3) != 0)   /* BTYPE 00 */
            return 11;
        len = zbuf_static[zp + 1] | (unsigned)zbuf_static[zp + 2] << 8;
        nlen = zbuf_static[zp + 3] | (unsigned)zbuf_static[zp + 4] << 8;
        if ((len ^ nlen) != 0xFFFFu)
            return 12;
        zp += 5;
        if (zp + (long)len > zn - 4 || rn + (long)len > (long)sizeof png_raw)
            return 13;
        memcpy(png_raw + rn, zbuf_static + zp, len);
        rn += len;
        zp += len;
    }
    if (zp != zn - 4)
        return 14;
    for (i = 0; i < rn; i++) {
        s1 = (s1 + png_raw[i]) % 65521u;
        s2 = (s2 + s1) % 65521u;
    }
    ad = be32(zbuf_static + zp);
    if (ad != ((s2 << 16) | s1))
        return 15;
    if (rn != (long)*h * (1 + 3L * *w))
        return 16;
    for (i = 0; i < *h; i++) {
        const unsigned char *row = png_raw + i * (1 + 3L * *w);
        if (row[0] != 0)
            return 17;
        memcpy(png_img + i * 3L * *w, row + 1, 3 * (size_t)*w);
    }
    return 0;
}

static unsigned char test_rgb[3 * 300 * 250];

static void test_png_rgb_roundtrip(void)
{
    char path[512];
    lce_diag d;
    long n, i;
    int w = 0, h = 0;
    /* 300 x 250: 225250 raw bytes, four stored blocks. */
    for (i = 0; i < 3L * 300 * 250; i++)
        test_rgb[i] = (unsigned char)((i * 7 + i / 901) & 255);
    tmp_path(path, sizeof path, "rgb.png");
    remove(path);
    ENSURE(lce_png_write_rgb(path, test_rgb, 300, 250, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(n > 0);
    /* size: 8 sig + 25 IHDR + 12 + (2 + 4 * 5 + 225250 + 4) IDAT + 12 IEND */
    ENSURE(n == 8 + 25 + 12 + 2 + 4 * 5 + 225250 + 4 + 12);
    ENSURE(png_decode(n, &w, &h) == 0);
    ENSURE(w == 300 && h == 250);
    ENSURE(memcmp(png_img, test_rgb, sizeof test_rgb) == 0);
    /* A 1 x 1 image: one block, BFINAL set. */
    ENSURE(lce_png_write_rgb(path, test_rgb, 1, 1, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(png_decode(n, &w, &h) == 0);
    ENSURE(w == 1 && h == 1 && memcmp(png_img, test_rgb, 3) == 0);
}

static void test_png_errors(void)
{
    char path[512];
    lce_diag d;
    tmp_path(path, sizeof path, "big.png");
    remove(path);
    ENSURE(lce_png_write_rgb(path, test_rgb, LCE_MAX_IMAGE_PIXELS / 100 + 1,
                             100, &d) == LCE_ERR_CAPACITY);
    ENSURE(strstr(d.msg, "big.png") != NULL);
    ENSURE(!file_exists(path));
    ENSURE(lce_png_write_rgb(path, test_rgb, 0, 5, &d) == LCE_ERR_RANGE);
    tmp_path(path, sizeof path, "no_such_dir/a.png");
    ENSURE(lce_png_write_rgb(path, test_rgb, 2, 2, &d) == LCE_ERR_IO);
    ENSURE(strstr(d.msg, "no_such_dir/a.png") != NULL);
}

/* ---------------------------------------------------------------------- */
/* Figures (include/lce/figure.h): the layout recomputed here from the
 * header's rules, the pixels checked through the independent decoder */

static unsigned char fig_src[3 * 1000 * 1001];

/* A made-up image w x h (pattern seed) written to tmp/name. */
static int fig_source(const char *name, int w, int h, int seed, char *path,
                      size_t n)
{
    lce_diag d;
    long i;
    for (i = 0; i < 3L * w * h; i++)
        fig_src[i] = (unsigned char)((i * 7 + (i / 3) / w * 13 + seed * 101 +
                                      (i % 97)) & 255);
    tmp_path(path, n, name);
    return lce_png_write_rgb(path, fig_src, w, h, &d);
}

/* Source pixel (x, y) channel c of fig_source's pattern. */
static unsigned char fig_pix(int w, int seed, int x, int y, int c)
{
    long i = 3L * ((long)y * w + x) + c;
    return (unsigned char)((i * 7 + (long)y * 13 + seed * 101 + (i % 97)) &
                           255);
}

/* 1 if png_img (width W) holds colour (r, g, b) somewhere in the
 * rectangle x0..x0+w-1, y0..y0+h-1. */
static int fig_has(int W, int x0, int y0, int w, int h, int r, int g, int b)
{
    int x, y;
    for (y = y0; y < y0 + h; y++)
        for (x = x0; x < x0 + w; x++) {
            const unsigned char *q = png_img + 3 * ((long)y * W + x);
            if (q[0] == r && q[1] == g && q[2] == b)
                return 1;
        }
    return 0;
}

/* Three panels in rows of 2, the third without a file: the figure's size
 * from figure.h's formulas, each image pixel for pixel at its centred
 * place, the blank panel grey with "no image", the labels drawn (ink in
 * their bands, white where a figure without labels has none). */
static void test_figure_layout(void)
{
    const int s = LCE_FIGURE_FONT, G = LCE_FIGURE_GAP;
    char pa[512], pb[512], pc[512], out[512];
    lce_figure_panel p[3];
    lce_figure_info fi;
    lce_diag d;
    int w = 0, h = 0, cw, ch, W, H, i, x, y, c, ok;
    long n;
    ENSURE(fig_source("fa.png", 40, 20, 1, pa, sizeof pa) == LCE_OK);
    ENSURE(fig_source("fb.png", 40, 30, 2, pb, sizeof pb) == LCE_OK);
    tmp_path(pc, sizeof pc, "fc_not_there.png");
    remove(pc);
    tmp_path(out, sizeof out, "fig.png");
    p[0].path = pa; p[0].label = "5%";
    p[1].path = pb; p[1].label = "8.5%";
    p[2].path = pc; p[2].label = "35%";
    ENSURE(lce_figure_write(out, "Fig. 1", p, 3, 2, &fi, &d) == LCE_OK);
    /* the image area: the widest of 40 px, the labels (4 characters:
     * (4 * 6 - 1) * 2 = 46 px) and "no image" ((8 * 6 - 1) * 2 + 2 = 96);
     * the tallest of 30 and the text (7 * 2 + 2) */
    cw = 96;
    ch = 30;
    W = G + 2 * (cw + G);
    H = (7 * s + 2 * G) + 2 * ((7 * s + G) + ch + G);
    ENSURE(fi.k == 1 && fi.cell_w == cw && fi.cell_h == ch);
    ENSURE(fi.w == W && fi.h == H && W == 216 && H == 150);
    ENSURE(fi.n_missing == 1 && !fi.missing[0] && !fi.missing[1] &&
           fi.missing[2]);
    n = read_file(out);
    ENSURE(n > 0 && png_decode(n, &w, &h) == 0);
    ENSURE(w == W && h == H);
    /* panel 0 at column 0, row 0; panel 1 at column 1: centred */
    ENSURE(fi.img_x[0] == G + (cw - 40) / 2 && fi.img_y[0] == 30 + 22 + 5);
    ENSURE(fi.img_x[1] == G + cw + G + (cw - 40) / 2 &&
           fi.img_y[1] == 30 + 22);
    for (i = 0, ok = 1; i < 2; i++) {
        int ih = i == 0 ? 20 : 30;
        for (y = 0; y < ih; y++)
            for (x = 0; x < 40; x++)
                for (c = 0; c < 3; c++)
                    ok &= png_img[3 * ((long)(fi.img_y[i] + y) * W +
                                       fi.img_x[i] + x) + c] ==
                          fig_pix(40, i + 1, x, y, c);
    }
    ENSURE(ok);
    /* around panel 0's image: white (its area is taller than it) */
    ENSURE(!fig_has(W, fi.img_x[0], fi.img_y[0] - 5, 40, 5, 0, 0, 0) &&
           fig_has(W, fi.img_x[0], fi.img_y[0] - 5, 40, 5, 255, 255, 255));
    /* the blank panel: row 1, column 0, grey with black text, no white */
    ENSURE(fi.img_x[2] == G && fi.img_y[2] == 30 + 60 + 22);
    ENSURE(fig_has(W, fi.img_x[2], fi.img_y[2], cw, ch, LCE_FIGURE_BLANK,
                   LCE_FIGURE_BLANK, LCE_FIGURE_BLANK));
    ENSURE(fig_has(W, fi.img_x[2], fi.img_y[2], cw, ch, 0, 0, 0));
    ENSURE(!fig_has(W, fi.img_x[2], fi.img_y[2], cw, ch, 255, 255, 255));
    /* labels: ink in each label's band ... */
    for (i = 0; i < 3; i++)
        ENSURE(fig_has(W, fi.label_x[i], fi.label_y[i], 46, 7 * s, 0, 0, 0));
    ENSURE(fig_has(W, G, G, lce_font_width("Fig. 1", s), 7 * s, 0, 0, 0));
    /* ... and none there without labels */
    p[0].label = p[1].label = p[2].label = "";
    ENSURE(lce_figure_write(out, "", p, 3, 2, &fi, &d) == LCE_OK);
    n = read_file(out);
    ENSURE(n > 0 && png_decode(n, &w, &h) == 0 && w == W && h == H);
    for (i = 0; i < 3; i++)
        ENSURE(!fig_has(W, fi.label_x[i], fi.label_y[i], 46, 7 * s, 0, 0,
                        0));
    ENSURE(!fig_has(W, 0, 0, W, 7 * s + 2 * G, 0, 0, 0));
    remove(out);
}

/* Two large panels that do not fit LCE_MAX_IMAGE_PIXELS side by side at
 * full size: subsampled by 2, panel pixel (i, j) = source (2 i, 2 j),
 * sizes rounded up (999 x 1001 -> 500 x 501). */
static void test_figure_subsampled(void)
{
    char pa[512], pb[512], out[512];
    lce_figure_panel p[2];
    lce_figure_info fi;
    lce_diag d;
    int w = 0, h = 0, x, y, c, ok = 1, i;
    long n;
    ENSURE(fig_source("fbig_a.png", 999, 1001, 3, pa, sizeof pa) == LCE_OK);
    ENSURE(fig_source("fbig_b.png", 1000, 1000, 4, pb, sizeof pb) == LCE_OK);
    tmp_path(out, sizeof out, "figbig.png");
    p[0].path = pa; p[0].label = "10%";
    p[1].path = pb; p[1].label = "20%";
    ENSURE(lce_figure_write(out, "big", p, 2, 1, &fi, &d) == LCE_OK);
    /* k = 1 would be 1016 x 2092 > 2048 * 1024 pixels */
    ENSURE((long)(8 + 1000 + 8) * (30 + 2 * (22 + 1001 + 8)) >
           (long)LCE_MAX_IMAGE_PIXELS);
    ENSURE(fi.k == 2 && fi.cell_w == 500 && fi.cell_h == 501);
    ENSURE(fi.img_w[0] == 500 && fi.img_h[0] == 501 && fi.img_w[1] == 500 &&
           fi.img_h[1] == 500);
    ENSURE(fi.w == 516 && fi.h == 30 + 2 * (22 + 501 + 8));
    n = read_file(out);
    ENSURE(n > 0 && png_decode(n, &w, &h) == 0 && w == fi.w && h == fi.h);
    for (i = 0; i < 2; i++) {
        int sw = i == 0 ? 999 : 1000;
        for (y = 0; y < fi.img_h[i]; y++)
            for (x = 0; x < fi.img_w[i]; x++)
                for (c = 0; c < 3; c++)
                    ok &= png_img[3 * ((long)(fi.img_y[i] + y) * fi.w +
                                       fi.img_x[i] + x) + c] ==
                          fig_pix(sw, i + 3, 2 * x, 2 * y, c);
    }
    ENSURE(ok);
    remove(out);
    remove(pa);
    remove(pb);
}

/* Writes file_buf[0..n) to path after setting byte at to v and fixing the
 * CRC of the chunk it lies in (chunk data starting at ds, length len). */
static void fig_patch(const char *path, long n, long at, unsigned char v,
                      long ds, uint32_t len)
{
    FILE *f;
    uint32_t crc;
    file_buf[at] = v;
    crc = crc_bitwise(file_buf + ds - 4, 4 + (size_t)len);
    file_buf[ds + len] = (unsigned char)(crc >> 24);
    file_buf[ds + len + 1] = (unsigned char)(crc >> 16);
    file_buf[ds + len + 2] = (unsigned char)(crc >> 8);
    file_buf[ds + len + 3] = (unsigned char)crc;
    f = fopen(path, "wb");
    if (f != NULL) {
        fwrite(file_buf, 1, (size_t)n, f);
        fclose(f);
    }
}

/* The reader: lce's PNGs back bit for bit; a figure refuses a damaged or
 * foreign panel file with its name and what is wrong, and a figure with
 * no panel file at all. */
static void test_figure_reader_errors(void)
{
    static unsigned char back[3 * 300 * 250];
    char pa[512], out[512];
    lce_figure_panel p[1];
    lce_diag d;
    int w = 0, h = 0;
    long n, i;
    uint32_t idat_len;
    for (i = 0; i < 3L * 300 * 250; i++)
        test_rgb[i] = (unsigned char)((i * 11 + i / 777) & 255);
    tmp_path(pa, sizeof pa, "rd.png");
    ENSURE(lce_png_write_rgb(pa, test_rgb, 300, 250, &d) == LCE_OK);
    ENSURE(lce_png_read_rgb(pa, back, sizeof back, &w, &h, &d) == LCE_OK);
    ENSURE(w == 300 && h == 250 && memcmp(back, test_rgb, sizeof back) == 0);
    ENSURE(lce_png_read_rgb(pa, back, 100, &w, &h, &d) == LCE_ERR_CAPACITY);
    ENSURE(lce_png_read_size(pa, &w, &h, &d) == 1 && w == 300 && h == 250);
    tmp_path(out, sizeof out, "fig_err.png");
    p[0].path = pa;
    p[0].label = "x";
    n = read_file(pa);
    idat_len = be32(file_buf + 33);
    /* a flipped byte of the IDAT's CRC, of the IHDR's; a flipped pixel
     * byte (its chunk's CRC fixed): the Adler-32 (checked first, at the end
     * of the zlib stream) */
    for (i = 0; i < 2; i++) {
        long at = i == 0 ? 41 + (long)idat_len : 29;
        FILE *f;
        file_buf[at] ^= 1;
        f = fopen(pa, "wb");
        ENSURE(f != NULL);
        if (f != NULL) {
            fwrite(file_buf, 1, (size_t)n, f);
            fclose(f);
        }
        file_buf[at] ^= 1;
        ENSURE(lce_figure_write(out, "t", p, 1, 1, NULL, &d) ==
               LCE_ERR_CORRUPT);
        ENSURE(strstr(d.msg, i == 0 ? "rd.png: chunk IDAT: CRC mismatch"
                                    : "rd.png: chunk IHDR: CRC mismatch")
               != NULL);
    }
    fig_patch(pa, n, 1000, file_buf[1000] ^ 1, 41, idat_len);
    ENSURE(lce_figure_write(out, "t", p, 1, 1, NULL, &d) == LCE_ERR_CORRUPT);
    ENSURE(strstr(d.msg, "Adler-32 mismatch") != NULL);
    file_buf[1000] ^= 1;
    /* a compressed block (BTYPE 01), a row filter other than 0 */
    fig_patch(pa, n, 43, 0x02, 41, idat_len);
    ENSURE(lce_figure_write(out, "t", p, 1, 1, NULL, &d) == LCE_ERR_FORMAT);
    ENSURE(strstr(d.msg, "compressed deflate block") != NULL);
    fig_patch(pa, n, 43, 0x00, 41, idat_len);
    fig_patch(pa, n, 48, 0x01, 41, idat_len);
    ENSURE(lce_figure_write(out, "t", p, 1, 1, NULL, &d) == LCE_ERR_FORMAT);
    ENSURE(strstr(d.msg, "row 0 has filter type 1") != NULL);
    /* cut short, not a PNG, a palette PNG */
    fig_patch(pa, n / 2, 48, 0x00, 41, idat_len);
    ENSURE(lce_figure_write(out, "t", p, 1, 1, NULL, &d) == LCE_ERR_CORRUPT);
    ENSURE(strstr(d.msg, "rd.png: cut short (ends inside chunk IDAT)") !=
           NULL);
    fig_patch(pa, n, 25, 3, 16, 13);
    ENSURE(lce_figure_write(out, "t", p, 1, 1, NULL, &d) == LCE_ERR_FORMAT);
    ENSURE(strstr(d.msg, "colour type 3") != NULL);
    {
        FILE *f = fopen(pa, "wb");
        ENSURE(f != NULL);
        if (f != NULL) {
            fputs("x", f);
            fclose(f);
        }
    }
    ENSURE(lce_figure_write(out, "t", p, 1, 1, NULL, &d) == LCE_ERR_FORMAT);
    ENSURE(strstr(d.msg, "rd.png: not a PNG") != NULL);
    ENSURE(!file_exists(out));
    /* no panel there, bad counts */
    remove(pa);
    ENSURE(lce_figure_write(out, "t", p, 1, 1, NULL, &d) == LCE_ERR_RANGE);
    ENSURE(strstr(d.msg, "none of the 1 panels") != NULL);
    ENSURE(lce_figure_write(out, "t", p, 1, 2, NULL, &d) == LCE_ERR_RANGE);
    ENSURE(lce_figure_write(out, "t", p, LCE_FIGURE_MAX_PANELS + 1, 1, NULL,
                            &d) == LCE_ERR_CAPACITY);
    ENSURE(!file_exists(out));
}

static void test_polariser_colours(void)
{
    const double pi = 3.14159265358979323846;
    double n[3];
    unsigned char c[3];
    n[0] = 1; n[1] = 0; n[2] = 0;
    ENSURE_NEAR(lce_polariser_intensity(n), 0, 1e-15);
    n[0] = cos(pi / 4); n[1] = sin(pi / 4);
    ENSURE_NEAR(lce_polariser_intensity(n), 1, 1e-12);
    n[0] = cos(pi / 8); n[1] = sin(pi / 8);
    ENSURE_NEAR(lce_polariser_intensity(n), 0.5, 1e-12);
    n[0] = 0; n[1] = -1;
    ENSURE_NEAR(lce_polariser_intensity(n), 0, 1e-15);
    /* Director along z (seen end-on): dark. */
    n[0] = 0; n[1] = 0; n[2] = 1;
    ENSURE_NEAR(lce_polariser_intensity(n), 0, 1e-15);
    /* Tilted 45 deg out of plane at 45 deg in plane: sin^2(90 deg) x
     * (1/2)^2 = 1/4; and scale invariance (n not normalised). */
    n[0] = 1; n[1] = 1; n[2] = sqrt(2.0);
    ENSURE_NEAR(lce_polariser_intensity(n), 0.25, 1e-12);
    lce_polariser_colour(0, c);
    ENSURE(c[0] == 40 && c[1] == 60 && c[2] == 200);
    lce_polariser_colour(pi / 4, c);
    ENSURE(c[0] == 210 && c[1] == 40 && c[2] == 40);
    lce_polariser_colour(-pi / 4, c);
    ENSURE(c[0] == 210 && c[1] == 40 && c[2] == 40);
    lce_polariser_colour(pi / 8, c);      /* I = 1/2: midway */
    ENSURE(c[0] == 125 && c[1] == 50 && c[2] == 120);
    lce_polariser_colour(pi / 2, c);      /* along the analyser */
    ENSURE(c[0] == 40 && c[1] == 60 && c[2] == 200);
    lce_polariser_colour_i(2.0, c);       /* clamped */
    ENSURE(c[0] == 210);
    lce_polariser_colour_i(-1.0, c);
    ENSURE(c[0] == 40);
}

/* A box [x0,x0+1] x [y0,y0+dy] x [z0,z0+dz] as 6 tets (Kuhn split of the
 * cube along its main diagonal). */
static lce_coord rx[256], ry[256], rz[256];
static int32_t rtet[4 * 256];
static unsigned char rcol[3 * 256];
static int32_t rn_nodes, rn_tets;

static void add_box(double x0, double y0, double z0, double dx, double dy,
                    double dz, const unsigned char col[3])
{
    static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                   {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    int32_t base = rn_nodes;
    int c, t;
    for (c = 0; c < 8; c++) {
        rx[base + c] = (lce_coord)(x0 + dx * (c & 1));
        ry[base + c] = (lce_coord)(y0 + dy * ((c >> 1) & 1));
        rz[base + c] = (lce_coord)(z0 + dz * ((c >> 2) & 1));
    }
    rn_nodes += 8;
    for (t = 0; t < 6; t++) {
        int v = 0, k;
        rtet[4 * rn_tets] = base;
        for (k = 0; k < 3; k++) {
            v |= 1 << perm[t][k];
            rtet[4 * rn_tets + k + 1] = base + v;
        }
        /* The volume's sign is the permutation's parity: make it positive. */
        if (t == 1 || t == 2 || t == 5) {
            int32_t s = rtet[4 * rn_tets + 2];
            rtet[4 * rn_tets + 2] = rtet[4 * rn_tets + 3];
            rtet[4 * rn_tets + 3] = s;
        }
        memcpy(rcol + 3 * rn_tets, col, 3);
        rn_tets++;
    }
}

static unsigned char rimg[3 * 80 * 40];

/* Pixel (i, j) of rimg for world point (x, y) under the view below. */
static const unsigned char *rpix(double x, double y)
{
    /* view: x_min = -0.5, y_max = 1.5, 20 px/m: centre of column i is
     * -0.5 + (i + 0.5) / 20. */
    int i = (int)floor((x + 0.5) * 20), j = (int)floor((1.5 - y) * 20);
    return rimg + 3 * (j * 80 + i);
}

static void test_render_known_director_field(void)
{
    const double pi = 3.14159265358979323846;
    unsigned char cx[3], c45[3], c22[3], green[3] = {0, 255, 0};
    double n[3] = {0, 0, 0};
    lce_view v;
    lce_diag d;
    char path[512];
    long len;
    int w, h;
    /* Directors: box A along x, box B at 45 deg, box C at 22.5 deg. */
    n[0] = 1;
    lce_polariser_colour_i(lce_polariser_intensity(n), cx);
    n[0] = cos(pi / 4); n[1] = sin(pi / 4);
    lce_polariser_colour_i(lce_polariser_intensity(n), c45);
    n[0] = cos(pi / 8); n[1] = sin(pi / 8);
    lce_polariser_colour_i(lce_polariser_intensity(n), c22);
    rn_nodes = rn_tets = 0;
    /* A green slab on top of the lower half of A, listed first so that the
     * z-buffer, not the drawing order, decides. */
    add_box(0, 0, 0.2, 1, 0.5, 0.2, green);
    add_box(0, 0, 0, 1, 1, 0.2, cx);
    add_box(1, 0, 0, 1, 1, 0.2, c45);
    add_box(2, 0, 0, 1, 1, 0.2, c22);
    v.w = 80; v.h = 40; v.x_min = -0.5; v.y_max = 1.5; v.px_per_m = 20;
    ENSURE(lce_png_render_top(rimg, &v, rx, ry, rz, rn_nodes, rtet, rn_tets,
                              rcol, &d) == LCE_OK);
    ENSURE(memcmp(rpix(0.5, 0.75), cx, 3) == 0);
    ENSURE(cx[0] == 40 && cx[2] == 200);
    ENSURE(memcmp(rpix(0.5, 0.25), green, 3) == 0);
    ENSURE(memcmp(rpix(1.5, 0.5), c45, 3) == 0);
    ENSURE(c45[0] == 210 && c45[2] == 40);
    ENSURE(memcmp(rpix(2.5, 0.5), c22, 3) == 0);
    ENSURE(c22[0] == 125 && c22[1] == 50 && c22[2] == 120);
    /* Every pixel whose centre lies strictly inside a box is coloured, and
     * every pixel outside all boxes is white. */
    {
        int i, j, bad = 0;
        for (j = 0; j < 40; j++)
            for (i = 0; i < 80; i++) {
                double x = -0.5 + (i + 0.5) / 20, y = 1.5 - (j + 0.5) / 20;
                const unsigned char *p = rimg + 3 * (j * 80 + i);
                int inside = x > 0 && x < 3 && y > 0 && y < 1;
                int white = p[0] == 255 && p[1] == 255 && p[2] == 255;
                if (inside == white)
                    bad++;
            }
        ENSURE(bad == 0);
    }
    /* Through the PNG writer and back. */
    tmp_path(path, sizeof path, "render.png");
    ENSURE(lce_png_write_rgb(path, rimg, 80, 40, &d) == LCE_OK);
    len = read_file(path);
    ENSURE(png_decode(len, &w, &h) == 0);
    ENSURE(w == 80 && h == 40);
    ENSURE(memcmp(png_img, rimg, sizeof rimg) == 0);
    /* Bad node index and over-capacity view are errors. */
    rtet[5] = rn_nodes;
    ENSURE(lce_png_render_top(rimg, &v, rx, ry, rz, rn_nodes, rtet, rn_tets,
                              rcol, &d) == LCE_ERR_RANGE);
    rtet[5] = 1;
    v.w = LCE_MAX_IMAGE_PIXELS;
    v.h = 2;
    ENSURE(lce_png_render_top(rimg, &v, rx, ry, rz, rn_nodes, rtet, rn_tets,
                              rcol, &d) == LCE_ERR_CAPACITY);
}

/* ---------------------------------------------------------------------- */
/* Hand-built world for the world-level writers (VTK, polariser PNG). */

static lce_mesh hw_mesh;
static lce_world hw;

/* hw_mesh from the boxes add_box made (no groups). */
static void hand_mesh_from_boxes(void)
{
    int32_t i;
    memset(&hw_mesh, 0, sizeof hw_mesh);
    hw_mesh.n_nodes = rn_nodes;
    hw_mesh.n_tets = rn_tets;
    for (i = 0; i < rn_nodes; i++) {
        hw_mesh.x[i] = (double)rx[i];
        hw_mesh.y[i] = (double)ry[i];
        hw_mesh.z[i] = (double)rz[i];
    }
    for (i = 0; i < rn_tets; i++) {
        memcpy(hw_mesh.tet[i], rtet + 4 * i, sizeof hw_mesh.tet[i]);
        hw_mesh.tet_group[i] = -1;
    }
}

/* One box [0,2] x [0,1] x [0,0.5] mm as 6 tets, deformed by a homogeneous
 * stretch x -> 1.1 x plus a shift, velocity v = (node index, 0, -1) mm/s. */
static void build_hand_world(void)
{
    static const unsigned char k[3] = {0, 0, 0};
    int32_t i;
    rn_nodes = rn_tets = 0;
    add_box(0, 0, 0, 2e-3, 1e-3, 0.5e-3, k);
    hand_mesh_from_boxes();
    /* hw is static (zero); only the fields the writers read are set (a
     * memset of the whole world would cost ~0.1 GB of stores). */
    hw.mesh = &hw_mesh;
    hw.n_nodes = rn_nodes;
    hw.n_tets = rn_tets;
    hw.step = 42;
    hw.t = 4.2e-7;
    for (i = 0; i < rn_nodes; i++) {
        hw.x[i] = (lce_coord)(1.1 * hw_mesh.x[i] + 1e-4);
        hw.y[i] = (lce_coord)hw_mesh.y[i];
        hw.z[i] = (lce_coord)hw_mesh.z[i];
        hw.vx[i] = (lce_real)(1e-3 * i);
        hw.vz[i] = (lce_real)-1e-3;
    }
}

/* Finds "key" at the start of a line at or after *pos; returns the offset
 * of the byte after the line's newline, or -1. */
static long vtk_line(long n, long pos, const char *key, char *line, size_t cap)
{
    size_t kl = strlen(key);
    const char *b = (const char *)file_buf;
    long e;
    if (pos + (long)kl > n || strncmp(b + pos, key, kl) != 0)
        return -1;
    for (e = pos; e < n && file_buf[e] != '\n'; e++)
        ;
    if (e >= n || (size_t)(e - pos) >= cap)
        return -1;
    memcpy(line, b + pos, (size_t)(e - pos));
    line[e - pos] = 0;
    return e + 1;
}

static void test_vtk_hand_world(void)
{
    char path[512], line[256];
    lce_diag d;
    long n, p;
    int32_t i, t;
    int k;
    build_hand_world();
    tmp_path(path, sizeof path, "hand.vtk");
    remove(path);
    ENSURE(lce_vtk_write(path, &hw, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(n > 0);
    p = vtk_line(n, 0, "# vtk DataFile Version 3.0", line, sizeof line);
    ENSURE(p > 0);
    p = vtk_line(n, p, "", line, sizeof line);   /* title */
    ENSURE(p > 0 && strlen(line) < 256 && strstr(line, "step 42") != NULL);
    p = vtk_line(n, p, "BINARY", line, sizeof line);
    ENSURE(p > 0);
    p = vtk_line(n, p, "DATASET UNSTRUCTURED_GRID", line, sizeof line);
    ENSURE(p > 0);
    p = vtk_line(n, p, "POINTS 8 double", line, sizeof line);
    ENSURE(p > 0);
    for (i = 0; i < 8; i++) {
        ENSURE_NEAR(be_f64(file_buf + p + 24 * i), 1.1 * hw_mesh.x[i] + 1e-4,
                    1e-15);
        ENSURE_NEAR(be_f64(file_buf + p + 24 * i + 8), hw_mesh.y[i], 0);
        ENSURE_NEAR(be_f64(file_buf + p + 24 * i + 16), hw_mesh.z[i], 0);
    }
    p += 24 * 8 + 1;
    p = vtk_line(n, p, "CELLS 6 30", line, sizeof line);
    ENSURE(p > 0);
    for (t = 0; t < 6; t++) {
        ENSURE(be32(file_buf + p + 20 * t) == 4);
        for (k = 0; k < 4; k++)
            ENSURE((int32_t)be32(file_buf + p + 20 * t + 4 + 4 * k)
                   == hw_mesh.tet[t][k]);
    }
    p += 20 * 6 + 1;
    p = vtk_line(n, p, "CELL_TYPES 6", line, sizeof line);
    ENSURE(p > 0);
    for (t = 0; t < 6; t++)
        ENSURE(be32(file_buf + p + 4 * t) == 10);
    p += 4 * 6 + 1;
    p = vtk_line(n, p, "CELL_DATA 6", line, sizeof line);
    ENSURE(p > 0);
    /* The cell fields must be lce_world_tet_fields' values, in order. */
    {
        static const char *const head[4] = {
            "VECTORS director double", "TENSORS Q double",
            "TENSORS strain_E double", "TENSORS stress double"};
        static const int width[4] = {3, 9, 9, 9};
        int s;
        for (s = 0; s < 4; s++) {
            p = vtk_line(n, p, head[s], line, sizeof line);
            ENSURE(p > 0);
            ENSURE(strcmp(line, head[s]) == 0);
            for (t = 0; t < 6; t++) {
                lce_tet_fields f;
                const double *want;
                lce_world_tet_fields(&hw, t, &f);
                want = s == 0 ? f.n_lab : s == 1 ? f.Q_lab : s == 2 ? f.E
                                                                    : f.sigma;
                for (k = 0; k < width[s]; k++)
                    ENSURE(be_f64(file_buf + p + 8 * (width[s] * t + k))
                           == want[k]);
            }
            p += 8 * width[s] * 6 + 1;
        }
        p = vtk_line(n, p, "SCALARS detF double 1", line, sizeof line);
        ENSURE(p > 0);
        p = vtk_line(n, p, "LOOKUP_TABLE default", line, sizeof line);
        ENSURE(p > 0);
        for (t = 0; t < 6; t++) {
            lce_tet_fields f;
            lce_world_tet_fields(&hw, t, &f);
            ENSURE(be_f64(file_buf + p + 8 * t) == f.J);
        }
        p += 8 * 6 + 1;
        /* F and its stretches, as lce_world_tet_fields gives F (their
         * values under a known F: output/vtu_homogeneous_F) */
        p = vtk_line(n, p, "TENSORS F double", line, sizeof line);
        ENSURE(p > 0);
        for (t = 0; t < 6; t++) {
            lce_tet_fields f;
            lce_world_tet_fields(&hw, t, &f);
            for (k = 0; k < 9; k++)
                ENSURE(be_f64(file_buf + p + 8 * (9 * t + k)) == f.F[k]);
        }
        p += 8 * 9 * 6 + 1;
        p = vtk_line(n, p, "SCALARS principal_stretch double 3", line,
                     sizeof line);
        ENSURE(p > 0);
        p = vtk_line(n, p, "LOOKUP_TABLE default", line, sizeof line);
        ENSURE(p > 0);
        p += 8 * 3 * 6 + 1;
    }
    p = vtk_line(n, p, "POINT_DATA 8", line, sizeof line);
    ENSURE(p > 0);
    p = vtk_line(n, p, "VECTORS displacement double", line, sizeof line);
    ENSURE(p > 0);
    for (i = 0; i < 8; i++) {
        ENSURE_NEAR(be_f64(file_buf + p + 24 * i), 0.1 * hw_mesh.x[i] + 1e-4,
                    1e-15);
        ENSURE_NEAR(be_f64(file_buf + p + 24 * i + 8), 0, 0);
    }
    p += 24 * 8 + 1;
    p = vtk_line(n, p, "VECTORS velocity double", line, sizeof line);
    ENSURE(p > 0);
    for (i = 0; i < 8; i++) {
        /* the stored lce_real values, written as doubles */
        ENSURE_NEAR(be_f64(file_buf + p + 24 * i), (double)(lce_real)(1e-3 * i),
                    1e-18);
        ENSURE_NEAR(be_f64(file_buf + p + 24 * i + 16), (double)(lce_real)-1e-3,
                    1e-18);
    }
    p += 24 * 8 + 1;
    ENSURE(p == n);   /* nothing after the last block's newline */
    /* Bad path: clear error, nothing left behind. */
    tmp_path(path, sizeof path, "no_such_dir/w.vtk");
    ENSURE(lce_vtk_write(path, &hw, &d) == LCE_ERR_IO);
    ENSURE(strstr(d.msg, "no_such_dir/w.vtk") != NULL);
}

static void test_polariser_png_hand_world(void)
{
    char path[512];
    lce_diag d;
    lce_view v;
    long n;
    int w = 0, h = 0, i, j, coloured = 0, white_border = 1;
    build_hand_world();
    /* Deformed extent 2.2 mm x 1 mm at 100 px: scale 92 px / 2.2 mm. */
    ENSURE(lce_png_view_fit(&hw, 100, &v, &d) == LCE_OK);
    ENSURE(v.w == 100);
    ENSURE_NEAR(v.px_per_m, 92 / 2.2e-3, 1e-6);
    ENSURE(v.h == (int)ceil(1e-3 * 92 / 2.2e-3) + 8);
    tmp_path(path, sizeof path, "hand.png");
    ENSURE(lce_png_write_polariser(path, &hw, 100, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(png_decode(n, &w, &h) == 0);
    ENSURE(w == 100 && h == v.h);
    for (j = 0; j < h; j++)
        for (i = 0; i < w; i++) {
            const unsigned char *p = png_img + 3 * (j * w + i);
            int white = p[0] == 255 && p[1] == 255 && p[2] == 255;
            int border = i < 3 || i >= w - 3 || j < 3 || j >= h - 3;
            if (border && !white)
                white_border = 0;
            if (!white)
                coloured++;
        }
    ENSURE(white_border);
    /* The body covers 92 x 41.8 px of the image. */
    ENSURE(abs(coloured - 92 * 42) <= 2 * (92 + 42));
    ENSURE(lce_png_write_polariser(path, &hw, 5, &d) == LCE_ERR_RANGE);
}


/* The signed rotation angle and its colours, against hand values: n0 = y,
 * a director turned counter-clockwise by 40 degrees seen from +z is
 * (-sin 40, cos 40, 0). */
static void test_rotation_angle_and_colour(void)
{
    const double pi = 3.14159265358979323846, a = 40 * pi / 180;
    const double n0[3] = {0, 1, 0};
    double n[3], wt;
    unsigned char c[3];
    n[0] = -sin(a); n[1] = cos(a); n[2] = 0;
    ENSURE_NEAR(lce_rotation_angle(n, n0, &wt), a, 1e-12);
    ENSURE_NEAR(wt, 1, 1e-12);
    n[0] = -n[0]; n[1] = -n[1];   /* -n is the same director */
    ENSURE_NEAR(lce_rotation_angle(n, n0, &wt), a, 1e-12);
    n[0] = sin(a); n[1] = cos(a);   /* clockwise */
    ENSURE_NEAR(lce_rotation_angle(n, n0, &wt), -a, 1e-12);
    n[0] = 1; n[1] = 0;             /* 90 degrees: the end of (-90, 90] */
    ENSURE_NEAR(lce_rotation_angle(n, n0, &wt), pi / 2, 1e-12);
    n[0] = 0; n[1] = 0; n[2] = 2;   /* along z: no in-plane part */
    ENSURE(lce_rotation_angle(n, n0, &wt) == 0 && wt == 0);
    n[0] = -1; n[1] = 1; n[2] = sqrt(2.0);  /* 45 deg ccw, half in plane */
    ENSURE_NEAR(lce_rotation_angle(n, n0, &wt), pi / 4, 1e-12);
    ENSURE_NEAR(wt, 0.5, 1e-12);
    /* brightness b = |sin 40| = 0.6428: grey 25 + b (hue - 25) */
    lce_rotation_colour(a, 1, c);
    ENSURE(c[0] == 160 && c[1] == 89 && c[2] == 22);
    lce_rotation_colour(-a, 1, c);
    ENSURE(c[0] == 22 && c[1] == 99 && c[2] == 160);
    lce_rotation_colour(0, 1, c);
    ENSURE(c[0] == 25 && c[1] == 25 && c[2] == 25);
    lce_rotation_colour(pi / 2, 1, c);
    ENSURE(c[0] == 235 && c[1] == 125 && c[2] == 20);
    lce_rotation_colour(a, 0, c);   /* director along z: grey */
    ENSURE(c[0] == 25 && c[2] == 25);
}

/* The rotation image of a known field: two boxes side by side, the left
 * one's directors turned +40 degrees from n0 = y, the right one's -40.
 * Between crossed polarisers the halves are one colour; in the rotation
 * image they are the two hues at brightness |sin 40|, and the legend
 * below the body has its bar and its ink. */
static void test_rotation_png_two_senses(void)
{
    static const unsigned char k[3] = {0, 0, 0};
    const double a = 40 * 3.14159265358979323846 / 180;
    lce_params p;
    lce_diag d;
    lce_view v;
    char path[512];
    const unsigned char *l, *r;
    long n;
    int32_t i;
    int w = 0, h = 0, x, y, lr, ink = 0, bh;
    rn_nodes = rn_tets = 0;
    add_box(0, 0, 0, 1e-3, 1e-3, 0.5e-3, k);
    add_box(1e-3, 0, 0, 1e-3, 1e-3, 0.5e-3, k);
    hand_mesh_from_boxes();
    ENSURE(lce_mesh_build_adjacency(&hw_mesh, &d) == LCE_OK);
    lce_params_default(&p);
    p.angle_deg = 90;
    ENSURE(lce_world_init(&hw, &hw_mesh, &p, &d) == LCE_OK);
    ENSURE_NEAR(hw.n0[1], 1, 1e-12);
    for (i = 0; i < hw.n_tets; i++) {   /* undeformed: lab = body frame */
        double sg = i < 6 ? -1 : 1;
        hw.nx[i] = (lce_real)(sg * sin(a));
        hw.ny[i] = (lce_real)cos(a);
        hw.nz[i] = 0;
    }
    ENSURE(lce_png_view_fit(&hw, 120, &v, &d) == LCE_OK);
    tmp_path(path, sizeof path, "rot.png");
    ENSURE(lce_png_write_rotation(path, &hw, 120, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(png_decode(n, &w, &h) == 0);
    bh = v.h;
    ENSURE(w == 120 && h == bh + lce_rotation_legend_rows(120));
    ENSURE(lce_rotation_legend_rows(120) == 34);
    /* pixel centres at a quarter and three quarters of the body's length */
    y = bh / 2;
    l = png_img + 3 * (y * w + 4 + 112 / 4);
    r = png_img + 3 * (y * w + 4 + 3 * 112 / 4);
    ENSURE(l[0] == 160 && l[1] == 89 && l[2] == 22);   /* +40: orange */
    ENSURE(r[0] == 22 && r[1] == 99 && r[2] == 160);   /* -40: blue */
    /* every body pixel is one of the two (the halves meet at x = 1 mm) */
    for (lr = 0, x = 4; x < 116; x++) {
        const unsigned char *q = png_img + 3 * (y * w + x);
        if (memcmp(q, x < 60 ? l : r, 3) != 0)
            lr++;
    }
    ENSURE(lr <= 1);
    /* the legend: caption ink (black) above the bar; the bar runs from
     * the -90 hue (left) through grey (middle) to the +90 hue (right) */
    for (y = bh; y < bh + 3 + 7; y++)
        for (x = 0; x < w; x++)
            if (memcmp(png_img + 3 * (y * w + x), "\0\0\0", 3) == 0)
                ink++;
    ENSURE(ink > 40);
    y = bh + 3 + 7 + 3 + 4;   /* the bar's middle row */
    l = png_img + 3 * (y * w + 20);
    r = png_img + 3 * (y * w + 99);
    ENSURE(abs(l[0] - 20) <= 1 && abs(l[1] - 140) <= 1 && abs(l[2] - 235) <= 1);
    ENSURE(abs(r[0] - 235) <= 1 && abs(r[1] - 125) <= 1 && abs(r[2] - 20) <= 1);
    l = png_img + 3 * (y * w + 59);
    ENSURE(l[0] < 30 && l[1] < 30 && l[2] < 30);
    /* between crossed polarisers the two senses are indistinguishable */
    tmp_path(path, sizeof path, "rot_pol.png");
    ENSURE(lce_png_write_polariser(path, &hw, 120, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(png_decode(n, &w, &h) == 0);
    ENSURE(h == bh);
    y = bh / 2;
    ENSURE(memcmp(png_img + 3 * (y * w + 4 + 112 / 4),
                  png_img + 3 * (y * w + 4 + 3 * 112 / 4), 3) == 0);
}

/* ---------------------------------------------------------------------- */
/* GIF: an independent decoder (GIF89a spec sec. 17-27, appendix F LZW),
 * sharing no code with the encoder */

#define GD_MAX_FRAMES 8
#define GD_MAX_PIX (200 * 160)
typedef struct gd_info {
    int w, h, frames, loop_seen, loop_count;
    int delay[GD_MAX_FRAMES];
    int max_bits, clears;   /* widest code read, clear codes seen */
    unsigned char pal[768];
} gd_info;
static unsigned char gd_pix[GD_MAX_FRAMES][GD_MAX_PIX];
static unsigned char gd_data[1 << 20];

/* LZW-decodes n bytes of data (min code size mcs) into out (exactly npix
 * pixels expected).  Returns 0 or the number of the failed check. */
static int gd_lzw(const unsigned char *data, long n, int mcs,
                  unsigned char *out, long npix, gd_info *gi)
{
    static int16_t pre[4096];
    static unsigned char suf[4096], stack[4096];
    const int clear = 1 << mcs, eoi = clear + 1;
    int size = mcs + 1, next = eoi + 1, prev = -1;
    long bitpos = 0, nout = 0;
    for (;;) {
        int code = 0, k, sp = 0, c;
        if (bitpos + size > 8 * n)
            return 1;   /* ran out before end-of-information */
        for (k = 0; k < size; k++, bitpos++)
            code |= ((data[bitpos >> 3] >> (bitpos & 7)) & 1) << k;
        if (size > gi->max_bits)
            gi->max_bits = size;
        if (code == clear) {
            size = mcs + 1;
            next = eoi + 1;
            prev = -1;
            gi->clears++;
            continue;
        }
        if (code == eoi)
            break;
        if (code > next || (prev < 0 && code >= clear))
            return 2;
        /* the string of code; code == next (not yet in the table) is the
         * string of prev followed by prev's first pixel */
        c = code == next ? prev : code;
        while (c > eoi) {
            stack[sp++] = suf[c];
            c = pre[c];
        }
        stack[sp++] = (unsigned char)c;   /* c: the first pixel */
        if (nout + sp + (code == next) > npix)
            return 3;
        for (k = sp - 1; k >= 0; k--)
            out[nout++] = stack[k];
        if (code == next)
            out[nout++] = (unsigned char)c;
        if (prev >= 0 && next < 4096) {   /* a full table waits for clear */
            pre[next] = (int16_t)prev;
            suf[next] = (unsigned char)c;
            next++;
            if (next == 1 << size && size < 12)
                size++;
        }
        prev = code;
    }
    return nout == npix ? 0 : 4;
}

/* Decodes file_buf[0..n): header, screen, global table, extensions,
 * frames, trailer.  Returns 0 or the number of the failed check. */
static int gd_decode(long n, gd_info *gi)
{
    const unsigned char *b = file_buf;
    long pos = 13;
    memset(gi, 0, sizeof *gi);
    if (n < 14 || memcmp(b, "GIF89a", 6) != 0)
        return 10;
    gi->w = b[6] | b[7] << 8;
    gi->h = b[8] | b[9] << 8;
    if ((b[10] & 0x80) == 0 || (b[10] & 7) != 7 || pos + 768 > n)
        return 11;   /* the writer promises a 256-entry global table */
    memcpy(gi->pal, b + pos, 768);
    pos += 768;
    while (pos < n) {
        int t = b[pos++];
        if (t == 0x3B)
            return pos == n ? 0 : 12;
        if (t == 0x21 && pos + 1 < n) {
            int label = b[pos++];
            if (label == 0xF9) {
                if (pos + 6 > n || b[pos] != 4 || b[pos + 5] != 0)
                    return 13;
                if (gi->frames < GD_MAX_FRAMES)
                    gi->delay[gi->frames] = b[pos + 2] | b[pos + 3] << 8;
                pos += 6;
            } else if (label == 0xFF) {
                if (pos + 17 > n || b[pos] != 11 ||
                    memcmp(b + pos + 1, "NETSCAPE2.0", 11) != 0 ||
                    b[pos + 12] != 3 || b[pos + 13] != 1 || b[pos + 16] != 0)
                    return 14;
                gi->loop_seen = 1;
                gi->loop_count = b[pos + 14] | b[pos + 15] << 8;
                pos += 17;
            } else {
                return 15;
            }
        } else if (t == 0x2C) {
            long dn = 0;
            int fw, fh, r;
            if (pos + 10 > n)
                return 16;
            fw = b[pos + 4] | b[pos + 5] << 8;
            fh = b[pos + 6] | b[pos + 7] << 8;
            if ((b[pos] | b[pos + 1] | b[pos + 2] | b[pos + 3]) != 0 ||
                fw != gi->w || fh != gi->h || b[pos + 8] != 0 ||
                gi->frames >= GD_MAX_FRAMES || (long)fw * fh > GD_MAX_PIX)
                return 17;
            pos += 9;
            if (b[pos] < 2 || b[pos] > 8)
                return 18;
            r = b[pos++];
            while (pos < n && b[pos] != 0) {   /* sub-blocks */
                int len = b[pos];
                if (pos + 1 + len > n || dn + len > (long)sizeof gd_data)
                    return 19;
                memcpy(gd_data + dn, b + pos + 1, (size_t)len);
                dn += len;
                pos += 1 + len;
            }
            if (pos >= n)
                return 20;
            pos++;   /* block terminator */
            r = gd_lzw(gd_data, dn, r, gd_pix[gi->frames], (long)fw * fh, gi);
            if (r != 0)
                return 20 + r;
            gi->frames++;
        } else {
            return 30;
        }
    }
    return 31;   /* no trailer */
}

static unsigned char gif_src[3][160 * 120];

/* Three 160 x 120 frames through lce_gif and back through the decoder
 * above: pseudo-random bytes (the 4096-entry table fills and is cleared
 * many times, codes grow to 12 bits), one colour (long runs: the string
 * just added is sent at once), and 5-colour stripes. */
static void test_gif_roundtrip(void)
{
    unsigned char pal[768];
    char path[512];
    lce_gif g;
    lce_diag d;
    gd_info gi;
    uint32_t x = 12345;
    long n, i;
    int f;
    for (i = 0; i < 768; i++)
        pal[i] = (unsigned char)(i * 37 + 11);
    for (i = 0; i < 160 * 120; i++) {
        x = x * 1664525u + 1013904223u;
        gif_src[0][i] = (unsigned char)(x >> 24);
        gif_src[1][i] = 7;
        gif_src[2][i] = (unsigned char)(((i % 160) / 9 + (i / 160) / 13) % 5);
    }
    tmp_path(path, sizeof path, "rt.gif");
    remove(path);
    ENSURE(lce_gif_begin(&g, path, 160, 120, pal, 25, &d) == LCE_OK);
    for (f = 0; f < 3; f++)
        ENSURE(lce_gif_frame(&g, gif_src[f], &d) == LCE_OK);
    ENSURE(!file_exists(path));   /* only PATH.tmp until the end */
    ENSURE(lce_gif_finish(path, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(n > 0);
    ENSURE(gd_decode(n, &gi) == 0);
    ENSURE(gi.w == 160 && gi.h == 120 && gi.frames == 3);
    ENSURE(gi.loop_seen && gi.loop_count == 0);
    ENSURE(gi.delay[0] == 25 && gi.delay[2] == 25);
    ENSURE(memcmp(gi.pal, pal, 768) == 0);
    for (f = 0; f < 3; f++)
        ENSURE(memcmp(gd_pix[f], gif_src[f], 160 * 120) == 0);
    ENSURE(gi.max_bits == 12);
    /* ~19200 random bytes of ~9-12 bits each fill the table (3838
     * strings) about 5 times: one clear to start each frame, plus those */
    ENSURE(gi.clears >= 3 + 4);
    /* 19200 equal pixels take ~195 codes (string lengths 1, 2, 3, ...) */
    ENSURE(n < 3 * 160 * 120);
    /* a 1 x 1 image */
    ENSURE(lce_gif_begin(&g, path, 1, 1, pal, 0, &d) == LCE_OK);
    ENSURE(lce_gif_frame(&g, gif_src[0], &d) == LCE_OK);
    ENSURE(lce_gif_finish(path, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(gd_decode(n, &gi) == 0);
    ENSURE(gi.frames == 1 && gd_pix[0][0] == gif_src[0][0]);
    /* a file that was never begun: nothing to end */
    tmp_path(path, sizeof path, "never.gif");
    remove(path);
    ENSURE(lce_gif_finish(path, &d) == LCE_OK);
    ENSURE(!file_exists(path));
    /* bad sizes and an unwritable place */
    ENSURE(lce_gif_begin(&g, path, 0, 5, pal, 0, &d) == LCE_ERR_RANGE);
    ENSURE(lce_gif_begin(&g, path, 70000, 5, pal, 0, &d) == LCE_ERR_RANGE);
    tmp_path(path, sizeof path, "no_such_dir/m.gif");
    ENSURE(lce_gif_begin(&g, path, 4, 4, pal, 0, &d) == LCE_ERR_IO);
    ENSURE(strstr(d.msg, "no_such_dir/m.gif.tmp") != NULL);
}

static lce_run_result mv_res;

/* lce run with movie_frames = 5 on a 48-tet film, quasi-static in
 * increments of 0.5%: movie.gif has 5 frames at strains 0, 0.5, ..., 2%,
 * each of the run's size, with the label of its strain (drawn with the
 * font into the strip above the body) and polariser colours below; at
 * strain 0 the director is along y, so every body pixel is I = 0. */
/* Runs a fire-solver film scene on a 4 x 2 x 1 box (200 x 100 x 50 um)
 * into tmp/TAG_out (dir): the common keys, then extra; lce_run's code. */
static int box_run(lce_scene *sc, const char *tag, const char *extra,
                   char *dir, size_t cap, lce_diag *d)
{
    char text[1200], path[700], name[64];
    if (lce_test_box(&hw_mesh, 4, 2, 1, 200e-6, 100e-6, 50e-6, 0.2) != 0)
        return -1;
    snprintf(name, sizeof name, "%s_box.lcem", tag);
    tmp_path(path, sizeof path, name);
    if (lce_mesh_write(&hw_mesh, path, d) != LCE_OK)
        return -1;
    snprintf(name, sizeof name, "%s_out", tag);
    tmp_path(dir, cap, name);
    snprintf(text, sizeof text,
             "mesh = %s_box.lcem\nload = film\nspeed = 1\nangle_deg = 90\n"
             "solver = fire\nprogress = off\nout = %s\n%s", tag, dir, extra);
    snprintf(name, sizeof name, "%s.scene", tag);
    lce_scene_default(sc);
    if (lce_scene_parse(sc, text, name, lce_test_tmp, d) != LCE_OK ||
        lce_scene_finish(sc, d) != LCE_OK)
        return -1;
    return lce_run(sc, 1, &hw, &hw_mesh, &mv_res, d);
}

static void test_movie_run(void)
{
    static lce_scene sc;
    char path[700], dir[600];
    unsigned char strip[64 * 13];
    lce_diag d;
    gd_info gi;
    long n, p;
    int f, body = 0, bad = 0, rows;
    ENSURE(box_run(&sc, "mv", "strain_end = 0.02\nsample_every = 0.005\n"
                   "qs_strain_step = 0.005\npng_width = 64\n"
                   "movie_frames = 5\n", dir, sizeof dir, &d) == LCE_OK);
    snprintf(path, sizeof path, "%s/movie.gif", dir);
    n = read_file(path);
    ENSURE(n > 0);
    ENSURE(gd_decode(n, &gi) == 0);
    ENSURE(gi.frames == 5 && gi.w == 64);
    ENSURE(gi.delay[0] == 50);   /* 800 / 5 clamped to 50 */
    rows = (LCE_FONT_ROWS + 6) * 1;   /* label strip at png_width < 480 */
    ENSURE(gi.h > rows + 2 * LCE_PNG_MARGIN);
    for (f = 0; f < 5; f++) {
        static const unsigned char ink = LCE_MOVIE_INK;
        char label[48];
        memset(strip, LCE_MOVIE_WHITE, sizeof strip);
        lce_movie_label(label, sizeof label, 0.005 * f);
        lce_font_draw(strip, 64, rows, 1, 3, 3, 1, label, &ink);
        ENSURE(memcmp(gd_pix[f], strip, (size_t)(64 * rows)) == 0);
        for (p = 64L * rows; p < 64L * gi.h; p++)
            if (gd_pix[f][p] != LCE_MOVIE_WHITE &&
                gd_pix[f][p] >= LCE_MOVIE_LEVELS)
                bad++;
    }
    ENSURE(bad == 0);
    for (p = 64L * rows; p < 64L * gi.h; p++)
        if (gd_pix[0][p] != LCE_MOVIE_WHITE) {
            body++;
            if (gd_pix[0][p] != 0)
                bad++;
        }
    ENSURE(bad == 0 && body > 100);
    /* the palette: index k is the polariser colour at I = k / 251 */
    {
        unsigned char c[3];
        lce_polariser_colour_i(100.0 / (LCE_MOVIE_LEVELS - 1), c);
        ENSURE(memcmp(gi.pal + 300, c, 3) == 0);
        ENSURE(memcmp(gi.pal + 3 * LCE_MOVIE_INK, "\0\0\0", 3) == 0);
        ENSURE(memcmp(gi.pal + 3 * 255, "\377\377\377", 3) == 0);
    }
    snprintf(path, sizeof path, "%s/movie.gif.tmp", dir);
    ENSURE(!file_exists(path));
    /* frames over the image buffer: 2048 x (~1000 + 8 + 26 label rows)
     * of this 2:1 body (stretched 2%) is 2.12 M pixels > 2 M; refused
     * before any frame */
    {
        static lce_movie mv;
        snprintf(path, sizeof path, "%s/big.gif", dir);
        ENSURE(lce_movie_begin(&mv, path, &hw, 5, 0.02, 2048, &d) ==
               LCE_ERR_CAPACITY);
        ENSURE(strstr(d.msg, "big.gif: movie frames of 2048 x ") != NULL);
        ENSURE(strstr(d.msg, " pixels "
                             "exceed LCE_MAX_IMAGE_PIXELS") != NULL);
        ENSURE(strstr(d.msg, "lower png_width") != NULL);
        snprintf(path, sizeof path, "%s/big.gif.tmp", dir);
        ENSURE(!file_exists(path));
    }
}

/* The writers on a world built by lce_world_init (the physics), under a
 * homogeneous deformation F = Rz(30 deg) diag(1.1, 1, 1): the polar
 * rotation is Rz(30 deg), so the initial director y turns to
 * (-sin 30, cos 30, 0), phi = 120 deg, I = sin^2(240 deg) = 3/4, and every
 * tet has det F = 1.1 and E_xx = (1.1^2 - 1) / 2 = 0.105. */
static void test_writers_real_world(void)
{
    const double c = cos(3.14159265358979323846 / 6), s = 0.5;
    lce_params p;
    lce_diag d;
    char path[512], line[256];
    unsigned char want[3];
    long n, pos;
    int32_t i, t;
    int w = 0, h = 0;
    build_hand_world();
    ENSURE(lce_mesh_build_adjacency(&hw_mesh, &d) == LCE_OK);
    lce_params_default(&p);
    p.angle_deg = 90;
    p.S = 1;
    if (lce_world_init(&hw, &hw_mesh, &p, &d) != LCE_OK) {
        fprintf(stderr, "lce_world_init: %s\n", d.msg);
        ENSURE(0);
    }
    for (i = 0; i < hw.n_nodes; i++) {
        double X = 1.1 * hw_mesh.x[i], Y = hw_mesh.y[i];
        hw.x[i] = (lce_coord)(c * X - s * Y);
        hw.y[i] = (lce_coord)(s * X + c * Y);
        hw.z[i] = (lce_coord)hw_mesh.z[i];
    }
    tmp_path(path, sizeof path, "real.vtk");
    ENSURE(lce_vtk_write(path, &hw, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(n > 0);
    /* Walk to CELL_DATA: header 4 lines, points, cells, types. */
    pos = 0;
    for (i = 0; i < 5; i++) {
        pos = vtk_line(n, pos, "", line, sizeof line);
        ENSURE(pos > 0);
    }
    pos += 24 * 8 + 1;
    pos = vtk_line(n, pos, "CELLS 6 30", line, sizeof line);
    ENSURE(pos > 0);
    pos += 20 * 6 + 1;
    pos = vtk_line(n, pos, "CELL_TYPES 6", line, sizeof line);
    ENSURE(pos > 0);
    pos += 4 * 6 + 1;
    pos = vtk_line(n, pos, "CELL_DATA 6", line, sizeof line);
    ENSURE(pos > 0);
    pos = vtk_line(n, pos, "VECTORS director double", line, sizeof line);
    ENSURE(pos > 0);
    for (t = 0; t < 6; t++) {
        /* n is defined up to sign */
        double sg = be_f64(file_buf + pos + 24 * t + 8) < 0 ? -1 : 1;
        /* float: the stored director is rounded to 6e-8 */
        ENSURE_NEAR(sg * be_f64(file_buf + pos + 24 * t), -s, PREC(1e-9, 1e-6));
        ENSURE_NEAR(sg * be_f64(file_buf + pos + 24 * t + 8), c, PREC(1e-9, 1e-6));
        ENSURE_NEAR(be_f64(file_buf + pos + 24 * t + 16), 0, PREC(1e-9, 1e-6));
    }
    pos += 24 * 6 + 1;
    pos = vtk_line(n, pos, "TENSORS Q double", line, sizeof line);
    ENSURE(pos > 0);
    for (t = 0; t < 6; t++) {
        /* Q = S/2 (3 n n - I): Q_xx = (3 s^2 - 1) / 2, Q_xy = -3 s c / 2,
         * Q_zz = -1/2. */
        const unsigned char *q = file_buf + pos + 72 * t;
        ENSURE_NEAR(be_f64(q), (3 * s * s - 1) / 2, PREC(1e-9, 1e-6));
        ENSURE_NEAR(be_f64(q + 8), -1.5 * s * c, PREC(1e-9, 1e-6));
        ENSURE_NEAR(be_f64(q + 64), -0.5, PREC(1e-9, 1e-6));
    }
    pos += 72 * 6 + 1;
    pos = vtk_line(n, pos, "TENSORS strain_E double", line, sizeof line);
    ENSURE(pos > 0);
    for (t = 0; t < 6; t++) {
        const unsigned char *e = file_buf + pos + 72 * t;
        ENSURE_NEAR(be_f64(e), 0.105, 1e-9);
        ENSURE_NEAR(be_f64(e + 8), 0, 1e-9);
        ENSURE_NEAR(be_f64(e + 32), 0, 1e-9);
    }
    pos += 72 * 6 + 1;
    pos = vtk_line(n, pos, "TENSORS stress double", line, sizeof line);
    ENSURE(pos > 0);
    pos += 72 * 6 + 1;
    pos = vtk_line(n, pos, "SCALARS detF double 1", line, sizeof line);
    ENSURE(pos > 0);
    pos = vtk_line(n, pos, "LOOKUP_TABLE default", line, sizeof line);
    ENSURE(pos > 0);
    for (t = 0; t < 6; t++)
        ENSURE_NEAR(be_f64(file_buf + pos + 8 * t), 1.1, 1e-9);
    /* The polariser image: the body's centre has colour I = 3/4. */
    tmp_path(path, sizeof path, "real.png");
    ENSURE(lce_png_write_polariser(path, &hw, 120, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(png_decode(n, &w, &h) == 0);
    ENSURE(w == 120);
    /* Blue + 3/4 (red - blue) = (167.5, 45, 80): the red channel is a
     * rounding tie, so allow one level either way. */
    memcpy(want, png_img + 3 * ((h / 2) * w + w / 2), 3);
    ENSURE_NEAR(want[0], 167.5, 0.5);
    ENSURE(want[1] == 45 && want[2] == 80);
    ENSURE(memcmp(png_img, "\377\377\377", 3) == 0);   /* a white corner */
}

/* Offset of the first occurrence of key in file_buf[from..n), or -1
 * (binary-safe; memmem is not C99). */
static long find_bytes(long n, long from, const char *key)
{
    size_t kl = strlen(key);
    long i;
    for (i = from; i + (long)kl <= n; i++)
        if (memcmp(file_buf + i, key, kl) == 0)
            return i;
    return -1;
}

/* A committed gmsh mesh through lce_world_init, undeformed: the VTK file
 * has exactly the size its layout implies, det F = 1 and zero stress in
 * every tet (Q = Q0); the polariser image of a film with its director
 * along y is all blue inside the body's 200 x 100 um outline. */
static void test_writers_committed_mesh(void)
{
    lce_params p;
    lce_diag d;
    lce_view v;
    char path[512];
    long n, pos, want, title;
    int32_t t, N, T;
    int w = 0, h = 0, i, j, blue = 0, other = 0;
    if (lce_mesh_read(&hw_mesh, "meshes/box_small.lcem", &d) != LCE_OK) {
        fprintf(stderr, "%s\n", d.msg);
        ENSURE(0);
    }
    lce_params_default(&p);
    p.angle_deg = 90;
    ENSURE(lce_world_init(&hw, &hw_mesh, &p, &d) == LCE_OK);
    N = hw.n_nodes;
    T = hw.n_tets;
    ENSURE(T > 50);
    tmp_path(path, sizeof path, "box_small.vtk");
    ENSURE(lce_vtk_write(path, &hw, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(n > 0 && n < (long)sizeof file_buf - 1);
    pos = find_bytes(n, 0, "\nBINARY\n");
    title = pos - 27 + 1;   /* the title line, with its newline */
    ENSURE(pos > 27);
    {
        char head[160];
        sprintf(head, "POINTS %ld double\n", (long)N);
        want = 27 + title + 7 + 26 + (long)strlen(head) + 24L * N + 1;
        sprintf(head, "CELLS %ld %ld\n", (long)T, 5L * T);
        want += (long)strlen(head) + 20L * T + 1;
        sprintf(head, "CELL_TYPES %ld\nCELL_DATA %ld\n", (long)T, (long)T);
        want += (long)strlen(head) + 4L * T + 1;
        want += 24 + 24L * T + 1 + 17 + 72L * T + 1 + 24 + 72L * T + 1
                + 22 + 72L * T + 1 + 43 + 8L * T + 1
                /* F, principal_stretch */
                + 17 + 72L * T + 1 + 56 + 24L * T + 1;
        sprintf(head, "POINT_DATA %ld\n", (long)N);
        want += (long)strlen(head) + 28 + 24L * N + 1 + 24 + 24L * N + 1;
    }
    ENSURE(n == want);
    pos = find_bytes(n, 0, "TENSORS stress double\n");
    ENSURE(pos > 0);
    pos += 22;
    /* Pa; float: Dm^-1 rounded to float leaves F = I to ~6e-8 at rest, B
     * times that is ~2 Pa (of B = 2.8e7) */
    for (t = 0; t < 9 * T; t++)
        ENSURE_NEAR(be_f64(file_buf + pos + 8 * t), 0, PREC(1e-6, 10.0));
    pos = find_bytes(n, pos, "LOOKUP_TABLE default\n");
    ENSURE(pos > 0);
    pos += 21;
    for (t = 0; t < T; t++)   /* det F; float: F = I to ~6e-8 (above) */
        ENSURE_NEAR(be_f64(file_buf + pos + 8 * t), 1, PREC(1e-12, 1e-6));
    /* Polariser image. */
    ENSURE(lce_png_view_fit(&hw, 400, &v, &d) == LCE_OK);
    ENSURE_NEAR(v.px_per_m, 392 / 200e-6, 1e-3 * 392 / 200e-6);
    tmp_path(path, sizeof path, "box_small.png");
    ENSURE(lce_png_write_polariser(path, &hw, 400, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(png_decode(n, &w, &h) == 0);
    ENSURE(w == 400 && h == v.h);
    for (j = 0; j < h; j++)
        for (i = 0; i < w; i++) {
            const unsigned char *q = png_img + 3 * (j * w + i);
            if (q[0] == 40 && q[1] == 60 && q[2] == 200)
                blue++;
            else if (!(q[0] == 255 && q[1] == 255 && q[2] == 255))
                other++;
        }
    ENSURE(other == 0);
    /* 392 x 196 px of body, give or take the outline's pixels. */
    ENSURE(abs(blue - 392 * 196) <= 2 * (392 + 196));
}

/* --- VTK XML frames and the ParaView collection (vtk_every) --- */

/* Decodes the base64 text b[0..n) into out (cap bytes); returns the byte
 * count or -1 (an independent decoder: RFC 4648, '=' padding). */
static long b64_decode(const char *b, long n, unsigned char *out, long cap)
{
    long i, o = 0;
    unsigned v = 0;
    int bits = 0;
    for (i = 0; i < n && b[i] != '='; i++) {
        const char c = b[i];
        int x = c >= 'A' && c <= 'Z'   ? c - 'A'
                : c >= 'a' && c <= 'z' ? c - 'a' + 26
                : c >= '0' && c <= '9' ? c - '0' + 52
                : c == '+'             ? 62
                : c == '/'             ? 63
                                       : -1;
        if (x < 0)
            return -1;
        v = (v << 6) | (unsigned)x;
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            if (o >= cap)
                return -1;
            out[o++] = (unsigned char)(v >> bits);
            v &= (1u << bits) - 1;
        }
    }
    return o;
}

static unsigned char vtu_raw[1 << 16];

/* Finds the binary DataArray NAME in file_buf[0..n) and decodes it into
 * vtu_raw; checks its NumberOfComponents and that the UInt32 byte count
 * in front equals the bytes that follow.  Returns the value bytes, or -1. */
static long vtu_array(long n, const char *name, int ncomp)
{
    char key[96];
    long p, e, got;
    uint32_t count;
    snprintf(key, sizeof key, "Name=\"%s\" NumberOfComponents=\"%d\" "
             "format=\"binary\">", name, ncomp);
    p = find_bytes(n, 0, key);
    if (p < 0)
        return -1;
    p += (long)strlen(key);
    for (e = p; e < n && file_buf[e] != '<'; e++)
        ;
    got = b64_decode((const char *)file_buf + p, e - p, vtu_raw,
                     (long)sizeof vtu_raw);
    if (got < 4)
        return -1;
    count = (uint32_t)vtu_raw[0] | (uint32_t)vtu_raw[1] << 8 |
            (uint32_t)vtu_raw[2] << 16 | (uint32_t)vtu_raw[3] << 24;
    if ((long)count != got - 4)
        return -1;
    memmove(vtu_raw, vtu_raw + 4, (size_t)count);
    return got - 4;
}

static double le_f64(const unsigned char *b)
{
    uint64_t u = 0;
    double v;
    int k;
    for (k = 7; k >= 0; k--)
        u = u << 8 | b[k];
    memcpy(&v, &u, 8);
    return v;
}

/* A homogeneous deformation x = F X, F = [[1.1, 0.2, 0], [0, 0.9, 0],
 * [0, 0, 1.05]], of a world built by lce_world_init: the .vtu frame holds
 * F in every tet and the principal stretches, the square roots of the
 * eigenvalues of C = F^T F, computed here by hand: z is a principal
 * direction (1.05), the xy block C2 = [[1.21, 0.22], [0.22, 0.85]] has
 * eigenvalues 1.03 +- sqrt(0.18^2 + 0.22^2).  Also the points, cells and
 * the legacy file's F. */
static void test_vtu_homogeneous_F(void)
{
    static const double F[9] = {1.1, 0.2, 0, 0, 0.9, 0, 0, 0, 1.05};
    const double r = sqrt(0.18 * 0.18 + 0.22 * 0.22);
    const double want_s[3] = {sqrt(1.03 + r), 1.05, sqrt(1.03 - r)};
    lce_params p;
    lce_diag d;
    char path[512];
    long n, got, q;
    int32_t i, t;
    int k;
    build_hand_world();
    ENSURE(lce_mesh_build_adjacency(&hw_mesh, &d) == LCE_OK);
    lce_params_default(&p);
    ENSURE(lce_world_init(&hw, &hw_mesh, &p, &d) == LCE_OK);
    for (i = 0; i < hw.n_nodes; i++) {
        const double X[3] = {hw_mesh.x[i], hw_mesh.y[i], hw_mesh.z[i]};
        hw.x[i] = (lce_coord)(F[0] * X[0] + F[1] * X[1] + F[2] * X[2]);
        hw.y[i] = (lce_coord)(F[3] * X[0] + F[4] * X[1] + F[5] * X[2]);
        hw.z[i] = (lce_coord)(F[6] * X[0] + F[7] * X[1] + F[8] * X[2]);
    }
    ENSURE(want_s[0] > 1.05 && want_s[2] < 1.0);   /* sorted descending */
    tmp_path(path, sizeof path, "homog.vtu");
    ENSURE(lce_vtu_write(path, &hw, 0.125, &d) == LCE_OK);
    n = read_file(path);
    ENSURE(n > 0 && n < (long)sizeof file_buf - 1);
    ENSURE(strncmp((const char *)file_buf, "<?xml version=\"1.0\"?>\n", 22)
           == 0);
    ENSURE(find_bytes(n, 0, "<VTKFile type=\"UnstructuredGrid\" "
                            "version=\"0.1\" byte_order=\"LittleEndian\">")
           > 0);
    ENSURE(find_bytes(n, 0, "<Piece NumberOfPoints=\"8\" "
                            "NumberOfCells=\"6\">") > 0);
    ENSURE(find_bytes(n, 0, "Name=\"strain\" NumberOfTuples=\"1\" "
                            "format=\"ascii\">0.125<") > 0);
    got = vtu_array(n, "F", 9);
    ENSURE(got == 6 * 9 * 8);
    for (t = 0; t < 6; t++)
        for (k = 0; k < 9; k++)
            ENSURE_NEAR(le_f64(vtu_raw + 8 * (9 * t + k)), F[k],
                        PREC(1e-12, 1e-6));
    got = vtu_array(n, "principal_stretch", 3);
    ENSURE(got == 6 * 3 * 8);
    for (t = 0; t < 6; t++)
        for (k = 0; k < 3; k++)
            ENSURE_NEAR(le_f64(vtu_raw + 8 * (3 * t + k)), want_s[k],
                        PREC(1e-12, 1e-6));
    got = vtu_array(n, "detF", 1);
    ENSURE(got == 6 * 8);
    for (t = 0; t < 6; t++)
        ENSURE_NEAR(le_f64(vtu_raw + 8 * t), 1.1 * 0.9 * 1.05,
                    PREC(1e-12, 1e-6));
    got = vtu_array(n, "Points", 3);
    ENSURE(got == 8 * 3 * 8);
    for (i = 0; i < 8; i++)
        ENSURE(le_f64(vtu_raw + 24 * i + 8) == (double)hw.y[i]);
    got = vtu_array(n, "connectivity", 1);
    ENSURE(got == 6 * 4 * 4);
    for (t = 0, q = 0; t < 6; t++)
        for (k = 0; k < 4; k++, q += 4)
            ENSURE((int32_t)(vtu_raw[q] | vtu_raw[q + 1] << 8 |
                             vtu_raw[q + 2] << 16) == hw_mesh.tet[t][k]);
    got = vtu_array(n, "offsets", 1);
    ENSURE(got == 6 * 4 && vtu_raw[20] == 24);
    got = vtu_array(n, "types", 1);
    ENSURE(got == 6 && vtu_raw[0] == 10 && vtu_raw[5] == 10);
    ENSURE(vtu_array(n, "displacement", 3) == 8 * 3 * 8);
    ENSURE(vtu_array(n, "velocity", 3) == 8 * 3 * 8);
    /* the legacy file carries the same F */
    tmp_path(path, sizeof path, "homog.vtk");
    ENSURE(lce_vtk_write(path, &hw, &d) == LCE_OK);
    n = read_file(path);
    q = find_bytes(n, 0, "TENSORS F double\n");
    ENSURE(q > 0);
    q += 17;
    for (k = 0; k < 9; k++)
        ENSURE_NEAR(be_f64(file_buf + q + 8 * (9 * 5 + k)), F[k],
                    PREC(1e-12, 1e-6));
    /* bad path: a clear error, nothing left */
    tmp_path(path, sizeof path, "no_such_dir/f.vtu");
    ENSURE(lce_vtu_write(path, &hw, 0, &d) == LCE_ERR_IO);
    ENSURE(strstr(d.msg, "no_such_dir/f.vtu") != NULL);
}

/* A run with vtk_every: frames.pvd is a VTKFile of type Collection whose
 * DataSets list exactly the frames written (frame_0000.vtu ...), in order,
 * with increasing timesteps k * vtk_every, each frame's FieldData strain
 * within half an increment of its timestep. */
static void test_pvd_frames_run(void)
{
    static lce_scene sc;
    static char pvd[8192];
    char path[700], dir[600], want[64];
    lce_diag d;
    long n;
    int k, frames = 0;
    const char *c;
    double last = -1;
    ENSURE(box_run(&sc, "pvd", "strain_end = 0.021\nsample_every = 0.003\n"
                   "qs_strain_step = 0.0015\nvtk_every = 0.006\n", dir,
                   sizeof dir, &d) == LCE_OK);
    snprintf(path, sizeof path, "%s/frames.pvd", dir);
    n = read_file(path);
    ENSURE(n > 0 && n < (long)sizeof pvd);
    memcpy(pvd, file_buf, (size_t)n + 1);
    ENSURE(strstr(pvd, "<VTKFile type=\"Collection\" version=\"0.1\"") !=
           NULL);
    ENSURE(strstr(pvd, "</Collection>\n</VTKFile>\n") != NULL);
    for (c = strstr(pvd, "<DataSet "); c != NULL;
         c = strstr(c + 1, "<DataSet ")) {
        const char *ts = strstr(c, "timestep=\""), *fl = strstr(c, "file=\"");
        const char *end = strchr(c, '>');
        char *stop;
        double step, strain;
        long m;
        ENSURE(ts != NULL && fl != NULL && end != NULL && ts < end &&
               fl < end);
        step = strtod(ts + 10, &stop);
        ENSURE(*stop == '"');
        ENSURE(step > last);   /* increasing */
        ENSURE_NEAR(step, 0.006 * frames, 1e-12);
        last = step;
        lce_vtu_frame_name(want, sizeof want, frames);
        ENSURE(strncmp(fl + 6, want, strlen(want)) == 0 &&
               fl[6 + strlen(want)] == '"');
        snprintf(path, sizeof path, "%s/%s", dir, want);
        m = read_file(path);
        ENSURE(m > 0);
        {
            static const char key[] = "Name=\"strain\" NumberOfTuples=\"1\" "
                                      "format=\"ascii\">";
            long at = find_bytes(m, 0, key);
            ENSURE(at > 0);
            strain = strtod((const char *)file_buf + at + strlen(key), &stop);
            ENSURE(*stop == '<');
            ENSURE_NEAR(strain, step, 0.5 * 0.0015 + 1e-12);
        }
        frames++;
    }
    /* 0, 0.006, 0.012, 0.018 <= strain_end 0.021; no frame 4 on disk */
    ENSURE(frames == 4);
    lce_vtu_frame_name(want, sizeof want, 4);
    snprintf(path, sizeof path, "%s/%s", dir, want);
    ENSURE(!file_exists(path));
    for (k = 0; k < 5; k++) {
        lce_vtu_frame_name(want, sizeof want, k);
        snprintf(path, sizeof path, "%s/%s.tmp", dir, want);
        ENSURE(!file_exists(path));
    }
    snprintf(path, sizeof path, "%s/frames.pvd.tmp", dir);
    ENSURE(!file_exists(path));
    /* too many frames: refused before the mesh is read */
    sc.vtk_every = 1e-6;
    ENSURE(lce_run(&sc, 1, &hw, &hw_mesh, &mv_res, &d) == LCE_ERR_CAPACITY);
    ENSURE(strstr(d.msg, "vtk_every 1e-06 with strain_end 0.021 makes more "
                         "than 10000 frames") != NULL);
}

const lce_test_case lce_suite_output[] = {
    {"csv_roundtrip", test_csv_roundtrip},
    {"csv_abort_and_bad_path", test_csv_abort_and_bad_path},
    {"nice_axis", test_nice_axis},
    {"svg_structure_and_mapping", test_svg_structure_and_mapping},
    {"svg_thinning_and_errors", test_svg_thinning_and_errors},
    {"svg_legend_clear", test_svg_legend_clear},
    {"png_rgb_roundtrip", test_png_rgb_roundtrip},
    {"png_errors", test_png_errors},
    {"figure_layout", test_figure_layout},
    {"figure_subsampled", test_figure_subsampled},
    {"figure_reader_errors", test_figure_reader_errors},
    {"polariser_colours", test_polariser_colours},
    {"render_known_director_field", test_render_known_director_field},
    {"vtk_hand_world", test_vtk_hand_world},
    {"polariser_png_hand_world", test_polariser_png_hand_world},
    {"rotation_angle_and_colour", test_rotation_angle_and_colour},
    {"rotation_png_two_senses", test_rotation_png_two_senses},
    {"gif_roundtrip", test_gif_roundtrip},
    {"movie_run", test_movie_run},
    {"writers_real_world", test_writers_real_world},
    {"vtu_homogeneous_F", test_vtu_homogeneous_F},
    {"pvd_frames_run", test_pvd_frames_run},
    {"writers_committed_mesh", test_writers_committed_mesh},
    {NULL, NULL}};
