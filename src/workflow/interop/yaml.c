/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_yaml.c: YAML documents through libyaml, and their fields as
 * numbers, for the OpenCV, ROS and Kalibr readers. */
#include <string.h>

#include "interop/fmt.h"

/* The nesting of text's collections, event by event, up to
 * DLTCAL_MAX_YAML_DEPTH: libyaml's loader takes time quadratic in the
 * depth (100 KB of '[' took 5 s), its event parser stops here at once.
 * Returns DLTCAL_OK (or a parse error, which the load names), or
 * DLTCAL_EPARSE past the limit. */
static int depth_ok(const char *text, size_t len, const char *name, dltcal_error *err)
{
    yaml_parser_t p;
    yaml_event_t e;
    if (!yaml_parser_initialize(&p))
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    int depth = 0, st = DLTCAL_OK;
    while (yaml_parser_parse(&p, &e)) {
        const yaml_event_type_t type = e.type;
        const long line = (long)e.start_mark.line + 1;
        yaml_event_delete(&e);
        depth += type == YAML_SEQUENCE_START_EVENT || type == YAML_MAPPING_START_EVENT;
        depth -= type == YAML_SEQUENCE_END_EVENT || type == YAML_MAPPING_END_EVENT;
        if (depth > DLTCAL_MAX_YAML_DEPTH) {
            st = dltcal__fail(err, DLTCAL_EPARSE, name, line,
                              "nested deeper than %d (DLTCAL_MAX_YAML_DEPTH): not a camera "
                              "file", DLTCAL_MAX_YAML_DEPTH);
            break;
        }
        if (type == YAML_STREAM_END_EVENT)
            break;
    }
    yaml_parser_delete(&p);
    return st;
}

int dltcal__yaml_load(dltcal__yaml *y, const char *text, size_t len, const char *name,
                      dltcal_error *err)
{
    yaml_parser_t p;
    y->name = name;
    memset(&y->doc, 0, sizeof y->doc);
    int st = depth_ok(text, len, name, err);
    if (st != DLTCAL_OK)
        return st;
    if (!yaml_parser_initialize(&p))
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    if (!yaml_parser_load(&p, &y->doc)) {
        int st = p.error == YAML_MEMORY_ERROR ? DLTCAL_ENOMEM : DLTCAL_EPARSE;
        long line = (long)p.problem_mark.line + 1;
        dltcal__fail(err, st, name, line, "not YAML: %s%s%s",
                     p.problem ? p.problem : "unreadable", p.context ? " " : "",
                     p.context ? p.context : "");
        yaml_parser_delete(&p);
        return st;
    }
    yaml_parser_delete(&p);
    return DLTCAL_OK;
}

void dltcal__yaml_free(dltcal__yaml *y)
{
    yaml_document_delete(&y->doc);
}

yaml_node_t *dltcal__yaml_root(dltcal__yaml *y)
{
    return yaml_document_get_root_node(&y->doc);
}

long dltcal__yaml_line(const yaml_node_t *node)
{
    return node ? (long)node->start_mark.line + 1 : 0;
}

const char *dltcal__yaml_text(yaml_node_t *node)
{
    if (!node || node->type != YAML_SCALAR_NODE)
        return NULL;
    return (const char *)node->data.scalar.value;
}

int dltcal__yaml_get(dltcal__yaml *y, yaml_node_t *map, const char *key, int required,
                     yaml_node_t **out, dltcal_error *err)
{
    *out = NULL;
    if (!map || map->type != YAML_MAPPING_NODE)
        return dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(map),
                            "expected a mapping with '%s'", key);
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start;
         p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(&y->doc, p->key);
        const char *t = dltcal__yaml_text(k);
        if (!t || strcmp(t, key) != 0)
            continue;
        if (*out)
            return dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(k),
                                "'%s' twice", key);
        *out = yaml_document_get_node(&y->doc, p->value);
    }
    if (!*out && required)
        return dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(map),
                            "no '%s'", key);
    return DLTCAL_OK;
}

int dltcal__yaml_number(dltcal__yaml *y, yaml_node_t *node, const char *what, double *x,
                        dltcal_error *err)
{
    if (dltcal__fmt_number(dltcal__yaml_text(node), NULL, x) != 0)
        return dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(node),
                            "%s: not a finite number", what);
    return DLTCAL_OK;
}

/* seq's numbers appended to x[*n .. max), depth levels of nesting at most. */
static int numbers(dltcal__yaml *y, yaml_node_t *seq, const char *what, double *x,
                   size_t max, size_t *n, int depth, dltcal_error *err)
{
    if (!seq || seq->type != YAML_SEQUENCE_NODE || depth > 2)
        return dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(seq),
                            "%s: expected a list of numbers", what);
    for (yaml_node_item_t *i = seq->data.sequence.items.start;
         i < seq->data.sequence.items.top; i++) {
        yaml_node_t *v = yaml_document_get_node(&y->doc, *i);
        int st;
        if (v && v->type == YAML_SEQUENCE_NODE) {
            st = numbers(y, v, what, x, max, n, depth + 1, err);
        } else if (*n >= max) {
            st = dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(v),
                              "%s: more than %zu numbers", what, max);
        } else {
            st = dltcal__yaml_number(y, v, what, &x[(*n)++], err);
        }
        if (st != DLTCAL_OK)
            return st;
    }
    return DLTCAL_OK;
}

int dltcal__yaml_numbers(dltcal__yaml *y, yaml_node_t *seq, const char *what, double *x,
                         size_t max, size_t *n, dltcal_error *err)
{
    *n = 0;
    return numbers(y, seq, what, x, max, n, 0, err);
}

int dltcal__yaml_read(const char *path, dltcal__yaml *y, dltcal_error *err)
{
    char *text;
    size_t len;
    const char *name;
    int st = dltcal__fmt_slurp(path, &text, &len, &name, err);
    if (st != DLTCAL_OK)
        return st;
    st = dltcal__yaml_load_cv(y, text, len, name, err);
    free(text);
    return st;
}

int dltcal__yaml_load_cv(dltcal__yaml *y, char *text, size_t len, const char *name,
                         dltcal_error *err)
{
    if (len >= 9 && memcmp(text, "%YAML:1.0", 9) == 0)
        memcpy(text, "%YAML 1.1", 9);
    return dltcal__yaml_load(y, text, len, name, err);
}

int dltcal__yaml_import_one(const char *path, dltcal__yaml_camera read,
                            dltcal_xcamera **c, size_t *n, dltcal_error *err)
{
    dltcal__yaml y;
    *c = NULL;
    *n = 0;
    int st = dltcal__yaml_read(path, &y, err);
    if (st != DLTCAL_OK)
        return st;
    dltcal_xcamera *cam = calloc(1, sizeof *cam);
    st = cam ? read(&y, cam, err)
             : dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    dltcal__yaml_free(&y);
    if (st != DLTCAL_OK) {
        free(cam);
        return st;
    }
    *c = cam;
    *n = 1;
    return DLTCAL_OK;
}
