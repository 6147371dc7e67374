/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* testutil.c: see testutil.h. */
#define _GNU_SOURCE /* program_invocation_short_name: the suite's name */
#define TU_REAL_ESTIMATE
#include "testutil.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <errno.h>
#include <check.h>
#include <mrcal/mrcal.h>

#include "random.h"
#include "dlt.h" /* dltcal__estimate_reference */

void tu_seed(tu_rng *r, uint64_t seed)
{
    for (int i = 0; i < 4; i++)
        r->s[i] = dltcal__splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static uint64_t next(tu_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double tu_uniform(tu_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * ((double)(next(r) >> 11) * 0x1.0p-53);
}

double tu_normal(tu_rng *r)
{
    double u1 = tu_uniform(r, 0, 1), u2 = tu_uniform(r, 0, 1);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2);
}

size_t tu_index(tu_rng *r, size_t n) { return (size_t)(next(r) % n); }

void tu_random_rotation(tu_rng *r, double R[3][3])
{
    double q[4], s = 0;
    for (int i = 0; i < 4; i++) {
        q[i] = tu_normal(r);
        s += q[i] * q[i];
    }
    s = sqrt(s);
    double w = q[0] / s, x = q[1] / s, y = q[2] / s, z = q[3] / s;
    R[0][0] = 1 - 2 * (y * y + z * z);
    R[0][1] = 2 * (x * y - w * z);
    R[0][2] = 2 * (x * z + w * y);
    R[1][0] = 2 * (x * y + w * z);
    R[1][1] = 1 - 2 * (x * x + z * z);
    R[1][2] = 2 * (y * z - w * x);
    R[2][0] = 2 * (x * z - w * y);
    R[2][1] = 2 * (y * z + w * x);
    R[2][2] = 1 - 2 * (x * x + y * y);
}

void tu_random_camera(tu_rng *r, int with_skew, dltcal_camera *cam,
                      double *w, double *h)
{
    double width = tu_uniform(r, 640, 4000);
    double height = tu_uniform(r, 480, width);
    cam->fx = tu_uniform(r, 300, 3000);
    cam->fy = cam->fx * tu_uniform(r, 0.9, 1.1);
    cam->skew = with_skew ? cam->fx * tu_uniform(r, -0.02, 0.02) : 0;
    cam->cx = tu_uniform(r, 0, width);
    cam->cy = tu_uniform(r, 0, height);
    tu_random_rotation(r, cam->R);
    /* The centre anywhere in a box of 100 units; t = -R C. */
    double C[3] = {tu_uniform(r, -50, 50), tu_uniform(r, -50, 50),
                   tu_uniform(r, -50, 50)};
    for (int i = 0; i < 3; i++)
        cam->t[i] = -(cam->R[i][0] * C[0] + cam->R[i][1] * C[1] +
                      cam->R[i][2] * C[2]);
    if (w)
        *w = width;
    if (h)
        *h = height;
}

void tu_points_in_view(tu_rng *r, const dltcal_camera *cam, double w,
                       double h, size_t n, dltcal_point3 *world)
{
    double d = tu_uniform(r, 1, 50);
    for (size_t i = 0; i < n; i++) {
        double u = tu_uniform(r, 0, w - 1), v = tu_uniform(r, 0, h - 1);
        double z = tu_uniform(r, d, 3 * d);
        double y = (v - cam->cy) / cam->fy * z;
        double x = ((u - cam->cx) - cam->skew * y / z) / cam->fx * z;
        double p[3] = {x - cam->t[0], y - cam->t[1], z - cam->t[2]};
        world[i].x = cam->R[0][0] * p[0] + cam->R[1][0] * p[1] + cam->R[2][0] * p[2];
        world[i].y = cam->R[0][1] * p[0] + cam->R[1][1] * p[1] + cam->R[2][1] * p[2];
        world[i].z = cam->R[0][2] * p[0] + cam->R[1][2] * p[1] + cam->R[2][2] * p[2];
    }
}

void tu_project_mrcal(const dltcal_camera *cam, size_t n,
                      const dltcal_point3 *world, dltcal_point2 *image)
{
    mrcal_lensmodel_t model = {.type = MRCAL_LENSMODEL_PINHOLE};
    const double intr[4] = {cam->fx, cam->fy, cam->cx, cam->cy};
    for (size_t i = 0; i < n; i++) {
        const double X[3] = {world[i].x, world[i].y, world[i].z};
        double p[3];
        for (int k = 0; k < 3; k++)
            p[k] = cam->R[k][0] * X[0] + cam->R[k][1] * X[1] +
                   cam->R[k][2] * X[2] + cam->t[k];
        /* DESIGN.md: a skewed K is mrcal's pinhole on the sheared point. */
        mrcal_point3_t ps = {.x = p[0] + cam->skew / cam->fx * p[1],
                             .y = p[1], .z = p[2]};
        mrcal_point2_t q;
        if (!mrcal_project(&q, NULL, NULL, &ps, 1, &model, intr)) {
            fprintf(stderr, "mrcal_project failed\n");
            abort();
        }
        image[i].u = q.x;
        image[i].v = q.y;
    }
}

void tu_add_noise(tu_rng *r, double sigma, size_t n, dltcal_point2 *image)
{
    for (size_t i = 0; i < n; i++) {
        image[i].u += sigma * tu_normal(r);
        image[i].v += sigma * tu_normal(r);
    }
}

void tu_noisy_view(tu_rng *r, double sigma, size_t n, dltcal_camera *cam,
                   dltcal_point3 *world, dltcal_point2 *image)
{
    double w, h;
    tu_random_camera(r, 1, cam, &w, &h);
    tu_points_in_view(r, cam, w, h, n, world);
    tu_project_mrcal(cam, n, world, image);
    tu_add_noise(r, sigma, n, image);
}

void tu_displace(tu_rng *r, double lo, double hi, dltcal_point2 *q)
{
    const double a = tu_uniform(r, 0, 6.283185307179586), d = tu_uniform(r, lo, hi);
    q->u += d * cos(a);
    q->v += d * sin(a);
}

void tu_plant_outliers(tu_rng *r, double fraction, double lo, double hi,
                       size_t n, dltcal_point2 *image, unsigned char *planted)
{
    memset(planted, 0, n);
    const size_t nout = (size_t)(fraction * (double)n + 0.5);
    for (size_t k = 0; k < nout && k < n; k++) {
        size_t i;
        do
            i = tu_index(r, n);
        while (planted[i]);
        tu_displace(r, lo, hi, &image[i]);
        planted[i] = 1;
    }
}

double tu_rel(double a, double b) { return fabs(a - b) / fabs(b); }

double tu_rot_err(const dltcal_camera *a, const dltcal_camera *b)
{
    const double(*Ra)[3] = a->R, (*Rb)[3] = b->R;
    double s = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double m = 0;
            for (int k = 0; k < 3; k++)
                m += Ra[k][i] * Rb[k][j];
            m -= (i == j);
            s += m * m;
        }
    return sqrt(s);
}

