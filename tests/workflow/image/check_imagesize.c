/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_imagesize.c: dltcal_image_size on BMP and TIFF headers written
 * here byte by byte (the BMP header kinds, TIFF in both byte orders with
 * SHORT and LONG sizes), every truncation of them, hostile headers
 * (offsets beyond the file, zero, negative and huge sizes, wrong TIFF
 * types), and files written by OpenCV (tests/workflow/image/imagesize_reference.py, when
 * python3-opencv is there) against the size cv2.imread reads back. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "dltcal_workflow.h"
#include "testutil.h"

#define PYTHON "/usr/bin/python3"

static char tmpdir[64];

static const char *write_file(const char *name, const unsigned char *b, size_t n)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(b, 1, n, f), n);
    ck_assert_int_eq(fclose(f), 0);
    return path;
}

static void put16(unsigned char *p, unsigned v, int big)
{
    p[big ? 0 : 1] = (unsigned char)(v >> 8);
    p[big ? 1 : 0] = (unsigned char)v;
}

static void put32(unsigned char *p, uint32_t v, int big)
{
    for (int k = 0; k < 4; k++)
        p[big ? 3 - k : k] = (unsigned char)(v >> (8 * k));
}

/* A BMP: file header, a DIB header of dib bytes (12: 16-bit sizes), 8
 * bytes of pixels. Returns its length. */
static size_t make_bmp(unsigned char *b, uint32_t dib, uint32_t w, uint32_t h)
{
    const size_t n = 14 + dib + 8;
    memset(b, 0, n);
    b[0] = 'B';
    b[1] = 'M';
    put32(b + 2, (uint32_t)n, 0);
    put32(b + 10, 14 + dib, 0);
    put32(b + 14, dib, 0);
    if (dib == 12) {
        put16(b + 18, w, 0);
        put16(b + 20, h, 0);
    } else {
        put32(b + 18, w, 0);
        put32(b + 22, h, 0);
    }
    return n;
}

/* A TIFF in byte order big (0: "II", 1: "MM"): 16 bytes of pixels, then
 * the first IFD at its end with BitsPerSample, ImageWidth (type tw),
 * Compression, ImageLength (type th), in that order. Returns its length. */
static size_t make_tiff(unsigned char *b, int big, unsigned tw, uint32_t w,
                        unsigned th, uint32_t h)
{
    memset(b, 0, 256);
    memcpy(b, big ? "MM\0*" : "II*\0", 4);
    const uint32_t ifd = 8 + 16;
    put32(b + 4, ifd, big);
    put16(b + ifd, 4, big);
    const unsigned tags[4] = {258, 256, 259, 257}, types[4] = {3, tw, 3, th};
    const uint32_t values[4] = {8, w, 1, h};
    for (int k = 0; k < 4; k++) {
        unsigned char *e = b + ifd + 2 + 12 * k;
        put16(e, tags[k], big);
        put16(e + 2, types[k], big);
        put32(e + 4, 1, big);
        if (types[k] == 3)
            put16(e + 8, values[k], big);
        else
            put32(e + 8, values[k], big);
    }
    return ifd + 2 + 4 * 12 + 4; /* and the next IFD's offset, 0 */
}

static void expect_size(const char *path, unsigned w, unsigned h)
{
    dltcal_error err = {0};
    unsigned gw = 0, gh = 0;
    const int st = dltcal_image_size(path, &gw, &gh, &err);
    ck_assert_msg(st == DLTCAL_OK, "%s: %s", path, err.message);
    ck_assert_msg(gw == w && gh == h, "%s: %u x %u, not %u x %u", path, gw, gh, w, h);
}

static void expect_refused(const char *path, int want, const char *words)
{
    dltcal_error err = {0};
    unsigned w = 7, h = 7;
    const int st = dltcal_image_size(path, &w, &h, &err);
    ck_assert_msg(st == want, "%s: %s (%s), not %s", path, dltcal_status_name(st),
                  err.message, dltcal_status_name(want));
    ck_assert_msg(strstr(err.message, words), "%s: \"%s\" does not say \"%s\"", path,
                  err.message, words);
    ck_assert(w == 7 && h == 7);
}

