#include "commands.h"

#include "cl_device.h"
#include "fail.h"
#include "options.h"
#include "progress.h"
#include "profile.h"
#include "render.h"
#include "run_options.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

static const char FIGURE_HELP[] =
    "usage: tracklab figure --out DIR [options]\n"
    "\n"
    "Renders every built-in profile at T = 0.25 and T = 0.05 (the supplement's figures 1\n"
    "and 2) into DIR: PROFILE_T25.exr, .csv, .mean.png, .log10_variance.png, then T05.\n"
    "\n"
    "  --out DIR                output directory (created if missing)\n" RUN_OPTIONS_HELP;

/* Enough for smooth maps where the variance is finite (the sample variance's relative sd is
 * about sqrt(2 / N) = 3% there), and all 18 planes in under two minutes on two CPU cores. */
enum { FIGURE_SAMPLES = 2048 };

static const struct {
    double transmittance;
    const char *suffix;
} figure_columns[] = {{0.25, "T25"}, {0.05, "T05"}};

static void make_directory(const char *dir)
{
    struct stat info;
    if (stat(dir, &info) == 0) {
        if (!S_ISDIR(info.st_mode))
            tl_usage_error("--out %s exists and is not a directory", dir);
        return;
    }
    if (mkdir(dir, 0777) != 0)
        tl_usage_error("--out %s: cannot create the directory: %s", dir, strerror(errno));
}

int command_figure(int argc, char **argv)
{
    double start = monotonic_seconds();
    struct plane_request base;
    plane_request_defaults(&base);
    base.samples = FIGURE_SAMPLES;
    struct run_options run = {0};
    struct arguments args = {argc, argv, 1, "figure"};
    const char *out_dir = NULL, *value;
    while (args.next < args.count) {
        if (take_flag(&args, "--help") || take_flag(&args, "-h")) {
            fputs(FIGURE_HELP, stdout);
            return TL_EXIT_OK;
        } else if (take_option(&args, "--out", &value)) {
            out_dir = value;
        } else if (!take_run_option(&args, &base, &run)) {
            reject_argument(&args);
        }
    }
    if (!out_dir || !*out_dir)
        tl_usage_error("figure needs --out DIR: see 'tracklab figure --help'");

    struct cl_target target;
    cl_choose_device(run.device_spec, &target);
    make_directory(out_dir);
    if (!base.quiet)
        fprintf(stderr, "tracklab: device [%d] %s (%s)\n", target.index, target.name,
                target.platform_name);

    for (int p = 0; p < profile_builtin_count(); p++) {
        for (size_t c = 0; c < sizeof figure_columns / sizeof figure_columns[0]; c++) {
            char stem[4096], csv[4200], exr[4200];
            const char *name = profile_builtin_name(p);
            snprintf(stem, sizeof stem, "%s/%s_%s", out_dir, name, figure_columns[c].suffix);
            snprintf(csv, sizeof csv, "%s.csv", stem);
            snprintf(exr, sizeof exr, "%s.exr", stem);
            struct plane_request request = base;
            request.profile_spec = name;
            request.transmittance = figure_columns[c].transmittance;
            request.csv_path = csv;
            request.exr_path = exr;
            request.png_path = stem;
            struct plane_job job;
            plane_job_prepare(&job, &request);
            plane_job_render(&job, &target);
        }
    }
    if (!base.quiet)
        report_resources(start);
    return TL_EXIT_OK;
}
