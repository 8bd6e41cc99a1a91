#include "commands.h"

#include "cl_device.h"
#include "fail.h"
#include "options.h"
#include "progress.h"
#include "render.h"
#include "run_options.h"

#include <stdio.h>
#include <string.h>

static const char RENDER_HELP[] =
    "usage: tracklab render --profile NAME|FILE.csv [options]\n"
    "\n"
    "Runs the residual ratio tracking estimator for every configuration of a plane and\n"
    "writes the per-configuration mean, variance and cost with their closed forms.\n"
    "\n"
    "  --profile NAME|FILE.csv  const, ramp_up, ramp_down, step, bump, spike, hole, cos,\n"
    "                           expfall, or a CSV with header 'z,mu' and knots from z=0 to 1\n"
    "                           (piecewise linear)\n"
    "  --transmittance T|none   scale mu so that exp(-int mu) = T, 0 < T < 1 (default 0.25);\n"
    "                           'none' keeps a CSV profile's values\n"
    "  --mubar LO:HI            horizontal axis (default 0:mu_max); pixel-centre mubar > 0\n"
    "  --mu-c LO:HI             vertical axis, growing upwards (default 0:mu_max)\n"
    "  --exr PATH               EXR image, one FLOAT channel per quantity\n"
    "  --csv PATH               CSV, one row per configuration\n"
    "  --png PATH               previews PATH.mean.png and PATH.log10_variance.png (viridis,\n"
    "                           bounding line yellow, non-negative-weights line "
    "white)\n" RUN_OPTIONS_HELP;

int command_render(int argc, char **argv)
{
    double start = monotonic_seconds();
    struct plane_request request;
    plane_request_defaults(&request);
    struct run_options run = {0};
    struct arguments args = {argc, argv, 1, "render"};
    const char *value;
    while (args.next < args.count) {
        if (take_flag(&args, "--help") || take_flag(&args, "-h")) {
            fputs(RENDER_HELP, stdout);
            return TL_EXIT_OK;
        } else if (take_option(&args, "--profile", &value)) {
            request.profile_spec = value;
        } else if (take_option(&args, "--transmittance", &value)) {
            request.transmittance = parse_transmittance(value);
        } else if (take_option(&args, "--mubar", &value)) {
            request.mubar = parse_range("--mubar", value);
            request.has_mubar_range = 1;
        } else if (take_option(&args, "--mu-c", &value)) {
            request.mu_c = parse_range("--mu-c", value);
            request.has_mu_c_range = 1;
        } else if (take_option(&args, "--exr", &value)) {
            request.exr_path = value;
        } else if (take_option(&args, "--csv", &value)) {
            request.csv_path = value;
        } else if (take_option(&args, "--png", &value)) {
            request.png_path = value;
        } else if (!take_run_option(&args, &request, &run)) {
            reject_argument(&args);
        }
    }
    if (!request.profile_spec)
        tl_usage_error("render needs --profile NAME|FILE.csv: see 'tracklab render --help'");
    if (!request.csv_path && !request.exr_path && !request.png_path)
        tl_usage_error("render writes nothing without --exr PATH, --csv PATH or --png PATH");
    plane_request_check_outputs(&request);
    struct plane_job job;
    plane_job_prepare(&job, &request);

    struct cl_target target;
    cl_choose_device(run.device_spec, &target);
    if (!request.quiet)
        fprintf(stderr, "tracklab: device [%d] %s (%s)\n", target.index, target.name,
                target.platform_name);
    plane_job_render(&job, &target);
    if (!request.quiet)
        report_resources(start);
    return TL_EXIT_OK;
}

int command_devices(int argc, char **argv)
{
    struct arguments args = {argc, argv, 1, "devices"};
    while (args.next < args.count) {
        if (take_flag(&args, "--help") || take_flag(&args, "-h")) {
            fputs("usage: tracklab devices\n\nLists OpenCL platforms and devices with their "
                  "versions and fp64 support;\nthe index in brackets is what --device takes.\n",
                  stdout);
            return TL_EXIT_OK;
        }
        reject_argument(&args);
    }
    cl_print_devices(stdout);
    return TL_EXIT_OK;
}
