/* refine.c: Levenberg-Marquardt on the reprojection error (see refine.h). */
#include <float.h>
#include "refine.h"
#include "linalg.h"

/* The state being refined: K, R and the translation about the centre. */
typedef struct {
    double fx, fy, cx, cy, skew;
    double R[3][3];
    double tc[3]; /* x_cam = R (X - centre) + tc */
} lm_state;

/* Normal equations, the upper triangle packed row by row. */
typedef struct {
    double jtj[DLTCAL__NP_MAX * (DLTCAL__NP_MAX + 1) / 2];
    double jtr[DLTCAL__NP_MAX];
    double cost;
} lm_normal;

static void state_from_camera(const dltcal_camera *cam, const double c[3],
                              lm_state *s)
{
    s->fx = cam->fx;
    s->fy = cam->fy;
    s->cx = cam->cx;
    s->cy = cam->cy;
    s->skew = cam->skew;
    double rc[3];
    dltcal__mat3_vec(cam->R, c, rc);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            s->R[i][j] = cam->R[i][j];
        s->tc[i] = cam->t[i] + rc[i];
    }
}

static void state_to_camera(const lm_state *s, const double c[3],
                            dltcal_camera *cam)
{
    cam->fx = s->fx;
    cam->fy = s->fy;
    cam->cx = s->cx;
    cam->cy = s->cy;
    cam->skew = s->skew;
    double rc[3];
    dltcal__mat3_vec(s->R, c, rc);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            cam->R[i][j] = s->R[i][j];
        cam->t[i] = s->tc[i] - rc[i];
    }
}

/* Residual statistics of state s (one pass, no derivatives). */
static void residuals(size_t n, const dltcal_point3 *world,
                      const dltcal_point2 *image, const double c[3],
                      const lm_state *s, dltcal__residuals *res)
{
    double total = 0, max_sq = -1;
    size_t max_index = 0, behind = 0;
    for (size_t start = 0; start < n; start += DLTCAL_BLOCK) {
        size_t end = n - start > DLTCAL_BLOCK ? start + DLTCAL_BLOCK : n;
        double block = 0;
        for (size_t i = start; i < end; i++) {
            const double X[3] = {world[i].x - c[0], world[i].y - c[1],
                                 world[i].z - c[2]};
            double p[3];
            dltcal__mat3_vec(s->R, X, p);
            p[0] += s->tc[0];
            p[1] += s->tc[1];
            p[2] += s->tc[2];
            behind += !(p[2] > 0);
            double iz = p[2] != 0 ? 1.0 / p[2] : 0.0; /* behind counts it */
            double xn = p[0] * iz, yn = p[1] * iz;
            double du = s->fx * xn + s->skew * yn + s->cx - image[i].u;
            double dv = s->fy * yn + s->cy - image[i].v;
            double r2 = du * du + dv * dv;
            block += r2;
            if (r2 > max_sq) {
                max_sq = r2;
                max_index = i;
            }
        }
        total += block;
    }
    res->sum_sq = total;
    res->max_sq = max_sq < 0 ? 0 : max_sq;
    res->max_index = max_index;
    res->n_behind = behind;
}

/* Add the outer products of the Jacobian rows ju, jv (np each) and the
 * residuals to the packed normal equations. */
static void normal_add(lm_normal *ne, int np, const double *ju,
                       const double *jv, double ru, double rv)
{
    int k = 0;
    for (int i = 0; i < np; i++) {
        for (int j = i; j < np; j++)
            ne->jtj[k++] += ju[i] * ju[j] + jv[i] * jv[j];
        ne->jtr[i] += ju[i] * ru + jv[i] * rv;
    }
    ne->cost += ru * ru + rv * rv;
}

static void normal_zero(lm_normal *ne)
{
    for (size_t i = 0; i < sizeof ne->jtj / sizeof ne->jtj[0]; i++)
        ne->jtj[i] = 0;
    for (int i = 0; i < DLTCAL__NP_MAX; i++)
        ne->jtr[i] = 0;
    ne->cost = 0;
}

