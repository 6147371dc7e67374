/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_start.c: dltcal_rig_start, the rig without a guess (see dltcal.h).
 *
 * Points and wands: every observation undistorted into its ray; for each
 * pair of cameras that shares at least 8 marks, the relative pose from
 * the essential matrix (rig_geometry.h); the pair the tree weighs most
 * (its marks, the parallax or the spectrum: DLTCAL__RIG_WEIGHT_*) placed
 * first with a unit baseline and its marks triangulated; then, one edge of
 * the maximum spanning tree at a time (rig_graph.c), the next camera
 * resected on the marks triangulated so far, or, where that fails, posed
 * along the edge with the baseline scaled by the depths of the marks the
 * pair shares; the marks triangulated again after each camera. Wands set
 * the scale by the median of their ends' distances (one runaway end moves
 * a median by one rank, a mean without bound). Boards: rig_board.c. At the
 * end the rig is moved into the reference camera's frame: the first camera
 * held (its pose kept), or camera 0 (at the origin, axes the world's). */
#include <stdint.h>
#include "rig.h"
#include "rig_geometry.h"
#include "linalg.h"
#include "portable.h"

/* The pair weight the start uses (measured by check_rig_start's
 * test_tree_weights). */
#define START_WEIGHT DLTCAL__RIG_WEIGHT_PARALLAX

/* The pair table fits the reduced system's area of the start's layout:
 * (6 n)^2 doubles hold n (n - 1) / 2 pairs of up to 72 doubles. */
typedef char dltcal__rig_pairs_fit[sizeof(dltcal__rig_pair) <= 72 * sizeof(double) ? 1 : -1];

static double nan_value(void)
{
    return dltcal__inf() - dltcal__inf();
}

static int has_ray(const dltcal__rig_start *s, size_t i)
{
    return s->ray[i].u == s->ray[i].u;
}

static int has_mark(const dltcal_point3 *X)
{
    return X->x == X->x;
}

static int popcount(dltcal__rig_mask m)
{
    int n = 0;
    for (; m; m &= m - 1)
        n++;
    return n;
}

/* The marks a body of this kind has for the start's triangulation. */
static unsigned marks_of(const dltcal_rig_body *B)
{
    return B->kind == DLTCAL_RIG_WAND ? 2 : B->kind == DLTCAL_RIG_POINT ? 1 : 0;
}

/* Where mark m of body B is kept; NULL when it has no slot. */
static dltcal_point3 *slot(const dltcal__rig_start *s, const dltcal_rig_body *B,
                           unsigned m)
{
    return m < B->n ? &s->mark[B->first + m] : 0;
}

/* The cameras that see mark m of body B (with a ray). */
static dltcal__rig_mask mark_mask(const dltcal__rig_start *s,
                                  const dltcal_rig_body *B, unsigned m)
{
    dltcal__rig_mask mask = 0;
    for (size_t i = B->first; i < B->first + B->n; i++)
        if (s->rig->obs[i].mark == m && has_ray(s, i))
            mask |= (dltcal__rig_mask)1 << s->rig->obs[i].camera;
    return mask;
}

/* The observation of camera k of mark m in body B with a ray, or SIZE_MAX. */
static size_t find_obs(const dltcal__rig_start *s, const dltcal_rig_body *B,
                       size_t k, unsigned m)
{
    for (size_t i = B->first; i < B->first + B->n; i++)
        if (s->rig->obs[i].camera == k && s->rig->obs[i].mark == m && has_ray(s, i))
            return i;
    return SIZE_MAX;
}

/* --- rays, shared marks, the groups ------------------------------------- */

static void undistort_all(dltcal__rig_start *s)
{
    const dltcal_rig *rig = s->rig;
    for (size_t i = 0; i < rig->nobs; i++) {
        s->mark[i].x = s->mark[i].y = s->mark[i].z = nan_value();
        if (dltcal__undistort(&rig->cams[rig->obs[i].camera].lens, &rig->obs[i].q,
                              &s->ray[i]) != DLTCAL_OK)
            s->ray[i].u = s->ray[i].v = nan_value();
    }
}

/* Each pair's shared marks (and how many are wand ends); each camera's
 * marks that another camera sees too, into seen[]. */
static void count_shared(dltcal__rig_start *s, size_t *seen)
{
    const dltcal_rig *rig = s->rig;
    const size_t n = rig->ncams;
    for (size_t p = 0; p < n * (n - 1) / 2; p++) {
        s->pair[p].shared = s->pair[p].wand = 0;
        s->pair[p].status = DLTCAL_ETOOFEW;
        s->pair[p].weight = 0;
    }
    for (size_t k = 0; k < n; k++)
        seen[k] = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        for (unsigned m = 0; m < marks_of(B); m++) {
            const dltcal__rig_mask mask = mark_mask(s, B, m);
            if (popcount(mask) < 2)
                continue;
            for (size_t a = 0; a < n; a++) {
                if (!(mask >> a & 1))
                    continue;
                seen[a]++;
                for (size_t c = a + 1; c < n; c++)
                    if (mask >> c & 1) {
                        dltcal__rig_pair *p = dltcal__rig_pair_of(s, a, c);
                        p->shared++;
                        p->wand += B->kind == DLTCAL_RIG_WAND;
                    }
            }
        }
    }
}

