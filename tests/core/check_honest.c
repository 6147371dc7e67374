/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_honest.c: no calibration path of the core gives a silent wrong
 * answer: a mirrored rig is DLTCAL_EMIRRORED on every path, a consensus of
 * less than half a view is DLTCAL_EOUTLIERS, a plane or a line with gross
 * outliers is judged on its consensus, a gross world outlier is cut, the
 * start that --fix holds is kept, weights that underflow and P or the world
 * at extreme scales are named or handled. The real rigs (Heikkila's, the
 * Georgia Tech photographs: ../shared/data, optional) are tests of their
 * own, a SKIP line each without the data. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dltcal.h"
#include "testutil.h"

#define MAXN 600

typedef struct {
    size_t n;
    double h; /* image height, for the flip */
    dltcal_point3 world[MAXN];
    dltcal_point2 image[MAXN];
    unsigned char outlier[MAXN];
} rig;

/* Heikkila's 3D rig (768x576), or the Georgia Tech pic_a / pic_b (712 rows). */
static int load_rig(const char *dir, int which, rig *r)
{
    char p[512], q[512];
    static double a[5 * MAXN], b[2 * MAXN];
    memset(r, 0, sizeof *r);
    if (which == 0) {
        snprintf(p, sizeof p, "%s/heikkila-oulu/data3d.txt", dir);
        r->n = tu_read_table(p, 5, a, MAXN);
        r->h = 576;
        for (size_t i = 0; i < r->n; i++) {
            r->world[i] = (dltcal_point3){a[5 * i], a[5 * i + 1], a[5 * i + 2]};
            r->image[i] = (dltcal_point2){a[5 * i + 3], a[5 * i + 4]};
        }
        return r->n == 491;
    }
    snprintf(p, sizeof p, "%s/gatech-ps3-dlt/pts3d.txt", dir);
    snprintf(q, sizeof q, "%s/gatech-ps3-dlt/pts2d-pic_%c.txt", dir,
             which == 1 ? 'a' : 'b');
    r->n = tu_read_table(p, 3, a, MAXN);
    const size_t n2 = tu_read_table(q, 2, b, MAXN);
    r->h = 712;
    for (size_t i = 0; i < r->n; i++) {
        r->world[i] = (dltcal_point3){a[3 * i], a[3 * i + 1], a[3 * i + 2]};
        r->image[i] = (dltcal_point2){b[2 * i], b[2 * i + 1]};
    }
    return r->n == 20 && n2 == 20;
}

/* A synthetic 3D rig of n points seen by a random camera, 0.3 px noise. */
static void synthetic_rig(uint64_t seed, size_t n, rig *r, dltcal_camera *cam)
{
    tu_rng g;
    double w, h;
    memset(r, 0, sizeof *r);
    tu_seed(&g, seed);
    tu_random_camera(&g, 0, cam, &w, &h);
    tu_points_in_view(&g, cam, w, h, n, r->world);
    tu_project_mrcal(cam, n, r->world, r->image);
    tu_add_noise(&g, 0.3, n, r->image);
    r->n = n;
    r->h = h;
}

static void flip(rig *r)
{
    for (size_t i = 0; i < r->n; i++)
        r->image[i].v = r->h - 1 - r->image[i].v;
}

static dltcal_lens_view view_of(rig *r)
{
    dltcal_lens_view v;
    memset(&v, 0, sizeof v);
    v.n = r->n;
    v.world = r->world;
    v.image = r->image;
    v.outlier = r->outlier;
    return v;
}

/* Every path, on one rig: the pinhole (refined and not), the lens
 * calibration with and without outlier rejection, pinhole and OPENCV4.
 * Each must give want. */
static void every_path(rig *r, int want, const char *what)
{
    dltcal_options po = {0};
    dltcal_camera cam;
    for (int nr = 0; nr < 2; nr++) {
        po.no_refine = nr;
        const int st = dltcal_calibrate(r->n, r->world, r->image, &po, &cam, NULL);
        ck_assert_msg(st == want, "%s: dltcal_calibrate no_refine %d: %s", what, nr,
                      dltcal_status_name(st));
    }
    for (int k = 0; k < 4; k++) {
        dltcal_lens_options o = {0};
        o.reject_outliers = k & 1;
        o.lensmodel = k & 2 ? DLTCAL_LENS_OPENCV4 : DLTCAL_LENS_PINHOLE;
        dltcal_lens_view v = view_of(r);
        dltcal_lens lens;
        const int st = dltcal_calibrate_lens(1, &v, &o, &lens, NULL);
        ck_assert_msg(st == want, "%s: calibrate_lens reject %d model %d: %s", what,
                      k & 1, k >> 1, dltcal_status_name(st));
    }
}

