/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cli.c: messages, progress and number printing for the subcommands. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

void cli_field(FILE *f, const char *s)
{
    if (cli_put_quoted(f, DLTCAL_QUOTE_VNLOG, s) != 0)
        fputc('?', f); /* out of memory for a name of over 255 bytes */
}

int cli_field_ok(const char *s)
{
    char buf[8];
    size_t need = 0;
    const size_t len = strlen(s);
    const int st = dltcal_quote(DLTCAL_QUOTE_VNLOG, s, len, buf, sizeof buf, &need);
    if (need != len || (st != DLTCAL_OK && st != DLTCAL_EINVAL))
        return 0;
    if (st == DLTCAL_OK)
        return strcmp(buf, s) == 0;
    char *big = malloc(need + 1);
    const int same = big &&
                     dltcal_quote(DLTCAL_QUOTE_VNLOG, s, len, big, need + 1, NULL) == DLTCAL_OK &&
                     strcmp(big, s) == 0;
    free(big);
    return same;
}

int cli_put_quoted(FILE *f, dltcal_quote_lang lang, const char *s)
{
    char small[256], *buf = small;
    size_t need = 0;
    int st = dltcal_quote(lang, s, strlen(s), small, sizeof small, &need);
    if (st == DLTCAL_EINVAL && need >= sizeof small && (buf = malloc(need + 1)))
        st = dltcal_quote(lang, s, strlen(s), buf, need + 1, &need);
    if (st == DLTCAL_OK)
        fputs(buf, f);
    if (buf != small)
        free(buf);
    return st == DLTCAL_OK ? 0 : -1;
}

/* Messages reach a terminal: what they quote (a file's name, a camera's)
 * may hold escape sequences or line breaks, shown as \xNN. */
void cli_error(const char *sub, const char *fmt, ...)
{
    char *text = NULL;
    va_list ap;
    cli_progress_end();
    if (sub)
        fprintf(stderr, "dltcal %s: ", sub);
    else
        fputs("dltcal: ", stderr);
    va_start(ap, fmt);
    const int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n >= 0 && (text = malloc((size_t)n + 1))) {
        va_start(ap, fmt);
        vsnprintf(text, (size_t)n + 1, fmt, ap);
        va_end(ap);
    }
    if (!text || cli_put_quoted(stderr, DLTCAL_QUOTE_TERMINAL, text) != 0)
        fputs("(a message that could not be shown: out of memory)", stderr);
    free(text);
    fputc('\n', stderr);
}

int cli_fail(const char *sub, const dltcal_error *err)
{
    cli_error(sub, "%s", err->message);
    return CLI_USAGE;
}

static int progress_shown;

void cli_progress_text(const char *sub, const char *fmt, ...)
{
    if (!isatty(STDERR_FILENO))
        return;
    va_list ap;
    fprintf(stderr, "\r\033[Kdltcal %s: ", sub);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fflush(stderr);
    progress_shown = 1;
}

void cli_progress(const char *sub, size_t done, size_t total, const char *what)
{
    cli_progress_text(sub, "%zu/%zu %s", done, total, what);
}

void cli_progress_end(void)
{
    if (progress_shown) {
        fprintf(stderr, "\r\033[K");
        progress_shown = 0;
    }
}

const char *cli_status_word(int status)
{
    return dltcal_status_name(status);
}

int cli_short_text(char *buf, double x)
{
    return isfinite(x) ? snprintf(buf, CLI_NUMBER_MAX, CLI_SHORT_FMT, x)
                       : (buf[0] = '-', buf[1] = 0, 1);
}

int cli_number_text(char *buf, double x)
{
    return isfinite(x) ? snprintf(buf, CLI_NUMBER_MAX, CLI_NUMBER_FMT, x)
                       : (buf[0] = '-', buf[1] = 0, 1);
}

void cli_short(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, CLI_SHORT_FMT, x);
    else
        fputc('-', f);
}

void cli_number(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, CLI_NUMBER_FMT, x);
    else
        fputc('-', f);
}
