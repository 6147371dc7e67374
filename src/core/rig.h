/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig.h: what the rig's start and refinement share: the workspace and its
 * layout, each camera's state in it, a body's geometry (its marks' world
 * points and their derivatives), the checks of a rig, the passes of the
 * refinement. Internal header; never installed.
 *
 * The refinement's unknowns, per camera whose pose is free: a rotation
 * increment w (R <- Rot(w) R, left-multiplied: in the camera's axes) and
 * the centre C (x_cam = R (X - C)); per camera, its free intrinsics; per
 * body, a point's X (3), a wand's centre and two angles of its direction
 * (5), a board's rotation increment (in the world's axes) and translation
 * (6). Cameras' unknowns form the reduced system, each camera a block in
 * the order [free intrinsics, w, C]. */
#ifndef DLTCAL_RIG_H
#define DLTCAL_RIG_H

#include "dltcal.h"

#define DLTCAL__RIG_NB 6                    /* most unknowns of a body */
#define DLTCAL__RIG_NC (DLTCAL_NPARAMS + 6) /* most unknowns of a camera */
/* The workspace: doubles per camera (its state), per observation (a
 * body's trial state at its first observation; the start's rays and
 * marks), and the alignment slack, in bytes. */
#define DLTCAL__RIG_CAM_DOUBLES 256
#define DLTCAL__RIG_OBS_DOUBLES 10
#define DLTCAL__RIG_ALIGN 64

/* The cameras a body's mask holds. */
#if DLTCAL_RIG_MAX_CAMERAS > 64
#error "DLTCAL_RIG_MAX_CAMERAS is at most 64"
#endif
typedef unsigned long long dltcal__rig_mask;

/* A camera while the rig is refined (in the workspace). */
typedef struct {
    double R[3][3], C[3], p[DLTCAL_NPARAMS];    /* the state */
    double Rt[3][3], Ct[3], pt[DLTCAL_NPARAMS]; /* the state tried */
    double basis[3][3];  /* C moves by basis[.][0..ncentre) times its unknowns */
    double W[DLTCAL__RIG_NB][DLTCAL__RIG_NC]; /* the body at hand's block of
                          * J^T J, transposed (body x camera unknowns),
                          * then L^-1 W' */
    double cost;         /* statistics of the last residual pass: weighted */
    size_t n_used, n_behind;
    size_t n_judged, n_cut_behind; /* the last cut's: observations judged,
                          * and those cut for being behind the camera */
    size_t off;          /* its first row in the reduced system */
    size_t stamp;        /* 1 + the body whose block W holds */
    int np;              /* its lens model's intrinsics */
    int nfi, fi[DLTCAL_NPARAMS]; /* its free intrinsics, by index */
    int posed;           /* 1: the pose is free */
    int ncentre;         /* unknowns of C: 3, or 2 for the camera that holds
                          * the scale */
    int nc;              /* its unknowns: nfi + (posed ? 3 + ncentre : 0) */
} dltcal__rig_cam;

/* A body's geometry at a state. */
typedef struct {
    int kind, nb;        /* dltcal_rig_body_kind, its unknowns */
    double x[6];         /* as dltcal_rig_body.x (a wand's direction unit) */
    double R[3][3];      /* a board's rotation */
    double e[2][3];      /* a wand: the directions its two angles move d */
    double half;         /* a wand: half its length */
} dltcal__rig_geom;

/* The refinement's working state: pointers into the caller's workspace. */
typedef struct {
    dltcal_rig *rig;
    dltcal__rig_cam *cam;    /* [ncams] */
    size_t nfree;            /* rows of the reduced system */
    double *S;               /* [nfree * nfree], row-major: the reduced
                              * system (its lower triangle), then its factor */
    double *g, *d, *b, *h;   /* [nfree] each: the cameras' part of J^T r, the
                              * diagonal of their block of J^T J, the right
                              * side of the reduced system, the step */
    double *obs;             /* [nobs * DLTCAL__RIG_OBS_DOUBLES] */
    size_t nobs_cap;         /* observations the workspace was laid out for */
    double mu;               /* the damping of the pass at hand */
    int notflat;             /* a pass's verdict: some gradient is not zero to
                              * working precision */
    double cost;             /* the cost the flatness is judged against */
} dltcal__rig_ws;

/* --- rig_common.c -------------------------------------------------------- */

/* The workspace split for ncams cameras, nfree rows and nobs observations.
 * Returns DLTCAL_OK, or DLTCAL_EINVAL (NULL, too small). */
int dltcal__rig_layout(void *work, size_t work_size, size_t ncams,
                       size_t nfree, size_t nobs, dltcal__rig_ws *ws);

