/* demo_core.c: the core library on built-in data. A calibration rig (three
 * orthogonal faces of a box corner, a 9 x 9 grid of points on each, 0.4 m
 * on a side) is seen by a known camera; its pixels get 0.3 px of seeded
 * noise; dltcal_calibrate recovers the camera, printed beside the truth. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "dltcal.h"

#define GRID 9
#define NPTS (3 * GRID * GRID)

static uint64_t state = 20261212;

static double gauss(void)
{
    /* Box-Muller on xorshift64: seeded, the same on every machine. */
    double u[2];
    for (int i = 0; i < 2; i++) {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        u[i] = ((double)(state >> 11) + 0.5) * 0x1.0p-53;
    }
    return sqrt(-2 * log(u[0])) * cos(6.283185307179586 * u[1]);
}

int main(void)
{
    dltcal_camera truth = {0};
    truth.fx = 1450;
    truth.fy = 1447;
    truth.cx = 962.5;
    truth.cy = 541.25;
    /* The camera looks at the corner (0,0,0) of the rig from (1, 1.2, 0.9) m. */
    const double C[3] = {1.0, 1.2, 0.9};
    {
        /* Aim the optical axis (row 3 of R) at the rig's centre. */
        double d[3] = {0.15 - C[0], 0.15 - C[1], 0.15 - C[2]};
        double nd = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        double up[3] = {0, 0, -1}; /* image "down" is world -z */
        double z[3] = {d[0] / nd, d[1] / nd, d[2] / nd};
        double x[3] = {z[1] * up[2] - z[2] * up[1], z[2] * up[0] - z[0] * up[2],
                       z[0] * up[1] - z[1] * up[0]};
        double nx = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        for (int k = 0; k < 3; k++)
            x[k] /= -nx;
        double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                       z[0] * x[1] - z[1] * x[0]};
        for (int k = 0; k < 3; k++) {
            truth.R[0][k] = x[k];
            truth.R[1][k] = y[k];
            truth.R[2][k] = z[k];
        }
    }
    for (int i = 0; i < 3; i++)
        truth.t[i] = -(truth.R[i][0] * C[0] + truth.R[i][1] * C[1] +
                       truth.R[i][2] * C[2]);

    dltcal_point3 world[NPTS];
    dltcal_point2 image[NPTS];
    size_t n = 0;
    for (int face = 0; face < 3; face++)
        for (int i = 0; i < GRID; i++)
            for (int j = 0; j < GRID; j++) {
                double a = 0.05 * (i + 0.5), b = 0.05 * (j + 0.5);
                dltcal_point3 p = {0, 0, 0};
                if (face == 0) { p.x = a; p.y = b; }      /* floor z = 0 */
                else if (face == 1) { p.y = a; p.z = b; } /* wall x = 0 */
                else { p.x = a; p.z = b; }                /* wall y = 0 */
                world[n++] = p;
            }
    dltcal_project(&truth, n, world, image);
    for (size_t i = 0; i < n; i++) {
        image[i].u += 0.3 * gauss();
        image[i].v += 0.3 * gauss();
    }

    dltcal_camera cam;
    dltcal_report rep;
    int st = dltcal_calibrate(n, world, image, NULL, &cam, &rep);
    if (st != DLTCAL_OK) {
        fprintf(stderr, "demo: dltcal_calibrate: %s\n", dltcal_strerror(st));
        return 1;
    }

    printf("dltcal %s: a 3-face rig, %zu points, a known camera, 0.3 px noise\n\n",
           dltcal_version(), n);
    printf("%-4s %11s %11s %9s %9s\n", "", "truth", "estimate", "error", "1-sigma");
    const char *name[4] = {"fx", "fy", "cx", "cy"};
    double t4[4] = {truth.fx, truth.fy, truth.cx, truth.cy};
    double e4[4] = {cam.fx, cam.fy, cam.cx, cam.cy};
    double s4[4] = {rep.sigma_fx, rep.sigma_fy, rep.sigma_cx, rep.sigma_cy};
    for (int k = 0; k < 4; k++)
        printf("%-4s %11.3f %11.3f %+9.3f %9.3f\n", name[k], t4[k], e4[k],
               e4[k] - t4[k], s4[k]);
    /* Rotation error: the angle of R_est^T R_true; centre error in mm. */
    double tr = 0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            tr += cam.R[k][i] * truth.R[k][i];
    double c = (tr - 1) / 2;
    double angle = acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180 / 3.141592653589793;
    double dc = 0;
    for (int k = 0; k < 3; k++) {
        double ck = -(cam.R[0][k] * cam.t[0] + cam.R[1][k] * cam.t[1] +
                      cam.R[2][k] * cam.t[2]);
        dc += (ck - C[k]) * (ck - C[k]);
    }
    printf("\nrotation off by %.4f deg, camera centre off by %.2f mm\n", angle,
           1000 * sqrt(dc));
    printf("RMS %.3f px (the DLT alone: %.3f px), largest %.3f px\n", rep.rms_px,
           rep.rms_dlt_px, rep.max_px);
    return 0;
}
