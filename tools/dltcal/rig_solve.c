/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_solve.c: dltcal calibrate-rig's calibration: dltcal_rig_calibrate
 * (the start without a guess, the refinement: core intrinsics first, then
 * all those free, then the outliers cut), the trial of mirrored cameras,
 * and every failure said by name: cameras, the groups of the camera graph
 * and what would join them, pairs, files and lines. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_rig.h"

/* A rig in which a camera's RMS is above RIG_MIRROR_RMS_PX, or a third of
 * its observations are cut, is tried with each camera's pixels mirrored;
 * one whose worst camera then fits RIG_MIRROR_GAIN times closer (outliers
 * counted) is named, and no rig written (webcams fit to 1.2 px,
 * caliscope-4cam; a camera mirrored: 4 to 50 px, or half its corners
 * cut). */
#define RIG_MIRROR_RMS_PX 2.0
#define RIG_MIRROR_GAIN 4.0

/* --- what the observations share ----------------------------------------- */

/* How many marks cameras a and b both see (wand ends, points, board
 * corners), and how many instants of a board both see with 4 marks. */
static void shared(const rig_data *d, size_t a, size_t b, size_t *marks, size_t *views)
{
    *marks = *views = 0;
    unsigned char *seen = calloc(d->nboard > 2 ? d->nboard : 2, 1);
    for (size_t i = 0; seen && i < d->nbodies; i++) {
        const dltcal_rig_body *body = &d->bodies[i];
        const dltcal_rig_obs *o = d->obs + body->first;
        size_t na = 0, nb = 0;
        for (size_t j = 0; j < body->n; j++)
            if (o[j].camera == a)
                seen[o[j].mark] = 1, na++;
        for (size_t j = 0; j < body->n; j++)
            if (o[j].camera == b)
                *marks += seen[o[j].mark], nb++;
        for (size_t j = 0; j < body->n; j++)
            seen[o[j].mark] = 0;
        *views += body->kind == DLTCAL_RIG_BOARD && na >= 4 && nb >= 4;
    }
    free(seen);
}

/* What "marks" are, in words, for this rig. */
static const char *marks_word(const rig_data *d)
{
    return d->boards ? "board corners" : d->rig.wand_length > 0 ? "wand ends and points" : "points";
}

/* Where body b came from: its name and its first observation's line. */
static void body_where(const rig_data *d, size_t b, char *s, size_t cap)
{
    if (b >= d->nbodies) {
        snprintf(s, cap, "an observation");
        return;
    }
    const dltcal_rig_body *body = &d->bodies[b];
    const size_t i = body->first;
    if (body->n && d->line[i] > 0)
        snprintf(s, cap, "%s %s (%s line %ld)", d->boards ? "instant" : "frame",
                 d->body_name[b], d->src_name[d->src[i]], d->line[i]);
    else
        snprintf(s, cap, "%s %s", d->boards ? "instant" : "frame", d->body_name[b]);
}

/* --- the failures -------------------------------------------------------- */

/* The groups of the camera graph, and the pairs across two groups that
 * come nearest to joining them. */
static void explain_groups(const rig_data *d, int ngroups)
{
    char text[2048];
    size_t len = 0;
    for (int g = 0; g < ngroups && len < sizeof text; g++) {
        len += (size_t)snprintf(text + len, sizeof text - len, "%sgroup %d:", g ? "; " : "", g);
        for (size_t k = 0; k < d->ncams && len < sizeof text; k++)
            if (d->cams[k].component == g)
                len += (size_t)snprintf(text + len, sizeof text - len, " %s", d->names[k]);
    }
    cli_error(RIG_SUB, "the cameras form %d groups that nothing relates (%s): no rig; "
              "observations that a camera of one group and one of another see together "
              "would join them", ngroups, text);
    for (int g = 1; g < ngroups; g++) {
        size_t best = 0, ba = 0, bb = 0, bv = 0;
        for (size_t a = 0; a < d->ncams; a++)
            for (size_t b = 0; b < d->ncams; b++) {
                if (d->cams[a].component != 0 || d->cams[b].component != g)
                    continue;
                size_t m, v;
                shared(d, a < b ? a : b, a < b ? b : a, &m, &v);
                if (m + v >= best)
                    best = m + v, ba = a, bb = b, bv = v;
            }
        if (d->boards)
            cli_error(RIG_SUB, "between group 0 and group %d: %s and %s see %zu board "
                      "instants together (1 with 4 corners each joins them)", g,
                      d->names[ba], d->names[bb], bv);
        else
            cli_error(RIG_SUB, "between group 0 and group %d: %s and %s share %zu %s (a "
                      "pair needs 8, or a camera 6 that two cameras of the other group "
                      "see)", g, d->names[ba], d->names[bb], best, marks_word(d));
    }
}