/* The checks both calls make: pointers, counts, indices, kinds, marks,
 * lens models, the bodies' ranges in order; then every pixel and weight
 * and every camera's intrinsics finite. report->bad_camera / bad_body name
 * the culprit. Returns DLTCAL_OK, DLTCAL_EINVAL or DLTCAL_ENONFINITE. */
int dltcal__rig_check(const dltcal_rig *rig, dltcal_rig_report *report);


/* The options with their defaults into o (opt NULL: all defaults).
 * Returns 0, or -1 when they are invalid. */
int dltcal__rig_options(const dltcal_rig_options *opt, const dltcal_rig *rig,
                        dltcal_rig_options *o /* out */);

/* The rows of the reduced camera system at most: 6 per free pose and each
 * camera's free intrinsics (those its lens model has, and the skew). */
size_t dltcal__rig_nfree(const dltcal_rig *rig);

/* 1 if observation i takes part: not an outlier, weight above 0. */
int dltcal__rig_obs_used(const dltcal_rig *rig, size_t i);

/* The weight of observation i (1 without weights). */
double dltcal__rig_weight(const dltcal_rig *rig, size_t i);

/* The unknowns of a body of kind k: 3, 5 or 6. */
int dltcal__rig_body_unknowns(int kind);

/* The geometry of a body of kind kind at state x (wand_length its length
 * for a wand). Returns 0, or -1 if the state is not finite (or a wand's
 * direction is 0). */
int dltcal__rig_geom_of(int kind, const double x[6], double wand_length,
                        dltcal__rig_geom *g);

/* Two unit vectors orthogonal to the unit vector d and to each other: d
 * crossed with the axis d is least along, then d x e[0]. */
void dltcal__rig_tangents(const double d[3], double e[2][3]);

/* The world point X of mark m of the body of geometry g (board: the rig's
 * board points), and with dX (may be NULL) dX/d(unknowns), 3 x nb. */
void dltcal__rig_mark(const dltcal__rig_geom *g, unsigned m,
                      const dltcal_point3 *board, double X[3],
                      double dX[3][DLTCAL__RIG_NB]);

/* The state x' (out) of a body of geometry g moved by its unknowns' step
 * dx[nb]. */
void dltcal__rig_body_move(const dltcal__rig_geom *g, const double *dx,
                           double x[6]);

/* --- rig_schur.c --------------------------------------------------------- */

/* The reduced camera system at the current state, damped by ws->mu: S's
 * lower triangle, b, g, d, and ws->notflat. Returns 0, or -1 when a body's
 * block is not positive definite at this damping. */
int dltcal__rig_reduce(dltcal__rig_ws *ws);

/* The trial state of the step h (ws->h, the cameras', whose trial states
 * the caller has set): each body's (in ws->obs at its first observation); the
 * trial cost and the observations behind their cameras (out), the decrease
 * the linear model predicts (out). Returns 0, or -1 (a body's block not
 * positive definite). */
int dltcal__rig_trial(dltcal__rig_ws *ws, double *cost, size_t *behind,
                      double *pred);

/* The cost (weighted squared errors, px^2) of the current state and the
 * observations behind their cameras; each camera's statistics into its
 * cost, n_used, n_behind. */
double dltcal__rig_cost(dltcal__rig_ws *ws, size_t *behind);

/* Mark as outliers the observations of the bodies taking part whose error
 * is above limit (or that are behind their camera), clear the others.
 * Returns how many marks changed. */
size_t dltcal__rig_classify(dltcal__rig_ws *ws, double limit);

/* The same with each camera's own limit (limit[ncams]). */
size_t dltcal__rig_classify_each(dltcal__rig_ws *ws, const double *limit);

/* Each observation's squared error (px^2) at the current state into
 * err2[i * stride]: NaN where it has none (weight 0, a body not taking
 * part, behind its camera). */
void dltcal__rig_errors(dltcal__rig_ws *ws, double *err2, size_t stride);

/* --- rig_sigma.c --------------------------------------------------------- */

/* Each camera's sigmas (sigma, sigma_rot, sigma_centre) at the current
 * state for the noise variance var (px^2 per coordinate): the diagonal
 * blocks of the inverse of the undamped reduced system. Infinite where it
 * is singular. */
void dltcal__rig_sigmas(dltcal__rig_ws *ws, double var);

/* --- the start: rig_start.c (points, wands), rig_board.c (boards),
 * rig_graph.c (the camera graph) ---------------------------------------- */

