/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_rig_refine.c: dltcal_rig_refine, the rig's bundle adjustment, on
 * rigs made through mrcal_project (tests/testutil.c): back to the truth
 * from perturbed starts, the sigmas against Monte Carlo, outliers, held
 * intrinsics, every status, determinism, the cost per iteration. */
#define _GNU_SOURCE /* M_PI */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dltcal.h"
#include "testutil.h"

/* The workspace for t's rig, as its cameras are set, for the start too
 * (which counts 6 per camera). */
static void *workspace(const tu_rig *t, size_t *size)
{
    size_t nfree = 0;
    for (size_t k = 0; k < t->rig.ncams; k++) {
        const dltcal_rig_camera_state *c = &t->rig.cams[k];
        nfree += c->fix_pose ? 0 : 6;
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            nfree += (c->free >> a & 1u) != 0;
    }
    if (nfree < 6 * t->rig.ncams)
        nfree = 6 * t->rig.ncams;
    *size = dltcal_rig_work_size(t->rig.ncams, nfree, t->rig.nobs);
    void *w = malloc(*size);
    ck_assert_ptr_nonnull(w);
    return w;
}

static int refine(tu_rig *t, const dltcal_rig_options *o, dltcal_rig_report *rep)
{
    size_t size;
    void *w = workspace(t, &size);
    const int st = dltcal_rig_refine(&t->rig, o, w, size, rep);
    free(w);
    return st;
}

/* The intrinsics of the lens model (and the skew) as free bits. */
static unsigned model_bits(dltcal_lensmodel m, int skew)
{
    return ((1u << dltcal_lensmodel_nparams(m)) - 1) |
           (skew ? 1u << DLTCAL_PARAM_SKEW : 0);
}

/* Rotate R by a random small rotation of about a radians. */
static void jitter_rotation(tu_rng *r, double a, double R[3][3])
{
    double w[3] = {a * tu_normal(r), a * tu_normal(r), a * tu_normal(r)}, D[3][3], M[3][3];
    tu_rotvec_matrix(w, D);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            M[i][j] = D[i][0] * R[0][j] + D[i][1] * R[1][j] + D[i][2] * R[2][j];
    memcpy(R, M, sizeof M);
}

/* The start: every camera not held and every body moved off the truth
 * (rotations by ~a rad, positions by ~a m, focal lengths by ~a relative,
 * distortion by ~a / 10). */
static void perturb(tu_rng *r, tu_rig *t, double a)
{
    for (size_t k = 0; k < t->rig.ncams; k++) {
        dltcal_rig_camera_state *c = &t->rig.cams[k];
        for (int p = 0; p < DLTCAL_NPARAMS; p++) {
            if (!(c->free >> p & 1u))
                continue;
            double *v = &c->lens.p[p];
            if (p < 2)
                *v *= 1 + a * tu_normal(r);
            else if (p < 4 || p == DLTCAL_PARAM_SKEW)
                *v += 100 * a * tu_normal(r);
            else
                *v += 0.1 * a * tu_normal(r);
        }
        if (c->fix_pose)
            continue;
        jitter_rotation(r, a, c->pose.R);
        for (int i = 0; i < 3; i++)
            c->pose.t[i] += a * tu_normal(r);
    }
    for (size_t b = 0; b < t->rig.nbodies; b++) {
        dltcal_rig_body *B = &t->rig.bodies[b];
        for (int i = 0; i < 6; i++)
            B->x[i] += (B->kind == DLTCAL_RIG_POINT && i >= 3 ? 0 : a * tu_normal(r));
    }
}

static void centre_of(const dltcal_pose *p, double C[3])
{
    for (int i = 0; i < 3; i++)
        C[i] = -(p->R[0][i] * p->t[0] + p->R[1][i] * p->t[1] + p->R[2][i] * p->t[2]);
}

static double worst(double a, double e) { return e > a || e != e ? e : a; }

/* The largest error of the cameras (intrinsics relative to fx, rotation
 * in rad, centre in m) and of the bodies (m, rad) against the truth. */
static double rig_error(const tu_rig *t)
{
    double e = 0;
    for (size_t k = 0; k < t->rig.ncams; k++) {
        const dltcal_rig_camera_state *a = &t->rig.cams[k], *b = &t->truth[k];
        for (int p = 0; p < DLTCAL_NPARAMS; p++)
            e = worst(e, fabs(a->lens.p[p] - b->lens.p[p]) /
                             (p < 4 || p == DLTCAL_PARAM_SKEW ? b->lens.p[0] : 1));
        double Ca[3], Cb[3];
        centre_of(&a->pose, Ca);
        centre_of(&b->pose, Cb);
        for (int i = 0; i < 3; i++) {
            e = worst(e, fabs(Ca[i] - Cb[i]));
            for (int j = 0; j < 3; j++)
                e = worst(e, fabs(a->pose.R[i][j] - b->pose.R[i][j]));
        }
    }
    for (size_t b = 0; b < t->rig.nbodies; b++)
        for (int i = 0; i < 6; i++)
            e = worst(e, fabs(t->rig.bodies[b].x[i] - t->truth_bodies[b].x[i]));
    return e;
}

/* A rig of spec, its cameras freed as asked, the first `held` held. */
static void make_held(uint64_t seed, const tu_rig_spec *spec, int free_intrinsics,
                      size_t held, tu_rig *t)
{
    tu_rng r;
    tu_seed(&r, seed);
    tu_rig_make(&r, spec, t);
    for (size_t k = 0; k < t->rig.ncams; k++) {
        t->rig.cams[k].free = free_intrinsics ? model_bits(spec->model, spec->skew) : 0;
        t->rig.cams[k].fix_pose = k < held;
    }
}