/* Item 1: y-flipped copies of the real rigs, alone and pooled. */
START_TEST(test_mirrored_real)
{
    const char *dir = tu_data_dir();
    static rig r[3];
    static const char *const names[3] = {"heikkila", "pic_a", "pic_b"};
    for (int k = 0; k < 3; k++) {
        ck_assert(load_rig(dir, k, &r[k]));
        every_path(&r[k], DLTCAL_OK, names[k]);
        flip(&r[k]);
        every_path(&r[k], DLTCAL_EMIRRORED, names[k]);
    }
    /* Pooled (--shared-intrinsics): every view is mirrored. */
    for (int k = 0; k < 4; k++) {
        dltcal_lens_view v[3] = {view_of(&r[0]), view_of(&r[1]), view_of(&r[2])};
        dltcal_lens_options o = {0};
        dltcal_lens lens;
        o.reject_outliers = k & 1;
        o.skip_bad_views = 1;
        o.lensmodel = k & 2 ? DLTCAL_LENS_OPENCV4 : DLTCAL_LENS_PINHOLE;
        ck_assert_int_eq(dltcal_calibrate_lens(3, v, &o, &lens, NULL), DLTCAL_EMIRRORED);
        for (int j = 0; j < 3; j++)
            ck_assert_int_eq(v[j].status, DLTCAL_EMIRRORED);
    }
}
END_TEST

/* Item 1: synthetic rigs, 300 points (the fx 4195 came from one). */
START_TEST(test_mirrored_synthetic)
{
    static rig r;
    dltcal_camera cam;
    for (uint64_t seed = 1; seed <= 12; seed++) {
        char what[64];
        snprintf(what, sizeof what, "seed %llu", (unsigned long long)seed);
        synthetic_rig(seed, 300, &r, &cam);
        every_path(&r, DLTCAL_OK, what);
        flip(&r);
        every_path(&r, DLTCAL_EMIRRORED, what);
    }
}
END_TEST

/* Item 1: a consensus of less than half the view is reported. */
START_TEST(test_consensus_below_half)
{
    static rig r;
    dltcal_camera cam;
    tu_rng g;
    tu_seed(&g, 99);
    synthetic_rig(7, 200, &r, &cam);
    for (size_t i = 0; i < 120; i++) /* 60 % of the pixels anywhere */
        r.image[i] = (dltcal_point2){tu_uniform(&g, 0, 2000), tu_uniform(&g, 0, 2000)};
    dltcal_lens_options o = {0};
    o.reject_outliers = 1;
    dltcal_lens_view v = view_of(&r);
    dltcal_lens lens;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &o, &lens, &rep), DLTCAL_EOUTLIERS);
    ck_assert_uint_eq(rep.bad_view, 0);
    ck_assert_str_eq(dltcal_status_name(DLTCAL_EOUTLIERS), "too-many-outliers");
    /* 30 % are rejected as before. */
    synthetic_rig(7, 200, &r, &cam);
    for (size_t i = 0; i < 60; i++)
        r.image[i] = (dltcal_point2){tu_uniform(&g, 0, 2000), tu_uniform(&g, 0, 2000)};
    v = view_of(&r);
    ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &o, &lens, &rep), DLTCAL_OK);
    ck_assert_uint_ge(rep.n_outliers, 55);
}
END_TEST

/* Item 1: the same for the planar method: a 10 x 10 board in 3 views, the
 * second with 60 % of its pixels anywhere. */
