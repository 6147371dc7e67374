/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_estimate.c: dltcal_estimate (src/core/estimate.c and the passes it
 * calls) recovers the P of cameras projected by mrcal, with and without
 * skew, far from the origin as near it, whatever the order of the points;
 * its fast paths (the 4x4 reduction, the SIMD clones, the planarity
 * verdict) give what the full 12x12 path and plain loops give. */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dltcal.h"
#include "dlt.h"
#include "testutil.h"

#define NMAX 500

static dltcal_point3 world[NMAX];
static dltcal_point2 image[NMAX];

/* Core issue, test 1: 1000 seeded random cameras, pixels from
 * mrcal_project, noise-free: the DLT recovers the camera to 1e-9. */
static void recover_many(int with_skew, uint64_t seed)
{
    tu_rng r;
    tu_seed(&r, seed);
    double worst = 0;
    for (int trial = 0; trial < 1000; trial++) {
        dltcal_camera truth, cam;
        double w, h;
        tu_random_camera(&r, with_skew, &truth, &w, &h);
        size_t n = 6 + tu_index(&r, NMAX - 6 + 1);
        tu_points_in_view(&r, &truth, w, h, n, world);
        tu_project_mrcal(&truth, n, world, image);

        dltcal_projection P;
        dltcal_report rep;
        int st = dltcal_estimate(n, world, image, &P, &rep);
        ck_assert_msg(st == DLTCAL_OK, "trial %d n %zu: %s", trial, n,
                      dltcal_strerror(st));
        ck_assert_int_eq(dltcal_decompose(&P, &cam, NULL), DLTCAL_OK);
        double e = tu_camera_err(&cam, &truth);
        ck_assert_msg(e <= 1e-9, "trial %d n %zu: camera error %g (fx %g/%g)",
                      trial, n, e, cam.fx, truth.fx);
        ck_assert_msg(rep.rms_px <= 1e-6, "trial %d: rms %g", trial, rep.rms_px);
        ck_assert_uint_eq(rep.n_behind, 0);
        if (e > worst)
            worst = e;
    }
    printf("  1000 cameras (%s): worst relative error %.2e\n",
           with_skew ? "skewed" : "zero skew", worst);
}

START_TEST(test_mrcal_zero_skew) { recover_many(0, 1); }
END_TEST

START_TEST(test_mrcal_skew) { recover_many(1, 2); }
END_TEST

/* Calibrate takes the same data to the same camera (refinement of exact
 * data must not move it). */
START_TEST(test_calibrate_noise_free)
{
    tu_rng r;
    tu_seed(&r, 3);
    for (int trial = 0; trial < 200; trial++) {
        int skew = trial & 1;
        dltcal_camera truth, cam;
        double w, h;
        tu_random_camera(&r, skew, &truth, &w, &h);
        size_t n = 6 + tu_index(&r, 200);
        tu_points_in_view(&r, &truth, w, h, n, world);
        tu_project_mrcal(&truth, n, world, image);
        dltcal_options opt = {0};
        opt.free_skew = skew;
        dltcal_report rep;
        int st = dltcal_calibrate(n, world, image, &opt, &cam, &rep);
        ck_assert_msg(st == DLTCAL_OK, "trial %d: %s", trial, dltcal_strerror(st));
        double e = tu_camera_err(&cam, &truth);
        ck_assert_msg(e <= 1e-9, "trial %d n %zu skew %d: error %g", trial, n,
                      skew, e);
    }
}
END_TEST

/* Core issue, test 4: the same scenes with the world shifted by UTM-sized
 * offsets, pixels unchanged: the same camera to 1e-6 relative. */
