/* cmd_calibrate.c: dltcal calibrate: each image's camera, its model, and a
 * vnlog summary. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

static const char help[] =
    "usage: dltcal calibrate (--target LAYOUT DETECTIONS | --points POINTS)\n"
    "                        [--imagersize W H] [-o MODEL | --outdir DIR]\n"
    "                        [--skew] [--no-refine] [--mrcal-pixels]\n"
    "\n"
    "Calibrate one camera per image (the classic DLT use: every camera of a rig\n"
    "sees the target once) from 3D-2D correspondences: --points POINTS, a vnlog\n"
    "'# image X Y Z u v' (the image column may be absent: one image), or\n"
    "--target LAYOUT DETECTIONS, a tag layout '# tag_id corner X Y Z' and the\n"
    "detections that 'dltcal detect' or 'apriltag --vnlog' print.\n"
    "\n"
    "Each image's camera is estimated by the normalized DLT and refined by\n"
    "Levenberg-Marquardt with zero skew (--skew frees the skew; --no-refine\n"
    "keeps the DLT as it is). Models are mrcal .cameramodel files\n"
    "(LENSMODEL_PINHOLE): -o MODEL when there is one image, or --outdir DIR\n"
    "for one model per image, named after the image. The image size comes from\n"
    "the image file when it exists, else --imagersize W H.\n"
    "\n"
    "Standard output gets a vnlog summary, one row per image:\n"
    "  image n fx fy skew cx cy rms_px max_px sigma_fx sigma_fy sigma_cx\n"
    "  sigma_cy status\n"
    "status is 'ok' or why the image failed (too-few-points, coplanar,\n"
    "degenerate, mirrored, ...); the reasons in full go to stderr, and the\n"
    "other images still get their models.\n"
    "\n"
    "Detections are in AprilTag's pixel convention unless --mrcal-pixels says\n"
    "they already are in mrcal's; they are converted once, when read.\n"
    "\n"
    "Exit status: 0 all images calibrated, 1 some failed, 2 bad arguments or\n"
    "unreadable input (nothing written).\n";

typedef struct {
    const char *points, *target, *detections, *model, *outdir;
    unsigned size[2];
    int have_size, skew, no_refine, mrcal_pixels;
} options;

static int parse_args(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = argc - 1 - i;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(help, stdout);
            return -1;
        } else if (!strcmp(a, "--points") && more >= 1) {
            o->points = argv[++i];
        } else if (!strcmp(a, "--target") && more >= 2) {
            o->target = argv[++i];
            o->detections = argv[++i];
        } else if (!strcmp(a, "-o") && more >= 1) {
            o->model = argv[++i];
        } else if (!strcmp(a, "--outdir") && more >= 1) {
            o->outdir = argv[++i];
        } else if (!strcmp(a, "--imagersize") && more >= 2) {
            char *e1, *e2;
            long w = strtol(argv[i + 1], &e1, 10), h = strtol(argv[i + 2], &e2, 10);
            if (*e1 || *e2 || w < 1 || h < 1 || w > 1000000 || h > 1000000) {
                cli_error("calibrate", "--imagersize needs two positive integers, not '%s %s'",
                          argv[i + 1], argv[i + 2]);
                return CLI_USAGE;
            }
            o->size[0] = (unsigned)w;
            o->size[1] = (unsigned)h;
            o->have_size = 1;
            i += 2;
        } else if (!strcmp(a, "--skew")) {
            o->skew = 1;
        } else if (!strcmp(a, "--no-refine")) {
            o->no_refine = 1;
        } else if (!strcmp(a, "--mrcal-pixels")) {
            o->mrcal_pixels = 1;
        } else {
            cli_error("calibrate", "unknown or incomplete argument '%s' (see --help)", a);
            return CLI_USAGE;
        }
    }
    if (!!o->points + !!o->target != 1) {
        cli_error("calibrate", "give either --points POINTS or --target LAYOUT DETECTIONS");
        return CLI_USAGE;
    }
    if (o->model && o->outdir) {
        cli_error("calibrate", "give -o MODEL or --outdir DIR, not both");
        return CLI_USAGE;
    }
    return 0;
}

/* DIR/<image's base name without extension>.cameramodel */
static char *model_path(const char *dir, const char *image)
{
    const char *base = strrchr(image, '/');
    base = base ? base + 1 : image;
    if (!*base)
        base = "camera";
    size_t n = strlen(base);
    const char *dot = strrchr(base, '.');
    if (dot && dot != base)
        n = (size_t)(dot - base);
    size_t len = strlen(dir) + n + 32;
    char *p = malloc(len);
    if (p)
        snprintf(p, len, "%s/%.*s.cameramodel", dir, (int)n, base);
    return p;
}

