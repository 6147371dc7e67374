/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cli.h: what the dltcal subcommands share, by the file that has it. */
#ifndef DLTCAL_CLI_H
#define DLTCAL_CLI_H

#include <getopt.h>
#include <stdio.h>
#include "dltcal.h"
#include "dltcal_workflow.h"

/* Exit statuses of every subcommand. */
enum {
    CLI_OK = 0,       /* everything done */
    CLI_PARTIAL = 1,  /* some images failed; the others were done */
    CLI_USAGE = 2,    /* bad arguments or unreadable input: nothing done */
};

/* A subcommand: main-like, argv[0] is its name. */
typedef int (*cli_command)(int argc, char **argv);

int cmd_detect(int argc, char **argv);     /* cmd_detect.c */
int cmd_points(int argc, char **argv);     /* cmd_points.c */
int cmd_corners(int argc, char **argv);    /* cmd_corners.c */
int cmd_calibrate(int argc, char **argv);  /* cmd_calibrate.c */
int cmd_calibrate_rig(int argc, char **argv); /* cmd_calibrate_rig.c */
int cmd_decompose(int argc, char **argv);  /* cmd_decompose.c */
int cmd_project(int argc, char **argv);    /* cmd_project.c */
int cmd_triangulate(int argc, char **argv); /* cmd_triangulate.c */
int cmd_plot(int argc, char **argv);       /* cmd_plot.c */
int cmd_export(int argc, char **argv);     /* cmd_export.c */
int cmd_import(int argc, char **argv);     /* cmd_import.c */

/* ---------------------------------------------------------------------------
 * cli.c: messages, progress and numbers.
 */

/* s quoted for lang (dltcal_quote()) onto f. Returns 0, or -1 when lang
 * cannot hold s or memory ran out (nothing written). */
int cli_put_quoted(FILE *f, dltcal_quote_lang lang, const char *s);

/* A name (a file's, a camera's, an image's) as one vnlog field
 * (DLTCAL_QUOTE_VNLOG: blanks and controls as ?, the empty name as -), so
 * that the columns after it stay where their header says. */
void cli_field(FILE *f, const char *s);

/* 1 if s is one vnlog field as it is (cli_field would not change it): a
 * path that a later stage must open again. */
int cli_field_ok(const char *s);

/* "dltcal <sub>: message" on stderr, the message quoted for a terminal
 * (controls and bytes that are not UTF-8 shown as \xNN) ("dltcal: message" for sub NULL). */
