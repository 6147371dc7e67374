/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_planar.c: dltcal_calibrate_planar (calibrate_planar.c, planar.c)
 * gives Zhang's published calibration on his own data and OpenCV's on the
 * same points, recovers synthetic boards seen through mrcal_project, clean
 * and with planted outliers, and names every degeneracy by its status.
 * Zhang's data is optional (../shared/data): that test is a SKIP line
 * without it. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mrcal/mrcal.h>

#include "dltcal.h"
#include "testutil.h"

#define NB 100 /* a 10 x 10 board, pitch 4 cm */
#define MAXV 8

typedef struct {
    size_t n;
    dltcal_point3 world[NB];
    dltcal_point2 image[NB], truth[NB];
    unsigned char planted[NB], outlier[NB];
    dltcal_pose pose;
} board_view;

static void board(dltcal_point3 *p)
{
    for (int i = 0; i < NB; i++) {
        p[i].x = 0.04 * (i % 10);
        p[i].y = 0.04 * (i / 10);
        p[i].z = 0;
    }
}

/* R = Rz(c) Ry(b) Rx(a). */
static void euler(double a, double b, double c, double R[3][3])
{
    const double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c),
                 sc = sin(c);
    const double Rx[3][3] = {{1, 0, 0}, {0, ca, -sa}, {0, sa, ca}};
    const double Ry[3][3] = {{cb, 0, sb}, {0, 1, 0}, {-sb, 0, cb}};
    const double Rz[3][3] = {{cc, -sc, 0}, {sc, cc, 0}, {0, 0, 1}};
    double T[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            T[i][j] = 0;
            for (int k = 0; k < 3; k++)
                T[i][j] += Ry[i][k] * Rx[k][j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            R[i][j] = 0;
            for (int k = 0; k < 3; k++)
                R[i][j] += Rz[i][k] * T[k][j];
        }
}

/* The board tilted by up to `tilt` rad about x and y, its centre on the
 * axis 0.5..0.7 m away; pixels through mrcal_project (OPENCV5 in[9]). */
static void make_board_view(tu_rng *r, const double *in, double tilt, double noise,
                            double outliers, board_view *v)
{
    const mrcal_lensmodel_t lm = {.type = MRCAL_LENSMODEL_OPENCV5};
    dltcal_point3 all[NB];
    board(all);
    euler(tu_uniform(r, -tilt, tilt), tu_uniform(r, -tilt, tilt), tu_uniform(r, -0.3, 0.3),
          v->pose.R);
    const double d = tu_uniform(r, 0.5, 0.7), m[3] = {0.18, 0.18, 0};
    for (int i = 0; i < 3; i++)
        v->pose.t[i] = (i == 2 ? d : tu_uniform(r, -0.03, 0.03)) -
                       (v->pose.R[i][0] * m[0] + v->pose.R[i][1] * m[1]);
    v->n = 0;
    for (int i = 0; i < NB; i++) {
        mrcal_point3_t p;
        mrcal_point2_t q;
        for (int k = 0; k < 3; k++)
            p.xyz[k] = v->pose.R[k][0] * all[i].x + v->pose.R[k][1] * all[i].y +
                       v->pose.t[k];
        ck_assert(mrcal_project(&q, NULL, NULL, &p, 1, &lm, in));
        v->world[v->n] = all[i];
        v->truth[v->n].u = q.x;
        v->truth[v->n].v = q.y;
        v->n++;
    }
    memcpy(v->image, v->truth, v->n * sizeof v->image[0]);
    tu_add_noise(r, noise, v->n, v->image);
    memset(v->planted, 0, sizeof v->planted);
    tu_plant_outliers(r, outliers, 20, 80, v->n, v->image, v->planted);
}

static void load(size_t nv, board_view *b, dltcal_lens_view *v)
{
    memset(v, 0, nv * sizeof v[0]);
    for (size_t j = 0; j < nv; j++) {
        v[j].n = b[j].n;
        v[j].world = b[j].world;
        v[j].image = b[j].image;
        v[j].outlier = b[j].outlier;
    }
}