/* The most marks camera k shares with any other camera. */
static size_t most_shared(const rig_data *d, size_t k, size_t *views)
{
    size_t best = 0;
    *views = 0;
    for (size_t j = 0; j < d->ncams; j++) {
        size_t m, v;
        if (j == k)
            continue;
        shared(d, j < k ? j : k, j < k ? k : j, &m, &v);
        best = m > best ? m : best;
        *views = v > *views ? v : *views;
    }
    return best;
}

/* A pair's failure: which cameras, what they share. */
static void explain_pair(const rig_data *d, const dltcal_rig_report *r, int st)
{
    const size_t a = r->bad_pair[0], b = r->bad_pair[1];
    size_t m = 0, v = 0;
    if (a < d->ncams && b < d->ncams)
        shared(d, a, b, &m, &v);
    const char *an = rig_camera_name(d, a), *bn = rig_camera_name(d, b);
    if (st == DLTCAL_ECOPLANAR)
        cli_error(RIG_SUB, "%s and %s: the %zu %s they share are all in a plane or on a "
                  "line, and no other pair nor a resection places them: no rig; move the "
                  "wand or the points through the volume (out of that plane), or add a "
                  "camera that sees them", an, bn, m, marks_word(d));
    else if (st == DLTCAL_EDEGENERATE && a != b)
        cli_error(RIG_SUB, "%s and %s: the %zu wand ends they share never move in depth "
                  "(the wand stayed in one plane for them), and nothing else places them: "
                  "no rig; wave the wand towards and away from the cameras (the start "
                  "passes over a tenth or so of wrong ends, but more of a tracker's wrong "
                  "points, such as DeepLabCut's of low likelihood, make it fail so too: "
                  "--min-likelihood, or clean the tracks)", an, bn, m);
    else if (st == DLTCAL_EDEGENERATE)
        cli_error(RIG_SUB, "the wand's median length is 0: its two ends are one point "
                  "(are both tracks the same marker?): no rig");
    else
        cli_error(RIG_SUB, "%s and %s: the %zu %s they share are behind the cameras in "
                  "every solution: a mirrored pixel convention (a y-up file read as y-down: "
                  "give --pixels bottom-left or bottom-left-0, or the convention the tracks "
                  "are in), and nothing else places them: no rig", an, bn, m, marks_word(d));
}

/* The start's failure, by name. */
static void explain_start(const rig_data *d, const dltcal_rig_report *r, int st)
{
    char where[512];
    size_t views;
    switch (st) {
    case DLTCAL_EDISCONNECTED:
        explain_groups(d, r->ncomponents);
        return;
    case DLTCAL_ETOOFEW:
        cli_error(RIG_SUB, "%s sees too few %s to be placed: at most %zu shared with another "
                  "camera (6 are needed: the start resects a camera by the DLT; 8 for a pair's "
                  "essential matrix)%s: no rig",
                  rig_camera_name(d, r->bad_camera), marks_word(d),
                  most_shared(d, r->bad_camera, &views),
                  d->boards ? ", or a view of the board with 4 corners" : "");
        return;
    case DLTCAL_ECOPLANAR:
    case DLTCAL_EDEGENERATE:
    case DLTCAL_EMIRRORED:
        explain_pair(d, r, st);
        return;
    case DLTCAL_ENONFINITE:
        body_where(d, r->bad_body, where, sizeof where);
        cli_error(RIG_SUB, "%s: %s (%s)", where, dltcal_strerror(st),
                  r->bad_camera < d->ncams ? rig_camera_name(d, r->bad_camera) : "a pixel");
        return;
    default:
        body_where(d, r->bad_body, where, sizeof where);
        cli_error(RIG_SUB, "the rig's start failed: %s (%s, %s)", dltcal_strerror(st), where,
                  rig_camera_name(d, r->bad_camera));
    }
}

/* After a failed refinement: a camera whose residuals stand above the
 * others' (an RMS above 3 px and twice the next camera's) is named, as
 * what the rig cannot fit. Returns 1 if one was said. */
static int odd_camera(const rig_data *d)
{
    double rms[DLTCAL_RIG_MAX_CAMERAS];
    rig_camera_rms(d, 0, rms);
    size_t worst = 0;
    for (size_t k = 1; k < d->ncams; k++)
        worst = !(rms[k] <= rms[worst]) ? k : worst;
    double next = 0;
    for (size_t k = 0; k < d->ncams; k++)
        next = k != worst && rms[k] > next ? rms[k] : next;
    if (!(rms[worst] > 3 && rms[worst] > 2 * next))
        return 0;
    cli_error(RIG_SUB, "the bundle adjustment did not converge, and %s stands out: RMS %.3g "
              "px where it stopped, the other cameras' at most %.3g px: its pixels mirrored "
              "against the others' (a y-up or x-flipped convention in its tracks alone), its "
              "camera number wrong in the tracks, or its intrinsics far off; no model "
              "written", rig_camera_name(d, worst), rms[worst], next);
    return 1;
}