/* Camera c joins the group members if it sees at least
 * DLTCAL__RIG_MIN_RESECT marks that two of them see (a resection). */
static int resect_join(const dltcal__rig_start *s, size_t c,
                       dltcal__rig_mask members)
{
    const dltcal_rig *rig = s->rig;
    size_t n = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        for (unsigned m = 0; m < marks_of(B); m++) {
            const dltcal__rig_mask mask = mark_mask(s, B, m);
            n += (mask >> c & 1) && popcount(mask & members) >= 2;
        }
    }
    return n >= DLTCAL__RIG_MIN_RESECT;
}

/* --- the pairs' relative poses ------------------------------------------ */

/* The rays of the marks cameras a and b share, into x1 and x2; returns
 * how many. */
static size_t gather_pair(const dltcal__rig_start *s, size_t a, size_t b,
                          dltcal_point2 *x1, dltcal_point2 *x2)
{
    const dltcal_rig *rig = s->rig;
    size_t n = 0;
    for (size_t j = 0; j < rig->nbodies; j++) {
        const dltcal_rig_body *B = &rig->bodies[j];
        for (unsigned m = 0; m < marks_of(B); m++) {
            const size_t ia = find_obs(s, B, a, m), ib = find_obs(s, B, b, m);
            if (ia == SIZE_MAX || ib == SIZE_MAX)
                continue;
            x1[n] = s->ray[ia];
            x2[n++] = s->ray[ib];
        }
    }
    return n;
}

static double pair_weight(int kind, const dltcal__two_view *info)
{
    switch (kind) {
    case DLTCAL__RIG_WEIGHT_SHARED:
        return (double)info->n;
    case DLTCAL__RIG_WEIGHT_PARALLAX:
        return (double)info->n * info->median_angle_deg;
    default:
        return info->singular[7] / info->singular[0];
    }
}

/* The relative pose of pair a < b from the essential matrix. A planar
 * scene of wand ends alone is the wand that never moved in depth. */
static DLTCAL__NOINLINE void pair_pose(dltcal__rig_start *s, size_t a, size_t b)
{
    dltcal__rig_pair *p = dltcal__rig_pair_of(s, a, b);
    if (p->shared < DLTCAL__RIG_MIN_SHARED)
        return;
    dltcal_point2 *x1 = (dltcal_point2 *)(void *)s->scratch, *x2 = x1 + p->shared;
    const size_t n = gather_pair(s, a, b, x1, x2);
    dltcal_pose pose;
    dltcal__two_view info;
    p->status = dltcal__relative_pose(n, x1, x2, &pose, &info);
    /* A failure, or correspondences far off the pose, may be a tracker's
     * wrong points: the pair again, robustly (data without them keep the
     * plain answer to the bit, and its status where the robust fit finds
     * none either). */
    if (p->status == DLTCAL_ECOPLANAR || p->status == DLTCAL_EDEGENERATE ||
        p->status == DLTCAL_EMIRRORED ||
        (p->status == DLTCAL_OK && dltcal__relative_pose_gross(n, x1, x2, &pose) > 0)) {
        size_t kept;
        dltcal_pose robust;
        dltcal__two_view again;
        if (dltcal__relative_pose_robust(n, x1, x2, &robust, &again, &kept) == DLTCAL_OK) {
            p->status = DLTCAL_OK;
            pose = robust;
            info = again;
        }
    }
    if (p->status == DLTCAL_ECOPLANAR && p->wand == p->shared)
        p->status = DLTCAL_EDEGENERATE;
    if (p->status != DLTCAL_OK)
        return;
    for (int i = 0; i < 3; i++) {
        p->t[i] = pose.t[i];
        for (int j = 0; j < 3; j++)
            p->R[i][j] = pose.R[i][j];
    }
    const double w = pair_weight(s->weight_kind, &info);
    p->weight = w > 0 && dltcal__isfinite(w) ? w : 0;
}

/* --- triangulation ------------------------------------------------------ */

/* Whether observation i is a ray of mark m from a placed camera. */
static int mark_ray(const dltcal__rig_start *s, size_t i, unsigned m)
{
    const dltcal_rig_obs *o = &s->rig->obs[i];
    return o->mark == m && has_ray(s, i) && s->placed[o->camera];
}