double tu_vec_rel(const double a[3], const double b[3])
{
    double d = 0, nb = 0;
    for (int i = 0; i < 3; i++) {
        d += (a[i] - b[i]) * (a[i] - b[i]);
        nb += b[i] * b[i];
    }
    return sqrt(d / nb);
}

static double worst(double acc, double e)
{
    /* NaN must win: fmax would drop it. */
    return (e > acc || e != e) ? e : acc;
}

double tu_camera_err(const dltcal_camera *a, const dltcal_camera *b)
{
    double e = tu_rel(a->fx, b->fx);
    e = worst(e, tu_rel(a->fy, b->fy));
    e = worst(e, fabs(a->cx - b->cx) / b->fx);
    e = worst(e, fabs(a->cy - b->cy) / b->fy);
    e = worst(e, fabs(a->skew - b->skew) / b->fx);
    e = worst(e, tu_rot_err(a, b));
    e = worst(e, tu_vec_rel(a->t, b->t));
    return e;
}

/* --- rigs ---------------------------------------------------------------- */

#define RIG_W 1280
#define RIG_H 960
#define BOARD_NX 10
#define BOARD_NY 8

void tu_rotvec_matrix(const double r[3], double R[3][3])
{
    const double th = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double a = th > 0 ? sin(th) / th : 1;
    const double b = th > 0 ? (1 - cos(th)) / (th * th) : 0.5;
    const double K[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double k2 = 0;
            for (int m = 0; m < 3; m++)
                k2 += K[i][m] * K[m][j];
            R[i][j] = (i == j) + a * K[i][j] + b * k2;
        }
}