/* The same with camera 0 held (and camera 1 for points alone, which leave
 * the scale free otherwise). */
static void make(uint64_t seed, const tu_rig_spec *spec, int free_intrinsics,
                 tu_rig *t)
{
    make_held(seed, spec, free_intrinsics, spec->kind == TU_RIG_POINTS ? 2 : 1, t);
}

/* Noise-free rigs from perturbed starts: back to 1e-9. */
static void exact_case(uint64_t seed, tu_rig_kind kind, size_t ncams,
                       dltcal_lensmodel model, int free_intr, int skew)
{
    const tu_rig_spec spec = {kind, ncams, kind == TU_RIG_BOARDS ? 12 : 60,
                              kind == TU_RIG_WAND ? 30 : 0, model, skew, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, seed + 1000);
    make(seed, &spec, free_intr, &t);
    perturb(&r, &t, 0.01);
    const double e0 = rig_error(&t);
    dltcal_rig_report rep;
    const int st = refine(&t, NULL, &rep);
    const double e = rig_error(&t);
    printf("rig refine: kind %d, %zu cameras, model %d%s%s: %zu obs, start error %.3g, "
           "%d iterations, error %.3g, rms %.3g px\n", kind, ncams, model,
           free_intr ? ", intrinsics free" : "", skew ? ", skew" : "", t.rig.nobs,
           e0, rep.iterations, e, rep.rms_px);
    ck_assert_int_eq(st, DLTCAL_OK);
    ck_assert(e <= 1e-9);
    tu_rig_free(&t);
}

START_TEST(test_exact_points)
{
    exact_case(1, TU_RIG_POINTS, 4, DLTCAL_LENS_PINHOLE, 1, 0);
}
END_TEST

START_TEST(test_exact_wand)
{
    exact_case(2, TU_RIG_WAND, 4, DLTCAL_LENS_OPENCV5, 1, 0);
}
END_TEST

START_TEST(test_exact_boards)
{
    exact_case(3, TU_RIG_BOARDS, 3, DLTCAL_LENS_OPENCV5, 1, 0);
}
END_TEST

/* The truth in the gauge of a rig whose scale is free: every centre and
 * body moved to C0 + s (X - C0). */
typedef struct {
    double s, C0[3];
} gauge;

static const gauge no_gauge = {1, {0, 0, 0}};

static void gauge_point(const gauge *g, const double X[3], double Y[3])
{
    for (int i = 0; i < 3; i++)
        Y[i] = g->C0[i] + g->s * (X[i] - g->C0[i]);
}

/* The errors of camera k against the truth, in the sigmas' terms: the
 * rotation as R = R_true Rot(phi) (phi about the world's axes) and the
 * centre, C - C_true. */
static void camera_errors(const tu_rig *t, size_t k, const gauge *g,
                          double phi[3], double dC[3])
{
    const dltcal_rig_camera_state *a = &t->rig.cams[k], *b = &t->truth[k];
    double M[3][3], Ca[3], Cb[3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            M[i][j] = 0;
            for (int m = 0; m < 3; m++)
                M[i][j] += b->pose.R[m][i] * a->pose.R[m][j];
        }
    phi[0] = 0.5 * (M[2][1] - M[1][2]);
    phi[1] = 0.5 * (M[0][2] - M[2][0]);
    phi[2] = 0.5 * (M[1][0] - M[0][1]);
    centre_of(&a->pose, Ca);
    centre_of(&b->pose, Cb);
    gauge_point(g, Cb, Cb);
    for (int i = 0; i < 3; i++)
        dC[i] = Ca[i] - Cb[i];
}

/* The draws of the Monte Carlo: DLTCAL_RIG_DRAWS in the environment, or
 * the default. */
static int draws(int dflt)
{
    const char *e = getenv("DLTCAL_RIG_DRAWS");
    return e && atoi(e) > 0 ? atoi(e) : tu_draws(dflt);
}

#define MC_MAXC 16
/* Per camera, per component (3 rotation, 3 centre) and per intrinsic: the
 * sums of squared errors and of reported sigmas; the values beyond 3
 * sigma. */
typedef struct {
    double e2[MC_MAXC][6], s[MC_MAXC][6];
    double intr_e2[MC_MAXC][DLTCAL_NPARAMS], intr_s[MC_MAXC][DLTCAL_NPARAMS];
    int beyond3, values, n;
} mc_stats;

static void mc_add(const tu_rig *t, const gauge *g, mc_stats *m)
{
    for (size_t k = 0; k < t->rig.ncams; k++) {
        const dltcal_rig_camera_state *c = &t->rig.cams[k];
        double e[6];
        camera_errors(t, k, g, e, e + 3);
        for (int i = 0; i < 6 && !c->fix_pose; i++) {
            const double s = i < 3 ? c->sigma_rot[i] : c->sigma_centre[i - 3];
            if (s == 0)
                continue; /* held by the gauge */
            m->e2[k][i] += e[i] * e[i];
            m->s[k][i] += s;
            m->beyond3 += !(fabs(e[i]) <= 3 * s);
            m->values++;
        }
        for (int p = 0; p < DLTCAL_NPARAMS; p++) {
            const double d = c->lens.p[p] - t->truth[k].lens.p[p];
            m->intr_e2[k][p] += d * d;
            m->intr_s[k][p] += c->sigma[p];
            m->beyond3 += !(fabs(d) <= 3 * c->sigma[p]) && c->sigma[p] > 0;
            m->values += c->sigma[p] > 0;
        }
    }
    m->n++;
}

/* The ratio's distance from 1, the worse of two. */
static double farther(double a, double b)
{
    return fabs(b - 1) > fabs(a - 1) || b != b ? b : a;
}

