/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_rig_calibrate.c: dltcal_rig_calibrate is dltcal_rig_start and the
 * staged dltcal_rig_refine calls made by hand, bit for bit (rigs made
 * through mrcal_project, tests/lib/testutil.c); each stage's failure is
 * provoked and its report says which stage it was; NULL and invalid
 * arguments are refused before anything is written. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dltcal.h"
#include "testutil.h"

#define CORE (1u << DLTCAL_PARAM_FX | 1u << DLTCAL_PARAM_FY | 1u << DLTCAL_PARAM_CX | \
              1u << DLTCAL_PARAM_CY)

/* The workspace dltcal_rig_calibrate documents: nfree the larger of 6
 * ncams and the refinement's rows for the cameras as they are. */
static size_t need(const dltcal_rig *rig)
{
    size_t nfree = 0;
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal_rig_camera_state *c = &rig->cams[k];
        const int np = dltcal_lensmodel_nparams(c->lens.lensmodel);
        nfree += c->fix_pose ? 0 : 6;
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            nfree += (c->free >> a & 1u) && (a < np || a == DLTCAL_PARAM_SKEW);
    }
    if (nfree < 6 * rig->ncams)
        nfree = 6 * rig->ncams;
    return dltcal_rig_work_size(rig->ncams, nfree, rig->nobs);
}

/* A rig of spec with nothing known but the intrinsics, and those off: the
 * poses the identity (camera 0 held), the focal lengths 3 % off, no
 * distortion, the intrinsics of free freed; noise of sigma px and, with
 * outliers, three observations 40 px off. */
static void make(uint64_t seed, const tu_rig_spec *spec, unsigned free, double sigma,
                 int outliers, tu_rig *t)
{
    tu_rng r;
    tu_seed(&r, seed);
    tu_rig_make(&r, spec, t);
    tu_rig_noise(&r, t, sigma);
    for (int i = 0; outliers && i < 3; i++)
        t->obs[(size_t)(17 + 101 * i) % t->rig.nobs].q.u += 40;
    for (size_t k = 0; k < t->rig.ncams; k++) {
        dltcal_rig_camera_state *c = &t->rig.cams[k];
        memset(&c->pose, 0, sizeof c->pose);
        c->pose.R[0][0] = c->pose.R[1][1] = c->pose.R[2][2] = 1;
        c->fix_pose = k == 0;
        c->free = free;
        c->lens.p[DLTCAL_PARAM_FX] *= 1.03;
        c->lens.p[DLTCAL_PARAM_FY] *= 0.97;
        for (int a = DLTCAL_PARAM_K1; a < DLTCAL_PARAM_SKEW; a++)
            c->lens.p[a] = 0;
    }
    for (size_t b = 0; b < t->rig.nbodies; b++)
        memset(t->rig.bodies[b].x, 0, sizeof t->rig.bodies[b].x);
}

static int calibrate(tu_rig *t, const dltcal_rig_options *o, dltcal_rig_report *rep)
{
    const size_t size = need(&t->rig);
    void *w = malloc(size);
    ck_assert_ptr_nonnull(w);
    const int st = dltcal_rig_calibrate(&t->rig, o, w, size, rep);
    free(w);
    return st;
}

/* What progress saw: the calls in round 0, in later rounds, and whether a
 * round 0 came after a later one. */
typedef struct {
    int first, later, disorder;
} seen;

static void progress(void *ctx, int round, int iteration, double rms)
{
    seen *s = ctx;
    (void)iteration;
    (void)rms;
    if (round == 0)
        s->first++, s->disorder |= s->later > 0;
    else
        s->later++;
}

/* The calls by hand: the start, the core intrinsics alone (when more are
 * free) without the cut, then everything with it. */
static int by_hand(tu_rig *t, const dltcal_rig_options *o, dltcal_rig_report rep[3])
{
    const size_t size = need(&t->rig);
    void *w = malloc(size);
    ck_assert_ptr_nonnull(w);
    unsigned keep[DLTCAL_RIG_MAX_CAMERAS];
    int more = 0;
    memset(rep, 0, 3 * sizeof *rep);
    for (size_t k = 0; k < t->rig.ncams; k++)
        more |= (keep[k] = t->rig.cams[k].free) & ~CORE;
    int st = dltcal_rig_start(&t->rig, w, size, &rep[0]);
    dltcal_rig_options first = *o;
    first.reject_outliers = 0;
    for (size_t k = 0; more && st == DLTCAL_OK && k < t->rig.ncams; k++)
        t->rig.cams[k].free &= CORE;
    if (more && st == DLTCAL_OK)
        st = dltcal_rig_refine(&t->rig, &first, w, size, &rep[1]);
    for (size_t k = 0; k < t->rig.ncams; k++)
        t->rig.cams[k].free = keep[k];
    if (st == DLTCAL_OK)
        st = dltcal_rig_refine(&t->rig, o, w, size, &rep[2]);
    free(w);
    return st;
}

