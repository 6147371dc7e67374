/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* moments.c: the DLT's normal matrix from running sums (pass 2). */
#include "dlt.h"
#include "chunk.h"

/* Monomial index of h_i h_j, h = (X, Y, Z, 1). */
static const unsigned char mono_of[4][4] = {
    {4, 5, 6, 1}, {5, 7, 8, 2}, {6, 8, 9, 3}, {1, 2, 3, 0}};

void dltcal__moments_zero(dltcal__moments *m)
{
    for (int w = 0; w < 4; w++)
        for (int k = 0; k < 10; k++)
            m->s[w][k] = 0;
}

int dltcal__moments_finite(const dltcal__moments *m)
{
    /* x * 0 is 0 for finite x, NaN for NaN or Inf: a test each, no chain
     * of 40 dependent additions (whose latency a call at n = 6 felt). */
    int ok = 1;
    for (int w = 0; w < 4; w++)
        for (int k = 0; k < 10; k++)
            ok &= m->s[w][k] * 0 == 0;
    return ok;
}

/* Points ahead of the chunk being summed whose lines are asked for (x86-64:
 * the hardware's prefetcher alone left the pass waiting for memory). With
 * make bench's huge-n table at 10^7 points (alternating builds), 4 to 16
 * chunks ahead were alike, 32 and more slower. */
#define MOMENTS_AHEAD (8 * DLTCAL__CHUNK)

#if DLTCAL__MLANES == 8
/* The pass, the lanes all at once or (by4) 4 at a time; with box (may be
 * NULL: a constant where it is called, as by4) the box of the points in
 * nm's frame too. */
DLTCAL__INLINE void moments_pass(size_t n, const dltcal_point3 *restrict world,
                                const dltcal_point2 *restrict image,
                                const dltcal__norm *restrict nm, int by4,
                                int lines, dltcal__moments *restrict m,
                                double *restrict box)
#else
/* The pass itself (with fewer lanes, taken all at once). */
DLTCAL__HOT void dltcal__moments_sum(size_t n,
                                     const dltcal_point3 *restrict world,
                                     const dltcal_point2 *restrict image,
                                     const dltcal__norm *restrict nm,
                                     dltcal__moments *restrict m)
#endif
{
    dltcal__moments_zero(m);
    m->s[0][0] = (double)n;
#if DLTCAL__MLANES == 8
    double bx[6][DLTCAL__MLANES] = {{0}};
    (void)lines; /* without DLTCAL__LINES (clang) */
#endif
    /* Blocks bound the rounding error of the sums: each lane's total
     * receives n / DLTCAL_BLOCK partial sums instead of n / DLTCAL__MLANES
     * terms. With several lanes, the lanes keep their own totals and are
     * added to each other only at the end: doing it for every block (40
     * chains of 8 dependent additions every 256 points) took a fifth of
     * the pass. With one (firmware), the moments are the totals. */
#if DLTCAL__MLANES > 1
    dltcal__lanes total;
    dltcal__lanes_zero(&total);
#endif
    dltcal__lanes lanes; /* the block's sums, zeroed by each fold */
    dltcal__lanes_zero(&lanes);
    for (size_t start = 0; start < n; start += DLTCAL_BLOCK) {
        size_t end = n - start > DLTCAL_BLOCK ? start + DLTCAL_BLOCK : n;
        /* One copy of the summing loop for full and partial chunks (the
         * partial one padded with zeros): half the code. */
        for (size_t i = start; i < end; i += DLTCAL__CHUNK) {
            dltcal__chunk c;
            dltcal__prefetch_points(i + MOMENTS_AHEAD, n, world, image);
#ifdef DLTCAL__LINES
            /* Not the first chunk nor the last two: the lines under the
             * chunk are the arrays' bytes. */
            if (lines && i >= DLTCAL__CHUNK && n - i >= 2 * DLTCAL__CHUNK)
                dltcal__chunk_load_lines(&c, i, world, image, nm);
            else
#endif
            if (end - i >= DLTCAL__CHUNK) /* the constant lets it vectorize */
                dltcal__chunk_load(&c, i, DLTCAL__CHUNK, world, image, nm);
            else
                dltcal__chunk_load(&c, i, end - i, world, image, nm);
#if DLTCAL__MLANES == 8
            if (by4)
                dltcal__chunk_moments_by4(&c, 1, &lanes, box ? bx : 0);
            else
                dltcal__chunk_moments(&c, 1, &lanes, box ? bx : 0);
#else
            dltcal__chunk_moments(&c, 1, &lanes, 0);
#endif
        }
#if DLTCAL__MLANES > 1
        dltcal__lanes_fold(&lanes, &total);
#else
        dltcal__lanes_add_to(&lanes, m);
        dltcal__lanes_zero(&lanes);
#endif
    }
#if DLTCAL__MLANES > 1
    dltcal__lanes_add_to(&total, m);
#endif
#if DLTCAL__MLANES == 8
    for (int k = 0; box && k < 6; k++) {
        double e = bx[k][0];
        for (int l = 1; l < DLTCAL__MLANES; l++)
            e = k < 3 ? (bx[k][l] < e ? bx[k][l] : e) : (bx[k][l] > e ? bx[k][l] : e);
        box[k] = e;
    }
#endif
}

