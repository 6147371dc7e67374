/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* demo.c: make demo. Renders a 3D rig of AprilTags from four known cameras,
 * runs `dltcal detect` and `dltcal calibrate` on the images as a user
 * would, and prints each estimate beside its truth.
 *   dltcal-demo DLTCAL DIR */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "render.h"
#include "scene.h"

#define NCAMS 4

static int run(const char *cmd)
{
    printf("$ %s\n", cmd);
    fflush(stdout);
    int r = system(cmd);
    if (r != 0)
        fprintf(stderr, "dltcal-demo: that command failed (status %d)\n", r);
    return r;
}

static double angle_deg(const dltcal_camera *a, const dltcal_camera *b)
{
    const double(*Ra)[3] = a->R, (*Rb)[3] = b->R;
    double tr = 0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            tr += Ra[k][i] * Rb[k][i];
    double c = (tr - 1) / 2;
    return acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180 / 3.141592653589793;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: dltcal-demo DLTCAL DIR\n");
        return 2;
    }
    const char *dltcal = argv[1], *dir = argv[2];
    char path[1024], cmd[4096];
    dltcal_error err = {0};
    mkdir(dir, 0777);

    dltcal_layout rig;
    if (scene_rig(&rig) != DLTCAL_OK)
        return 1;
    snprintf(path, sizeof path, "%s/rig.vnl", dir);
    if (dltcal_layout_write(path, &rig,
                            "three faces of a box corner, 108 tag36h11 tags (m)",
                            &err) != DLTCAL_OK) {
        fprintf(stderr, "dltcal-demo: %s\n", err.message);
        return 1;
    }
    printf("dltcal demo: a 3-face rig of 108 AprilTags (%s), rendered from %d known "
           "cameras into %s\n\n", path, NCAMS, dir);
    dltcal_model truth[NCAMS];
    for (int k = 0; k < NCAMS; k++) {
        render_options opt = {0};
        opt.noise = 2;
        opt.seed = (uint64_t)k + 1;
        render_image im;
        if (scene_camera((uint64_t)k, &rig, &truth[k]) != DLTCAL_OK)
            return 1;
        snprintf(path, sizeof path, "%s/cam%d.truth.cameramodel", dir, k);
        if (dltcal_model_write(path, &truth[k], "the true camera of the demo", &err) ||
            render_tags(&truth[k], &rig, &opt, &im, &err)) {
            fprintf(stderr, "dltcal-demo: %s\n", err.message);
            return 1;
        }
        snprintf(path, sizeof path, "%s/cam%d.pgm", dir, k);
        int st = render_write_pgm(&im, path, &err);
        free(im.pixels);
        if (st != DLTCAL_OK) {
            fprintf(stderr, "dltcal-demo: %s\n", err.message);
            return 1;
        }
    }
    dltcal_layout_free(&rig);

    snprintf(cmd, sizeof cmd, "%s detect %s/cam*.pgm > %s/detections.vnl", dltcal, dir, dir);
    if (run(cmd))
        return 1;
    snprintf(cmd, sizeof cmd,
             "%s calibrate --target %s/rig.vnl %s/detections.vnl --outdir %s/models "
             "--residuals %s/residuals.vnl > %s/summary.vnl",
             dltcal, dir, dir, dir, dir, dir);
    if (run(cmd))
        return 1;
    snprintf(cmd, sizeof cmd, "%s plot residuals %s/residuals.vnl -o %s/residuals.png",
             dltcal, dir, dir);
    if (run(cmd))
        return 1;
    snprintf(cmd, sizeof cmd, "%s plot rig %s/models/cam*.cameramodel -o %s/rig.png", dltcal,
             dir, dir);
    if (run(cmd))
        return 1;

    printf("\n%-5s %-3s %11s %11s %9s\n", "", "", "truth", "estimate", "error");
    int bad = 0;
    for (int k = 0; k < NCAMS; k++) {
        dltcal_model est;
        snprintf(path, sizeof path, "%s/models/cam%d.cameramodel", dir, k);
        if (dltcal_model_read(path, &est, &err) != DLTCAL_OK) {
            fprintf(stderr, "dltcal-demo: %s\n", err.message);
            bad = 1;
            continue;
        }
        static const char *const name[4] = {"fx", "fy", "cx", "cy"};
        for (int i = 0; i < 4; i++)
            printf("%-5s %-3s %11.3f %11.3f %+9.3f\n", i ? "" : (k == 0   ? "cam0"
                                                               : k == 1 ? "cam1"
                                                               : k == 2 ? "cam2"
                                                                        : "cam3"),
                   name[i], truth[k].intrinsics[i], est.intrinsics[i],
                   est.intrinsics[i] - truth[k].intrinsics[i]);
        dltcal_camera a, b;
        dltcal_model_to_camera(&truth[k], &a);
        dltcal_model_to_camera(&est, &b);
        double dc = 0;
        for (int i = 0; i < 3; i++) {
            double ca = -(a.R[0][i] * a.t[0] + a.R[1][i] * a.t[1] + a.R[2][i] * a.t[2]);
            double cb = -(b.R[0][i] * b.t[0] + b.R[1][i] * b.t[1] + b.R[2][i] * b.t[2]);
            dc += (ca - cb) * (ca - cb);
        }
        printf("%-5s rotation off by %.4f deg, centre by %.2f mm\n", "",
               angle_deg(&a, &b), 1000 * sqrt(dc));
        dltcal_model_free(&est);
        dltcal_model_free(&truth[k]);
    }
    printf("\nthe images, detections, summary, models and residuals are in %s;\n"
           "the residuals are drawn in %s/residuals.png, the cameras in %s/rig.png\n", dir,
           dir, dir);
    return bad;
}