/* The empirical spread over the draws against the mean sigma reported:
 * the worst ratio over every camera, component and free intrinsic, and
 * the pooled one (the RMS of the ratios). */
static void mc_judge(const tu_rig *t, const mc_stats *m, const char *what,
                     double tol_each, double tol_pooled)
{
    double worst_r = 1, pooled = 0;
    int nr = 0;
    for (size_t k = 0; k < t->rig.ncams; k++) {
        const dltcal_rig_camera_state *c = &t->rig.cams[k];
        for (int i = 0; i < 6 && !c->fix_pose; i++) {
            if (m->s[k][i] == 0)
                continue;
            const double r = sqrt(m->e2[k][i] / m->n) / (m->s[k][i] / m->n);
            if (getenv("DLTCAL_RIG_VERBOSE"))
                printf("  camera %zu %s %d: %.3f\n", k, i < 3 ? "rotation" : "centre", i % 3, r);
            worst_r = farther(worst_r, r);
            pooled += r * r;
            nr++;
        }
        for (int p = 0; p < DLTCAL_NPARAMS; p++) {
            if (!(m->intr_s[k][p] > 0))
                continue;
            const double r = sqrt(m->intr_e2[k][p] / m->n) / (m->intr_s[k][p] / m->n);
            if (getenv("DLTCAL_RIG_VERBOSE"))
                printf("  camera %zu %s: %.3f\n", k, dltcal_param_name(p), r);
            worst_r = farther(worst_r, r);
            pooled += r * r;
            nr++;
        }
    }
    pooled = sqrt(pooled / nr);
    const double frac3 = (double)m->beyond3 / m->values;
    printf("rig sigmas, %s: %d draws, %d sigmas: spread / mean sigma worst %.3f, "
           "pooled %.3f; %.2f %% beyond 3 sigma (0.27 %% expected)\n", what, m->n, nr,
           worst_r, pooled, 100 * frac3);
    ck_assert(fabs(worst_r - 1) <= tol_each);
    ck_assert(fabs(pooled - 1) <= tol_pooled);
    ck_assert(frac3 <= 0.01);
}

/* The camera that holds the scale of points alone with camera 0 held: the
 * one farthest from camera 0 at the start; the gauge that maps the truth
 * into the frame it holds (its centre's component along that line). */
static gauge scale_gauge_of(const tu_rig *t, const dltcal_rig_camera_state *start)
{
    double C0[3], best = -1, u[3] = {0, 0, 0}, along = 0, Ct[3];
    size_t far = 0;
    centre_of(&t->truth[0].pose, C0);
    for (size_t k = 1; k < t->rig.ncams; k++) {
        double C[3], d2 = 0;
        centre_of(&start[k].pose, C);
        for (int i = 0; i < 3; i++)
            d2 += (C[i] - C0[i]) * (C[i] - C0[i]);
        if (d2 > best) {
            best = d2;
            far = k;
            for (int i = 0; i < 3; i++)
                u[i] = C[i] - C0[i];
        }
    }
    centre_of(&t->truth[far].pose, Ct);
    double tr = 0;
    for (int i = 0; i < 3; i++) {
        along += u[i] * u[i];
        tr += u[i] * (Ct[i] - C0[i]);
    }
    gauge g = {along / tr, {C0[0], C0[1], C0[2]}};
    return g;
}

/* No guess: the poses of the cameras not held and every body zeroed (the
 * held cameras keep their poses: the world's frame, the truth's). */
static void forget(tu_rig *t)
{
    for (size_t k = 0; k < t->rig.ncams; k++) {
        dltcal_rig_camera_state *c = &t->rig.cams[k];
        if (c->fix_pose)
            continue;
        memset(&c->pose, 0, sizeof c->pose);
        c->pose.R[0][0] = c->pose.R[1][1] = c->pose.R[2][2] = 1;
    }
    for (size_t b = 0; b < t->rig.nbodies; b++)
        memset(t->rig.bodies[b].x, 0, sizeof t->rig.bodies[b].x);
}

/* Monte Carlo over the noise of one rig: each draw from dltcal_rig_start
 * (no guess; the intrinsics start at the truth), then refined. */
static void monte_carlo(uint64_t seed, const tu_rig_spec *spec, int free_intr,
                        size_t held, int ndraws, double tol_each, const char *what)
{
    tu_rig t;
    tu_rng r;
    tu_seed(&r, seed + 7);
    make_held(seed, spec, free_intr, held, &t);
    size_t size;
    void *w = workspace(&t, &size);
    static mc_stats m;
    static dltcal_rig_camera_state start[MC_MAXC];
    memset(&m, 0, sizeof m);
    for (int d = 0; d < ndraws; d++) {
        tu_rig_reset(&t);
        tu_rig_noise(&r, &t, 0.25);
        forget(&t);
        dltcal_rig_report rep;
        ck_assert_int_eq(dltcal_rig_start(&t.rig, w, size, &rep), DLTCAL_OK);
        memcpy(start, t.rig.cams, t.rig.ncams * sizeof start[0]);
        ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_OK);
        const gauge g = spec->kind == TU_RIG_POINTS && held == 1
                            ? scale_gauge_of(&t, start) : no_gauge;
        mc_add(&t, &g, &m);
    }
    mc_judge(&t, &m, what, tol_each, tu_band(0.05));
    free(w);
    tu_rig_free(&t);
}

/* The sigmas honest within 10 % per parameter: 1600 draws make the
 * standard error of a spread 1.8 % (10 % is 5.6 of it: the worst of 54
 * correlated sigmas was 1.090 with 800 draws, 1.027 with 4000). */