START_TEST(test_far_from_origin)
{
    static const double shift[3] = {6.4e6, 4.5e6, 300};
    static dltcal_point3 shifted[NMAX];
    tu_rng r;
    tu_seed(&r, 4);
    for (int trial = 0; trial < 300; trial++) {
        int skew = trial & 1;
        dltcal_camera truth, a, b;
        double w, h;
        tu_random_camera(&r, skew, &truth, &w, &h);
        size_t n = 6 + tu_index(&r, NMAX - 6 + 1);
        tu_points_in_view(&r, &truth, w, h, n, world);
        tu_project_mrcal(&truth, n, world, image);
        if (trial % 3 == 0)
            tu_add_noise(&r, 0.5, n, image);
        for (size_t i = 0; i < n; i++) {
            shifted[i].x = world[i].x + shift[0];
            shifted[i].y = world[i].y + shift[1];
            shifted[i].z = world[i].z + shift[2];
        }
        for (int pass = 0; pass < 2; pass++) {
            dltcal_projection P;
            int st;
            if (pass == 0) {
                st = dltcal_estimate(n, world, image, &P, NULL);
                ck_assert_int_eq(st, DLTCAL_OK);
                ck_assert_int_eq(dltcal_decompose(&P, &a, NULL), DLTCAL_OK);
                st = dltcal_estimate(n, shifted, image, &P, NULL);
                ck_assert_msg(st == DLTCAL_OK, "trial %d: %s", trial,
                              dltcal_strerror(st));
                ck_assert_int_eq(dltcal_decompose(&P, &b, NULL), DLTCAL_OK);
            } else {
                dltcal_options opt = {0};
                opt.free_skew = skew;
                ck_assert_int_eq(dltcal_calibrate(n, world, image, &opt, &a, NULL),
                                 DLTCAL_OK);
                st = dltcal_calibrate(n, shifted, image, &opt, &b, NULL);
                ck_assert_msg(st == DLTCAL_OK, "trial %d: %s", trial,
                              dltcal_strerror(st));
            }
            /* Same camera: t of the shifted world is t - R shift. */
            double t_back[3];
            for (int k = 0; k < 3; k++)
                t_back[k] = b.t[k] + b.R[k][0] * shift[0] + b.R[k][1] * shift[1] +
                            b.R[k][2] * shift[2];
            for (int k = 0; k < 3; k++)
                b.t[k] = t_back[k];
            double e = tu_camera_err(&b, &a);
            ck_assert_msg(e <= 1e-6, "trial %d pass %d: shifted camera differs by %g",
                          trial, pass, e);
        }
    }
}
END_TEST

/* The moments are summed in a frame taken from the first points; when
 * those are unrepresentative the library sums again in the exact frame.
 * Either way, the order of the points must not matter. */
START_TEST(test_point_order)
{
    static dltcal_point3 w2[NMAX];
    static dltcal_point2 q2[NMAX];
    tu_rng r;
    tu_seed(&r, 5);
    for (int trial = 0; trial < 100; trial++) {
        dltcal_camera truth, a, b;
        double w, h;
        tu_random_camera(&r, 0, &truth, &w, &h);
        size_t n = 100 + tu_index(&r, NMAX - 100);
        tu_points_in_view(&r, &truth, w, h, n, world);
        /* The first 32 points in a tiny cluster at one corner. */
        for (size_t i = 1; i < 32; i++) {
            world[i].x = world[0].x + 1e-3 * tu_uniform(&r, -1, 1);
            world[i].y = world[0].y + 1e-3 * tu_uniform(&r, -1, 1);
            world[i].z = world[0].z + 1e-3 * tu_uniform(&r, -1, 1);
        }
        tu_project_mrcal(&truth, n, world, image);
        tu_add_noise(&r, 0.3, n, image);
        /* The same points in reverse order. */
        for (size_t i = 0; i < n; i++) {
            w2[i] = world[n - 1 - i];
            q2[i] = image[n - 1 - i];
        }
        dltcal_projection P;
        ck_assert_int_eq(dltcal_estimate(n, world, image, &P, NULL), DLTCAL_OK);
        ck_assert_int_eq(dltcal_decompose(&P, &a, NULL), DLTCAL_OK);
        ck_assert_int_eq(dltcal_estimate(n, w2, q2, &P, NULL), DLTCAL_OK);
        ck_assert_int_eq(dltcal_decompose(&P, &b, NULL), DLTCAL_OK);
        double e = tu_camera_err(&a, &b);
        ck_assert_msg(e <= 1e-10, "trial %d: order changes the camera by %g", trial, e);
    }
}
END_TEST

/* The reduction's verdicts (no report) against the 12x12 path's on
 * scenes that reach each of them: 6 to 12 noisy points (some degenerate
 * within the noise), slabs from 0.1 % to 10 % thick (planarity 1e-6 to
 * 1e-2: the reduction judges s9 from 1e-4, the 12x12 path below), and a
 * twisted cubic; tu_estimate compares statuses and P. */
