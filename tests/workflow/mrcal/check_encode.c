/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_encode.c: the containers of mrcal's optimization_inputs
 * (src/workflow/mrcal/: npy.c, zipstore.c, base85.c, optinputs.c) are byte
 * for byte what numpy and Python write: .npy headers as numpy 1.24 writes
 * them, CRC-32 check values, base85 against Python's base64.b85encode
 * (vectors printed by it, and a seeded random round trip through
 * base64.b85decode in Debian's python3), the zip's records; and
 * dltcal_optimization_inputs()'s observations decode to the views
 * (outliers and missing corners at weight -1), and its errors. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mrcal/encode.h"
#include "testutil.h"

START_TEST(test_npy_header)
{
    /* np.save(f, np.zeros((2, 3))), np.save(f, np.array(True)), first bytes */
    static const char want_f8[] = "\x93NUMPY\x01\x00v\x00{'descr': '<f8', 'fortran_order': "
                                  "False, 'shape': (2, 3), }";
    static const char want_b1[] = "\x93NUMPY\x01\x00v\x00{'descr': '|b1', 'fortran_order': "
                                  "False, 'shape': (), }";
    static const char want_i4[] = "\x93NUMPY\x01\x00v\x00{'descr': '<i4', 'fortran_order': "
                                  "False, 'shape': (5,), }";
    const double zeros[6] = {0};
    const size_t shape[2] = {2, 3}, five = 5;
    const unsigned char yes = 1;
    const int32_t ints[5] = {0};
    dltcal__bytes b = {0};
    dltcal__npy(&b, "<f8", 2, shape, zeros, sizeof zeros);
    ck_assert(!b.failed);
    ck_assert_uint_eq(b.n, 128 + sizeof zeros);
    ck_assert(memcmp(b.p, want_f8, sizeof want_f8 - 1) == 0);
    for (size_t k = sizeof want_f8 - 1; k < 127; k++)
        ck_assert_int_eq(b.p[k], ' ');
    ck_assert_int_eq(b.p[127], '\n');
    b.n = 0;
    dltcal__npy(&b, "|b1", 0, NULL, &yes, 1);
    ck_assert_uint_eq(b.n, 129);
    ck_assert(memcmp(b.p, want_b1, sizeof want_b1 - 1) == 0);
    ck_assert_int_eq(b.p[127], '\n');
    ck_assert_int_eq(b.p[128], 1);
    b.n = 0;
    dltcal__npy(&b, "<i4", 1, &five, ints, sizeof ints);
    ck_assert_uint_eq(b.n, 128 + sizeof ints);
    ck_assert(memcmp(b.p, want_i4, sizeof want_i4 - 1) == 0);
    free(b.p);
}
END_TEST

START_TEST(test_crc32)
{
    /* the CRC-32 check value, and zlib.crc32 of the fox */
    ck_assert_uint_eq(dltcal__crc32(0, "123456789", 9), 0xCBF43926u);
    const char *fox = "The quick brown fox jumps over the lazy dog";
    ck_assert_uint_eq(dltcal__crc32(0, fox, strlen(fox)), 0x414FA339u);
    ck_assert_uint_eq(dltcal__crc32(dltcal__crc32(0, fox, 10), fox + 10, strlen(fox) - 10),
                      0x414FA339u);
    ck_assert_uint_eq(dltcal__crc32(0, "", 0), 0);
}
END_TEST

START_TEST(test_base85_vectors)
{
    /* base64.b85encode of each input */
    static const struct {
        const char *in;
        size_t n;
        const char *out;
    } v[] = {
        {"", 0, ""},
        {"a", 1, "VE"},
        {"ab", 2, "VPX"},
        {"abc", 3, "VPaz"},
        {"abcd", 4, "VPa!s"},
        {"abcde", 5, "VPa!sWd"},
        {"\x00\x01\x02\x03\x04\x05\x06\x07\x08", 9, "009C61O)~M2m"},
        {"\xff\xff\xff\xff", 4, "|NsC0"},
        {"\x00\x00\x00\x00", 4, "00000"},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        dltcal__bytes b = {0};
        dltcal__base85(&b, (const unsigned char *)v[i].in, v[i].n);
        ck_assert_uint_eq(b.n, strlen(v[i].out));
        ck_assert(b.n == 0 || memcmp(b.p, v[i].out, b.n) == 0);
        free(b.p);
    }
}
END_TEST

/* Random bytes of every length 0..299 encoded here and decoded by Python's
 * base64.b85decode; python prints the bytes back in hex. */
START_TEST(test_base85_python)
{
    char path[] = "/tmp/check_encoders_XXXXXX";
    int fd = mkstemp(path);
    ck_assert(fd >= 0);
    FILE *f = fdopen(fd, "w");
    tu_rng r;
    tu_seed(&r, 85);
    unsigned char data[300];
    for (size_t n = 0; n < sizeof data; n++) {
        for (size_t k = 0; k < n; k++)
            data[k] = (unsigned char)tu_index(&r, 256);
        dltcal__bytes b = {0};
        dltcal__base85(&b, data, n);
        fprintf(f, "%.*s ", (int)b.n, b.n ? (const char *)b.p : "");
        for (size_t k = 0; k < n; k++)
            fprintf(f, "%02x", data[k]);
        fprintf(f, "\n");
        free(b.p);
    }
    fclose(f);
    char cmd[512];
    snprintf(cmd, sizeof cmd,
             "/usr/bin/python3 -c 'import base64,sys\n"
             "bad=0\n"
             "for l in open(sys.argv[1]):\n"
             "  e,_,h=l.rstrip(\"\\n\").partition(\" \")\n"
             "  bad+=base64.b85decode(e).hex()!=h\n"
             "sys.exit(bad!=0)' %s",
             path);
    const int st = system(cmd);
    remove(path);
    ck_assert_int_eq(st, 0);
}
END_TEST

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

START_TEST(test_zip_records)
{
    dltcal__bytes out = {0};
    dltcal__zip z = {&out, {0}, 0};
    dltcal__zip_add(&z, "a.npy", "123456789", 9);
    dltcal__zip_add(&z, "bc.npy", "", 0);
    dltcal__zip_end(&z);
    ck_assert(!out.failed);
    /* local header 30 + name + data each, central 46 + name each, end 22 */
    const size_t local = 30 + 5 + 9 + 30 + 6, central = 46 + 5 + 46 + 6;
    ck_assert_uint_eq(out.n, local + central + 22);
    ck_assert_uint_eq(le32(out.p), 0x04034b50u);
    ck_assert_uint_eq(le32(out.p + 14), 0xCBF43926u);        /* its CRC */
    ck_assert_uint_eq(le32(out.p + 18), 9);                  /* sizes */
    ck_assert(memcmp(out.p + 30, "a.npy123456789", 14) == 0); /* stored */
    ck_assert_uint_eq(le32(out.p + 44), 0x04034b50u);
    ck_assert_uint_eq(le32(out.p + local), 0x02014b50u);
    ck_assert_uint_eq(le32(out.p + local + 42), 0);          /* offset of entry 0 */
    ck_assert_uint_eq(le32(out.p + local + 46 + 5 + 42), 44); /* of entry 1 */
    const unsigned char *end = out.p + local + central;
    ck_assert_uint_eq(le32(end), 0x06054b50u);
    ck_assert_int_eq(end[10], 2);                            /* entries */
    ck_assert_uint_eq(le32(end + 12), central);
    ck_assert_uint_eq(le32(end + 16), local);
    free(out.p);
}
END_TEST

/* A 3 x 2 grid seen twice: view 0 lacks corner 5 and has an outlier at 1;
 * view 1 failed (left out). */
START_TEST(test_inputs_observations)
{
    static const dltcal_point3 world[5] = {{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {0, 0.5, 0},
                                           {0.5, 0.5, 0}};
    static const dltcal_point2 image[5] = {{10, 20}, {11, 21}, {12, 22}, {13, 23}, {14, 24}};
    static const double weight[5] = {1, 0.5, 0.25, 1, 2};
    unsigned char outlier[5] = {0, 1, 0, 0, 0};
    dltcal_lens_view v[2];
    memset(v, 0, sizeof v);
    v[0].n = v[1].n = 5;
    v[0].world = v[1].world = world;
    v[0].image = v[1].image = image;
    v[0].weight = weight;
    v[0].outlier = outlier;
    v[0].pose.R[0][0] = v[0].pose.R[1][1] = v[0].pose.R[2][2] = 1;
    v[0].pose.t[2] = 3;
    v[1].status = DLTCAL_ETOOFEW;
    double intr[4] = {100, 100, 50, 40};
    dltcal_model m = {"LENSMODEL_PINHOLE", 4, intr, {0}, {100, 80}};
    const dltcal_board_solve s = {2, v, 3, 2, 0.5, 0};
    char *text = NULL;
    size_t len = 0;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, &len, &err), DLTCAL_OK);
    ck_assert_uint_eq(len, strlen(text));
    unsigned char *zip = malloc(len);
    const size_t n = tu_b85decode(text, zip);
    size_t dlen = 0;
    const unsigned char *d = tu_zip_entry(zip, n, "observations_board.npy", &dlen);
    ck_assert(d != NULL);
    ck_assert_uint_eq(dlen, 128 + 6 * 3 * sizeof(double)); /* one frame of 2 x 3 */
    char header[80];
    snprintf(header, sizeof header, "{'descr': '%cf8', 'fortran_order': False, "
             "'shape': (1, 2, 3, 3), }", dltcal__npy_order());
    ck_assert(memcmp(d + 10, header, strlen(header)) == 0);
    double obs[18];
    memcpy(obs, d + 128, sizeof obs);
    const double want[18] = {10, 20, 1, 11, 21, -1, 12, 22, 0.25,
                             13, 23, 1, 14, 24, 2,  -1, -1, -1};
    for (int k = 0; k < 18; k++)
        ck_assert(obs[k] == want[k]);
    ck_assert(tu_zip_entry(zip, n, "frames_rt_toref.npy", &dlen) != NULL);
    ck_assert_uint_eq(dlen, 128 + 6 * sizeof(double));
    free(zip);
    dltcal_free(text);
}
END_TEST