/* A camera at C looking at target, the world's -z up in its image (y
 * down), rolled by roll radians. */
static void rig_look_at(const double C[3], const double target[3], double roll,
                        dltcal_pose *pose)
{
    double z[3], x[3], y[3];
    for (int k = 0; k < 3; k++)
        z[k] = target[k] - C[k];
    double n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (int k = 0; k < 3; k++)
        z[k] /= n;
    const double up[3] = {0, 0, 1};
    x[0] = z[1] * up[2] - z[2] * up[1];
    x[1] = z[2] * up[0] - z[0] * up[2];
    x[2] = z[0] * up[1] - z[1] * up[0];
    n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int k = 0; k < 3; k++)
        x[k] /= n;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    const double c = cos(roll), s = sin(roll);
    for (int k = 0; k < 3; k++) {
        pose->R[0][k] = c * x[k] + s * y[k];
        pose->R[1][k] = -s * x[k] + c * y[k];
        pose->R[2][k] = z[k];
    }
    for (int i = 0; i < 3; i++)
        pose->t[i] = -(pose->R[i][0] * C[0] + pose->R[i][1] * C[1] +
                       pose->R[i][2] * C[2]);
}

static void rig_lens(tu_rng *r, const tu_rig_spec *spec, dltcal_lens *l)
{
    memset(l, 0, sizeof *l);
    l->lensmodel = spec->model;
    double *p = l->p;
    p[DLTCAL_PARAM_FX] = tu_uniform(r, 900, 1400);
    p[DLTCAL_PARAM_FY] = p[DLTCAL_PARAM_FX] * tu_uniform(r, 0.97, 1.03);
    p[DLTCAL_PARAM_CX] = tu_uniform(r, 600, 680);
    p[DLTCAL_PARAM_CY] = tu_uniform(r, 440, 520);
    const int np = dltcal_lensmodel_nparams(spec->model);
    if (np > 4) {
        p[DLTCAL_PARAM_K1] = tu_uniform(r, -0.25, 0.05);
        p[DLTCAL_PARAM_K2] = tu_uniform(r, -0.05, 0.08);
        p[DLTCAL_PARAM_P1] = tu_uniform(r, -0.002, 0.002);
        p[DLTCAL_PARAM_P2] = tu_uniform(r, -0.002, 0.002);
    }
    if (np > 8)
        p[DLTCAL_PARAM_K3] = tu_uniform(r, -0.01, 0.01);
    if (spec->skew)
        p[DLTCAL_PARAM_SKEW] = tu_uniform(r, -4, 4);
}

int tu_rig_project(const dltcal_rig_camera_state *c, const double X[3],
                   dltcal_point2 *q)
{
    static const mrcal_lensmodel_type_t mtype[4] = {
        MRCAL_LENSMODEL_PINHOLE, MRCAL_LENSMODEL_OPENCV4, MRCAL_LENSMODEL_OPENCV5,
        MRCAL_LENSMODEL_OPENCV8};
    const mrcal_lensmodel_t lm = {.type = mtype[c->lens.lensmodel]};
    double y[3];
    for (int k = 0; k < 3; k++)
        y[k] = c->pose.R[k][0] * X[0] + c->pose.R[k][1] * X[1] +
               c->pose.R[k][2] * X[2] + c->pose.t[k];
    if (!(y[2] > 0))
        return 0;
    mrcal_point3_t p = {.x = y[0], .y = y[1], .z = y[2]};
    mrcal_point2_t m;
    if (!mrcal_project(&m, NULL, NULL, &p, 1, &lm, c->lens.p)) {
        fprintf(stderr, "mrcal_project failed\n");
        abort();
    }
    /* The skew: u = fx xd + skew yd + cx, yd = (v - cy) / fy. */
    const double *l = c->lens.p;
    q->u = m.x + l[DLTCAL_PARAM_SKEW] * (m.y - l[DLTCAL_PARAM_CY]) / l[DLTCAL_PARAM_FY];
    q->v = m.y;
    return 1;
}

