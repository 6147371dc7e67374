/* residuals.c: reprojection errors in normalized coordinates (pass 3), and
 * the change of coordinates between P and its normalized form. */
#include "dlt.h"

void dltcal__residuals_sum(size_t n, const dltcal_point3 *world,
                           const dltcal_point2 *image, const dltcal__norm *nm,
                           const double p[12], dltcal__residuals *res,
                           dltcal__moments *wm)
{
    const double ws = nm->ws, is = nm->is, inv_is2 = 1.0 / (nm->is * nm->is);
    const double cx = nm->wc[0], cy = nm->wc[1], cz = nm->wc[2];
    const double cu = nm->ic[0], cv = nm->ic[1];
    double total = 0, max_sq = -1;
    size_t max_index = 0, behind = 0;

    if (wm)
        for (int w = 0; w < 4; w++)
            for (int k = 0; k < 10; k++)
                wm->s[w][k] = 0;

    for (size_t start = 0; start < n; start += DLTCAL_BLOCK) {
        size_t end = n - start > DLTCAL_BLOCK ? start + DLTCAL_BLOCK : n;
        double block = 0;
        dltcal__moments b;
        if (wm)
            for (int w = 0; w < 4; w++)
                for (int k = 0; k < 10; k++)
                    b.s[w][k] = 0;
        for (size_t i = start; i < end; i++) {
            double x = ws * (world[i].x - cx), y = ws * (world[i].y - cy),
                   z = ws * (world[i].z - cz);
            double u = is * (image[i].u - cu), v = is * (image[i].v - cv);
            double pu = p[0] * x + p[1] * y + p[2] * z + p[3];
            double pv = p[4] * x + p[5] * y + p[6] * z + p[7];
            double pw = p[8] * x + p[9] * y + p[10] * z + p[11];
            behind += !(pw > 0);
            double du = pu / pw - u, dv = pv / pw - v;
            double r2 = (du * du + dv * dv) * inv_is2;
            block += r2;
            if (r2 > max_sq) {
                max_sq = r2;
                max_index = i;
            }
            if (wm)
                dltcal__moments_add(&b, x, y, z, u, v, pw * pw);
        }
        total += block;
        if (wm)
            dltcal__moments_merge(wm, &b);
    }
    res->sum_sq = total;
    res->max_sq = max_sq < 0 ? 0 : max_sq;
    res->max_index = max_index;
    res->n_behind = behind;
}

/* U^-1 = [1/is 0 cu; 0 1/is cv; 0 0 1], T = [ws I, -ws wc; 0 1]. */
void dltcal__denormalize(const dltcal__norm *nm, const double pn[12],
                         dltcal_projection *P)
{
    double q[3][4]; /* pn T */
    for (int r = 0; r < 3; r++) {
        const double *row = pn + 4 * r;
        for (int c = 0; c < 3; c++)
            q[r][c] = row[c] * nm->ws;
        q[r][3] = row[3] - nm->ws * (row[0] * nm->wc[0] + row[1] * nm->wc[1] +
                                     row[2] * nm->wc[2]);
    }
    const double inv_is = 1.0 / nm->is;
    for (int c = 0; c < 4; c++) {
        P->m[0][c] = q[0][c] * inv_is + nm->ic[0] * q[2][c];
        P->m[1][c] = q[1][c] * inv_is + nm->ic[1] * q[2][c];
        P->m[2][c] = q[2][c];
    }
}

/* U = [is 0 -is cu; 0 is -is cv; 0 0 1], T^-1 = [I/ws, wc; 0 1]. */
void dltcal__normalize_projection(const dltcal__norm *nm,
                                  const dltcal_projection *P, double pn[12])
{
    double q[3][4]; /* U P */
    for (int c = 0; c < 4; c++) {
        q[0][c] = nm->is * (P->m[0][c] - nm->ic[0] * P->m[2][c]);
        q[1][c] = nm->is * (P->m[1][c] - nm->ic[1] * P->m[2][c]);
        q[2][c] = P->m[2][c];
    }
    const double inv_ws = 1.0 / nm->ws;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            pn[4 * r + c] = q[r][c] * inv_ws;
        pn[4 * r + 3] = q[r][3] + q[r][0] * nm->wc[0] + q[r][1] * nm->wc[1] +
                        q[r][2] * nm->wc[2];
    }
}