START_TEST(test_consensus_below_half_planar)
{
    static rig r[3];
    tu_rng g;
    tu_seed(&g, 42);
    for (int j = 0; j < 3; j++) {
        const double a = 0.3 * (j - 1), b = 0.2 * (j == 1);
        dltcal_camera cam = {800, 810, 0, 320, 240,
                             {{cos(a), 0, sin(a)},
                              {sin(a) * sin(b), cos(b), -cos(a) * sin(b)},
                              {-sin(a) * cos(b), sin(b), cos(a) * cos(b)}},
                             {-0.45, -0.45, 2.5}};
        r[j].n = 100;
        for (size_t i = 0; i < 100; i++)
            r[j].world[i] = (dltcal_point3){0.1 * (double)(i % 10), 0.1 * (double)(i / 10), 0};
        tu_project_mrcal(&cam, 100, r[j].world, r[j].image);
        tu_add_noise(&g, 0.3, 100, r[j].image);
    }
    for (size_t i = 0; i < 60; i++)
        r[1].image[i] = (dltcal_point2){tu_uniform(&g, 0, 640), tu_uniform(&g, 0, 480)};
    dltcal_lens_view v[3] = {view_of(&r[0]), view_of(&r[1]), view_of(&r[2])};
    dltcal_lens_options o = {0};
    o.reject_outliers = 1;
    dltcal_lens lens;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_planar(3, v, &o, &lens, &rep), DLTCAL_EOUTLIERS);
    ck_assert_uint_eq(rep.bad_view, 1);
    ck_assert_int_eq(v[1].status, DLTCAL_EOUTLIERS);
}
END_TEST

static int calibrate_robust(rig *r, dltcal_lensmodel model, dltcal_lens *lens,
                            dltcal_lens_report *rep);

/* The robust path judges the target on RANSAC's consensus: a synthetic
 * view of 300 points flattened onto the plane (dim 2) or the line (dim 1)
 * through its first points, 0.3 px noise. */
static void flat_rig(uint64_t seed, int dim, rig *r)
{
    dltcal_camera cam;
    tu_rng g;
    synthetic_rig(seed, 300, r, &cam);
    tu_seed(&g, seed + 1000);
    const dltcal_point3 a = r->world[0], b = r->world[1], c = r->world[2];
    for (size_t i = 0; i < r->n; i++) {
        const double s = tu_uniform(&g, 0, 1), t = dim == 2 ? tu_uniform(&g, 0, 1) : 0;
        r->world[i] = (dltcal_point3){a.x + s * (b.x - a.x) + t * (c.x - a.x),
                                      a.y + s * (b.y - a.y) + t * (c.y - a.y),
                                      a.z + s * (b.z - a.z) + t * (c.z - a.z)};
    }
    tu_project_mrcal(&cam, r->n, r->world, r->image);
    tu_add_noise(&g, 0.3, r->n, r->image);
}

/* Five gross outliers: world points thrown up to 3 target sizes off,
 * their pixels kept (kind 0), or pixels moved 300 px (kind 1). */
static void plant_outliers(rig *r, uint64_t seed, int kind)
{
    tu_rng g;
    tu_seed(&g, seed);
    const double size = fabs(r->world[1].x - r->world[0].x) +
                        fabs(r->world[1].y - r->world[0].y) +
                        fabs(r->world[1].z - r->world[0].z);
    for (size_t k = 0; k < 5; k++) {
        const size_t i = 11 + 37 * k;
        if (kind == 1) {
            r->image[i].u += 300;
            r->image[i].v -= 200;
            continue;
        }
        r->world[i].x += size * tu_uniform(&g, -3, 3);
        r->world[i].y += size * tu_uniform(&g, -3, 3);
        r->world[i].z += size * tu_uniform(&g, -3, 3);
    }
}

/* The robust lens calibration (pinhole and OPENCV4) of r gives want. */
static void robust_gives(rig *r, int want, const char *what)
{
    for (int m = 0; m < 2; m++) {
        dltcal_lens lens;
        dltcal_lens_report rep;
        const int st = calibrate_robust(r, m ? DLTCAL_LENS_OPENCV4 : DLTCAL_LENS_PINHOLE,
                                        &lens, &rep);
        ck_assert_msg(st == want, "%s, model %d: %s, not %s", what, m,
                      dltcal_status_name(st), dltcal_status_name(want));
    }
}

/* A plane or a line with a few gross outliers: the status the non-robust
 * path gives the same target without them (measured before the fix: a
 * plane with world outliers came back ok or singular, a line mirrored). */
