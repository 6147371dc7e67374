/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* imagesize.c: an image's size from its header: PNG, JPEG, PGM/PPM, BMP
 * and TIFF (the formats dltcal detect reads through mrcal's FreeImage).
 * Nothing is decoded; a header that is truncated, points beyond the end of
 * its file, or claims no pixels or too many is refused by name. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "image/image.h"

/* What one format's reader needs: the file, its first bytes, its size. */
typedef struct {
    FILE *f;
    const char *path;
    unsigned char h[32];
    size_t got;             /* bytes in h */
    unsigned long long size; /* of the file */
    dltcal_error *err;
} header;

static unsigned be16(const unsigned char *p) { return (unsigned)p[0] << 8 | p[1]; }
static unsigned long be32(const unsigned char *p)
{
    return (unsigned long)p[0] << 24 | (unsigned long)p[1] << 16 |
           (unsigned long)p[2] << 8 | p[3];
}
static unsigned le16(const unsigned char *p) { return (unsigned)p[1] << 8 | p[0]; }
static unsigned long le32(const unsigned char *p)
{
    return (unsigned long)p[3] << 24 | (unsigned long)p[2] << 16 |
           (unsigned long)p[1] << 8 | p[0];
}

static int broken(const header *hd, const char *what)
{
    return dltcal__fail(hd->err, DLTCAL_EPARSE, hd->path, 0, "a broken image header: %s",
                        what);
}

/* The next number of a PNM header, skipping white space and comments. */
static int pnm_number(FILE *f, unsigned long *x)
{
    int c;
    for (;;) {
        c = getc(f);
        if (c == '#')
            while ((c = getc(f)) != EOF && c != '\n')
                ;
        else if (!isspace(c))
            break;
    }
    if (!isdigit(c))
        return -1;
    unsigned long v = 0;
    while (isdigit(c)) {
        v = v * 10 + (unsigned long)(c - '0');
        if (v > 1000000000ul)
            return -1;
        c = getc(f);
    }
    *x = v;
    return 0;
}

static int pnm_size(header *hd, unsigned long wh[2])
{
    fseek(hd->f, 2, SEEK_SET);
    if (pnm_number(hd->f, &wh[0]) != 0 || pnm_number(hd->f, &wh[1]) != 0)
        return broken(hd, "no PNM width and height");
    return DLTCAL_OK;
}

/* The next JPEG marker: fill bytes 0xFF before it skipped (JPEG allows
 * any number), then its code; -1 at the end, or at a byte that is not
 * 0xFF where a marker must be (libjpeg warns of "extraneous bytes" and
 * reads on, but OpenCV takes the warning for an error: so does this). */
static int jpeg_marker(FILE *f)
{
    int c = getc(f);
    if (c != 0xFF)
        return -1;
    while (c == 0xFF)
        c = getc(f);
    return c == EOF || c == 0 ? -1 : c;
}

/* Walk the markers to the first start-of-frame, as the decoder does:
 * fill bytes skipped, the markers that have no length (RSTn, TEM) stepped
 * over, the start of scan or the end before any frame an error. */
static int jpeg_size(header *hd, unsigned long wh[2])
{
    unsigned char m[7];
    fseek(hd->f, 2, SEEK_SET);
    for (int c; (c = jpeg_marker(hd->f)) >= 0;) {
        if ((c >= 0xD0 && c <= 0xD7) || c == 0x01)
            continue;
        if (c == 0xDA || c == 0xD9 || c == 0xD8 || fread(m, 1, 2, hd->f) != 2)
            break;
        const unsigned len = be16(m);
        if (c >= 0xC0 && c <= 0xCF && c != 0xC4 && c != 0xC8 && c != 0xCC) {
            if (len < 8 || fread(m, 1, 5, hd->f) != 5)
                break;
            wh[1] = be16(m + 1);
            wh[0] = be16(m + 3);
            return DLTCAL_OK;
        }
        if (len < 2 || fseek(hd->f, (long)len - 2, SEEK_CUR) != 0)
            break;
    }
    return broken(hd, "no JPEG start of frame");
}

/* BMP: the file header (14 bytes), then the DIB header: 12 bytes with
 * 16-bit sizes (OS/2 1.x), else 16 to 124 with 32-bit ones, the height
 * negative for a top-down image. */
static int bmp_size(header *hd, unsigned long wh[2])
{
    if (hd->got < 26)
        return broken(hd, "a truncated BMP header");
    const unsigned long dib = le32(hd->h + 14), pixels = le32(hd->h + 10);
    if (dib != 12 && (dib < 16 || dib > 124))
        return broken(hd, "an unknown BMP header size");
    if (14ull + dib > hd->size || pixels > hd->size)
        return broken(hd, "a BMP header or pixel offset beyond the end of the file");
    if (le32(hd->h + 2) > hd->size) /* 0 when the writer left it out */
        return broken(hd, "a truncated BMP file (shorter than its header says)");
    if (dib == 12) {
        wh[0] = le16(hd->h + 18);
        wh[1] = le16(hd->h + 20);
        return DLTCAL_OK;
    }
    const unsigned long w = le32(hd->h + 18), h = le32(hd->h + 22);
    if (w & 0x80000000ul)
        return broken(hd, "a negative BMP width");
    wh[0] = w;
    wh[1] = h & 0x80000000ul ? 0xFFFFFFFFul - h + 1 : h; /* |h|; 2^31 stays huge */
    return DLTCAL_OK;
}

/* A TIFF's number of n bytes (2 or 4) in its byte order. */
static unsigned long tiff_number(const header *hd, const unsigned char *p, int n)
{
    const int le = hd->h[0] == 'I';
    if (n == 2)
        return le ? le16(p) : be16(p);
    return le ? le32(p) : be32(p);
}

/* TIFF (both byte orders): ImageWidth (256) and ImageLength (257), SHORT
 * or LONG, from the first IFD. */
static int tiff_size(header *hd, unsigned long wh[2])
{
    if (hd->got < 8)
        return broken(hd, "a truncated TIFF header");
    const unsigned long ifd = tiff_number(hd, hd->h + 4, 4);
    unsigned char e[12];
    if (ifd < 8 || ifd + 2ull > hd->size)
        return broken(hd, "a TIFF IFD offset beyond the end of the file");
    if (fseek(hd->f, (long)ifd, SEEK_SET) != 0 || fread(e, 1, 2, hd->f) != 2)
        return broken(hd, "a truncated TIFF IFD");
    const unsigned long count = tiff_number(hd, e, 2);
    if (ifd + 2ull + 12ull * count + 4 > hd->size) /* and the next IFD's offset */
        return broken(hd, "a TIFF IFD that runs beyond the end of the file");
    int found = 0;
    for (unsigned long k = 0; k < count && found != 3; k++) {
        if (fread(e, 1, 12, hd->f) != 12)
            return broken(hd, "a truncated TIFF IFD");
        const unsigned long tag = tiff_number(hd, e, 2), type = tiff_number(hd, e + 2, 2);
        if (tag != 256 && tag != 257)
            continue;
        if ((type != 3 && type != 4) || tiff_number(hd, e + 4, 4) != 1)
            return broken(hd, "a TIFF ImageWidth or ImageLength that is not one SHORT "
                              "or LONG");
        wh[tag - 256] = tiff_number(hd, e + 8, type == 3 ? 2 : 4);
        found |= 1 << (tag - 256);
    }
    if (found != 3)
        return broken(hd, "no TIFF ImageWidth and ImageLength in the first IFD");
    return DLTCAL_OK;
}

/* The reader of hd's format: DLTCAL_OK with wh, DLTCAL_EPARSE (reported),
 * or DLTCAL_EUNSUPPORTED (none of the formats). */
static int read_size(header *hd, unsigned long wh[2])
{
    const unsigned char *h = hd->h;
    if (hd->got >= 24 && !memcmp(h, "\x89PNG\r\n\x1a\n", 8) && !memcmp(h + 12, "IHDR", 4)) {
        wh[0] = be32(h + 16);
        wh[1] = be32(h + 20);
        return DLTCAL_OK;
    }
    if (hd->got >= 3 && h[0] == 'P' && memchr("2356", h[1], 4))
        return pnm_size(hd, wh);
    if (hd->got >= 4 && h[0] == 0xFF && h[1] == 0xD8)
        return jpeg_size(hd, wh);
    if (hd->got >= 2 && h[0] == 'B' && h[1] == 'M')
        return bmp_size(hd, wh);
    if (hd->got >= 4 && (!memcmp(h, "II*\0", 4) || !memcmp(h, "MM\0*", 4)))
        return tiff_size(hd, wh);
    if (hd->got >= 4 && (!memcmp(h, "II+\0", 4) || !memcmp(h, "MM\0+", 4)))
        return dltcal__fail(hd->err, DLTCAL_EUNSUPPORTED, hd->path, 0,
                            "a BigTIFF image: give its size");
    return dltcal__fail(hd->err, DLTCAL_EUNSUPPORTED, hd->path, 0,
                        "not a PNG, JPEG, PGM, BMP or TIFF image");
}

int dltcal__image_header(const char *path, unsigned long *width, unsigned long *height,
                         dltcal_error *err)
{
    struct stat sb;
    if (stat(path, &sb) != 0)
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot open: %s", strerror(errno));
    if (!S_ISREG(sb.st_mode)) /* a FIFO would block the read */
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "not a regular file");
    header hd = {fopen(path, "rb"), path, {0}, 0, (unsigned long long)sb.st_size, err};
    if (!hd.f)
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot open: %s", strerror(errno));
    hd.got = fread(hd.h, 1, sizeof hd.h, hd.f);
    unsigned long wh[2] = {0, 0};
    const int st = read_size(&hd, wh);
    fclose(hd.f);
    if (st != DLTCAL_OK)
        return st;
    if (wh[0] == 0 || wh[1] == 0)
        return dltcal__fail(err, DLTCAL_EPARSE, path, 0,
                            "a broken image header: %lu x %lu pixels", wh[0], wh[1]);
    *width = wh[0];
    *height = wh[1];
    return DLTCAL_OK;
}

int dltcal_image_size(const char *path, unsigned *width, unsigned *height,
                      dltcal_error *err)
{
    unsigned long w, h;
    const int st = dltcal__image_header(path, &w, &h, err);
    if (st != DLTCAL_OK)
        return st;
    if (w > DLTCAL_MAX_IMAGE_PIXELS / h)
        return dltcal__fail(err, DLTCAL_EPARSE, path, 0,
                            "the header claims %lu x %lu pixels, more than "
                            "DLTCAL_MAX_IMAGE_PIXELS (%lu)", w, h,
                            (unsigned long)DLTCAL_MAX_IMAGE_PIXELS);
    *width = (unsigned)w;
    *height = (unsigned)h;
    return DLTCAL_OK;
}
