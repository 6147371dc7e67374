/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_summary.c: every column of the `dltcal calibrate` summary against
 * what the library reports for the same data through the C API
 * (dltcal_calibrate_lens, dltcal_calibrate_planar, dltcal_calibrate),
 * matched by the names of the summary's legend: a column printed under
 * another's heading (sigma_t under sigma_rx ...) fails, and so does a
 * column this test does not know. The legend is split here, not by the
 * library's vnlog reader. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

#define MAXV 6
#define MAXCOL 64

static char dir[256];

/* The camera that takes the pictures: LENSMODEL_OPENCV4. */
static const dltcal_lens TRUE_LENS = {
    DLTCAL_LENS_OPENCV4, {1000, 1005, 640, 480, -0.1, 0.02, 1e-4, -2e-4}};

/* A pose looking at centre c from distance d, turned by the rotation
 * vector r. */
static dltcal_pose look_at(const double r[3], const double c[3], double d)
{
    dltcal_pose p;
    dltcal_rodrigues_to_matrix(r, p.R);
    for (int i = 0; i < 3; i++)
        p.t[i] = -(p.R[i][0] * c[0] + p.R[i][1] * c[1] + p.R[i][2] * c[2]) + (i == 2 ? d : 0);
    return p;
}

/* A points file of nv images of the world points, 0.3 px of noise, and
 * point 3 + view of each image moved 25 px (an outlier). */
static void write_points(const char *path, int nv, size_t n, const dltcal_point3 *world,
                         const double c[3], double d)
{
    static const double rv[MAXV][3] = {{0.3, -0.2, 0.1},  {-0.25, 0.35, -0.05},
                                       {0.1, 0.4, 0.2},   {-0.35, -0.3, 0.15},
                                       {0.2, 0.25, -0.3}, {-0.1, -0.4, 0.05}};
    static dltcal_point2 q[512];
    tu_rng r;
    tu_seed(&r, 1600);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fprintf(f, "# image X Y Z u v\n");
    for (int j = 0; j < nv; j++) {
        const dltcal_pose pose = look_at(rv[j], c, d);
        ck_assert_int_eq(dltcal_project_world_lens(&TRUE_LENS, &pose, n, world, q), DLTCAL_OK);
        tu_add_noise(&r, 0.3, n, q);
        q[3 + j].u += 25;
        for (size_t i = 0; i < n; i++)
            fprintf(f, "view%d.png %.17g %.17g %.17g %.17g %.17g\n", j, world[i].x, world[i].y,
                    world[i].z, q[i].u, q[i].v);
    }
    fclose(f);
}

/* The 5 x 5 x 5 lattice (0.1 m) of a 3D target, or a flat 9 x 7 board
 * (0.05 m) on z = 0. Returns the number of points. */
static size_t make_target(int flat, dltcal_point3 *world, double c[3])
{
    size_t n = 0;
    if (flat) {
        for (int y = 0; y < 7; y++)
            for (int x = 0; x < 9; x++)
                world[n++] = (dltcal_point3){0.05 * x, 0.05 * y, 0};
        c[0] = 0.2, c[1] = 0.15, c[2] = 0;
    } else {
        for (int z = 0; z < 5; z++)
            for (int y = 0; y < 5; y++)
                for (int x = 0; x < 5; x++)
                    world[n++] = (dltcal_point3){0.1 * x, 0.1 * y, 0.1 * z};
        c[0] = c[1] = c[2] = 0.2;
    }
    return n;
}

/* What the library says of one image: the row the summary should print. */
typedef struct {
    const char *image, *method, *status;
    size_t n, outliers;
    dltcal_lens lens;
    double sigma[DLTCAL_NPARAMS];
    double sigma_r[3], sigma_t[3], rms_px, max_px;
    char rejected[256];
} expected_row;

/* The row of view v as lv, lens and the report's sigmas describe it. */
static void expect_lens(expected_row *e, const dltcal_view *v, const dltcal_lens_view *lv,
                        const dltcal_lens *lens, const double *sigma, const char *method)
{
    memset(e, 0, sizeof *e);
    e->image = v->name;
    e->method = method;
    e->status = dltcal_status_name(lv->status);
    e->n = v->n;
    e->outliers = v->n - lv->n_used;
    e->lens = *lens;
    memcpy(e->sigma, sigma, sizeof e->sigma);
    memcpy(e->sigma_r, lv->sigma_r, sizeof e->sigma_r);
    memcpy(e->sigma_t, lv->sigma_t, sizeof e->sigma_t);
    e->rms_px = lv->rms_px;
    e->max_px = lv->max_px;
    size_t len = 0;
    for (size_t i = 0; i < v->n; i++)
        if (lv->outlier[i])
            len += (size_t)snprintf(e->rejected + len, sizeof e->rejected - len, "%sline%ld",
                                    len ? "," : "", v->origin[i].line);
    if (!len)
        snprintf(e->rejected, sizeof e->rejected, "-");
}

