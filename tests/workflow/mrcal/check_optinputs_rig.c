/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_optinputs_rig.c: a board rig's optimization_inputs as
 * mrcal-calibrate-cameras stores them (camera 0 the reference, a frame per
 * instant, an observation per instant and camera), the model's
 * icam_intrinsics, and what mrcal cannot hold refused by name. mrcal's own
 * code reads them in tests/dltcal/check_calibrate_rig.py. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dltcal_workflow.h"
#include "testutil.h"

#define NC 3
#define NB 6

static const unsigned sizes[2 * NC] = {1280, 960, 1280, 960, 1280, 960};

static void make(tu_rig *t)
{
    tu_rng r;
    tu_seed(&r, 25);
    const tu_rig_spec spec = {TU_RIG_BOARDS, NC, NB, 0, DLTCAL_LENS_OPENCV4, 0, 0};
    tu_rig_make(&r, &spec, t);
}

/* Entry name of the archive of text, n elements of size bytes, into x
 * (the size checked). */
static void array(const char *text, const char *name, void *x, size_t n, size_t size)
{
    unsigned char *zip = malloc(strlen(text));
    const size_t len = tu_b85decode(text, zip);
    size_t dlen = 0;
    const unsigned char *d = tu_zip_entry(zip, len, name, &dlen);
    ck_assert_ptr_nonnull(d);
    ck_assert_uint_eq(dlen, 128 + n * size);
    memcpy(x, d + 128, n * size);
    free(zip);
}

static void doubles(const char *text, const char *name, double *x, size_t n)
{
    array(text, name, x, n, sizeof *x);
}

/* x_c = R x + t of pose p, for world point X. */
static void apply(const dltcal_pose *p, const double X[3], double out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = p->R[i][0] * X[0] + p->R[i][1] * X[1] + p->R[i][2] * X[2] + p->t[i];
}

/* Camera 1's extrinsics from camera 0 and board 0's frame map the board's
 * corner 11 where the rig puts it; the observation count, the weights of
 * the outliers and of corners not seen. */
START_TEST(test_layout)
{
    tu_rig t;
    make(&t);
    t.outlier[0] = 1;
    const dltcal_rig_board_solve s = {&t.rig, sizes, 10, 8, TU_RIG_BOARD_PITCH, 0.3};
    char *text = NULL;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_optimization_inputs_rig(&s, &text, NULL, &err), DLTCAL_OK);
    size_t nobs = 0;
    for (size_t b = 0; b < t.rig.nbodies; b++) {
        unsigned seen = 0;
        for (size_t i = t.rig.bodies[b].first; i < t.rig.bodies[b].first + t.rig.bodies[b].n; i++)
            seen |= 1u << t.rig.obs[i].camera;
        nobs += (size_t)__builtin_popcount(seen);
    }
    double ext[(NC - 1) * 6], frames[NB * 6], intr[NC * 8];
    doubles(text, "extrinsics_rt_fromref.npy", ext, (NC - 1) * 6);
    doubles(text, "frames_rt_toref.npy", frames, NB * 6);
    doubles(text, "intrinsics.npy", intr, NC * 8);
    for (int k = 0; k < 8; k++)
        ck_assert(intr[8 + k] == t.rig.cams[1].lens.p[k]);
    /* corner 11 of board 0 through frame 0 and camera 1's extrinsics */
    dltcal_pose f0, e1;
    dltcal_rodrigues_to_matrix(frames, f0.R);
    dltcal_rodrigues_to_matrix(ext, e1.R);
    memcpy(f0.t, frames + 3, sizeof f0.t);
    memcpy(e1.t, ext + 3, sizeof e1.t);
    const double P[3] = {t.board[11].x, t.board[11].y, t.board[11].z};
    double in0[3], got[3], want[3], Xw[3], R[3][3];
    apply(&f0, P, in0);
    apply(&e1, in0, got);
    dltcal_rodrigues_to_matrix(t.rig.bodies[0].x, R);
    for (int i = 0; i < 3; i++)
        Xw[i] = R[i][0] * P[0] + R[i][1] * P[1] + R[i][2] * P[2] + t.rig.bodies[0].x[3 + i];
    apply(&t.rig.cams[1].pose, Xw, want);
    for (int i = 0; i < 3; i++)
        ck_assert(fabs(got[i] - want[i]) <= 1e-12);
    int32_t *idx = malloc(nobs * 3 * sizeof *idx);
    array(text, "indices_frame_camintrinsics_camextrinsics.npy", idx, nobs * 3, sizeof *idx);
    for (size_t k = 0; k < nobs; k++) /* by frame, then camera: mrcal's order */
        ck_assert(idx[3 * k + 2] == idx[3 * k + 1] - 1 &&
                  (k == 0 || idx[3 * k] > idx[3 * k - 3] ||
                   (idx[3 * k] == idx[3 * k - 3] && idx[3 * k + 1] > idx[3 * k - 2])));
    free(idx);
    double *obs = malloc(nobs * 80 * 3 * sizeof *obs);
    doubles(text, "observations_board.npy", obs, nobs * 80 * 3);
    const dltcal_rig_obs *o = &t.rig.obs[0]; /* body 0's first: an outlier */
    ck_assert_uint_eq(o->camera, 0);
    ck_assert(obs[3 * o->mark] == o->q.u && obs[3 * o->mark + 2] == -1);
    size_t unseen = 0;
    for (size_t c = 0; c < nobs * 80; c++)
        unseen += obs[3 * c] == -1 && obs[3 * c + 2] == -1;
    ck_assert_uint_eq(unseen + t.rig.nobs, nobs * 80);
    free(obs);
    /* every camera's model carries it, icam_intrinsics its index */
    dltcal_file_batch batch = {0};
    dltcal_model m;
    ck_assert_int_eq(dltcal_model_from_lens(&t.rig.cams[2].lens, &t.rig.cams[2].pose, 1280,
                                            960, &m, NULL), DLTCAL_OK);
    char path[] = "/tmp/check_optinputs_rig.XXXXXX";
    const int fd = mkstemp(path);
    ck_assert(fd >= 0);
    ck_assert_int_eq(dltcal_model_write_rig_batch(&batch, path, &m, 2, text, NULL, &err),
                     DLTCAL_OK);
    ck_assert_int_eq(dltcal_file_batch_commit(&batch, &err), DLTCAL_OK);
    FILE *f = fopen(path, "r");
    char buf[256];
    int found = 0;
    while (f && fgets(buf, sizeof buf, f))
        found |= strstr(buf, "'icam_intrinsics': 2,") != NULL;
    if (f)
        fclose(f);
    remove(path);
    ck_assert(found);
    ck_assert_int_eq(dltcal_model_write_rig_batch(&batch, path, &m, -1, text, NULL, &err),
                     DLTCAL_EINVAL);
    dltcal_model_free(&m);
    dltcal_free(text);
    tu_rig_free(&t);
}
END_TEST

