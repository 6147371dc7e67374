/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* portable.h: the compiler builtins and attributes the core relies on.
 *
 * The core must link on targets without libm (riscv64 -nostdlib), so it
 * uses only sqrt, fabs and isfinite, which GCC and Clang expand inline
 * where the hardware has them (firmware builds add -fno-math-errno).
 * Frames are kept small for firmware stacks (at most 2 KiB each): helpers
 * that hold a 12x12 or 11x11 matrix are marked DLTCAL__NOINLINE so that
 * the compiler does not merge their frames into their callers'. The
 * helpers of the hot loops are DLTCAL__INLINE: they must be inlined into
 * each SIMD clone of their caller, or the clone would call the baseline
 * code.
 * Internal header; never installed. */
#ifndef DLTCAL_PORTABLE_H
#define DLTCAL_PORTABLE_H

#if defined(__GNUC__) || defined(__clang__)
#define dltcal__sqrt(x) __builtin_sqrt(x)
#define dltcal__fabs(x) __builtin_fabs(x)
#define dltcal__isfinite(x) __builtin_isfinite(x)
#define dltcal__inf() __builtin_inf()
#define DLTCAL__NOINLINE __attribute__((noinline))
#if defined(__OPTIMIZE_SIZE__) && !defined(__x86_64__)
/* -Os off x86-64 (firmware): the compiler weighs each helper's size;
 * there are no SIMD clones that would need it inlined. */
#define DLTCAL__INLINE static inline
#else
#define DLTCAL__INLINE static inline __attribute__((always_inline))
#endif
#else
#include <math.h>
#define dltcal__sqrt(x) sqrt(x)
#define dltcal__fabs(x) fabs(x)
#define dltcal__isfinite(x) isfinite(x)
#define dltcal__inf() HUGE_VAL
#define DLTCAL__NOINLINE
#define DLTCAL__INLINE static inline
#endif

/* On x86-64 Linux hosts (GCC or Clang, ifunc) the functions that hold the
 * loops are compiled for the baseline and for AVX2 and AVX-512, and the
 * best is picked when the library loads; their helpers must therefore be
 * DLTCAL__INLINE (chunk.h, bundle.c). Elsewhere, or with DLTCAL_NO_CLONES,
 * they are plain. */
#if defined(__x86_64__) && defined(__ELF__) && defined(__linux__) &&          \
    (defined(__GNUC__) || defined(__clang__)) && !defined(DLTCAL_NO_CLONES)
#define DLTCAL__CLONES 1 /* the clones: name.default, name.arch_x86_64_v3, v4 */
#define DLTCAL__HOT                                                            \
    __attribute__((visibility("hidden"),                                      \
                   target_clones("default", "arch=x86-64-v3",                 \
                                 "arch=x86-64-v4")))
#else
#define DLTCAL__HOT
#endif

/* strcmp() == 0, without the C library (the core may have none). */
static inline int dltcal__same(const char *a, const char *b)
{
    while (*a && *a == *b)
        a++, b++;
    return *a == *b;
}

#endif