#if DLTCAL__MLANES == 8
/* The pass with all the lanes at once (what suits AVX-512 and the
 * baseline) and 4 at a time (AVX2): the same sums. Each is its own
 * function, so that the call below holds one pass's frame, not two. */
DLTCAL__HOT void dltcal__moments_sum_wide(size_t n,
                                          const dltcal_point3 *restrict world,
                                          const dltcal_point2 *restrict image,
                                          const dltcal__norm *restrict nm,
                                          dltcal__moments *restrict m,
                                          double *restrict box, int lines)
{
    if (box)
        moments_pass(n, world, image, nm, 0, lines, m, box);
    else
        moments_pass(n, world, image, nm, 0, lines, m, 0);
}

DLTCAL__HOT void dltcal__moments_sum_by4(size_t n,
                                         const dltcal_point3 *restrict world,
                                         const dltcal_point2 *restrict image,
                                         const dltcal__norm *restrict nm,
                                         dltcal__moments *restrict m,
                                         double *restrict box)
{
    if (box)
        moments_pass(n, world, image, nm, 1, 0, m, box);
    else
        moments_pass(n, world, image, nm, 1, 0, m, 0);
}

void dltcal__moments_sum_box(size_t n, const dltcal_point3 *world,
                             const dltcal_point2 *image, const dltcal__norm *nm,
                             dltcal__moments *m, double box[6])
{
    int avx2_only = 0; /* where the AVX2 clone runs */
    /* The loads from aligned lines where the AVX-512 clone runs: there its
     * permutes are single instructions (elsewhere GCC takes them element
     * by element). */
#if defined(__AVX512F__)
    int lines = 1;
#else
    int lines = 0;
#endif
#ifdef DLTCAL__CLONES
    __builtin_cpu_init();
    lines = __builtin_cpu_supports("x86-64-v4");
    avx2_only = __builtin_cpu_supports("x86-64-v3") && !lines;
#endif
    if (avx2_only)
        dltcal__moments_sum_by4(n, world, image, nm, m, box);
    else
        dltcal__moments_sum_wide(n, world, image, nm, m, box, lines);
}

void dltcal__moments_sum(size_t n, const dltcal_point3 *world,
                         const dltcal_point2 *image, const dltcal__norm *nm,
                         dltcal__moments *m)
{
    dltcal__moments_sum_box(n, world, image, nm, m, 0);
}
#endif

/* The 4x4 moment matrix sum w h h^T for weight w. */
static void moment4(const dltcal__moments *m, int w, double M[4][4])
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            M[i][j] = m->s[w][mono_of[i][j]];
}