START_TEST(test_inputs_errors)
{
    static const dltcal_point3 off[1] = {{0.25, 0, 0}}, twice[2] = {{0, 0, 0}, {0, 0, 0}};
    static const dltcal_point2 image[2] = {{1, 2}, {3, 4}};
    dltcal_lens_view v;
    memset(&v, 0, sizeof v);
    v.n = 1;
    v.world = off;
    v.image = image;
    double intr[4] = {100, 100, 50, 40};
    dltcal_model m = {"LENSMODEL_PINHOLE", 4, intr, {0}, {100, 80}};
    dltcal_board_solve s = {1, &v, 3, 2, 0.5, 0};
    char *text = NULL;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, NULL, &err),
                     DLTCAL_EUNSUPPORTED);
    ck_assert(strstr(err.message, "not a corner") != NULL);
    ck_assert(text == NULL);
    v.world = twice;
    v.n = 2;
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, NULL, &err),
                     DLTCAL_EUNSUPPORTED);
    ck_assert(strstr(err.message, "two points") != NULL);
    unsigned char outlier[2] = {1, 0}; /* a duplicate after an outlier, too */
    v.outlier = outlier;
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, NULL, &err),
                     DLTCAL_EUNSUPPORTED);
    ck_assert(strstr(err.message, "two points") != NULL);
    v.outlier = NULL;
    const double zero[1] = {0};
    v.world = twice;
    v.n = 1;
    v.weight = zero;
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, NULL, &err),
                     DLTCAL_EUNSUPPORTED);
    ck_assert(strstr(err.message, "takes for an outlier") != NULL);
    v.weight = NULL;
    v.status = DLTCAL_ETOOFEW;
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, NULL, &err), DLTCAL_EINVAL);
    v.status = DLTCAL_OK;
    s.spacing = NAN;
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, NULL, &err), DLTCAL_EINVAL);
    s.spacing = 0.5;
    intr[0] = INFINITY;
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, NULL, &err), DLTCAL_EINVAL);
    intr[0] = 100;
    ck_assert_int_eq(dltcal_optimization_inputs(&m, NULL, &text, NULL, &err), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_optimization_inputs(&m, &s, &text, NULL, &err), DLTCAL_OK);
    dltcal_free(text);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("encoders");
    TCase *tc = tcase_create("encoders");
    tcase_add_test(tc, test_npy_header);
    tcase_add_test(tc, test_crc32);
    tcase_add_test(tc, test_base85_vectors);
    tcase_add_test(tc, test_base85_python);
    tcase_add_test(tc, test_zip_records);
    tcase_add_test(tc, test_inputs_observations);
    tcase_add_test(tc, test_inputs_errors);
    suite_add_tcase(s, tc);
    return tu_run(s);
}
