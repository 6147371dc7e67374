/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* calibrate_summary.c: dltcal calibrate's vnlog summary (a row per image)
 * and its --outliers rows. */
#include <math.h>
#include <stdio.h>

#include "cmd_calibrate.h"

/* Where point i of v came from, for lists of outliers. */
static void print_origin(FILE *f, const dltcal_view *v, size_t i)
{
    if (v->origin[i].tag_id >= 0)
        fprintf(f, "tag%d.%d", v->origin[i].tag_id, v->origin[i].corner);
    else
        fprintf(f, "line%ld", v->origin[i].line);
}

void print_row(const options *o, const dltcal_view *v, const result *r,
                      const unsigned char *outlier)
{
    const int np = dltcal_lensmodel_nparams(o->lensmodel);
    const size_t nout = r->status == DLTCAL_OK ? v->n - r->lv.n_used : 0;
    cli_field(stdout, v->name);
    printf(" %zu %zu", v->n, nout);
    /* fx fy skew cx cy distortion rms max, then the sigmas */
    double x[64];
    int k = 0;
    const dltcal_lens *l = &r->lens;
    x[k++] = l->p[DLTCAL_PARAM_FX];
    x[k++] = l->p[DLTCAL_PARAM_FY];
    x[k++] = l->p[DLTCAL_PARAM_SKEW];
    x[k++] = l->p[DLTCAL_PARAM_CX];
    x[k++] = l->p[DLTCAL_PARAM_CY];
    for (int j = 4; j < np; j++)
        x[k++] = l->p[j];
    x[k++] = r->lv.rms_px;
    x[k++] = r->lv.max_px;
    x[k++] = r->sigma[DLTCAL_PARAM_FX];
    x[k++] = r->sigma[DLTCAL_PARAM_FY];
    x[k++] = r->sigma[DLTCAL_PARAM_SKEW];
    x[k++] = r->sigma[DLTCAL_PARAM_CX];
    x[k++] = r->sigma[DLTCAL_PARAM_CY];
    for (int j = 4; j < np; j++)
        x[k++] = r->sigma[j];
    for (int j = 0; j < 3; j++)
        x[k++] = r->lv.sigma_r[j];
    for (int j = 0; j < 3; j++)
        x[k++] = r->lv.sigma_t[j];
    for (int j = 0; j < k; j++) {
        putchar(' ');
        if (r->status == DLTCAL_OK)
            cli_short(stdout, x[j]);
        else
            putchar('-');
    }
    putchar(' ');
    if (nout == 0)
        putchar('-');
    for (size_t i = 0, first = 1; i < v->n && nout; i++)
        if (outlier[i]) {
            if (!first)
                putchar(',');
            print_origin(stdout, v, i);
            first = 0;
        }
    printf(" %s %s\n", r->method, r->word);
}

void print_legend(const options *o)
{
    const int np = dltcal_lensmodel_nparams(o->lensmodel);
    printf("# image n outliers fx fy skew cx cy");
    for (int j = 4; j < np; j++)
        printf(" %s", dltcal_param_name(j));
    printf(" rms_px max_px sigma_fx sigma_fy sigma_skew sigma_cx sigma_cy");
    for (int j = 4; j < np; j++)
        printf(" sigma_%s", dltcal_param_name(j));
    printf(" sigma_rx sigma_ry sigma_rz sigma_tx sigma_ty sigma_tz rejected method status\n");
}

/* The pooled RMS of every image calibrated, as a vnlog comment (vnl-filter
 * passes it through): the rows' rms_px pooled by their point counts, that
 * is sqrt(sum(weight^2 (du^2 + dv^2)) / n) over the n points kept (outlier
 * 0) of the images whose status is ok. Only for a pooled calibration
 * (--shared-intrinsics, planar), and when an image was calibrated. */
void print_pooled(FILE *f, const calibration *cal)
{
    double sum = 0;
    size_t n = 0, m = 0;
    for (size_t i = 0; i < cal->nviews; i++) {
        const result *r = &cal->res[i];
        if (r->status != DLTCAL_OK)
            continue;
        sum += r->lv.rms_px * r->lv.rms_px * (double)r->lv.n_used;
        n += r->lv.n_used;
        m++;
    }
    if (!m || !cal->pooled)
        return;
    fputs("## pooled rms_px ", f);
    cli_number(f, n ? sqrt(sum / (double)n) : 0);
    fprintf(f, " n %zu images %zu: sqrt(sum(weight^2 (du^2 + dv^2)) / n) over the points "
            "kept of the images calibrated\n", n, m);
}

/* The outliers of one image with their errors under the result. */
void print_outliers(FILE *f, const dltcal_view *v, const result *r,
                           const unsigned char *outlier)
{
    for (size_t i = 0; i < v->n; i++) {
        if (!outlier[i])
            continue;
        dltcal_point2 q = {NAN, NAN}; /* the error '-' where it cannot be projected */
        if (dltcal_project_world_lens(&r->lens, &r->lv.pose, 1, &v->world[i], &q) != DLTCAL_OK)
            q.u = q.v = NAN;
        cli_field(f, v->name);
        fprintf(f, " %d %d %ld ", v->origin[i].tag_id, v->origin[i].corner,
                v->origin[i].line);
        cli_number(f, v->image[i].u);
        fputc(' ', f);
        cli_number(f, v->image[i].v);
        fputc(' ', f);
        cli_short(f, hypot(q.u - v->image[i].u, q.v - v->image[i].v));
        fputc('\n', f);
    }
}

void print_residuals(FILE *f, const dltcal_view *v, const result *r,
                     const unsigned char *outlier, const double *loo)
{
    for (size_t i = 0; i < v->n; i++) {
        dltcal_point2 q = {NAN, NAN};
        if (dltcal_project_world_lens(&r->lens, &r->lv.pose, 1, &v->world[i], &q) != DLTCAL_OK)
            q.u = q.v = NAN;
        const double du = q.u - v->image[i].u, dv = q.v - v->image[i].v;
        cli_field(f, v->name);
        fputc(' ', f);
        print_origin(f, v, i);
        const double x[6] = {v->image[i].u, v->image[i].v, du, dv, hypot(du, dv),
                             v->weight ? v->weight[i] : 1};
        for (int k = 0; k < 6; k++) {
            fputc(' ', f);
            (k < 2 ? cli_number : cli_short)(f, x[k]);
        }
        fprintf(f, " %d", outlier && outlier[i] ? 1 : 0);
        if (loo) {
            fputc(' ', f);
            cli_short(f, loo[i]);
        }
        fputc('\n', f);
    }
}
