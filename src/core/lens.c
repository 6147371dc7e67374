/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* lens.c: mrcal's OpenCV lens models, projection and analytic Jacobians. */
#include "dltcal.h"
#include "lens.h"
#include "linalg.h"
#include "portable.h"

/* Each lens model's name and number of intrinsics, from the one list. */
#define LENS_ROW_(name, value, mrcal_name, nparams) [value] = {mrcal_name, nparams},
static const struct { const char *name; int nparams; } models[] = {
    DLTCAL_LENSMODEL_LIST(LENS_ROW_)
};
#undef LENS_ROW_
#define NMODELS ((int)(sizeof models / sizeof models[0]))

int dltcal_lensmodel_nparams(dltcal_lensmodel model)
{
    return (unsigned)model < (unsigned)NMODELS ? models[model].nparams : -1;
}

const char *dltcal_lensmodel_name(dltcal_lensmodel model)
{
    return (unsigned)model < (unsigned)NMODELS ? models[model].name : NULL;
}

int dltcal_lensmodel_from_name(const char *name, dltcal_lensmodel *model)
{
    if (!name || !model)
        return DLTCAL_EINVAL;
    for (int i = 0; i < NMODELS; i++)
        if (dltcal__same(name, models[i].name)) {
            *model = (dltcal_lensmodel)i;
            return DLTCAL_OK;
        }
    return DLTCAL_EUNSUPPORTED;
}

int dltcal_project_camframe(dltcal_lensmodel model, const double *in,
                            size_t n, const dltcal_point3 *p, dltcal_point2 *q,
                            double *dq_dp, double *dq_di)
{
    const int np = dltcal_lensmodel_nparams(model);
    if (np < 0 || !in || !p || !q)
        return DLTCAL_EINVAL;
    for (size_t i = 0; i < n; i++) {
        double uv[2];
        dltcal__lens_point(np, in, p[i].x, p[i].y, p[i].z, uv,
                           dq_dp ? dq_dp + 6 * i : NULL,
                           dq_di ? dq_di + (size_t)(2 * np) * i : NULL);
        q[i].u = uv[0];
        q[i].v = uv[1];
    }
    return DLTCAL_OK;
}

/* The parameters: each index of dltcal_lens.p with mrcal's name. */
#define PARAM_LIST_(X)                                                         \
    X(FX, "fx") X(FY, "fy") X(CX, "cx") X(CY, "cy") X(K1, "k1") X(K2, "k2")   \
    X(P1, "p1") X(P2, "p2") X(K3, "k3") X(K4, "k4") X(K5, "k5") X(K6, "k6")   \
    X(SKEW, "skew")
#define PARAM_NAME_(index, name) [DLTCAL_PARAM_##index] = name,
static const char *const param_names[DLTCAL_NPARAMS] = {PARAM_LIST_(PARAM_NAME_)};
#undef PARAM_NAME_

/* Checked as it compiles: every model of DLTCAL_LENSMODEL_LIST uses the
 * first nparams of the parameters above (fx fy cx cy at least, the skew
 * never), and the list above names every parameter once. */
#define FITS_(name, value, mrcal_name, nparams)                                \
    typedef char dltcal__fits_##value[(nparams) >= 4 &&                        \
                                      (nparams) <= DLTCAL_MAX_INTRINSICS ? 1 : -1];
DLTCAL_LENSMODEL_LIST(FITS_)
#undef FITS_
#define ONE_(index, name) + 1
typedef char dltcal__all_named[(0 PARAM_LIST_(ONE_)) == DLTCAL_NPARAMS &&
                               DLTCAL_PARAM_SKEW == DLTCAL_MAX_INTRINSICS ? 1 : -1];
#undef ONE_

const char *dltcal_param_name(int param)
{
    return param >= 0 && param < DLTCAL_NPARAMS ? param_names[param] : NULL;
}

int dltcal_param_from_name(const char *name)
{
    if (name)
        for (int i = 0; i < DLTCAL_NPARAMS; i++)
            if (dltcal__same(name, param_names[i]))
                return i;
    return -1;
}

int dltcal_project_world_lens(const dltcal_lens *lens, const dltcal_pose *pose,
                        size_t n, const dltcal_point3 *world,
                        dltcal_point2 *image)
{
    const int np = lens ? dltcal_lensmodel_nparams(lens->lensmodel) : -1;
    if (!pose || !world || !image || np < 0)
        return DLTCAL_EINVAL;
    /* what a camera is (issue 22's rule, as dltcal_triangulate's): finite,
     * focal lengths above 0, R a rotation */
    double f = lens->p[DLTCAL_PARAM_SKEW] * 0;
    for (int k = 0; k < np; k++)
        f += lens->p[k] * 0;
    const int ps = dltcal__pose_check(pose);
    if (f != 0 || ps == DLTCAL_ENONFINITE)
        return DLTCAL_ENONFINITE;
    if (!(lens->p[DLTCAL_PARAM_FX] > 0 && lens->p[DLTCAL_PARAM_FY] > 0) || ps != DLTCAL_OK)
        return DLTCAL_EINVAL;
    const double fy = lens->p[DLTCAL_PARAM_FY], cy = lens->p[DLTCAL_PARAM_CY];
    const double s = fy != 0 ? lens->p[DLTCAL_PARAM_SKEW] / fy : 0;
    for (size_t i = 0; i < n; i++) {
        const double X[3] = {world[i].x, world[i].y, world[i].z};
        double x[3];
        for (int r = 0; r < 3; r++)
            x[r] = pose->R[r][0] * X[0] + pose->R[r][1] * X[1] +
                   pose->R[r][2] * X[2] + pose->t[r];
        const dltcal_point3 pc = {x[0], x[1], x[2]};
        dltcal_project_camframe(lens->lensmodel, lens->p, 1, &pc, &image[i], NULL,
                            NULL);
        image[i].u += s * (image[i].v - cy); /* skew times the distorted y */
    }
    return DLTCAL_OK;
}