/* Each thing mrcal cannot hold, named. */
START_TEST(test_refused)
{
    tu_rig t;
    make(&t);
    const dltcal_rig_board_solve s = {&t.rig, sizes, 10, 8, TU_RIG_BOARD_PITCH, 0};
    const dltcal_rig_board_solve coarse = {&t.rig, sizes, 10, 8, 2 * TU_RIG_BOARD_PITCH, 0};
    const dltcal_rig_board_solve none = {&t.rig, sizes, 0, 8, TU_RIG_BOARD_PITCH, 0};
    char *text = NULL;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_optimization_inputs_rig(&none, &text, NULL, &err), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_optimization_inputs_rig(&coarse, &text, NULL, &err),
                     DLTCAL_EUNSUPPORTED);
    ck_assert_msg(strstr(err.message, "is not a corner of the 10 x 8 grid"), "%s", err.message);
    t.rig.cams[1].lens.lensmodel = DLTCAL_LENS_OPENCV5;
    ck_assert_int_eq(dltcal_optimization_inputs_rig(&s, &text, NULL, &err),
                     DLTCAL_EUNSUPPORTED);
    ck_assert_msg(strstr(err.message, "one lens model for every camera"), "%s", err.message);
    t.rig.cams[1].lens.lensmodel = DLTCAL_LENS_OPENCV4;
    t.rig.cams[2].lens.p[DLTCAL_PARAM_SKEW] = 0.5;
    ck_assert_int_eq(dltcal_optimization_inputs_rig(&s, &text, NULL, &err),
                     DLTCAL_EUNSUPPORTED);
    ck_assert_msg(strstr(err.message, "camera 2 has a skew"), "%s", err.message);
    t.rig.cams[2].lens.p[DLTCAL_PARAM_SKEW] = 0;
    t.rig.bodies[3].kind = DLTCAL_RIG_POINT;
    ck_assert_int_eq(dltcal_optimization_inputs_rig(&s, &text, NULL, &err),
                     DLTCAL_EUNSUPPORTED);
    ck_assert_msg(strstr(err.message, "body 3 is not a board"), "%s", err.message);
    for (size_t b = 0; b < t.rig.nbodies; b++) {
        t.rig.bodies[b].kind = DLTCAL_RIG_BOARD;
        t.rig.bodies[b].status = DLTCAL_EUNSEEN;
    }
    ck_assert_int_eq(dltcal_optimization_inputs_rig(&s, &text, NULL, &err), DLTCAL_EINVAL);
    ck_assert_msg(strstr(err.message, "no board instant takes part"), "%s", err.message);
    ck_assert_int_eq(dltcal_optimization_inputs_rig(NULL, &text, NULL, &err), DLTCAL_EINVAL);
    ck_assert_ptr_null(text);
    tu_rig_free(&t);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("optinputs_rig");
    TCase *tc = tcase_create("optinputs_rig");
    tcase_add_test(tc, test_layout);
    tcase_add_test(tc, test_refused);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