void cli_error(const char *sub, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A library error on stderr: "dltcal <sub>: <err->message>". Returns
 * CLI_USAGE. */
int cli_fail(const char *sub, const dltcal_error *err);

/* Progress on stderr, only when it is a terminal: "sub: done/total what"
 * on one line, rewritten; cli_progress_end clears it. */
void cli_progress(const char *sub, size_t done, size_t total, const char *what);
void cli_progress_end(void);

/* The same with any text (printf format). */
void cli_progress_text(const char *sub, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A short name for status codes, for the status column of summaries
 * (dltcal_status_name). */
const char *cli_status_word(int status);

/* Print a number for a vnlog column: %.17g (data that must round-trip),
 * or "-" if not finite. cli_short: %.10g, for summaries people read. */
void cli_number(FILE *f, double x);
void cli_short(FILE *f, double x);

/* The same into buf (at least CLI_NUMBER_MAX bytes, NUL-terminated), for
 * threads that format rows in memory; return the length. A finite x is
 * printed with CLI_NUMBER_FMT or CLI_SHORT_FMT by all four. */
#define CLI_NUMBER_MAX 32
#define CLI_NUMBER_FMT "%.17g"
#define CLI_SHORT_FMT "%.10g"
int cli_number_text(char *buf, double x);
int cli_short_text(char *buf, double x);

/* ---------------------------------------------------------------------------
 * cli_args.c: the option loop of every subcommand, and option values.
 */

/* The names of the lens models dltcal supports, from
 * DLTCAL_LENSMODEL_LIST, as one string literal: " LENSMODEL_PINHOLE
 * LENSMODEL_OPENCV4 ..." (each name after a space; the first, value 0, is
 * the default of a zeroed dltcal_lens_options). */
#define CLI_LENSMODEL_NAME_(name, value, mrcal_name, nparams) " " mrcal_name
#define CLI_LENSMODELS DLTCAL_LENSMODEL_LIST(CLI_LENSMODEL_NAME_)

/* The next option of argv, getopt_long's way: `--opt=value` and `--opt
 * value` both work, and so do unambiguous abbreviations. optstring starts
 * with "-:" (options and operands in any order; `--` ends the options) or
 * "+:" (the options end at the first operand). Returns an option's val
 * (its value in optarg), 1 for an operand (in optarg), -1 at the end, or
 * '?' for an unknown, ambiguous or incomplete option, which is named in
 * the message printed ("dltcal <sub>: ..."). Set optind = 0 before the
 * first call for a new argv (this resets cli_getopt too). */
int cli_getopt(const char *sub, int argc, char **argv, const char *optstring,
               const struct option *longopts);

/* Option values, checked: the message names the option (e.g.
 * "--k-sigma") and the text. Each returns CLI_OK or CLI_USAGE. */
int cli_positive(const char *sub, const char *option, const char *text,
                 double *x /* out: > 0, finite */);
int cli_at_least(const char *sub, const char *option, const char *text, double lo,
                 double *x /* out: >= lo, finite */);
int cli_integer(const char *sub, const char *option, const char *text, long lo,
                long hi, long *k /* out: lo..hi */);
int cli_count(const char *sub, const char *option, const char *text,
              unsigned long *k /* out: a non-negative integer */);

/* The one operand of a command: *slot = text, or an error if *slot is
 * already set (what names the operand: "DETECTIONS file"). Returns
 * CLI_OK or CLI_USAGE. */
int cli_operand(const char *sub, const char *what, const char **slot, const char *text);

/* --imagersize W H (the option's argument in optarg is W, and H the next
 * argument, which it consumes), --imagersize WxH or --imagersize=WxH.
 * Returns CLI_OK or CLI_USAGE (the error printed). */
int cli_imagersize(const char *sub, int argc, char **argv, unsigned size[2] /* out */);

/* The parameter names of a lens model, comma-separated into buf
 * ("fx,fy,cx,cy,k1,k2,p1,p2" for LENSMODEL_OPENCV4), from
 * dltcal_param_name. */
void cli_param_names(dltcal_lensmodel model, char *buf, size_t size);

/* ---------------------------------------------------------------------------
 * cli_jobs.c: --jobs N, independent items on N threads.
 */

#define CLI_JOBS_MAX 256

/* The default of --jobs: the number of online processors (1 to
 * CLI_JOBS_MAX). */
int cli_jobs_default(void);

/* --jobs TEXT: an integer from 1 to CLI_JOBS_MAX into *jobs. Returns CLI_OK
 * or CLI_USAGE (printed, naming --jobs). */
int cli_jobs_option(const char *sub, const char *text, int *jobs /* out */);

/* One item of a cli_jobs_run: it may write only item i's own results and
 * call only functions safe on any thread: the core's, and the workflow's
 * that touch only what they are given (a model written into a batch of
 * item i's own, dltcal_file_batch_merge()d in order afterwards); it never
 * prints: the main thread says everything, in the items' order. */
typedef void (*cli_job)(void *ctx, size_t i);

/* fn(ctx, i) for every i < n, on up to jobs threads (the calling thread
 * one of them; all of them if no lock or thread can be made), grain
 * consecutive items at a time; returns when all are done. what (may be
 * NULL): the items' name for the progress line of sub, which the calling
 * thread alone shows. */
void cli_jobs_run(int jobs, size_t n, size_t grain, cli_job fn, void *ctx, const char *sub,
                  const char *what);

/* ---------------------------------------------------------------------------
 * cli_outputs.c: a subcommand's files, checked before anything is
 * computed (every subcommand: its inputs and outputs, added as their
 * names are known).
 */

/* The files of one run. A zeroed one is empty; cli_files_free frees it. */
typedef struct {
    size_t n, cap;
    struct cli_file *f;
    int failed;          /* out of memory: cli_files_check says so */
} cli_files;

/* Add path (NULL: nothing), read (output 0) or written (1); what names
 * it in messages: the option or operand ("--xyzpts", "TRACKS"). path and
 * what must outlive fs. */
void cli_files_add(cli_files *fs, const char *path, const char *what, int output);

/* No output may be an input or another output: the same file (the same
 * device and inode, symlinks and hard links followed; for a file not
 * there yet, the same folder and name) refuses the run, naming both; so
 * does "-" as two inputs or two outputs (one standard input, one
 * standard output). Inputs named twice are harmless. Returns CLI_OK or
 * CLI_USAGE (printed). */
int cli_files_check(const char *sub, cli_files *fs);
void cli_files_free(cli_files *fs);

/* The one rule of every --outdir DIR: '' is refused (it would make the
 * files "/NAME"), DIR is made when it is not there (its parent must be),
 * and anything but a folder is refused. Returns CLI_OK or CLI_USAGE
 * (printed). */
int cli_outdir(const char *sub, const char *dir);

/* An output file, checked before anything is computed as the writing will
 * check it (dltcal_file_check). Returns CLI_OK or CLI_USAGE (printed). */
int cli_output_file(const char *sub, const char *path);

/* ---------------------------------------------------------------------------
 * cli_target.c: a target layout and its detections.
 */

/* A layout and the detections of it. */
typedef struct {
    const char *layout;      /* --target LAYOUT (points, calibrate) or
                              * --board LAYOUT (corners) */
    const char *detections;  /* the DETECTIONS operand; "-" is stdin */
    int mrcal_pixels;        /* --mrcal-pixels */
} cli_target;

/* The arguments of `dltcal points` and `dltcal corners`: --OPTION LAYOUT
 * (option "target" or "board"), one DETECTIONS operand, --mrcal-pixels and
 * --help (help printed on stdout) in any order. Returns CLI_OK, CLI_USAGE
 * (the error printed) or -1 (the help printed). */
int cli_target_args(const char *sub, const char *option, const char *help, int argc,
                    char **argv, cli_target *t /* out */);

/* Read a layout and detections and join them (dltcal points, dltcal
 * calibrate --target); the notes go to stderr. Returns CLI_OK or
 * CLI_USAGE (the error printed). */
int cli_read_target(const char *sub, const char *layout, const char *detections,
                    int mrcal_pixels, dltcal_views *views);

/* ---------------------------------------------------------------------------
 * cli_profile.c: the camera profile beside --dlt FILE (dltcal
 * calibrate, dltcal calibrate-rig).
 */

/* FILE without its extension, then "-profile.txt" (malloc'ed; NULL: out of
 * memory). */
char *cli_profile_path(const char *dlt);

/* Write the profile of the n cameras (lenses, sizes[2 n] width height,
 * names for messages) beside dlt in the pixel convention pixels, into the
 * batch b (NULL: alone). Returns CLI_OK or CLI_USAGE (printed: a lens the
 * profile cannot hold within 0.05 px, an I/O error; b given up). */
int cli_write_profile(const char *sub, dltcal_file_batch *b, const char *dlt,
                      dltcal_pixels pixels, size_t n, const dltcal_lens *lenses,
                      const unsigned *sizes, const char *const *names);

#endif