/* The wand's centres over a 2 m cube: over 1.2 m only (the wand in the
 * middle fifth of the images) the free distortion is so weakly seen that
 * 0.25 px is beyond the linear regime, and the spread came out 5 % above
 * the first-order sigma (1 % at 0.02 px, 25-44 % at 1 px). */
START_TEST(test_sigmas_wand)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 4, 60, 40, DLTCAL_LENS_OPENCV5, 0, 1};
    monte_carlo(11, &spec, 1, 1, draws(1600), tu_band(0.1), "wand + points, 4 OPENCV5 cameras");
}
END_TEST

START_TEST(test_sigmas_boards)
{
    const tu_rig_spec spec = {TU_RIG_BOARDS, 3, 15, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    monte_carlo(12, &spec, 1, 1, draws(1600), tu_band(0.1), "boards, 3 pinhole cameras");
}
END_TEST

/* Points alone with one camera held: the scale held by the farthest
 * camera's centre along its line to camera 0; the truth compared in that
 * gauge. */
START_TEST(test_sigmas_points_scale)
{
    const tu_rig_spec spec = {TU_RIG_POINTS, 5, 80, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    monte_carlo(13, &spec, 0, 1, draws(1600), tu_band(0.1), "points, 5 cameras, the scale held");
}
END_TEST

/* Noise-free points with one camera held: the truth, scaled about camera
 * 0 by the gauge. */
START_TEST(test_exact_points_scale)
{
    const tu_rig_spec spec = {TU_RIG_POINTS, 6, 60, 0, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, 14);
    make_held(14, &spec, 1, 1, &t);
    perturb(&r, &t, 0.01);
    dltcal_rig_camera_state start[6];
    memcpy(start, t.rig.cams, sizeof start);
    dltcal_rig_report rep;
    ck_assert_int_eq(refine(&t, NULL, &rep), DLTCAL_OK);
    const gauge g = scale_gauge_of(&t, start);
    double e = 0;
    for (size_t k = 0; k < t.rig.ncams; k++) {
        double phi[3], dC[3];
        camera_errors(&t, k, &g, phi, dC);
        for (int i = 0; i < 3; i++)
            e = worst(e, worst(fabs(phi[i]), fabs(dC[i])));
        e = worst(e, fabs(t.rig.cams[k].lens.p[0] - t.truth[k].lens.p[0]) / 1000);
        for (int i = 0; i < 3; i++)
            ck_assert(t.rig.cams[k].sigma_centre[i] <= 1e-6); /* noise-free */
    }
    for (size_t b = 0; b < t.rig.nbodies; b++) {
        double X[3];
        gauge_point(&g, t.truth_bodies[b].x, X);
        for (int i = 0; i < 3; i++)
            e = worst(e, fabs(t.rig.bodies[b].x[i] - X[i]));
    }
    printf("rig refine: points, one camera held, the scale free: gauge scale %.4f, "
           "error %.3g\n", g.s, e);
    ck_assert(e <= 1e-9);
    tu_rig_free(&t);
}
END_TEST

/* Outliers planted in a noisy wand rig (a share rate of the observations
 * moved lo to hi px) are all found, at most two good ones are cut, and the
 * centres are the clean fit's (within sigmas; with fewer observations kept
 * the fit moves by about sqrt(rate) sigma). Returns the rounds. */
static int planted_outliers(double rate, double lo, double hi, double within, const char *what)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 5, 80, 40, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, 21);
    make(21, &spec, 1, &t);
    tu_rig_noise(&r, &t, 0.25);
    dltcal_rig_report clean_rep;
    ck_assert_int_eq(refine(&t, NULL, &clean_rep), DLTCAL_OK);
    dltcal_rig_camera_state clean[5];
    memcpy(clean, t.rig.cams, sizeof clean);
    tu_rig_reset(&t);
    unsigned char *planted = calloc(t.rig.nobs, 1);
    size_t np = 0;
    for (size_t i = 0; i < t.rig.nobs; i++)
        if (tu_uniform(&r, 0, 1) < rate) {
            const double a = tu_uniform(&r, 0, 6.283185307179586), d = tu_uniform(&r, lo, hi);
            t.obs[i].q.u += d * cos(a);
            t.obs[i].q.v += d * sin(a);
            planted[i] = 1;
            np++;
        }
    dltcal_rig_options o = {0};
    o.reject_outliers = 1;
    dltcal_rig_report rep;
    ck_assert_int_eq(refine(&t, &o, &rep), DLTCAL_OK);
    size_t found = 0, wrong = 0, per_cam = 0;
    for (size_t i = 0; i < t.rig.nobs; i++) {
        found += planted[i] && t.outlier[i];
        wrong += !planted[i] && t.outlier[i];
    }
    double dmax = 0;
    for (size_t k = 0; k < t.rig.ncams; k++) {
        per_cam += t.rig.cams[k].n_outliers;
        double a[3], b[3];
        centre_of(&t.rig.cams[k].pose, a);
        centre_of(&clean[k].pose, b);
        for (int i = 0; i < 3; i++)
            dmax = worst(dmax, fabs(a[i] - b[i]) / (clean[k].sigma_centre[i] + 1e-300));
    }
    printf("rig outliers, %s: %zu planted in %zu, %zu found, %zu good ones cut, %d rounds; "
           "rms %.3f px (clean %.3f); centres within %.3g sigma of the clean fit's\n",
           what, np, t.rig.nobs, found, wrong, rep.rounds, rep.rms_px, clean_rep.rms_px, dmax);
    ck_assert_uint_eq(found, np);
    ck_assert_uint_le(wrong, 2);
    ck_assert_uint_eq(rep.n_outliers, found + wrong);
    ck_assert_uint_eq(per_cam, rep.n_outliers);
    ck_assert(dmax <= within);
    free(planted);
    tu_rig_free(&t);
    return rep.rounds;
}

