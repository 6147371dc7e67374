/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* optinputs.c: mrcal's optimization_inputs of a flat-board calibration:
 * mrcal.optimize()'s keyword arguments as mrcal's cameramodel.py stores
 * them (np.savez of every argument, None as '', then base64.b85encode),
 * each argument one .npy entry of a stored zip archive. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mrcal/encode.h"
#include "io/io.h"

/* One argument: name.npy, an array of descr (a leading '=': this
 * machine's byte order) and shape. */
void dltcal__arg(dltcal__zip *z, const char *name, const char *descr, int ndim,
                 const size_t *shape, const void *data, size_t nbytes)
{
    char entry[80], type[16];
    dltcal__bytes npy = {0};
    snprintf(entry, sizeof entry, "%s.npy", name);
    snprintf(type, sizeof type, "%s", descr);
    if (type[0] == '=') /* this machine's byte order */
        type[0] = dltcal__npy_order();
    dltcal__npy(&npy, type, ndim, shape, data, nbytes);
    z->out->failed |= npy.failed;
    dltcal__zip_add(z, entry, npy.p, npy.n);
    free(npy.p);
}

void dltcal__arg_bool(dltcal__zip *z, const char *name, int v)
{
    const unsigned char b = v != 0;
    dltcal__arg(z, name, "|b1", 0, NULL, &b, 1);
}

void dltcal__arg_double(dltcal__zip *z, const char *name, double v)
{
    dltcal__arg(z, name, "=f8", 0, NULL, &v, sizeof v);
}

/* A str, as numpy stores one: UTF-32 of at least one character; "" is
 * mrcal's None. */
void dltcal__arg_string(dltcal__zip *z, const char *name, const char *s)
{
    uint32_t u[160] = {0};
    size_t n = strlen(s);
    n = n < sizeof u / sizeof u[0] ? n : sizeof u / sizeof u[0];
    for (size_t i = 0; i < n; i++)
        u[i] = (unsigned char)s[i];
    char descr[16];
    snprintf(descr, sizeof descr, "=U%zu", n ? n : 1);
    dltcal__arg(z, name, descr, 0, NULL, u, (n ? n : 1) * sizeof u[0]);
}

/* Corner (i, j) of a width_n x height_n grid of spacing at X, or -1 if X
 * is not one. */
long dltcal__grid_cell(double spacing, int width_n, int height_n, const dltcal_point3 *X)
{
    const double i = floor(X->x / spacing + 0.5), j = floor(X->y / spacing + 0.5);
    const double tol = 1e-9 * spacing * (width_n + height_n);
    if (X->z != 0 || !(fabs(X->x - i * spacing) <= tol) ||
        !(fabs(X->y - j * spacing) <= tol) || i < 0 || j < 0 || i >= width_n ||
        j >= height_n)
        return -1;
    return (long)j * width_n + (long)i;
}

/* Point k of view v into obs (see observe()). */
static int observe_point(const dltcal_board_solve *s, const dltcal_lens_view *v, size_t k,
                         double *obs, size_t iview, dltcal_error *err)
{
    const long c = dltcal__grid_cell(s->spacing, s->width_n, s->height_n, &v->world[k]);
    const double w = v->weight ? v->weight[k] : 1;
    const int outlier = v->outlier && v->outlier[k];
    if (c < 0)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "optimization_inputs", 0,
                            "view %zu, point %zu (%g %g %g) is not a corner of the "
                            "%d x %d grid of spacing %g", iview, k, v->world[k].x,
                            v->world[k].y, v->world[k].z, s->width_n, s->height_n,
                            s->spacing);
    if (!isnan(obs[3 * c + 2]))
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "optimization_inputs", 0,
                            "view %zu: two points at corner %ld", iview, c);
    if (!isfinite(v->image[k].u) || !isfinite(v->image[k].v) || !isfinite(w))
        return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0,
                            "view %zu, point %zu: not finite", iview, k);
    if (!outlier && !(w > 0))
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "optimization_inputs", 0,
                            "view %zu, point %zu: a weight of %g, which mrcal takes for "
                            "an outlier", iview, k, w);
    obs[3 * c] = v->image[k].u;
    obs[3 * c + 1] = v->image[k].v;
    obs[3 * c + 2] = outlier ? -1 : w;
    return DLTCAL_OK;
}

/* View v's observations into obs[height_n * width_n * 3]: the corners it
 * lacks at (-1, -1, -1). Returns DLTCAL_OK, DLTCAL_EUNSUPPORTED or
 * DLTCAL_EINVAL. */