/* The same rig twice: dltcal_rig_calibrate (with progress, which changes
 * nothing) against the calls by hand. Returns the rounds of the first
 * stage's refinement (0 when it was not staged). */
static int same_as_by_hand(uint64_t seed, const tu_rig_spec *spec, unsigned free)
{
    tu_rig a, b;
    make(seed, spec, free, 0.3, 1, &a);
    make(seed, spec, free, 0.3, 1, &b);
    seen s = {0, 0, 0};
    dltcal_rig_options o = {0};
    o.reject_outliers = 1;
    dltcal_rig_options op = o;
    op.progress = progress;
    op.progress_ctx = &s;
    dltcal_rig_report ra, rb[3];
    ck_assert_int_eq(calibrate(&a, &op, &ra), DLTCAL_OK);
    ck_assert_int_eq(by_hand(&b, &o, rb), DLTCAL_OK);
    const size_t nc = a.rig.ncams;
    ck_assert(memcmp(a.rig.cams, b.rig.cams, nc * sizeof *a.rig.cams) == 0);
    ck_assert(memcmp(a.rig.bodies, b.rig.bodies, a.rig.nbodies * sizeof *a.rig.bodies) == 0);
    ck_assert(memcmp(a.rig.outlier, b.rig.outlier, a.rig.nobs) == 0);
    for (size_t k = 0; k < nc; k++)
        ck_assert_uint_eq(a.rig.cams[k].free, free);
    ck_assert_int_eq(ra.rounds, rb[1].rounds + rb[2].rounds);
    ck_assert_int_eq(ra.iterations, rb[1].iterations + rb[2].iterations);
    ck_assert(memcmp(&ra.rms_start_px, &rb[0].rms_px, sizeof(double)) == 0);
    ck_assert(memcmp(&ra.rms_px, &rb[2].rms_px, sizeof(double)) == 0);
    ck_assert(memcmp(&ra.sigma_px, &rb[2].sigma_px, sizeof(double)) == 0);
    ck_assert(ra.n_obs == rb[2].n_obs && ra.n_outliers == rb[2].n_outliers &&
              ra.n_params == rb[2].n_params);
    for (int i = 0; i < 3; i++) /* the three planted among those cut */
        ck_assert_int_eq(a.rig.outlier[(size_t)(17 + 101 * i) % a.rig.nobs], 1);
    ck_assert_int_eq(s.first, rb[1].iterations);
    ck_assert_int_eq(s.later, rb[2].iterations);
    ck_assert_int_eq(s.disorder, 0);
    printf("rig calibrate: kind %d, %zu cameras, model %d, free %#x: %d + %d rounds, "
           "%d + %d steps, rms %.4f px from %.4f, %zu outliers: the calls by hand's bits\n",
           spec->kind, nc, spec->model, free, rb[1].rounds, rb[2].rounds, rb[1].iterations,
           rb[2].iterations, ra.rms_px, ra.rms_start_px, ra.n_outliers);
    tu_rig_free(&a);
    tu_rig_free(&b);
    return rb[1].rounds;
}

static unsigned model_bits(dltcal_lensmodel m)
{
    return (1u << dltcal_lensmodel_nparams(m)) - 1;
}

START_TEST(test_staged_wand)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 4, 60, 20, DLTCAL_LENS_OPENCV5, 0, 0};
    ck_assert_int_eq(same_as_by_hand(1, &spec, model_bits(DLTCAL_LENS_OPENCV5)), 1);
}
END_TEST

START_TEST(test_staged_boards)
{
    const tu_rig_spec spec = {TU_RIG_BOARDS, 3, 12, 0, DLTCAL_LENS_OPENCV5, 0, 0};
    ck_assert_int_eq(same_as_by_hand(2, &spec, model_bits(DLTCAL_LENS_OPENCV5)), 1);
}
END_TEST

/* The skew beyond the core intrinsics stages the refinement too; the core
 * alone, or bits a pinhole lacks, do not. */
START_TEST(test_when_staged)
{
    const tu_rig_spec pin = {TU_RIG_WAND, 3, 60, 20, DLTCAL_LENS_PINHOLE, 0, 0};
    ck_assert_int_eq(same_as_by_hand(3, &pin, CORE), 0);
    ck_assert_int_eq(same_as_by_hand(3, &pin, CORE | 1u << DLTCAL_PARAM_SKEW), 1);
    tu_rig a, b;
    make(3, &pin, CORE | 1u << DLTCAL_PARAM_K1, 0.3, 1, &a);
    make(3, &pin, CORE, 0.3, 1, &b);
    dltcal_rig_options o = {0};
    o.reject_outliers = 1;
    dltcal_rig_report ra, rb;
    ck_assert_int_eq(calibrate(&a, &o, &ra), DLTCAL_OK);
    ck_assert_int_eq(calibrate(&b, &o, &rb), DLTCAL_OK);
    for (size_t k = 0; k < a.rig.ncams; k++)
        ck_assert(memcmp(&a.rig.cams[k].pose, &b.rig.cams[k].pose, sizeof(dltcal_pose)) == 0 &&
                  memcmp(a.rig.cams[k].lens.p, b.rig.cams[k].lens.p, sizeof b.rig.cams[k].lens.p) == 0);
    ck_assert_int_eq(ra.rounds, rb.rounds);
    tu_rig_free(&a);
    tu_rig_free(&b);
}
END_TEST