/* The value the column called name should hold; *known = 0 for a name
 * this test does not know. */
static double expected_number(const expected_row *e, const char *name, int *known)
{
    static const char *const pose[6] = {"sigma_rx", "sigma_ry", "sigma_rz",
                                        "sigma_tx", "sigma_ty", "sigma_tz"};
    *known = 1;
    if (!strcmp(name, "n"))
        return (double)e->n;
    if (!strcmp(name, "outliers"))
        return (double)e->outliers;
    if (!strcmp(name, "rms_px"))
        return e->rms_px;
    if (!strcmp(name, "max_px"))
        return e->max_px;
    for (int k = 0; k < 6; k++)
        if (!strcmp(name, pose[k]))
            return k < 3 ? e->sigma_r[k] : e->sigma_t[k - 3];
    int p = dltcal_param_from_name(name);
    if (p >= 0)
        return e->lens.p[p];
    if (!strncmp(name, "sigma_", 6) && (p = dltcal_param_from_name(name + 6)) >= 0)
        return e->sigma[p];
    *known = 0;
    return NAN;
}

/* Split line at white space into at most max fields; returns how many. */
static int split(char *line, char **field, int max)
{
    int n = 0;
    for (char *t = strtok(line, " \t\n"); t && n < max; t = strtok(NULL, " \t\n"))
        field[n++] = t;
    return n;
}

/* One summary row (fields f, legend names) against e, column by column. */
static void compare_row(char **name, char **f, int ncol, const expected_row *e, int *seen)
{
    for (int c = 0; c < ncol; c++) {
        const char *text = !strcmp(name[c], "image")      ? e->image
                           : !strcmp(name[c], "rejected") ? e->rejected
                           : !strcmp(name[c], "method")   ? e->method
                           : !strcmp(name[c], "status")   ? e->status
                                                          : NULL;
        if (text) {
            ck_assert_msg(!strcmp(f[c], text), "%s: column %s is '%s', the library says '%s'",
                          e->image, name[c], f[c], text);
            continue;
        }
        int known;
        const double want = expected_number(e, name[c], &known);
        ck_assert_msg(known, "column %s: not checked here (add it to check_summary.c)", name[c]);
        if (!isfinite(want)) {
            ck_assert_msg(!strcmp(f[c], "-"), "%s: column %s is %s, the library has no value",
                          e->image, name[c], f[c]);
            continue;
        }
        char *end;
        const double got = strtod(f[c], &end);
        ck_assert_msg(*end == 0 && fabs(got - want) <= 1e-9 * fabs(want),
                      "%s: column %s is %s, the library says %.17g", e->image, name[c], f[c],
                      want);
        (*seen)++;
    }
}

/* The summary at path: its legend, then one row per expected row, in order. */
static void compare_summary(const char *path, const expected_row *e, size_t nrows)
{
    static char legend[4096], line[4096];
    char *name[MAXCOL], *f[MAXCOL];
    FILE *fp = fopen(path, "r");
    ck_assert_ptr_nonnull(fp);
    ck_assert_ptr_nonnull(fgets(legend, sizeof legend, fp));
    ck_assert_msg(legend[0] == '#' && legend[1] == ' ', "%s: no legend first", path);
    const int ncol = split(legend + 2, name, MAXCOL);
    size_t rows = 0;
    int seen = 0;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == '#')
            continue;
        ck_assert_msg(rows < nrows, "%s: more rows than images", path);
        ck_assert_int_eq(split(line, f, MAXCOL), ncol);
        compare_row(name, f, ncol, &e[rows], &seen);
        rows++;
    }
    fclose(fp);
    ck_assert_msg(rows == nrows, "%s: %zu rows for %zu images", path, rows, nrows);
    printf("  %s: %d columns, %d numbers, each as the library reports it\n", path, ncol, seen);
}

static void remove_dir(void)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
}