static void rig_cameras(tu_rng *r, const tu_rig_spec *spec, tu_rig *t)
{
    const size_t n = spec->ncams;
    const double phase = tu_uniform(r, 0, 6.283185307179586);
    for (size_t k = 0; k < n; k++) {
        dltcal_rig_camera_state *c = &t->truth[k];
        memset(c, 0, sizeof *c);
        rig_lens(r, spec, &c->lens);
        double C[3], target[3];
        if (spec->kind == TU_RIG_BOARDS) {
            /* Side by side on a line 1.2 m per 4 cameras wide, looking at
             * a point 3 m ahead, from heights of -0.3 to 0.3 m. */
            const double span = 0.3 * (double)(n < 4 ? 4 : n);
            C[0] = n > 1 ? -span / 2 + span * (double)k / (double)(n - 1) : 0;
            C[1] = tu_uniform(r, -0.3, 0.3);
            C[2] = tu_uniform(r, -0.2, 0.2);
            target[0] = tu_uniform(r, -0.2, 0.2);
            target[1] = 3;
            target[2] = tu_uniform(r, -0.2, 0.2);
        } else {
            const double a = phase + 6.283185307179586 * (double)k / (double)n +
                             tu_uniform(r, -0.2, 0.2);
            const double e = tu_uniform(r, 0.15, 0.6), d = tu_uniform(r, 3.5, 4.5);
            C[0] = d * cos(e) * cos(a);
            C[1] = d * cos(e) * sin(a);
            C[2] = d * sin(e);
            for (int i = 0; i < 3; i++)
                target[i] = tu_uniform(r, -0.15, 0.15);
        }
        rig_look_at(C, target, tu_uniform(r, -0.1, 0.1), &c->pose);
    }
}

/* Body b's state at random. */
static void rig_body(tu_rng *r, const tu_rig_spec *spec, size_t b,
                     dltcal_rig_body *B)
{
    memset(B, 0, sizeof *B);
    if (spec->kind == TU_RIG_BOARDS) {
        B->kind = DLTCAL_RIG_BOARD;
        /* Facing the cameras (its z along the world's +y), tilted up to
         * 35 degrees, turned in its plane, 2 to 4 m ahead. */
        double Rb[3][3], Rt[3][3], R0[3][3] = {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}};
        double tilt[3] = {tu_uniform(r, -0.6, 0.6), tu_uniform(r, -0.6, 0.6),
                          tu_uniform(r, -0.5, 0.5)};
        tu_rotvec_matrix(tilt, Rt);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                Rb[i][j] = 0;
                for (int k = 0; k < 3; k++)
                    Rb[i][j] += R0[i][k] * Rt[k][j];
            }
        /* Its rotation vector, from the quaternion. */
        double w = 0.5 * sqrt(fmax(0, 1 + Rb[0][0] + Rb[1][1] + Rb[2][2]));
        double v[3] = {(Rb[2][1] - Rb[1][2]) / (4 * w), (Rb[0][2] - Rb[2][0]) / (4 * w),
                       (Rb[1][0] - Rb[0][1]) / (4 * w)};
        double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        double ang = 2 * atan2(s, w);
        double c[3] = {BOARD_NX * TU_RIG_BOARD_PITCH / 2, BOARD_NY * TU_RIG_BOARD_PITCH / 2, 0};
        const double T[3] = {tu_uniform(r, -0.6, 0.6), tu_uniform(r, 2, 4),
                             tu_uniform(r, -0.4, 0.4)};
        for (int i = 0; i < 3; i++) {
            B->x[i] = s > 0 ? v[i] / s * ang : 0;
            /* the board's centre at T */
            B->x[3 + i] = T[i] - (Rb[i][0] * c[0] + Rb[i][1] * c[1]);
        }
    } else if (spec->kind == TU_RIG_WAND && b < spec->nbodies) {
        B->kind = DLTCAL_RIG_WAND;
        double d[3], n = 0;
        const double h = spec->scene > 0 ? spec->scene : 0.6;
        for (int i = 0; i < 3; i++) {
            B->x[i] = tu_uniform(r, -h, h);
            d[i] = tu_normal(r);
            n += d[i] * d[i];
        }
        for (int i = 0; i < 3; i++)
            B->x[3 + i] = d[i] / sqrt(n);
    } else {
        B->kind = DLTCAL_RIG_POINT;
        for (int i = 0; i < 3; i++)
            B->x[i] = spec->scene > 0 ? tu_uniform(r, -spec->scene, spec->scene)
                                      : tu_uniform(r, -1, 1);
    }
}

