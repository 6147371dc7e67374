/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_tracks.c: the tracks reader (vnlog and xypts.csv) on any input,
 * the first byte the number of cameras (1 to 4); what it accepts must be
 * sparse tracks as dltcal_workflow.h says: frames and points ascending,
 * sightings by frame then point, each a range of observations of distinct
 * cameras ascending, frame_first their ranges. */
#include "fuzz.h"
#include <stdlib.h>
#include "dltcal_workflow.h"

static void check(const dltcal_tracks *t)
{
    int bad = t->frame_first[0] != 0 || t->frame_first[t->nframes] != t->nsightings;
    for (size_t f = 1; f < t->nframes; f++)
        bad |= !(t->frame[f - 1] < t->frame[f]) || t->frame_first[f] < t->frame_first[f - 1];
    for (size_t p = 1; p < t->npoints; p++)
        bad |= !(t->point[p - 1] < t->point[p]);
    size_t next = 0;
    for (size_t s = 0; s < t->nsightings; s++) {
        const dltcal_sighting *g = &t->sighting[s];
        bad |= g->first != next || g->n == 0 || g->frame >= t->nframes ||
               g->point >= t->npoints || s < t->frame_first[g->frame] ||
               s >= t->frame_first[g->frame + 1] ||
               (s && t->sighting[s - 1].frame == g->frame && t->sighting[s - 1].point >= g->point);
        for (size_t o = g->first; o < g->first + g->n; o++)
            bad |= t->obs[o].camera >= t->ncams ||
                   (o > g->first && t->obs[o - 1].camera >= t->obs[o].camera) ||
                   !(t->obs[o].q.u - t->obs[o].q.u == 0) || !(t->obs[o].q.v - t->obs[o].q.v == 0);
        bad |= dltcal_tracks_find(t, g->frame, g->point) != s;
        next += g->n;
    }
    if (bad || next != t->nobs) {
        fprintf(stderr, "fuzz_tracks: the tracks break their own rules\n");
        abort();
    }
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    if (size < 1)
        return 0;
    dltcal_tracks t;
    dltcal_error err = {0};
    if (dltcal_tracks_parse((const char *)data + 1, size - 1, "fuzz", 1 + data[0] % 4, &t,
                            &err) == DLTCAL_OK) {
        check(&t);
        dltcal_tracks_free(&t);
    }
    return 0;
}