START_TEST(test_reduction_verdicts)
{
    tu_rng r;
    tu_seed(&r, 15);
    int seen[16] = {0};
    for (int trial = 0; trial < 3000; trial++) {
        dltcal_camera cam;
        double w, h;
        tu_random_camera(&r, 0, &cam, &w, &h);
        size_t n = 6 + tu_index(&r, 7);
        tu_points_in_view(&r, &cam, w, h, n, world);
        double thick = pow(10, tu_uniform(&r, -3, -1));
        for (size_t i = 0; trial % 3 == 1 && i < n; i++) /* a slab */
            world[i].z = cam.t[2] + thick * world[i].z;
        for (size_t i = 0; trial % 3 == 2 && i < n; i++) { /* a cubic */
            double t = tu_uniform(&r, -1, 1);
            world[i].x = t, world[i].y = t * t, world[i].z = 3 + t * t * t;
        }
        tu_project_mrcal(&cam, n, world, image);
        tu_add_noise(&r, 0.5, n, image);
        dltcal_projection P;
        seen[-dltcal_estimate(n, world, image, &P, NULL) & 15]++;
    }
    size_t compared;
    double worst = tu_reduction_worst(&compared);
    printf("  3000 hard scenes: %d ok, %d coplanar, %d degenerate, %d mirrored, %d too few; "
           "P of %zu solutions within %.1e of the 12x12 path's\n",
           seen[0], seen[-DLTCAL_ECOPLANAR], seen[-DLTCAL_EDEGENERATE],
           seen[-DLTCAL_EMIRRORED], seen[-DLTCAL_ETOOFEW], compared, worst);
    ck_assert_int_gt(seen[0], 0);
    ck_assert_int_gt(seen[-DLTCAL_ECOPLANAR], 0);
    ck_assert_int_gt(seen[-DLTCAL_EDEGENERATE], 0);
}
END_TEST

/* The moments pass and the depth pass give the same bytes on every
 * instruction set the CPU runs (baseline, AVX2, AVX-512 clones), on
 * partial chunks, one and several blocks; and the moments are the sums
 * a plain loop takes, to rounding. */
START_TEST(test_passes_clones_agree)
{
    enum { N = 5017 };
    static dltcal_point3 w[N];
    static dltcal_point2 q[N];
    static const size_t sizes[] = {6, 7, 33, 255, 256, 257, 2049, N};
    tu_rng r;
    tu_seed(&r, 21);
    dltcal_camera cam;
    tu_noisy_view(&r, 0.5, N, &cam, w, q);
    int ran = 0, ran_depth = 0;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        const size_t n = sizes[s];
        dltcal__norm nm;
        ck_assert_int_eq(dltcal__normalize_exact(n, w, q, &nm), DLTCAL_OK);
        ran = dltcal__moments_clones_agree(n, w, q, &nm);
        ck_assert_msg(ran >= 0, "n %zu: the moments' clones differ", n);
        /* A depth plane through the normalized points: about half behind. */
        const double pn[12] = {0.3, -0.1, 0.2, 0.1, 0.05, 0.4, -0.2, 0.3,
                               0.1, 0.2, 0.9, 0.05};
        ran_depth = dltcal__count_behind_clones_agree(n, w, &nm, pn);
        ck_assert_msg(ran_depth >= 0, "n %zu: the depth pass's clones differ", n);
        const size_t behind = dltcal__count_behind(n, w, &nm, pn);
        ck_assert_msg(n < 33 || (behind > n / 4 && behind < n - n / 4),
                      "n %zu: %zu behind", n, behind);
        /* Against a plain loop. */
        dltcal__moments m;
        dltcal__moments_sum(n, w, q, &nm, &m);
        double ref[4][10] = {{0}}, scale = 0, worst = 0;
        for (size_t i = 0; i < n; i++) {
            const double x = nm.ws * (w[i].x - nm.wc[0]), y = nm.ws * (w[i].y - nm.wc[1]),
                         z = nm.ws * (w[i].z - nm.wc[2]), u = nm.is * (q[i].u - nm.ic[0]),
                         v = nm.is * (q[i].v - nm.ic[1]);
            const double mono[10] = {1, x, y, z, x * x, x * y, x * z, y * y, y * z, z * z};
            const double wt[4] = {1, u, v, u * u + v * v};
            for (int a = 0; a < 4; a++)
                for (int k = 0; k < 10; k++) {
                    ref[a][k] += wt[a] * mono[k];
                    scale += fabs(wt[a] * mono[k]);
                }
        }
        for (int a = 0; a < 4; a++)
            for (int k = 0; k < 10; k++)
            {
                const double d = fabs(m.s[a][k] - ref[a][k]) / scale;
                if (!(d <= worst)) /* NaN too */
                    worst = d;
            }
        ck_assert_msg(worst <= 1e-14 && m.s[0][0] == (double)n, "n %zu: moments off by %g",
                      n, worst);
    }
