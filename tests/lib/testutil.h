/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* testutil.h: what the test suites share: a seeded generator, random
 * cameras and scenes, projection through mrcal, and camera comparisons. */
#ifndef DLTCAL_TESTUTIL_H
#define DLTCAL_TESTUTIL_H

#include <stddef.h>
#include <stdint.h>
#include "dltcal.h"

/* Every suite's dltcal_estimate is tu_estimate: the call as made, and
 * besides it the same points without a report (the 4x4 reduction and its
 * verdict, reduced.c) and by the 12x12 path alone (the reference,
 * dltcal__estimate_reference). It fails the test unless all three give
 * the same status and, on success, the same P to 1e-12 of its largest
 * entry; *P and *report are those of the call as made. tu_reduction_worst
 * gives the number of comparisons and the worst difference seen so far in
 * this process. */
int tu_estimate(size_t n, const dltcal_point3 *world,
                const dltcal_point2 *image, dltcal_projection *P,
                dltcal_report *report);
double tu_reduction_worst(size_t *compared);
#ifndef TU_REAL_ESTIMATE
#define dltcal_estimate tu_estimate
#endif

/* xoshiro256** seeded through splitmix64: the same stream on every host. */
typedef struct { uint64_t s[4]; } tu_rng;
void   tu_seed(tu_rng *r, uint64_t seed);
double tu_uniform(tu_rng *r, double lo, double hi);
double tu_normal(tu_rng *r);          /* standard normal */
size_t tu_index(tu_rng *r, size_t n); /* uniform in [0, n) */

/* A rotation uniform over SO(3). */
void tu_random_rotation(tu_rng *r, double R[3][3]);

/* A random camera as test 1 of the core issue draws them: fx 300..3000,
 * aspect 0.9..1.1, principal point anywhere in a 640..4000 px image.
 * skew != 0 only when with_skew. *w, *h (may be NULL) get the image size. */
void tu_random_camera(tu_rng *r, int with_skew, dltcal_camera *cam,
                      double *w, double *h);

/* n world points in front of cam, inside its w x h image, at depths
 * spread over [d, 3d] for a random d, and not coplanar. */
void tu_points_in_view(tu_rng *r, const dltcal_camera *cam, double w,
                       double h, size_t n, dltcal_point3 *world);

/* Pixels of the world points through mrcal_project (LENSMODEL_PINHOLE);
 * a skewed K is applied by shearing the camera-frame point. */
void tu_project_mrcal(const dltcal_camera *cam, size_t n,
                      const dltcal_point3 *world, dltcal_point2 *image);

/* Add N(0, sigma^2) to both coordinates of each pixel. */
void tu_add_noise(tu_rng *r, double sigma, size_t n, dltcal_point2 *image);

/* The scene most DLT tests take: a random camera with skew
 * (tu_random_camera), n points in its view (tu_points_in_view), their
 * pixels through mrcal (tu_project_mrcal) with N(0, sigma^2) noise. */
void tu_noisy_view(tu_rng *r, double sigma, size_t n, dltcal_camera *cam,
                   dltcal_point3 *world, dltcal_point2 *image);

/* Move q by a distance drawn from [lo, hi) px, in a direction drawn
 * uniformly (the direction first). */
void tu_displace(tu_rng *r, double lo, double hi, dltcal_point2 *q);

/* Outliers: round(fraction n) distinct pixels of image[n], drawn at
 * random, each moved by tu_displace(r, lo, hi); planted[i] (out) is 1 for
 * the pixels moved, 0 for the others. */
void tu_plant_outliers(tu_rng *r, double fraction, double lo, double hi,
                       size_t n, dltcal_point2 *image, unsigned char *planted);

/* |a - b| / |b|, and |R_a^T R_b - I| (Frobenius) of two cameras' R. */
double tu_rel(double a, double b);
double tu_rot_err(const dltcal_camera *a, const dltcal_camera *b);
double tu_vec_rel(const double a[3], const double b[3]);

/* Largest relative difference of fx fy cx cy (and skew relative to fx),
 * t relative to |t|, and R as tu_rot_err: one number for "same camera". */
double tu_camera_err(const dltcal_camera *a, const dltcal_camera *b);

/* --- rigs: synthetic multi-camera rigs, projected through mrcal ---------- */

/* What a synthetic rig observes. */
typedef enum {
    TU_RIG_POINTS, /* 3D points in a 2 m cube, cameras around it */
    TU_RIG_WAND,   /* a wand (TU_RIG_WAND_LENGTH) at each instant, plus
                    * background points; cameras around */
    TU_RIG_BOARDS  /* a flat 10 x 8 board (TU_RIG_BOARD_PITCH) at each
                    * instant; cameras side by side in front of it */
} tu_rig_kind;

#define TU_RIG_WAND_LENGTH 0.8
#define TU_RIG_BOARD_PITCH 0.08

typedef struct {
    tu_rig_kind kind;
    size_t ncams;
    size_t nbodies;     /* points, wand instants or board instants */
    size_t npoints;     /* TU_RIG_WAND: background points after the wands */
    dltcal_lensmodel model;
    int skew;           /* nonzero: every camera has a skew of a few px */
    double scene;       /* the half side (m) of the cube of the points
                         * (0: 1) and of the wand's centres (0: 0.6);
                         * beyond 1.5 m cameras see parts of it */
} tu_rig_spec;

