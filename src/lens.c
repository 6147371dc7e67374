/* lens.c: mrcal's OpenCV lens models, projection and analytic Jacobians. */
#include "dltcal.h"
#include "portable.h"

int dltcal_lensmodel_nparams(int model)
{
    switch (model) {
    case DLTCAL_LENS_PINHOLE: return 4;
    case DLTCAL_LENS_OPENCV4: return 8;
    case DLTCAL_LENS_OPENCV5: return 9;
    case DLTCAL_LENS_OPENCV8: return 12;
    }
    return -1;
}

static const char *const names[4] = {"LENSMODEL_PINHOLE", "LENSMODEL_OPENCV4",
                                     "LENSMODEL_OPENCV5", "LENSMODEL_OPENCV8"};

const char *dltcal_lensmodel_name(int model)
{
    return model >= 0 && model < 4 ? names[model] : NULL;
}

/* strcmp, without the C library (the core may have none). */
static int same(const char *a, const char *b)
{
    while (*a && *a == *b)
        a++, b++;
    return *a == *b;
}

int dltcal_lensmodel_from_name(const char *name, dltcal_lensmodel *model)
{
    if (!name || !model)
        return DLTCAL_EINVAL;
    for (int i = 0; i < 4; i++)
        if (same(name, names[i])) {
            *model = (dltcal_lensmodel)i;
            return DLTCAL_OK;
        }
    return DLTCAL_EUNSUPPORTED;
}

int dltcal_lens_project(int model, const double *in, size_t n,
                        const dltcal_point3 *p, dltcal_point2 *q, double *dq_dp,
                        double *dq_di)
{
    const int np = dltcal_lensmodel_nparams(model);
    if (np < 0 || !in || !p || !q)
        return DLTCAL_EINVAL;
    /* The coefficients a model lacks are zero. */
    double k[8] = {0, 0, 0, 0, 0, 0, 0, 0}; /* k1 k2 p1 p2 k3 k4 k5 k6 */
    for (int i = 4; i < np; i++)
        k[i - 4] = in[i];
    const double fx = in[0], fy = in[1], cx = in[2], cy = in[3];
    const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3], k3 = k[4], k4 = k[5],
                 k5 = k[6], k6 = k[7];
    for (size_t i = 0; i < n; i++) {
        const double iz = p[i].z != 0 ? 1.0 / p[i].z : dltcal__inf();
        const double x = p[i].x * iz, y = p[i].y * iz;
        const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
        const double num = 1 + k1 * r2 + k2 * r4 + k3 * r6;
        const double den = 1 + k4 * r2 + k5 * r4 + k6 * r6;
        const double rad = num / den;
        const double xd = x * rad + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
        const double yd = y * rad + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
        q[i].u = fx * xd + cx;
        q[i].v = fy * yd + cy;
        if (dq_dp) {
            /* d rad / d r2, then d(xd, yd) / d(x, y), then the chain to
             * (X, Y, Z) through x = X/Z, y = Y/Z. */
            const double dnum = k1 + 2 * k2 * r2 + 3 * k3 * r4;
            const double dden = k4 + 2 * k5 * r2 + 3 * k6 * r4;
            const double drad = (dnum * den - num * dden) / (den * den);
            const double dxx = rad + 2 * x * x * drad + 2 * p1 * y + 6 * p2 * x;
            const double dxy = 2 * x * y * drad + 2 * p1 * x + 2 * p2 * y;
            const double dyx = 2 * x * y * drad + 2 * p1 * x + 2 * p2 * y;
            const double dyy = rad + 2 * y * y * drad + 6 * p1 * y + 2 * p2 * x;
            double *d = dq_dp + 6 * i;
            d[0] = fx * dxx * iz;
            d[1] = fx * dxy * iz;
            d[2] = -fx * (dxx * x + dxy * y) * iz;
            d[3] = fy * dyx * iz;
            d[4] = fy * dyy * iz;
            d[5] = -fy * (dyx * x + dyy * y) * iz;
        }
        if (dq_di) {
            double *du = dq_di + (size_t)(2 * np) * i, *dv = du + np;
            for (int j = 0; j < np; j++)
                du[j] = dv[j] = 0;
            du[0] = xd;
            du[2] = 1;
            dv[1] = yd;
            dv[3] = 1;
            if (np > 4) {
                const double a = x / den, b = y / den;
                du[4] = fx * a * r2;
                du[5] = fx * a * r4;
                du[6] = fx * 2 * x * y;
                du[7] = fx * (r2 + 2 * x * x);
                dv[4] = fy * b * r2;
                dv[5] = fy * b * r4;
                dv[6] = fy * (r2 + 2 * y * y);
                dv[7] = fy * 2 * x * y;
            }
            if (np > 8) {
                du[8] = fx * x * r6 / den;
                dv[8] = fy * y * r6 / den;
            }
            if (np > 9) {
                const double c = -rad / den; /* d rad / d k4 = -rad r2 / den */
                du[9] = fx * x * c * r2;
                du[10] = fx * x * c * r4;
                du[11] = fx * x * c * r6;
                dv[9] = fy * y * c * r2;
                dv[10] = fy * y * c * r4;
                dv[11] = fy * y * c * r6;
            }
        }
    }
    return DLTCAL_OK;
}

static const char *const param_names[DLTCAL_NPARAMS] = {
    "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2",
    "k3", "k4", "k5", "k6", "skew"};

const char *dltcal_param_name(int param)
{
    return param >= 0 && param < DLTCAL_NPARAMS ? param_names[param] : NULL;
}

int dltcal_param_from_name(const char *name)
{
    if (name)
        for (int i = 0; i < DLTCAL_NPARAMS; i++)
            if (same(name, param_names[i]))
                return i;
    return -1;
}

int dltcal_project_lens(const dltcal_lens *lens, const dltcal_pose *pose,
                        size_t n, const dltcal_point3 *world,
                        dltcal_point2 *image)
{
    if (!lens || !pose || !world || !image ||
        dltcal_lensmodel_nparams(lens->lensmodel) < 0)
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
        dltcal_lens_project(lens->lensmodel, lens->p, 1, &pc, &image[i], NULL,
                            NULL);
        image[i].u += s * (image[i].v - cy); /* skew times the distorted y */
    }
    return DLTCAL_OK;
}