/* Whether the legend of the summary at path has a column called name. */
static int has_column(const char *path, const char *name)
{
    static char legend[4096];
    char *f[MAXCOL];
    FILE *fp = fopen(path, "r");
    ck_assert_ptr_nonnull(fp);
    ck_assert_ptr_nonnull(fgets(legend, sizeof legend, fp));
    fclose(fp);
    const int n = split(legend + 1, f, MAXCOL);
    for (int c = 0; c < n; c++)
        if (!strcmp(f[c], name))
            return 1;
    return 0;
}

/* Every quantity the library reports has its column. */
static void check_legend_complete(const char *path, dltcal_lensmodel model)
{
    static const char *const fixed[] = {"image", "n", "outliers", "rms_px", "max_px",
                                        "skew", "sigma_skew", "rejected", "method", "status",
                                        "sigma_rx", "sigma_ry", "sigma_rz", "sigma_tx",
                                        "sigma_ty", "sigma_tz"};
    for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
        ck_assert_msg(has_column(path, fixed[k]), "%s: no column %s", path, fixed[k]);
    for (int p = 0; p < dltcal_lensmodel_nparams(model); p++) {
        char sigma[32];
        snprintf(sigma, sizeof sigma, "sigma_%s", dltcal_param_name(p));
        ck_assert_msg(has_column(path, dltcal_param_name(p)) && has_column(path, sigma),
                      "%s: no column %s or %s", path, dltcal_param_name(p), sigma);
    }
}

/* The data set (nv images of the lattice or of the flat board) as a points
 * file, the command's summary of it (args after --points), and the views
 * as the library reads them. */
static void prepare(int flat, int nv, const char *args, dltcal_views *views)
{
    static dltcal_point3 world[512];
    double c[3];
    snprintf(dir, sizeof dir, "/tmp/dltcal-summary-XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(dir));
    const size_t n = make_target(flat, world, c);
    char path[512], cmd[4096];
    snprintf(path, sizeof path, "%s/points.vnl", dir);
    write_points(path, nv, n, world, c, flat ? 0.8 : 1.2);
    snprintf(cmd, sizeof cmd, "%s calibrate --points %s %s > %s/summary.vnl 2> %s/err.txt",
             DLTCAL_BIN, path, args, dir, dir);
    ck_assert_msg(system(cmd) == 0, "failed: %s", cmd);
    dltcal_error err = {0};
    ck_assert_msg(dltcal_points_read(path, views, &err) == DLTCAL_OK, "%s", err.message);
    ck_assert_uint_eq(views->nviews, (size_t)nv);
}

/* The library's options as dltcal calibrate sets them by default. */
static dltcal_lens_options cli_defaults(dltcal_lensmodel model)
{
    dltcal_lens_options opt = {0};
    opt.lensmodel = model;
    opt.reject_outliers = 1;
    opt.ransac_px = 8;
    opt.k_sigma = 5;
    opt.seed = 0;
    return opt;
}

static void fill_views(const dltcal_views *views, dltcal_lens_view *lv)
{
    static unsigned char mask[MAXV][512];
    for (size_t j = 0; j < views->nviews; j++) {
        memset(&lv[j], 0, sizeof lv[j]);
        lv[j].n = views->views[j].n;
        lv[j].world = views->views[j].world;
        lv[j].image = views->views[j].image;
        lv[j].weight = views->views[j].weight;
        lv[j].outlier = mask[j];
    }
}

static const char *summary_path(void)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/summary.vnl", dir);
    return path;
}

/* One camera per image (the default), LENSMODEL_OPENCV4, outliers cut:
 * dltcal_calibrate_lens on each image. */
START_TEST(test_per_image)
{
    dltcal_views views;
    prepare(0, 3, "--lensmodel LENSMODEL_OPENCV4", &views);
    dltcal_lens_view lv[MAXV];
    fill_views(&views, lv);
    const dltcal_lens_options opt = cli_defaults(DLTCAL_LENS_OPENCV4);
    expected_row e[MAXV];
    for (size_t j = 0; j < views.nviews; j++) {
        dltcal_lens lens;
        dltcal_lens_report rep;
        ck_assert_int_eq(dltcal_calibrate_lens(1, &lv[j], &opt, &lens, &rep), DLTCAL_OK);
        ck_assert_uint_eq(lv[j].n_used, lv[j].n - 1); /* the moved point */
        expect_lens(&e[j], &views.views[j], &lv[j], &lens, rep.sigma, "dlt");
    }
    compare_summary(summary_path(), e, views.nviews);
    check_legend_complete(summary_path(), DLTCAL_LENS_OPENCV4);
    dltcal_views_free(&views);
    remove_dir();
}
END_TEST

