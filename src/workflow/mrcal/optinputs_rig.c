/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* optinputs_rig.c: mrcal's optimization_inputs of a board rig: several
 * cameras, camera 0 the reference (mrcal's way), a frame per board
 * instant, an observation per instant and camera. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mrcal/encode.h"
#include "io/io.h"

/* b = a o c: the rigid transform X -> a(c(X)). */
static void compose(const dltcal_pose *a, const dltcal_pose *c, dltcal_pose *b)
{
    dltcal_pose out;
    for (int i = 0; i < 3; i++) {
        out.t[i] = a->t[i];
        for (int j = 0; j < 3; j++) {
            out.R[i][j] = 0;
            for (int k = 0; k < 3; k++)
                out.R[i][j] += a->R[i][k] * c->R[k][j];
            out.t[i] += a->R[i][j] * c->t[j];
        }
    }
    *b = out;
}

/* The inverse of a rigid transform. */
static void invert(const dltcal_pose *p, dltcal_pose *q)
{
    for (int i = 0; i < 3; i++) {
        q->t[i] = 0;
        for (int j = 0; j < 3; j++) {
            q->R[i][j] = p->R[j][i];
            q->t[i] -= p->R[j][i] * p->t[j];
        }
    }
}

static void rt_of(const dltcal_pose *p, double rt[6])
{
    double R[3][3];
    memcpy(R, p->R, sizeof R);
    dltcal_matrix_to_rodrigues(R, rt);
    memcpy(rt + 3, p->t, 3 * sizeof(double));
}

/* A board's pose as a transform board -> world. */
static void board_pose(const dltcal_rig_body *b, dltcal_pose *p)
{
    dltcal_rodrigues_to_matrix(b->x, p->R);
    memcpy(p->t, b->x + 3, 3 * sizeof(double));
}

/* The observations of the rig: how many (frame, camera) pairs, and the
 * frames (boards taking part). */
static void count(const dltcal_rig *rig, size_t *nframes, size_t *nobs)
{
    *nframes = *nobs = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *body = &rig->bodies[b];
        if (body->kind != DLTCAL_RIG_BOARD || body->status != DLTCAL_OK)
            continue;
        uint64_t seen = 0;
        for (size_t i = body->first; i < body->first + body->n; i++)
            seen |= (uint64_t)1 << rig->obs[i].camera;
        ++*nframes;
        for (; seen; seen &= seen - 1)
            ++*nobs;
    }
}

/* What the archive holds, malloc'ed by arrays(). */
typedef struct {
    size_t nframes, nobs, cells;
    double *frames;   /* [nframes][6] rt_ref_frame */
    double *obs;      /* [nobs][cells][3] */
    int32_t *idx;     /* [nobs][3] */
} rig_arrays;

/* Observation i of rig into its grid cell of o (u, v, weight; -1 for an
 * outlier). */
static int observe(const dltcal_rig_board_solve *s, size_t i, double *o, size_t body,
                   dltcal_error *err)
{
    const dltcal_rig *rig = s->rig;
    const dltcal_rig_obs *ob = &rig->obs[i];
    const long c = ob->mark < rig->nboard
                       ? dltcal__grid_cell(s->spacing, s->width_n, s->height_n,
                                           &rig->board[ob->mark])
                       : -1;
    if (c < 0)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "optimization_inputs", 0,
                            "body %zu: board point %u is not a corner of the %d x %d "
                            "grid of spacing %g", body, ob->mark, s->width_n, s->height_n,
                            s->spacing);
    double *cell = o + 3 * (size_t)c;
    if (cell[2] != -2)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "optimization_inputs", 0,
                            "body %zu: camera %u sees corner %ld twice", body, ob->camera, c);
    const double w = rig->weight ? rig->weight[i] : 1;
    const int out = (rig->outlier && rig->outlier[i]) || !(w > 0);
    cell[0] = ob->q.u;
    cell[1] = ob->q.v;
    cell[2] = out ? -1 : w;
    return DLTCAL_OK;
}

/* One board instant: its frame, and an observation per camera that sees
 * it, in the cameras' order. */