static const double TRUE_LENS[9] = {1000, 1004, 640, 480, -0.25, 0.1, 5e-4, -3e-4, -0.02};

/* Zhang's data: 5 views of 256 corners (Model.txt in inches). */
static int zhang_views(dltcal_lens_view *v)
{
    static double model[512], img[5][512];
    static dltcal_point3 w[256];
    static dltcal_point2 q[5][256];
    static unsigned char out[5][256];
    const char *dir = tu_data_dir();
    if (!dir)
        return 0;
    char path[512];
    snprintf(path, sizeof path, "%s/zhang-msr/Model.txt", dir);
    ck_assert_uint_eq(tu_read_table(path, 8, model, 64), 64);
    for (int i = 0; i < 256; i++) {
        w[i].x = model[2 * i];
        w[i].y = model[2 * i + 1];
        w[i].z = 0;
    }
    memset(v, 0, 5 * sizeof v[0]);
    for (int j = 0; j < 5; j++) {
        snprintf(path, sizeof path, "%s/zhang-msr/data%d.txt", dir, j + 1);
        ck_assert_uint_eq(tu_read_table(path, 8, img[j], 64), 64);
        for (int i = 0; i < 256; i++) {
            q[j][i].u = img[j][2 * i];
            q[j][i].v = img[j][2 * i + 1];
        }
        v[j].n = 256;
        v[j].world = w;
        v[j].image = q[j];
        v[j].outlier = out[j];
    }
    return 1;
}

/* Test 1: Zhang's published result (skew free, k1 k2 only), and OpenCV's
 * on the same data with zero skew (the dataset's README). */
START_TEST(test_zhang_data)
{
    dltcal_lens_view v[5];
    ck_assert_msg(zhang_views(v), "no data directory %s", tu_data("zhang-msr"));
    for (int robust = 0; robust < 2; robust++) {
        dltcal_lens_options opt = {0};
        opt.lensmodel = DLTCAL_LENS_OPENCV4;
        opt.fixed = 1u << DLTCAL_PARAM_P1 | 1u << DLTCAL_PARAM_P2;
        opt.free_skew = 1;
        opt.reject_outliers = robust;
        dltcal_lens L;
        dltcal_lens_report rep;
        ck_assert_int_eq(dltcal_calibrate_planar(5, v, &opt, &L, &rep), DLTCAL_OK);
        const double *p = L.p;
        printf("  Zhang's data, skew free%s: alpha %.4f beta %.4f gamma %.6f u0 %.4f v0 %.4f "
               "k1 %.6f k2 %.6f, RMS %.4f px\n", robust ? ", outliers rejected" : "",
               p[DLTCAL_PARAM_FX], p[DLTCAL_PARAM_FY], p[DLTCAL_PARAM_SKEW],
               p[DLTCAL_PARAM_CX], p[DLTCAL_PARAM_CY], p[DLTCAL_PARAM_K1], p[DLTCAL_PARAM_K2],
               rep.rms_px);
        ck_assert(fabs(p[DLTCAL_PARAM_FX] - 832.5) <= 0.5);
        ck_assert(fabs(p[DLTCAL_PARAM_FY] - 832.53) <= 0.5);
        ck_assert(fabs(p[DLTCAL_PARAM_SKEW] - 0.204494) <= 0.1);
        ck_assert(fabs(p[DLTCAL_PARAM_CX] - 303.959) <= 0.5);
        ck_assert(fabs(p[DLTCAL_PARAM_CY] - 206.585) <= 0.5);
        ck_assert(fabs(p[DLTCAL_PARAM_K1] - -0.228601) <= 0.002);
        ck_assert(fabs(p[DLTCAL_PARAM_K2] - 0.190353) <= 0.005);
        ck_assert(p[DLTCAL_PARAM_P1] == 0 && p[DLTCAL_PARAM_P2] == 0);
        ck_assert_uint_eq(rep.n_outliers, 0);
        ck_assert(fabs(rep.rms_px - 0.3364) < 1e-3);
        /* Zhang's pose of image 1: t = (-3.84019, 3.65164, 12.791) in. */
        ck_assert(fabs(v[0].pose.t[0] - -3.84019) < 0.01 && fabs(v[0].pose.t[2] - 12.791) < 0.02);
    }
    dltcal_lens_options opt = {0};
    opt.lensmodel = DLTCAL_LENS_OPENCV4;
    opt.fixed = 1u << DLTCAL_PARAM_P1 | 1u << DLTCAL_PARAM_P2;
    dltcal_lens L;
    ck_assert_int_eq(dltcal_calibrate_planar(5, v, &opt, &L, NULL), DLTCAL_OK);
    static const double cv[4] = {832.207, 832.243, 304.068, 206.372};
    printf("  Zhang's data, zero skew: fx %.4f fy %.4f cx %.4f cy %.4f (OpenCV %.3f %.3f %.3f %.3f)\n",
           L.p[0], L.p[1], L.p[2], L.p[3], cv[0], cv[1], cv[2], cv[3]);
    for (int k = 0; k < 4; k++)
        ck_assert(fabs(L.p[k] - cv[k]) <= 0.3);
    ck_assert(L.p[DLTCAL_PARAM_SKEW] == 0);
}
END_TEST