#ifdef DLTCAL__CLONES
    ck_assert_int_ge(ran, 2); /* with the pass 4 lanes at a time at least */
    ck_assert_int_ge(ran_depth, 1);
#endif
    printf("  moments pass: %d variants run, depth pass: %d clones, the same bytes\n",
           ran, ran_depth);
}
END_TEST

/* The moments pass reads where the arrays lie (on AVX-512, by aligned
 * cache lines under each chunk, shifted into place): every offset of the
 * world and image arrays from a 64-byte boundary (multiples of 8 bytes)
 * gives the bytes of the arrays at offset 0 on every clone and load, and
 * the box; arrays of exactly n points (malloc'd: ASan sees any read past
 * either end) at sizes around the chunks that may take the aligned lines. */
START_TEST(test_moments_any_alignment)
{
    enum { N = 1000, PAD = 128 };
    static dltcal_point3 w[N];
    static dltcal_point2 q[N];
    tu_rng r;
    tu_seed(&r, 23);
    dltcal_camera cam;
    tu_noisy_view(&r, 0.5, N, &cam, w, q);
    dltcal__norm nm;
    ck_assert_int_eq(dltcal__normalize_exact(N, w, q, &nm), DLTCAL_OK);
    dltcal__moments ref, m;
    double rbox[6], box[6];
    dltcal__moments_sum_box(N, w, q, &nm, &ref, rbox);
    unsigned char *rw = malloc(sizeof w + PAD), *rq = malloc(sizeof q + PAD);
    ck_assert(rw && rq);
    unsigned char *bw = rw + (64 - (uintptr_t)rw % 64), *bq = rq + (64 - (uintptr_t)rq % 64);
    int ran = 0;
    for (int kw = 0; kw < 8; kw++)
        for (int kq = 0; kq < 8; kq++) {
            dltcal_point3 *sw = (dltcal_point3 *)(void *)(bw + 8 * kw);
            dltcal_point2 *sq = (dltcal_point2 *)(void *)(bq + 8 * kq);
            memcpy(sw, w, sizeof w);
            memcpy(sq, q, sizeof q);
            dltcal__moments_sum_box(N, sw, sq, &nm, &m, box);
            ck_assert_msg(memcmp(&m, &ref, sizeof m) == 0 && memcmp(box, rbox, sizeof box) == 0,
                          "world at +%d, image at +%d bytes: other sums", 8 * kw, 8 * kq);
            ran = dltcal__moments_clones_agree(N, sw, sq, &nm);
            ck_assert_msg(ran >= 0, "world at +%d, image at +%d bytes: the clones differ",
                          8 * kw, 8 * kq);
        }
    free(rw);
    free(rq);
    static const size_t sizes[] = {63, 64, 65, 95, 96, 97, 127, 128, 129, 255, 256, 257, N};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        const size_t n = sizes[s];
        dltcal_point3 *ew = malloc(n * sizeof *ew);
        dltcal_point2 *eq = malloc(n * sizeof *eq);
        ck_assert(ew && eq);
        memcpy(ew, w, n * sizeof *ew);
        memcpy(eq, q, n * sizeof *eq);
        dltcal__moments_sum_box(n, w, q, &nm, &ref, rbox);
        dltcal__moments_sum_box(n, ew, eq, &nm, &m, box);
        ck_assert_msg(memcmp(&m, &ref, sizeof m) == 0 && memcmp(box, rbox, sizeof box) == 0,
                      "n %zu in arrays of its own: other sums", n);
        ck_assert_int_ge(dltcal__moments_clones_agree(n, ew, eq, &nm), 0);
        free(ew);
        free(eq);
    }
    printf("  moments pass: 64 offsets of the arrays and 13 sizes, %d variants each, "
           "the same bytes\n", ran);
}
END_TEST