START_TEST(test_degenerate_consensus)
{
    static rig r;
    char what[96];
    for (int dim = 1; dim <= 2; dim++)
        for (uint64_t seed = 1; seed <= 4; seed++) {
            flat_rig(seed, dim, &r);
            dltcal_camera cam;
            dltcal_options po = {0};
            const int clean = dltcal_calibrate(r.n, r.world, r.image, &po, &cam, NULL);
            ck_assert_int_eq(clean, DLTCAL_ECOPLANAR);
            for (int kind = 0; kind < 2; kind++) {
                flat_rig(seed, dim, &r);
                plant_outliers(&r, seed, kind);
                snprintf(what, sizeof what, "%s, seed %llu, %s outliers",
                         dim == 2 ? "plane" : "line", (unsigned long long)seed,
                         kind ? "pixel" : "world");
                robust_gives(&r, clean, what);
            }
        }
}
END_TEST

/* Good rigs with the same outliers are not judged degenerate (the whole
 * view's DLT calls them coplanar), and the outliers are found. */
START_TEST(test_good_consensus)
{
    static rig r;
    dltcal_camera cam;
    for (uint64_t seed = 1; seed <= 4; seed++)
        for (int kind = 0; kind < 2; kind++) {
            synthetic_rig(seed, 300, &r, &cam);
            plant_outliers(&r, seed, kind);
            robust_gives(&r, DLTCAL_OK, "synthetic rig with outliers");
            for (size_t k = 0; k < 5; k++)
                ck_assert_int_eq(r.outlier[11 + 37 * k], 1);
        }
}
END_TEST

/* The same on the real rigs: a world point sent to 1e10, a pixel moved. */
START_TEST(test_good_consensus_real)
{
    static rig r;
    const char *dir = tu_data_dir();
    static const char *const names[3] = {"heikkila", "pic_a", "pic_b"};
    for (int k = 0; k < 3; k++) {
        ck_assert(load_rig(dir, k, &r));
        const double x = r.world[3].x;
        r.world[3].x = 1e10; /* and pixel 5 moved 300 px */
        r.image[5].u += 300;
        robust_gives(&r, DLTCAL_OK, names[k]);
        ck_assert(r.outlier[3] && r.outlier[5]);
        r.world[3].x = x;
    }
}
END_TEST

/* Item 3: lens calibration of r with outliers rejected. */
static int calibrate_robust(rig *r, dltcal_lensmodel model, dltcal_lens *lens,
                            dltcal_lens_report *rep)
{
    dltcal_lens_options o = {0};
    o.reject_outliers = 1;
    o.lensmodel = model;
    dltcal_lens_view v = view_of(r);
    return dltcal_calibrate_lens(1, &v, &o, lens, rep);
}

/* Item 3: row k's X planted at big must give the answer without row k. */
static void gross_outlier(const rig *base, size_t k, dltcal_lensmodel model,
                          const char *what)
{
    static rig without, with;
    without = *base;
    memmove(&without.world[k], &without.world[k + 1],
            (base->n - k - 1) * sizeof without.world[0]);
    memmove(&without.image[k], &without.image[k + 1],
            (base->n - k - 1) * sizeof without.image[0]);
    without.n--;
    dltcal_lens l0, l1;
    dltcal_lens_report r0, r1;
    ck_assert_int_eq(calibrate_robust(&without, model, &l0, &r0), DLTCAL_OK);
    static const double bigs[3] = {1e10, 1e15, 1e300};
    for (int b = 0; b < 3; b++) {
        with = *base;
        with.world[k].x = bigs[b];
        const int st = calibrate_robust(&with, model, &l1, &r1);
        ck_assert_msg(st == DLTCAL_OK, "%s, X = %g: %s", what, bigs[b],
                      dltcal_status_name(st));
        ck_assert_msg(with.outlier[k] == 1, "%s: the outlier was kept", what);
        ck_assert_uint_eq(r1.n_outliers, r0.n_outliers + 1);
        const int np = dltcal_lensmodel_nparams(model);
        for (int p = 0; p < np; p++) {
            const double d = fabs(l1.p[p] - l0.p[p]) / (fabs(l0.p[p]) + 1e-3);
            ck_assert_msg(d <= 1e-7, "%s, X = %g: %s %.17g vs %.17g", what, bigs[b],
                          dltcal_param_name(p), l1.p[p], l0.p[p]);
            const double s = fabs(r1.sigma[p] - r0.sigma[p]) / r0.sigma[p];
            ck_assert_msg(s <= 1e-5, "%s, X = %g: sigma %s %g vs %g", what, bigs[b],
                          dltcal_param_name(p), r1.sigma[p], r0.sigma[p]);
        }
        ck_assert(fabs(r1.rms_px - r0.rms_px) <= 1e-7 * r0.rms_px);
    }
}

