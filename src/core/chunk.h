/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* chunk.h: the inner loops of the passes over the points, written so that
 * compilers vectorize them.
 *
 * Points are taken DLTCAL__CHUNK at a time, normalized into a small
 * structure of arrays (a chunk), and summed into DLTCAL__LANES independent
 * partial sums per quantity. Independent lanes let the compiler use SIMD
 * registers without reassociating floating-point sums (no -ffast-math);
 * the lanes are added at the end. A chunk takes 48 bytes of stack per
 * point (DLTCAL_CHUNK in dltcal.h).
 * Internal header; never installed. */
#ifndef DLTCAL_CHUNK_H
#define DLTCAL_CHUNK_H

#include "dlt.h"
#include "portable.h"

#define DLTCAL__CHUNK DLTCAL_CHUNK
#define DLTCAL__LANES DLTCAL_LANES

/* The lanes of the moment sums (dltcal__lanes). On x86-64 as many as an
 * AVX-512 register holds: with 4, GCC's AVX-512 clone summed in 256-bit
 * vectors, and the 39 additions a point, on two adders, were most of the
 * pass's time (in the cache; make bench's huge-n table). The AVX2 clone
 * cannot hold 8 lanes of 10 sums in its 16 registers (GCC keeps them in
 * memory, slower), so where it runs the moments pass
 * takes them 4 at a time (dltcal__chunk_moments_by4; the weighted residual
 * pass, residuals.c, does not). The sums are the same either way.
 * Firmware keeps DLTCAL_LANES (stack). */
#if defined(__x86_64__)
#define DLTCAL__MLANES 8
#else
#define DLTCAL__MLANES DLTCAL__LANES
#endif
#if DLTCAL__CHUNK % DLTCAL__MLANES != 0 || DLTCAL__CHUNK % DLTCAL__LANES != 0
#error "DLTCAL_CHUNK must be a multiple of the lanes (DLTCAL_LANES, and 8 on x86-64)"
#endif

/* Ask for the cache lines of points [i, i + DLTCAL__CHUNK) of world and
 * image, when they exist (a hint: no value changes; non-temporal, as the
 * points are read once). On x86-64 only: the firmware programs keep their
 * bytes. */
DLTCAL__INLINE void dltcal__prefetch_points(size_t i, size_t n,
                                           const dltcal_point3 *world,
                                           const dltcal_point2 *image)
{
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    if (i + DLTCAL__CHUNK > n)
        return;
    const char *w = (const char *)&world[i], *q = (const char *)&image[i];
    for (size_t b = 0; b < DLTCAL__CHUNK * sizeof *world; b += 64)
        __builtin_prefetch(w + b, 0, 0);
    for (size_t b = 0; b < DLTCAL__CHUNK * sizeof *image; b += 64)
        __builtin_prefetch(q + b, 0, 0);
#else
    (void)i, (void)n, (void)world, (void)image;
#endif
}

typedef struct {
    double x[DLTCAL__CHUNK], y[DLTCAL__CHUNK], z[DLTCAL__CHUNK];
    double u[DLTCAL__CHUNK], v[DLTCAL__CHUNK];
    double f[DLTCAL__CHUNK]; /* per-point factor, 0 in the padding */
} dltcal__chunk;

/* Lane partial sums of the 40 moments: [weight * 10 + monomial][lane]. */
typedef struct {
    double a[40][DLTCAL__MLANES];
} dltcal__lanes;

/* Load points [start, start + m) normalized by nm into c; m <=
 * DLTCAL__CHUNK, the rest padded with zeros (factor 0). The factor is set
 * to 1 for the loaded points. */