static int observe(const dltcal_board_solve *s, const dltcal_lens_view *v, double *obs,
                   size_t iview, dltcal_error *err)
{
    const size_t cells = (size_t)s->width_n * (size_t)s->height_n;
    for (size_t k = 0; k < 3 * cells; k++)
        obs[k] = k % 3 == 2 ? NAN : -1; /* NAN: not seen yet */
    int st = DLTCAL_OK;
    for (size_t k = 0; k < v->n && st == DLTCAL_OK; k++)
        st = observe_point(s, v, k, obs, iview, err);
    for (size_t k = 2; k < 3 * cells; k += 3)
        if (isnan(obs[k]))
            obs[k] = -1;
    return st;
}

/* The frames: every view used, its pose as rt and its observations. The
 * arrays are malloc'ed (*rt [nf][6], *obs [nf][cells][3]). */
static int frames(const dltcal_board_solve *s, size_t *nf, double **rt, double **obs,
                  dltcal_error *err)
{
    const size_t cells = (size_t)s->width_n * (size_t)s->height_n;
    *nf = 0;
    for (size_t i = 0; i < s->nviews; i++)
        *nf += s->views[i].status == DLTCAL_OK;
    if (*nf == 0)
        return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0, "no view was used");
    *rt = malloc(*nf * 6 * sizeof **rt);
    *obs = cells <= (size_t)-1 / 24 / *nf ? malloc(*nf * cells * 3 * sizeof **obs) : NULL;
    if (!*rt || !*obs)
        return dltcal__fail(err, DLTCAL_ENOMEM, "optimization_inputs", 0, "out of memory");
    for (size_t i = 0, f = 0; i < s->nviews; i++) {
        const dltcal_lens_view *v = &s->views[i];
        if (v->status != DLTCAL_OK)
            continue;
        double R[3][3];
        memcpy(R, v->pose.R, sizeof R);
        dltcal_matrix_to_rodrigues(R, *rt + 6 * f);
        memcpy(*rt + 6 * f + 3, v->pose.t, 3 * sizeof(double));
        const int st = observe(s, v, *obs + 3 * cells * f, i, err);
        if (st != DLTCAL_OK)
            return st;
        f++;
    }
    return DLTCAL_OK;
}

/* mrcal's observed_pixel_uncertainty: the noise of the residuals per
 * coordinate, sqrt(cost / (2 n - parameters)); 1 without the freedom. */
static double pixel_sigma(const dltcal_model *m, const dltcal_board_solve *s, size_t nf)
{
    double cost = 0, n = 0, params = 6.0 * (double)nf;
    for (size_t i = 0; i < s->nviews; i++)
        if (s->views[i].status == DLTCAL_OK) {
            const dltcal_lens_view *v = &s->views[i];
            cost += v->rms_px * v->rms_px * (double)v->n_used;
            n += (double)v->n_used;
        }
    for (int k = 0; k < m->nintrinsics; k++)
        params += k >= DLTCAL_NPARAMS || !(s->fixed >> k & 1u);
    return 2 * n > params && cost > 0 ? sqrt(cost / (2 * n - params)) : 1;
}

/* 1 if every intrinsic from..to-1 (of those m has) is held fixed. */
static int all_fixed(const dltcal_model *m, unsigned fixed, int from, int to)
{
    int any = 0;
    for (int k = from; k < to && k < m->nintrinsics; k++) {
        if (k >= DLTCAL_NPARAMS || !(fixed >> k & 1u))
            return 0;
        any = 1;
    }
    return any;
}

