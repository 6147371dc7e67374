/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_grid.c: a flat tag board's corners 0 as mrcal's chessboard
 * (records/grid.c): the grid of a full regular board found whatever the
 * layout's order, each point on its row-major cell, points off the grid
 * refused, and every board that is not one named. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "dltcal_workflow.h"
#include "testutil.h"

/* A layout of w x h tags at spacing s from (x0, y0), corners 0 only,
 * listed column-major (not the grid's order) into p[]. */
static dltcal_layout board(dltcal_layout_point *p, int w, int h, double s, double x0,
                           double y0)
{
    size_t n = 0;
    for (int c = 0; c < w; c++)
        for (int r = 0; r < h; r++, n++) {
            memset(&p[n], 0, sizeof p[n]);
            p[n].tag_id = (int)n;
            p[n].X.x = x0 + c * s;
            p[n].X.y = y0 + r * s;
            p[n].line = (long)n + 2;
        }
    dltcal_layout l = {n, p};
    return l;
}

START_TEST(test_full_grid)
{
    dltcal_layout_point p[64];
    dltcal_layout l = board(p, 7, 5, 0.03, -0.1, 0.2);
    dltcal_layout_grid g;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_layout_grid_find(&l, &g, &err), DLTCAL_OK);
    ck_assert_int_eq(g.w, 7);
    ck_assert_int_eq(g.h, 5);
    ck_assert(fabs(g.spacing - 0.03) <= 1e-15);
    ck_assert(fabs(g.x0 + 0.1) <= 1e-15 && fabs(g.y0 - 0.2) <= 1e-15);
    for (size_t i = 0; i < l.n; i++) {
        const long c = dltcal_layout_grid_cell(&g, &p[i].X);
        ck_assert_int_eq(c, (long)(i % 5) * 7 + (long)(i / 5)); /* row-major */
    }
    dltcal_point3 off = {-0.1 + 0.3 * 0.03, 0.2, 0}, out = {-0.1 + 7 * 0.03, 0.2, 0};
    ck_assert_int_eq(dltcal_layout_grid_cell(&g, &off), -1);
    ck_assert_int_eq(dltcal_layout_grid_cell(&g, &out), -1);
    dltcal_point3 near = {-0.1 + 2.05 * 0.03, 0.2 + 1.95 * 0.03, 0};
    ck_assert_int_eq(dltcal_layout_grid_cell(&g, &near), 2 * 7 + 2);
}
END_TEST

START_TEST(test_not_a_board)
{
    dltcal_layout_point p[64];
    dltcal_layout_grid g;
    dltcal_error err = {0};
    dltcal_layout l = board(p, 4, 4, 1, 0, 0);
    p[5].X.z = 0.5;
    ck_assert_int_eq(dltcal_layout_grid_find(&l, &g, &err), DLTCAL_EPARSE);
    ck_assert(strstr(err.message, "layout:7: z = 0.5: the board must be flat"));
    l = board(p, 4, 4, 1, 0, 0);
    l.n = 15; /* one grid point missing */
    ck_assert_int_eq(dltcal_layout_grid_find(&l, &g, &err), DLTCAL_EPARSE);
    ck_assert(strstr(err.message, "not a regular grid (15 tags, 4 x 4 positions)"));
    l = board(p, 4, 4, 1, 0, 0);
    p[3].X.y = 3.5; /* one row at another step */
    ck_assert_int_eq(dltcal_layout_grid_find(&l, &g, &err), DLTCAL_EPARSE);
    l = board(p, 3, 1, 1, 0, 0);
    ck_assert_int_eq(dltcal_layout_grid_find(&l, &g, &err), DLTCAL_EPARSE);
    ck_assert(strstr(err.message, "3 tags with a corner 0: a board needs 4 or more"));
    l = board(p, 4, 4, 1, 0, 0);
    for (size_t i = 0; i < l.n; i++)
        p[i].corner = i == 0 ? 0 : 1; /* corners 0 of one tag only */
    ck_assert_int_eq(dltcal_layout_grid_find(&l, &g, &err), DLTCAL_EPARSE);
    ck_assert_int_eq(dltcal_layout_grid_find(NULL, &g, &err), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_layout_grid_cell(NULL, &p[0].X), -1);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("grid");
    TCase *tc = tcase_create("grid");
    tcase_add_test(tc, test_full_grid);
    tcase_add_test(tc, test_not_a_board);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
