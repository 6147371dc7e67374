/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bytes.c: the growing byte buffer of the encoders (encode.h). */
#include <string.h>

#include "io/io.h"

void dltcal__put(dltcal__bytes *b, const void *data, size_t n)
{
    if (b->failed || n == 0)
        return;
    if (n > (size_t)-1 - b->n ||
        dltcal__reserve((void **)&b->p, &b->cap, b->n + n, 1) != 0) {
        b->failed = 1;
        return;
    }
    memcpy(b->p + b->n, data, n);
    b->n += n;
}

void dltcal__put_le16(dltcal__bytes *b, unsigned v)
{
    const unsigned char c[2] = {(unsigned char)(v & 0xff), (unsigned char)(v >> 8 & 0xff)};
    dltcal__put(b, c, 2);
}

void dltcal__put_le32(dltcal__bytes *b, uint32_t v)
{
    const unsigned char c[4] = {(unsigned char)(v & 0xff), (unsigned char)(v >> 8 & 0xff),
                                (unsigned char)(v >> 16 & 0xff),
                                (unsigned char)(v >> 24 & 0xff)};
    dltcal__put(b, c, 4);
}
