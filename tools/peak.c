/*
 * peak.c -- this machine's ceilings for the roofline of `make bench`
 * (tools/BENCH.md "Roofline"), measured on one core:
 *
 *   peak_gflops_double / _float   fused multiply-adds on independent
 *                                 registers (2 flops each), as many as the
 *                                 floating-point pipes take
 *   fma_chain_ns                  one dependent multiply-add (its latency;
 *                                 with a 4-cycle FMA, as on AMD Zen 4/5 and
 *                                 Intel since Skylake, the clock follows)
 *   triad_{l2,l3,dram}_gb_s       a[i] = b[i] + s c[i] (STREAM's triad,
 *                                 24 bytes per i, write-allocate not
 *                                 counted) on 3 x 64 KiB, 3 x 4 MiB and
 *                                 3 x 64 MiB
 *   gather_ns                     one element of y[i] = x[idx[i]], x in L1
 *                                 (what an element loop's node reads cost
 *                                 when they hit cache)
 *   scatter_add_ns                one element of x[idx[i]] += y[i], scalar
 *                                 (its force adds)
 *
 *   lce_peak [SECONDS]     (per measurement, in (0, 60], default 0.3;
 *                          best of 5)
 *
 * C99, libc and libm, static arrays (no malloc), shaped so that gcc with
 * make FAST=1's flags (-O3 -march=native -ffp-contract=fast -fopenmp-simd)
 * vectorises each loop, the way the element loop is vectorised; `make
 * bench` builds it that way.  In another build the numbers are that
 * build's ceilings, not the machine's.  Timing is processor time
 * (clock()), so run it pinned to one idle core (taskset -c 0).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PRAGMA(x) _Pragma(#x)
#if defined(LCE_OMP_SIMD)
#define LANES_PLAIN PRAGMA(omp simd)
#else
#define LANES_PLAIN
#endif

/* FMA throughput: CHAINS independent chains v = v a + b, each a whole
 * vector register (a < 1, so each lane converges to b / (1 - a) and
 * nothing overflows or goes subnormal).  12 chains keep two pipes of a
 * 4-cycle FMA busy (8 needed) and, with a and b, fit in the 16 registers
 * of AVX2.  gcc and clang: their vector extension, as wide as the build's
 * widest register (a loop over 12 x W lanes would keep the chains in
 * memory, not registers); other compilers: 12 scalar chains. */
#define CHAINS 12
#if defined(__GNUC__)
#if defined(__AVX512F__)
#define VBYTES 64
#elif defined(__AVX__)
#define VBYTES 32
#else
#define VBYTES 16
#endif
typedef double vdouble __attribute__((vector_size(VBYTES)));
typedef float vfloat __attribute__((vector_size(VBYTES)));
#else
#define VBYTES 8
typedef double vdouble;
typedef double vfloat; /* no vectors: the float rate is the double one */
#endif
#define WD (VBYTES / (int)sizeof(double))
#define WF (VBYTES / (int)sizeof(float) > 1 ? VBYTES / (int)sizeof(float) : 1)
static vdouble acc_d[CHAINS];
static vfloat acc_f[CHAINS];

#define FMA_CHAINS(T, acc, a, b)                                            \
    do {                                                                    \
        T v0 = acc[0], v1 = acc[1], v2 = acc[2], v3 = acc[3], v4 = acc[4],  \
          v5 = acc[5], v6 = acc[6], v7 = acc[7], v8 = acc[8], v9 = acc[9],  \
          v10 = acc[10], v11 = acc[11];                                     \
        for (it = 0; it < iters; it++) {                                    \
            v0 = v0 * a + b; v1 = v1 * a + b; v2 = v2 * a + b;              \
            v3 = v3 * a + b; v4 = v4 * a + b; v5 = v5 * a + b;              \
            v6 = v6 * a + b; v7 = v7 * a + b; v8 = v8 * a + b;              \
            v9 = v9 * a + b; v10 = v10 * a + b; v11 = v11 * a + b;          \
        }                                                                   \
        acc[0] = v0; acc[1] = v1; acc[2] = v2; acc[3] = v3; acc[4] = v4;    \
        acc[5] = v5; acc[6] = v6; acc[7] = v7; acc[8] = v8; acc[9] = v9;    \
        acc[10] = v10; acc[11] = v11;                                       \
    } while (0)

