/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_nullspace.c: the built-in 12x12 solver (nullspace.c), which the
 * firmware uses instead of LAPACK, finds the null vector dgesvd finds, to
 * 1e-12 up to sign, on random systems and on the normalized DLT systems of
 * the core tests' scenes; and the 4x4 reduction (reduced.c) agrees with the
 * 12x12 spectrum. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dltcal.h"
#include "dlt.h"
#include "lapack.h"
#include "linalg.h"
#include "testutil.h"

/* The reference: dgesvd on the row-major a (a copy is decomposed). */
static void reference(const double a[144], double sv[12], double v[144])
{
    double at[144], vt[144], work[256], u[1];
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++)
            at[j * 12 + i] = a[i * 12 + j]; /* column-major */
    int m = 12, ld = 12, one = 1, lwork = 256, info = 0;
    dgesvd_("N", "A", &m, &m, at, &ld, sv, u, &one, vt, &ld, work, &lwork, &info, 1, 1);
    ck_assert_int_eq(info, 0);
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++)
            v[j * 12 + i] = vt[i + 12 * j]; /* column i of v is row i of V^T */
}

/* The distance between the two smallest right singular vectors, up to sign. */
static double null_diff(const double a[144], double *gap)
{
    double work[144], sv_b[12], v_b[144], sv_r[12], v_r[144];
    memcpy(work, a, sizeof work);
    ck_assert_int_eq(dltcal__svd12_builtin(work, sv_b, v_b), DLTCAL_OK);
    reference(a, sv_r, v_r);
    double plus = 0, minus = 0;
    for (int k = 0; k < 12; k++) {
        double b = v_b[k * 12 + 11], r = v_r[k * 12 + 11];
        plus += (b - r) * (b - r);
        minus += (b + r) * (b + r);
    }
    for (int i = 0; i < 12; i++)
        ck_assert_msg(fabs(sv_b[i] - sv_r[i]) <= 1e-13 * sv_r[0], "singular value %d: %g vs %g",
                      i, sv_b[i], sv_r[i]);
    if (gap)
        *gap = (sv_r[10] - sv_r[11]) / sv_r[0];
    return sqrt(plus < minus ? plus : minus);
}

START_TEST(test_random_systems)
{
    tu_rng r;
    tu_seed(&r, 70);
    double a[144], worst = 0;
    for (int trial = 0; trial < 10000; trial++) {
        for (int i = 0; i < 144; i++)
            a[i] = tu_normal(&r);
        double e = null_diff(a, NULL);
        ck_assert_msg(e <= 1e-12, "system %d: null vectors differ by %g", trial, e);
        worst = e > worst ? e : worst;
    }
    printf("  10^4 random 12x12 systems: largest difference %.2e\n", worst);
}
END_TEST

/* The 12x12 systems dltcal_estimate solves for the scenes of the core's
 * test 1 (random cameras, 6 to 500 points, with and without noise). */
START_TEST(test_dlt_systems)
{
    static dltcal_point3 world[500];
    static dltcal_point2 image[500];
    tu_rng r;
    tu_seed(&r, 71);
    double worst = 0;
    for (int trial = 0; trial < 1000; trial++) {
        dltcal_camera cam;
        double w, h;
        tu_random_camera(&r, trial & 1, &cam, &w, &h);
        size_t n = 6 + tu_index(&r, 495);
        tu_points_in_view(&r, &cam, w, h, n, world);
        tu_project_mrcal(&cam, n, world, image);
        if (trial % 2)
            tu_add_noise(&r, 0.5, n, image);
        dltcal__norm prov, nm;
        size_t bad;
        ck_assert_int_eq(dltcal__prepare(n, world, image, &prov, &bad), DLTCAL_OK);
        dltcal__moments m;
        dltcal__moments_sum(n, world, image, &prov, &m);
        if (!dltcal__normalize_from_moments(&prov, &m, &nm, &m)) {
            ck_assert_int_eq(dltcal__normalize_exact(n, world, image, &nm), DLTCAL_OK);
            dltcal__moments_sum(n, world, image, &nm, &m);
        }
        double R[144];
        dltcal__dlt_root(&m, R);
        double e = null_diff(R, NULL);
        ck_assert_msg(e <= 1e-12, "scene %d (n %zu): null vectors differ by %g", trial, n, e);
        worst = e > worst ? e : worst;
    }
    printf("  10^3 normalized DLT systems: largest difference %.2e\n", worst);
}
END_TEST

