/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* render_core.c: see render.h. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <mrcal/mrcal.h>

#include "random.h"
#include "render.h"

static int fail(dltcal_error *err, int st, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->line = 0;
    }
    return st;
}

/* splitmix64 and Box-Muller: the noise, the same on every machine. */
static double gauss(uint64_t *s)
{
    double u[2];
    for (int i = 0; i < 2; i++)
        u[i] = dltcal__random_open(s);
    return sqrt(-2 * log(u[0])) * cos(6.283185307179586 * u[1]);
}

/* The ray through pixel (u, v) in world coordinates, as a direction. */
typedef struct {
    const dltcal_model *m;
    mrcal_lensmodel_t lens;
    int pinhole;
    double R[3][3];
} camera;

static int ray(const camera *c, double u, double v, double d[3])
{
    double p[3];
    if (c->pinhole) {
        p[0] = (u - c->m->intrinsics[2]) / c->m->intrinsics[0];
        p[1] = (v - c->m->intrinsics[3]) / c->m->intrinsics[1];
        p[2] = 1;
    } else {
        mrcal_point2_t q = {.x = u, .y = v};
        mrcal_point3_t r;
        if (!mrcal_unproject(&r, &q, 1, &c->lens, c->m->intrinsics))
            return -1;
        p[0] = r.x;
        p[1] = r.y;
        p[2] = r.z;
    }
    for (int i = 0; i < 3; i++) /* R^T p */
        d[i] = c->R[0][i] * p[0] + c->R[1][i] * p[1] + c->R[2][i] * p[2];
    return 0;
}

/* The rays of pixel (u, v)'s ss x ss samples (row by row) into d, ok[i]
 * 0 where a sample has none. Through a lens, one mrcal_unproject call for
 * the pixel's samples (each allocates: one call a sample made the
 * renderer's time mostly malloc's); sample by sample if it fails, or
 * when there are more than RAYS_MAX. Each ray is the one ray() gives. */
enum { RAYS_MAX = 64 };
static void rays(const camera *c, double u, double v, int ss, double (*d)[3],
                 unsigned char *ok)
{
    const int n = ss * ss;
    mrcal_point2_t q[RAYS_MAX];
    mrcal_point3_t r[RAYS_MAX];
    for (int i = 0; i < n && n <= RAYS_MAX; i++) {
        q[i].x = u - 0.5 + (i % ss + 0.5) / ss;
        q[i].y = v - 0.5 + (i / ss + 0.5) / ss;
    }
    if (c->pinhole || n > RAYS_MAX || !mrcal_unproject(r, q, n, &c->lens, c->m->intrinsics)) {
        for (int i = 0; i < n; i++)
            ok[i] = ray(c, u - 0.5 + (i % ss + 0.5) / ss, v - 0.5 + (i / ss + 0.5) / ss,
                        d[i]) == 0;
        return;
    }
    for (int i = 0; i < n; i++) {
        const double p[3] = {r[i].x, r[i].y, r[i].z};
        for (int j = 0; j < 3; j++) /* R^T p */
            d[i][j] = c->R[0][j] * p[0] + c->R[1][j] * p[1] + c->R[2][j] * p[2];
        ok[i] = 1;
    }
}

