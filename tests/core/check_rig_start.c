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
#include <stdint.h>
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
{ /* r may be NULL when free is 0 */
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
                                      kind == TU_RIG_WAND ? 30 : 0, model, 0, 0};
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

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The start's error of camera poses only: the worst rotation (rad) and
 * centre (relative to the rig's size) against the truth in its frame. */
static double pose_error(const tu_rig *t)
{
    const frame f = truth_frame(t);
    double e = 0, C0[3], size = 0;
    centre_of(&t->truth[0].pose, C0);
    for (size_t k = 1; k < t->rig.ncams; k++) {
        double C[3], d = 0;
        centre_of(&t->truth[k].pose, C);
        for (int i = 0; i < 3; i++)
            d += (C[i] - C0[i]) * (C[i] - C0[i]);
        size = worst(size, f.s * sqrt(d));
    }
    for (size_t k = 0; k < t->rig.ncams; k++) {
        const dltcal_rig_camera_state *a = &t->rig.cams[k], *b = &t->truth[k];
        double Ca[3], Ct[3], Cb[3];
        centre_of(&a->pose, Ca);
        centre_of(&b->pose, Ct);
        frame_point(&f, Ct, Cb);
        for (int i = 0; i < 3; i++) {
            e = worst(e, fabs(Ca[i] - Cb[i]) / size);
            for (int j = 0; j < 3; j++) {
                double Rw = 0;
                for (int m = 0; m < 3; m++)
                    Rw += b->pose.R[i][m] * f.Q[j][m];
                e = worst(e, fabs(a->pose.R[i][j] - Rw));
            }
        }
    }
    return e;
}

/* Which pair weight gives the best starts: rigs of 6 to 8 cameras that
 * each see part of a 5 m cube of points (pairs share from a handful to
 * all of their marks, at parallaxes of a few to 90 degrees), 0.5 px of
 * noise; the start's worst camera error for each weight, median and 90th
 * percentile over the rigs, and how many refinements from it converge. */
START_TEST(test_tree_weights)
{
    enum { RIGS = 96 };
    static const char *name[3] = {"shared marks", "marks x parallax", "spectrum s8/s1"};
    static double err[3][RIGS];
    int ok[3] = {0, 0, 0};
    for (int kind = 0; kind < 3; kind++)
        for (int n = 0; n < RIGS; n++) {
            const tu_rig_spec spec = {TU_RIG_POINTS, 6 + (size_t)(n % 3), 150, 0,
                                      DLTCAL_LENS_PINHOLE, 0, 2.5};
            tu_rig t;
            tu_rng r;
            tu_seed(&r, 5000 + (uint64_t)n);
            tu_rig_make(&r, &spec, &t);
            tu_rig_noise(&r, &t, 0.5);
            no_guess(&r, &t, 0);
            size_t size;
            void *w = workspace(&t.rig, &size);
            dltcal_rig_report rep;
            const int st = dltcal__rig_start_weighted(&t.rig, w, size, &rep, kind);
            err[kind][n] = st == DLTCAL_OK ? pose_error(&t) : INFINITY;
            ok[kind] += st == DLTCAL_OK &&
                        dltcal_rig_refine(&t.rig, NULL, w, size, &rep) == DLTCAL_OK;
            free(w);
            tu_rig_free(&t);
        }
    double med[3];
    for (int kind = 0; kind < 3; kind++) {
        qsort(err[kind], RIGS, sizeof err[kind][0], cmp_double);
        med[kind] = err[kind][RIGS / 2];
        printf("rig start, tree weighed by %s: the worst camera's error median %.3g, "
               "90th percentile %.3g, worst %.3g; %d of %d refined\n", name[kind],
               med[kind], err[kind][RIGS * 9 / 10], err[kind][RIGS - 1], ok[kind], RIGS);
    }
    /* the start's weight (DLTCAL__RIG_WEIGHT_PARALLAX) is the best */
    ck_assert(med[DLTCAL__RIG_WEIGHT_PARALLAX] <= med[0] && med[DLTCAL__RIG_WEIGHT_PARALLAX] <= med[2]);
    ck_assert_int_eq(ok[DLTCAL__RIG_WEIGHT_PARALLAX], RIGS);
}
END_TEST

/* A rig made for a status test: spec's, no guess, intrinsics known. */
static void status_rig(uint64_t seed, const tu_rig_spec *spec, tu_rig *t)
{
    tu_rng r;
    tu_seed(&r, seed);
    tu_rig_make(&r, spec, t);
    no_guess(&r, t, 0);
}

static int start_status(tu_rig *t, dltcal_rig_report *rep)
{
    size_t size;
    void *w = workspace(&t->rig, &size);
    const int st = dltcal_rig_start(&t->rig, w, size, rep);
    free(w);
    return st;
}

/* Cameras 0 and 1 see the first half of the bodies, 2 and 3 the rest. */
static int halves(void *ctx, size_t body, const dltcal_rig_obs *o)
{
    const size_t half = *(const size_t *)ctx;
    return (body < half) == (o->camera < 2);
}

/* Two groups that share nothing: each camera's group named. */
START_TEST(test_disconnected)
{
    static const tu_rig_spec specs[3] = {
        {TU_RIG_POINTS, 4, 80, 0, DLTCAL_LENS_PINHOLE, 0, 0},
        {TU_RIG_WAND, 4, 60, 20, DLTCAL_LENS_PINHOLE, 0, 0},
        {TU_RIG_BOARDS, 4, 12, 0, DLTCAL_LENS_PINHOLE, 0, 0}};
    for (int k = 0; k < 3; k++) {
        tu_rig t;
        status_rig(40 + (uint64_t)k, &specs[k], &t);
        size_t half = specs[k].nbodies / 2;
        tu_rig_keep(&t, halves, &half);
        no_guess(NULL, &t, 0);
        dltcal_rig_report rep;
        ck_assert_int_eq(start_status(&t, &rep), DLTCAL_EDISCONNECTED);
        ck_assert_int_eq(rep.ncomponents, 2);
        ck_assert_int_eq(t.rig.cams[0].component, 0);
        ck_assert_int_eq(t.rig.cams[1].component, 0);
        ck_assert_int_eq(t.rig.cams[2].component, 1);
        ck_assert_int_eq(t.rig.cams[3].component, 1);
        printf("rig start: kind %d, cameras {0, 1} and {2, 3} apart: %s, components "
               "%d %d %d %d\n", specs[k].kind, dltcal_status_name(DLTCAL_EDISCONNECTED),
               t.rig.cams[0].component, t.rig.cams[1].component,
               t.rig.cams[2].component, t.rig.cams[3].component);
        tu_rig_free(&t);
    }
}
END_TEST

/* A camera that sees too few marks: named. */
START_TEST(test_toofew_camera)
{
    static const tu_rig_spec specs[2] = {
        {TU_RIG_POINTS, 4, 60, 0, DLTCAL_LENS_PINHOLE, 0, 0},
        {TU_RIG_BOARDS, 3, 8, 0, DLTCAL_LENS_PINHOLE, 0, 0}};
    for (int k = 0; k < 2; k++) {
        tu_rig t;
        status_rig(50 + (uint64_t)k, &specs[k], &t);
        tu_rig_keep_first(&t, 2, 3); /* camera 2 sees too few marks */
        no_guess(NULL, &t, 0);
        dltcal_rig_report rep;
        ck_assert_int_eq(start_status(&t, &rep), DLTCAL_ETOOFEW);
        ck_assert_uint_eq(rep.bad_camera, 2);
        tu_rig_free(&t);
    }
}
END_TEST

/* Every point on the plane z = 0, two cameras: the pair is named. With a
 * third camera that sees points off the plane, the rig is placed. */
START_TEST(test_coplanar_pair)
{
    const tu_rig_spec spec = {TU_RIG_POINTS, 2, 60, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    status_rig(60, &spec, &t);
    for (size_t b = 0; b < t.nbodies; b++)
        t.truth_bodies[b].x[2] = 0;
    tu_rig_reproject(&t);
    no_guess(NULL, &t, 0);
    dltcal_rig_report rep;
    ck_assert_int_eq(start_status(&t, &rep), DLTCAL_ECOPLANAR);
    ck_assert_uint_eq(rep.bad_pair[0], 0);
    ck_assert_uint_eq(rep.bad_pair[1], 1);
    tu_rig_free(&t);
}
END_TEST

/* A wand that never moves in depth (its ends on the plane z = 0, seen from
 * above): the wand named, not the scene. */
START_TEST(test_wand_without_depth)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 60, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    status_rig(61, &spec, &t);
    for (size_t b = 0; b < t.nbodies; b++) {
        double *x = t.truth_bodies[b].x, n;
        x[2] = x[5] = 0;
        n = sqrt(x[3] * x[3] + x[4] * x[4]);
        x[3] /= n;
        x[4] /= n;
    }
    tu_rig_reproject(&t);
    no_guess(NULL, &t, 0);
    dltcal_rig_report rep;
    const int st = start_status(&t, &rep);
    printf("rig start: a wand in one plane: %s, pair %zu-%zu\n", dltcal_status_name(st),
           rep.bad_pair[0], rep.bad_pair[1]);
    ck_assert_int_eq(st, DLTCAL_EDEGENERATE);
    ck_assert(rep.bad_pair[0] < rep.bad_pair[1] && rep.bad_pair[1] < 3);
    tu_rig_free(&t);
}
END_TEST

/* Both ends of the wand tracked as one marker (a tracker's mistake): each
 * instant's two ends are one point. The start divided by their distance,
 * and by the median of the lengths, before it tested them for 0 (UBSan:
 * float-divide-by-zero, found by a hostile-input review of calibrate-rig). */
START_TEST(test_wand_ends_one_point)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 30, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    status_rig(62, &spec, &t);
    for (size_t b = 0; b < t.rig.nbodies; b++) {
        const dltcal_rig_body *B = &t.rig.bodies[b];
        for (size_t i = B->first; i < B->first + B->n; i++)
            for (size_t j = B->first; j < B->first + B->n; j++)
                if (t.obs[i].mark == 1 && t.obs[j].mark == 0 &&
                    t.obs[j].camera == t.obs[i].camera)
                    t.obs[i].q = t.obs[j].q;
    }
    dltcal_rig_report rep;
    const int st = start_status(&t, &rep);
    printf("rig start: both wand ends one point: %s\n", dltcal_status_name(st));
    ck_assert_int_ne(st, DLTCAL_OK);
    tu_rig_free(&t);
}
END_TEST