START_TEST(test_gross_world_outlier)
{
    static rig r;
    dltcal_camera cam;
    synthetic_rig(3, 575, &r, &cam);
    gross_outlier(&r, 4, DLTCAL_LENS_PINHOLE, "synthetic pinhole");
    gross_outlier(&r, 300, DLTCAL_LENS_OPENCV4, "synthetic opencv4");
}
END_TEST

START_TEST(test_gross_world_outlier_real)
{
    static rig r;
    ck_assert(load_rig(tu_data_dir(), 0, &r));
    gross_outlier(&r, 4, DLTCAL_LENS_PINHOLE, "heikkila pinhole");
    gross_outlier(&r, 4, DLTCAL_LENS_OPENCV4, "heikkila opencv4");
}
END_TEST

/* Item 7: what opt->fixed holds: with outliers rejected the pinhole refined
 * on RANSAC's inliers, without them the DLT. */
START_TEST(test_fixed_start)
{
    static rig r;
    dltcal_camera cam, dlt;
    synthetic_rig(5, 300, &r, &cam);
    dltcal_options po = {0};
    po.no_refine = 1;
    ck_assert_int_eq(dltcal_calibrate(r.n, r.world, r.image, &po, &dlt, NULL), DLTCAL_OK);
    dltcal_lens pin, held;
    ck_assert_int_eq(calibrate_robust(&r, DLTCAL_LENS_PINHOLE, &pin, NULL), DLTCAL_OK);
    const unsigned four = 1u << DLTCAL_PARAM_FX | 1u << DLTCAL_PARAM_FY |
                          1u << DLTCAL_PARAM_CX | 1u << DLTCAL_PARAM_CY;
    for (int reject = 0; reject < 2; reject++) {
        dltcal_lens_options o = {0};
        o.reject_outliers = reject;
        o.lensmodel = DLTCAL_LENS_OPENCV4;
        o.fixed = four;
        dltcal_lens_view v = view_of(&r);
        ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &o, &held, NULL), DLTCAL_OK);
        const double want[4] = {reject ? pin.p[0] : dlt.fx, reject ? pin.p[1] : dlt.fy,
                                reject ? pin.p[2] : dlt.cx, reject ? pin.p[3] : dlt.cy};
        for (int p = 0; p < 4; p++)
            ck_assert_msg(fabs(held.p[p] - want[p]) <= 1e-6 * fabs(want[p]),
                          "reject %d: %s %.12g, wanted %.12g", reject,
                          dltcal_param_name(p), held.p[p], want[p]);
    }
    ck_assert(fabs(pin.p[0] - dlt.fx) > 1e-6 * dlt.fx); /* the two differ */
}
END_TEST

/* Item 18: weights that vanish, and a view without points. */
START_TEST(test_weights_underflow)
{
    static rig r;
    static double w[MAXN];
    dltcal_camera cam;
    synthetic_rig(11, 100, &r, &cam);
    dltcal_lens_options o = {0};
    dltcal_lens lens;
    for (int k = 0; k < 3; k++) {
        for (size_t i = 0; i < r.n; i++)
            w[i] = k == 0 ? ldexp(1, -1075) : k == 1 ? 1e-160 : 1;
        dltcal_lens_view v = view_of(&r);
        v.weight = w;
        const int want = k == 0 ? DLTCAL_ETOOFEW : k == 1 ? DLTCAL_EINVAL : DLTCAL_OK;
        ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &o, &lens, NULL), want);
    }
    dltcal_lens_view empty;
    memset(&empty, 0, sizeof empty);
    ck_assert_int_eq(dltcal_calibrate_lens(1, &empty, &o, &lens, NULL), DLTCAL_ETOOFEW);
    o.reject_outliers = 1;
    ck_assert_int_eq(dltcal_calibrate_planar(1, &empty, &o, &lens, NULL), DLTCAL_ETOOFEW);
}
END_TEST

