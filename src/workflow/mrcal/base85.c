/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* base85.c: base85 with the alphabet of RFC 1924 (Python's
 * base64.b85encode, which mrcal's optimization_inputs use). */
#include "mrcal/encode.h"

static const char alphabet[86] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                 "abcdefghijklmnopqrstuvwxyz!#$%&()*+-;<=>?@^_`{|}~";

void dltcal__base85(dltcal__bytes *out, const unsigned char *data, size_t n)
{
    for (size_t i = 0; i < n; i += 4) {
        const size_t k = n - i < 4 ? n - i : 4;
        uint32_t v = 0;
        for (size_t j = 0; j < 4; j++)
            v = v << 8 | (j < k ? data[i + j] : 0u);
        char c[5];
        for (int j = 4; j >= 0; j--) {
            c[j] = alphabet[v % 85];
            v /= 85;
        }
        dltcal__put(out, c, k + 1);
    }
}