/* Bad arguments and non-finite input. */
START_TEST(test_start_invalid)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 30, 10, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    status_rig(62, &spec, &t);
    const size_t need = dltcal_rig_work_size(3, 18, t.rig.nobs);
    void *w = malloc(need);
    dltcal_rig_report rep;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, need, &rep), DLTCAL_OK);
    ck_assert_int_eq(dltcal_rig_start(NULL, w, need, &rep), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_start(&t.rig, NULL, need, &rep), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, need - 1, &rep), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, dltcal_rig_work_size(3, 17, t.rig.nobs), NULL),
                     DLTCAL_EINVAL);
    t.rig.obs = NULL;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, need, &rep), DLTCAL_EINVAL);
    t.rig.obs = t.obs;
    t.obs[3].q.u = NAN;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, need, &rep), DLTCAL_ENONFINITE);
    ck_assert_uint_eq(rep.bad_body, 0);
    t.obs[3].q = t.exact[3];
    t.rig.cams[1].lens.p[DLTCAL_PARAM_CX] = INFINITY;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, need, &rep), DLTCAL_ENONFINITE);
    ck_assert_uint_eq(rep.bad_camera, 1);
    t.rig.cams[1].lens = t.truth[1].lens;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, need, &rep), DLTCAL_OK);
    /* A held pose that is not a rotation, or not finite. */
    t.rig.cams[2].fix_pose = 1;
    const dltcal_pose held = t.rig.cams[2].pose;
    for (int j = 0; j < 3; j++)
        t.rig.cams[2].pose.R[1][j] *= 0.999;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, need, &rep), DLTCAL_EINVAL);
    ck_assert_uint_eq(rep.bad_camera, 2);
    t.rig.cams[2].pose = held;
    t.rig.cams[2].pose.t[1] = NAN;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, need, &rep), DLTCAL_ENONFINITE);
    ck_assert_uint_eq(rep.bad_camera, 2);
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* The same input twice: the same bits, boards and points. */
START_TEST(test_start_deterministic)
{
    static const tu_rig_spec specs[2] = {
        {TU_RIG_WAND, 6, 60, 30, DLTCAL_LENS_OPENCV5, 0, 0},
        {TU_RIG_BOARDS, 5, 12, 0, DLTCAL_LENS_OPENCV5, 0, 0}};
    for (int k = 0; k < 2; k++) {
        tu_rig t;
        tu_rng r;
        status_rig(63 + (uint64_t)k, &specs[k], &t);
        tu_seed(&r, 70);
        tu_rig_noise(&r, &t, 0.3);
        const size_t nb = t.rig.nbodies, nc = t.rig.ncams;
        dltcal_rig_camera_state *c0 = malloc(nc * sizeof *c0), *c1 = malloc(nc * sizeof *c1);
        dltcal_rig_body *b0 = malloc(nb * sizeof *b0), *b1 = malloc(nb * sizeof *b1);
        memcpy(c0, t.rig.cams, nc * sizeof *c0);
        memcpy(b0, t.rig.bodies, nb * sizeof *b0);
        dltcal_rig_report ra, rb;
        ck_assert_int_eq(start_status(&t, &ra), DLTCAL_OK);
        memcpy(c1, t.rig.cams, nc * sizeof *c1);
        memcpy(b1, t.rig.bodies, nb * sizeof *b1);
        memcpy(t.rig.cams, c0, nc * sizeof *c0);
        memcpy(t.rig.bodies, b0, nb * sizeof *b0);
        ck_assert_int_eq(start_status(&t, &rb), DLTCAL_OK);
        ck_assert(memcmp(c1, t.rig.cams, nc * sizeof *c1) == 0);
        ck_assert(memcmp(b1, t.rig.bodies, nb * sizeof *b1) == 0);
        ck_assert(memcmp(&ra, &rb, sizeof ra) == 0);
        free(c0);
        free(c1);
        free(b0);
        free(b1);
        tu_rig_free(&t);
    }
}
END_TEST