/* Mark m of body B from the placed cameras that see it, leaving out
 * observation skip (none: B->first + B->n): the linear least squares of
 * the rays' rows, (x r3 - r1) X = t1 - x t3 and the same for y, into X.
 * Returns 0, or -1 unless two cameras see it, their rays not parallel,
 * and it is in front of each. */
static int solve_mark(const dltcal__rig_start *s, const dltcal_rig_body *B, unsigned m,
                      size_t skip, double X[3])
{
    const dltcal_rig *rig = s->rig;
    double A[9] = {0}, r[3] = {0};
    int seen = 0;
    for (size_t i = B->first; i < B->first + B->n; i++) {
        if (i == skip || !mark_ray(s, i, m))
            continue;
        const dltcal_pose *P = &rig->cams[rig->obs[i].camera].pose;
        const double x[2] = {s->ray[i].u, s->ray[i].v};
        for (int row = 0; row < 2; row++) {
            double a[3];
            for (int k = 0; k < 3; k++)
                a[k] = x[row] * P->R[2][k] - P->R[row][k];
            const double c = P->t[row] - x[row] * P->t[2];
            for (int j = 0; j < 3; j++) {
                for (int k = 0; k < 3; k++)
                    A[j * 3 + k] += a[j] * a[k];
                r[j] += a[j] * c;
            }
        }
        seen++;
    }
    const double tr = A[0] + A[4] + A[8];
    if (seen < 2 || dltcal__cholesky(3, A, 0) != 0 || !(A[8] * A[8] > 1e-6 * tr))
        return -1; /* the last pivot: the rays parallel within about 0.1 degree */
    dltcal__cholesky_solve(3, A, r, X);
    for (size_t i = B->first; i < B->first + B->n; i++) {
        const dltcal_pose *P = &rig->cams[rig->obs[i].camera].pose;
        if (i != skip && mark_ray(s, i, m) && !(dltcal__dot3(P->R[2], X) + P->t[2] > 0))
            return -1;
    }
    return 0;
}

/* Mark m of body B from the placed cameras that see it (solve_mark), NaN
 * where it cannot be. */
static DLTCAL__NOINLINE void triangulate_mark(dltcal__rig_start *s,
                                              const dltcal_rig_body *B,
                                              unsigned m)
{
    dltcal_point3 *out = slot(s, B, m);
    double X[3];
    if (!out)
        return;
    const int ok = solve_mark(s, B, m, B->first + B->n, X) == 0;
    out->x = ok ? X[0] : nan_value();
    out->y = ok ? X[1] : nan_value();
    out->z = ok ? X[2] : nan_value();
}

static void triangulate_all(dltcal__rig_start *s)
{
    const dltcal_rig *rig = s->rig;
    for (size_t b = 0; b < rig->nbodies; b++)
        for (unsigned m = 0; m < marks_of(&rig->bodies[b]); m++)
            triangulate_mark(s, &rig->bodies[b], m);
}

/* Robust sigmas beyond which a resected mark is a wrong point (no
 * Gaussian noise reaches it), the least sigma (ray units: noise-free data
 * keep their exact fits), and the resections at most. */
#define RESECT_GROSS 10.0
#define RESECT_SIGMA_FLOOR 1e-12
#define RESECT_ROUNDS 3

/* A wrong ray (a tracker's wrong end) pulls its mark's least squares
 * away, and the wand with it: the start's error of every observation of
 * that wand then looks gross, and the refinement's first cut marked them
 * all (check_rig_start's test_wrong_wand_ends). So a wand's mark seen by
 * three cameras or more whose worst ray is beyond MARK_GROSS robust
 * sigmas of the rig's ray errors (their median over every observation)
 * is solved again without the ray whose leaving out fits the others
 * best, if they then all fit within that bound. Data without such rays
 * keep their marks to the bit. Points are left as they are: mended too,
 * test_outliers_from_start's refinement took another path and cut three
 * good observations of one point. */
#define MARK_GROSS 10.0

/* The squared error of ray i (its camera placed) at X; inf behind it. */
static double ray_error(const dltcal__rig_start *s, size_t i, const double X[3])
{
    const dltcal_rig *rig = s->rig;
    const dltcal_pose *P = &rig->cams[rig->obs[i].camera].pose;
    double q[3];
    for (int r = 0; r < 3; r++)
        q[r] = dltcal__dot3(P->R[r], X) + P->t[r];
    const double du = q[0] / q[2] - s->ray[i].u, dv = q[1] / q[2] - s->ray[i].v;
    return q[2] > 0 ? du * du + dv * dv : dltcal__inf();
}

