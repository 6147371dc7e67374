/* normalize.c: input checks and Hartley normalization (pass 1). */
#include "dlt.h"
#include "portable.h"

/* Up to 6 distinct world points seen so far: enough to say "at least 6". */
typedef struct {
    dltcal_point3 p[6];
    int count;
} distinct_set;

static void distinct_add(distinct_set *d, const dltcal_point3 *x)
{
    for (int i = 0; i < d->count; i++)
        if (d->p[i].x == x->x && d->p[i].y == x->y && d->p[i].z == x->z)
            return;
    d->p[d->count++] = *x;
}

/* The RMS distance of the world points from c, by a second pass: used
 * only when the one-pass figure cancelled to nothing (a far first point). */
static double world_rms_about(size_t n, const dltcal_point3 *w,
                              const double c[3])
{
    double s = 0;
    for (size_t i = 0; i < n; i++) {
        double dx = w[i].x - c[0], dy = w[i].y - c[1], dz = w[i].z - c[2];
        s += dx * dx + dy * dy + dz * dz;
    }
    return dltcal__sqrt(s / (double)n);
}

static double image_rms_about(size_t n, const dltcal_point2 *q,
                              const double c[2])
{
    double s = 0;
    for (size_t i = 0; i < n; i++) {
        double du = q[i].u - c[0], dv = q[i].v - c[1];
        s += du * du + dv * dv;
    }
    return dltcal__sqrt(s / (double)n);
}

int dltcal__normalize(size_t n, const dltcal_point3 *world,
                      const dltcal_point2 *image, dltcal__norm *nm,
                      size_t *bad)
{
    distinct_set d;
    d.count = 0;

    if (n < 6)
        return DLTCAL_ETOOFEW;

    /* Sums about the first point, not the origin: coordinates may carry
     * offsets (UTM) far larger than the scene, and sums of squares about
     * the origin would cancel them away. A NaN or infinity anywhere makes
     * the sums non-finite; only then is the culprit looked for, so the loop
     * has no branch. */
    const double o[3] = {world[0].x, world[0].y, world[0].z};
    const double oq[2] = {image[0].u, image[0].v};
    double s[3] = {0, 0, 0}, ss = 0, sq[2] = {0, 0}, ssq = 0;
    for (size_t i = 0; i < n; i++) {
        double dx = world[i].x - o[0], dy = world[i].y - o[1],
               dz = world[i].z - o[2];
        double du = image[i].u - oq[0], dv = image[i].v - oq[1];
        s[0] += dx;
        s[1] += dy;
        s[2] += dz;
        ss += dx * dx + dy * dy + dz * dz;
        sq[0] += du;
        sq[1] += dv;
        ssq += du * du + dv * dv;
    }
    if (!(dltcal__isfinite(s[0] + s[1] + s[2] + ss) &&
          dltcal__isfinite(sq[0] + sq[1] + ssq))) {
        if (bad) {
            *bad = n; /* no single culprit: the sums overflowed */
            for (size_t i = 0; i < n; i++) {
                const dltcal_point3 *w = &world[i];
                const dltcal_point2 *q = &image[i];
                if (!(dltcal__isfinite(w->x) && dltcal__isfinite(w->y) &&
                      dltcal__isfinite(w->z) && dltcal__isfinite(q->u) &&
                      dltcal__isfinite(q->v))) {
                    *bad = i;
                    break;
                }
            }
        }
        return DLTCAL_ENONFINITE;
    }
    for (size_t i = 0; i < n && d.count < 6; i++)
        distinct_add(&d, &world[i]);
    if (d.count < 6)
        return DLTCAL_ETOOFEW;

    double inv = 1.0 / (double)n;
    double m[3] = {s[0] * inv, s[1] * inv, s[2] * inv};
    double mq[2] = {sq[0] * inv, sq[1] * inv};
    double var = ss * inv - (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    double varq = ssq * inv - (mq[0] * mq[0] + mq[1] * mq[1]);
    for (int k = 0; k < 3; k++)
        nm->wc[k] = o[k] + m[k];
    nm->ic[0] = oq[0] + mq[0];
    nm->ic[1] = oq[1] + mq[1];

    /* The one-pass variance is accurate while the first point lies within a
     * few spreads of the centroid; otherwise measure it again. */
    double mm = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
    double rms = (var > 1e-6 * mm) ? dltcal__sqrt(var)
                                   : world_rms_about(n, world, nm->wc);
    double mmq = mq[0] * mq[0] + mq[1] * mq[1];
    double rmsq = (varq > 1e-6 * mmq) ? dltcal__sqrt(varq)
                                      : image_rms_about(n, image, nm->ic);
    if (!(rms > 0))
        return DLTCAL_ETOOFEW;
    if (!(rmsq > 0))
        return DLTCAL_EDEGENERATE; /* every point seen at one pixel */
    nm->ws = 1.7320508075688772 / rms;
    nm->is = 1.4142135623730951 / rmsq;
    if (!(dltcal__isfinite(nm->ws) && dltcal__isfinite(nm->is) &&
          dltcal__isfinite(rms) && dltcal__isfinite(rmsq)))
        return DLTCAL_ENONFINITE; /* coordinates near overflow */
    return DLTCAL_OK;
}