/* The planarity the verdict takes without a report (on x86-64 from the
 * roots of the scatter's characteristic polynomial) is on the same side of
 * the three thresholds (0.1: the reduction unpolished; 0.01: thin; 1e-4:
 * the 12x12 path) as the report's
 * (the Jacobi SVD), and within 1e-4 of it (a triple root, the isotropic
 * scatter, is resolved to about eps^(1/3); simple roots far better):
 * scatters of every shape and
 * orientation, at the thresholds, just off them (within and outside the
 * 1e-3 margin), with double and triple eigenvalues, and a plane. */
START_TEST(test_planarity_verdict)
{
    static const double at[] = {0.1, 0.01, 0.3, 1e-3, 1, 1e-4};
    static const double off[] = {0, 1e-7, -1e-7, 5e-4, -5e-4, 2e-3, -2e-3, 0.2, -0.2};
    tu_rng r;
    tu_seed(&r, 33);
    int cases = 0, quick = 0;
    for (size_t a = 0; a < sizeof at / sizeof at[0]; a++)
        for (size_t o = 0; o < sizeof off / sizeof off[0]; o++)
            for (int trial = 0; trial < 40; trial++) {
                const double top = pow(10, tu_uniform(&r, -3, 3));
                const double low = top * at[a] * (1 + off[o]);
                const double mid = trial % 4 == 0   ? low
                                   : trial % 4 == 1 ? top
                                                    : tu_uniform(&r, low, top);
                const double ev[3] = {top, mid, trial % 9 == 8 ? 0 : low};
                double R[3][3];
                tu_random_rotation(&r, R);
                dltcal__moments m;
                dltcal__moments_zero(&m);
                m.s[0][0] = 1 + tu_index(&r, 1000);
                static const int mono[3][3] = {{4, 5, 6}, {5, 7, 8}, {6, 8, 9}};
                for (int i = 0; i < 3; i++)
                    for (int j = i; j < 3; j++) {
                        double c = 0;
                        for (int k = 0; k < 3; k++)
                            c += R[i][k] * ev[k] * R[j][k];
                        m.s[0][mono[i][j]] = c * m.s[0][0];
                    }
                const double exact = dltcal__planarity(&m, 1), q = dltcal__planarity(&m, 0);
                ck_assert_msg((q >= 0.1) == (exact >= 0.1) && (q >= 0.01) == (exact >= 0.01) &&
                                  (q < 0.01) == (exact < 0.01) && (q >= 1e-4) == (exact >= 1e-4),
                              "ev %g %g %g: planarity %.17g, the verdict's %.17g", ev[0], ev[1],
                              ev[2], exact, q);
                ck_assert_msg(fabs(q - exact) <= 1e-4, "%.17g vs %.17g", q,
                              exact);
                quick += q != exact;
                cases++;
            }
    printf("  planarity: %d scatters, the verdict's on the same side of the thresholds; "
           "%d from the roots\n", cases, quick);
#if defined(__x86_64__)
    ck_assert_int_gt(quick, cases / 3);
#endif
}
END_TEST

/* Without a report the cheirality of most views is proved from a box of
 * the points (on x86-64), not by the depth pass: a box with a point behind
 * the camera, or just in front of its centre, never passes for one in
 * front. Noise-free views with 1 to 3 points moved along their rays to
 * behind the centre (the same pixels) are mirrored; moved to 1e-9 to 1e-3
 * of their depth in front of it, ok; both as the 12x12 path says
 * (tu_estimate). */