static double scratch_at(const void *ctx, size_t i)
{
    return ((const double *)ctx)[i];
}

/* The largest squared error at X of mark m's rays but skip's (B->first +
 * B->n: none). */
static double worst_ray(const dltcal__rig_start *s, const dltcal_rig_body *B, unsigned m,
                        size_t skip, const double X[3])
{
    double e = 0;
    for (size_t i = B->first; i < B->first + B->n; i++)
        if (i != skip && mark_ray(s, i, m)) {
            const double ei = ray_error(s, i, X);
            e = ei > e ? ei : e;
        }
    return e;
}

/* Mark m of wand B without its one wrong ray, if it has one (errs: each
 * observation's squared error at its mark; gross: the bound). */
static void mend_mark(dltcal__rig_start *s, const dltcal_rig_body *B, unsigned m,
                      const double *errs, double gross)
{
    dltcal_point3 *out = slot(s, B, m);
    size_t n = 0, skip = B->first + B->n;
    double worst = 0, best = gross, X[3] = {0, 0, 0}, Y[3];
    for (size_t i = B->first; i < B->first + B->n; i++)
        if (mark_ray(s, i, m)) {
            n++;
            worst = errs[i] > worst ? errs[i] : worst;
        }
    if (!out || !has_mark(out) || n < 3 || !(worst > gross))
        return;
    for (size_t j = B->first; j < B->first + B->n; j++) {
        double e;
        if (mark_ray(s, j, m) && solve_mark(s, B, m, j, Y) == 0 &&
            (e = worst_ray(s, B, m, j, Y)) <= best) {
            best = e;
            skip = j;
            for (int k = 0; k < 3; k++)
                X[k] = Y[k];
        }
    }
    if (skip == B->first + B->n)
        return;
    out->x = X[0];
    out->y = X[1];
    out->z = X[2];
}

/* Every wand's mark of three rays or more mended (mend_mark); s->scratch
 * holds the rays' errors meanwhile. */
static void mend_marks(dltcal__rig_start *s)
{
    const dltcal_rig *rig = s->rig;
    double *errs = s->scratch, med;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        for (size_t i = B->first; i < B->first + B->n; i++) {
            const unsigned m = rig->obs[i].mark;
            const dltcal_point3 *X = m < marks_of(B) ? slot(s, B, m) : NULL;
            errs[i] = nan_value();
            if (X && has_mark(X) && mark_ray(s, i, m)) {
                const double P[3] = {X->x, X->y, X->z};
                errs[i] = ray_error(s, i, P);
            }
        }
    }
    if (dltcal__median(rig->nobs, scratch_at, errs, &med, 0) != DLTCAL_OK)
        return;
    double sigma = 1.4826 * dltcal__sqrt(med);
    sigma = sigma > RESECT_SIGMA_FLOOR ? sigma : RESECT_SIGMA_FLOOR;
    const double gross = MARK_GROSS * MARK_GROSS * sigma * sigma;
    for (size_t b = 0; b < rig->nbodies; b++)
        for (unsigned m = 0; rig->bodies[b].kind == DLTCAL_RIG_WAND && m < 2; m++)
            mend_mark(s, &rig->bodies[b], m, errs, gross);
}

/* --- placing the cameras ------------------------------------------------ */

/* The squared ray error of mark i under a pose. */
typedef struct {
    const dltcal_point3 *X;
    const dltcal_point2 *x;
    const dltcal_pose *pose;
} resect_errors;

static double resect_error_at(const void *ctx, size_t i)
{
    const resect_errors *c = ctx;
    const double P[3] = {c->X[i].x, c->X[i].y, c->X[i].z};
    double q[3];
    for (int r = 0; r < 3; r++)
        q[r] = dltcal__dot3(c->pose->R[r], P) + c->pose->t[r];
    const double du = q[0] / q[2] - c->x[i].u, dv = q[1] / q[2] - c->x[i].v;
    return q[2] > 0 ? du * du + dv * dv : dltcal__inf();
}

/* The marks within RESECT_GROSS robust sigmas of pose moved to the front
 * of X and x (in their order); returns how many. */
static size_t drop_gross(size_t n, dltcal_point3 *X, dltcal_point2 *x, const dltcal_pose *pose)
{
    const resect_errors ctx = {X, x, pose};
    double med;
    if (dltcal__median(n, resect_error_at, &ctx, &med, 0) != DLTCAL_OK)
        return n;
    double sigma = 1.4826 * dltcal__sqrt(med);
    sigma = sigma > RESECT_SIGMA_FLOOR ? sigma : RESECT_SIGMA_FLOOR;
    const double gross = RESECT_GROSS * RESECT_GROSS * sigma * sigma;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (resect_error_at(&ctx, i) <= gross) {
            const dltcal_point3 Y = X[i];
            const dltcal_point2 y = x[i];
            X[m] = Y;
            x[m++] = y;
        }
    return m;
}

