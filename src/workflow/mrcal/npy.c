/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* npy.c: numpy's .npy container, format 1.0 (numpy's
 * doc/neps/nep-0001-npy-format): the magic "\x93NUMPY", the version bytes
 * 1 0, the header's length (2 bytes, little-endian), the header (a Python
 * dict literal of descr, fortran_order and shape, padded with spaces to
 * end in a newline at a multiple of 64 bytes), then the data. */
#include <stdio.h>
#include <string.h>

#include "mrcal/encode.h"

char dltcal__npy_order(void)
{
    const unsigned one = 1;
    unsigned char first;
    memcpy(&first, &one, 1);
    return first ? '<' : '>';
}

/* The shape as Python writes a tuple: "()", "(5,)", "(2, 3)". */
static void shape_text(char *s, size_t cap, int ndim, const size_t *shape)
{
    size_t k = (size_t)snprintf(s, cap, "(");
    for (int i = 0; i < ndim && k < cap; i++)
        k += (size_t)snprintf(s + k, cap - k, "%s%zu", i ? ", " : "", shape[i]);
    if (k < cap)
        snprintf(s + k, cap - k, ndim == 1 ? ",)" : ")");
}

void dltcal__npy(dltcal__bytes *out, const char *descr, int ndim, const size_t *shape,
                 const void *data, size_t nbytes)
{
    static const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
    char dims[160], header[320];
    shape_text(dims, sizeof dims, ndim, shape);
    int len = snprintf(header, sizeof header,
                       "{'descr': '%s', 'fortran_order': False, 'shape': %s, }", descr, dims);
    const size_t preamble = sizeof magic + 2;
    size_t total = preamble + (size_t)len + 1; /* with the newline */
    total = (total + 63) / 64 * 64;
    if (len < 0 || total - preamble > sizeof header) {
        out->failed = 1;
        return;
    }
    memset(header + len, ' ', total - preamble - (size_t)len - 1);
    header[total - preamble - 1] = '\n';
    dltcal__put(out, magic, sizeof magic);
    dltcal__put_le16(out, (unsigned)(total - preamble));
    dltcal__put(out, header, total - preamble);
    dltcal__put(out, data, nbytes);
}