/* One wand end runs away: its observations in cameras 1 and 2 made those
 * of the point 3 times as far from camera 0 along its ray (consistent with
 * every epipolar geometry, so only its triangulated length is wrong). The
 * median keeps the scale exact; the mean of the lengths would not. */
START_TEST(test_wand_runaway)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 40, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    status_rig(64, &spec, &t);
    const dltcal_rig_body *B = &t.truth_bodies[0];
    while (B->n < 6) /* a wand all three cameras see */
        B++;
    double C0[3], X[3], Y[3];
    centre_of(&t.truth[0].pose, C0);
    for (int i = 0; i < 3; i++) {
        X[i] = B->x[i] + 0.5 * TU_RIG_WAND_LENGTH * B->x[3 + i];
        Y[i] = C0[i] + 3 * (X[i] - C0[i]);
    }
    int moved = 0;
    for (size_t i = B->first; i < B->first + B->n; i++)
        if (t.obs[i].camera > 0 && t.obs[i].mark == 1)
            moved += tu_rig_project(&t.truth[t.obs[i].camera], Y, &t.obs[i].q);
    ck_assert_int_eq(moved, 2);
    dltcal_rig_report rep;
    ck_assert_int_eq(start_status(&t, &rep), DLTCAL_OK);
    double Ca[3], Cb[3], Ta[3], Tb[3], da = 0, dt = 0;
    centre_of(&t.rig.cams[0].pose, Ca);
    centre_of(&t.rig.cams[2].pose, Cb);
    centre_of(&t.truth[0].pose, Ta);
    centre_of(&t.truth[2].pose, Tb);
    for (int i = 0; i < 3; i++) {
        da += (Ca[i] - Cb[i]) * (Ca[i] - Cb[i]);
        dt += (Ta[i] - Tb[i]) * (Ta[i] - Tb[i]);
    }
    const double e = fabs(sqrt(da / dt) - 1);
    double run = 0;
    for (int i = 0; i < 3; i++) {
        const double d = Y[i] - (B->x[i] - 0.5 * TU_RIG_WAND_LENGTH * B->x[3 + i]);
        run += d * d;
    }
    run = sqrt(run);
    printf("rig start: one wand's length %.2f m for %.2f: the scale %.3g off (a mean of "
           "the %zu lengths: %.3g)\n", run, TU_RIG_WAND_LENGTH, e, t.nbodies,
           (run - TU_RIG_WAND_LENGTH) / (double)t.nbodies / TU_RIG_WAND_LENGTH);
    ck_assert(e <= 1e-9);
    tu_rig_free(&t);
}
END_TEST