/* Camera c resected on the triangulated marks it sees. Returns 0 or -1. */
static int resect_camera(dltcal__rig_start *s, size_t c)
{
    const dltcal_rig *rig = s->rig;
    size_t n = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        for (unsigned m = 0; m < marks_of(B); m++) {
            const dltcal_point3 *X = slot(s, B, m);
            n += X && has_mark(X) && find_obs(s, B, c, m) != SIZE_MAX;
        }
    }
    if (n < DLTCAL__RIG_MIN_RESECT)
        return -1;
    dltcal_point3 *X = (dltcal_point3 *)(void *)s->scratch;
    dltcal_point2 *x = (dltcal_point2 *)(void *)(s->scratch + 3 * n);
    n = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        for (unsigned m = 0; m < marks_of(B); m++) {
            const dltcal_point3 *Y = slot(s, B, m);
            const size_t i = find_obs(s, B, c, m);
            if (Y && has_mark(Y) && i != SIZE_MAX) {
                X[n] = *Y;
                x[n++] = s->ray[i];
            }
        }
    }
    dltcal_pose pose;
    if (dltcal__resect(n, X, x, &pose) != DLTCAL_OK)
        return -1;
    /* A tracker's wrong points triangulate far off: the resection again
     * without the marks beyond RESECT_GROSS robust sigmas of its rays,
     * while some are (data without them keep the first answer). */
    for (int again = 0; again < RESECT_ROUNDS; again++) {
        const size_t m = drop_gross(n, X, x, &pose);
        if (m == n || m < DLTCAL__RIG_MIN_RESECT || dltcal__resect(m, X, x, &pose) != DLTCAL_OK)
            break;
        n = m;
    }
    s->rig->cams[c].pose = pose;
    return 0;
}

/* The depth along p's ray x1 of the point the rays x1 (camera p) and x2
 * (camera c, x_c = R x_p + t) meet at: z (x2 x R x1) = -(x2 x t). */
static double unit_depth(const double R[3][3], const double t[3],
                         const dltcal_point2 *x1, const dltcal_point2 *x2)
{
    const double a[3] = {x1->u, x1->v, 1}, b[3] = {x2->u, x2->v, 1};
    double Ra[3], m[3], k[3];
    dltcal__mat3_vec(R, a, Ra);
    dltcal__cross3(b, Ra, m);
    dltcal__cross3(b, t, k);
    return -dltcal__dot3(m, k) / dltcal__dot3(m, m);
}

static double ratio_at(const void *ctx, size_t i)
{
    return ((const double *)ctx)[i];
}

/* The scale of the edge p -> c: the median over the triangulated marks
 * both see of their depth in p over their depth with a unit baseline.
 * Returns 0, or -1 when no such mark has both depths. */
static DLTCAL__NOINLINE int edge_scale(dltcal__rig_start *s, size_t p, size_t c,
                                       double *scale)
{
    const dltcal_rig *rig = s->rig;
    dltcal_rig_camera_state *save = &s->rig->cams[c];
    const dltcal_pose keep = save->pose;
    dltcal__rig_pose_along(s, p, c, 1); /* x_c = R x_p + t, |t| = 1 */
    double R[3][3], t[3]; /* relative: R = Rc Rp', t = tc - R tp */
    const dltcal_pose *P = &rig->cams[p].pose, *C = &save->pose;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[i][j] = dltcal__dot3(C->R[i], P->R[j]);
    for (int i = 0; i < 3; i++)
        t[i] = C->t[i] - dltcal__dot3(R[i], P->t);
    save->pose = keep;
    size_t n = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        for (unsigned m = 0; m < marks_of(B); m++) {
            const dltcal_point3 *X = slot(s, B, m);
            const size_t ip = find_obs(s, B, p, m), ic = find_obs(s, B, c, m);
            if (!X || !has_mark(X) || ip == SIZE_MAX || ic == SIZE_MAX)
                continue;
            const double Y[3] = {X->x, X->y, X->z};
            const double zp = dltcal__dot3(P->R[2], Y) + P->t[2];
            const double zu = unit_depth((const double(*)[3])R, t, &s->ray[ip], &s->ray[ic]);
            s->scratch[n++] = zu > 0 ? zp / zu : nan_value();
        }
    }
    return n && dltcal__median(n, ratio_at, s->scratch, scale, 0) == DLTCAL_OK &&
                   *scale > 0
               ? 0
               : -1;
}