/* --shared-intrinsics: dltcal_calibrate_lens on all images at once. */
START_TEST(test_shared)
{
    dltcal_views views;
    prepare(0, 4, "--lensmodel LENSMODEL_OPENCV5 --shared-intrinsics", &views);
    dltcal_lens_view lv[MAXV];
    fill_views(&views, lv);
    dltcal_lens_options opt = cli_defaults(DLTCAL_LENS_OPENCV5);
    opt.skip_bad_views = 1;
    dltcal_lens lens;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_lens(views.nviews, lv, &opt, &lens, &rep), DLTCAL_OK);
    expected_row e[MAXV];
    for (size_t j = 0; j < views.nviews; j++)
        expect_lens(&e[j], &views.views[j], &lv[j], &lens, rep.sigma, "dlt");
    compare_summary(summary_path(), e, views.nviews);
    check_legend_complete(summary_path(), DLTCAL_LENS_OPENCV5);
    dltcal_views_free(&views);
    remove_dir();
}
END_TEST

/* A flat board in 5 images: dltcal_calibrate_planar. */
START_TEST(test_planar)
{
    dltcal_views views;
    prepare(1, 5, "--lensmodel LENSMODEL_OPENCV4", &views);
    dltcal_lens_view lv[MAXV];
    fill_views(&views, lv);
    dltcal_lens_options opt = cli_defaults(DLTCAL_LENS_OPENCV4);
    opt.skip_bad_views = 1;
    dltcal_lens lens;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_planar(views.nviews, lv, &opt, &lens, &rep), DLTCAL_OK);
    expected_row e[MAXV];
    for (size_t j = 0; j < views.nviews; j++)
        expect_lens(&e[j], &views.views[j], &lv[j], &lens, rep.sigma, "planar");
    compare_summary(summary_path(), e, views.nviews);
    check_legend_complete(summary_path(), DLTCAL_LENS_OPENCV4);
    dltcal_views_free(&views);
    remove_dir();
}
END_TEST

/* --no-refine --skew: each image's DLT as dltcal_calibrate gives it; no
 * pose sigmas ('-'). */
START_TEST(test_no_refine)
{
    dltcal_views views;
    prepare(0, 2, "--no-refine --skew", &views);
    dltcal_options opt = {0};
    opt.no_refine = 1;
    opt.free_skew = 1;
    expected_row e[MAXV];
    for (size_t j = 0; j < views.nviews; j++) {
        const dltcal_view *v = &views.views[j];
        dltcal_camera cam;
        dltcal_report rep;
        ck_assert_int_eq(dltcal_calibrate(v->n, v->world, v->image, &opt, &cam, &rep),
                         DLTCAL_OK);
        expected_row *r = &e[j];
        memset(r, 0, sizeof *r);
        r->image = v->name;
        r->method = "dlt";
        r->status = dltcal_status_name(DLTCAL_OK);
        r->n = v->n;
        r->lens.p[DLTCAL_PARAM_FX] = cam.fx;
        r->lens.p[DLTCAL_PARAM_FY] = cam.fy;
        r->lens.p[DLTCAL_PARAM_CX] = cam.cx;
        r->lens.p[DLTCAL_PARAM_CY] = cam.cy;
        r->lens.p[DLTCAL_PARAM_SKEW] = cam.skew;
        r->sigma[DLTCAL_PARAM_FX] = rep.sigma_fx;
        r->sigma[DLTCAL_PARAM_FY] = rep.sigma_fy;
        r->sigma[DLTCAL_PARAM_CX] = rep.sigma_cx;
        r->sigma[DLTCAL_PARAM_CY] = rep.sigma_cy;
        r->sigma[DLTCAL_PARAM_SKEW] = rep.sigma_skew;
        for (int k = 0; k < 3; k++)
            r->sigma_r[k] = r->sigma_t[k] = NAN;
        r->rms_px = rep.rms_px;
        r->max_px = rep.max_px;
        snprintf(r->rejected, sizeof r->rejected, "-");
    }
    compare_summary(summary_path(), e, views.nviews);
    check_legend_complete(summary_path(), DLTCAL_LENS_PINHOLE);
    dltcal_views_free(&views);
    remove_dir();
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("summary");
    TCase *tc = tcase_create("columns");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_per_image);
    tcase_add_test(tc, test_shared);
    tcase_add_test(tc, test_planar);
    tcase_add_test(tc, test_no_refine);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