/* A rig drawn at random, its observations the pixels through
 * mrcal_project (the skew added as the shear of the camera point, as
 * tu_project_mrcal): rig.cams and rig.bodies hold the truth (fix_pose and
 * free 0), rig.obs the noise-free pixels (exact[] too), grouped by body,
 * every mark that projects inside the 1280 x 960 image. Everything is
 * allocated; tu_rig_free releases it. */
typedef struct {
    dltcal_rig rig;
    dltcal_rig_camera_state *truth; /* [ncams] */
    dltcal_rig_body *truth_bodies;  /* [nbodies] */
    dltcal_rig_obs *obs;            /* rig.obs, writable */
    dltcal_point2 *exact;           /* [nobs] */
    dltcal_point3 *board;           /* [nboard] */
    unsigned char *outlier;         /* [nobs], rig.outlier */
    size_t ncams, nbodies, nobs;    /* as made (a test may change rig's) */
} tu_rig;

void tu_rig_make(tu_rng *r, const tu_rig_spec *spec, tu_rig *t);

/* The observations set back to exact[] plus N(0, sigma^2) per coordinate. */
void tu_rig_noise(tu_rng *r, tu_rig *t, double sigma);

/* rig.cams and rig.bodies set back to the truth (fix_pose, free kept). */
void tu_rig_reset(tu_rig *t);

void tu_rig_free(tu_rig *t);

/* Keep only the observations keep(ctx, body, observation) says yes to
 * (the arrays compacted, the bodies' ranges moved). */
void tu_rig_keep(tu_rig *t, int (*keep)(void *ctx, size_t body, const dltcal_rig_obs *o),
                 void *ctx);

/* Keep only the first `left` observations of camera `camera` (the
 * others' all): a camera that sees too few marks. */
void tu_rig_keep_first(tu_rig *t, unsigned camera, size_t left);

/* Every observation's pixel made again from the truth (after a test moved
 * the truth's bodies); noise-free. */
void tu_rig_reproject(tu_rig *t);

/* The pixel of world point X through camera c by mrcal_project. Returns 0
 * when the point is behind the camera. */
int tu_rig_project(const dltcal_rig_camera_state *c, const double X[3],
                   dltcal_point2 *q);

/* R of a rotation vector (Rodrigues' formula with libm). */
void tu_rotvec_matrix(const double r[3], double R[3][3]);

/* The data directory (../shared/data): the environment's DLTCAL_DATA if
 * set, else the one compiled in (-DDLTCAL_DATA). NULL if it does not exist.
 * Suites that need it call tu_need before adding their tests. */
const char *tu_data_dir(void);

/* "<data directory>/<rel>", in one of 8 static buffers reused in turn; the
 * data directory as tu_data_dir names it, whether or not it exists. */
const char *tu_data(const char *rel);

/* Whether path exists (a file, a directory or a program). If not, prints
 * "SKIP <suite>: <path> not found (<what>)", counts one skipped check, and
 * returns 0; with DLTCAL_REQUIRE_DATA=1 in the environment it prints FAIL
 * instead and exits with EXIT_FAILURE. Call it while building the suite, so
 * that a skipped test is not run and is not counted as passed. */
int tu_need(const char *path, const char *what);

/* Adds test tf to tc when tu_need(path, what) says so. */
#define tu_add_test_if(tc, tf, path, what)                                   \
    do {                                                                     \
        if (tu_need(path, what))                                             \
            tcase_add_test(tc, tf);                                          \
    } while (0)

/* The Monte Carlo suites under the sanitizers: DLTCAL_TEST_LIGHT=1 (make
 * check sets it when SANITIZE is not 0, where every draw costs 3 to 5
 * times as much) runs a quarter of the draws, and the bands widen by the
 * factor the standard error grows, 2, so that a light run fails no more
 * often by chance than a full one. The sanitizers look for memory and
 * arithmetic faults, which a quarter of the draws reaches as well; the
 * statistical claims are held by the unsanitized passes, at full
 * strength. tu_draws(n): the draws to make; tu_band(b): the band. */
int tu_light(void);
int tu_draws(int n);
double tu_band(double b);

/* A test left out for another reason than missing data (why: what is not
 * run and why): prints "SKIP <suite>: <why>" and counts one skipped check,
 * whatever DLTCAL_REQUIRE_DATA says. */
void tu_skip(const char *why);

/* Read a whitespace-separated table of numbers with ncol columns, skipping
 * lines that start with '#'. Returns the number of rows (at most max). */
size_t tu_read_table(const char *path, size_t ncol, double *out, size_t max);

/* --- mrcal's optimization_inputs, read back -------------------------------- */

/* Decode base85 text s (Python's b85encode alphabet, the last group cut)
 * into out (at least strlen(s) bytes); returns the bytes written. */
size_t tu_b85decode(const char *s, unsigned char *out);

/* The data of the entry called name of a stored zip[n] (*len its size),
 * or NULL. */
const unsigned char *tu_zip_entry(const unsigned char *zip, size_t n, const char *name,
                                  size_t *len);

/* Run a suite (check's fork mode) and return the exit status for main.
 * With DLTCAL_CHECK_COUNTS naming a file, appends "run N skip 0 <suite>"
 * to it (N: Check's count of tests run); tu_need and tu_skip append
 * "run 0 skip 1 <suite> ..." lines, and make check sums them. */
struct Suite;
int tu_run(struct Suite *s);

#endif