/* Item 17: one board at level 0 among boards at level 8 (weights 1 and
 * 1/256, the same 0.3 px noise): its weighted residuals are 256 times the
 * others', so the cut takes most of its points. With skip_bad_views (as
 * dltcal calibrate runs) that view alone is too-many-outliers and the others
 * are calibrated; measured before: the whole calibration failed. */
START_TEST(test_one_level_among_others)
{
    enum { NV = 8 };
    static rig r[NV];
    static double w[NV][100];
    tu_rng g;
    tu_seed(&g, 17);
    dltcal_lens_view v[NV];
    for (int j = 0; j < NV; j++) {
        const double a = 0.3 * (j % 3 - 1), b = 0.25 * ((j / 3) % 3 - 1) + 0.05 * j;
        dltcal_camera cam = {800, 810, 0, 320, 240,
                             {{cos(a), 0, sin(a)},
                              {sin(a) * sin(b), cos(b), -cos(a) * sin(b)},
                              {-sin(a) * cos(b), sin(b), cos(a) * cos(b)}},
                             {-0.45, -0.45, 2.5}};
        r[j].n = 100;
        for (size_t i = 0; i < 100; i++) {
            r[j].world[i] = (dltcal_point3){0.1 * (double)(i % 10), 0.1 * (double)(i / 10), 0};
            w[j][i] = j == 0 ? 1 : 1.0 / 256;
        }
        tu_project_mrcal(&cam, 100, r[j].world, r[j].image);
        tu_add_noise(&g, 0.3, 100, r[j].image);
    }
    for (int skip = 0; skip < 2; skip++) {
        for (int j = 0; j < NV; j++) {
            v[j] = view_of(&r[j]);
            v[j].weight = w[j];
        }
        dltcal_lens_options o = {0};
        o.reject_outliers = 1;
        o.skip_bad_views = skip;
        dltcal_lens lens;
        dltcal_lens_report rep;
        const int st = dltcal_calibrate_planar(NV, v, &o, &lens, &rep);
        if (!skip) {
            ck_assert_int_eq(st, DLTCAL_EOUTLIERS);
            ck_assert_uint_eq(rep.bad_view, 0);
            continue;
        }
        ck_assert_msg(st == DLTCAL_OK, "%s", dltcal_status_name(st));
        ck_assert_int_eq(v[0].status, DLTCAL_EOUTLIERS);
        for (int j = 1; j < NV; j++)
            ck_assert_int_eq(v[j].status, DLTCAL_OK);
        ck_assert(fabs(lens.p[DLTCAL_PARAM_FX] - 800) <= 8);
        ck_assert(fabs(lens.p[DLTCAL_PARAM_FY] - 810) <= 8);
    }
}
END_TEST

/* Item 20: dltcal_decompose at any non-zero finite scale. */
START_TEST(test_decompose_scales)
{
    tu_rng g;
    tu_seed(&g, 20);
    static const double scales[] = {1e-300, 1e-200, 1e-110, 1e-103, 1e103,
                                    1e110, 1e200, 1e300, -1e-250, -1e250};
    for (int trial = 0; trial < 20; trial++) {
        dltcal_camera cam, ref, got;
        tu_random_camera(&g, 1, &cam, NULL, NULL);
        dltcal_projection P, S;
        dltcal_compose(&cam, &P);
        ck_assert_int_eq(dltcal_decompose(&P, &ref, NULL), DLTCAL_OK);
        for (size_t k = 0; k < sizeof scales / sizeof scales[0]; k++) {
            for (int i = 0; i < 12; i++)
                S.m[i / 4][i % 4] = P.m[i / 4][i % 4] * scales[k];
            ck_assert_int_eq(dltcal_decompose(&S, &got, NULL), DLTCAL_OK);
            const double e = tu_camera_err(&got, &ref);
            ck_assert_msg(e <= 1e-12, "scale %g: error %g", scales[k], e);
        }
    }
}
END_TEST

/* Item 20: the world's documented range, 1e-140 to 1e140 (its spread), on
 * every path; beyond, refused. */
