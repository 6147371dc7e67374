/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* scene.c: see scene.h. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "random.h"
#include "scene.h"

static double uniform(uint64_t *s, double lo, double hi)
{
    return lo + (hi - lo) * dltcal__random_unit(s);
}

int scene_rig(dltcal_layout *out)
{
    const int per = 6;
    const double pitch = 0.1, size = 0.07, first = 0.075;
    out->n = 3 * per * per * 4;
    out->points = malloc(out->n * sizeof *out->points);
    if (!out->points)
        return DLTCAL_ENOMEM;
    /* Per face: the origin of its (right, up) frame; right x up points
     * into the room, towards the cameras. */
    static const double right[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    static const double up[3][3] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
    size_t k = 0;
    for (int f = 0; f < 3; f++)
        for (int r = 0; r < per; r++)
            for (int c = 0; c < per; c++) {
                int id = f * per * per + r * per + c;
                double a = first + pitch * c, b = first + pitch * r, h = size / 2;
                /* corners 0..3: bottom-left, bottom-right, top-right, top-left */
                const double da[4] = {-h, h, h, -h}, db[4] = {-h, -h, h, h};
                for (int q = 0; q < 4; q++) {
                    double X[3];
                    for (int i = 0; i < 3; i++)
                        X[i] = (a + da[q]) * right[f][i] + (b + db[q]) * up[f][i];
                    dltcal_layout_point *p = &out->points[k++];
                    p->tag_id = id;
                    p->corner = q;
                    p->X.x = X[0];
                    p->X.y = X[1];
                    p->X.z = X[2];
                    p->line = 0;
                }
            }
    return DLTCAL_OK;
}

static void normalize(double v[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; i++)
        v[i] /= n;
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

int scene_camera(uint64_t seed, const dltcal_layout *rig, dltcal_model *m)
{
    dltcal_camera cam;
    uint64_t s = seed * 7919 + 17;
    for (int attempt = 0;; attempt++) {
        memset(&cam, 0, sizeof cam);
        cam.fx = uniform(&s, 1000, 1600);
        cam.fy = cam.fx * uniform(&s, 0.99, 1.01);
        cam.cx = 639.5 + uniform(&s, -40, 40);
        cam.cy = 479.5 + uniform(&s, -30, 30);
        /* From the corner's diagonal, turned by up to 15 degrees. */
        double dir[3] = {1 + uniform(&s, -0.35, 0.35), 1 + uniform(&s, -0.35, 0.35),
                         0.9 + uniform(&s, -0.3, 0.3)};
        normalize(dir);
        double dist = uniform(&s, 0.9, 1.3);
        const double centre[3] = {0.32, 0.32, 0.26};
        double C[3], z[3];
        for (int i = 0; i < 3; i++) {
            C[i] = centre[i] + dist * dir[i];
            z[i] = centre[i] + uniform(&s, -0.03, 0.03) - C[i];
        }
        normalize(z);
        /* Image "down" close to world -z, rolled a little. */
        double roll = uniform(&s, -0.2, 0.2);
        double down[3] = {sin(roll), cos(roll) * 0.3, -1};
        double x[3], y[3];
        cross(down, z, x); /* x = down x z points right */
        normalize(x);
        cross(z, x, y);
        for (int i = 0; i < 3; i++) {
            cam.R[0][i] = x[i];
            cam.R[1][i] = y[i];
            cam.R[2][i] = z[i];
        }
        for (int i = 0; i < 3; i++)
            cam.t[i] = -(cam.R[i][0] * C[0] + cam.R[i][1] * C[1] + cam.R[i][2] * C[2]);
        /* Every corner well inside the image? */
        int inside = 1;
        for (size_t k = 0; k < rig->n && inside; k++) {
            dltcal_point2 q;
            dltcal_project_world(&cam, 1, &rig->points[k].X, &q);
            inside = q.u > 20 && q.u < 1259 && q.v > 20 && q.v < 939;
        }
        if (inside || attempt == 1000)
            break;
    }
    return dltcal_model_from_camera(&cam, 1280, 960, m, NULL);
}