/* The world point of mark m of body B (the truth). */
static void rig_mark_point(const tu_rig *t, const dltcal_rig_body *B, size_t m,
                           double X[3])
{
    if (B->kind == DLTCAL_RIG_POINT) {
        for (int i = 0; i < 3; i++)
            X[i] = B->x[i];
    } else if (B->kind == DLTCAL_RIG_WAND) {
        const double s = (m ? 0.5 : -0.5) * TU_RIG_WAND_LENGTH;
        for (int i = 0; i < 3; i++)
            X[i] = B->x[i] + s * B->x[3 + i];
    } else {
        double R[3][3];
        const dltcal_point3 *p = &t->board[m];
        tu_rotvec_matrix(B->x, R);
        for (int i = 0; i < 3; i++)
            X[i] = R[i][0] * p->x + R[i][1] * p->y + R[i][2] * p->z + B->x[3 + i];
    }
}

void tu_rig_make(tu_rng *r, const tu_rig_spec *spec, tu_rig *t)
{
    memset(t, 0, sizeof *t);
    const size_t nb = spec->nbodies + (spec->kind == TU_RIG_WAND ? spec->npoints : 0);
    const size_t marks = spec->kind == TU_RIG_BOARDS ? BOARD_NX * BOARD_NY
                         : spec->kind == TU_RIG_WAND ? 2 : 1;
    const size_t cap = nb * marks * spec->ncams;
    t->truth = calloc(spec->ncams, sizeof *t->truth);
    t->truth_bodies = calloc(nb, sizeof *t->truth_bodies);
    t->rig.cams = calloc(spec->ncams, sizeof *t->rig.cams);
    t->rig.bodies = calloc(nb, sizeof *t->rig.bodies);
    t->obs = calloc(cap + 1, sizeof *t->obs);
    t->exact = calloc(cap + 1, sizeof *t->exact);
    t->outlier = calloc(cap + 1, 1);
    t->board = calloc(BOARD_NX * BOARD_NY, sizeof *t->board);
    for (int j = 0; j < BOARD_NY; j++)
        for (int i = 0; i < BOARD_NX; i++)
            t->board[j * BOARD_NX + i] =
                (dltcal_point3){i * TU_RIG_BOARD_PITCH, j * TU_RIG_BOARD_PITCH, 0};
    rig_cameras(r, spec, t);
    size_t n = 0;
    for (size_t b = 0; b < nb; b++) {
        dltcal_rig_body *B = &t->truth_bodies[b];
        rig_body(r, spec, b, B);
        B->first = n;
        const size_t nm = B->kind == DLTCAL_RIG_POINT ? 1 : marks;
        for (size_t k = 0; k < spec->ncams; k++)
            for (size_t m = 0; m < nm; m++) {
                double X[3];
                dltcal_point2 q;
                rig_mark_point(t, B, m, X);
                if (!tu_rig_project(&t->truth[k], X, &q) || q.u < 0 ||
                    q.u > RIG_W - 1 || q.v < 0 || q.v > RIG_H - 1)
                    continue;
                t->obs[n] = (dltcal_rig_obs){(unsigned)k, (unsigned)m, q};
                t->exact[n++] = q;
            }
        B->n = n - B->first;
    }
    t->rig.ncams = t->ncams = spec->ncams;
    t->rig.nbodies = t->nbodies = nb;
    t->rig.nobs = t->nobs = n;
    t->rig.obs = t->obs;
    t->rig.wand_length = TU_RIG_WAND_LENGTH;
    t->rig.nboard = BOARD_NX * BOARD_NY;
    t->rig.board = t->board;
    t->rig.outlier = t->outlier;
    tu_rig_reset(t);
}

void tu_rig_noise(tu_rng *r, tu_rig *t, double sigma)
{
    for (size_t i = 0; i < t->nobs; i++) {
        t->obs[i].q.u = t->exact[i].u + sigma * tu_normal(r);
        t->obs[i].q.v = t->exact[i].v + sigma * tu_normal(r);
    }
}

void tu_rig_reset(tu_rig *t)
{
    for (size_t k = 0; k < t->ncams; k++) {
        dltcal_rig_camera_state *c = &t->rig.cams[k];
        const unsigned free = c->free;
        const int fix = c->fix_pose;
        *c = t->truth[k];
        c->free = free;
        c->fix_pose = fix;
    }
    for (size_t b = 0; b < t->nbodies; b++)
        t->rig.bodies[b] = t->truth_bodies[b];
}