START_TEST(test_world_scales)
{
    static rig r, s;
    dltcal_camera cam;
    synthetic_rig(13, 200, &r, &cam);
    static const double scales[] = {1e-135, 1e-120, 1e120, 1e135};
    for (int k = 0; k < 4; k++) {
        dltcal_lens_options o = {0};
        o.reject_outliers = k & 1;
        o.lensmodel = k & 2 ? DLTCAL_LENS_OPENCV4 : DLTCAL_LENS_PINHOLE;
        dltcal_lens ref, got;
        dltcal_lens_view v = view_of(&r);
        ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &o, &ref, NULL), DLTCAL_OK);
        for (size_t j = 0; j < sizeof scales / sizeof scales[0]; j++) {
            s = r;
            for (size_t i = 0; i < s.n; i++) {
                s.world[i].x *= scales[j];
                s.world[i].y *= scales[j];
                s.world[i].z *= scales[j];
            }
            v = view_of(&s);
            const int st = dltcal_calibrate_lens(1, &v, &o, &got, NULL);
            ck_assert_msg(st == DLTCAL_OK, "scale %g, case %d: %s", scales[j], k,
                          dltcal_status_name(st));
            for (int p = 0; p < 4; p++)
                ck_assert_msg(fabs(got.p[p] - ref.p[p]) <= 1e-6 * fabs(ref.p[p]),
                              "scale %g, case %d: %s %.12g vs %.12g", scales[j], k,
                              dltcal_param_name(p), got.p[p], ref.p[p]);
            /* Beyond the range: refused, never a wrong camera. */
            for (int i = 0; i < 2; i++) {
                s = r;
                const double out = i ? 1e145 : 1e-145;
                for (size_t q = 0; q < s.n; q++) {
                    s.world[q].x *= out;
                    s.world[q].y *= out;
                    s.world[q].z *= out;
                }
                v = view_of(&s);
                ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &o, &got, NULL),
                                 DLTCAL_EINVAL);
                dltcal_options po = {0};
                dltcal_camera c;
                ck_assert_int_eq(dltcal_calibrate(s.n, s.world, s.image, &po, &c, NULL),
                                 DLTCAL_EINVAL);
            }
            s = r;
            for (size_t i = 0; i < s.n; i++) {
                s.world[i].x *= scales[j];
                s.world[i].y *= scales[j];
                s.world[i].z *= scales[j];
            }
            dltcal_options po = {0};
            dltcal_camera c;
            ck_assert_int_eq(dltcal_calibrate(s.n, s.world, s.image, &po, &c, NULL),
                             DLTCAL_OK);
            ck_assert(fabs(c.fx - cam.fx) <= 0.05 * cam.fx);
        }
    }
}
END_TEST

/* Whether the real rigs (../shared/data: no licence lets us store them
 * here) are there for test: a SKIP line, counted, for each test left out. */
static int have_rigs(const char *test, int gatech_too)
{
    char what[128];
    snprintf(what, sizeof what, "%s: Heikkila's rig", test);
    if (!tu_need(tu_data("heikkila-oulu/data3d.txt"), what))
        return 0;
    snprintf(what, sizeof what, "%s: the Georgia Tech photographs", test);
    return !gatech_too || tu_need(tu_data("gatech-ps3-dlt/pts3d.txt"), what);
}

static Suite *suite(void)
{
    Suite *s = suite_create("honest");
    TCase *tc = tcase_create("honest");
    tcase_set_timeout(tc, 120);
    if (have_rigs("test_mirrored_real", 1))
        tcase_add_test(tc, test_mirrored_real);
    if (have_rigs("test_good_consensus_real", 1))
        tcase_add_test(tc, test_good_consensus_real);
    if (have_rigs("test_gross_world_outlier_real", 0))
        tcase_add_test(tc, test_gross_world_outlier_real);
    tcase_add_test(tc, test_mirrored_synthetic);
    tcase_add_test(tc, test_consensus_below_half);
    tcase_add_test(tc, test_consensus_below_half_planar);
    tcase_add_test(tc, test_gross_world_outlier);
    tcase_add_test(tc, test_degenerate_consensus);
    tcase_add_test(tc, test_good_consensus);
    tcase_add_test(tc, test_fixed_start);
    tcase_add_test(tc, test_weights_underflow);
    tcase_add_test(tc, test_one_level_among_others);
    tcase_add_test(tc, test_decompose_scales);
    tcase_add_test(tc, test_world_scales);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