static double fma_double(long iters)
{
    const vdouble a = acc_d[0] * 0 + 0.9999999, b = acc_d[0] * 0 + 1e-7;
    long it;
    FMA_CHAINS(vdouble, acc_d, a, b);
    return (double)((const double *)acc_d)[0];
}

static double fma_float(long iters)
{
    const vfloat a = acc_f[0] * 0 + 0.9999f, b = acc_f[0] * 0 + 1e-4f;
    long it;
    FMA_CHAINS(vfloat, acc_f, a, b);
    return (double)((const float *)acc_f)[0];
}

/* One dependent chain: the latency of a multiply-add (fma() where the
 * processor has the instruction and the compiler says so, __FP_FAST_FMA;
 * otherwise a multiply and an add, and no clock estimate). */
static double fma_chain(long iters)
{
    double v = ((const double *)acc_d)[1];
    const double a = 0.9999999, b = 1e-7;
    long it;
    for (it = 0; it < iters; it++)
#if defined(__FP_FAST_FMA)
        v = fma(v, a, b);
#else
        v = v * a + b;
#endif
    return v;
}

/* Triad on the first n elements of three 64 MiB arrays. */
#define NBIG (8L * 1024 * 1024)
static double ta[NBIG], tb[NBIG], tc[NBIG];

static double triad(long n, long reps)
{
    const double s = 0.5;
    long r, i;
    for (r = 0; r < reps; r++) {
        LANES_PLAIN
        for (i = 0; i < n; i++)
            ta[i] = tb[i] + s * tc[i];
        tb[r % n] += 1e-300; /* the next rep depends on this one */
    }
    return ta[n / 2];
}

/* Gathers: y[i] = x[idx[i]], x (4096 doubles, 32 KiB) in L1, 32-bit
 * indices read from and y written to 64 and 128 KiB tables in L2 (a gather
 * instruction per vector under make FAST=1 on AVX2 or AVX-512; a store,
 * not a sum, so that no chain of adds through memory sets the pace). */
#define GX 4096
#define GN 16384
static double gx[GX], gy[GN];
static int gidx[GN];

static double gather(long reps)
{
    long r;
    int i;
    for (r = 0; r < reps; r++) {
        LANES_PLAIN
        for (i = 0; i < GN; i++)
            gy[i] = gx[gidx[i]];
        gx[r & (GX - 1)] += gy[(r * 7) & (GN - 1)] * 1e-300;
    }
    return gy[GN / 2];
}

/* Scatter-adds: x[idx[i]] += y[i], one scalar read-modify-write per
 * element (what the element loop's 12 force adds per tet are; a vector
 * loop cannot do it without conflict detection, and gcc leaves it scalar). */
static double scatter(long reps)
{
    long r;
    int i;
    for (r = 0; r < reps; r++)
        for (i = 0; i < GN; i++)
            gx[gidx[i]] += gy[i];
    return gx[GX / 2];
}

static double seconds(clock_t c0)
{
    return (double)(clock() - c0) / CLOCKS_PER_SEC;
}

/* Best rate of 5 runs of KIND with a repeat count sized to ~target s. */
enum { K_FMA_D, K_FMA_F, K_CHAIN, K_TRIAD, K_GATHER, K_SCATTER };
static double sink;