DLTCAL__INLINE void dltcal__chunk_load(dltcal__chunk *restrict c, size_t start,
                                      size_t m,
                                      const dltcal_point3 *restrict world,
                                      const dltcal_point2 *restrict image,
                                      const dltcal__norm *restrict nm)
{
    const double ws = nm->ws, is = nm->is;
    const double cx = nm->wc[0], cy = nm->wc[1], cz = nm->wc[2];
    const double cu = nm->ic[0], cv = nm->ic[1];
    const dltcal_point3 *restrict w = world + start;
    const dltcal_point2 *restrict q = image + start;
    /* Callers pass the constant DLTCAL__CHUNK for full chunks: then the
     * padding loop vanishes and the first loop, of a known length,
     * vectorizes. */
    size_t i = 0;
    for (; i < m; i++) {
        c->x[i] = ws * (w[i].x - cx);
        c->y[i] = ws * (w[i].y - cy);
        c->z[i] = ws * (w[i].z - cz);
        c->u[i] = is * (q[i].u - cu);
        c->v[i] = is * (q[i].v - cv);
        c->f[i] = 1;
    }
    for (; i < DLTCAL__CHUNK; i++)
        c->x[i] = c->y[i] = c->z[i] = c->u[i] = c->v[i] = c->f[i] = 0;
}

#if DLTCAL__MLANES == 8 && defined(__GNUC__) && !defined(__clang__)
/* Loads of the input that never straddle a cache line (x86-64, GCC).
 *
 * glibc's malloc returns large arrays 16 bytes past a page boundary: then
 * every 64-byte read of dltcal__chunk_load's AVX-512 code (13 for 8
 * points, the permutes' operands included) touches two cache lines, and
 * the moments pass ran far slower than on the same arrays moved to a
 * 64-byte boundary, most of all from memory (make bench's huge-n table).
 * dltcal__chunk_load_lines reads the aligned lines under the chunk, each
 * once, and shifts them into place with permutes: the same doubles, so
 * the same sums. It reads up to 63 bytes before the chunk and 64 after
 * it, so the caller takes it only for a chunk with a chunk of the arrays
 * on either side. */
#define DLTCAL__LINES 1
typedef double dltcal__v8d __attribute__((vector_size(64)));
typedef long long dltcal__v8i __attribute__((vector_size(64)));

/* *v = the 64-byte line at p (aligned). (Not returned: a vector return
 * value is an ABI question, GCC's -Wpsabi, for the clones without
 * AVX-512.) */
DLTCAL__INLINE void dltcal__line(dltcal__v8d *v, const double *p)
{
    __builtin_memcpy(v, __builtin_assume_aligned(p, 64), sizeof *v);
}

/* The first aligned line under p, and in *shift the index vector that
 * takes 8 doubles from p on out of two such lines. */
DLTCAL__INLINE const double *dltcal__lines_of(const void *p, dltcal__v8i *shift)
{
    const __UINTPTR_TYPE__ a = (__UINTPTR_TYPE__)p;
    const long long k = (long long)(a & 63) / 8;
    const dltcal__v8i s = {k, k + 1, k + 2, k + 3, k + 4, k + 5, k + 6, k + 7};
    *shift = s;
    return (const double *)(const void *)((const char *)p - (a & 63));
}