int render_tags(const dltcal_model *model, const dltcal_layout *layout,
                const render_options *opt, render_image *out, dltcal_error *err)
{
    const char *fname = opt->family ? opt->family : "tag36h11";
    apriltag_family_t *tf;
    void (*destroy)(apriltag_family_t *);
    if (!strcmp(fname, "tag36h11"))
        tf = tag36h11_create(), destroy = tag36h11_destroy;
    else if (!strcmp(fname, "tag25h9"))
        tf = tag25h9_create(), destroy = tag25h9_destroy;
    else if (!strcmp(fname, "tag16h5"))
        tf = tag16h5_create(), destroy = tag16h5_destroy;
    else
        return fail(err, DLTCAL_EUNSUPPORTED, "the renderer draws tag36h11, tag25h9, tag16h5");

    camera cam = {.m = model};
    cam.pinhole = !strcmp(model->lensmodel, "LENSMODEL_PINHOLE");
    mrcal_lensmodel_from_name(&cam.lens, model->lensmodel);
    dltcal_rodrigues_to_matrix(model->extrinsics, cam.R);
    double C[3]; /* the camera centre, -R^T t */
    for (int i = 0; i < 3; i++)
        C[i] = -(cam.R[0][i] * model->extrinsics[3] + cam.R[1][i] * model->extrinsics[4] +
                 cam.R[2][i] * model->extrinsics[5]);

    const int W = (int)model->imagersize[0], H = (int)model->imagersize[1];
    const int ss = opt->supersample > 0 ? opt->supersample : 4;
    const double black = opt->black || opt->white ? opt->black : 25;
    const double white = opt->black || opt->white ? opt->white : 230;
    double *acc = malloc(sizeof *acc * (size_t)W * (size_t)H);
    if (!acc) {
        destroy(tf);
        return fail(err, DLTCAL_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < (size_t)W * (size_t)H; i++)
        acc[i] = white;

    int st = DLTCAL_OK;
    const int wb = tf->width_at_border, border = (tf->total_width - wb) / 2;
    for (size_t k = 0; k < layout->n && st == DLTCAL_OK; k += 4) {
        const dltcal_layout_point *lp = &layout->points[k];
        int id = lp->tag_id;
        if (k + 3 >= layout->n || lp[3].tag_id != id || lp[0].corner != 0 ||
            lp[3].corner != 3) {
            st = fail(err, DLTCAL_EPARSE, "tag %d: the layout needs all four corners", id);
            break;
        }
        if (id < 0 || (unsigned)id >= tf->ncodes) {
            st = fail(err, DLTCAL_EPARSE, "tag %d: not in the family", id);
            break;
        }
        image_u8_t *bits = apriltag_to_image(tf, id);
        /* The tag's square (the outer edge of its black border) spans
         * [0, wb] cells from p3 (top-left) along ex (to p2, top-right) and
         * ey (to p0, bottom-left). */
        double o[3] = {lp[3].X.x, lp[3].X.y, lp[3].X.z};
        double ex[3] = {lp[2].X.x - o[0], lp[2].X.y - o[1], lp[2].X.z - o[2]};
        double ey[3] = {lp[0].X.x - o[0], lp[0].X.y - o[1], lp[0].X.z - o[2]};
        double nrm[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2],
                         ex[0] * ey[1] - ex[1] * ey[0]};
        double exx = ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2];
        double eyy = ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2];
        /* The pixels to visit: the corners' projections, with a margin. */
        double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30;
        int front = 1;
        for (int c = 0; c < 4; c++) {
            mrcal_point3_t p;
            const double *X = &lp[c].X.x;
            p.x = cam.R[0][0] * X[0] + cam.R[0][1] * X[1] + cam.R[0][2] * X[2] + model->extrinsics[3];
            p.y = cam.R[1][0] * X[0] + cam.R[1][1] * X[1] + cam.R[1][2] * X[2] + model->extrinsics[4];
            p.z = cam.R[2][0] * X[0] + cam.R[2][1] * X[1] + cam.R[2][2] * X[2] + model->extrinsics[5];
            mrcal_point2_t q;
            if (!(p.z > 0) || !mrcal_project(&q, NULL, NULL, &p, 1, &cam.lens, model->intrinsics)) {
                front = 0;
                break;
            }
            umin = fmin(umin, q.x);
            umax = fmax(umax, q.x);
            vmin = fmin(vmin, q.y);
            vmax = fmax(vmax, q.y);
        }
        int u0 = front ? (int)floor(fmax(umin - 2, 0)) : 0;
        int u1 = front ? (int)ceil(fmin(umax + 2, W - 1)) : -1;
        int v0 = front ? (int)floor(fmax(vmin - 2, 0)) : 0;
        int v1 = front ? (int)ceil(fmin(vmax + 2, H - 1)) : -1;
        for (int v = v0; v <= v1; v++)
            for (int u = u0; u <= u1; u++) {
                double delta = 0, dd[RAYS_MAX][3];
                unsigned char ok[RAYS_MAX];
                const int batch = ss * ss <= RAYS_MAX;
                if (batch)
                    rays(&cam, u, v, ss, dd, ok);
                for (int sy = 0; sy < ss; sy++)
                    for (int sx = 0; sx < ss; sx++) {
                        double one[3], *d = batch ? dd[sy * ss + sx] : one;
                        if (batch ? !ok[sy * ss + sx]
                                  : ray(&cam, u - 0.5 + (sx + 0.5) / ss,
                                        v - 0.5 + (sy + 0.5) / ss, one) != 0)
                            continue;
                        double den = nrm[0] * d[0] + nrm[1] * d[1] + nrm[2] * d[2];
                        if (den == 0)
                            continue;
                        double t = (nrm[0] * (o[0] - C[0]) + nrm[1] * (o[1] - C[1]) +
                                    nrm[2] * (o[2] - C[2])) / den;
                        if (!(t > 0))
                            continue;
                        double r[3] = {C[0] + t * d[0] - o[0], C[1] + t * d[1] - o[1],
                                       C[2] + t * d[2] - o[2]};
                        double gx = wb * (r[0] * ex[0] + r[1] * ex[1] + r[2] * ex[2]) / exx;
                        double gy = wb * (r[0] * ey[0] + r[1] * ey[1] + r[2] * ey[2]) / eyy;
                        if (!(gx >= 0 && gx < wb && gy >= 0 && gy < wb))
                            continue;
                        int bx = (int)gx + border, by = (int)gy + border;
                        double level = bits->buf[by * bits->stride + bx] ? white : black;
                        delta += level - white;
                    }
                acc[(size_t)v * (size_t)W + (size_t)u] += delta / (ss * ss);
            }
        image_u8_destroy(bits);
    }
    destroy(tf);
    if (st != DLTCAL_OK) {
        free(acc);
        return st;
    }
    out->width = W;
    out->height = H;
    out->pixels = malloc((size_t)W * (size_t)H);
    if (!out->pixels) {
        free(acc);
        return fail(err, DLTCAL_ENOMEM, "out of memory");
    }
    uint64_t s = opt->seed;
    for (size_t i = 0; i < (size_t)W * (size_t)H; i++) {
        double x = acc[i] + (opt->noise > 0 ? opt->noise * gauss(&s) : 0);
        x = x < 0 ? 0 : x > 255 ? 255 : x;
        out->pixels[i] = (unsigned char)lround(x);
    }
    free(acc);
    return DLTCAL_OK;
}

int render_write_pgm(const render_image *im, const char *path, dltcal_error *err)
{
    char head[64];
    int n = snprintf(head, sizeof head, "P5\n%d %d\n255\n", im->width, im->height);
    size_t size = (size_t)n + (size_t)im->width * (size_t)im->height;
    char *buf = malloc(size);
    if (!buf)
        return fail(err, DLTCAL_ENOMEM, "out of memory");
    memcpy(buf, head, (size_t)n);
    memcpy(buf + n, im->pixels, size - (size_t)n);
    int st = dltcal_file_write(path, buf, size, err);
    free(buf);
    return st;
}
