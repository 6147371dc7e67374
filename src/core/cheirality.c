/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cheirality.c: the depth pass, all the DLT needs after its solve when no
 * residual is asked for. */
#include "dlt.h"
#include "chunk.h"

/* Points up to which the pass takes DLTCAL__MLANES lanes (8 on x86-64, a
 * full AVX-512 register: faster in the caches); beyond, DLTCAL__LANES (with
 * 8 lanes the pass ran at half the speed from memory). Measured with
 * make bench's huge-n table (build/bench); the counts are the same. */
#define WIDE_POINTS ((size_t)1 << 17)

/* The pass with lanes counts (a constant: the loops vectorize). */
DLTCAL__INLINE size_t behind_in(size_t n, const dltcal_point3 *restrict world,
                               const dltcal__norm *restrict nm,
                               const double pn[12], size_t lanes)
{
    /* The depth as the residual pass computes it (residuals.c), so that
     * both count the same points. */
    const double ws = nm->ws, cx = nm->wc[0], cy = nm->wc[1], cz = nm->wc[2];
    const double a = pn[8], b = pn[9], c = pn[10], d = pn[11];
    double back[DLTCAL__MLANES] = {0};
    size_t i = 0;
    for (; i + lanes <= n; i += lanes)
        for (size_t l = 0; l < lanes; l++) {
            const dltcal_point3 *w = &world[i + l];
            double depth = a * (ws * (w->x - cx)) + b * (ws * (w->y - cy)) +
                           c * (ws * (w->z - cz)) + d;
            back[l] += depth > 0 ? 0.0 : 1.0;
        }
    double behind = 0;
    for (size_t l = 0; l < lanes; l++)
        behind += back[l];
    for (; i < n; i++) {
        double depth = a * (ws * (world[i].x - cx)) +
                       b * (ws * (world[i].y - cy)) +
                       c * (ws * (world[i].z - cz)) + d;
        behind += depth > 0 ? 0.0 : 1.0;
    }
    return (size_t)behind;
}

DLTCAL__HOT size_t dltcal__count_behind(size_t n,
                                        const dltcal_point3 *restrict world,
                                        const dltcal__norm *restrict nm,
                                        const double pn[12])
{
#if DLTCAL__MLANES > DLTCAL__LANES
    if (n <= WIDE_POINTS)
        return behind_in(n, world, nm, pn, DLTCAL__MLANES);
#endif
    return behind_in(n, world, nm, pn, DLTCAL__LANES);
}

/* Each clone of the pass (for the test that they agree). */
#ifdef DLTCAL__CLONES
#define CLONE_DECL_(isa, name)                                                 \
    size_t behind_##name(size_t, const dltcal_point3 *, const dltcal__norm *,  \
                         const double *) __asm__("dltcal__count_behind." isa);
CLONE_DECL_("default", base)
CLONE_DECL_("arch_x86_64_v3", v3)
CLONE_DECL_("arch_x86_64_v4", v4)
#undef CLONE_DECL_
#endif

int dltcal__count_behind_clones_agree(size_t n, const dltcal_point3 *world,
                                      const dltcal__norm *nm,
                                      const double pn[12])
{
#ifdef DLTCAL__CLONES
    const size_t base = behind_base(n, world, nm, pn);
    int compared = 1;
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v3")) {
        if (behind_v3(n, world, nm, pn) != base)
            return -1;
        compared++;
    }
    if (__builtin_cpu_supports("x86-64-v4")) {
        if (behind_v4(n, world, nm, pn) != base)
            return -1;
        compared++;
    }
    return compared;
#else
    (void)n, (void)world, (void)nm, (void)pn;
    return 0;
#endif
}