static int instant(const dltcal_rig_board_solve *s, size_t b, rig_arrays *a, size_t *f,
                   size_t *k, dltcal_error *err)
{
    const dltcal_rig *rig = s->rig;
    const dltcal_rig_body *body = &rig->bodies[b];
    dltcal_pose bp, to_ref;
    board_pose(body, &bp);
    compose(&rig->cams[0].pose, &bp, &to_ref); /* board -> camera 0 */
    rt_of(&to_ref, a->frames + 6 * *f);
    for (unsigned cam = 0; cam < rig->ncams; cam++) {
        double *o = NULL;
        for (size_t i = body->first; i < body->first + body->n; i++) {
            if (rig->obs[i].camera != cam)
                continue;
            if (!o) {
                o = a->obs + *k * a->cells * 3;
                for (size_t c = 0; c < 3 * a->cells; c++)
                    o[c] = c % 3 == 2 ? -2 : -1; /* -2: not seen yet */
            }
            const int st = observe(s, i, o, b, err);
            if (st != DLTCAL_OK)
                return st;
        }
        if (!o)
            continue;
        for (size_t c = 2; c < 3 * a->cells; c += 3)
            o[c] = o[c] == -2 ? -1 : o[c];
        a->idx[3 * *k] = (int32_t)*f;
        a->idx[3 * *k + 1] = (int32_t)cam;
        a->idx[3 * *k + 2] = (int32_t)cam - 1; /* camera 0 is the reference */
        ++*k;
    }
    ++*f;
    return DLTCAL_OK;
}

static int arrays(const dltcal_rig_board_solve *s, rig_arrays *a, dltcal_error *err)
{
    const dltcal_rig *rig = s->rig;
    a->cells = (size_t)s->width_n * (size_t)s->height_n;
    count(rig, &a->nframes, &a->nobs);
    if (a->nframes == 0)
        return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0,
                            "no board instant takes part");
    a->frames = malloc(a->nframes * 6 * sizeof *a->frames);
    a->idx = malloc(a->nobs * 3 * sizeof *a->idx);
    a->obs = a->cells <= (size_t)-1 / 24 / a->nobs
                 ? malloc(a->nobs * a->cells * 3 * sizeof *a->obs)
                 : NULL;
    if (!a->frames || !a->idx || !a->obs)
        return dltcal__fail(err, DLTCAL_ENOMEM, "optimization_inputs", 0, "out of memory");
    size_t f = 0, k = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *body = &rig->bodies[b];
        if (body->kind != DLTCAL_RIG_BOARD || body->status != DLTCAL_OK)
            continue;
        const int st = instant(s, b, a, &f, &k, err);
        if (st != DLTCAL_OK)
            return st;
    }
    return DLTCAL_OK;
}

/* 1 if some camera frees one of the intrinsics from..to-1. */
static int any_free(const dltcal_rig *rig, int from, int to)
{
    for (size_t c = 0; c < rig->ncams; c++)
        for (int k = from; k < to; k++)
            if (rig->cams[c].free >> k & 1u)
                return 1;
    return 0;
}

/* The cameras' intrinsics and their poses from camera 0's. */
static int cameras(const dltcal_rig_board_solve *s, dltcal__zip *z, dltcal_error *err)
{
    const dltcal_rig *rig = s->rig;
    const size_t nc = rig->ncams;
    const int ni = dltcal_lensmodel_nparams(rig->cams[0].lens.lensmodel);
    double *intr = malloc(nc * (size_t)ni * sizeof *intr);
    double *ext = malloc((nc > 1 ? nc - 1 : 1) * 6 * sizeof *ext);
    if (!intr || !ext) {
        free(intr);
        free(ext);
        return dltcal__fail(err, DLTCAL_ENOMEM, "optimization_inputs", 0, "out of memory");
    }
    dltcal_pose inv0, from0;
    invert(&rig->cams[0].pose, &inv0);
    for (size_t c = 0; c < nc; c++) {
        memcpy(intr + c * (size_t)ni, rig->cams[c].lens.p, (size_t)ni * sizeof *intr);
        if (c == 0)
            continue;
        compose(&rig->cams[c].pose, &inv0, &from0); /* camera 0 -> camera c */
        rt_of(&from0, ext + 6 * (c - 1));
    }
    const size_t sh_intr[2] = {nc, (size_t)ni}, sh_ext[2] = {nc - 1, 6};
    dltcal__arg(z, "intrinsics", "=f8", 2, sh_intr, intr, nc * (size_t)ni * sizeof *intr);
    dltcal__arg(z, "extrinsics_rt_fromref", "=f8", 2, sh_ext, ext,
                (nc - 1) * 6 * sizeof *ext);
    free(intr);
    free(ext);
    return DLTCAL_OK;
}

