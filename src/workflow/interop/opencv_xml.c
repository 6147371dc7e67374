/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_opencv_xml.c: OpenCV's FileStorage XML, read. A small, strict reader
 * of the subset cv::FileStorage writes (persistence_xml.cpp): an optional
 * <?xml version="1.0" ...?> line, one <opencv_storage> element, elements
 * whose only attribute is type_id, either text or child elements (never
 * both), comments between elements (where cv::FileStorage::writeComment()
 * puts them). CDATA, DOCTYPE, processing instructions, entity references
 * (&...;) and comments inside text are refused by name: OpenCV writes
 * none of them in the fields dltcal reads, and a reader that skips or
 * expands them could be made to read what no one sees in the file. The whole file is first parsed into a flat tree of nodes
 * (pointers into the text), then the fields are looked up by name. */
#include <stdlib.h>
#include <string.h>

#include "interop/fmt.h"

/* How deep elements nest: opencv_storage, a matrix, its fields; more is
 * allowed for the fields dltcal skips (OpenCV's sequences of maps). */
#define XML_MAX_DEPTH 16

typedef struct {
    const char *tag, *type, *text; /* type: type_id's value or NULL; text: NULL
                                      when the element has children */
    size_t taglen, typelen, textlen;
    long line;
    size_t child, next; /* 0: none (node 0 is opencv_storage, nobody's child) */
} xnode;

typedef struct {
    const char *s, *name; /* the cursor, the file's name */
    long line;
    xnode *v;
    size_t n, cap;
    dltcal_error *err;
} xml;

/* Refuse at the cursor's line; say so when no '>' follows (truncated). */
static int bad(xml *x, const char *what)
{
    return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->line, "not OpenCV's XML: %s%s",
                        what, strchr(x->s, '>') ? "" : " (the file ends before another '>')");
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

static void skip_space(xml *x)
{
    for (; is_space(*x->s); x->s++)
        x->line += *x->s == '\n';
}

/* Step over the literal lit, or fail. */
static int expect(xml *x, const char *lit)
{
    size_t k = strlen(lit);
    if (strncmp(x->s, lit, k) != 0) {
        char what[64];
        snprintf(what, sizeof what, "expected '%s'", lit);
        return bad(x, what);
    }
    x->s += k;
    return DLTCAL_OK;
}

/* A tag or attribute name: [A-Za-z_][A-Za-z0-9_.-]*; its length or 0. */
static size_t name_len(const char *s)
{
    size_t k = 0;
#define XML_NAME_CHAR(c, first)                                                        \
    (((c) >= 'a' && (c) <= 'z') || ((c) >= 'A' && (c) <= 'Z') || (c) == '_' ||         \
     (!(first) && (((c) >= '0' && (c) <= '9') || (c) == '.' || (c) == '-')))
    while (XML_NAME_CHAR(s[k], k == 0))
        k++;
#undef XML_NAME_CHAR
    return k;
}

/* What follows '<' when it is not an element or an end tag. */
static int refuse_markup(xml *x)
{
    if (strncmp(x->s, "<!--", 4) == 0)
        return bad(x, "a comment outside <opencv_storage>");
    if (strncmp(x->s, "<![CDATA[", 9) == 0)
        return bad(x, "a CDATA section (dltcal reads OpenCV's files, which have none)");
    if (x->s[1] == '!')
        return bad(x, "a DOCTYPE or other declaration (not read)");
    if (x->s[1] == '?')
        return bad(x, "a processing instruction (not read)");
    return bad(x, "expected an element name after '<'");
}

/* Text up to the next '<': no '&' (entities are not read). */
static int text(xml *x, const char **t, size_t *len)
{
    *t = x->s;
    for (; *x->s && *x->s != '<'; x->s++) {
        if (*x->s == '&')
            return bad(x, "an entity or character reference ('&'; not read)");
        x->line += *x->s == '\n';
    }
    if (!*x->s)
        return bad(x, "the file ends inside an element");
    *len = (size_t)(x->s - *t);
    return DLTCAL_OK;
}

/* The attributes of the start tag at the cursor: type_id="..." or none. */
static int attributes(xml *x, xnode *nd)
{
    for (;;) {
        const char *at = x->s;
        skip_space(x);
        if (*x->s == '>' || *x->s == '/')
            return DLTCAL_OK;
        size_t k = name_len(x->s);
        if (at == x->s || k == 0)
            return bad(x, "expected '>' or an attribute");
        if (k != 7 || strncmp(x->s, "type_id", 7) != 0 || nd->type)
            return bad(x, "an attribute other than one type_id");
        x->s += k;
        if (expect(x, "=\"") != DLTCAL_OK)
            return DLTCAL_EPARSE;
        nd->type = x->s;
        nd->typelen = strcspn(x->s, "\"<>&\n");
        x->s += nd->typelen;
        if (expect(x, "\"") != DLTCAL_OK)
            return DLTCAL_EPARSE;
    }
}

static int element(xml *x, size_t *out, int depth);

/* A comment at the cursor ("<!--"), where OpenCV's writeComment() puts
 * them: between elements. Without "--" inside, as XML requires. */
