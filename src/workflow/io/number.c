/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* number.c: reading decimal numbers fast and exactly.
 *
 * An ordinary decimal (sign, at most 19 significant digits, a small
 * exponent) is a 64-bit integer w times 10^e. When w < 2^53 and
 * |e| <= 22, w and 10^|e| are both exact doubles, so one IEEE multiply or
 * divide rounds the exact value once: the correctly rounded result
 * (Clinger, 1990). With 128-bit integers, any 64-bit w and |e| <= 27
 * (5^27 < 2^63) are exact too: w * 5^e is an exact 128-bit product, and
 * w * 2^s / 5^-e is a 128-bit quotient with at least 64 significant bits
 * whose remainder becomes a sticky bit, so the one rounding to 53 bits is
 * again the correct one. Anything else goes to dltcal__strtod. */
#include <float.h>
#include <math.h>
#include <stdint.h>

#include "io/io.h"

#define MAX_DIGITS 19 /* 10^19 - 1 < 2^64 */

static const double pow10_exact[23] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* A decimal read by scan(): (-1)^neg * w * 10^e, the text up to end. */
typedef struct {
    uint64_t w;
    int e;
    int neg;
    const char *end;
} decimal;

static int is_digit(char c) { return c >= '0' && c <= '9'; }

/* Characters after which strtod might read on (or read differently):
 * letters (an exponent without digits, hex, inf, nan), digits, '.'. */
static int may_continue(char c)
{
    return is_digit(c) || c == '.' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

/* Digits from *p on into *w (wrapping: the caller counts them); the
 * number read. */
static long digits(const char **p, uint64_t *w)
{
    const char *s = *p;
    uint64_t x = *w;
    for (; is_digit(*s); s++)
        x = x * 10 + (uint64_t)(*s - '0');
    *w = x;
    long n = (long)(s - *p);
    *p = s;
    return n;
}

static const char *zeros(const char *s)
{
    while (*s == '0')
        s++;
    return s;
}

/* An exponent (e|E)[+-]digits at *p into *e; 0 when it is not complete
 * (strtod would stop before the 'e') or too large for the fast path. */
static int exponent(const char **p, int *e)
{
    const char *t = *p + 1;
    int neg = *t == '-', x = 0;
    if (*t == '-' || *t == '+')
        t++;
    if (!is_digit(*t))
        return 0;
    for (; is_digit(*t); t++)
        if ((x = x * 10 + (*t - '0')) > 9999)
            return 0;
    *e += neg ? -x : x;
    *p = t;
    return 1;
}

/* Read [+-]digits[.digits][(e|E)[+-]digits] at s; 0 when the text is not
 * of that form, has more than MAX_DIGITS significant digits or a large
 * exponent: then strtod decides. */
static int scan(const char *s, decimal *d)
{
    d->w = 0;
    d->e = 0;
    d->neg = *s == '-';
    if (*s == '-' || *s == '+')
        s++;
    const char *p = zeros(s);
    long any = p - s, nsig = digits(&p, &d->w);
    if (*p == '.') {
        const char *f = ++p;
        if (nsig == 0)
            p = zeros(p);
        long nz = p - f, nf = digits(&p, &d->w);
        nsig += nf;
        any += nz + nf;
        if (nz + nf > 9999)
            return 0;
        d->e = -(int)(nz + nf);
    }
    if (any + nsig == 0 || nsig > MAX_DIGITS)
        return 0;
    if ((*p == 'e' || *p == 'E') && !exponent(&p, &d->e))
        return 0;
    d->end = p;
    return !may_continue(*p);
}

#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 u128;

static int leading_zeros128(u128 x)
{
    int n = 0;
    for (int step = 64; step > 0; step /= 2)
        if (!(x >> (128 - step))) {
            x <<= step;
            n += step;
        }
    return n;
}

/* x (nonzero) * 2^s, rounded once to the nearest double (ties to even):
 * the top 64 bits of x with the rest as a sticky bit, so that the
 * conversion of the 64-bit integer does the one rounding. */
static double round128(u128 x, int s)
{
    int z = leading_zeros128(x);
    x <<= z;
    uint64_t top = (uint64_t)(x >> 64) | ((uint64_t)x != 0);
    return ldexp((double)top, s + 64 - z);
}

static uint64_t pow5(int k)
{
    uint64_t p = 1;
    while (k-- > 0)
        p *= 5;
    return p;
}

/* w * 10^e for any 64-bit w and |e| <= 27, correctly rounded. */
static double exact128(uint64_t w, int e)
{
    if (e >= 0)
        return round128((u128)w * pow5(e), e);
    uint64_t f = pow5(-e);
    u128 n = (u128)w << leading_zeros128(w);
    int s = leading_zeros128(w);
    u128 q = n / f, r = n % f;
    return round128((q << 1) | (r != 0), e - s - 1);
}
#define HAVE_EXACT128 1
#endif

/* The value of d when it is provably the correctly rounded one; 0 when
 * not (then *ok = 0). */
static double fast(const decimal *d, int *ok)
{
    *ok = 1;
    if (d->w == 0)
        return 0.0;
#if FLT_EVAL_METHOD == 0
    if (d->w < ((uint64_t)1 << 53) && d->e >= -22 && d->e <= 22)
        return d->e >= 0 ? (double)d->w * pow10_exact[d->e]
                         : (double)d->w / pow10_exact[-d->e];
#endif
#ifdef HAVE_EXACT128
    if (d->e >= -27 && d->e <= 27)
        return exact128(d->w, d->e);
#endif
    *ok = 0;
    return 0.0;
}

double dltcal__number(const char *s, char **end, int *fast_path)
{
    decimal d;
    int ok = 0;
    double x = scan(s, &d) ? fast(&d, &ok) : 0.0;
    if (fast_path)
        *fast_path = ok;
    if (!ok)
        return dltcal__strtod(s, end);
    if (end)
        *end = (char *)d.end;
    return d.neg ? -x : x;
}
