/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_decompose.c: dltcal_decompose (src/core/decompose.c) undoes
 * dltcal_compose: the closed form's solution that reproduces P (chosen by
 * the sign of det P33) is the camera, with a proper rotation, and its twin
 * is returned beside it, never in its place. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dltcal.h"
#include "testutil.h"

/* The seed's formulas written out literally, for one sign of rho: the
 * reference the library's evaluation is held against. */
static void seed_solution(const dltcal_projection *P, double sign,
                          dltcal_camera *c)
{
    double a[3][3], p4[3];
    double n3 = sqrt(P->m[2][0] * P->m[2][0] + P->m[2][1] * P->m[2][1] +
                     P->m[2][2] * P->m[2][2]);
    double rho = sign / n3;
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++)
            a[r][k] = rho * P->m[r][k];
        p4[r] = rho * P->m[r][3];
    }
#define DOT(x, y) ((x)[0] * (y)[0] + (x)[1] * (y)[1] + (x)[2] * (y)[2])
    double u0 = DOT(a[0], a[2]), v0 = DOT(a[1], a[2]);
    double c23[3] = {a[1][1] * a[2][2] - a[1][2] * a[2][1],
                     a[1][2] * a[2][0] - a[1][0] * a[2][2],
                     a[1][0] * a[2][1] - a[1][1] * a[2][0]};
    double beta = sqrt(DOT(c23, c23));
    double s = (DOT(a[0], a[1]) - u0 * v0) / beta;
    double alpha = sqrt(DOT(a[0], a[0]) - s * s - u0 * u0);
#undef DOT
    c->fx = alpha;
    c->fy = beta;
    c->skew = s;
    c->cx = u0;
    c->cy = v0;
    for (int k = 0; k < 3; k++) {
        c->R[0][k] = c23[k] / beta;
        c->R[2][k] = a[2][k];
    }
    c->R[1][0] = c->R[2][1] * c->R[0][2] - c->R[2][2] * c->R[0][1];
    c->R[1][1] = c->R[2][2] * c->R[0][0] - c->R[2][0] * c->R[0][2];
    c->R[1][2] = c->R[2][0] * c->R[0][1] - c->R[2][1] * c->R[0][0];
    c->t[2] = p4[2];
    c->t[1] = (p4[1] - v0 * c->t[2]) / beta;
    c->t[0] = (p4[0] - s * c->t[1] - u0 * c->t[2]) / alpha;
}

/* Distance of Q from the nearest multiple of P, relative to |P|. */
static double multiple_err(const dltcal_projection *Q, const dltcal_projection *P)
{
    double pq = 0, pp = 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) {
            pq += P->m[r][c] * Q->m[r][c];
            pp += P->m[r][c] * P->m[r][c];
        }
    double lambda = pq / pp, e = 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) {
            double d = Q->m[r][c] - lambda * P->m[r][c];
            e += d * d;
        }
    return sqrt(e / pp);
}

static void scaled(const dltcal_projection *P, double s, dltcal_projection *out)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++)
            out->m[r][c] = s * P->m[r][c];
}