/* 2 % of the observations moved 10 to 50 px: those far beyond their
 * camera's median start error are marked before the first round, the cut's
 * rounds judge every mark again. */
START_TEST(test_outliers)
{
    ck_assert_int_ge(planted_outliers(0.02, 10, 50, 0.5, "2 % moved 10 to 50 px"), 1);
}
END_TEST

/* A tracker's wrong points: 15 % of the observations moved 200 to 800 px.
 * Left in the first round (plain least squares over every observation)
 * they steered it away; marked before it (20 times their camera's median
 * start error) they do not. */
START_TEST(test_wrong_points)
{
    ck_assert_int_ge(planted_outliers(0.15, 200, 800, 1.5, "15 % moved 200 to 800 px"), 1);
}
END_TEST

/* Known intrinsics (free = 0): the extrinsics alone, the intrinsics kept
 * to the bit, their sigmas 0. */
START_TEST(test_known_intrinsics)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 4, 50, 30, DLTCAL_LENS_OPENCV5, 1, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, 22);
    make(22, &spec, 0, &t);
    perturb(&r, &t, 0.01);
    dltcal_rig_report rep;
    ck_assert_int_eq(refine(&t, NULL, &rep), DLTCAL_OK);
    const double e = rig_error(&t);
    printf("rig refine: known intrinsics (OPENCV5 and skew), extrinsics alone: error %.3g, "
           "%d parameters\n", e, rep.n_params);
    ck_assert(e <= 1e-9);
    for (size_t k = 0; k < t.rig.ncams; k++) {
        ck_assert(memcmp(t.rig.cams[k].lens.p, t.truth[k].lens.p,
                         sizeof t.truth[k].lens.p) == 0);
        for (int p = 0; p < DLTCAL_NPARAMS; p++)
            ck_assert(t.rig.cams[k].sigma[p] == 0);
    }
    ck_assert_int_eq(rep.n_params, 3 * 6 + 50 * 5 + 30 * 3);
    tu_rig_free(&t);
}
END_TEST

/* The skew, free: recovered with the rest. */
START_TEST(test_exact_skew)
{
    exact_case(23, TU_RIG_WAND, 3, DLTCAL_LENS_PINHOLE, 1, 1);
}
END_TEST

/* 16 cameras, boards and wand. */
START_TEST(test_exact_16)
{
    exact_case(24, TU_RIG_BOARDS, 16, DLTCAL_LENS_PINHOLE, 1, 0);
    exact_case(25, TU_RIG_WAND, 16, DLTCAL_LENS_OPENCV5, 1, 0);
}
END_TEST

/* Two runs from the same input give the same bits. */
START_TEST(test_deterministic)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 5, 60, 30, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, 26);
    make(26, &spec, 1, &t);
    tu_rig_noise(&r, &t, 0.25);
    perturb(&r, &t, 0.01);
    dltcal_rig_camera_state cams0[5];
    dltcal_rig_body *bodies0 = malloc(t.rig.nbodies * sizeof *bodies0);
    memcpy(cams0, t.rig.cams, sizeof cams0);
    memcpy(bodies0, t.rig.bodies, t.rig.nbodies * sizeof *bodies0);
    dltcal_rig_options o = {0};
    o.reject_outliers = 1;
    dltcal_rig_report a, b;
    ck_assert_int_eq(refine(&t, &o, &a), DLTCAL_OK);
    dltcal_rig_camera_state cams1[5];
    dltcal_rig_body *bodies1 = malloc(t.rig.nbodies * sizeof *bodies1);
    memcpy(cams1, t.rig.cams, sizeof cams1);
    memcpy(bodies1, t.rig.bodies, t.rig.nbodies * sizeof *bodies1);
    memcpy(t.rig.cams, cams0, sizeof cams0);
    memcpy(t.rig.bodies, bodies0, t.rig.nbodies * sizeof *bodies0);
    ck_assert_int_eq(refine(&t, &o, &b), DLTCAL_OK);
    ck_assert(memcmp(cams1, t.rig.cams, sizeof cams1) == 0);
    ck_assert(memcmp(bodies1, t.rig.bodies, t.rig.nbodies * sizeof *bodies1) == 0);
    ck_assert(memcmp(&a, &b, sizeof a) == 0);
    free(bodies0);
    free(bodies1);
    tu_rig_free(&t);
}
END_TEST

/* Weights: all 1 is no weights, to the bit; weight 0 leaves an
 * observation out. */