/* The moments of a scene of test_dlt_systems, as dltcal_estimate sums them. */
static void scene_moments(tu_rng *r, int trial, dltcal__moments *m)
{
    static dltcal_point3 world[500];
    static dltcal_point2 image[500];
    dltcal_camera cam;
    double w, h;
    tu_random_camera(r, trial & 1, &cam, &w, &h);
    size_t n = 6 + tu_index(r, 495);
    tu_points_in_view(r, &cam, w, h, n, world);
    tu_project_mrcal(&cam, n, world, image);
    if (trial % 2)
        tu_add_noise(r, 0.5, n, image);
    dltcal__norm prov, nm;
    size_t bad;
    ck_assert_int_eq(dltcal__prepare(n, world, image, &prov, &bad), DLTCAL_OK);
    dltcal__moments_sum(n, world, image, &prov, m);
    if (!dltcal__normalize_from_moments(&prov, m, &nm, m)) {
        ck_assert_int_eq(dltcal__normalize_exact(n, world, image, &nm), DLTCAL_OK);
        dltcal__moments_sum(n, world, image, &nm, m);
    }
}

/* The 4x4 reduction (reduced.c) against the 12x12 spectrum on the same
 * scenes: the same null vector and eigenvalue, and its proof of "at most
 * one eigenvalue below t" never wrong, just below and above the two
 * smallest eigenvalues and at the judgement's threshold. */
START_TEST(test_reduction)
{
    tu_rng r;
    tu_seed(&r, 71);
    double worst = 0, worst_l = 0;
    int proved_n = 0, open_n = 0, refused = 0;
    for (int trial = 0; trial < 1000; trial++) {
        dltcal__moments m;
        scene_moments(&r, trial, &m);
        double sv[12], v[144], pn[12], lambda;
        ck_assert_int_eq(dltcal__dlt_spectrum(&m, sv, v), DLTCAL_OK);
        ck_assert_msg(dltcal__reduced_null(&m, pn, &lambda), "scene %d: no convergence", trial);
        double plus = 0, minus = 0;
        for (int k = 0; k < 12; k++) {
            plus += (pn[k] - v[k * 12 + 11]) * (pn[k] - v[k * 12 + 11]);
            minus += (pn[k] + v[k * 12 + 11]) * (pn[k] + v[k * 12 + 11]);
        }
        double e = sqrt(plus < minus ? plus : minus);
        double dl = fabs(lambda - sv[11] * sv[11]) / (sv[0] * sv[0]);
        ck_assert_msg(e <= 1e-12, "scene %d: null vectors differ by %g", trial, e);
        ck_assert_msg(dl <= 1e-14, "scene %d: eigenvalue off by %g", trial, dl);
        worst = e > worst ? e : worst;
        worst_l = dl > worst_l ? dl : worst_l;
        /* Just below and above the smallest eigenvalue and the next, and
         * at the judgement's threshold (4 s12)^2. */
        const double at[5] = {0.99 * sv[11] * sv[11], 1.01 * sv[11] * sv[11],
                              16 * sv[11] * sv[11], 0.99 * sv[10] * sv[10],
                              1.01 * sv[10] * sv[10]};
        for (int j = 0; j < 5; j++) {
            int below = 0;
            for (int k = 0; k < 12; k++)
                below += sv[k] * sv[k] < at[j];
            int proved = dltcal__reduced_one_below(&m, at[j], pn);
            /* Never a wrong proof; and the noisy scenes' judgement
             * threshold is always proved when it holds (without noise
             * lambda12 is rounding, and near S's spectrum the 12x12 path
             * decides). */
            ck_assert_msg(!(proved && below > 1), "scene %d: %d eigenvalues below %g", trial,
                          below, at[j]);
            ck_assert_msg(proved || !(trial % 2 && j < 3 && below <= 1),
                          "scene %d: at most one eigenvalue below %g not proved", trial, at[j]);
            proved_n += proved;
            open_n += !proved && below <= 1;
            refused += !proved && below > 1;
        }
    }
    ck_assert_int_gt(refused, 0);
    printf("  the 4x4 reduction on 10^3 DLT systems: null vectors within %.2e, "
           "eigenvalues within %.2e of the largest; at most one eigenvalue below t "
           "proved %d times, left open %d times, refused rightly %d times\n",
           worst, worst_l, proved_n, open_n, refused);
}
END_TEST

