/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* estimate.c: the normalized DLT and the judgement of its spectrum. */
#include <float.h>
#include "dltcal.h"
#include "dlt.h"
#include "linalg.h"

/* How the spectrum of the normalized system is judged.
 *
 * The solution is the singular vector of the smallest singular value s12;
 * with noise, s12 measures the noise. The data determine it only if the
 * next one, s11, stands clearly above both the noise (SPECTRUM_GAP times
 * s12) and the rounding level of the normal matrix (SPECTRUM_FLOOR times
 * s1; the square roots of its eigenvalues resolve about 1e-8 s1). Measured
 * on simulated scenes with 0.5 px noise: good rigs give s11/s12 of 200 to
 * 900 even with 6 points; a twisted cubic or a plane and a line through
 * the centre give 1.5 to 3.6.
 *
 * A plane makes four directions null at once ([a pi; b pi; c pi] for the
 * plane's pi, besides the solution), so s9, s10 and s11 all fall; with
 * noise on the pixels of an exact plane, s10 and s11 stay at zero. The
 * other critical sets make only s11 fall. Points are coplanar when s10 is
 * below the floor, or "within the noise" when the
 * world scatter is thin (PLANARITY_THIN) and its out-of-plane signal s9 is
 * less than PLANE_SIGNAL noise levels: a 1 %-thick slab seen with 0.5 px
 * noise gives s9/s12 of 15 to 22 and an fx that is 3 to 10 % off; a 5 %
 * slab gives 65 to 110 and 0.7 %. Exact data have no noise level, so a thin
 * but noise-free slab still passes, as it should. */
#define SPECTRUM_GAP 4.0
#define SPECTRUM_FLOOR 1e-6
#define PLANE_SIGNAL 30.0
#define PLANARITY_THIN 1e-2

/* The reduction eliminates through S, the moment matrix of the points,
 * whose condition the planarity bounds (cond(S) <= 3 / planarity in the
 * Hartley frame); its rounding grows with it. On thin scatters (planarity
 * 0.002 to 0.05) its backward error was measured up to 1.2e-15 |N| where
 * the 12x12 path's stays near 1e-16: below REDUCED_PLANARITY its vector is
 * polished (dltcal__null_polish), and below POLISH_PLANARITY the
 * 12x12 path answers. Below PLANARITY_THIN the verdict needs s9 too, which
 * the reduction proves without the spectrum (dltcal__reduced_three_below).
 * Six points at random in a view are thinner than 0.1 more often than not
 * (10 of 16 scenes), thinner than 0.01 now and then (1 of 64); the
 * firmware build, whose pinhole program has no room for the polish, leaves
 * those to the 12x12 path. */
#define REDUCED_PLANARITY 0.1
#if defined(__OPTIMIZE_SIZE__) && !defined(__x86_64__)
#define POLISH_PLANARITY REDUCED_PLANARITY
#define THIN_REDUCED 0
#else
#define POLISH_PLANARITY 1e-4
#define THIN_REDUCED 1
#endif

/* planarity_for_verdict: Newton steps allowed on each root, and how far
 * (relatively) from a threshold its estimate must be to stand for the
 * Jacobi SVD's value. */
#define PLANARITY_NEWTON 64
#define PLANARITY_MARGIN 1e-3

/* What the reduced path returns when the 12x12 path must answer (no
 * status is positive). */
#define FALLBACK 1

static int judge_spectrum(const double sv[12], double planarity)
{
    double floor = SPECTRUM_GAP * sv[11];
    if (floor < SPECTRUM_FLOOR * sv[0])
        floor = SPECTRUM_FLOOR * sv[0];
    if (!(sv[9] > floor) ||
        (!(sv[8] > PLANE_SIGNAL * sv[11]) && planarity < PLANARITY_THIN))
        return DLTCAL_ECOPLANAR;
    if (!(sv[10] > floor))
        return DLTCAL_EDEGENERATE;
    return DLTCAL_OK;
}

/* The scatter of the normalized world points, from the moments with
 * weight 1 (row-major 3x3). */