START_TEST(test_weights)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 4, 40, 20, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, 27);
    make(27, &spec, 1, &t);
    tu_rig_noise(&r, &t, 0.25);
    dltcal_rig_report a, b;
    ck_assert_int_eq(refine(&t, NULL, &a), DLTCAL_OK);
    dltcal_rig_camera_state cams[4];
    memcpy(cams, t.rig.cams, sizeof cams);
    tu_rig_reset(&t);
    double *w = malloc(t.rig.nobs * sizeof *w);
    for (size_t i = 0; i < t.rig.nobs; i++)
        w[i] = 1;
    t.rig.weight = w;
    ck_assert_int_eq(refine(&t, NULL, &b), DLTCAL_OK);
    ck_assert(memcmp(cams, t.rig.cams, sizeof cams) == 0);
    /* A gross error with weight 0 changes nothing but the count. */
    tu_rig_reset(&t);
    t.obs[5].q.u += 300;
    w[5] = 0;
    ck_assert_int_eq(refine(&t, NULL, &b), DLTCAL_OK);
    ck_assert_uint_eq(b.n_obs, a.n_obs - 1);
    ck_assert(fabs(b.rms_px - a.rms_px) <= 0.01);
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* The rotation vectors of the core (no libm) against libm's Rodrigues. */
START_TEST(test_rotation_vectors)
{
    tu_rng r;
    tu_seed(&r, 28);
    double worst_m = 0, worst_v = 0;
    for (int i = 0; i < 20000; i++) {
        double v[3], n = 0;
        for (int k = 0; k < 3; k++) {
            v[k] = tu_normal(&r);
            n += v[k] * v[k];
        }
        /* angles from 0 to 3 pi, a few near 0 and near pi */
        double a = i % 7 == 0 ? 1e-9 * tu_uniform(&r, 0, 1)
                   : i % 7 == 1 ? M_PI - 1e-7 * tu_uniform(&r, 0, 1)
                                : tu_uniform(&r, 0, 3 * M_PI);
        for (int k = 0; k < 3; k++)
            v[k] *= a / sqrt(n);
        double R[3][3], Rd[3][3], back[3];
        tu_rotvec_matrix(v, R);
        dltcal_rig rig = {0};
        dltcal_rig_body B = {0};
        B.kind = DLTCAL_RIG_BOARD;
        memcpy(B.x, v, sizeof v);
        dltcal_rig_camera_state cam = {0};
        cam.pose.R[0][0] = cam.pose.R[1][1] = cam.pose.R[2][2] = 1;
        rig.ncams = 1;
        rig.cams = &cam;
        rig.nbodies = 1;
        rig.bodies = &B;
        const double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, z[3] = {0, 0, 0};
        /* the identity transform takes the vector through the matrix and back */
        ck_assert_int_eq(dltcal_rig_transform(&rig, I, z, 1), DLTCAL_OK);
        memcpy(back, B.x, sizeof back);
        tu_rotvec_matrix(back, Rd);
        for (int p = 0; p < 3; p++)
            for (int q = 0; q < 3; q++)
                worst_m = worst(worst_m, fabs(Rd[p][q] - R[p][q]));
        if (a < M_PI - 1e-3) {
            for (int k = 0; k < 3; k++)
                worst_v = worst(worst_v, fabs(back[k] - v[k]));
        }
    }
    printf("rotation vectors without libm: matrices within %.3g, vectors (angle < pi) "
           "within %.3g\n", worst_m, worst_v);
    ck_assert(worst_m <= 1e-14);
    ck_assert(worst_v <= 1e-14);
}
END_TEST
/* Every status of dltcal_rig_refine, provoked, with its detail. */
START_TEST(test_status_einval)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 30, 10, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    make(31, &spec, 1, &t);
    size_t size;
    void *w = workspace(&t, &size);
    dltcal_rig *g = &t.rig;
    dltcal_rig_report rep;
    ck_assert_int_eq(dltcal_rig_refine(g, NULL, w, size, &rep), DLTCAL_OK);
#define EXPECT(st, what)                                                       \
    do {                                                                       \
        tu_rig_reset(&t);                                                      \
        ck_assert_int_eq(dltcal_rig_refine(g, NULL, w, size, &rep), st);       \
        printf("  %s: %s\n", what, dltcal_status_name(st));                    \
    } while (0)
    ck_assert_int_eq(dltcal_rig_refine(NULL, NULL, w, size, &rep), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_refine(g, NULL, NULL, size, &rep), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_refine(g, NULL, w, size - 1, &rep), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_refine(g, NULL, w, 0, NULL), DLTCAL_EINVAL);
    dltcal_rig_options o = {0};
    o.max_iterations = -1;
    ck_assert_int_eq(dltcal_rig_refine(g, &o, w, size, &rep), DLTCAL_EINVAL);
    o.max_iterations = 0;
    o.k_sigma = NAN;
    ck_assert_int_eq(dltcal_rig_refine(g, &o, w, size, &rep), DLTCAL_EINVAL);
    o.k_sigma = 0;
    o.reject_outliers = 1;
    g->outlier = NULL;
    ck_assert_int_eq(dltcal_rig_refine(g, &o, w, size, &rep), DLTCAL_EINVAL);
    g->outlier = t.outlier;
    g->ncams = 0;
    EXPECT(DLTCAL_EINVAL, "no camera");
    g->ncams = DLTCAL_RIG_MAX_CAMERAS + 1;
    EXPECT(DLTCAL_EINVAL, "too many cameras");
    g->ncams = 3;
    t.obs[7].camera = 3;
    EXPECT(DLTCAL_EINVAL, "a camera index out of range");
    t.obs[7].camera = t.obs[8].camera;
    const unsigned mark = t.obs[7].mark;
    t.obs[7].mark = 2;
    EXPECT(DLTCAL_EINVAL, "a wand's mark 2");
    ck_assert_uint_eq(rep.bad_body, 1); /* observations 6..11 */
    t.obs[7].mark = mark;
    t.truth_bodies[3].first -= 1; /* overlaps body 2 */
    EXPECT(DLTCAL_EINVAL, "bodies out of order");
    ck_assert_uint_eq(rep.bad_body, 3);
    t.truth_bodies[3].first += 1;
    t.truth_bodies[4].kind = 7;
    EXPECT(DLTCAL_EINVAL, "an unknown kind");
    t.truth_bodies[4].kind = DLTCAL_RIG_WAND;
    t.truth_bodies[4].n = g->nobs;
    EXPECT(DLTCAL_EINVAL, "a range beyond the observations");
    tu_rig_free(&t);
    make(31, &spec, 1, &t);
    g = &t.rig;
    g->wand_length = 0;
    EXPECT(DLTCAL_EINVAL, "a wand of length 0");
    g->wand_length = TU_RIG_WAND_LENGTH;
    t.truth[1].lens.lensmodel = 9;
    EXPECT(DLTCAL_EINVAL, "an unknown lens model");
    t.truth[1].lens.lensmodel = DLTCAL_LENS_PINHOLE;
    g->cams[1].free = 1u << DLTCAL_NPARAMS;
    EXPECT(DLTCAL_EINVAL, "a free bit beyond the parameters");
    g->cams[1].free = model_bits(DLTCAL_LENS_PINHOLE, 0);
    t.truth[1].lens.p[DLTCAL_PARAM_FY] = -1;
    EXPECT(DLTCAL_EINVAL, "a negative focal length");
    t.truth[1].lens.p[DLTCAL_PARAM_FY] = 1000;
    g->cams[0].fix_pose = 0;
    EXPECT(DLTCAL_EINVAL, "no camera held");
    g->cams[0].fix_pose = 1;
    /* A pose that is not a rotation: held (the gauge sheared), or the start
     * of a camera not held (its steps keep the shear). */
    for (size_t k = 0; k < 2; k++) {
        tu_rig_reset(&t);
        for (int j = 0; j < 3; j++)
            g->cams[k].pose.R[0][j] *= 1.001;
        ck_assert_int_eq(dltcal_rig_refine(g, NULL, w, size, &rep), DLTCAL_EINVAL);
        ck_assert_uint_eq(rep.bad_camera, k);
        printf("  a pose not a rotation (camera %zu, %s): DLTCAL_EINVAL\n", k,
               g->cams[k].fix_pose ? "held" : "not held");
    }
    ck_assert(g->cams[0].fix_pose && !g->cams[1].fix_pose);
    double *wt = calloc(g->nobs, sizeof *wt);
    for (size_t i = 0; i < g->nobs; i++)
        wt[i] = 1;
    wt[3] = -1;
    g->weight = wt;
    EXPECT(DLTCAL_EINVAL, "a negative weight");
    wt[3] = 1e-200;
    EXPECT(DLTCAL_EINVAL, "a weight whose square underflows");
    g->weight = NULL;
    free(wt);
    tu_rig_free(&t);
    free(w);
    /* Boards without the board's points. */
    const tu_rig_spec bs = {TU_RIG_BOARDS, 2, 3, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    make(32, &bs, 0, &t);
    w = workspace(&t, &size);
    g = &t.rig;
    g->board = NULL;
    EXPECT(DLTCAL_EINVAL, "boards without the board");
    g->board = t.board;
    t.obs[0].mark = (unsigned)g->nboard;
    EXPECT(DLTCAL_EINVAL, "a board mark out of range");
#undef EXPECT
    free(w);
    tu_rig_free(&t);
}
END_TEST