/* The distance between two unit 12-vectors, up to sign. */
static double unit_diff(const double *a, const double *b, int stride)
{
    double plus = 0, minus = 0;
    for (int k = 0; k < 12; k++) {
        plus += (a[k] - b[k * stride]) * (a[k] - b[k * stride]);
        minus += (a[k] + b[k * stride]) * (a[k] + b[k * stride]);
    }
    return sqrt(plus < minus ? plus : minus);
}

/* On thin scatters (a slab 4 to 30 % as thick as it is wide, planarity
 * about 0.01 to 0.1) the reduction's null vector loses digits to S's
 * condition; two steps of inverse iteration through the 12x12 root
 * (dltcal__null_polish) bring it back to the 12x12 path's. */
START_TEST(test_polish_thin)
{
    static dltcal_point3 world[200];
    static dltcal_point2 image[200];
    tu_rng r;
    tu_seed(&r, 72);
    double worst_raw = 0, worst = 0;
    for (int trial = 0; trial < 500; trial++) {
        dltcal_camera cam;
        double w, h;
        tu_random_camera(&r, trial & 1, &cam, &w, &h);
        size_t n = 6 + tu_index(&r, 195);
        tu_points_in_view(&r, &cam, w, h, n, world);
        const double thin = tu_uniform(&r, 0.04, 0.3);
        double z = 0;
        for (size_t i = 0; i < n; i++)
            z += world[i].z / (double)n;
        for (size_t i = 0; i < n; i++)
            world[i].z = z + thin * (world[i].z - z);
        tu_project_mrcal(&cam, n, world, image);
        tu_add_noise(&r, 0.5, n, image);
        dltcal__norm prov, nm;
        size_t bad;
        dltcal__moments m;
        ck_assert_int_eq(dltcal__prepare(n, world, image, &prov, &bad), DLTCAL_OK);
        dltcal__moments_sum(n, world, image, &prov, &m);
        if (!dltcal__normalize_from_moments(&prov, &m, &nm, &m)) {
            ck_assert_int_eq(dltcal__normalize_exact(n, world, image, &nm), DLTCAL_OK);
            dltcal__moments_sum(n, world, image, &nm, &m);
        }
        double sv[12], v[144], pn[12], lambda;
        ck_assert_int_eq(dltcal__dlt_spectrum(&m, sv, v), DLTCAL_OK);
        if (!dltcal__reduced_null(&m, pn, &lambda) || !(sv[10] > 4 * sv[11]))
            continue; /* the 12x12 path's anyway */
        worst_raw = fmax(worst_raw, unit_diff(pn, v + 11, 12));
        ck_assert(dltcal__null_polish(&m, pn));
        const double e = unit_diff(pn, v + 11, 12);
        ck_assert_msg(e <= 1e-13, "scene %d (n %zu, slab %.2f): polished null vector %g off",
                      trial, n, thin, e);
        worst = fmax(worst, e);
    }
    ck_assert_msg(worst_raw > 4 * worst, "the polish did not help: %g before, %g after",
                  worst_raw, worst);
    printf("  thin scatters: the reduction's null vector within %.2e of the 12x12 "
           "path's, polished %.2e\n", worst_raw, worst);
}
END_TEST

/* A thin scene of n points (a slab thick times as thick as it is wide)
 * with sigma px of noise, its moments as dltcal_estimate sums them. */
static void slab_moments(tu_rng *r, int trial, size_t n, double thick, double sigma,
                         dltcal__moments *m)
{
    static dltcal_point3 world[200];
    static dltcal_point2 image[200];
    dltcal_camera cam;
    double w, h;
    tu_random_camera(r, trial & 1, &cam, &w, &h);
    tu_points_in_view(r, &cam, w, h, n, world);
    double z = 0;
    for (size_t i = 0; i < n; i++)
        z += world[i].z / (double)n;
    for (size_t i = 0; i < n; i++)
        world[i].z = z + thick * (world[i].z - z);
    tu_project_mrcal(&cam, n, world, image);
    tu_add_noise(r, sigma, n, image);
    dltcal__norm prov, nm;
    size_t bad;
    ck_assert_int_eq(dltcal__prepare(n, world, image, &prov, &bad), DLTCAL_OK);
    dltcal__moments_sum(n, world, image, &prov, m);
    if (!dltcal__normalize_from_moments(&prov, m, &nm, m)) {
        ck_assert_int_eq(dltcal__normalize_exact(n, world, image, &nm), DLTCAL_OK);
        dltcal__moments_sum(n, world, image, &nm, m);
    }
}