void tu_rig_keep(tu_rig *t, int (*keep)(void *ctx, size_t body, const dltcal_rig_obs *o),
                 void *ctx)
{
    size_t n = 0;
    for (size_t b = 0; b < t->nbodies; b++) {
        dltcal_rig_body *B = &t->truth_bodies[b];
        const size_t first = n;
        for (size_t i = B->first; i < B->first + B->n; i++)
            if (keep(ctx, b, &t->obs[i])) {
                t->obs[n] = t->obs[i];
                t->exact[n++] = t->exact[i];
            }
        B->first = first;
        B->n = n - first;
    }
    t->rig.nobs = t->nobs = n;
    tu_rig_reset(t);
}

typedef struct {
    unsigned camera;
    size_t left;
} keep_first;

static int keep_first_of(void *ctx, size_t body, const dltcal_rig_obs *o)
{
    (void)body;
    keep_first *k = ctx;
    if (o->camera != k->camera)
        return 1;
    return k->left > 0 ? (--k->left, 1) : 0;
}

void tu_rig_keep_first(tu_rig *t, unsigned camera, size_t left)
{
    keep_first k = {camera, left};
    tu_rig_keep(t, keep_first_of, &k);
}

void tu_rig_reproject(tu_rig *t)
{
    for (size_t b = 0; b < t->nbodies; b++) {
        const dltcal_rig_body *B = &t->truth_bodies[b];
        for (size_t i = B->first; i < B->first + B->n; i++) {
            double X[3];
            rig_mark_point(t, B, t->obs[i].mark, X);
            tu_rig_project(&t->truth[t->obs[i].camera], X, &t->exact[i]);
            t->obs[i].q = t->exact[i];
        }
    }
}

void tu_rig_free(tu_rig *t)
{
    free(t->truth);
    free(t->truth_bodies);
    free(t->rig.cams);
    free(t->rig.bodies);
    free(t->obs);
    free(t->exact);
    free(t->outlier);
    free(t->board);
    memset(t, 0, sizeof *t);
}

static const char *data_root(void)
{
    const char *env = getenv("DLTCAL_DATA");
    return env && *env ? env : DLTCAL_DATA;
}

const char *tu_data_dir(void)
{
    const char *dir = data_root();
    struct stat st;
    return stat(dir, &st) == 0 && S_ISDIR(st.st_mode) ? dir : NULL;
}

const char *tu_data(const char *rel)
{
    static char buf[8][1024];
    static unsigned next_buf;
    char *b = buf[next_buf++ % 8];
    snprintf(b, sizeof buf[0], "%s/%s", data_root(), rel);
    return b;
}

/* One line for make check's count (DLTCAL_CHECK_COUNTS), if it is set. */
static void count_line(long run, long skip, const char *what)
{
    const char *path = getenv("DLTCAL_CHECK_COUNTS");
    if (!path || !*path)
        return;
    FILE *f = fopen(path, "a");
    if (!f) {
        fprintf(stderr, "FAIL %s: cannot append to %s (DLTCAL_CHECK_COUNTS)\n",
                program_invocation_short_name, path);
        exit(EXIT_FAILURE);
    }
    fprintf(f, "run %ld skip %ld %s %s\n", run, skip, program_invocation_short_name, what);
    fclose(f);
}

void tu_skip(const char *why)
{
    printf("SKIP %s: %s\n", program_invocation_short_name, why);
    fflush(stdout);
    count_line(0, 1, why);
}

int tu_need(const char *path, const char *what)
{
    struct stat st;
    if (stat(path, &st) == 0)
        return 1;
    const char *req = getenv("DLTCAL_REQUIRE_DATA");
    if (req && strcmp(req, "1") == 0) {
        printf("FAIL %s: %s not found (%s), and DLTCAL_REQUIRE_DATA=1\n",
               program_invocation_short_name, path, what);
        fflush(stdout);
        exit(EXIT_FAILURE);
    }
    char why[1200];
    snprintf(why, sizeof why, "%s not found (%s)", path, what);
    tu_skip(why);
    return 0;
}

size_t tu_read_table(const char *path, size_t ncol, double *out, size_t max)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    char line[4096];
    size_t rows = 0;
    while (rows < max && fgets(line, sizeof line, f)) {
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#' || *p == '\n' || *p == '\r' || *p == 0)
            continue;
        size_t c = 0;
        while (c < ncol) {
            char *end;
            double x = strtod(p, &end);
            if (end == p)
                break;
            out[rows * ncol + c++] = x;
            p = end;
        }
        if (c == ncol)
            rows++;
    }
    fclose(f);
    return rows;
}

