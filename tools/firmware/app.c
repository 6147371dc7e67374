/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* app.c: the firmware programs. Built twice (see the Makefile):
 *   FW_LENS=0  dltcal-pinhole: the pinhole DLT only (dltcal_estimate,
 *              dltcal_decompose, dltcal_calibrate);
 *   FW_LENS=1  dltcal-lens: the same, then dltcal_calibrate_lens
 *              (LENSMODEL_OPENCV4, with RANSAC and the outlier cut);
 *   FW_RIG=1   dltcal-rig: the pinhole DLT, then dltcal_triangulate_batch
 *              (the points from two cameras).
 * Each links the core with a static set of points: that it links at all
 * proves that the functions it calls need no heap, no stdio and no symbol
 * the target lacks, and what it links is what its budget measures. The
 * results go to `fw_result` for a debugger (or an emulator) to read; main
 * returns 0 only when they match the camera the points were made with.
 * It asks no report (NULL): linked with -flto, as the Makefile links it,
 * it then carries neither the report's 12x12 spectrum nor the sigmas. */
#include "dltcal.h"
#include "points.h"

#ifndef FW_LENS
#define FW_LENS 1
#endif
#ifndef FW_RIG
#define FW_RIG 0
#endif

typedef struct {
    int status[5];          /* estimate, decompose, calibrate, lens,
                             * triangulate */
    double dlt_fx;          /* the DLT's fx */
    double refined[4];      /* the refined fx, fy, cx, cy */
    double lens[DLTCAL_NPARAMS];
} fw_result_t;

volatile fw_result_t fw_result;

static double absd(double x) { return x < 0 ? -x : x; }

/* 0 if cam is the camera of points.h. */
static int wrong_camera(const dltcal_camera *cam)
{
    const double got[4] = {cam->fx, cam->fy, cam->cx, cam->cy};
    const double want[4] = {800, 805, 320, 240};
    for (int k = 0; k < 4; k++)
        if (!(absd(got[k] - want[k]) < 1e-6))
            return 1;
    return 0;
}

/* The pinhole DLT: 0 when every call succeeds with the right camera,
 * the refined one in cam. */
static int pinhole(dltcal_camera *cam)
{
    dltcal_projection P;
    dltcal_camera dlt;
    int st[3];
    st[0] = dltcal_estimate(FW_N, fw_world, fw_image, &P, 0);
    st[1] = dltcal_decompose(&P, &dlt, 0);
    st[2] = dltcal_calibrate(FW_N, fw_world, fw_image, 0, cam, 0);
    for (int i = 0; i < 3; i++)
        fw_result.status[i] = st[i];
    fw_result.dlt_fx = dlt.fx;
    fw_result.refined[0] = cam->fx;
    fw_result.refined[1] = cam->fy;
    fw_result.refined[2] = cam->cx;
    fw_result.refined[3] = cam->cy;
    if (st[0] || st[1] || st[2])
        return 1;
    if (wrong_camera(&dlt))
        return 2;
    return wrong_camera(cam) ? 3 : 0;
}

#if FW_LENS
/* The lens calibration of the same points: 0 when it finds the camera,
 * no distortion and no outlier. */
static int lens_calibration(void)
{
    static unsigned char outlier[FW_N];
    static dltcal_lens_view view;
    view.n = FW_N;
    view.world = fw_world;
    view.image = fw_image;
    view.outlier = outlier;
    dltcal_lens_options lo = {0};
    lo.lensmodel = DLTCAL_LENS_OPENCV4;
    lo.reject_outliers = 1;
    dltcal_lens lens;
    int st = dltcal_calibrate_lens(1, &view, &lo, &lens, 0);
    fw_result.status[3] = st;
    if (st)
        return 4;
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        fw_result.lens[k] = lens.p[k];
    return !(absd(lens.p[DLTCAL_PARAM_FX] - 800) < 1e-6 &&
             absd(lens.p[DLTCAL_PARAM_CY] - 240) < 1e-6 &&
             absd(lens.p[DLTCAL_PARAM_K1]) < 1e-9 &&
             absd(lens.p[DLTCAL_PARAM_P2]) < 1e-9 && view.n_used == FW_N) ? 5 : 0;
}
#endif

#if FW_RIG
/* The points triangulated from the calibrated camera a and a second one a
 * unit to its right: 0 when every point comes back. */
static int triangulation(const dltcal_camera *a)
{
    static dltcal_point2 q[2 * FW_N];
    static dltcal_point3 X[FW_N];
    dltcal_camera b = *a;
    b.t[0] -= 1;
    dltcal_rig_camera rig[2] = {{0}, {0}};
    dltcal_compose(a, &rig[0].P);
    dltcal_compose(&b, &rig[1].P);
    for (int i = 0; i < FW_N; i++) {
        q[2 * i] = fw_image[i];
        dltcal_project_world(&b, 1, &fw_world[i], &q[2 * i + 1]);
    }
    size_t failed = 1;
    int st = dltcal_triangulate_batch(2, rig, FW_N, q, 0, X, 0, &failed);
    fw_result.status[4] = st;
    if (st || failed)
        return 6;
    for (int i = 0; i < FW_N; i++)
        if (!(absd(X[i].x - fw_world[i].x) + absd(X[i].y - fw_world[i].y) +
                  absd(X[i].z - fw_world[i].z) < 1e-6))
            return 7;
    return 0;
}
#endif

int main(void)
{
    dltcal_camera cam;
    fw_lattice();
    int st = pinhole(&cam);
#if FW_LENS
    if (st == 0)
        st = lens_calibration();
#endif
#if FW_RIG
    if (st == 0)
        st = triangulation(&cam);
#endif
    return st;
}