static void scatter_of(const dltcal__moments *m, double c[9])
{
    const double *s = m->s[0];
    double n = s[0], mx = s[1] / n, my = s[2] / n, mz = s[3] / n;
    c[0] = s[4] / n - mx * mx;
    c[1] = c[3] = s[5] / n - mx * my;
    c[2] = c[6] = s[6] / n - mx * mz;
    c[4] = s[7] / n - my * my;
    c[5] = c[7] = s[8] / n - my * mz;
    c[8] = s[9] / n - mz * mz;
}

/* Smallest over largest eigenvalue of the scatter (the report's
 * planarity), by the Jacobi SVD. */
static double planarity_of(const dltcal__moments *m)
{
    double c[9], ev[3], vec[9];
    scatter_of(m, c);
    if (dltcal__svd_jacobi(3, c, ev, vec) < 0 || !(ev[0] > 0))
        return 0;
    return ev[2] / ev[0];
}

/* The quick planarity is for x86-64 alone: the firmware programs have no
 * bytes to spare for it (the Cortex-M7 pinhole program is a few dozen
 * bytes under its 16 KiB budget) and take planarity_of's value. */
#if defined(__x86_64__)
/* Newton's method on the characteristic polynomial p of the scatter,
 * p(x) = x^3 - c2 x^2 + c1 x - c0, for its extreme roots: from 0 it
 * climbs to the smallest (p is concave and increasing there: below the
 * smallest root x <= c2 / 3), from the trace c2 it falls to the largest
 * (convex and increasing); the two side by side. 0 if they have not
 * settled (to 1e-10 of the trace: the margin is far wider). */
static int extreme_roots(double c2, double c1, double c0, double *lo,
                         double *hi)
{
    double x = 0, y = c2;
    for (int it = 0; it < PLANARITY_NEWTON; it++) {
        const double dx = (3 * x - 2 * c2) * x + c1, dy = (3 * y - 2 * c2) * y + c1;
        if (!(dx != 0) || !(dy != 0)) /* a flat p: a double root (or NaN) */
            return 0;
        double sx = (((x - c2) * x + c1) * x - c0) / dx;
        double sy = (((y - c2) * y + c1) * y - c0) / dy;
        if (!dltcal__isfinite(sx) || !dltcal__isfinite(sy))
            return 0;
        x -= sx;
        y -= sy;
        if (dltcal__fabs(sx) <= 1e-10 * c2 && dltcal__fabs(sy) <= 1e-10 * c2) {
            *lo = x;
            *hi = y;
            return 1;
        }
    }
    return 0;
}

/* Which side of threshold t the planarity is on, if the Newton estimate
 * q decides it: 1 above, -1 below, 0 too close to tell. */
static int side_of(double q, double t)
{
    if (q > t * (1 + PLANARITY_MARGIN))
        return 1;
    if (q < t * (1 - PLANARITY_MARGIN))
        return -1;
    return 0;
}

/* The planarity as far as the verdict needs it (its place against
 * REDUCED_PLANARITY and PLANARITY_THIN): the extreme eigenvalues from the
 * roots of the characteristic polynomial (tens of operations instead of
 * the Jacobi sweeps), or planarity_of's value when the roots are not
 * clear of the thresholds by PLANARITY_MARGIN (their error, about
 * sqrt(eps) of the scale at a double root, where Newton rarely settles,
 * and eps times the scale over the gap elsewhere, is far below it). */
static double planarity_for_verdict(const dltcal__moments *m)
{
    double c[9];
    scatter_of(m, c);
    const double a = c[0], b = c[4], d = c[8], x = c[1], y = c[2], z = c[5];
    const double c2 = a + b + d;
    const double c1 = a * b + a * d + b * d - x * x - y * y - z * z;
    const double c0 = a * (b * d - z * z) - x * (x * d - z * y) +
                      y * (x * z - b * y);
    double lo, hi;
    if (extreme_roots(c2, c1, c0, &lo, &hi) && lo >= 0 && hi > 0 &&
        lo <= hi) {
        double q = lo / hi;
        if (side_of(q, REDUCED_PLANARITY) != 0 &&
            side_of(q, PLANARITY_THIN) != 0 &&
            side_of(q, POLISH_PLANARITY) != 0)
            return q;
    }
    return planarity_of(m);
}
#else
static double planarity_for_verdict(const dltcal__moments *m)
{
    return planarity_of(m);
}
#endif

double dltcal__planarity(const dltcal__moments *m, int exact)
{
    return exact ? planarity_of(m) : planarity_for_verdict(m);
}