void dltcal__moments_blocks(const dltcal__moments *m, double M[4][4][4])
{
    for (int w = 0; w < 4; w++)
        moment4(m, w, M[w]);
}

double dltcal__normal_bound(const dltcal__moments *m)
{
    /* N is positive semidefinite: its trace, 2 tr M0 + tr M3, bounds its
     * largest eigenvalue (from above, within a factor of 12). */
    const double *a = m->s[0], *r = m->s[3];
    return 2 * (a[0] + a[4] + a[7] + a[9]) + (r[0] + r[4] + r[7] + r[9]);
}

/* N = [M1 0 -Mu; 0 M1 -Mv; -Mu -Mv Mr] in 4x4 blocks. */
void dltcal__moments_matrix(const dltcal__moments *m, double N[144])
{
    double M[4][4][4];
    for (int w = 0; w < 4; w++)
        moment4(m, w, M[w]);
    for (int i = 0; i < 144; i++)
        N[i] = 0;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            N[(0 + i) * 12 + (0 + j)] = M[0][i][j];
            N[(4 + i) * 12 + (4 + j)] = M[0][i][j];
            N[(0 + i) * 12 + (8 + j)] = -M[1][i][j];
            N[(8 + i) * 12 + (0 + j)] = -M[1][i][j];
            N[(4 + i) * 12 + (8 + j)] = -M[2][i][j];
            N[(8 + i) * 12 + (4 + j)] = -M[2][i][j];
            N[(8 + i) * 12 + (8 + j)] = M[3][i][j];
        }
    }
}

void dltcal__moments_apply(const dltcal__moments *m, const double x[12],
                           double y[12])
{
    double M[4][4][4];
    for (int w = 0; w < 4; w++)
        moment4(m, w, M[w]);
    for (int i = 0; i < 4; i++) {
        double a = 0, b = 0, c = 0;
        for (int j = 0; j < 4; j++) {
            a += M[0][i][j] * x[j] - M[1][i][j] * x[8 + j];
            b += M[0][i][j] * x[4 + j] - M[2][i][j] * x[8 + j];
            c += -M[1][i][j] * x[j] - M[2][i][j] * x[4 + j] +
                 M[3][i][j] * x[8 + j];
        }
        y[i] = a;
        y[4 + i] = b;
        y[8 + i] = c;
    }
}

void dltcal__moments_transform(const dltcal__moments *in, double a,
                               const double c[3], double b,
                               const double cq[2], dltcal__moments *out)
{
    /* The weights first: u' = b (u - cu), v' = b (v - cv), and
     * u'^2 + v'^2 = b^2 (r - 2 cu u - 2 cv v + cu^2 + cv^2). */
    double M[4][4][4], W[4][4][4];
    for (int w = 0; w < 4; w++)
        moment4(in, w, M[w]);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double m1 = M[0][i][j], mu = M[1][i][j], mv = M[2][i][j],
                   mr = M[3][i][j];
            W[0][i][j] = m1;
            W[1][i][j] = b * (mu - cq[0] * m1);
            W[2][i][j] = b * (mv - cq[1] * m1);
            W[3][i][j] = b * b *
                         (mr - 2 * cq[0] * mu - 2 * cq[1] * mv +
                          (cq[0] * cq[0] + cq[1] * cq[1]) * m1);
        }
    /* Then the points: h' = T h with T = [a I, -a c; 0 1], M' = T M T^T,
     * with T's zeros left out: the products by zero added nothing (but the
     * sign of a zero sum), the others are added in the same order. */
    const double t[4] = {-a * c[0], -a * c[1], -a * c[2], 0};
    for (int w = 0; w < 4; w++) {
        double TM[4][4];
        for (int j = 0; j < 4; j++) {
            for (int i = 0; i < 3; i++)
                TM[i][j] = a * W[w][i][j] + t[i] * W[w][3][j];
            TM[3][j] = W[w][3][j];
        }
        for (int i = 0; i < 4; i++) {
            for (int j = i; j < 3; j++)
                out->s[w][mono_of[i][j]] = TM[i][j] * a + TM[i][3] * t[j];
            out->s[w][mono_of[i][3]] = TM[i][3];
        }
    }
}