/* Two cameras held (their poses given: the world's frame and, for points
 * alone, its scale): the start keeps them, and the refinement goes back to
 * the truth itself. */
START_TEST(test_held_cameras)
{
    const tu_rig_spec spec = {TU_RIG_POINTS, 5, 80, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    status_rig(65, &spec, &t);
    t.rig.cams[1] = t.truth[1];
    t.rig.cams[3] = t.truth[3];
    t.rig.cams[0].fix_pose = 0;
    t.rig.cams[1].fix_pose = t.rig.cams[3].fix_pose = 1;
    size_t size;
    void *w = workspace(&t.rig, &size);
    dltcal_rig_report rep;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, size, &rep), DLTCAL_OK);
    ck_assert(memcmp(&t.rig.cams[1].pose, &t.truth[1].pose, sizeof(dltcal_pose)) == 0);
    ck_assert(memcmp(&t.rig.cams[3].pose, &t.truth[3].pose, sizeof(dltcal_pose)) == 0);
    ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_OK);
    double e = 0;
    for (size_t k = 0; k < t.rig.ncams; k++) {
        double Ca[3], Cb[3];
        centre_of(&t.rig.cams[k].pose, Ca);
        centre_of(&t.truth[k].pose, Cb);
        for (int i = 0; i < 3; i++)
            e = worst(e, fabs(Ca[i] - Cb[i]));
    }
    for (size_t b = 0; b < t.rig.nbodies; b++)
        for (int i = 0; i < 3; i++)
            e = worst(e, fabs(t.rig.bodies[b].x[i] - t.truth_bodies[b].x[i]));
    printf("rig start + refine, cameras 1 and 3 held at their poses: error %.3g\n", e);
    ck_assert(e <= 1e-9);
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* dltcal_rig_transform: X' = s R X + t; the pixels the rig predicts do not
 * change; the wand's length scales. */