/* The reason of a failure in words, with what the report measured. */
static void explain(const dltcal_view *v, int st, const dltcal_report *rep)
{
    const char *name = v->name[0] ? v->name : "(the points)";
    switch (st) {
    case DLTCAL_ETOOFEW:
        cli_error("calibrate", "%s: %zu points: %s", name, v->n, dltcal_strerror(st));
        break;
    case DLTCAL_ENONFINITE:
        if (rep->bad_index < v->n)
            cli_error("calibrate", "%s: point %zu (line %ld): %s", name, rep->bad_index,
                      v->origin[rep->bad_index].line, dltcal_strerror(st));
        else
            cli_error("calibrate", "%s: %s", name, dltcal_strerror(st));
        break;
    case DLTCAL_ECOPLANAR:
        cli_error("calibrate", "%s: %s (planarity %.2g)", name, dltcal_strerror(st),
                  rep->planarity);
        break;
    case DLTCAL_EMIRRORED:
        cli_error("calibrate", "%s: %zu of %zu points behind the camera: %s", name,
                  rep->n_behind, v->n, dltcal_strerror(st));
        break;
    default:
        cli_error("calibrate", "%s: %s", name, dltcal_strerror(st));
    }
}


int cmd_calibrate(int argc, char **argv)
{
    options o;
    int r = parse_args(argc, argv, &o);
    if (r)
        return r < 0 ? CLI_OK : r;
    dltcal_views views;
    dltcal_error err = {0};
    int st;
    if (o.points) {
        if (dltcal_points_read(&views, o.points, &err) != DLTCAL_OK)
            return cli_fail("calibrate", &err);
    } else if (cli_read_target("calibrate", o.target, o.detections, o.mrcal_pixels,
                               &views) != CLI_OK) {
        return CLI_USAGE;
    }
    if (o.model && views.nviews != 1) {
        cli_error("calibrate", "-o MODEL takes one image, the input has %zu (use --outdir)",
                  views.nviews);
        dltcal_views_free(&views);
        return CLI_USAGE;
    }
    if (o.outdir && mkdir(o.outdir, 0777) != 0 && errno != EEXIST) {
        cli_error("calibrate", "%s: cannot make the directory: %s", o.outdir, strerror(errno));
        dltcal_views_free(&views);
        return CLI_USAGE;
    }

    dltcal_options opt = {0};
    opt.free_skew = o.skew;
    opt.no_refine = o.no_refine;
    int failed = 0;
    printf("# image n fx fy skew cx cy rms_px max_px sigma_fx sigma_fy sigma_cx sigma_cy status\n");
    for (size_t i = 0; i < views.nviews; i++) {
        const dltcal_view *v = &views.views[i];
        cli_progress("calibrate", i, views.nviews, "images");
        dltcal_camera cam;
        dltcal_report rep;
        st = dltcal_calibrate(v->n, v->world, v->image, &opt, &cam, &rep);
        const char *word = cli_status_word(st);
        char *path = NULL;
        if (st == DLTCAL_OK && (o.model || o.outdir)) {
            unsigned size[2] = {o.size[0], o.size[1]};
            int have = o.have_size;
            struct stat sb;
            if (v->name[0] && stat(v->name, &sb) == 0) {
                have = dltcal_image_size(v->name, &size[0], &size[1], &err) == DLTCAL_OK;
                if (!have)
                    cli_error("calibrate", "%s", err.message);
            }
            path = o.model ? strdup(o.model) : model_path(o.outdir, v->name);
            if (!path) {
                cli_error("calibrate", "out of memory");
                st = DLTCAL_ENOMEM;
                word = cli_status_word(st);
            } else if (!have) {
                cli_error("calibrate", "%s: no image size: the image file is not there; give "
                          "--imagersize W H", v->name[0] ? v->name : "(the points)");
                st = DLTCAL_EINVAL;
                word = "no-imagersize";
            } else {
                dltcal_model m;
                double skew = 0;
                char comment[512];
                snprintf(comment, sizeof comment,
                         "generated by dltcal %s calibrate from %s%s%s: %zu points, RMS %.3f px",
                         dltcal_version(), o.points ? o.points : o.detections,
                         v->name[0] ? ", image " : "", v->name, v->n, rep.rms_px);
                if (dltcal_model_from_camera(&m, &cam, size[0], size[1], &skew) != DLTCAL_OK ||
                    dltcal_model_write(&m, path, comment, &err) != DLTCAL_OK) {
                    cli_error("calibrate", "%s", err.message[0] ? err.message : "out of memory");
                    st = DLTCAL_EIO;
                    word = cli_status_word(st);
                } else if (skew != 0) {
                    cli_error("calibrate", "%s: the skew (%.4g px) has no place in mrcal's "
                              "models and is left out of %s", v->name, skew, path);
                }
                dltcal_model_free(&m);
            }
        }
        free(path);
        printf("%s %zu", v->name[0] ? v->name : "-", v->n);
        if (st == DLTCAL_OK) {
            const double x[11] = {cam.fx, cam.fy, cam.skew, cam.cx, cam.cy, rep.rms_px,
                                  rep.max_px, rep.sigma_fx, rep.sigma_fy, rep.sigma_cx,
                                  rep.sigma_cy};
            for (int k = 0; k < 11; k++) {
                putchar(' ');
                cli_short(stdout, x[k]);
            }
        } else {
            if (word != cli_status_word(DLTCAL_EIO) && strcmp(word, "no-imagersize"))
                explain(v, st, &rep);
            fputs(" - - - - - - - - - - -", stdout);
            failed++;
        }
        printf(" %s\n", word);
    }
    cli_progress_end();
    if (failed)
        cli_error("calibrate", "%d of %zu image%s failed", failed, views.nviews,
                  views.nviews == 1 ? "" : "s");
    dltcal_views_free(&views);
    return failed ? CLI_PARTIAL : CLI_OK;
}