/* Each clone of the pass (for the test that they agree). */
#if defined(DLTCAL__CLONES) && DLTCAL__MLANES == 8
#define CLONE_DECL_(isa, name)                                                 \
    void sum_##name(size_t, const dltcal_point3 *, const dltcal_point2 *,      \
                    const dltcal__norm *, dltcal__moments *, double *, int)    \
        __asm__("dltcal__moments_sum_wide." isa);
CLONE_DECL_("default", base)
CLONE_DECL_("arch_x86_64_v3", v3)
CLONE_DECL_("arch_x86_64_v4", v4)
#undef CLONE_DECL_
#define CLONE_DECL_(isa, name)                                                 \
    void by4_##name(size_t, const dltcal_point3 *, const dltcal_point2 *,      \
                    const dltcal__norm *, dltcal__moments *, double *)         \
        __asm__("dltcal__moments_sum_by4." isa);
CLONE_DECL_("default", base)
CLONE_DECL_("arch_x86_64_v3", v3)
CLONE_DECL_("arch_x86_64_v4", v4)
#undef CLONE_DECL_

static int same_moments(const dltcal__moments *a, const dltcal__moments *b)
{
    const unsigned char *x = (const unsigned char *)a;
    const unsigned char *y = (const unsigned char *)b;
    for (size_t i = 0; i < sizeof *a; i++)
        if (x[i] != y[i])
            return 0;
    return 1;
}
#endif

int dltcal__moments_clones_agree(size_t n, const dltcal_point3 *world,
                                 const dltcal_point2 *image,
                                 const dltcal__norm *nm)
{
#if defined(DLTCAL__CLONES) && DLTCAL__MLANES == 8
    typedef void (*wide_fn)(size_t, const dltcal_point3 *, const dltcal_point2 *,
                            const dltcal__norm *, dltcal__moments *, double *, int);
    typedef void (*by4_fn)(size_t, const dltcal_point3 *, const dltcal_point2 *,
                           const dltcal__norm *, dltcal__moments *, double *);
    /* Each clone with the instruction set it needs (0, 3: v3, 4: v4); the
     * wide ones with their loads from aligned lines and without (lines 1,
     * 0; outside AVX-512 GCC takes the permutes element by element). */
    static const struct {
        wide_fn wide;
        by4_fn by4;
        int isa, lines;
    } clones[] = {{sum_base, 0, 0, 1}, {sum_v3, 0, 3, 0}, {sum_v3, 0, 3, 1},
                  {sum_v4, 0, 4, 0},   {sum_v4, 0, 4, 1}, {0, by4_base, 0, 0},
                  {0, by4_v3, 3, 0},   {0, by4_v4, 4, 0}};
    dltcal__moments base, o;
    double box[6], bo[6];
    sum_base(n, world, image, nm, &base, box, 0);
    int compared = 1;
    __builtin_cpu_init();
    const int v3 = __builtin_cpu_supports("x86-64-v3"),
              v4 = __builtin_cpu_supports("x86-64-v4");
    for (size_t k = 0; k < sizeof clones / sizeof clones[0]; k++) {
        if ((clones[k].isa == 3 && !v3) || (clones[k].isa == 4 && !v4))
            continue;
        if (clones[k].wide)
            clones[k].wide(n, world, image, nm, &o, bo, clones[k].lines);
        else
            clones[k].by4(n, world, image, nm, &o, bo);
        for (int b = 0; b < 6; b++)
            if (!(bo[b] == box[b]))
                return -1;
        if (!same_moments(&base, &o))
            return -1;
        compared++;
    }
    return compared;
#else
    (void)n, (void)world, (void)image, (void)nm;
    return 0;
#endif
}