START_TEST(test_transform)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 20, 10, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    status_rig(66, &spec, &t);
    tu_rig_reset(&t); /* the truth */
    double R[3][3], tr[3] = {1.5, -2, 0.25};
    const double rv[3] = {0.3, -0.2, 1.1};
    tu_rotvec_matrix(rv, R);
    const double s = 1000; /* m to mm */
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])R, tr, s), DLTCAL_OK);
    ck_assert(fabs(t.rig.wand_length - 1000 * TU_RIG_WAND_LENGTH) <= 1e-9);
    size_t size;
    void *w = workspace(&t.rig, &size);
    dltcal_rig_report rep;
    ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rep), DLTCAL_OK);
    ck_assert(rep.rms_start_px <= 1e-9); /* the same pixels */
    double C[3], Ct[3], X[3];
    centre_of(&t.rig.cams[2].pose, C);
    centre_of(&t.truth[2].pose, Ct);
    for (int i = 0; i < 3; i++)
        X[i] = s * (R[i][0] * Ct[0] + R[i][1] * Ct[1] + R[i][2] * Ct[2]) + tr[i];
    for (int i = 0; i < 3; i++)
        ck_assert(fabs(C[i] - X[i]) <= 1e-9 * s);
    /* not a rotation, a bad scale; boards keep their unit */
    double M[3][3];
    memcpy(M, R, sizeof M);
    M[0][0] += 1e-6;
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])M, tr, 1), DLTCAL_EINVAL);
    for (int j = 0; j < 3; j++)
        M[0][j] = -R[0][j]; /* det -1 */
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])M, tr, 1), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])R, tr, 0), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])R, tr, NAN), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_transform(NULL, (const double(*)[3])R, tr, 1), DLTCAL_EINVAL);
    /* a scale or a shift that would overflow: refused, nothing changed (it
     * wrote infinite translations) */
    const double wand = t.rig.wand_length, t0 = t.rig.cams[1].pose.t[0];
    const double huge[3] = {1e308, 0, 0};
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])R, tr, 1e308),
                     DLTCAL_ENONFINITE);
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])R, huge, 1),
                     DLTCAL_ENONFINITE);
    ck_assert(t.rig.wand_length == wand && t.rig.cams[1].pose.t[0] == t0);
    free(w);
    tu_rig_free(&t);
    const tu_rig_spec bs = {TU_RIG_BOARDS, 2, 3, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    status_rig(67, &bs, &t);
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])R, tr, 2), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_transform(&t.rig, (const double(*)[3])R, tr, 1), DLTCAL_OK);
    tu_rig_free(&t);
}
END_TEST

/* The workspace's formula, as dltcal_rig_start(3) states it, and its
 * overflow. */
