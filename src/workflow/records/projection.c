/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* projection.c: a 3x4 P as 12 numbers of text, or the 11 DLT coefficients
 * (P34 = 1). */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

int dltcal_projection_parse(const char *text, size_t len, const char *name,
                            dltcal_projection *P, dltcal_error *err)
{
    size_t i = 0;
    long line = 1;
    int k = 0;
    double m[12];
    if (dltcal__no_nul(text, len, name, err) != DLTCAL_OK)
        return DLTCAL_EPARSE;
    while (i < len) {
        char c = text[i];
        if (c == '\n') {
            line++;
            i++;
            continue;
        }
        if (isspace((unsigned char)c)) {
            i++;
            continue;
        }
        if (c == '#') {
            while (i < len && text[i] != '\n')
                i++;
            continue;
        }
        size_t start = i;
        while (i < len && !isspace((unsigned char)text[i]) && text[i] != '#')
            i++;
        char tok[64];
        size_t n = i - start;
        if (n >= sizeof tok)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line, "a 64-character token is not a number");
        memcpy(tok, text + start, n);
        tok[n] = 0;
        if (k == 12)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                           "more than 12 numbers: a 3x4 P has 12 ('%s' is the 13th)", tok);
        char *end;
        double x = dltcal__number(tok, &end, NULL);
        if (end == tok || *end)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line, "'%s' is not a number", tok);
        if (!isfinite(x))
            return dltcal__fail(err, DLTCAL_EPARSE, name, line, "element %d, '%s', is not finite",
                           k + 1, tok);
        m[k++] = x;
    }
    if (k == 11)
        return dltcal_projection_from_dlt11(m, P);
    if (k != 12)
        return dltcal__fail(err, DLTCAL_EPARSE, name, 0,
                            "%d numbers: a 3x4 P has 12, row-major (or 11: the DLT "
                            "coefficients L1..L11, with P34 = 1)", k);
    memcpy(P->m, m, sizeof m);
    return DLTCAL_OK;
}

static int parse_projection(void *P, const char *text, size_t len, const char *name,
                            dltcal_error *err)
{
    return dltcal_projection_parse(text, len, name, P, err);
}

int dltcal_projection_read(const char *path, dltcal_projection *P,
                           dltcal_error *err)
{
    return dltcal__read_parse(path, DLTCAL__INPUT_CAMERAS, parse_projection, P, err);
}
