/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* damping.h: the Levenberg-Marquardt damping both refinements follow (the
 * lens calibration's, bundle.c, and the rig's, rig_refine.c): how mu moves
 * after a step accepted or refused. Internal header; never installed. */
#ifndef DLTCAL_DAMPING_H
#define DLTCAL_DAMPING_H

/* The damping: mu, and the least it may fall to after good steps: 0
 * (Gauss-Newton) until a Gauss-Newton step fails, then DLTCAL__MU_SMALL.
 * A failed Gauss-Newton step restarts Levenberg-Marquardt at 1e-3, as it
 * always started before: in the near-flat valleys of LENSMODEL_OPENCV8
 * (its numerator and denominator trade against each other) full steps
 * overshoot along the curved valley, and this path keeps the minimum
 * found there. Start it at {0, 0}. */
typedef struct {
    double mu, floor;
} dltcal__damping;

#define DLTCAL__MU_SMALL 1e-12

/* After a step accepted with gain ratio rho (actual over predicted
 * decrease): less damping while the linear model predicts the cost well,
 * more when it does not. */
static inline void dltcal__damp_accepted(dltcal__damping *d, double rho)
{
    if (rho > 0.75)
        d->mu = d->mu * 0.1 < DLTCAL__MU_SMALL ? d->floor : d->mu * 0.1;
    else if (rho < 0.25)
        d->mu = d->mu > 0 ? d->mu * 10 : DLTCAL__MU_SMALL;
}

/* After a step refused. Returns 0 when the damping is beyond use. */
static inline int dltcal__damp_refused(dltcal__damping *d)
{
    if (d->mu > 0) {
        d->mu *= 10;
    } else {
        d->floor = DLTCAL__MU_SMALL;
        d->mu = 1e-3;
    }
    return d->mu < 1e16;
}

#endif
