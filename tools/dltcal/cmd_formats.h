/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_formats.h: the formats of dltcal export and dltcal import. */
#ifndef DLTCAL_CMD_FORMATS_H
#define DLTCAL_CMD_FORMATS_H

/* Each format once: its value, its --format name, what it holds. */
#define CLI_FORMAT_LIST(X)                                                         \
    X(CLI_FMT_OPENCV, "opencv", "OpenCV FileStorage YAML (one camera; import reads XML too)") \
    X(CLI_FMT_OPENCV_XML, "opencv-xml", "OpenCV FileStorage XML (one camera; import reads YAML too)") \
    X(CLI_FMT_ROS, "ros", "ROS camera_info YAML (one camera)")                    \
    X(CLI_FMT_COLMAP, "colmap", "COLMAP cameras.txt, and images.txt beside it")   \
    X(CLI_FMT_KALIBR, "kalibr", "Kalibr camchain YAML (cam0, cam1, ...)")         \
    X(CLI_FMT_ANIPOSE, "anipose", "Anipose calibration.toml")

#define CLI_FORMAT_ENUM_(value, name, what) value,
typedef enum { CLI_FORMAT_LIST(CLI_FORMAT_ENUM_) CLI_NFORMATS } cli_format;
#undef CLI_FORMAT_ENUM_

/* The help lines of the formats: "  NAME  WHAT\n" each. */
#define CLI_FORMAT_HELP_(value, name, what) "    " name ": " what "\n"
#define CLI_FORMAT_HELP CLI_FORMAT_LIST(CLI_FORMAT_HELP_)

/* The format called text (--format's argument). Returns CLI_OK, or
 * CLI_USAGE with the error printed (naming the formats). In cmd_export.c. */
int cli_format_parse(const char *sub, const char *text, cli_format *f /* out */);

/* The --format name of f. In cmd_export.c. */
const char *cli_format_name(cli_format f);

#endif
