#include "cli/commands.h"

#include "cl/progress.h"
#include "cli/render_job.h"
#include "cli/values.h"
#include "core/fail.h"
#include "core/text.h"
#include "io/output_files.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_SNAPSHOTS = 64 };

/* --snapshots N,N,... or pow2: chunk multiples strictly inside the run's range. */
static int parse_snapshots(const char *text, const struct run_definition *run, uint64_t *out)
{
    int n = 0;
    if (strcmp(text, "pow2") == 0) {
        for (uint64_t s = TL_CHUNK_SAMPLES; s < run->sample_end && n < MAX_SNAPSHOTS; s *= 2)
            if (s > run->sample_begin)
                out[n++] = s;
        return n;
    }
    const char *at = text;
    while (*at) {
        const char *comma = strchr(at, ',');
        size_t length = comma ? (size_t)(comma - at) : strlen(at);
        char part[32];
        if (length == 0 || length >= sizeof part)
            tl_usage_error("--snapshots '%s' must be N,N,... or pow2", text_quoted(text));
        memcpy(part, at, length);
        part[length] = '\0';
        uint64_t s = parse_count("--snapshots", part, 1, UINT64_C(1) << 48);
        if (s % TL_CHUNK_SAMPLES != 0 || s <= run->sample_begin || s >= run->sample_end ||
            (n > 0 && s <= out[n - 1]))
            tl_usage_error("--snapshots %s: each must be a multiple of %u, increasing, and inside "
                           "the run's samples (%llu:%llu)",
                           text_quoted(part), TL_CHUNK_SAMPLES,
                           (unsigned long long)run->sample_begin,
                           (unsigned long long)run->sample_end);
        if (n == MAX_SNAPSHOTS)
            tl_usage_error("--snapshots lists more than %d sample counts", MAX_SNAPSHOTS);
        out[n++] = s;
        at += length + (comma ? 1 : 0);
    }
    return n;
}

int command_render(int argc, char **argv)
{
    double start = monotonic_seconds();
    struct parsed_args args;
    if (parse_arguments_or_help(CMD_RENDER, argc, argv, 0, &args))
        return TL_EXIT_OK;
    static struct run_request request;
    struct run_defaults defaults = {"rrt", NULL, 0.25, 4096, 0, 0};
    if (args.value[OPT_RESUME] && !args.value[OPT_PROFILE] && !args.value[OPT_VOLUME])
        run_request_resume(&request, &args, args.value[OPT_RESUME]);
    else
        run_request_build(&request, &args, &defaults);
    struct render_job job = {
        .request = &request, .started = start, .medium_seconds = monotonic_seconds() - start};
    job.outputs =
        (struct render_outputs){args.value[OPT_EXR], args.value[OPT_CSV], args.value[OPT_PNG],
                                args.value[OPT_PARTIAL], args.value[OPT_JSON]};
    job.checkpoint = args.value[OPT_CHECKPOINT];
    job.resume = args.value[OPT_RESUME];
    job.checkpoint_every = args.value[OPT_CHECKPOINT_EVERY]
                               ? parse_real("--checkpoint-every", args.value[OPT_CHECKPOINT_EVERY])
                               : 60.0;
    if (!(job.checkpoint_every > 0.0))
        tl_usage_error("--checkpoint-every must be a positive number of seconds");
    if (args.value[OPT_CHECKPOINT_EVERY] && !job.checkpoint)
        tl_usage_error("--checkpoint-every needs --checkpoint FILE");
    const struct render_outputs *o = &job.outputs;
    int dry_run = args.value[OPT_DRY_RUN] != NULL;
    if (!dry_run && !o->csv && !o->exr && !o->png && !o->partial && !o->json && !job.checkpoint)
        tl_usage_error("render writes nothing without --exr, --csv, --png, --partial, --json or "
                       "--checkpoint");
    uint64_t snapshots[MAX_SNAPSHOTS];
    if (args.value[OPT_SNAPSHOTS]) {
        job.snapshot_count = parse_snapshots(args.value[OPT_SNAPSHOTS], &request.run, snapshots);
        job.snapshots = snapshots;
    }
    render_job_plan(&job);
    render_job_check_resume(&job);

    struct cl_target targets[MAX_DEVICES];
    double devices_start = monotonic_seconds();
    int count = cl_choose_devices(request.device_spec, targets, MAX_DEVICES);
    job.device_seconds = monotonic_seconds() - devices_start;
    if (dry_run) {
        render_job_dry_run(&job, targets, count);
        outputs_discard();
        run_request_free(&request);
        return TL_EXIT_OK;
    }
    char label[300];
    snprintf(label, sizeof label, "tracklab: %s %s T=%.4g", request.run.estimator->name,
             request.run.profile.name, run_transmittance(&request.run));
    job.label = label;
    struct render_summary summary;
    render_job_run(&job, targets, count, &summary);
    if (!request.quiet)
        report_resources(start, summary.outputs);
    run_request_free(&request);
    return TL_EXIT_OK;
}