/* A full chunk, as dltcal__chunk_load, from the aligned lines. */
DLTCAL__INLINE void dltcal__chunk_load_lines(dltcal__chunk *restrict c, size_t start,
                                            const dltcal_point3 *restrict world,
                                            const dltcal_point2 *restrict image,
                                            const dltcal__norm *restrict nm)
{
    /* The deinterleaving of 8 points: x, y and z of 24 doubles in three
     * registers, u and v of 16 in two (indices into two registers). */
    const dltcal__v8i ix = {0, 3, 6, 9, 12, 15, 0, 0}, jx = {0, 1, 2, 3, 4, 5, 10, 13};
    const dltcal__v8i iy = {1, 4, 7, 10, 13, 0, 0, 0}, jy = {0, 1, 2, 3, 4, 8, 11, 14};
    const dltcal__v8i iz = {2, 5, 8, 11, 14, 0, 0, 0}, jz = {0, 1, 2, 3, 4, 9, 12, 15};
    const dltcal__v8i iu = {0, 2, 4, 6, 8, 10, 12, 14}, iv = {1, 3, 5, 7, 9, 11, 13, 15};
    const dltcal__v8d zero = {0, 0, 0, 0, 0, 0, 0, 0};
    const dltcal__v8d ws = zero + nm->ws, is = zero + nm->is;
    const dltcal__v8d cx = zero + nm->wc[0], cy = zero + nm->wc[1], cz = zero + nm->wc[2];
    const dltcal__v8d cu = zero + nm->ic[0], cv = zero + nm->ic[1];
    dltcal__v8i sw, sq;
    const double *lw = dltcal__lines_of(world + start, &sw);
    const double *lq = dltcal__lines_of(image + start, &sq);
    dltcal__v8d a0, a1, a2, a3, b0, b1, b2;
    dltcal__line(&a0, lw);
    dltcal__line(&b0, lq);
    for (size_t i = 0; i < DLTCAL__CHUNK; i += 8, lw += 24, lq += 16) {
        dltcal__line(&a1, lw + 8);
        dltcal__line(&a2, lw + 16);
        dltcal__line(&a3, lw + 24);
        dltcal__line(&b1, lq + 8);
        dltcal__line(&b2, lq + 16);
        const dltcal__v8d p0 = __builtin_shuffle(a0, a1, sw),
                          p1 = __builtin_shuffle(a1, a2, sw),
                          p2 = __builtin_shuffle(a2, a3, sw);
        const dltcal__v8d q0 = __builtin_shuffle(b0, b1, sq),
                          q1 = __builtin_shuffle(b1, b2, sq);
        a0 = a3;
        b0 = b2;
        const dltcal__v8d x = ws * (__builtin_shuffle(__builtin_shuffle(p0, p1, ix), p2, jx) - cx);
        const dltcal__v8d y = ws * (__builtin_shuffle(__builtin_shuffle(p0, p1, iy), p2, jy) - cy);
        const dltcal__v8d z = ws * (__builtin_shuffle(__builtin_shuffle(p0, p1, iz), p2, jz) - cz);
        const dltcal__v8d u = is * (__builtin_shuffle(q0, q1, iu) - cu);
        const dltcal__v8d v = is * (__builtin_shuffle(q0, q1, iv) - cv);
        __builtin_memcpy(c->x + i, &x, sizeof x);
        __builtin_memcpy(c->y + i, &y, sizeof y);
        __builtin_memcpy(c->z + i, &z, sizeof z);
        __builtin_memcpy(c->u + i, &u, sizeof u);
        __builtin_memcpy(c->v + i, &v, sizeof v);
    }
    for (size_t i = 0; i < DLTCAL__CHUNK; i++)
        c->f[i] = 1;
}
#endif

/* Add the chunk's moments for one weight (0: f, 1: f u, 2: f v,
 * 3: f (u^2 + v^2)) to the lane sums a, for lanes [first, first + group)
 * (constants): lane l gets points l, l + DLTCAL__MLANES, ... however the
 * lanes are taken (the same terms in the same order), only the loops
 * differ. All the lanes at once suits AVX-512 (a lane sum per register
 * element); with 8 lanes, AVX2 needs them 4 at a time (with 8, GCC keeps
 * the sums in memory). With unit set, f is taken as 1 (and the padding is
 * zero in every coordinate, so it adds nothing to the sums that carry a
 * coordinate; the count is kept by the caller). With box not NULL (a
 * constant where it is called), the lanes' boxes of the points, padding
 * included, widened too: box[0..2][l] the least x, y, z of lane l,
 * box[3..5][l] the greatest (in the loop that loads the coordinates
 * anyway: a pass of its own was 7 % of the moments pass in the cache). */