/* Noise-free boards come back exactly, for every lens model the boards
 * can be fitted with. */
START_TEST(test_exact)
{
    static board_view b[MAXV];
    dltcal_lens_view v[MAXV];
    tu_rng r;
    tu_seed(&r, 50);
    for (int j = 0; j < 6; j++) {
        make_board_view(&r, TRUE_LENS, 0.6, 0, 0, &b[j]);
        memcpy(b[j].image, b[j].truth, sizeof b[j].image);
    }
    load(6, b, v);
    dltcal_lens_options opt = {0};
    opt.lensmodel = DLTCAL_LENS_OPENCV5;
    dltcal_lens L;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_planar(6, v, &opt, &L, &rep), DLTCAL_OK);
    for (int k = 0; k < 9; k++)
        ck_assert_msg(fabs(L.p[k] - TRUE_LENS[k]) <= 1e-7 * fmax(1, fabs(TRUE_LENS[k])),
                      "param %d: %.17g vs %.17g", k, L.p[k], TRUE_LENS[k]);
    ck_assert(rep.rms_px < 1e-6);
    for (int j = 0; j < 6; j++)
        for (int a = 0; a < 3; a++)
            ck_assert(fabs(v[j].pose.t[a] - b[j].pose.t[a]) < 1e-9);
}
END_TEST

/* 0.3 px noise, 5 % outliers of 20..80 px: found, and the intrinsics
 * within 3 sigma. */
START_TEST(test_outliers)
{
    static board_view b[MAXV];
    dltcal_lens_view v[MAXV];
    int clean = 0, within = 0;
    const int seeds = 40;
    for (int seed = 0; seed < seeds; seed++) {
        tu_rng r;
        tu_seed(&r, 700 + (uint64_t)seed);
        for (int j = 0; j < MAXV; j++)
            make_board_view(&r, TRUE_LENS, 0.6, 0.3, 0.05, &b[j]);
        load(MAXV, b, v);
        dltcal_lens_options opt = {0};
        opt.lensmodel = DLTCAL_LENS_OPENCV5;
        opt.reject_outliers = 1;
        opt.seed = (unsigned long)seed;
        dltcal_lens L;
        dltcal_lens_report rep;
        ck_assert_int_eq(dltcal_calibrate_planar(MAXV, v, &opt, &L, &rep), DLTCAL_OK);
        int wrong = 0;
        for (int j = 0; j < MAXV; j++)
            for (size_t i = 0; i < b[j].n; i++)
                wrong += b[j].planted[i] != b[j].outlier[i];
        clean += wrong == 0;
        int ok = 1;
        for (int k = 0; k < 9; k++)
            ok &= fabs(L.p[k] - TRUE_LENS[k]) <= 3 * rep.sigma[k];
        within += ok;
    }
    printf("  boards, 8 views, %d seeds: outliers exactly found in %d, all 9 intrinsics "
           "within 3 sigma in %d\n", seeds, clean, within);
    ck_assert_int_ge(clean * 100, 95 * seeds);
    ck_assert_int_ge(within * 100, 90 * seeds);
}
END_TEST