/* The refinement's failure, by name. */
static void explain_refine(const rig_data *d, const dltcal_rig_report *r, int st)
{
    char where[512];
    switch (st) {
    case DLTCAL_EDIVERGED:
        for (size_t k = 0; k < d->ncams; k++) {
            const double fx = d->cams[k].lens.p[DLTCAL_PARAM_FX];
            const double fy = d->cams[k].lens.p[DLTCAL_PARAM_FY];
            if (!(fx > 0 && fy > 0 && fx / fy < 10 && fy / fx < 10)) {
                cli_error(RIG_SUB, "%s: its focal lengths ran to fx %.4g, fy %.4g (through "
                          "0: its pixels are mirrored against the other cameras', as a y-up "
                          "or x-flipped convention in one camera's tracks makes them): the "
                          "bundle adjustment did not converge; no model written",
                          rig_camera_name(d, k), fx, fy);
                return;
            }
        }
        if (odd_camera(d))
            return;
        cli_error(RIG_SUB, "the bundle adjustment did not converge (%d steps in %d "
                  "refinements, RMS %.4g px from %.4g px at the start): no model written; "
                  "hold intrinsics that the observations do not determine (--free core, "
                  "--free none, or per camera --free I:LIST), or allow more steps "
                  "(--max-iterations)%s", r->iterations, r->rounds,
                  r->rms_px, r->rms_start_px,
                  d->boards || d->rig.wand_length > 0
                      ? ""
                      : ", or give the wand's length to the refinement (without --wand-free)");
        return;
    case DLTCAL_ETOOFEW:
        cli_error(RIG_SUB, "%s is left with no more residuals than unknowns (%zu "
                  "observations used): no rig; hold some of its intrinsics (--free %zu:core "
                  "or --free %zu:none)", rig_camera_name(d, r->bad_camera),
                  r->bad_camera < d->ncams ? d->cams[r->bad_camera].n_obs : 0, r->bad_camera,
                  r->bad_camera);
        return;
    case DLTCAL_EMIRRORED:
        cli_error(RIG_SUB, "the refined rig puts %s behind %s, which sees them: a mirrored "
                  "pixel convention (--pixels), or a camera's start held wrongly: no model "
                  "written", marks_word(d), rig_camera_name(d, r->bad_camera));
        return;
    default:
        body_where(d, r->bad_body, where, sizeof where);
        cli_error(RIG_SUB, "the bundle adjustment failed: %s (%s, %s): no model written",
                  dltcal_strerror(st), where, rig_camera_name(d, r->bad_camera));
    }
}

/* --- the calibration ----------------------------------------------------- */

/* The refinement's progress: round 0 is dltcal_rig_calibrate's first
 * stage (the core intrinsics), then the rounds of all those free. */
static void progress(void *ctx, int round, int iteration, double rms)
{
    (void)ctx;
    cli_progress_text(RIG_SUB, "%s: refinement %d, step %d, RMS %.4f px",
                      round ? "all" : "core intrinsics", round ? round : 1, iteration, rms);
}

/* The workspace of the largest system: every camera's pose and all its
 * intrinsics free. */
static size_t work_size(const rig_data *d)
{
    size_t nfree = 6 * d->ncams;
    for (size_t k = 0; k < d->ncams; k++)
        nfree += DLTCAL_NPARAMS;
    return dltcal_rig_work_size(d->ncams, nfree, d->nobs);
}

/* The start, then the core intrinsics, then all those free (and the
 * outliers cut): dltcal_rig_calibrate. *in_start: 1 when the start
 * failed. */
static int calibrate(const rig_options *o, rig_data *d, void *work, size_t size,
                     int *in_start)
{
    cli_progress_text(RIG_SUB, "the start: %zu cameras, %zu bodies, %zu observations",
                      d->ncams, d->nbodies, d->nobs);
    dltcal_rig_options opt = {0};
    opt.max_iterations = o->max_iterations;
    opt.reject_outliers = !o->keep_outliers;
    opt.k_sigma = o->k_sigma;
    opt.progress = progress;
    const int st = dltcal_rig_calibrate(&d->rig, &opt, work, size, &d->report);
    cli_progress_end();
    *in_start = st != DLTCAL_OK && d->report.rounds == 0;
    return st;
}

/* Camera k's pixels mirrored top to bottom, v to H - 1 - v, as a y-up
 * file read as y-down has them (twice: as they were). */
static void mirror(rig_data *d, size_t k)
{
    const double h = d->sizes[2 * k + 1];
    for (size_t i = 0; i < d->nobs; i++)
        if (d->obs[i].camera == k)
            d->obs[i].q.v = h - 1 - d->obs[i].q.v;
}