START_TEST(test_bmp)
{
    unsigned char b[256];
    expect_size(write_file("core.bmp", b, make_bmp(b, 12, 300, 200)), 300, 200);
    expect_size(write_file("info.bmp", b, make_bmp(b, 40, 640, 480)), 640, 480);
    /* top-down: a negative height */
    expect_size(write_file("down.bmp", b, make_bmp(b, 40, 640, (uint32_t)-480)), 640, 480);
    expect_size(write_file("v5.bmp", b, make_bmp(b, 124, 1, 1)), 1, 1);
    size_t n = make_bmp(b, 40, 5, 6);
    put32(b + 2, 0, 0); /* no file size: allowed */
    expect_size(write_file("nosize.bmp", b, n), 5, 6);
}
END_TEST

START_TEST(test_tiff)
{
    unsigned char b[256];
    for (int big = 0; big < 2; big++)
        for (unsigned tw = 3; tw <= 4; tw++)
            for (unsigned th = 3; th <= 4; th++) {
                char name[32];
                snprintf(name, sizeof name, "t%d%u%u.tif", big, tw, th);
                const uint32_t w = tw == 3 ? 65535 : 70000, h = th == 3 ? 1 : 3000;
                expect_size(write_file(name, b, make_tiff(b, big, tw, w, th, h)), w, h);
            }
}
END_TEST

/* Every truncation of every good file is refused (never a size). */
START_TEST(test_truncations)
{
    unsigned char b[256];
    size_t len[7];
    unsigned char files[7][256];
    len[0] = make_bmp(files[0], 12, 30, 20);
    len[1] = make_bmp(files[1], 40, 30, 20);
    len[2] = make_bmp(files[2], 124, 30, 20);
    for (int k = 0; k < 4; k++)
        len[3 + k] = make_tiff(files[3 + k], k & 1, 3 + (k >> 1), 30, 4, 20);
    for (int f = 0; f < 7; f++)
        for (size_t cut = 0; cut < len[f]; cut++) {
            memcpy(b, files[f], cut);
            const char *p = write_file("cut", b, cut);
            dltcal_error err = {0};
            unsigned w, h;
            const int st = dltcal_image_size(p, &w, &h, &err);
            ck_assert_msg(st == DLTCAL_EPARSE || st == DLTCAL_EUNSUPPORTED,
                          "file %d cut at %zu: %s", f, cut, dltcal_status_name(st));
            ck_assert(err.message[0]);
        }
}
END_TEST

START_TEST(test_hostile_bmp)
{
    unsigned char b[256];
    size_t n = make_bmp(b, 40, 30, 20);
    expect_refused(write_file("h.bmp", b, 20), DLTCAL_EPARSE, "truncated BMP header");
    put32(b + 14, 200, 0);
    expect_refused(write_file("h.bmp", b, n), DLTCAL_EPARSE, "unknown BMP header size");
    n = make_bmp(b, 40, 30, 20);
    put32(b + 10, 1u << 30, 0);
    expect_refused(write_file("h.bmp", b, n), DLTCAL_EPARSE, "beyond the end of the file");
    n = make_bmp(b, 40, 30, 20);
    put32(b + 2, 1u << 30, 0);
    expect_refused(write_file("h.bmp", b, n), DLTCAL_EPARSE, "truncated BMP file");
    n = make_bmp(b, 40, 0, 20);
    expect_refused(write_file("h.bmp", b, n), DLTCAL_EPARSE, "0 x 20 pixels");
    n = make_bmp(b, 12, 30, 0);
    expect_refused(write_file("h.bmp", b, n), DLTCAL_EPARSE, "30 x 0 pixels");
    n = make_bmp(b, 40, (uint32_t)-30, 20);
    expect_refused(write_file("h.bmp", b, n), DLTCAL_EPARSE, "negative BMP width");
    n = make_bmp(b, 40, 30, 0x80000000u); /* -2^31: |h| is 2^31 */
    expect_refused(write_file("h.bmp", b, n), DLTCAL_EPARSE, "DLTCAL_MAX_IMAGE_PIXELS");
    n = make_bmp(b, 40, 100000, 100000);
    expect_refused(write_file("h.bmp", b, n), DLTCAL_EPARSE, "100000 x 100000");
}
END_TEST