/* Every degeneracy of the planar method, named. */
START_TEST(test_degenerate)
{
    static board_view b[MAXV];
    dltcal_lens_view v[MAXV];
    tu_rng r;
    tu_seed(&r, 51);
    for (int j = 0; j < 4; j++)
        make_board_view(&r, TRUE_LENS, 0.6, 0.1, 0, &b[j]);
    dltcal_lens_options opt = {0};
    dltcal_lens L;
    dltcal_lens_report rep;

    /* Too few views: 2 with the skew free, 1 with it held. */
    load(2, b, v);
    opt.free_skew = 1;
    ck_assert_int_eq(dltcal_calibrate_planar(2, v, &opt, &L, &rep), DLTCAL_EVIEWS);
    opt.free_skew = 0;
    ck_assert_int_eq(dltcal_calibrate_planar(2, v, &opt, &L, &rep), DLTCAL_OK);
    ck_assert_int_eq(dltcal_calibrate_planar(1, v, &opt, &L, &rep), DLTCAL_EVIEWS);
    ck_assert_ptr_nonnull(strstr(dltcal_strerror(DLTCAL_EVIEWS), "3 views"));

    /* Parallel boards: the same rotation, other translations. */
    static board_view par[3];
    for (int j = 0; j < 3; j++) {
        par[j] = b[0];
        const mrcal_lensmodel_t lm = {.type = MRCAL_LENSMODEL_PINHOLE};
        par[j].pose.t[0] += 0.05 * j;
        par[j].pose.t[2] += 0.1 * j;
        for (size_t i = 0; i < par[j].n; i++) {
            mrcal_point3_t p;
            mrcal_point2_t q;
            for (int k = 0; k < 3; k++)
                p.xyz[k] = par[j].pose.R[k][0] * par[j].world[i].x +
                           par[j].pose.R[k][1] * par[j].world[i].y + par[j].pose.t[k];
            ck_assert(mrcal_project(&q, NULL, NULL, &p, 1, &lm, TRUE_LENS));
            par[j].image[i].u = q.x;
            par[j].image[i].v = q.y;
        }
    }
    load(3, par, v);
    opt.free_skew = 1;
    ck_assert_int_eq(dltcal_calibrate_planar(3, v, &opt, &L, &rep), DLTCAL_EPARALLEL);
    opt.free_skew = 0;
    ck_assert_int_eq(dltcal_calibrate_planar(3, v, &opt, &L, &rep), DLTCAL_EPARALLEL);

    /* Edge-on: every pixel of view 2 on one line. */
    static dltcal_point2 line[NB];
    load(4, b, v);
    for (size_t i = 0; i < b[2].n; i++) {
        line[i].u = 100 + 3.0 * (double)i;
        line[i].v = 200 + 1.5 * (double)i;
    }
    v[2].image = line;
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &L, &rep), DLTCAL_EEDGEON);
    ck_assert_uint_eq(rep.bad_view, 2);
    opt.skip_bad_views = 1;
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &L, &rep), DLTCAL_OK);
    ck_assert_int_eq(v[2].status, DLTCAL_EEDGEON);
    ck_assert_uint_eq(rep.views_used, 3);
    opt.skip_bad_views = 0;

    /* The board's points on a line. */
    static dltcal_point3 flat[NB];
    load(4, b, v);
    for (size_t i = 0; i < b[1].n; i++) {
        flat[i] = b[1].world[i];
        flat[i].y = 0;
    }
    v[1].world = flat;
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &L, &rep), DLTCAL_EDEGENERATE);

    /* A view of 3 points; a point off the plane. */
    load(4, b, v);
    v[3].n = 3;
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &L, &rep), DLTCAL_ETOOFEW);
    load(4, b, v);
    b[0].world[5].z = 1e-3;
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &L, &rep), DLTCAL_EINVAL);
    b[0].world[5].z = 0;
}
END_TEST