/* Without noise N is singular to rounding and its Cholesky root's last
 * pivot often zero (6 points: 7 of 16 scenes), which made the polish give
 * up and sent those scenes to the 12x12 path: it polishes them too, to
 * the 12x12 path's vector. */
START_TEST(test_polish_noise_free)
{
    tu_rng r;
    tu_seed(&r, 74);
    int zero_pivot = 0;
    double worst = 0;
    for (int trial = 0; trial < 400; trial++) {
        dltcal__moments m;
        slab_moments(&r, trial, 6 + tu_index(&r, 15), tu_uniform(&r, 0.03, 0.5), 0, &m);
        double root[144], sv[12], v[144], pn[12], lambda;
        dltcal__dlt_root(&m, root);
        zero_pivot += !(root[143] > 0);
        ck_assert_int_eq(dltcal__dlt_spectrum(&m, sv, v), DLTCAL_OK);
        if (!dltcal__reduced_null(&m, pn, &lambda) || !(sv[10] > 1e-6 * sv[0]))
            continue;
        ck_assert_msg(dltcal__null_polish(&m, pn), "scene %d: no polish (last pivot %g)",
                      trial, root[143]);
        const double e = unit_diff(pn, v + 11, 12);
        ck_assert_msg(e <= 1e-13, "scene %d: polished null vector %g off", trial, e);
        worst = fmax(worst, e);
    }
    ck_assert_int_gt(zero_pivot, 40);
    printf("  noise-free thin scatters: %d of 400 with a zero last pivot, polished within "
           "%.2e of the 12x12 path's\n", zero_pivot, worst);
}
END_TEST

/* The reduction's proof of "at most three eigenvalues below t" (the
 * verdict's s9 on thin scatters) against the 12x12 spectrum: never wrong,
 * around the fourth smallest eigenvalue and at the verdict's threshold
 * (30 s12)^2, on slabs with planarity about 1e-4 to 0.05, with and
 * without noise; and it proves the verdict's threshold where it holds
 * with room. */
START_TEST(test_three_below)
{
    tu_rng r;
    tu_seed(&r, 75);
    int proved = 0, refused = 0, open_n = 0, at_verdict = 0;
    for (int trial = 0; trial < 600; trial++) {
        static const double sigma[3] = {0, 0.5, 5};
        dltcal__moments m;
        slab_moments(&r, trial, 6 + tu_index(&r, 100), pow(10, tu_uniform(&r, -2, -0.5)),
                     sigma[trial % 3], &m);
        double sv[12], v[144];
        ck_assert_int_eq(dltcal__dlt_spectrum(&m, sv, v), DLTCAL_OK);
        const double at[5] = {0.5 * sv[8] * sv[8], 0.99 * sv[8] * sv[8],
                              1.01 * sv[8] * sv[8], 2 * sv[8] * sv[8],
                              900 * sv[11] * sv[11]};
        for (int j = 0; j < 5; j++) {
            int below = 0;
            for (int k = 0; k < 12; k++)
                below += sv[k] * sv[k] < at[j];
            const int p = dltcal__reduced_three_below(&m, at[j]);
            ck_assert_msg(!(p && below > 3), "scene %d: %d eigenvalues below %g", trial,
                          below, at[j]);
            ck_assert_msg(p || !(j == 4 && sv[8] > 100 * sv[11]),
                          "scene %d: s9/s12 %g, three below (30 s12)^2 not proved", trial,
                          sv[8] / sv[11]);
            proved += p;
            at_verdict += p && j == 4;
            refused += !p && below > 3;
            open_n += !p && below <= 3;
        }
    }
    ck_assert_int_gt(refused, 0);
    ck_assert_int_gt(at_verdict, 250); /* the rest coplanar within the noise, or nearly */
    printf("  at most three eigenvalues below t: proved %d times (%d of 600 at the verdict's "
           "threshold), left open %d, refused rightly %d\n", proved, at_verdict, open_n,
           refused);
}
END_TEST