START_TEST(test_work_size)
{
    for (size_t nc = 1; nc <= 32; nc += 7)
        for (size_t nf = 0; nf <= 600; nf += 97)
            for (size_t no = 0; no <= 100000; no += 33333)
                ck_assert_uint_eq(dltcal_rig_work_size(nc, nf, no),
                                  8 * (256 * nc + nf * nf + 4 * nf + 10 * no) + 64);
    ck_assert_uint_eq(dltcal_rig_work_size(2, (size_t)1 << 40, 10), 0);
    ck_assert_uint_eq(dltcal_rig_work_size(2, 10, SIZE_MAX / 8), 0);
    ck_assert_uint_eq(dltcal_rig_work_size(SIZE_MAX, 10, 10), 0);
}
END_TEST

/* A rigid 3D target instead of a flat board (its points on three planes
 * 4 cm apart): each view through the DLT on the rays, back to 1e-9. */
START_TEST(test_exact_target3d)
{
    const tu_rig_spec spec = {TU_RIG_BOARDS, 4, 10, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    status_rig(68, &spec, &t);
    for (size_t m = 0; m < t.rig.nboard; m++)
        t.board[m].z = 0.04 * (double)(m % 3);
    tu_rig_reproject(&t);
    size_t size;
    void *w = workspace(&t.rig, &size);
    dltcal_rig_report rs, rr;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, size, &rs), DLTCAL_OK);
    ck_assert_int_eq(dltcal_rig_refine(&t.rig, NULL, w, size, &rr), DLTCAL_OK);
    const frame f = truth_frame(&t);
    const double e = start_error(&t, &f);
    printf("rig start + refine, a 3D target: start rms %.3g px, error %.3g\n", rs.rms_px, e);
    ck_assert(e <= 1e-9);
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* A rig of spec drawn from seed (r, out), without a guess (its model's
 * intrinsics free), 0.25 px of noise; returns its planted marks, none yet
 * (calloc'd). */
static unsigned char *noisy_rig(tu_rng *r, uint64_t seed, const tu_rig_spec *spec, tu_rig *t)
{
    tu_seed(r, seed);
    tu_rig_make(r, spec, t);
    no_guess(r, t, spec->model == DLTCAL_LENS_PINHOLE ? 0 : model_bits(spec->model));
    tu_rig_noise(r, t, 0.25);
    unsigned char *planted = calloc(t->rig.nobs, 1);
    ck_assert(planted);
    return planted;
}

/* Observation i of t moved lo to hi px in a random direction, and marked
 * in planted. */
static void plant(tu_rng *r, tu_rig *t, size_t i, double lo, double hi,
                  unsigned char *planted)
{
    const double a = tu_uniform(r, 0, 2 * M_PI), d = tu_uniform(r, lo, hi);
    t->obs[i].q.u += d * cos(a);
    t->obs[i].q.v += d * sin(a);
    planted[i] = 1;
}

/* The largest distance (m) of a camera's centre from the truth's, in the
 * result's frame. */
static double centre_error(const tu_rig *t, const frame *f)
{
    double e = 0;
    for (size_t k = 0; k < t->rig.ncams; k++) {
        double Ca[3], Ct[3], Cb[3];
        centre_of(&t->rig.cams[k].pose, Ca);
        centre_of(&t->truth[k].pose, Ct);
        frame_point(f, Ct, Cb);
        e = worst(e, sqrt((Ca[0] - Cb[0]) * (Ca[0] - Cb[0]) + (Ca[1] - Cb[1]) * (Ca[1] - Cb[1]) +
                          (Ca[2] - Cb[2]) * (Ca[2] - Cb[2])));
    }
    return e;
}

/* t's start (its cameras' centres then within *e_start of the truth, if
 * not NULL), then its refinement with outlier rejection, both asserted
 * to succeed, their reports into rs and rr; *found and *wrong (out): the
 * planted observations marked outliers, and the others marked. */
static void start_and_cut(tu_rig *t, const unsigned char *planted, double *e_start,
                          dltcal_rig_report *rs, dltcal_rig_report *rr, size_t *found,
                          size_t *wrong)
{
    size_t size;
    void *w = workspace(&t->rig, &size);
    dltcal_rig_options o = {0};
    o.reject_outliers = 1;
    ck_assert_int_eq(dltcal_rig_start(&t->rig, w, size, rs), DLTCAL_OK);
    if (e_start) {
        const frame f = truth_frame(t);
        *e_start = centre_error(t, &f);
    }
    ck_assert_int_eq(dltcal_rig_refine(&t->rig, &o, w, size, rr), DLTCAL_OK);
    free(w);
    *found = *wrong = 0;
    for (size_t i = 0; i < t->rig.nobs; i++) {
        *found += planted[i] && t->outlier[i];
        *wrong += !planted[i] && t->outlier[i];
    }
}

/* Planted outliers (2 % of the observations 10 to 50 px off) through the
 * start (no robust estimator there) and the refinement's cut: all found. */
START_TEST(test_outliers_from_start)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 5, 80, 40, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    tu_rng r;
    unsigned char *planted = noisy_rig(&r, 69, &spec, &t);
    size_t np = 0, found = 0, wrong = 0;
    for (size_t i = 0; i < t.rig.nobs; i++)
        if (tu_uniform(&r, 0, 1) < 0.02) {
            plant(&r, &t, i, 10, 50, planted);
            np++;
        }
    dltcal_rig_report rs, rr;
    start_and_cut(&t, planted, NULL, &rs, &rr, &found, &wrong);
    printf("rig start + refine: %zu outliers planted in %zu, start rms %.2f px; %zu found, "
           "%zu good ones cut, rms %.3f px after %d rounds\n", np, t.rig.nobs, rs.rms_px,
           found, wrong, rr.rms_px, rr.rounds);
    ck_assert_uint_eq(found, np);
    ck_assert_uint_le(wrong, 2);
    free(planted);
    tu_rig_free(&t);
}
END_TEST