#define DLTCAL__RIG_MIN_SHARED 8 /* marks a pair needs (the essential matrix) */
#define DLTCAL__RIG_MIN_RESECT 6 /* triangulated marks a resection needs */
#define DLTCAL__RIG_MIN_VIEW 4   /* marks of a board a view needs */

/* How two cameras a < b are related. */
typedef struct {
    double R[3][3], t[3]; /* x_b = R x_a + t: camera b's frame from camera
                           * a's (|t| = 1 from an essential matrix) */
    double weight;        /* how well the pair is determined; 0: not */
    size_t shared;        /* marks (points, wands) or instants (boards) the
                           * two see */
    size_t wand;          /* of those marks, wand ends */
    int status;           /* DLTCAL_OK when R, t hold; else why not */
} dltcal__rig_pair;

/* The weights the spanning tree can take (check_rig_start measures them):
 * the shared marks; their number times the median angle between the two
 * rays (the parallax); the essential system's s8 / s1 (how far the
 * solution stands from the next one). */
enum {
    DLTCAL__RIG_WEIGHT_SHARED,
    DLTCAL__RIG_WEIGHT_PARALLAX,
    DLTCAL__RIG_WEIGHT_SPECTRUM
};

/* The start's working state (its arrays in the workspace). */
typedef struct {
    dltcal_rig *rig;
    dltcal_rig_report *rep;
    dltcal__rig_pair *pair;  /* [ncams (ncams - 1) / 2] */
    dltcal_point2 *ray;      /* [nobs]: each observation's undistorted ray
                              * (NaN where there is none) */
    dltcal_point3 *mark;     /* [nobs]: mark m of body b at b.first + m
                              * (NaN while not triangulated) */
    double *scratch;         /* [5 nobs] */
    int weight_kind;         /* DLTCAL__RIG_WEIGHT_* */
    size_t ref;              /* the camera whose frame is the world's */
    const dltcal_pose *given; /* [ncams]: the poses as the caller gave them
                              * (the held ones are kept); given[ref] is the
                              * reference camera's pose in the end */
    unsigned char placed[DLTCAL_RIG_MAX_CAMERAS];
    unsigned char parent[DLTCAL_RIG_MAX_CAMERAS]; /* in the tree; itself
                              * for the first camera placed */
} dltcal__rig_start;

/* The pair a < b of n cameras' index in the pair table. */
size_t dltcal__rig_pair_index(size_t n, size_t a, size_t b);

/* The pair of cameras a and b (either order). */
dltcal__rig_pair *dltcal__rig_pair_of(const dltcal__rig_start *s, size_t a,
                                      size_t b);

/* The groups of cameras: those joined by pairs sharing at least `least`
 * (and whatever joins the caller adds through join, which may be NULL:
 * it returns 1 when camera c joins the group of mask members). Each
 * camera's component is set (0 for camera 0's group, then by the lowest
 * camera of each). Returns the number of groups. */
int dltcal__rig_components(dltcal__rig_start *s, size_t least,
                           int (*join)(const dltcal__rig_start *s, size_t c,
                                       dltcal__rig_mask members));

/* The pair with the heaviest relation (ties: the first in the table);
 * 0 if no pair is related. */
int dltcal__rig_best_pair(const dltcal__rig_start *s, size_t *a, size_t *b);

/* The heaviest relation from a placed camera p to an unplaced c (ties: the
 * lowest c, then p). Returns 0 if there is none. */
int dltcal__rig_next_edge(const dltcal__rig_start *s, size_t *c, size_t *p);

/* Camera a placed first: at the origin, looking down +z (the tree's
 * root, its own parent). */
void dltcal__rig_place_first(dltcal__rig_start *s, size_t a);

/* Camera c's pose from placed camera p's and their pair's relation, its
 * translation times scale. */
void dltcal__rig_pose_along(const dltcal__rig_start *s, size_t p, size_t c,
                            double scale);

/* The rig moved so that camera s->ref has the pose s->given[s->ref], its
 * scale times scale: every camera, every board body taking part and, with
 * marks, every mark of s->mark. */
void dltcal__rig_to_frame(dltcal__rig_start *s, double scale, int marks);

/* The board path of the start (rig_board.c): the cameras posed through
 * the boards' views, every board posed. Returns DLTCAL_OK or the failure
 * (report filled). */
int dltcal__rig_start_boards(dltcal__rig_start *s);

/* The start with the pair weight weight_kind (dltcal_rig_start is
 * DLTCAL__RIG_WEIGHT_... of rig_start.c); for the tests that measure them. */
int dltcal__rig_start_weighted(dltcal_rig *rig, void *work, size_t work_size,
                               dltcal_rig_report *report, int weight_kind);

#endif