/* An exact plane makes S singular (to rounding: whether the Cholesky of
 * S fails depends on the last bits of the sums, so the reduction may
 * still find a candidate): the reduction never proves one, and the
 * estimate is coplanar. */
START_TEST(test_reduction_declines)
{
    static dltcal_point3 world[50];
    static dltcal_point2 image[50];
    tu_rng r;
    tu_seed(&r, 73);
    dltcal_camera cam;
    double w, h;
    tu_random_camera(&r, 0, &cam, &w, &h);
    tu_points_in_view(&r, &cam, w, h, 50, world);
    for (int i = 0; i < 50; i++)
        world[i].z = 0.5 * world[i].x - 0.25 * world[i].y + 1;
    tu_project_mrcal(&cam, 50, world, image);
    dltcal__norm nm;
    ck_assert_int_eq(dltcal__normalize_exact(50, world, image, &nm), DLTCAL_OK);
    dltcal__moments m;
    dltcal__moments_sum(50, world, image, &nm, &m);
    double pn[12], lambda;
    ck_assert(!dltcal__reduced_null(&m, pn, &lambda) ||
              !dltcal__reduced_one_below(&m, 1e-3, pn));
    dltcal_projection P;
    ck_assert_int_eq(dltcal_estimate(50, world, image, &P, NULL), DLTCAL_ECOPLANAR);
}
END_TEST

/* The library's own solve is the built-in one in builds without LAPACK. */
START_TEST(test_configured_solver)
{
    tu_rng r;
    tu_seed(&r, 72);
    double a[144], b[144], sv[12], v[144], sv2[12], v2[144];
    for (int i = 0; i < 144; i++)
        a[i] = b[i] = tu_normal(&r);
    ck_assert_int_eq(dltcal__svd12(a, sv, v), DLTCAL_OK);
    ck_assert_int_eq(dltcal__svd12_builtin(b, sv2, v2), DLTCAL_OK);
    if (!DLTCAL_WITH_LAPACK)
        ck_assert(memcmp(v, v2, sizeof v) == 0 && memcmp(sv, sv2, sizeof sv) == 0);
    printf("  the library solves with %s\n", DLTCAL_WITH_LAPACK ? "dgesvd" : "the built-in Jacobi SVD");
}
END_TEST

/* The reduction's margin test (S - 2 lambda positive definite): the bound
 * it tries first on x86-64 never says yes where the factorization of
 * S - 2 lambda says no, on the DLT scenes and at lambda from far below to
 * just around half of S's smallest eigenvalue, where the factorization
 * turns. */
START_TEST(test_reduction_margin)
{
    static const double at[] = {1e-9, 1e-3, 0.1, 0.3, 0.45, 0.4999, 0.5001, 0.55, 0.9};
    tu_rng r;
    tu_seed(&r, 79);
    int yes = 0, no = 0;
    for (int trial = 0; trial < 300; trial++) {
        dltcal__moments m;
        scene_moments(&r, trial, &m);
        double M[4][4][4], s[16], ev[4], vec[16];
        dltcal__moments_blocks(&m, M);
        memcpy(s, M[0], sizeof s);
        ck_assert_int_ge(dltcal__svd_jacobi(4, s, ev, vec), 0);
        for (size_t j = 0; j < sizeof at / sizeof at[0]; j++) {
            const double lambda = at[j] * ev[3];
            const int quick = dltcal__reduced_margin(&m, lambda, 0),
                      exact = dltcal__reduced_margin(&m, lambda, 1);
            ck_assert_msg(quick == exact, "scene %d, %g of S's smallest eigenvalue: %d, "
                          "the factorization %d", trial, at[j], quick, exact);
            yes += exact;
            no += !exact;
        }
    }
    printf("  the reduction's margin test: %d held, %d did not, as the factorization says\n",
           yes, no);
    ck_assert_int_gt(yes, 0);
    ck_assert_int_gt(no, 0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("nullspace");
    TCase *tc = tcase_create("solvers");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_random_systems);
    tcase_add_test(tc, test_dlt_systems);
    tcase_add_test(tc, test_configured_solver);
    tcase_add_test(tc, test_reduction);
    tcase_add_test(tc, test_reduction_declines);
    tcase_add_test(tc, test_polish_thin);
    tcase_add_test(tc, test_polish_noise_free);
    tcase_add_test(tc, test_three_below);
    tcase_add_test(tc, test_reduction_margin);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