int tu_light(void)
{
    const char *e = getenv("DLTCAL_TEST_LIGHT");
    return e && strcmp(e, "1") == 0;
}

int tu_draws(int n) { return tu_light() ? (n + 3) / 4 : n; }

double tu_band(double b) { return tu_light() ? 2 * b : b; }

int tu_run(struct Suite *s)
{
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    count_line(srunner_ntests_run(sr), 0, "(Check's count)");
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

static size_t reduction_compared;
static double reduction_worst;

/* Largest |a - b| over the largest |b|: P is scaled to a unit third row
 * with a positive determinant, so the two are comparable entry by entry.
 * NaN gives NaN. */
static double projection_diff(const dltcal_projection *a,
                              const dltcal_projection *b)
{
    double d = 0, m = 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) {
            double e = fabs(a->m[r][c] - b->m[r][c]);
            d = e > d || e != e ? e : d;
            m = fmax(m, fabs(b->m[r][c]));
        }
    return d / m;
}

/* P moved to the Hartley frame of the points (long double), as a unit
 * 12-vector p, and that frame's normalized points' h and (u, v). */
static void hartley_vector(size_t n, const dltcal_point3 *w,
                           const dltcal_point2 *q, const dltcal_projection *P,
                           long double c[5], long double *a, long double *b,
                           long double p[12])
{
    long double sw = 0, sq = 0;
    for (int k = 0; k < 5; k++)
        c[k] = 0;
    for (size_t i = 0; i < n; i++) {
        c[0] += w[i].x, c[1] += w[i].y, c[2] += w[i].z;
        c[3] += q[i].u, c[4] += q[i].v;
    }
    for (int k = 0; k < 5; k++)
        c[k] /= (long double)n;
    for (size_t i = 0; i < n; i++) {
        long double d[5] = {w[i].x - c[0], w[i].y - c[1], w[i].z - c[2],
                            q[i].u - c[3], q[i].v - c[4]};
        sw += d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        sq += d[3] * d[3] + d[4] * d[4];
    }
    *a = sqrtl(3 * (long double)n / sw);
    *b = sqrtl(2 * (long double)n / sq);
    long double norm = 0;
    for (int r = 0; r < 3; r++) { /* U P T^-1 */
        long double t = P->m[r][3];
        for (int k = 0; k < 3; k++)
            t += P->m[r][k] * c[k];
        for (int k = 0; k < 4; k++)
            p[r * 4 + k] = k < 3 ? P->m[r][k] / *a : t;
    }
    for (int k = 0; k < 4; k++) {
        p[k] = *b * (p[k] - c[3] * p[8 + k]);
        p[4 + k] = *b * (p[4 + k] - c[4] * p[8 + k]);
    }
    for (int k = 0; k < 12; k++)
        norm += p[k] * p[k];
    for (int k = 0; k < 12; k++)
        p[k] /= sqrtl(norm);
}

/* The backward error of P as the DLT's solution: |N p - (p'N p) p| / |N|
 * for the normal matrix N of the normalized system, in long double. */
static double dlt_backward_error(size_t n, const dltcal_point3 *w,
                                 const dltcal_point2 *q,
                                 const dltcal_projection *P)
{
    long double c[5], a, b, p[12], N[12][12] = {{0}};
    hartley_vector(n, w, q, P, c, &a, &b, p);
    for (size_t i = 0; i < n; i++) {
        long double h[4] = {a * (w[i].x - c[0]), a * (w[i].y - c[1]),
                            a * (w[i].z - c[2]), 1};
        long double u = b * (q[i].u - c[3]), v = b * (q[i].v - c[4]);
        long double r1[12] = {0}, r2[12] = {0};
        for (int k = 0; k < 4; k++) {
            r1[k] = h[k], r1[8 + k] = -u * h[k];
            r2[4 + k] = h[k], r2[8 + k] = -v * h[k];
        }
        for (int x = 0; x < 12; x++)
            for (int y = 0; y < 12; y++)
                N[x][y] += r1[x] * r1[y] + r2[x] * r2[y];
    }
    long double Np[12], rho = 0, fro = 0, res = 0;
    for (int x = 0; x < 12; x++) {
        Np[x] = 0;
        for (int y = 0; y < 12; y++) {
            Np[x] += N[x][y] * p[y];
            fro += N[x][y] * N[x][y];
        }
        rho += p[x] * Np[x];
    }
    for (int x = 0; x < 12; x++)
        res += (Np[x] - rho * p[x]) * (Np[x] - rho * p[x]);
    return (double)(sqrtl(res) / sqrtl(fro));
}

