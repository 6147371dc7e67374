/* moments.c: the DLT's normal matrix from running sums (pass 2). */
#include "dlt.h"

/* Monomial index of h_i h_j, h = (X, Y, Z, 1). */
static const unsigned char mono_of[4][4] = {
    {4, 5, 6, 1}, {5, 7, 8, 2}, {6, 8, 9, 3}, {1, 2, 3, 0}};

void dltcal__moments_merge(dltcal__moments *acc, const dltcal__moments *part)
{
    for (int w = 0; w < 4; w++)
        for (int k = 0; k < 10; k++)
            acc->s[w][k] += part->s[w][k];
}

static void moments_zero(dltcal__moments *m)
{
    for (int w = 0; w < 4; w++)
        for (int k = 0; k < 10; k++)
            m->s[w][k] = 0;
}

void dltcal__moments_sum(size_t n, const dltcal_point3 *world,
                         const dltcal_point2 *image, const dltcal__norm *nm,
                         dltcal__moments *m)
{
    const double ws = nm->ws, is = nm->is;
    const double cx = nm->wc[0], cy = nm->wc[1], cz = nm->wc[2];
    const double cu = nm->ic[0], cv = nm->ic[1];
    moments_zero(m);
    /* Blocks bound the rounding error of the sums: each total receives
     * n / DLTCAL_BLOCK partial sums instead of n terms. */
    for (size_t start = 0; start < n; start += DLTCAL_BLOCK) {
        size_t end = n - start > DLTCAL_BLOCK ? start + DLTCAL_BLOCK : n;
        dltcal__moments b;
        moments_zero(&b);
        for (size_t i = start; i < end; i++)
            dltcal__moments_add(&b, ws * (world[i].x - cx),
                                ws * (world[i].y - cy), ws * (world[i].z - cz),
                                is * (image[i].u - cu), is * (image[i].v - cv),
                                1.0);
        dltcal__moments_merge(m, &b);
    }
}

/* The 4x4 moment matrix sum w h h^T for weight w. */
static void moment4(const dltcal__moments *m, int w, double M[4][4])
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            M[i][j] = m->s[w][mono_of[i][j]];
}

/* N = [M1 0 -Mu; 0 M1 -Mv; -Mu -Mv Mr] in 4x4 blocks. */
void dltcal__moments_matrix(const dltcal__moments *m, double N[144])
{
    double M[4][4][4];
    for (int w = 0; w < 4; w++)
        moment4(m, w, M[w]);
    for (int i = 0; i < 144; i++)
        N[i] = 0;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            N[(0 + i) * 12 + (0 + j)] = M[0][i][j];
            N[(4 + i) * 12 + (4 + j)] = M[0][i][j];
            N[(0 + i) * 12 + (8 + j)] = -M[1][i][j];
            N[(8 + i) * 12 + (0 + j)] = -M[1][i][j];
            N[(4 + i) * 12 + (8 + j)] = -M[2][i][j];
            N[(8 + i) * 12 + (4 + j)] = -M[2][i][j];
            N[(8 + i) * 12 + (8 + j)] = M[3][i][j];
        }
    }
}

void dltcal__moments_apply(const dltcal__moments *m, const double x[12],
                           double y[12])
{
    double M[4][4][4];
    for (int w = 0; w < 4; w++)
        moment4(m, w, M[w]);
    for (int i = 0; i < 4; i++) {
        double a = 0, b = 0, c = 0;
        for (int j = 0; j < 4; j++) {
            a += M[0][i][j] * x[j] - M[1][i][j] * x[8 + j];
            b += M[0][i][j] * x[4 + j] - M[2][i][j] * x[8 + j];
            c += -M[1][i][j] * x[j] - M[2][i][j] * x[4 + j] +
                 M[3][i][j] * x[8 + j];
        }
        y[i] = a;
        y[4 + i] = b;
        y[8 + i] = c;
    }
}