/* Camera c placed from p: by resection, else along their edge. Returns 0,
 * or -1 (the edge has no scale: it is dropped). */
static int place_along(dltcal__rig_start *s, size_t c, size_t p)
{
    double scale;
    if (resect_camera(s, c) != 0) {
        if (edge_scale(s, p, c, &scale) != 0) {
            dltcal__rig_pair_of(s, p, c)->status = DLTCAL_ETOOFEW;
            return -1;
        }
        dltcal__rig_pose_along(s, p, c, scale);
    }
    s->placed[c] = 1;
    s->parent[c] = (unsigned char)p;
    return 0;
}

/* The first unplaced camera that resection places, or -1. */
static int place_by_resection(dltcal__rig_start *s)
{
    for (size_t c = 0; c < s->rig->ncams; c++)
        if (!s->placed[c] && resect_camera(s, c) == 0) {
            s->placed[c] = 1;
            s->parent[c] = (unsigned char)c;
            return 0;
        }
    return -1;
}

/* The pair's failure into the report, and returned. */
static int pair_failed(dltcal__rig_start *s, size_t a, size_t b)
{
    s->rep->bad_pair[0] = a < b ? a : b;
    s->rep->bad_pair[1] = a < b ? b : a;
    return dltcal__rig_pair_of(s, a, b)->status;
}

/* A pair that failed though it shares enough marks. */
static int failed(const dltcal__rig_pair *e)
{
    return e->shared >= DLTCAL__RIG_MIN_SHARED && e->status != DLTCAL_OK &&
           e->status != DLTCAL_ETOOFEW;
}

/* Why no pair is related: the first that shares the most and failed. */
static int why_no_pair(dltcal__rig_start *s)
{
    const size_t n = s->rig->ncams;
    size_t best = 0, a = 0, b = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++) {
            const dltcal__rig_pair *e = dltcal__rig_pair_of(s, i, j);
            if (failed(e) && e->shared > best)
                best = e->shared, a = i, b = j;
        }
    if (best)
        return pair_failed(s, a, b);
    s->rep->bad_camera = 0;
    return DLTCAL_ETOOFEW;
}

/* Why camera c could not be placed: a pair with a placed camera that
 * shares enough but failed, or too few marks. */
static int why_unplaced(dltcal__rig_start *s, size_t c)
{
    const size_t n = s->rig->ncams;
    for (size_t p = 0; p < n; p++) {
        if (p == c || !s->placed[p] || !failed(dltcal__rig_pair_of(s, c, p)))
            continue;
        return pair_failed(s, c, p);
    }
    s->rep->bad_camera = c;
    return DLTCAL_ETOOFEW;
}

static DLTCAL__NOINLINE int place_cameras(dltcal__rig_start *s)
{
    dltcal_rig *rig = s->rig;
    size_t a, b, c, p;
    for (size_t k = 0; k < rig->ncams; k++)
        s->placed[k] = 0;
    if (!dltcal__rig_best_pair(s, &a, &b))
        return why_no_pair(s);
    dltcal__rig_place_first(s, a);
    dltcal__rig_pose_along(s, a, b, 1);
    s->placed[b] = 1;
    s->parent[b] = (unsigned char)a;
    triangulate_all(s);
    for (;;) {
        if (dltcal__rig_next_edge(s, &c, &p)) {
            if (place_along(s, c, p) != 0)
                continue;
        } else if (place_by_resection(s) != 0) {
            break;
        }
        triangulate_all(s);
    }
    for (size_t k = 0; k < rig->ncams; k++)
        if (!s->placed[k])
            return why_unplaced(s, k);
    return DLTCAL_OK;
}

/* --- bodies, scale, frame ----------------------------------------------- */

static double wand_length_at(const void *ctx, size_t b)
{
    const dltcal__rig_start *s = ctx;
    const dltcal_rig_body *B = &s->rig->bodies[b];
    const dltcal_point3 *e0 = slot(s, B, 0), *e1 = slot(s, B, 1);
    if (B->kind != DLTCAL_RIG_WAND || !e0 || !e1 || !has_mark(e0) || !has_mark(e1))
        return nan_value();
    const double d[3] = {e1->x - e0->x, e1->y - e0->y, e1->z - e0->z};
    return dltcal__norm3(d);
}

static double distance(const dltcal_pose *a, const dltcal_pose *b)
{
    double d[3];
    for (int i = 0; i < 3; i++)
        d[i] = 0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            d[i] += b->R[k][i] * b->t[k] - a->R[k][i] * a->t[k]; /* Ca - Cb */
    return dltcal__norm3(d);
}

/* The scale the rig is given: the wand's length over the median of the
 * wands' triangulated lengths; with points alone, the distance between the
 * first two held cameras as given, or 1 from the reference camera to the
 * camera of its heaviest pair. Returns 0, or -1 (the wand has no length). */
