/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_summary.c: dltcal calibrate-rig's vnlog summary (a row per camera,
 * then '##' lines, each number with its definition) and --residuals (a
 * row per observation, as dltcal calibrate --residuals writes them). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cmd_rig.h"

/* The most intrinsics of the cameras' lens models. */
static int widest(const rig_data *d)
{
    int np = 4;
    for (size_t k = 0; k < d->ncams; k++) {
        const int n = dltcal_lensmodel_nparams(d->cams[k].lens.lensmodel);
        np = n > np ? n : np;
    }
    return np;
}

static void legend(FILE *f, int np)
{
    fputs("# camera lensmodel n outliers rms_px", f);
    for (int j = 0; j < np; j++)
        fprintf(f, " %s", dltcal_param_name(j));
    fputs(" rx ry rz Cx Cy Cz", f);
    for (int j = 0; j < np; j++)
        fprintf(f, " sigma_%s", dltcal_param_name(j));
    fputs(" sigma_rx sigma_ry sigma_rz sigma_Cx sigma_Cy sigma_Cz status\n", f);
}

/* The centre C = -R^T t of a pose. */
static void centre(const dltcal_pose *p, double C[3])
{
    for (int i = 0; i < 3; i++)
        C[i] = -(p->R[0][i] * p->t[0] + p->R[1][i] * p->t[1] + p->R[2][i] * p->t[2]);
}

static void row(FILE *f, const rig_data *d, size_t k, int np)
{
    const dltcal_rig_camera_state *c = &d->cams[k];
    const int own = dltcal_lensmodel_nparams(c->lens.lensmodel);
    cli_field(f, d->names[k]);
    fprintf(f, " %s %zu %zu ", dltcal_lensmodel_name(c->lens.lensmodel), c->n_obs,
            c->n_outliers);
    cli_short(f, c->rms_px);
    for (int j = 0; j < np; j++) {
        fputc(' ', f);
        cli_number(f, j < own ? c->lens.p[j] : NAN);
    }
    double R[3][3], r[3], C[3];
    memcpy(R, c->pose.R, sizeof R);
    dltcal_matrix_to_rodrigues(R, r);
    centre(&c->pose, C);
    for (int j = 0; j < 6; j++) {
        fputc(' ', f);
        cli_number(f, j < 3 ? r[j] : C[j - 3]);
    }
    for (int j = 0; j < np; j++) {
        fputc(' ', f);
        cli_short(f, j < own ? c->sigma[j] : NAN);
    }
    for (int j = 0; j < 6; j++) {
        fputc(' ', f);
        cli_short(f, j < 3 ? c->sigma_rot[j] : c->sigma_centre[j - 3]);
    }
    fprintf(f, " %s\n", cli_status_word(c->status));
}

/* The '##' lines: each number and what it is. */
static void comments(FILE *f, const rig_options *o, const rig_data *d, const rig_frame *fr)
{
    const dltcal_rig_report *r = &d->report;
    fprintf(f, "## pooled rms_px %.6g n %zu outliers %zu: sqrt(sum(weight^2 (du^2 + dv^2)) "
            "/ n) over the n observations kept, every camera\n", r->rms_px, r->n_obs,
            r->n_outliers);
    fprintf(f, "## sigma_px %.6g: the noise per coordinate the residuals show, sqrt(cost / "
            "(2 n - %d unknowns)); the sigmas are first-order 1-sigma scaled by it\n",
            r->sigma_px, r->n_params);
    fprintf(f, "## rms_px (per camera): sqrt(sum(weight^2 (du^2 + dv^2)) / n) over the "
            "camera's n observations kept; du, dv = projected minus observed pixel\n");
    fprintf(f, "## iterations %d refinements %d rms_start_px %.6g\n", r->iterations, r->rounds,
            r->rms_start_px);
    if (fr->have_wand)
        fprintf(f, "## wand mean %.9g sd %.6g score_pct %.6g median %.9g n %zu failed %zu "
                "length %.9g: the wand's ends re-triangulated from their pixels with the "
                "final cameras (never the optimizer's own points); score = 100 sd / mean, "
                "sd with n - 1\n", fr->wand.mean, fr->wand.sd, fr->wand.score_pct,
                fr->wand.median, fr->wand.n, fr->wand.n_failed, d->rig.wand_length);
    if (o->wand_free)
        fprintf(f, "## scale %.12g: --wand-free, the rig scaled by the wand's length over "
                "the median of its re-triangulated lengths\n", d->scale);
    if (fr->what) {
        fprintf(f, "## alignment %s n %zu rms %.6g max %.6g max_point %zu angle_deg %.6g",
                fr->what, fr->a.n, fr->a.rms, fr->a.max, fr->a.max_index, fr->a.angle_deg);
        if (strcmp(fr->what, "gravity") == 0)
            fprintf(f, " g %.6g sigma_g %.3g", fr->g, fr->sigma_g);
        fprintf(f, ": %s\n",
                strcmp(fr->what, "axes") == 0
                    ? "angle_deg how far the axis points are from right angles"
                : strcmp(fr->what, "plane") == 0
                    ? "rms and max of the points' distances from their plane (world unit)"
                : strcmp(fr->what, "gravity") == 0
                    ? "rms and max of the track's distances from its parabola; g = |g| in "
                      "the rig's unit per s^2 (9.81 for metres)"
                    : "rms = sqrt(sum r^2 / n) and max of the distances between the "
                      "surveyed points and the triangulated ones mapped onto them");
    }
    if (d->boards)
        fprintf(f, "## world %s\n", o->world == RIG_WORLD_BOARD
                                        ? "board: the board's frame at its first instant"
                                        : "camera0: camera 0's frame (mrcal's)");
}

