/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* zipstore.c: zip archives of stored entries (PKWARE's APPNOTE.TXT: local
 * file headers, the central directory, its end record; method 0, no
 * compression), as numpy's np.load reads them, and their CRC-32. */
#include <stdlib.h>
#include <string.h>

#include "mrcal/encode.h"

uint32_t dltcal__crc32(uint32_t crc, const void *data, size_t n)
{
    const unsigned char *p = data;
    crc = ~crc;
    for (size_t i = 0; i < n; i++) {
        crc ^= p[i];
        for (int k = 0; k < 8; k++)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

/* The fields a local header and its central directory entry share, from
 * "version needed" to the extra field's length. 1980-01-01 00:00 is the
 * earliest date DOS time holds. */
static void common_fields(dltcal__bytes *b, uint32_t crc, uint32_t size, size_t name_len)
{
    dltcal__put_le16(b, 20);      /* version needed: 2.0 */
    dltcal__put_le16(b, 0);       /* flags */
    dltcal__put_le16(b, 0);       /* method: stored */
    dltcal__put_le16(b, 0);       /* time */
    dltcal__put_le16(b, 1 << 5 | 1); /* date */
    dltcal__put_le32(b, crc);
    dltcal__put_le32(b, size);    /* compressed */
    dltcal__put_le32(b, size);    /* uncompressed */
    dltcal__put_le16(b, (unsigned)name_len);
    dltcal__put_le16(b, 0);       /* extra field */
}

void dltcal__zip_add(dltcal__zip *z, const char *name, const void *data, size_t n)
{
    const size_t name_len = strlen(name), offset = z->out->n;
    if (n >= 0xffffffffu || offset >= 0xffffffffu || name_len > 0xffff ||
        z->entries >= 0xffff) {
        z->out->failed = 1;
        return;
    }
    const uint32_t crc = dltcal__crc32(0, data, n);
    dltcal__put_le32(z->out, 0x04034b50);
    common_fields(z->out, crc, (uint32_t)n, name_len);
    dltcal__put(z->out, name, name_len);
    dltcal__put(z->out, data, n);

    dltcal__put_le32(&z->dir, 0x02014b50);
    dltcal__put_le16(&z->dir, 20); /* made by: MS-DOS, 2.0 */
    common_fields(&z->dir, crc, (uint32_t)n, name_len);
    dltcal__put_le16(&z->dir, 0);  /* comment */
    dltcal__put_le16(&z->dir, 0);  /* disk */
    dltcal__put_le16(&z->dir, 0);  /* internal attributes */
    dltcal__put_le32(&z->dir, 0);  /* external attributes */
    dltcal__put_le32(&z->dir, (uint32_t)offset);
    dltcal__put(&z->dir, name, name_len);
    z->entries++;
    z->out->failed |= z->dir.failed;
}

void dltcal__zip_end(dltcal__zip *z)
{
    const size_t offset = z->out->n;
    if (offset >= 0xffffffffu || z->dir.n >= 0xffffffffu - offset)
        z->out->failed = 1;
    dltcal__put(z->out, z->dir.p, z->dir.n);
    dltcal__put_le32(z->out, 0x06054b50);
    dltcal__put_le16(z->out, 0);   /* this disk */
    dltcal__put_le16(z->out, 0);   /* the directory's disk */
    dltcal__put_le16(z->out, z->entries);
    dltcal__put_le16(z->out, z->entries);
    dltcal__put_le32(z->out, (uint32_t)z->dir.n);
    dltcal__put_le32(z->out, (uint32_t)offset);
    dltcal__put_le16(z->out, 0);   /* comment */
    z->out->failed |= z->dir.failed;
    free(z->dir.p);
    memset(&z->dir, 0, sizeof z->dir);
}