static int start_scale(dltcal__rig_start *s, double *scale)
{
    const dltcal_pose *given = s->given;
    const dltcal_rig *rig = s->rig;
    double len;
    size_t count;
    if (dltcal__median(rig->nbodies, wand_length_at, s, &len, &count) == DLTCAL_OK) {
        if (!(len > 0)) /* both ends one point in every instant */
            return -1;
        *scale = rig->wand_length / len;
        return dltcal__isfinite(*scale) ? 0 : -1;
    }
    size_t second = rig->ncams, best = rig->ncams;
    double w = 0;
    for (size_t k = s->ref + 1; k < rig->ncams && second == rig->ncams; k++)
        if (rig->cams[k].fix_pose && rig->cams[s->ref].fix_pose)
            second = k;
    if (second < rig->ncams) {
        const double d = distance(&rig->cams[s->ref].pose, &rig->cams[second].pose);
        *scale = distance(&given[s->ref], &given[second]) / d;
        return d > 0 ? 0 : -1;
    }
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal__rig_pair *e = dltcal__rig_pair_of(s, s->ref, k);
        if (k != s->ref && e->status == DLTCAL_OK && e->weight > w)
            w = e->weight, best = k;
    }
    if (best == rig->ncams) /* placed by resection alone: any other camera */
        best = s->ref == 0 ? 1 : 0;
    const double d = distance(&rig->cams[s->ref].pose, &rig->cams[best].pose);
    *scale = 1 / d;
    return d > 0 && dltcal__isfinite(*scale) ? 0 : -1;
}

/* Each point and wand from its triangulated marks; the others unseen. */
static void point_bodies(dltcal__rig_start *s)
{
    dltcal_rig *rig = s->rig;
    for (size_t b = 0; b < rig->nbodies; b++) {
        dltcal_rig_body *B = &rig->bodies[b];
        if (B->kind == DLTCAL_RIG_BOARD)
            continue;
        const dltcal_point3 *e0 = slot(s, B, 0), *e1 = slot(s, B, 1);
        for (int k = 0; k < 6; k++)
            B->x[k] = 0;
        B->status = DLTCAL_OK;
        if (B->kind == DLTCAL_RIG_POINT && e0 && has_mark(e0)) {
            B->x[0] = e0->x;
            B->x[1] = e0->y;
            B->x[2] = e0->z;
        } else if (B->kind == DLTCAL_RIG_WAND && e0 && e1 && has_mark(e0) &&
                   has_mark(e1)) {
            const double d[3] = {e1->x - e0->x, e1->y - e0->y, e1->z - e0->z};
            const double n = dltcal__norm3(d);
            B->x[0] = 0.5 * (e0->x + e1->x);
            B->x[1] = 0.5 * (e0->y + e1->y);
            B->x[2] = 0.5 * (e0->z + e1->z);
            if (n > 0)
                for (int k = 0; k < 3; k++)
                    B->x[3 + k] = d[k] / n;
            else
                B->status = DLTCAL_EUNSEEN;
        } else {
            B->status = DLTCAL_EUNSEEN;
        }
        if (B->status != DLTCAL_OK)
            for (int k = 0; k < 6; k++)
                B->x[k] = nan_value();
    }
}

/* Points and wands: the cameras, the marks, the scale, the frame. */
static DLTCAL__NOINLINE int start_points(dltcal__rig_start *s)
{
    dltcal_rig *rig = s->rig;
    size_t seen[DLTCAL_RIG_MAX_CAMERAS];
    count_shared(s, seen);
    for (size_t k = 0; k < rig->ncams; k++)
        if (seen[k] < DLTCAL__RIG_MIN_RESECT) {
            s->rep->bad_camera = k;
            return DLTCAL_ETOOFEW;
        }
    s->rep->ncomponents = dltcal__rig_components(s, DLTCAL__RIG_MIN_SHARED, resect_join);
    if (s->rep->ncomponents > 1)
        return DLTCAL_EDISCONNECTED;
    for (size_t a = 0; a < rig->ncams; a++)
        for (size_t b = a + 1; b < rig->ncams; b++)
            pair_pose(s, a, b);
    int st = place_cameras(s);
    if (st != DLTCAL_OK)
        return st;
    triangulate_all(s);
    mend_marks(s);
    double scale;
    if (start_scale(s, &scale) != 0)
        return DLTCAL_EDEGENERATE;
    dltcal__rig_to_frame(s, scale, 1);
    return DLTCAL_OK;
}

/* --- the call ----------------------------------------------------------- */

/* The RMS of the start through the lens models, over the observations of
 * the bodies placed; into the report. */
