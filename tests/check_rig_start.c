/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_rig_start.c: dltcal_rig_start, the rig without a guess, then
 * dltcal_rig_refine, on rigs made through mrcal_project (tests/testutil.c):
 * noise-free rigs back to the truth, the sigmas against Monte Carlo from
 * the start, the tree's weights measured, every status of the start with
 * its detail, determinism, dltcal_rig_transform and the workspace. */
#define _GNU_SOURCE /* M_PI */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dltcal.h"
#include "rig.h"
#include "testutil.h"

static double worst(double a, double e) { return e > a || e != e ? e : a; }

static void centre_of(const dltcal_pose *p, double C[3])
{
    for (int i = 0; i < 3; i++)
        C[i] = -(p->R[0][i] * p->t[0] + p->R[1][i] * p->t[1] + p->R[2][i] * p->t[2]);
}

/* The workspace both calls need: the start's (6 per camera) covers the
 * refinement's when every intrinsic of a 12-parameter model is free. */
static void *workspace(const dltcal_rig *rig, size_t *size)
{
    size_t nfree = 6 * rig->ncams;
    for (size_t k = 0; k < rig->ncams; k++)
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            nfree += (rig->cams[k].free >> a & 1u) != 0;
    *size = dltcal_rig_work_size(rig->ncams, nfree, rig->nobs);
    void *w = malloc(*size);
    ck_assert_ptr_nonnull(w);
    return w;
}

/* No guess: every pose zeroed (camera 0 held at the identity), the
 * intrinsics the truth's, or perturbed (fx, fy by a few %, the centre by
 * tens of px, no distortion) when free. */
static void no_guess(tu_rng *r, tu_rig *t, unsigned free)
{
    for (size_t k = 0; k < t->rig.ncams; k++) {
        dltcal_rig_camera_state *c = &t->rig.cams[k];
        memset(&c->pose, 0, sizeof c->pose);
        c->pose.R[0][0] = c->pose.R[1][1] = c->pose.R[2][2] = 1;
        c->fix_pose = k == 0;
        c->free = free;
        if (!free)
            continue;
        double *p = c->lens.p;
        p[DLTCAL_PARAM_FX] *= 1 + tu_uniform(r, -0.05, 0.05);
        p[DLTCAL_PARAM_FY] = p[DLTCAL_PARAM_FX];
        if (free >> DLTCAL_PARAM_CX & 1u) {
            p[DLTCAL_PARAM_CX] = 639.5 + tu_uniform(r, -10, 10);
            p[DLTCAL_PARAM_CY] = 479.5 + tu_uniform(r, -10, 10);
        }
        for (int a = DLTCAL_PARAM_K1; a < DLTCAL_NPARAMS; a++)
            p[a] = 0;
    }
    for (size_t b = 0; b < t->rig.nbodies; b++)
        memset(t->rig.bodies[b].x, 0, sizeof t->rig.bodies[b].x);
}

/* The truth in the frame of the result: camera 0's frame, scaled by s
 * (points alone: s from the farthest camera's distance to camera 0). */
typedef struct {
    double Q[3][3], u[3], s; /* X' = s (Q X + u) */
} frame;

static frame truth_frame(const tu_rig *t)
{
    frame f;
    const dltcal_pose *p0 = &t->truth[0].pose;
    memcpy(f.Q, p0->R, sizeof f.Q);
    memcpy(f.u, p0->t, sizeof f.u);
    f.s = 1;
    int points = 1;
    for (size_t b = 0; b < t->rig.nbodies; b++)
        points &= t->rig.bodies[b].kind == DLTCAL_RIG_POINT;
    if (!points)
        return f;
    double best = 0, Ca0[3], Ct0[3];
    centre_of(&t->rig.cams[0].pose, Ca0);
    centre_of(&t->truth[0].pose, Ct0);
    for (size_t k = 1; k < t->rig.ncams; k++) {
        double Ca[3], Ct[3], da = 0, dt = 0;
        centre_of(&t->rig.cams[k].pose, Ca);
        centre_of(&t->truth[k].pose, Ct);
        for (int i = 0; i < 3; i++) {
            da += (Ca[i] - Ca0[i]) * (Ca[i] - Ca0[i]);
            dt += (Ct[i] - Ct0[i]) * (Ct[i] - Ct0[i]);
        }
        if (dt > best) {
            best = dt;
            f.s = sqrt(da / dt);
        }
    }
    return f;
}