/* A tracker's wrong points (DeepLabCut's low-likelihood ends, kept): in
 * every 10th wand instant one end in one camera is 200 to 800 px off,
 * over 0.25 px of noise. The start mends those wands' marks (rig_start.c,
 * mend_marks), so the refinement with outlier rejection marks the wrong
 * ends alone: before, the start's wands followed them, and the first cut
 * marked each such wand's every observation (42 good ones here). The
 * cameras' centres end within 4 mm (2.4 mm on the same rig without the
 * wrong ends), at the noise. */
START_TEST(test_wrong_wand_ends)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 4, 60, 150, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    tu_rng r;
    unsigned char *planted = noisy_rig(&r, 71, &spec, &t);
    size_t np = 0, found = 0, wrong = 0;
    for (size_t b = 0; b < t.rig.nbodies; b += 10) {
        const dltcal_rig_body *B = &t.rig.bodies[b];
        if (B->kind != DLTCAL_RIG_WAND || B->n == 0)
            continue;
        plant(&r, &t, B->first + (size_t)tu_uniform(&r, 0, (double)B->n - 1e-9), 200, 800,
              planted);
        np++;
    }
    dltcal_rig_report rs, rr;
    double e_start;
    start_and_cut(&t, planted, &e_start, &rs, &rr, &found, &wrong);
    const frame f = truth_frame(&t);
    const double e = centre_error(&t, &f);
    printf("rig start + refine, wand: %zu wrong ends in %zu observations; cameras' centres "
           "within %.2g m at the start (rms %.1f px); %zu found, %zu good ones cut, centres "
           "within %.2g m, rms %.3f px after %d rounds\n",
           np, t.rig.nobs, e_start, rs.rms_px, found, wrong, e, rr.rms_px, rr.rounds);
    fflush(stdout);
    ck_assert_msg(e_start <= 1e-2, "start: centres %g m off", e_start);
    ck_assert_uint_eq(found, np);
    ck_assert_uint_le(wrong, 2);
    ck_assert_msg(e <= 4e-3 && rr.rms_px <= 0.3, "centres %g m, rms %g px", e, rr.rms_px);
    free(planted);
    tu_rig_free(&t);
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
    tcase_add_test(tc, test_tree_weights);
    tcase_add_test(tc, test_disconnected);
    tcase_add_test(tc, test_toofew_camera);
    tcase_add_test(tc, test_coplanar_pair);
    tcase_add_test(tc, test_wand_without_depth);
    tcase_add_test(tc, test_wand_ends_one_point);
    tcase_add_test(tc, test_start_invalid);
    tcase_add_test(tc, test_start_deterministic);
    tcase_add_test(tc, test_wand_runaway);
    tcase_add_test(tc, test_held_cameras);
    tcase_add_test(tc, test_transform);
    tcase_add_test(tc, test_work_size);
    tcase_add_test(tc, test_exact_target3d);
    tcase_add_test(tc, test_outliers_from_start);
    tcase_add_test(tc, test_wrong_wand_ends);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