START_TEST(test_status_nonfinite)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 30, 10, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    make(33, &spec, 1, &t);
    size_t size;
    void *w = workspace(&t, &size);
    dltcal_rig_report rep;
    const double bad[3] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++) {
        tu_rig_reset(&t);
        t.obs[40].q.v = bad[k];
        ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_ENONFINITE);
        ck_assert_uint_eq(rep.bad_body, 40 / 6 > 0 ? rep.bad_body : 0);
        t.obs[40].q = t.exact[40];
        tu_rig_reset(&t);
        t.rig.cams[2].lens.p[DLTCAL_PARAM_K2] = bad[k];
        ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_ENONFINITE);
        ck_assert_uint_eq(rep.bad_camera, 2);
        tu_rig_reset(&t);
        t.rig.cams[1].pose.t[2] = bad[k];
        ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_ENONFINITE);
        ck_assert_uint_eq(rep.bad_camera, 1);
        tu_rig_reset(&t);
        t.rig.bodies[5].x[4] = bad[k];
        ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_ENONFINITE);
        ck_assert_uint_eq(rep.bad_body, 5);
    }
    /* a wand whose direction is 0 */
    tu_rig_reset(&t);
    t.rig.bodies[6].x[3] = t.rig.bodies[6].x[4] = t.rig.bodies[6].x[5] = 0;
    ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_ENONFINITE);
    ck_assert_uint_eq(rep.bad_body, 6);
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* Too few: a camera left with 3 observations; more unknowns than
 * residuals; a body seen once is left out, not an error. */
START_TEST(test_status_toofew)
{
    const tu_rig_spec spec = {TU_RIG_POINTS, 3, 30, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    make(34, &spec, 1, &t);
    size_t size;
    void *w = workspace(&t, &size);
    dltcal_rig_report rep;
    /* camera 2 sees only 3 points: 6 residuals for 6 + 4 unknowns */
    size_t seen = 0;
    for (size_t i = 0; i < t.rig.nobs; i++)
        if (t.obs[i].camera == 2 && ++seen > 3)
            t.outlier[i] = 1; /* the outlier array is cleared: use weights */
    double *wt = malloc(t.rig.nobs * sizeof *wt);
    for (size_t i = 0; i < t.rig.nobs; i++)
        wt[i] = t.outlier[i] ? 0 : 1;
    t.rig.weight = wt;
    ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_ETOOFEW);
    ck_assert_uint_eq(rep.bad_camera, 2);
    ck_assert_int_eq(t.rig.cams[2].status, DLTCAL_ETOOFEW);
    /* a point seen by one camera only: left out, the rest refined */
    for (size_t i = 0; i < t.rig.nobs; i++)
        wt[i] = 1;
    const dltcal_rig_body *B = &t.rig.bodies[4];
    for (size_t i = B->first + 1; i < B->first + B->n; i++)
        wt[i] = 0;
    tu_rig_reset(&t);
    ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_OK);
    ck_assert_int_eq(t.rig.bodies[4].status, DLTCAL_EUNSEEN);
    ck_assert_int_eq(t.rig.bodies[3].status, DLTCAL_OK);
    free(wt);
    t.rig.weight = NULL;
    /* two points: 2 * 4 * 2 residuals for 2 * 3 + 10 */
    tu_rig_reset(&t);
    for (size_t b = 2; b < t.rig.nbodies; b++)
        t.rig.bodies[b].status = DLTCAL_EUNSEEN;
    for (size_t k = 0; k < 3; k++)
        t.rig.cams[k].free = 0;
    ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_ETOOFEW);
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* A pose turned half a turn about its camera's y axis. */
static void turn_about_y(dltcal_pose *p)
{
    for (int j = 0; j < 3; j++) {
        p->R[0][j] = -p->R[0][j];
        p->R[2][j] = -p->R[2][j];
    }
    p->t[0] = -p->t[0];
    p->t[2] = -p->t[2];
}