/* Every argument, in mrcal's order. */
static void arguments(const dltcal_rig_board_solve *s, dltcal__zip *z, const rig_arrays *a)
{
    const dltcal_rig *rig = s->rig;
    const size_t nc = rig->ncams;
    const int ni = dltcal_lensmodel_nparams(rig->cams[0].lens.lensmodel);
    const size_t sh_rt[2] = {a->nframes, 6}, sh_idx[2] = {a->nobs, 3}, sh_size[2] = {nc, 2};
    const size_t sh_obs[4] = {a->nobs, (size_t)s->height_n, (size_t)s->width_n, 3};
    int32_t *size = malloc(2 * nc * sizeof *size);
    if (!size) {
        z->out->failed = 1;
        return;
    }
    for (size_t c = 0; c < 2 * nc; c++)
        size[c] = (int32_t)s->imagersizes[c];
    dltcal__arg(z, "frames_rt_toref", "=f8", 2, sh_rt, a->frames,
                a->nframes * 6 * sizeof *a->frames);
    dltcal__arg_string(z, "points", "");
    dltcal__arg(z, "observations_board", "=f8", 4, sh_obs, a->obs,
                a->nobs * a->cells * 3 * sizeof *a->obs);
    dltcal__arg(z, "indices_frame_camintrinsics_camextrinsics", "=i4", 2, sh_idx, a->idx,
                a->nobs * 3 * sizeof *a->idx);
    dltcal__arg_string(z, "observations_point", "");
    dltcal__arg_string(z, "indices_point_camintrinsics_camextrinsics", "");
    dltcal__arg_string(z, "lensmodel", dltcal_lensmodel_name(rig->cams[0].lens.lensmodel));
    dltcal__arg(z, "imagersizes", "=i4", 2, sh_size, size, 2 * nc * sizeof *size);
    dltcal__arg_string(z, "calobject_warp", "");
    dltcal__arg_bool(z, "do_optimize_intrinsics_core", any_free(rig, 0, 4));
    dltcal__arg_bool(z, "do_optimize_intrinsics_distortions", any_free(rig, 4, ni));
    dltcal__arg_bool(z, "do_optimize_extrinsics", 1);
    dltcal__args_settings(z, s->spacing, s->sigma_px > 0 ? s->sigma_px : 1);
    free(size);
}

/* What mrcal cannot hold, named. */
static int check(const dltcal_rig_board_solve *s, char **text, dltcal_error *err)
{
    const dltcal_rig *rig = s ? s->rig : NULL;
    if (!s || !rig || !text || !s->imagersizes || !rig->cams || !rig->bodies ||
        (rig->nobs && !rig->obs) || rig->ncams < 1 || rig->ncams > DLTCAL_RIG_MAX_CAMERAS)
        return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0,
                            "a NULL pointer or no camera");
    if (s->width_n < 1 || s->height_n < 1 || !(s->spacing > 0) || !isfinite(s->spacing))
        return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0,
                            "the grid needs a positive size and spacing (%d x %d, %g)",
                            s->width_n, s->height_n, s->spacing);
    const dltcal_lensmodel model = rig->cams[0].lens.lensmodel;
    for (size_t c = 0; c < rig->ncams; c++) {
        const dltcal_lens *l = &rig->cams[c].lens;
        if (l->lensmodel != model)
            return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "optimization_inputs", 0,
                                "camera %zu is %s, camera 0 %s: mrcal's optimizer takes "
                                "one lens model for every camera", c,
                                dltcal_lensmodel_name(l->lensmodel),
                                dltcal_lensmodel_name(model));
        if (l->p[DLTCAL_PARAM_SKEW] != 0)
            return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "optimization_inputs", 0,
                                "camera %zu has a skew, which mrcal's models lack", c);
        for (int k = 0; k < DLTCAL_NPARAMS; k++)
            if (!isfinite(l->p[k]))
                return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0,
                                    "camera %zu: intrinsic %d is not finite", c, k);
    }
    for (size_t b = 0; b < rig->nbodies; b++)
        if (rig->bodies[b].kind != DLTCAL_RIG_BOARD && rig->bodies[b].status == DLTCAL_OK)
            return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "optimization_inputs", 0,
                                "body %zu is not a board: mrcal 2.2's tools take boards "
                                "alone", b);
    return DLTCAL_OK;
}

int dltcal_optimization_inputs_rig(const dltcal_rig_board_solve *solve, char **text,
                                   size_t *len, dltcal_error *err)
{
    int st = check(solve, text, err);
    if (st != DLTCAL_OK)
        return st;
    *text = NULL;
    rig_arrays a = {0};
    dltcal__bytes zip = {0};
    dltcal__zip z = {&zip, {0}, 0};
    st = arrays(solve, &a, err);
    if (st == DLTCAL_OK)
        st = cameras(solve, &z, err);
    if (st == DLTCAL_OK) {
        arguments(solve, &z, &a);
        st = dltcal__args_text(&z, text, len, err);
    } else {
        dltcal__zip_end(&z);
    }
    free(a.frames);
    free(a.obs);
    free(a.idx);
    free(zip.p);
    return st;
}