/* Where the points are known to lie (x86-64): a box holding every point,
 * in the frame bf (the frame its moments were summed in); bf NULL: no box. */
typedef struct {
    double box[6];
    const dltcal__norm *bf;
    dltcal__norm frame;
} points_box;

#if defined(__x86_64__)
/* 1 if every point of the box is in front of pn (in the frame nm), by a
 * margin (1e-9 of the sizes) far above the rounding of the box's move
 * between frames and of the depth pass's own depths: then the pass would
 * count none behind. A linear depth is least at a corner of the box. */
static int box_in_front(const points_box *pb, const dltcal__norm *nm, const double pn[12])
{
    if (!pb->bf)
        return 0;
    const dltcal__norm *bf = pb->bf;
    const double r = nm->ws / bf->ws;
    double lo = pn[11], size = dltcal__fabs(pn[11]);
    for (int k = 0; k < 3; k++) {
        const double a = pn[8 + k] * r, shift = pn[8 + k] * nm->ws * (bf->wc[k] - nm->wc[k]);
        const double lo_k = pb->box[k], hi_k = pb->box[3 + k];
        lo += shift + (a > 0 ? a * lo_k : a * hi_k);
        size += dltcal__fabs(shift) + dltcal__fabs(a) * (dltcal__fabs(lo_k) + dltcal__fabs(hi_k));
    }
    return lo > 1e-9 * size;
}
#endif

/* The depth pass's verdict without a report: DLTCAL_EMIRRORED if a point
 * is behind pn, else DLTCAL_OK; without the pass when the box proves it. */
static int cheirality(size_t n, const dltcal_point3 *world, const dltcal__dlt *out,
                      const points_box *pb)
{
#if defined(__x86_64__)
    if (box_in_front(pb, &out->nm, out->pn))
        return DLTCAL_OK;
#else
    (void)pb;
#endif
    return dltcal__count_behind(n, world, &out->nm, out->pn) > 0 ? DLTCAL_EMIRRORED
                                                                 : DLTCAL_OK;
}

/* Turn pn to a positive determinant of its left 3x3; DLTCAL_ESINGULAR when
 * that 3x3 is singular. */
static int orient(double pn[12])
{
    double det = dltcal__det3(pn, pn + 4, pn + 8);
    double scale = dltcal__norm3(pn) * dltcal__norm3(pn + 4) *
                   dltcal__norm3(pn + 8);
    if (!(dltcal__fabs(det) > 64 * DBL_EPSILON * scale))
        return DLTCAL_ESINGULAR;
    if (det < 0)
        for (int k = 0; k < 12; k++)
            pn[k] = -pn[k];
    return DLTCAL_OK;
}

/* The 12x12 path: the spectrum of dltcal__dlt_spectrum judged, the
 * solution taken (the reduction's pn when it has one: the same vector, so
 * that every path gives the same P to the last bit), the residual pass.
 * Its own frame holds the 12x12 singular vectors. */
static DLTCAL__NOINLINE int solve_full(size_t n, const dltcal_point3 *world,
                                       const dltcal_point2 *image,
                                       const dltcal__moments *m,
                                       double planarity, const double *pn,
                                       dltcal__dlt *out, const points_box *pb,
                                       dltcal_report *report, int sigmas)
{
    double sv[12], v[144];
    int st = dltcal__dlt_spectrum(m, sv, v);
    if (st != DLTCAL_OK)
        return st;
    for (int i = 0; i < 12; i++)
        if (!dltcal__isfinite(sv[i]))
            return DLTCAL_ENONFINITE;
    if (report) {
        for (int i = 0; i < 12; i++)
            report->singular[i] = sv[i];
        report->cond = sv[10] > 0 ? sv[0] / sv[10] : dltcal__inf();
        report->gap = sv[11] > 0 ? sv[10] / sv[11] : dltcal__inf();
        report->planarity = planarity;
    }
    st = judge_spectrum(sv, planarity);
    if (st != DLTCAL_OK)
        return st;
    for (int k = 0; k < 12; k++)
        out->pn[k] = pn ? pn[k] : v[k * 12 + 11];
    st = orient(out->pn);
    if (st != DLTCAL_OK)
        return st;
    /* Without a report only the cheirality is wanted: the depth pass, not
     * the residual pass (a program that asks no report links neither the
     * residual pass nor the sigmas). */
    if (!report)
        return cheirality(n, world, out, pb);
    return dltcal__dlt_finish(n, world, image, out, sv, v, report, sigmas);
}