/* Core issue, test 2. */
START_TEST(test_two_solutions)
{
    tu_rng r;
    tu_seed(&r, 20);
    dltcal_point3 world[50];
    for (int trial = 0; trial < 1000; trial++) {
        dltcal_camera truth, cam, twin, seed_cam, seed_twin;
        double w, h;
        tu_random_camera(&r, trial & 1, &truth, &w, &h);
        tu_points_in_view(&r, &truth, w, h, 50, world);
        dltcal_projection P0, P;
        dltcal_compose(&truth, &P0);
        double s = tu_uniform(&r, 0.1, 10) * (tu_uniform(&r, 0, 1) < 0.5 ? -1 : 1);
        scaled(&P0, s, &P);

        ck_assert_int_eq(dltcal_decompose(&P, &cam, &twin), DLTCAL_OK);
        /* The chosen solution recomposes to a multiple of P. */
        dltcal_projection Q;
        dltcal_compose(&cam, &Q);
        double e = multiple_err(&Q, &P);
        ck_assert_msg(e <= 1e-12, "trial %d: recomposition off by %g", trial, e);
        ck_assert_msg(tu_camera_err(&cam, &truth) <= 1e-12, "trial %d", trial);

        /* The twin is exactly (K, [r1; -r2; -r3], -t)... */
        ck_assert(twin.fx == cam.fx && twin.fy == cam.fy &&
                  twin.skew == cam.skew && twin.cx == cam.cx && twin.cy == cam.cy);
        for (int k = 0; k < 3; k++) {
            ck_assert(twin.R[0][k] == cam.R[0][k]);
            ck_assert(twin.R[1][k] == -cam.R[1][k]);
            ck_assert(twin.R[2][k] == -cam.R[2][k]);
            ck_assert(twin.t[k] == -cam.t[k]);
        }
        /* ...which is the seed's formulas with the other sign of rho, and
         * the chosen one is the seed's with sign(rho) = sign(det P33). */
        double det = P.m[0][0] * (P.m[1][1] * P.m[2][2] - P.m[1][2] * P.m[2][1]) -
                     P.m[0][1] * (P.m[1][0] * P.m[2][2] - P.m[1][2] * P.m[2][0]) +
                     P.m[0][2] * (P.m[1][0] * P.m[2][1] - P.m[1][1] * P.m[2][0]);
        double sg = det > 0 ? 1 : -1;
        seed_solution(&P, sg, &seed_cam);
        seed_solution(&P, -sg, &seed_twin);
        ck_assert_msg(tu_camera_err(&cam, &seed_cam) <= 1e-12, "trial %d", trial);
        ck_assert_msg(tu_camera_err(&twin, &seed_twin) <= 1e-12, "trial %d", trial);

        /* The twin does not reproduce P (its first row differs: the points
         * land elsewhere), and has the points behind it. */
        dltcal_point2 by_P[50], by_twin[50];
        dltcal_project_world(&cam, 50, world, by_P);
        dltcal_project_world(&twin, 50, world, by_twin);
        double moved = 0;
        for (int i = 0; i < 50; i++)
            moved = fmax(moved, fabs(by_P[i].u - by_twin[i].u));
        ck_assert_msg(moved > 1.0, "trial %d: twin reprojects within %g px", trial, moved);
        dltcal_compose(&twin, &Q);
        ck_assert_msg(multiple_err(&Q, &P) > 1e-6, "trial %d", trial);
        for (int i = 0; i < 50; i++) {
            double z = twin.R[2][0] * world[i].x + twin.R[2][1] * world[i].y +
                       twin.R[2][2] * world[i].z + twin.t[2];
            double zc = cam.R[2][0] * world[i].x + cam.R[2][1] * world[i].y +
                        cam.R[2][2] * world[i].z + cam.t[2];
            ck_assert_msg(z < 0 && zc > 0, "trial %d point %d", trial, i);
        }

        /* P, -P and 2.5 P: the same camera. */
        dltcal_camera c2;
        scaled(&P, -1, &Q);
        ck_assert_int_eq(dltcal_decompose(&Q, &c2, NULL), DLTCAL_OK);
        ck_assert(memcmp(&c2, &cam, sizeof cam) == 0);
        scaled(&P, 2.5, &Q);
        ck_assert_int_eq(dltcal_decompose(&Q, &c2, NULL), DLTCAL_OK);
        ck_assert_msg(tu_camera_err(&c2, &cam) <= 1e-14, "trial %d", trial);
    }
}
END_TEST

START_TEST(test_rotation_is_proper)
{
    tu_rng r;
    tu_seed(&r, 21);
    for (int trial = 0; trial < 1000; trial++) {
        dltcal_camera truth, cam;
        tu_random_camera(&r, 1, &truth, NULL, NULL);
        dltcal_projection P;
        dltcal_compose(&truth, &P);
        ck_assert_int_eq(dltcal_decompose(&P, &cam, NULL), DLTCAL_OK);
        dltcal_camera same = cam;
        double orth = tu_rot_err(&cam, &same); /* |R^T R - I| */
        ck_assert_msg(orth <= 1e-15, "R^T R - I: %g", orth);
        double det = cam.R[0][0] * (cam.R[1][1] * cam.R[2][2] - cam.R[1][2] * cam.R[2][1]) -
                     cam.R[0][1] * (cam.R[1][0] * cam.R[2][2] - cam.R[1][2] * cam.R[2][0]) +
                     cam.R[0][2] * (cam.R[1][0] * cam.R[2][1] - cam.R[1][1] * cam.R[2][0]);
        ck_assert_msg(fabs(det - 1) <= 1e-14, "det R = %.17g", det);
        ck_assert(cam.fx > 0 && cam.fy > 0);
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("decompose");
    TCase *tc = tcase_create("seed");
    tcase_add_test(tc, test_two_solutions);
    tcase_add_test(tc, test_rotation_is_proper);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