/* Cameras 0 and 1 see the first half of the bodies, 2 and 3 the rest. */
static int halves(void *ctx, size_t body, const dltcal_rig_obs *o)
{
    const size_t half = *(const size_t *)ctx;
    return (body < half) == (o->camera < 2);
}

/* The start fails: report->rounds 0, the start's detail. */
START_TEST(test_start_fails)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 4, 60, 20, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    make(4, &spec, model_bits(DLTCAL_LENS_OPENCV5), 0, 0, &t);
    size_t half = spec.nbodies / 2;
    tu_rig_keep(&t, halves, &half);
    dltcal_rig_report rep;
    ck_assert_int_eq(calibrate(&t, NULL, &rep), DLTCAL_EDISCONNECTED);
    ck_assert_int_eq(rep.rounds, 0);
    ck_assert_int_eq(rep.iterations, 0);
    ck_assert_int_eq(rep.ncomponents, 2);
    ck_assert_int_eq(t.rig.cams[2].component, 1);
    ck_assert_uint_eq(t.rig.cams[2].free, model_bits(DLTCAL_LENS_OPENCV5));
    printf("rig calibrate: the start fails: %s, rounds %d, %d groups\n",
           dltcal_status_name(DLTCAL_EDISCONNECTED), rep.rounds, rep.ncomponents);
    tu_rig_free(&t);
}
END_TEST

/* The first stage's refinement fails (one step allowed, far from the
 * minimum): report->rounds 1, and the free bits are back. */
START_TEST(test_first_stage_fails)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 4, 60, 20, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    make(5, &spec, model_bits(DLTCAL_LENS_OPENCV5), 0.3, 0, &t);
    dltcal_rig_options o = {0};
    o.max_iterations = 1;
    dltcal_rig_report rep;
    ck_assert_int_eq(calibrate(&t, &o, &rep), DLTCAL_EDIVERGED);
    ck_assert_int_eq(rep.rounds, 1);
    ck_assert_int_eq(rep.iterations, 1);
    ck_assert(rep.rms_start_px > rep.rms_px);
    for (size_t k = 0; k < t.rig.ncams; k++)
        ck_assert_uint_eq(t.rig.cams[k].free, model_bits(DLTCAL_LENS_OPENCV5));
    printf("rig calibrate: the first refinement fails: %s, rounds %d, rms %.3g px from "
           "%.3g px\n", dltcal_status_name(DLTCAL_EDIVERGED), rep.rounds, rep.rms_px,
           rep.rms_start_px);
    tu_rig_free(&t);
}
END_TEST

/* The last stage fails: camera 2's 7 observations (14 residuals) place it
 * and fit its core intrinsics and pose (10 unknowns), not all of its
 * intrinsics too (15): report->rounds 2, the camera named. */