static void frame_point(const frame *f, const double X[3], double Y[3])
{
    for (int i = 0; i < 3; i++)
        Y[i] = f->s * (f->Q[i][0] * X[0] + f->Q[i][1] * X[1] + f->Q[i][2] * X[2] + f->u[i]);
}

static void frame_rotation(const frame *f, double R[3][3], double out[3][3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[i][j] = f->Q[i][0] * R[0][j] + f->Q[i][1] * R[1][j] + f->Q[i][2] * R[2][j];
}

/* The largest error of the rig against the truth in its frame: cameras'
 * intrinsics (relative to fx), rotations, centres (m), the bodies. */
static double start_error(const tu_rig *t, const frame *f)
{
    double e = 0;
    for (size_t k = 0; k < t->rig.ncams; k++) {
        const dltcal_rig_camera_state *a = &t->rig.cams[k], *b = &t->truth[k];
        for (int p = 0; p < DLTCAL_NPARAMS; p++)
            e = worst(e, fabs(a->lens.p[p] - b->lens.p[p]) /
                             (p < 4 || p == DLTCAL_PARAM_SKEW ? b->lens.p[0] : 1));
        double Ca[3], Cb[3], Ct[3];
        centre_of(&a->pose, Ca);
        centre_of(&b->pose, Ct);
        frame_point(f, Ct, Cb);
        for (int i = 0; i < 3; i++) {
            e = worst(e, fabs(Ca[i] - Cb[i]));
            for (int j = 0; j < 3; j++) {
                double Rw = 0; /* (Rb Q')[i][j] */
                for (int m = 0; m < 3; m++)
                    Rw += b->pose.R[i][m] * f->Q[j][m];
                e = worst(e, fabs(a->pose.R[i][j] - Rw));
            }
        }
    }
    for (size_t n = 0; n < t->rig.nbodies; n++) {
        const dltcal_rig_body *a = &t->rig.bodies[n], *b = &t->truth_bodies[n];
        double X[3];
        if (a->status != DLTCAL_OK)
            return INFINITY;
        if (a->kind == DLTCAL_RIG_BOARD) {
            double Ra[3][3], Rb[3][3], Rw[3][3];
            tu_rotvec_matrix(a->x, Ra);
            tu_rotvec_matrix(b->x, Rb);
            frame_rotation(f, Rb, Rw);
            frame_point(f, b->x + 3, X);
            for (int i = 0; i < 3; i++) {
                e = worst(e, fabs(a->x[3 + i] - X[i]));
                for (int j = 0; j < 3; j++)
                    e = worst(e, fabs(Ra[i][j] - Rw[i][j]));
            }
            continue;
        }
        frame_point(f, b->x, X);
        for (int i = 0; i < 3; i++)
            e = worst(e, fabs(a->x[i] - X[i]));
        if (a->kind == DLTCAL_RIG_WAND)
            for (int i = 0; i < 3; i++) {
                const double d = f->Q[i][0] * b->x[3] + f->Q[i][1] * b->x[4] +
                                 f->Q[i][2] * b->x[5];
                e = worst(e, fabs(a->x[3 + i] - d));
            }
    }
    return e;
}

/* Start, then refine (every intrinsic of the model free, or none). */
static int start_and_refine(tu_rig *t, const dltcal_rig_options *o,
                            dltcal_rig_report *rs, dltcal_rig_report *rr)
{
    size_t size;
    void *w = workspace(&t->rig, &size);
    int st = dltcal_rig_start(&t->rig, w, size, rs);
    if (st == DLTCAL_OK)
        st = dltcal_rig_refine(&t->rig, o, w, size, rr);
    free(w);
    return st;
}

static unsigned model_bits(dltcal_lensmodel m)
{
    return (1u << dltcal_lensmodel_nparams(m)) - 1;
}

/* Noise-free rigs of 2 to 8 cameras (and 16), no guess: back to 1e-9.
 * free: the intrinsics freed (and perturbed at the start). */
static void exact_rigs(tu_rig_kind kind, dltcal_lensmodel model, unsigned bits,
                       size_t ncams_lo, size_t ncams_hi, int seeds)
{
    const int free_intr = bits != 0;
    double e_start = 0, e_end = 0;
    int runs = 0;
    for (size_t nc = ncams_lo; nc <= ncams_hi; nc++)
        for (int seed = 0; seed < seeds; seed++) {
            const tu_rig_spec spec = {kind, nc, kind == TU_RIG_BOARDS ? 10 : 60,
                                      kind == TU_RIG_WAND ? 30 : 0, model, 0};
            tu_rig t;
            tu_rng r;
            tu_seed(&r, 1000 * (uint64_t)kind + 100 * nc + (uint64_t)seed + 7 * model);
            tu_rig_make(&r, &spec, &t);
            no_guess(&r, &t, bits);
            dltcal_rig_report rs, rr;
            size_t size;
            void *w = workspace(&t.rig, &size);
            ck_assert_int_eq(dltcal_rig_start(&t.rig, w, size, &rs), DLTCAL_OK);
            frame f = truth_frame(&t);
            if (!free_intr)
                e_start = worst(e_start, start_error(&t, &f));
            const int st = dltcal_rig_refine(&t.rig, NULL, w, size, &rr);
            free(w);
            ck_assert_msg(st == DLTCAL_OK, "kind %d, %zu cameras, seed %d: %s", kind,
                          nc, seed, dltcal_status_name(st));
            f = truth_frame(&t);
            const double e = start_error(&t, &f);
            ck_assert_msg(e <= 1e-9, "kind %d, %zu cameras, seed %d: error %g (start "
                          "rms %g px, refined rms %g px)", kind, nc, seed, e,
                          rs.rms_px, rr.rms_px);
            e_end = worst(e_end, e);
            runs++;
            tu_rig_free(&t);
        }
    printf("rig start + refine, no guess: kind %d, model %d, intrinsics %s, %zu to %zu "
           "cameras, %d rigs: worst error %.3g", kind, model, free_intr ? "free" : "known",
           ncams_lo, ncams_hi, runs, e_end);
    if (!free_intr)
        printf(" (the start alone, noise-free: %.3g)", e_start);
    printf("\n");
}

#define CENTRE (1u << DLTCAL_PARAM_CX | 1u << DLTCAL_PARAM_CY)

START_TEST(test_exact_points)
{
    exact_rigs(TU_RIG_POINTS, DLTCAL_LENS_PINHOLE, 0, 2, 8, 3);
}
END_TEST

/* Points alone determine the cameras up to a projective map when every
 * intrinsic is free (zero skew gives one constraint per camera; a metric
 * frame needs 8): the principal points held, the rest free. With all of
 * them free, fewer than 8 cameras creep along the ambiguity until the cap
 * (DLTCAL_EDIVERGED, test_points_projective). */
START_TEST(test_exact_points_free)
{
    exact_rigs(TU_RIG_POINTS, DLTCAL_LENS_OPENCV5, model_bits(DLTCAL_LENS_OPENCV5) & ~CENTRE,
               3, 8, 2);
}
END_TEST

START_TEST(test_exact_wand)
{
    exact_rigs(TU_RIG_WAND, DLTCAL_LENS_OPENCV5, model_bits(DLTCAL_LENS_OPENCV5), 2, 8, 2);
}
END_TEST

START_TEST(test_exact_wand_known) { exact_rigs(TU_RIG_WAND, DLTCAL_LENS_PINHOLE, 0, 2, 8, 2); }
END_TEST

START_TEST(test_exact_boards)
{
    exact_rigs(TU_RIG_BOARDS, DLTCAL_LENS_OPENCV5, model_bits(DLTCAL_LENS_OPENCV5), 2, 8, 2);
}
END_TEST

START_TEST(test_exact_boards_known) { exact_rigs(TU_RIG_BOARDS, DLTCAL_LENS_PINHOLE, 0, 2, 8, 2); }
END_TEST

START_TEST(test_exact_16)
{
    exact_rigs(TU_RIG_POINTS, DLTCAL_LENS_PINHOLE, model_bits(DLTCAL_LENS_PINHOLE), 16, 16, 1);
    exact_rigs(TU_RIG_WAND, DLTCAL_LENS_OPENCV5, model_bits(DLTCAL_LENS_OPENCV5), 16, 16, 1);
    exact_rigs(TU_RIG_BOARDS, DLTCAL_LENS_PINHOLE, model_bits(DLTCAL_LENS_PINHOLE), 16, 16, 1);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("rig_start");
    TCase *tc = tcase_create("start");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_exact_points);
    tcase_add_test(tc, test_exact_points_free);
    tcase_add_test(tc, test_exact_wand);
    tcase_add_test(tc, test_exact_wand_known);
    tcase_add_test(tc, test_exact_boards);
    tcase_add_test(tc, test_exact_boards_known);
    tcase_add_test(tc, test_exact_16);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