START_TEST(test_cheirality_box)
{
    tu_rng r;
    tu_seed(&r, 34);
    int mirrored = 0, ok = 0;
    for (int trial = 0; trial < 600; trial++) {
        dltcal_camera cam;
        double w, h;
        tu_random_camera(&r, trial & 1, &cam, &w, &h);
        const size_t n = 7 + tu_index(&r, NMAX - 7);
        tu_points_in_view(&r, &cam, w, h, n, world);
        tu_project_mrcal(&cam, n, world, image);
        double C[3];
        for (int k = 0; k < 3; k++)
            C[k] = -(cam.R[0][k] * cam.t[0] + cam.R[1][k] * cam.t[1] + cam.R[2][k] * cam.t[2]);
        const int behind = trial % 2 == 0;
        const size_t moved = 1 + tu_index(&r, 3), first = tu_index(&r, n - 3);
        for (size_t j = 0; j < moved; j++) { /* distinct points */
            dltcal_point3 *X = &world[first + j];
            const double t = behind ? -tu_uniform(&r, 0.1, 1) : pow(10, tu_uniform(&r, -9, -3));
            X->x = C[0] + t * (X->x - C[0]);
            X->y = C[1] + t * (X->y - C[1]);
            X->z = C[2] + t * (X->z - C[2]);
        }
        dltcal_projection P;
        const int st = tu_estimate(n, world, image, &P, NULL);
        if (behind)
            ck_assert_msg(st == DLTCAL_EMIRRORED || st == DLTCAL_EDEGENERATE ||
                              st == DLTCAL_ECOPLANAR,
                          "trial %d (n %zu): %zu points behind the camera, status %d", trial,
                          n, moved, st);
        mirrored += st == DLTCAL_EMIRRORED;
        ok += st == DLTCAL_OK;
    }
    printf("  points moved behind the camera or next to its centre: %d mirrored, %d ok\n",
           mirrored, ok);
    ck_assert_int_gt(mirrored, 250);
    ck_assert_int_gt(ok, 250);
}
END_TEST

/* The depth pass takes 8 lanes up to 2^17 points and 4 beyond (on
 * x86-64): on both sides of the switch its count is a plain loop's and its
 * clones agree. */
START_TEST(test_depth_pass_sizes)
{
    enum { N = (1 << 17) + 4099 };
    static dltcal_point3 w[N];
    static dltcal_point2 q[N];
    static const size_t sizes[] = {(1 << 17) - 1, 1 << 17, (1 << 17) + 1, N};
    tu_rng r;
    tu_seed(&r, 23);
    dltcal_camera cam;
    double wd, ht;
    tu_random_camera(&r, 0, &cam, &wd, &ht);
    tu_points_in_view(&r, &cam, wd, ht, N, w);
    tu_project_mrcal(&cam, N, w, q);
    dltcal__norm nm;
    ck_assert_int_eq(dltcal__normalize_exact(N, w, q, &nm), DLTCAL_OK);
    const double pn[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0.1, 0.2, 0.9, 0.05};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        const size_t n = sizes[s];
        size_t plain = 0;
        for (size_t i = 0; i < n; i++) {
            const double depth = pn[8] * (nm.ws * (w[i].x - nm.wc[0])) +
                                 pn[9] * (nm.ws * (w[i].y - nm.wc[1])) +
                                 pn[10] * (nm.ws * (w[i].z - nm.wc[2])) + pn[11];
            plain += !(depth > 0);
        }
        const size_t behind = dltcal__count_behind(n, w, &nm, pn);
        ck_assert_msg(behind == plain && plain > n / 4 && plain < n - n / 4,
                      "n %zu: %zu behind, a plain loop %zu", n, behind, plain);
        ck_assert_int_ge(dltcal__count_behind_clones_agree(n, w, &nm, pn), 0);
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("estimate");
    TCase *tc = tcase_create("mrcal");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_mrcal_zero_skew);
    tcase_add_test(tc, test_mrcal_skew);
    tcase_add_test(tc, test_calibrate_noise_free);
    tcase_add_test(tc, test_far_from_origin);
    tcase_add_test(tc, test_point_order);
    tcase_add_test(tc, test_reduction_verdicts);
    tcase_add_test(tc, test_passes_clones_agree);
    tcase_add_test(tc, test_moments_any_alignment);
    tcase_add_test(tc, test_planarity_verdict);
    tcase_add_test(tc, test_depth_pass_sizes);
    tcase_add_test(tc, test_cheirality_box);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