/* Weights: scaling them all changes nothing but the noise level; a weight
 * of 0 removes a point; a negative weight is refused. */
START_TEST(test_weights)
{
    static board_view b[4];
    dltcal_lens_view v[4];
    static double w2[4][NB], w0[4][NB];
    tu_rng r;
    tu_seed(&r, 52);
    for (int j = 0; j < 4; j++) {
        make_board_view(&r, TRUE_LENS, 0.6, 0.3, 0, &b[j]);
        for (int i = 0; i < NB; i++) {
            w2[j][i] = 2;
            w0[j][i] = 1;
        }
    }
    b[1].image[7].u += 50; /* one gross error, weighted out below */
    w0[1][7] = 0;
    dltcal_lens_options opt = {0};
    opt.lensmodel = DLTCAL_LENS_OPENCV4;
    dltcal_lens a, c, d;
    dltcal_lens_report ra, rc, rd;
    load(4, b, v);
    for (int j = 0; j < 4; j++)
        v[j].weight = w2[j];
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &a, &ra), DLTCAL_OK);
    load(4, b, v);
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &c, &rc), DLTCAL_OK);
    for (int k = 0; k < 8; k++)
        ck_assert_msg(fabs(a.p[k] - c.p[k]) <= 1e-9 * fmax(1, fabs(c.p[k])), "param %d", k);
    ck_assert(fabs(ra.sigma_px - 2 * rc.sigma_px) < 1e-9 * rc.sigma_px);
    ck_assert(fabs(ra.sigma[0] - rc.sigma[0]) < 1e-9 * rc.sigma[0]);
    /* Weight 0 on the gross error: as if it were an outlier. */
    load(4, b, v);
    for (int j = 0; j < 4; j++)
        v[j].weight = w0[j];
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &d, &rd), DLTCAL_OK);
    load(4, b, v);
    b[1].outlier[7] = 1;
    v[1].outlier = NULL;
    static dltcal_point3 w_wo[NB];
    static dltcal_point2 q_wo[NB];
    size_t m = 0;
    for (size_t i = 0; i < b[1].n; i++)
        if (i != 7) {
            w_wo[m] = b[1].world[i];
            q_wo[m++] = b[1].image[i];
        }
    v[1].n = m;
    v[1].world = w_wo;
    v[1].image = q_wo;
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &c, &rc), DLTCAL_OK);
    for (int k = 0; k < 8; k++)
        ck_assert_msg(fabs(d.p[k] - c.p[k]) <= 1e-6 * fmax(1, fabs(c.p[k])),
                      "param %d: %.12g vs %.12g", k, d.p[k], c.p[k]);
    load(4, b, v);
    w0[2][3] = -1;
    v[2].weight = w0[2];
    ck_assert_int_eq(dltcal_calibrate_planar(4, v, &opt, &d, &rd), DLTCAL_EINVAL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("planar");
    TCase *tc = tcase_create("zhang");
    tcase_set_timeout(tc, 600);
    tu_add_test_if(tc, test_zhang_data, tu_data("zhang-msr/Model.txt"), "Zhang's board");
    tcase_add_test(tc, test_exact);
    tcase_add_test(tc, test_outliers);
    tcase_add_test(tc, test_degenerate);
    tcase_add_test(tc, test_weights);
    suite_add_tcase(s, tc);
    return tu_run(s);
}