static int comment(xml *x)
{
    const char *end = strstr(x->s + 4, "--");
    if (!end)
        return bad(x, "an unterminated comment");
    if (end[2] != '>')
        return bad(x, "'--' inside a comment");
    for (; x->s < end + 3; x->s++)
        x->line += *x->s == '\n';
    return DLTCAL_OK;
}

/* The children of node i, and comments between them, up to "</". */
static int children(xml *x, size_t i, int depth)
{
    size_t last = 0;
    while (x->s[1] != '/') {
        int st;
        if (strncmp(x->s, "<!--", 4) == 0) {
            st = comment(x);
        } else {
            size_t c;
            st = element(x, &c, depth + 1);
            if (st == DLTCAL_OK)
                *(last ? &x->v[last].next : &x->v[i].child) = c;
            last = c;
        }
        if (st != DLTCAL_OK)
            return st;
        skip_space(x);
        if (*x->s != '<')
            return *x->s ? bad(x, "text and elements mixed in one element")
                         : bad(x, "the file ends inside an element");
    }
    return DLTCAL_OK;
}

/* The content of node i up to its end tag: text or elements, then </tag>. */
static int content(xml *x, size_t i, int depth)
{
    const char *t;
    size_t len = 0;
    int st = text(x, &t, &len);
    int blank = st == DLTCAL_OK && strspn(t, " \t\r\n") >= len;
    if (st == DLTCAL_OK && x->s[1] != '/' && !blank)
        return bad(x, strncmp(x->s, "<!--", 4) == 0 ? "a comment inside text (not read)"
                                                    : "text and elements mixed in one element");
    if (st == DLTCAL_OK && x->s[1] != '/') {
        st = children(x, i, depth);
    } else if (st == DLTCAL_OK) {
        x->v[i].text = t;
        x->v[i].textlen = len;
    }
    if (st == DLTCAL_OK)
        st = expect(x, "</");
    if (st == DLTCAL_OK && (name_len(x->s) != x->v[i].taglen ||
                            strncmp(x->s, x->v[i].tag, x->v[i].taglen) != 0))
        return bad(x, "an end tag that does not match its start tag");
    if (st == DLTCAL_OK) {
        x->s += x->v[i].taglen;
        skip_space(x);
        st = expect(x, ">");
    }
    return st;
}

/* One element at the cursor ('<' of its start tag) into node *out. */
static int element(xml *x, size_t *out, int depth)
{
    if (depth > XML_MAX_DEPTH)
        return bad(x, "elements nested too deep");
    if (dltcal__reserve((void **)&x->v, &x->cap, x->n + 1, sizeof *x->v) != 0)
        return dltcal__fail(x->err, DLTCAL_ENOMEM, x->name, x->line, "out of memory");
    size_t i = *out = x->n++;
    xnode *nd = &x->v[i];
    memset(nd, 0, sizeof *nd);
    nd->line = x->line;
    if (*x->s != '<' || !(nd->taglen = name_len(x->s + 1)))
        return *x->s == '<' ? refuse_markup(x) : bad(x, "expected an element");
    nd->tag = ++x->s;
    x->s += nd->taglen;
    int st = attributes(x, nd);
    if (st == DLTCAL_OK && *x->s == '/') { /* <tag/>: empty text */
        x->v[i].text = x->s;
        return expect(x, "/>");
    }
    if (st == DLTCAL_OK)
        st = expect(x, ">");
    return st == DLTCAL_OK ? content(x, i, depth) : st;
}

/* The whole file: <?xml ...?>, <opencv_storage>...</opencv_storage>. */
static int parse(xml *x)
{
    skip_space(x);
    if (strncmp(x->s, "<?xml", 5) == 0 && is_space(x->s[5])) {
        const char *end = strstr(x->s, "?>");
        size_t k = end ? (size_t)(end - x->s) : 0;
        if (!end || memchr(x->s + 1, '<', k - 1) || memchr(x->s, '>', k) ||
            memchr(x->s, '\n', k))
            return bad(x, "an unterminated <?xml ...?> line");
        const char *v = strstr(x->s, "version=\"1.0\"");
        if (!v || v > end)
            return bad(x, "<?xml ...?> without version=\"1.0\"");
        x->s = end + 2;
        skip_space(x);
    }
    size_t root;
    if (x->s[0] == '<' && (x->s[1] == '!' || x->s[1] == '?'))
        return refuse_markup(x);
    if (strncmp(x->s, "<opencv_storage", 15) != 0)
        return bad(x, "expected <opencv_storage>");
    int st = element(x, &root, 1);
    if (st == DLTCAL_OK && x->v[root].taglen != 14)
        return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->v[root].line,
                            "not OpenCV's XML: expected <opencv_storage>");
    if (st == DLTCAL_OK && (x->v[root].type || !x->v[root].child))
        return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->v[root].line,
                            "opencv_storage: expected elements, and no type_id");
    if (st == DLTCAL_OK)
        skip_space(x);
    if (st == DLTCAL_OK && *x->s)
        return bad(x, "more after </opencv_storage>");
    return st;
}