/* Do P (the reduction's) and ref (the 12x12 path's) agree? To 1e-12; or,
 * where rounding alone moves the null vector further (eps |N| over the
 * gap lambda11 - lambda12: eps cond^2 / (1 - 1/gap^2) from the report),
 * within that, with P's backward error at most twice ref's plus eps
 * (both are backward stable): the reduction's answer is then as good as
 * the 12x12's. */
static void same_solution(size_t n, const dltcal_point3 *world,
                          const dltcal_point2 *image,
                          const dltcal_projection *P,
                          const dltcal_projection *ref)
{
    double d = projection_diff(P, ref);
    reduction_compared++;
    reduction_worst = fmax(reduction_worst, d);
    if (d <= 1e-12)
        return;
    dltcal_report rep;
    dltcal_projection full;
    ck_assert_int_eq(dltcal_estimate(n, world, image, &full, &rep), DLTCAL_OK);
    double sensitivity = 16 * DBL_EPSILON * rep.cond * rep.cond /
                         (1 - 1 / (rep.gap * rep.gap));
    double be = dlt_backward_error(n, world, image, P);
    double be_ref = dlt_backward_error(n, world, image, ref);
    ck_assert_msg(d <= sensitivity && be <= 2 * be_ref + DBL_EPSILON,
                  "P differs from the 12x12 path's by %g (rounding allows %g); "
                  "backward errors %g and %g (12x12)", d, sensitivity, be, be_ref);
}

int tu_estimate(size_t n, const dltcal_point3 *world,
                const dltcal_point2 *image, dltcal_projection *P,
                dltcal_report *report)
{
    if (!world || !image || !P)
        return dltcal_estimate(n, world, image, P, report);
    dltcal_projection ref, bare;
    int st_ref = dltcal__estimate_reference(n, world, image, &ref);
    int st_bare = dltcal_estimate(n, world, image, &bare, NULL);
    int st = dltcal_estimate(n, world, image, P, report);
    ck_assert_msg(st_bare == st_ref && st == st_ref,
                  "status %d (%d without a report) against %d by the 12x12 path",
                  st, st_bare, st_ref);
    if (st == DLTCAL_OK) {
        same_solution(n, world, image, &bare, &ref);
        same_solution(n, world, image, P, &ref);
    }
    return st;
}

double tu_reduction_worst(size_t *compared)
{
    *compared = reduction_compared;
    return reduction_worst;
}

/* --- mrcal's optimization_inputs, read back -------------------------------- */

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* The inverse of the encoder's definition. */
size_t tu_b85decode(const char *s, unsigned char *out)
{
    static const char a[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                            "abcdefghijklmnopqrstuvwxyz!#$%&()*+-;<=>?@^_`{|}~";
    const size_t n = strlen(s);
    size_t o = 0;
    for (size_t i = 0; i < n; i += 5) {
        const size_t k = n - i < 5 ? n - i : 5;
        uint64_t v = 0;
        for (size_t j = 0; j < 5; j++)
            v = v * 85 + (uint64_t)(j < k ? strchr(a, s[i + j]) - a : 84);
        for (size_t j = 0; j + 1 < k; j++)
            out[o++] = (unsigned char)(v >> (24 - 8 * j));
    }
    return o;
}

const unsigned char *tu_zip_entry(const unsigned char *zip, size_t n, const char *name,
                                  size_t *len)
{
    const size_t end = n - 22, dir = le32(zip + end + 16), count = zip[end + 10];
    size_t at = dir;
    for (size_t e = 0; e < count; e++) {
        const size_t name_len = zip[at + 28] | (size_t)zip[at + 29] << 8;
        const size_t local = le32(zip + at + 42);
        if (name_len == strlen(name) && memcmp(zip + at + 46, name, name_len) == 0) {
            *len = le32(zip + at + 24);
            return zip + local + 30 + name_len;
        }
        at += 46 + name_len;
    }
    return NULL;
}