void rig_summary(FILE *f, const rig_options *o, const rig_data *d, const rig_frame *fr)
{
    const int np = widest(d);
    legend(f, np);
    for (size_t k = 0; k < d->ncams; k++)
        row(f, d, k, np);
    comments(f, o, d, fr);
}

/* Mark m of body b in the world. */
static dltcal_point3 mark_point(const rig_data *d, const dltcal_rig_body *b, unsigned m)
{
    dltcal_point3 X = {b->x[0], b->x[1], b->x[2]};
    if (b->kind == DLTCAL_RIG_WAND) {
        const double h = (m ? 0.5 : -0.5) * d->rig.wand_length;
        X.x += h * b->x[3];
        X.y += h * b->x[4];
        X.z += h * b->x[5];
    } else if (b->kind == DLTCAL_RIG_BOARD) {
        double R[3][3];
        const dltcal_point3 *P = &d->board[m];
        dltcal_rodrigues_to_matrix(b->x, R);
        X.x = R[0][0] * P->x + R[0][1] * P->y + R[0][2] * P->z + b->x[3];
        X.y = R[1][0] * P->x + R[1][1] * P->y + R[1][2] * P->z + b->x[4];
        X.z = R[2][0] * P->x + R[2][1] * P->y + R[2][2] * P->z + b->x[5];
    }
    return X;
}

void rig_camera_rms(const rig_data *d, int outliers, double *rms)
{
    double sum[DLTCAL_RIG_MAX_CAMERAS] = {0};
    size_t n[DLTCAL_RIG_MAX_CAMERAS] = {0};
    for (size_t b = 0; b < d->nbodies; b++) {
        const dltcal_rig_body *body = &d->bodies[b];
        for (size_t i = body->first; body->status == DLTCAL_OK && i < body->first + body->n;
             i++) {
            const unsigned k = d->obs[i].camera;
            const dltcal_point3 X = mark_point(d, body, d->obs[i].mark);
            dltcal_point2 q = {NAN, NAN}; /* a camera refused: no residual */
            dltcal_project_world_lens(&d->cams[k].lens, &d->cams[k].pose, 1, &X, &q);
            const double du = q.u - d->obs[i].q.u, dv = q.v - d->obs[i].q.v;
            if ((outliers || !d->outlier[i]) && isfinite(du + dv))
                sum[k] += du * du + dv * dv, n[k]++;
        }
    }
    for (size_t k = 0; k < d->ncams; k++)
        rms[k] = n[k] ? sqrt(sum[k] / (double)n[k]) : NAN;
}

/* A name as one vnlog field: blanks as '_', "-" for none. */
void rig_residuals(FILE *f, const rig_data *d)
{
    fputs("# image point u v du dv error_px weight outlier\n", f);
    for (size_t k = 0; k < d->ncams; k++) /* grouped by camera: a panel each */
        for (size_t b = 0; b < d->nbodies; b++) {
            const dltcal_rig_body *body = &d->bodies[b];
            for (size_t i = body->first; i < body->first + body->n; i++) {
                if (d->obs[i].camera != k)
                    continue;
                dltcal_point2 q = {NAN, NAN};
                if (body->status == DLTCAL_OK) {
                    const dltcal_point3 X = mark_point(d, body, d->obs[i].mark);
                    dltcal_project_world_lens(&d->cams[k].lens, &d->cams[k].pose, 1, &X, &q);
                }
                const double du = q.u - d->obs[i].q.u, dv = q.v - d->obs[i].q.v;
                cli_field(f, d->names[k]);
                fputc(' ', f);
                cli_field(f, d->body_name[b]);
                fprintf(f, ".%u ", d->obs[i].mark);
                const double x[6] = {d->obs[i].q.u, d->obs[i].q.v, du, dv, hypot(du, dv),
                                     d->rig.weight ? d->rig.weight[i] : 1};
                for (int j = 0; j < 6; j++) {
                    (j < 2 ? cli_number : cli_short)(f, x[j]);
                    fputc(' ', f);
                }
                fprintf(f, "%d\n", d->outlier[i] || body->status != DLTCAL_OK);
            }
        }
}