/* The worst camera's RMS, its outliers counted (+inf: a camera that
 * sees nothing taking part). */
static double worst_rms(const rig_data *d)
{
    double rms[DLTCAL_RIG_MAX_CAMERAS], worst = 0;
    rig_camera_rms(d, 1, rms);
    for (size_t k = 0; k < d->ncams; k++)
        worst = rms[k] <= worst ? worst : isnan(rms[k]) ? INFINITY : rms[k];
    return worst;
}

/* Whether the rig as it stands fits badly enough to try mirrors. */
static int fits_badly(const rig_data *d)
{
    for (size_t k = 0; k < d->ncams; k++) {
        const dltcal_rig_camera_state *c = &d->cams[k];
        if (!(c->rms_px <= RIG_MIRROR_RMS_PX) || 3 * c->n_outliers > c->n_obs + c->n_outliers)
            return 1;
    }
    return 0;
}

/* After a rig that fits badly: the cameras whose pixels, mirrored, let
 * the rig converge with its worst camera RIG_MIRROR_GAIN times closer
 * (fits[k] 1, the best worst RMS into *fit); returns how many (two
 * cameras, mirrored either way, fit alike). Leaves d's cameras as start
 * (the caller solves again). */
static size_t mirrored_cameras(const rig_options *o, rig_data *d,
                               const dltcal_rig_camera_state *start, void *work, size_t size,
                               unsigned char *fits, double *fit)
{
    const double bad = worst_rms(d);
    size_t n = 0;
    for (size_t k = 0; k < d->ncams; k++) {
        int in_start;
        memcpy(d->cams, start, d->ncams * sizeof *start);
        mirror(d, k);
        const int st = calibrate(o, d, work, size, &in_start);
        const double w = st == DLTCAL_OK ? worst_rms(d) : INFINITY;
        mirror(d, k);
        fits[k] = w * RIG_MIRROR_GAIN < bad;
        if (fits[k] && (n++ == 0 || w < *fit))
            *fit = w;
    }
    memcpy(d->cams, start, d->ncams * sizeof *start);
    return n;
}

/* A rig that fits badly (fits_badly()), converged or not: each camera
 * tried mirrored, and the one that fits said. Returns 1 if one was (no
 * rig), else 0 with the rig solved again as given (*st) from the
 * cameras start. */
static int said_mirrored(const rig_options *o, rig_data *d,
                         const dltcal_rig_camera_state *start, void *work, size_t size,
                         int *st)
{
    int in_start;
    if (!fits_badly(d))
        return 0;
    const double bad = worst_rms(d);
    unsigned char fits[DLTCAL_RIG_MAX_CAMERAS];
    double fit = 0;
    const size_t n = mirrored_cameras(o, d, start, work, size, fits, &fit);
    char names[1024];
    size_t len = 0;
    for (size_t k = 0; k < d->ncams && len < sizeof names; k++)
        if (fits[k])
            len += (size_t)snprintf(names + len, sizeof names - len, "%s%s",
                                    len ? " or " : "", rig_camera_name(d, k));
    if (n > 0) {
        const char *whose = n == 1 ? "its" : "one's";
        cli_error(RIG_SUB, "%s: %s pixels are mirrored top to bottom against the others': "
                  "read as v' = H - 1 - v the rig fits, its worst camera at an RMS of %.3g "
                  "px against %.3g px as given, outliers counted (a y-up file read as "
                  "y-down: %s tracks in another pixel convention, --pixels); no model "
                  "written", names, whose, fit, bad, whose);
        return 1;
    }
    *st = calibrate(o, d, work, size, &in_start);
    return 0;
}

int rig_solve(const rig_options *o, rig_data *d)
{
    if (rig_data_finish(d) != CLI_OK)
        return CLI_USAGE;
    const size_t size = work_size(d);
    void *work = size ? malloc(size) : NULL;
    if (!work) {
        cli_error(RIG_SUB, "out of memory (a workspace of %zu bytes)", size);
        return CLI_USAGE;
    }
    dltcal_rig_camera_state start[DLTCAL_RIG_MAX_CAMERAS];
    memcpy(start, d->cams, d->ncams * sizeof *start);
    int in_start;
    int st = calibrate(o, d, work, size, &in_start);
    if (in_start) {
        explain_start(d, &d->report, st);
        free(work);
        return CLI_PARTIAL;
    }
    if ((st == DLTCAL_OK || st == DLTCAL_EDIVERGED) &&
        said_mirrored(o, d, start, work, size, &st)) {
        free(work);
        return CLI_PARTIAL;
    }
    free(work);
    if (st != DLTCAL_OK) {
        explain_refine(d, &d->report, st);
        return CLI_PARTIAL;
    }
    return CLI_OK;
}