static void start_rms(const dltcal_rig *rig, dltcal_rig_report *rep)
{
    double cost = 0;
    size_t n = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        dltcal__rig_geom g;
        if (B->status != DLTCAL_OK ||
            dltcal__rig_geom_of((int)B->kind, B->x, rig->wand_length, &g) != 0)
            continue;
        for (size_t i = B->first; i < B->first + B->n; i++) {
            const dltcal_rig_obs *o = &rig->obs[i];
            const dltcal_rig_camera_state *c = &rig->cams[o->camera];
            double X[3];
            dltcal_point2 q;
            dltcal__rig_mark(&g, o->mark, rig->board, X, 0);
            const dltcal_point3 P = {X[0], X[1], X[2]};
            const int st = dltcal_project_world_lens(&c->lens, &c->pose, 1, &P, &q);
            const double w = dltcal__rig_weight(rig, i);
            const double du = q.u - o->q.u, dv = q.v - o->q.v;
            if (st == DLTCAL_OK && dltcal__isfinite(du + dv) && w > 0) {
                cost += w * w * (du * du + dv * dv);
                n++;
            }
        }
    }
    rep->n_obs = n;
    rep->rms_px = rep->rms_start_px = n ? dltcal__sqrt(cost / (double)n) : 0;
}

static int any_board(const dltcal_rig *rig)
{
    for (size_t b = 0; b < rig->nbodies; b++)
        if (rig->bodies[b].kind == DLTCAL_RIG_BOARD)
            return 1;
    return 0;
}

/* The poses the caller holds (fix_pose) kept aside; the reference camera:
 * the first held, else camera 0 (its pose then the identity). */
static void hold_poses(dltcal__rig_start *s, dltcal_pose *given)
{
    const dltcal_rig *rig = s->rig;
    s->ref = rig->ncams;
    for (size_t k = 0; k < rig->ncams; k++) {
        given[k] = rig->cams[k].pose;
        if (rig->cams[k].fix_pose && s->ref == rig->ncams)
            s->ref = k;
    }
    if (s->ref == rig->ncams) {
        s->ref = 0;
        for (int i = 0; i < 3; i++) {
            given[0].t[i] = 0;
            for (int j = 0; j < 3; j++)
                given[0].R[i][j] = i == j;
        }
    }
}

static int start(dltcal_rig *rig, void *work, size_t work_size,
                 dltcal_rig_report *rep, int weight_kind)
{
    dltcal__rig_ws ws;
    dltcal__rig_start s;
    int st = dltcal__rig_check(rig, rep);
    if (st != DLTCAL_OK)
        return st;
    if (dltcal__rig_layout(work, work_size, rig->ncams, 6 * rig->ncams, rig->nobs,
                           &ws) != DLTCAL_OK)
        return DLTCAL_EINVAL;
    s.rig = rig;
    s.rep = rep;
    s.pair = (dltcal__rig_pair *)(void *)ws.S;
    s.ray = (dltcal_point2 *)(void *)ws.obs;
    s.mark = (dltcal_point3 *)(void *)(ws.obs + 2 * rig->nobs);
    s.scratch = ws.obs + 5 * rig->nobs;
    s.weight_kind = weight_kind;
    dltcal_pose *given = (dltcal_pose *)(void *)ws.cam;
    s.given = given;
    hold_poses(&s, given);
    for (size_t k = 0; k < rig->ncams; k++) {
        rig->cams[k].status = DLTCAL_OK;
        rig->cams[k].component = 0;
    }
    undistort_all(&s);
    st = any_board(rig) ? dltcal__rig_start_boards(&s) : start_points(&s);
    if (st != DLTCAL_OK)
        return st;
    if (any_board(rig)) { /* points and wands among boards: from the cameras */
        for (size_t k = 0; k < rig->ncams; k++)
            s.placed[k] = 1;
        triangulate_all(&s);
    }
    point_bodies(&s);
    for (size_t k = 0; k < rig->ncams; k++)
        if (rig->cams[k].fix_pose)
            rig->cams[k].pose = given[k];
    start_rms(rig, rep);
    return DLTCAL_OK;
}

int dltcal__rig_start_weighted(dltcal_rig *rig, void *work, size_t work_size,
                               dltcal_rig_report *report, int weight_kind)
{
    dltcal_rig_report rep = {0};
    rep.ncomponents = 1;
    const int st = start(rig, work, work_size, &rep, weight_kind);
    if (report)
        *report = rep;
    return st;
}

int dltcal_rig_start(dltcal_rig *rig, void *work, size_t work_size,
                     dltcal_rig_report *report)
{
    return dltcal__rig_start_weighted(rig, work, work_size, report, START_WEIGHT);
}