/* ---- the fields --------------------------------------------------------- */

/* The child key of node p (*out; 0 when absent and optional). */
static int get(xml *x, size_t p, const char *key, int required, size_t *out)
{
    const size_t k = strlen(key);
    *out = 0;
    for (size_t c = x->v[p].child; c; c = x->v[c].next) {
        if (x->v[c].taglen != k || strncmp(x->v[c].tag, key, k) != 0)
            continue;
        if (*out)
            return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->v[c].line,
                                "'%s' twice", key);
        *out = c;
    }
    if (!*out && required)
        return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->v[p].line, "%.*s: no '%s'",
                            (int)x->v[p].taglen, x->v[p].tag, key);
    return DLTCAL_OK;
}

/* The whitespace-separated numbers of node i's text into v[max]; *n. A
 * refusal names the line of the number. */
static int numbers(xml *x, size_t i, const char *what, double *v, size_t max, size_t *n)
{
    const xnode *nd = &x->v[i];
    const char *s = nd->text, *end = s ? s + nd->textlen : s;
    if (!s)
        return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, nd->line,
                            "%s: elements where numbers were expected", what);
    long line = nd->line;
    for (*n = 0;; ++*n) {
        for (; s < end && is_space(*s); s++)
            line += *s == '\n';
        const char *t = s;
        while (t < end && !is_space(*t))
            t++;
        if (s == end)
            return DLTCAL_OK;
        if (*n == max)
            return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, line,
                                "%s: more than %zu numbers", what, max);
        if (dltcal__fmt_number(s, t, &v[*n]) != 0)
            return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, line,
                                "%s: not a finite number (number %zu)", what, *n + 1);
        s = t;
    }
}

/* A positive whole number (an image size, a matrix's rows or cols). */
static int size(xml *x, size_t p, const char *key, unsigned *u)
{
    size_t i, n;
    double v;
    int st = get(x, p, key, 1, &i);
    if (st == DLTCAL_OK)
        st = numbers(x, i, key, &v, 1, &n);
    if (st == DLTCAL_OK && !(n == 1 && v >= 1 && v <= 1e9 && v == (unsigned)v))
        st = dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->v[i].line,
                          "%s: not a positive whole number", key);
    if (st == DLTCAL_OK)
        *u = (unsigned)v;
    return st;
}

/* An opencv-matrix field of the root: rows, cols, dt d, data into v[max]. */
static int matrix(xml *x, const char *key, double *v, size_t max, size_t *n, long *line)
{
    size_t m, dt, data;
    unsigned rows, cols;
    int st = get(x, 0, key, 1, &m);
    if (st == DLTCAL_OK && !(x->v[m].type && x->v[m].typelen == 13 &&
                             strncmp(x->v[m].type, "opencv-matrix", 13) == 0))
        return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->v[m].line,
                            "%s: not type_id=\"opencv-matrix\"", key);
    if (st == DLTCAL_OK)
        st = size(x, m, "rows", &rows);
    if (st == DLTCAL_OK)
        st = size(x, m, "cols", &cols);
    if (st == DLTCAL_OK)
        st = get(x, m, "dt", 1, &dt);
    if (st == DLTCAL_OK && !(x->v[dt].text && x->v[dt].textlen == 1 && *x->v[dt].text == 'd'))
        return dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->v[dt].line,
                            "%s: dt is not d (dltcal reads doubles)", key);
    if (st == DLTCAL_OK)
        st = get(x, m, "data", 1, &data);
    if (st == DLTCAL_OK)
        st = numbers(x, data, key, v, max, n);
    if (st == DLTCAL_OK && (size_t)rows * cols != *n)
        st = dltcal__fail(x->err, DLTCAL_EPARSE, x->name, x->v[data].line,
                          "%s: %u x %u, but %zu numbers", key, rows, cols, *n);
    if (st == DLTCAL_OK)
        *line = x->v[m].line;
    return st;
}

int dltcal__cvxml_read(const char *text, const char *name, dltcal_xcamera *c,
                       dltcal_error *err)
{
    xml x = {text, name, 1, NULL, 0, 0, err};
    double K[9], d[DLTCAL__CV_MAXDIST];
    size_t nk, nd;
    long lk, ld;
    int st = parse(&x);
    if (st == DLTCAL_OK)
        st = size(&x, 0, "image_width", &c->imagersize[0]);
    if (st == DLTCAL_OK)
        st = size(&x, 0, "image_height", &c->imagersize[1]);
    if (st == DLTCAL_OK)
        st = matrix(&x, "camera_matrix", K, 9, &nk, &lk);
    if (st == DLTCAL_OK)
        st = matrix(&x, "distortion_coefficients", d, DLTCAL__CV_MAXDIST, &nd, &ld);
    free(x.v);
    if (st == DLTCAL_OK)
        st = dltcal__cv_camera(name, lk, K, nk, ld, d, nd, c, err);
    return st;
}

int dltcal__cvxml_is(const char *text)
{
    return text[strspn(text, " \t\r\n")] == '<';
}