static void normal_merge(lm_normal *acc, const lm_normal *part, int np)
{
    for (int i = 0; i < np * (np + 1) / 2; i++)
        acc->jtj[i] += part->jtj[i];
    for (int i = 0; i < np; i++)
        acc->jtr[i] += part->jtr[i];
    acc->cost += part->cost;
}

/* The normal equations J^T J, J^T r at state s. */
static DLTCAL__NOINLINE void linearize(size_t n, const dltcal_point3 *world,
                      const dltcal_point2 *image, const double c[3],
                      const lm_state *s, int np, lm_normal *ne)
{
    normal_zero(ne);
    for (size_t start = 0; start < n; start += DLTCAL_BLOCK) {
        size_t end = n - start > DLTCAL_BLOCK ? start + DLTCAL_BLOCK : n;
        lm_normal b;
        normal_zero(&b);
        for (size_t i = start; i < end; i++) {
            const double X[3] = {world[i].x - c[0], world[i].y - c[1],
                                 world[i].z - c[2]};
            double y[3], p[3];
            dltcal__mat3_vec(s->R, X, y);
            p[0] = y[0] + s->tc[0];
            p[1] = y[1] + s->tc[1];
            p[2] = y[2] + s->tc[2];
            double iz = p[2] != 0 ? 1.0 / p[2] : 0.0;
            double xn = p[0] * iz, yn = p[1] * iz;
            double ru = s->fx * xn + s->skew * yn + s->cx - image[i].u;
            double rv = s->fy * yn + s->cy - image[i].v;
            /* d(u, v) / d(camera point) */
            double gu[3] = {s->fx * iz, s->skew * iz,
                            -(s->fx * xn + s->skew * yn) * iz};
            double gv[3] = {0, s->fy * iz, -s->fy * yn * iz};
            double wu[3], wv[3];
            dltcal__cross3(y, gu, wu); /* d/dw of g . (w x y) = y x g */
            dltcal__cross3(y, gv, wv);
            double ju[DLTCAL__NP_MAX] = {xn, 0, 1, 0, wu[0], wu[1], wu[2],
                                         gu[0], gu[1], gu[2], yn};
            double jv[DLTCAL__NP_MAX] = {0, yn, 0, 1, wv[0], wv[1], wv[2],
                                         gv[0], gv[1], gv[2], 0};
            normal_add(&b, np, ju, jv, ru, rv);
        }
        normal_merge(ne, &b, np);
    }
}

static void unpack(const lm_normal *ne, int np, double *a)
{
    int k = 0;
    for (int i = 0; i < np; i++)
        for (int j = i; j < np; j++) {
            a[i * np + j] = ne->jtj[k];
            a[j * np + i] = ne->jtj[k];
            k++;
        }
}

/* Solve (J^T J + mu diag(J^T J)) step = -J^T r. Returns 0 or -1. */
static DLTCAL__NOINLINE int lm_step(const lm_normal *ne, int np, double mu, double *step)
{
    double a[DLTCAL__NP_MAX * DLTCAL__NP_MAX], rhs[DLTCAL__NP_MAX];
    unpack(ne, np, a);
    for (int i = 0; i < np; i++) {
        a[i * np + i] *= 1.0 + mu;
        rhs[i] = -ne->jtr[i];
    }
    if (dltcal__cholesky((size_t)np, a, 0) != 0)
        return -1;
    dltcal__cholesky_solve((size_t)np, a, rhs, step);
    return 0;
}

static void apply_step(const lm_state *s, const double *d, int np,
                       lm_state *out)
{
    *out = *s;
    out->fx += d[0];
    out->fy += d[1];
    out->cx += d[2];
    out->cy += d[3];
    dltcal__rot_update(out->R, d + 4);
    out->tc[0] += d[7];
    out->tc[1] += d[8];
    out->tc[2] += d[9];
    if (np > 10)
        out->skew += d[10];
}