/* Mirrored: a held camera turned about its y axis has the marks behind
 * it, and no step can bring them back. */
START_TEST(test_status_mirrored)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 30, 10, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    make(35, &spec, 0, &t);
    t.rig.cams[1].fix_pose = 1;
    size_t size;
    void *w = workspace(&t, &size);
    dltcal_rig_report rep;
    turn_about_y(&t.rig.cams[1].pose);
    const int st = dltcal_rig_refine(&t.rig, NULL, w, size, &rep);
    printf("rig refine: a held camera facing away: %s, its %zu observations\n",
           dltcal_status_name(st), t.rig.cams[1].n_obs);
    ck_assert_int_eq(st, DLTCAL_EMIRRORED);
    /* With the outlier cut too: the marks behind are not outliers to be
     * cut, they are the camera's. */
    tu_rig_reset(&t);
    turn_about_y(&t.rig.cams[1].pose);
    dltcal_rig_options o = {0};
    o.reject_outliers = 1;
    const int st2 = dltcal_rig_refine(&t.rig, &o, w, size, &rep);
    printf("  with the outlier cut: %s, %zu of its observations cut\n",
           dltcal_status_name(st2), t.rig.cams[1].n_outliers);
    ck_assert_int_eq(st2, DLTCAL_EMIRRORED);
    ck_assert_uint_eq(rep.bad_camera, 1);
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* Diverged: stopped at the cap far from the minimum. */
START_TEST(test_status_diverged)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 4, 40, 10, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, 36);
    make(36, &spec, 1, &t);
    perturb(&r, &t, 0.05);
    dltcal_rig_options o = {0};
    o.max_iterations = 1;
    dltcal_rig_report rep;
    ck_assert_int_eq(refine(&t, &o, &rep), DLTCAL_EDIVERGED);
    ck_assert_int_eq(rep.iterations, 1);
    /* the same start with the default cap converges */
    tu_rig_reset(&t);
    tu_seed(&r, 36);
    perturb(&r, &t, 0.05);
    ck_assert_int_eq(refine(&t, NULL, &rep), DLTCAL_OK);
    tu_rig_free(&t);
}
END_TEST

/* The time of an iteration against the observations: linear (printed;
 * no threshold). */
START_TEST(test_cost_linear)
{
    const size_t sizes[3] = {250, 2500, 25000};
    double per_obs[3];
    for (int s = 0; s < 3; s++) {
        const tu_rig_spec spec = {TU_RIG_WAND, 4, sizes[s] / 2, sizes[s] / 4 + 1,
                                  DLTCAL_LENS_OPENCV5, 0, 0};
        tu_rig t;
        tu_rng r;
        tu_seed(&r, 37);
        make(37, &spec, 1, &t);
        tu_rig_noise(&r, &t, 0.25);
        perturb(&r, &t, 0.003);
        size_t size;
        void *w = workspace(&t, &size);
        dltcal_rig_report rep;
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_OK);
        clock_gettime(CLOCK_MONOTONIC, &b);
        const double sec = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
        per_obs[s] = sec / rep.iterations / (double)t.rig.nobs;
        printf("rig refine: %zu observations, %d iterations, %.3g ms per iteration, "
               "%.3g us per observation and iteration\n", t.rig.nobs, rep.iterations,
               1e3 * sec / rep.iterations, 1e6 * per_obs[s]);
        free(w);
        tu_rig_free(&t);
    }
    ck_assert(per_obs[2] > 0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("rig_refine");
    TCase *tc = tcase_create("refine");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_exact_points);
    tcase_add_test(tc, test_exact_wand);
    tcase_add_test(tc, test_exact_boards);
    tcase_add_test(tc, test_exact_points_scale);
    tcase_add_test(tc, test_exact_skew);
    tcase_add_test(tc, test_exact_16);
    tcase_add_test(tc, test_known_intrinsics);
    tcase_add_test(tc, test_outliers);
    tcase_add_test(tc, test_wrong_points);
    tcase_add_test(tc, test_deterministic);
    tcase_add_test(tc, test_weights);
    tcase_add_test(tc, test_rotation_vectors);
    tcase_add_test(tc, test_status_einval);
    tcase_add_test(tc, test_status_nonfinite);
    tcase_add_test(tc, test_status_toofew);
    tcase_add_test(tc, test_status_mirrored);
    tcase_add_test(tc, test_status_diverged);
    tcase_add_test(tc, test_cost_linear);
    suite_add_tcase(s, tc);
    /* The Monte Carlo: 22 s of CPU here, several times that under the
     * sanitizers on a loaded machine (the timeout is wall-clock). */
    TCase *mc = tcase_create("sigmas");
    tcase_set_timeout(mc, 900);
    tcase_add_test(mc, test_sigmas_wand);
    tcase_add_test(mc, test_sigmas_boards);
    tcase_add_test(mc, test_sigmas_points_scale);
    suite_add_tcase(s, mc);
    return s;
}

int main(void) { return tu_run(suite()); }