/* judge_spectrum's verdict from the reduction (reduced.c), without the
 * 12x12 spectrum, when it is DLTCAL_OK: s10 and s11 above the floor means
 * at most one eigenvalue of the normal matrix below floor^2. The floor
 * takes s1 from its upper bound (a higher floor is the stricter test). On
 * thin scatters s9 above PLANE_SIGNAL s12 means at most three eigenvalues
 * below (PLANE_SIGNAL s12)^2, asked with room for the 12x12 path's own
 * rounding of s12. Any other verdict is the 12x12 path's: FALLBACK. */
static int judge_reduced(const dltcal__moments *m, const double pn[12],
                         double lambda, double planarity)
{
    if (!THIN_REDUCED && !(planarity >= PLANARITY_THIN))
        return FALLBACK;
    const double hi = dltcal__normal_bound(m);
    double s12 = dltcal__sqrt(lambda);
    double floor = SPECTRUM_FLOOR * dltcal__sqrt(hi);
    floor = floor > SPECTRUM_GAP * s12 ? floor : SPECTRUM_GAP * s12;
    if (!dltcal__reduced_one_below(m, floor * floor, pn))
        return FALLBACK;
    if (THIN_REDUCED && !(planarity >= PLANARITY_THIN)) {
        const double t = PLANE_SIGNAL * PLANE_SIGNAL *
                         (lambda * (1 + 1e-3) + 64 * DBL_EPSILON * hi);
        if (!dltcal__reduced_three_below(m, t))
            return FALLBACK;
    }
    return DLTCAL_OK;
}

/* The reduced path, taken when no report is asked, from the reduction's
 * pn and lambda: the same verdict and the same P as solve_full, and a
 * depth pass for the cheirality. FALLBACK when it cannot stand in for the
 * 12x12 path. */
static int solve_reduced(size_t n, const dltcal_point3 *world,
                         const dltcal__moments *m, double planarity,
                         const double pn[12], double lambda, dltcal__dlt *out,
                         const points_box *pb)
{
    int st = judge_reduced(m, pn, lambda, planarity);
    if (st != DLTCAL_OK)
        return st;
    for (int k = 0; k < 12; k++)
        out->pn[k] = pn[k];
    st = orient(out->pn);
    if (st != DLTCAL_OK)
        return st;
    return cheirality(n, world, out, pb);
}

/* From the moments on: the reduction's solution, judged without the
 * 12x12 spectrum when no report is asked and the verdict is clear; else
 * the 12x12 path, which the report's spectrum and sigmas need. */
static int solve(size_t n, const dltcal_point3 *world,
                 const dltcal_point2 *image, const dltcal__moments *m,
                 dltcal__dlt *out, const points_box *pb, dltcal_report *report,
                 int sigmas, int full)
{
    double planarity = report ? planarity_of(m) : planarity_for_verdict(m);
    double pn[12], lambda;
    int reduced = !full && planarity >= POLISH_PLANARITY &&
                  dltcal__reduced_null(m, pn, &lambda) &&
                  (planarity >= REDUCED_PLANARITY || dltcal__null_polish(m, pn));
    if (reduced && !report) {
        int st = solve_reduced(n, world, m, planarity, pn, lambda, out, pb);
        if (st != FALLBACK)
            return st;
    }
    return solve_full(n, world, image, m, planarity, reduced ? pn : NULL, out, pb,
                      report, sigmas);
}

/* The moments pass in the frame nm; on x86-64 the points' box too, into
 * pb (in nm's frame, kept there). */
static void sum_moments(size_t n, const dltcal_point3 *world, const dltcal_point2 *image,
                        const dltcal__norm *nm, dltcal__moments *m, points_box *pb)
{
#if defined(__x86_64__)
    dltcal__moments_sum_box(n, world, image, nm, m, pb->box);
    pb->frame = *nm;
    pb->bf = &pb->frame;
#else
    (void)pb;
    dltcal__moments_sum(n, world, image, nm, m);
#endif
}

