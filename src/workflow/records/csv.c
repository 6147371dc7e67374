/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* csv.c: the fields of a CSV line (RFC 4180's quotes), for the readers of
 * xypts.csv, DeepLabCut's CSV and the DLT coefficient files. */
#include <string.h>

#include "records/records.h"

static int blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

const char *dltcal__csv_field(const char *s, const char *eol, const char **f,
                              const char **fe)
{
    while (s < eol && blank(*s))
        s++;
    const char *comma;
    if (s < eol && *s == '"') { /* "...": up to the quote not doubled */
        const char *q = s + 1;
        while (q < eol && !(*q == '"' && (q + 1 == eol || q[1] != '"')))
            q += *q == '"' ? 2 : 1;
        *f = s + 1;
        *fe = q < eol ? q : eol;
        comma = memchr(*fe, ',', (size_t)(eol - *fe));
        return comma ? comma + 1 : eol + 1;
    }
    comma = memchr(s, ',', (size_t)(eol - s));
    const char *e = comma ? comma : eol;
    *f = s;
    while (e > s && blank(e[-1]))
        e--;
    *fe = e;
    return comma ? comma + 1 : eol + 1;
}

int dltcal__csv_open_quote(const char *s, const char *eol)
{
    int odd = 0;
    for (; s < eol; s++)
        odd ^= *s == '"';
    return odd;
}