START_TEST(test_hostile_tiff)
{
    unsigned char b[256];
    for (int big = 0; big < 2; big++) {
        size_t n = make_tiff(b, big, 3, 30, 3, 20);
        put32(b + 4, 1u << 30, big);
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "IFD offset beyond");
        put32(b + 4, 0, big);
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "IFD offset beyond");
        n = make_tiff(b, big, 3, 30, 3, 20);
        put16(b + 24, 65535, big);
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "runs beyond the end");
        n = make_tiff(b, big, 5, 30, 3, 20); /* RATIONAL */
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "not one SHORT or LONG");
        n = make_tiff(b, big, 3, 30, 3, 20);
        put32(b + 24 + 2 + 12 + 4, 2, big); /* ImageWidth's count */
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "not one SHORT or LONG");
        n = make_tiff(b, big, 3, 30, 3, 20);
        put16(b + 24 + 2 + 36, 273, big); /* ImageLength becomes StripOffsets */
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "no TIFF ImageWidth");
        n = make_tiff(b, big, 4, 0, 4, 20);
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "0 x 20 pixels");
        n = make_tiff(b, big, 4, 0xFFFFFFFFu, 4, 0xFFFFFFFFu);
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "DLTCAL_MAX_IMAGE_PIXELS");
        n = make_tiff(b, big, 4, 1u << 15, 4, (1u << 13) + 1); /* just over 2^28 */
        expect_refused(write_file("h.tif", b, n), DLTCAL_EPARSE, "DLTCAL_MAX_IMAGE_PIXELS");
        n = make_tiff(b, big, 4, 1u << 15, 4, 1u << 13); /* 2^28 exactly */
        expect_size(write_file("h.tif", b, n), 1u << 15, 1u << 13);
        n = make_tiff(b, big, 3, 30, 3, 20);
        b[big ? 3 : 2] = 43;
        expect_refused(write_file("h.tif", b, n), DLTCAL_EUNSUPPORTED, "BigTIFF");
    }
}
END_TEST

/* OpenCV's own files, JPEGs with fill and stray bytes before their
 * markers (issue 23, item 7: refused as "no JPEG start of frame", read by
 * cv2 and FreeImage), and every image of the test data and the fuzz
 * corpus: the size cv2.imread reads back. */
START_TEST(test_opencv_files)
{
    char cmd[1024], path[1024], line[1100];
    snprintf(cmd, sizeof cmd, "%s tests/workflow/image/imagesize_reference.py %s "
             "tests/fuzz/corpus/imagesize tests/data '%s'", PYTHON, tmpdir, tu_data_dir());
    ck_assert_msg(system(cmd) == 0, "%s failed", cmd);
    snprintf(path, sizeof path, "%s/manifest.txt", tmpdir);
    FILE *f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    unsigned w, h, count = 0, kinds = 0, padded = 0, found = 0;
    int at = 0;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = 0;
        at = 0;
        const int refused = sscanf(line, "- - %n", &at) == 0 && at > 0;
        if (!refused && sscanf(line, "%u %u %n", &w, &h, &at) != 2)
            continue;
        const char *name = line + at;
        if (name[0] == '/')
            snprintf(path, sizeof path, "%s", name);
        else
            snprintf(path, sizeof path, "%s/%s", tmpdir, name);
        if (refused)
            expect_refused(path, DLTCAL_EPARSE, "no JPEG start of frame");
        else
            expect_size(path, w, h);
        kinds |= strstr(name, ".bmp") ? 1u : strstr(name, ".tif") ? 2u : 4u;
        padded += strstr(name, "fill") || strstr(name, "stray");
        found += name[0] == '/';
        count++;
    }
    fclose(f);
    ck_assert_uint_ge(count, 50);
    ck_assert_uint_eq(kinds, 7);
    ck_assert_uint_eq(padded, 3);
    printf("  imagesize: %u images as cv2 reads them, %u of them found in the test data\n",
           count, found);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("imagesize");
    TCase *tc = tcase_create("imagesize");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_bmp);
    tcase_add_test(tc, test_tiff);
    tcase_add_test(tc, test_truncations);
    tcase_add_test(tc, test_hostile_bmp);
    tcase_add_test(tc, test_hostile_tiff);
    if (system(PYTHON " -c 'import cv2' 2> /dev/null") == 0)
        tcase_add_test(tc, test_opencv_files);
    else
        tu_skip("imagesize: OpenCV's BMP, TIFF, PNG, JPEG files (" PYTHON
                " has no cv2: python3-opencv)");
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/dltcal-imagesize-XXXXXX");
    if (!mkdtemp(tmpdir))
        return 1;
    const int st = tu_run(suite());
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
    return system(cmd) == 0 ? st : 1;
}