/* dltcal__dlt_run, or with full set the 12x12 path alone. */
static int dlt_run(size_t n, const dltcal_point3 *world,
                   const dltcal_point2 *image, dltcal__dlt *out,
                   dltcal_report *report, int sigmas, int full)
{
    if (report) {
        dltcal_report zero = {0};
        *report = zero;
        report->n = n;
    }
    size_t bad = 0;
    dltcal__norm prov;
    int st = dltcal__prepare(n, world, image, &prov, &bad);
    if (st == DLTCAL_ENONFINITE && report)
        report->bad_index = bad;
    if (st != DLTCAL_OK)
        return st;

    /* One pass in the provisional frame; a second only if the input is not
     * finite (to name the point) or the frame was too far off. The moments
     * are moved to the Hartley frame in place. */
    dltcal__moments m;
    points_box pb;
    pb.bf = NULL;
    sum_moments(n, world, image, &prov, &m, &pb);
    int finite = dltcal__moments_finite(&m);
    if (!finite) {
        bad = dltcal__find_nonfinite(n, world, image);
        if (bad < n) {
            if (report)
                report->bad_index = bad;
            return DLTCAL_ENONFINITE;
        }
    }
    if (!finite || !dltcal__normalize_from_moments(&prov, &m, &out->nm, &m)) {
        st = dltcal__normalize_exact(n, world, image, &out->nm);
        if (st == DLTCAL_ENONFINITE && report)
            report->bad_index = n;
        if (st != DLTCAL_OK)
            return st;
        sum_moments(n, world, image, &out->nm, &m, &pb);
    }
    /* Nothing non-finite may reach the SVD: dgesvd was seen to hang on Inf. */
    if (!dltcal__moments_finite(&m)) {
        if (report)
            report->bad_index = n; /* finite input, overflowing sums */
        return DLTCAL_ENONFINITE;
    }
    return solve(n, world, image, &m, out, &pb, report, sigmas, full);
}

int dltcal__dlt_run(size_t n, const dltcal_point3 *world,
                    const dltcal_point2 *image, dltcal__dlt *out,
                    dltcal_report *report, int sigmas)
{
    return dlt_run(n, world, image, out, report, sigmas, 0);
}

static int estimate(size_t n, const dltcal_point3 *world,
                    const dltcal_point2 *image, dltcal_projection *P,
                    dltcal_report *report, int full)
{
    if (report) {
        dltcal_report zero = {0};
        *report = zero;
    }
    if (!world || !image || !P)
        return DLTCAL_EINVAL;
    dltcal__dlt dlt;
    int st = dlt_run(n, world, image, &dlt, report, report != NULL, full);
    if (st != DLTCAL_OK)
        return st;
    dltcal_projection out;
    dltcal__denormalize(&dlt.nm, dlt.pn, &out);
    /* Scale to det P33 > 0 (already) and a unit third row. */
    double s = 1.0 / dltcal__norm3(out.m[2]);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) {
            out.m[r][c] *= s;
            if (!dltcal__isfinite(out.m[r][c]))
                return DLTCAL_ENONFINITE;
        }
    for (int r = 0; r < 3; r++) /* not *P = out: no call to memcpy */
        for (int c = 0; c < 4; c++)
            P->m[r][c] = out.m[r][c];
    return DLTCAL_OK;
}

int dltcal_estimate(size_t n, const dltcal_point3 *world,
                    const dltcal_point2 *image, dltcal_projection *P,
                    dltcal_report *report)
{
    return estimate(n, world, image, P, report, 0);
}

int dltcal__estimate_reference(size_t n, const dltcal_point3 *world,
                               const dltcal_point2 *image,
                               dltcal_projection *P)
{
    return estimate(n, world, image, P, NULL, 1);
}

/* The spectrum's judgement alone, on moments summed by the caller (the
 * consensus set of a robust fit, consensus.c): what solve() decides before
 * it takes the solution. */
int dltcal__judge_moments(const dltcal__moments *m)
{
    double sv[12], v[144];
    int st = dltcal__dlt_spectrum(m, sv, v);
    if (st != DLTCAL_OK)
        return st;
    for (int i = 0; i < 12; i++)
        if (!dltcal__isfinite(sv[i]))
            return DLTCAL_ENONFINITE;
    return judge_spectrum(sv, planarity_of(m));
}