START_TEST(test_last_stage_fails)
{
    const tu_rig_spec spec = {TU_RIG_POINTS, 4, 80, 0, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    make(6, &spec, model_bits(DLTCAL_LENS_OPENCV5), 0, 0, &t);
    t.rig.cams[1].fix_pose = 1; /* points alone: the scale held */
    t.rig.cams[1].pose = t.truth[1].pose;
    t.rig.cams[0].pose = t.truth[0].pose;
    tu_rig_keep_first(&t, 2, 7);
    dltcal_rig_report rep;
    ck_assert_int_eq(calibrate(&t, NULL, &rep), DLTCAL_ETOOFEW);
    ck_assert_int_eq(rep.rounds, 2);
    ck_assert_uint_eq(rep.bad_camera, 2);
    ck_assert_int_eq(t.rig.cams[2].status, DLTCAL_ETOOFEW);
    printf("rig calibrate: the last refinement fails: %s, rounds %d, camera %zu\n",
           dltcal_status_name(DLTCAL_ETOOFEW), rep.rounds, rep.bad_camera);
    tu_rig_free(&t);
}
END_TEST

/* A call refused: the status, and rig as it was. */
static void refused(tu_rig *t, const dltcal_rig_options *o, void *w, size_t size, int want)
{
    const size_t nc = t->rig.ncams, nb = t->rig.nbodies;
    dltcal_rig_camera_state *cams = malloc(nc * sizeof *cams);
    dltcal_rig_body *bodies = malloc(nb * sizeof *bodies);
    ck_assert(cams && bodies);
    memcpy(cams, t->rig.cams, nc * sizeof *cams);
    memcpy(bodies, t->rig.bodies, nb * sizeof *bodies);
    dltcal_rig_report rep;
    ck_assert_int_eq(dltcal_rig_calibrate(&t->rig, o, w, size, &rep), want);
    ck_assert_int_eq(rep.rounds, 0);
    ck_assert(memcmp(cams, t->rig.cams, nc * sizeof *cams) == 0);
    ck_assert(memcmp(bodies, t->rig.bodies, nb * sizeof *bodies) == 0);
    free(cams);
    free(bodies);
}

START_TEST(test_invalid)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 40, 0, DLTCAL_LENS_OPENCV5, 0, 0};
    tu_rig t;
    make(7, &spec, model_bits(DLTCAL_LENS_OPENCV5), 0.3, 0, &t);
    const size_t size = need(&t.rig);
    void *w = malloc(size);
    ck_assert_ptr_nonnull(w);
    dltcal_rig_report rep;
    ck_assert_int_eq(dltcal_rig_calibrate(NULL, NULL, w, size, &rep), DLTCAL_EINVAL);
    refused(&t, NULL, NULL, size, DLTCAL_EINVAL);
    refused(&t, NULL, w, size - 1, DLTCAL_EINVAL); /* enough for the start, not all */
    dltcal_rig_options o = {0};
    o.max_iterations = -1;
    refused(&t, &o, w, size, DLTCAL_EINVAL);
    const double bad_k[3] = {-1, INFINITY, NAN};
    for (int i = 0; i < 3; i++) {
        dltcal_rig_options ok = {0};
        ok.k_sigma = bad_k[i];
        refused(&t, &ok, w, size, DLTCAL_EINVAL);
    }
    o.max_iterations = 0;
    o.reject_outliers = 1;
    unsigned char *outlier = t.rig.outlier;
    t.rig.outlier = NULL;
    refused(&t, &o, w, size, DLTCAL_EINVAL); /* the cut without its array */
    t.rig.outlier = outlier;
    t.rig.cams[0].fix_pose = 0;
    refused(&t, NULL, w, size, DLTCAL_EINVAL); /* no camera held: no frame */
    t.rig.cams[0].fix_pose = 1;
    t.rig.cams[1].lens.p[DLTCAL_PARAM_FY] = -1;
    refused(&t, NULL, w, size, DLTCAL_EINVAL);
    t.rig.cams[1].lens.p[DLTCAL_PARAM_FY] = NAN;
    refused(&t, NULL, w, size, DLTCAL_ENONFINITE);
    t.rig.cams[1].lens.p[DLTCAL_PARAM_FY] = t.rig.cams[1].lens.p[DLTCAL_PARAM_FX];
    const double u = t.obs[5].q.u;
    t.obs[5].q.u = INFINITY;
    refused(&t, NULL, w, size, DLTCAL_ENONFINITE);
    t.obs[5].q.u = u;
    ck_assert_int_eq(dltcal_rig_calibrate(&t.rig, NULL, w, size, NULL), DLTCAL_OK);
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* NULL options are the zeroed ones, bit for bit. */
START_TEST(test_null_options)
{
    const tu_rig_spec spec = {TU_RIG_BOARDS, 2, 10, 0, DLTCAL_LENS_OPENCV4, 0, 0};
    tu_rig a, b;
    make(8, &spec, model_bits(DLTCAL_LENS_OPENCV4), 0.3, 0, &a);
    make(8, &spec, model_bits(DLTCAL_LENS_OPENCV4), 0.3, 0, &b);
    const dltcal_rig_options zero = {0};
    dltcal_rig_report ra, rb;
    ck_assert_int_eq(calibrate(&a, NULL, &ra), DLTCAL_OK);
    ck_assert_int_eq(calibrate(&b, &zero, &rb), DLTCAL_OK);
    ck_assert(memcmp(a.rig.cams, b.rig.cams, a.rig.ncams * sizeof *a.rig.cams) == 0);
    ck_assert(memcmp(&ra, &rb, sizeof ra) == 0);
    tu_rig_free(&a);
    tu_rig_free(&b);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("rig_calibrate");
    TCase *tc = tcase_create("calibrate");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_staged_wand);
    tcase_add_test(tc, test_staged_boards);
    tcase_add_test(tc, test_when_staged);
    tcase_add_test(tc, test_start_fails);
    tcase_add_test(tc, test_first_stage_fails);
    tcase_add_test(tc, test_last_stage_fails);
    tcase_add_test(tc, test_invalid);
    tcase_add_test(tc, test_null_options);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