DLTCAL__INLINE void dltcal__chunk_weight(const dltcal__chunk *restrict c,
                                        int weight, int unit, size_t first,
                                        size_t group,
                                        double (*restrict a)[DLTCAL__MLANES],
                                        double (*restrict box)[DLTCAL__MLANES])
{
    for (size_t i = first; i < DLTCAL__CHUNK; i += DLTCAL__MLANES)
        for (size_t k = 0; k < group; k++) {
            const size_t l = first + k, j = i + k;
            double f = unit ? 1.0 : c->f[j];
            double u = c->u[j], v = c->v[j];
            double w = weight == 0   ? f
                       : weight == 1 ? f * u
                       : weight == 2 ? f * v
                                     : f * (u * u + v * v);
            double x = c->x[j], y = c->y[j], z = c->z[j];
            if (box) {
                box[0][l] = x < box[0][l] ? x : box[0][l];
                box[1][l] = y < box[1][l] ? y : box[1][l];
                box[2][l] = z < box[2][l] ? z : box[2][l];
                box[3][l] = x > box[3][l] ? x : box[3][l];
                box[4][l] = y > box[4][l] ? y : box[4][l];
                box[5][l] = z > box[5][l] ? z : box[5][l];
            }
            double wx = w * x, wy = w * y, wz = w * z;
            if (!(unit && weight == 0))
                a[0][l] += w;
            a[1][l] += wx;
            a[2][l] += wy;
            a[3][l] += wz;
            a[4][l] += wx * x;
            a[5][l] += wx * y;
            a[6][l] += wx * z;
            a[7][l] += wy * y;
            a[8][l] += wy * z;
            a[9][l] += wz * z;
        }
}

/* All four weights of a chunk, every lane at once; box as
 * dltcal__chunk_weight's (may be NULL). */
DLTCAL__INLINE void dltcal__chunk_moments(const dltcal__chunk *restrict c,
                                         int unit, dltcal__lanes *restrict s,
                                         double (*restrict box)[DLTCAL__MLANES])
{
    dltcal__chunk_weight(c, 0, unit, 0, DLTCAL__MLANES, s->a + 0, box);
    dltcal__chunk_weight(c, 1, unit, 0, DLTCAL__MLANES, s->a + 10, 0);
    dltcal__chunk_weight(c, 2, unit, 0, DLTCAL__MLANES, s->a + 20, 0);
    dltcal__chunk_weight(c, 3, unit, 0, DLTCAL__MLANES, s->a + 30, 0);
}

#if DLTCAL__MLANES == 8
/* The same sums, 4 lanes at a time. */
DLTCAL__INLINE void dltcal__chunk_moments_by4(const dltcal__chunk *restrict c,
                                             int unit, dltcal__lanes *restrict s,
                                             double (*restrict box)[DLTCAL__MLANES])
{
    /* The weight a constant in each (a loop over it is not unrolled). */
    dltcal__chunk_weight(c, 0, unit, 0, 4, s->a + 0, box);
    dltcal__chunk_weight(c, 0, unit, 4, 4, s->a + 0, box);
    dltcal__chunk_weight(c, 1, unit, 0, 4, s->a + 10, 0);
    dltcal__chunk_weight(c, 1, unit, 4, 4, s->a + 10, 0);
    dltcal__chunk_weight(c, 2, unit, 0, 4, s->a + 20, 0);
    dltcal__chunk_weight(c, 2, unit, 4, 4, s->a + 20, 0);
    dltcal__chunk_weight(c, 3, unit, 0, 4, s->a + 30, 0);
    dltcal__chunk_weight(c, 3, unit, 4, 4, s->a + 30, 0);
}
#endif

DLTCAL__INLINE void dltcal__lanes_zero(dltcal__lanes *s)
{
    for (int k = 0; k < 40; k++)
        for (int l = 0; l < DLTCAL__MLANES; l++)
            s->a[k][l] = 0;
}

/* total += s, lane by lane (no lane is added to another), and s = 0:
 * zeroing s in the same loop, not by a memset of its 2560 bytes (a rep
 * stos, 3 % of the moments pass in the cache). */
DLTCAL__INLINE void dltcal__lanes_fold(dltcal__lanes *restrict s,
                                      dltcal__lanes *restrict total)
{
    for (int k = 0; k < 40; k++)
        for (int l = 0; l < DLTCAL__MLANES; l++) {
            total->a[k][l] += s->a[k][l];
            s->a[k][l] = 0;
        }
}

/* m += the lanes of s, added up. */
DLTCAL__INLINE void dltcal__lanes_add_to(const dltcal__lanes *s,
                                        dltcal__moments *m)
{
    for (int k = 0; k < 40; k++) {
        double t = 0;
        for (int l = 0; l < DLTCAL__MLANES; l++)
            t += s->a[k][l];
        m->s[k / 10][k % 10] += t;
    }
}

#endif