/* The arguments, in the order mrcal writes them. */
static void arguments(dltcal__zip *z, const dltcal_model *m, const dltcal_board_solve *s,
                      size_t nf, const double *rt, const double *obs)
{
    const size_t ni = (size_t)m->nintrinsics;
    const size_t sh_intr[2] = {1, ni}, sh_ext[2] = {0, 6}, sh_rt[2] = {nf, 6};
    const size_t sh_obs[4] = {nf, (size_t)s->height_n, (size_t)s->width_n, 3};
    const size_t sh_idx[2] = {nf, 3}, sh_size[2] = {1, 2};
    int32_t *idx = malloc(nf * 3 * sizeof *idx);
    const int32_t size[2] = {(int32_t)m->imagersize[0], (int32_t)m->imagersize[1]};
    if (!idx) {
        z->out->failed = 1;
        return;
    }
    for (size_t f = 0; f < nf; f++) {
        idx[3 * f] = (int32_t)f;
        idx[3 * f + 1] = 0;  /* the one camera's intrinsics */
        idx[3 * f + 2] = -1; /* the camera is the reference */
    }
    dltcal__arg(z, "intrinsics", "=f8", 2, sh_intr, m->intrinsics, ni * sizeof(double));
    dltcal__arg(z, "extrinsics_rt_fromref", "=f8", 2, sh_ext, NULL, 0);
    dltcal__arg(z, "frames_rt_toref", "=f8", 2, sh_rt, rt, nf * 6 * sizeof *rt);
    dltcal__arg_string(z, "points", "");
    dltcal__arg(z, "observations_board", "=f8", 4, sh_obs, obs,
        nf * (size_t)s->height_n * (size_t)s->width_n * 3 * sizeof *obs);
    dltcal__arg(z, "indices_frame_camintrinsics_camextrinsics", "=i4", 2, sh_idx, idx,
        nf * 3 * sizeof *idx);
    dltcal__arg_string(z, "observations_point", "");
    dltcal__arg_string(z, "indices_point_camintrinsics_camextrinsics", "");
    dltcal__arg_string(z, "lensmodel", m->lensmodel);
    dltcal__arg(z, "imagersizes", "=i4", 2, sh_size, size, sizeof size);
    dltcal__arg_string(z, "calobject_warp", "");
    dltcal__arg_bool(z, "do_optimize_intrinsics_core", !all_fixed(m, s->fixed, 0, 4));
    dltcal__arg_bool(z, "do_optimize_intrinsics_distortions",
             !all_fixed(m, s->fixed, 4, m->nintrinsics));
    dltcal__arg_bool(z, "do_optimize_extrinsics", 1); /* none: mrcal's uncertainty needs it */
    dltcal__args_settings(z, s->spacing, pixel_sigma(m, s, nf));
    free(idx);
}

void dltcal__args_settings(dltcal__zip *z, double spacing, double sigma_px)
{
    dltcal__arg_bool(z, "do_optimize_frames", 1);
    dltcal__arg_bool(z, "do_optimize_calobject_warp", 0);
    dltcal__arg_double(z, "calibration_object_spacing", spacing);
    dltcal__arg_bool(z, "do_apply_outlier_rejection", 0);
    dltcal__arg_double(z, "observed_pixel_uncertainty", sigma_px);
    dltcal__arg_bool(z, "do_apply_regularization", 0);
    dltcal__arg_bool(z, "verbose", 0);
}

int dltcal__args_text(dltcal__zip *z, char **text, size_t *len, dltcal_error *err)
{
    dltcal__bytes b85 = {0};
    dltcal__zip_end(z);
    dltcal__base85(&b85, z->out->p, z->out->n);
    dltcal__put(&b85, "", 1);
    if (z->out->failed || b85.failed) {
        free(b85.p);
        return dltcal__fail(err, DLTCAL_ENOMEM, "optimization_inputs", 0,
                            "out of memory (or an archive of 4 GiB)");
    }
    *text = (char *)b85.p;
    if (len)
        *len = b85.n - 1;
    return DLTCAL_OK;
}

static int check_inputs(const dltcal_model *m, const dltcal_board_solve *s, char **text,
                        dltcal_error *err)
{
    if (!m || !s || !text || (s->nviews && !s->views) || !m->intrinsics)
        return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0, "a NULL pointer");
    if (s->width_n < 1 || s->height_n < 1 || !(s->spacing > 0) || !isfinite(s->spacing))
        return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0,
                            "the grid needs a positive size and spacing (%d x %d, %g)",
                            s->width_n, s->height_n, s->spacing);
    for (int k = 0; k < m->nintrinsics; k++)
        if (!isfinite(m->intrinsics[k]))
            return dltcal__fail(err, DLTCAL_EINVAL, "optimization_inputs", 0,
                                "intrinsic %d is not finite", k);
    return DLTCAL_OK;
}

int dltcal_optimization_inputs(const dltcal_model *m, const dltcal_board_solve *solve,
                               char **text, size_t *len, dltcal_error *err)
{
    int st = check_inputs(m, solve, text, err);
    if (st != DLTCAL_OK)
        return st;
    *text = NULL;
    size_t nf = 0;
    double *rt = NULL, *obs = NULL;
    dltcal__bytes zip = {0};
    dltcal__zip z = {&zip, {0}, 0};
    st = frames(solve, &nf, &rt, &obs, err);
    if (st == DLTCAL_OK) {
        arguments(&z, m, solve, nf, rt, obs);
        st = dltcal__args_text(&z, text, len, err);
    } else {
        dltcal__zip_end(&z);
    }
    free(rt);
    free(obs);
    free(zip.p);
    return st;
}
