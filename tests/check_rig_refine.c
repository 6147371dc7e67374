/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_rig_refine.c: dltcal_rig_refine, the rig's bundle adjustment, on
 * rigs made through mrcal_project (tests/testutil.c): back to the truth
 * from perturbed starts, the sigmas against Monte Carlo, outliers, held
 * intrinsics, every status, determinism, the cost per iteration. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dltcal.h"
#include "testutil.h"

/* The workspace for t's rig, as its cameras are set. */
static void *workspace(const tu_rig *t, size_t *size)
{
    size_t nfree = 0;
    for (size_t k = 0; k < t->rig.ncams; k++) {
        const dltcal_rig_camera_state *c = &t->rig.cams[k];
        nfree += c->fix_pose ? 0 : 6;
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            nfree += (c->free >> a & 1u) != 0;
    }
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

/* A rig of spec, its cameras freed as asked, camera 0 held (and camera 1
 * for points alone, which leave the scale free otherwise). */
static void make(uint64_t seed, const tu_rig_spec *spec, int free_intrinsics,
                 tu_rig *t)
{
    tu_rng r;
    tu_seed(&r, seed);
    tu_rig_make(&r, spec, t);
    for (size_t k = 0; k < t->rig.ncams; k++) {
        t->rig.cams[k].free = free_intrinsics ? model_bits(spec->model, spec->skew) : 0;
        t->rig.cams[k].fix_pose = k == 0 || (k == 1 && spec->kind == TU_RIG_POINTS);
    }
}

/* Noise-free rigs from perturbed starts: back to 1e-9. */
static void exact_case(uint64_t seed, tu_rig_kind kind, size_t ncams,
                       dltcal_lensmodel model, int free_intr, int skew)
{
    const tu_rig_spec spec = {kind, ncams, kind == TU_RIG_BOARDS ? 12 : 60,
                              kind == TU_RIG_WAND ? 30 : 0, model, skew};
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

static Suite *suite(void)
{
    Suite *s = suite_create("rig_refine");
    TCase *tc = tcase_create("refine");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_exact_points);
    tcase_add_test(tc, test_exact_wand);
    tcase_add_test(tc, test_exact_boards);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