/* 1-sigma of fx fy skew cx cy: the diagonal of (J^T J)^-1 scaled by the
 * residual variance, one column of the inverse at a time. */
static DLTCAL__NOINLINE void sigmas(const lm_normal *ne, int np, size_t n,
                                    double cost, double sigma[5])
{
    static const int index[5] = {0, 1, 10, 2, 3}; /* fx fy skew cx cy */
    double a[DLTCAL__NP_MAX * DLTCAL__NP_MAX], e[DLTCAL__NP_MAX];
    for (int k = 0; k < 5; k++)
        sigma[k] = dltcal__inf();
    sigma[2] = 0;
    if (2 * n <= (size_t)np)
        return;
    unpack(ne, np, a);
    if (dltcal__cholesky((size_t)np, a, 0) != 0)
        return;
    double var = cost / (double)(2 * n - (size_t)np);
    for (int k = 0; k < 5; k++) {
        int p = index[k];
        if (p >= np)
            continue;
        for (int i = 0; i < np; i++)
            e[i] = (i == p);
        dltcal__cholesky_solve((size_t)np, a, e, e);
        sigma[k] = dltcal__sqrt(var * e[p]);
    }
}

int dltcal__refine(size_t n, const dltcal_point3 *world,
                   const dltcal_point2 *image, const double centre[3],
                   int free_skew, int max_iter, dltcal_camera *cam,
                   dltcal__refine_info *info)
{
    const int np = free_skew ? 11 : 10;
    lm_state s, trial;
    lm_normal ne;
    dltcal__residuals res, trial_res;
    double mu = 1e-3, step[DLTCAL__NP_MAX];

    state_from_camera(cam, centre, &s);
    if (!free_skew)
        s.skew = 0;
    residuals(n, world, image, centre, &s, &res);
    if (!dltcal__isfinite(res.sum_sq))
        return DLTCAL_ENONFINITE;
    info->cost_start = res.sum_sq;
    info->iterations = 0;

    for (int it = 0; it < max_iter && res.sum_sq > 0; it++) {
        linearize(n, world, image, centre, &s, np, &ne);
        /* Converged when the residual is orthogonal to every column of J
         * to working precision. */
        int k = 0, flat = 1;
        for (int i = 0; i < np; i++) {
            double d = ne.jtj[k];
            if (dltcal__fabs(ne.jtr[i]) > 1e-13 * dltcal__sqrt(d * ne.cost))
                flat = 0;
            k += np - i;
        }
        if (flat)
            break;
        int accepted = 0;
        while (mu < 1e16) {
            if (lm_step(&ne, np, mu, step) == 0) {
                apply_step(&s, step, np, &trial);
                residuals(n, world, image, centre, &trial, &trial_res);
                /* Better, and no point pushed behind the camera. */
                if (trial_res.sum_sq < res.sum_sq &&
                    trial_res.n_behind <= res.n_behind) {
                    accepted = 1;
                    break;
                }
            }
            mu *= 10;
        }
        if (!accepted)
            break;
        info->iterations = it + 1;
        double gain = res.sum_sq - trial_res.sum_sq;
        s = trial;
        res = trial_res;
        mu = mu * 0.1 > 1e-12 ? mu * 0.1 : 1e-12;
        /* Near the minimum the cost is quadratic: a relative gain of 1e-12
         * leaves the parameters within about 1e-5 of their sigmas. */
        if (gain <= 1e-12 * res.sum_sq)
            break;
    }

    linearize(n, world, image, centre, &s, np, &ne);
    sigmas(&ne, np, n, res.sum_sq, info->sigma);
    info->cost = res.sum_sq;
    info->res = res;
    state_to_camera(&s, centre, cam);
    return DLTCAL_OK;
}