static double run(int kind, long n, double target)
{
    long reps = 1;
    double best = 0.0, t = 0.0, work = 0.0;
    int k;
    /* grow the repeat count until one run takes a tenth of the target */
    for (;;) {
        clock_t c0 = clock();
        switch (kind) {
        case K_FMA_D: sink += fma_double(reps); break;
        case K_FMA_F: sink += fma_float(reps); break;
        case K_CHAIN: sink += fma_chain(reps); break;
        case K_TRIAD: sink += triad(n, reps); break;
        case K_GATHER: sink += gather(reps); break;
        default: sink += scatter(reps); break;
        }
        t = seconds(c0);
        if (t > target / 10 || reps > (1L << 40))
            break;
        reps *= 2;
    }
    reps = (long)((double)reps * target / (t > 0 ? t : 1e-6));
    if (reps < 1)
        reps = 1;
    for (k = 0; k < 5; k++) {
        clock_t c0 = clock();
        switch (kind) {
        case K_FMA_D: sink += fma_double(reps); work = 2.0 * CHAINS * WD; break;
        case K_FMA_F: sink += fma_float(reps); work = 2.0 * CHAINS * WF; break;
        case K_CHAIN: sink += fma_chain(reps); work = 1.0; break;
        case K_TRIAD: sink += triad(n, reps); work = 24.0 * (double)n; break;
        case K_GATHER: sink += gather(reps); work = (double)GN; break;
        default: sink += scatter(reps); work = (double)GN; break;
        }
        t = seconds(c0);
        if (t > 0 && work * (double)reps / t > best)
            best = work * (double)reps / t;
    }
    return best; /* per second: flops, chain steps, bytes or elements */
}

int main(int argc, char **argv)
{
    double target = 0.3, fd, ff, ch;
    long i;
    unsigned u = 12345u;
    if (argc == 2 && (strcmp(argv[1], "-h") == 0 ||
                      strcmp(argv[1], "--help") == 0)) {
        printf("usage: lce_peak [SECONDS per measurement, in (0, 60]; "
               "default 0.3]\n");
        return 0;
    }
    if (argc == 2) {
        char *end;
        target = strtod(argv[1], &end);
        if (end == argv[1] || *end != '\0' || !(target > 0.0 && target <= 60.0)) {
            fprintf(stderr, "lce_peak: '%.40s' is not a number of seconds in "
                    "(0, 60] (usage: lce_peak [SECONDS])\n", argv[1]);
            return 2;
        }
    }
    if (argc > 2) {
        fprintf(stderr, "lce_peak: one argument at most (usage: lce_peak "
                "[SECONDS])\n");
        return 2;
    }
    for (i = 0; i < CHAINS * WD; i++)
        ((double *)acc_d)[i] = 1e-3 * (double)i;
    for (i = 0; i < CHAINS * WF; i++)
        ((float *)acc_f)[i] = 1e-3f * (float)i;
    for (i = 0; i < NBIG; i++) {
        ta[i] = 0.0;
        tb[i] = 1.0;
        tc[i] = 2.0;
    }
    for (i = 0; i < GX; i++)
        gx[i] = 1.0 / (double)(i + 1);
    for (i = 0; i < GN; i++) { /* a fixed pseudo-random order (LCG) */
        u = u * 1664525u + 1013904223u;
        gidx[i] = (int)(u >> 20) & (GX - 1);
    }
    fd = run(K_FMA_D, 0, target);
    ff = run(K_FMA_F, 0, target);
    ch = run(K_CHAIN, 0, target);
    printf("peak_gflops_double: %.1f\n", fd / 1e9);
    printf("peak_gflops_float: %.1f\n", ff / 1e9);
#if defined(__FP_FAST_FMA)
    printf("fma_chain_ns: %.3f (clock %.2f GHz if an FMA takes 4 cycles)\n",
           1e9 / ch, 4.0 * ch / 1e9);
#else
    printf("fma_chain_ns: %.3f (a multiply and an add: no FMA in this "
           "build)\n", 1e9 / ch);
#endif
    printf("triad_l2_gb_s: %.1f\n", run(K_TRIAD, 64L * 1024 / 8, target) / 1e9);
    printf("triad_l3_gb_s: %.1f\n",
           run(K_TRIAD, 4L * 1024 * 1024 / 8, target) / 1e9);
    printf("triad_dram_gb_s: %.1f\n", run(K_TRIAD, NBIG, target) / 1e9);
    printf("gather_ns: %.3f (per element, table in L1)\n",
           1e9 / run(K_GATHER, 0, target));
    printf("scatter_add_ns: %.3f (per element, table in L1)\n",
           1e9 / run(K_SCATTER, 0, target));
    if (sink == 12345.678) /* keeps the results live */
        printf("%g\n", sink);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "lce_peak: standard output: write failed\n");
        return 3;
    }
    return 0;
}
