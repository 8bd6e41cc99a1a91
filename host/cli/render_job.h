/* One render from start to outputs: setup, devices, rounds with checkpoints, results,
 * writers. render and figure run it; merge shares its writing half. */
#ifndef TL_CLI_RENDER_JOB_H
#define TL_CLI_RENDER_JOB_H

#include "cli/run_request.h"
#include "core/result.h"
#include "core/run_state.h"

struct partial;

struct render_outputs {
    const char *exr, *csv, *png, *partial, *json;
};

struct render_job {
    struct run_request *request;
    struct render_outputs outputs;
    const char *checkpoint;
    double checkpoint_every;
    const char *resume;
    struct partial *resumed; /* --resume's file, read and checked by render_job_check_resume */
    const uint64_t *snapshots;
    int snapshot_count;
    const char *label; /* for progress lines */
    int quiet_devices; /* do not name the devices (figure names them once) */
    /* -v's time split from the command's start (0: from the run's): the medium (the
     * profile, or a volume's rays) and the devices' set-up before the run. */
    double started, medium_seconds, device_seconds;
};

struct render_summary {
    int configurations, unmeasured, double_count;
    uint64_t samples, lookups;
    uint64_t crossings; /* of majorant segments, where the run's rays have them */
    double seconds;
    char outputs[4096];
};

/* Checks and registers every output of the job before any work (usage errors). */
void render_job_plan(const struct render_job *job);

/* Reads --resume's file and checks it against the job's run (usage errors), before the
 * devices are chosen, so that a file of another run gets one line and nothing else;
 * render_job_run continues it. Nothing to do without --resume. */
void render_job_check_resume(struct render_job *job);

/* What render_job_run would do, printed as JSON on stdout after every check it makes
 * before running (render --dry-run); nothing is written. */
void render_job_dry_run(const struct render_job *job, const struct cl_target *targets, int count);

/* Runs the job on the devices and writes and commits its outputs. */
void render_job_run(struct render_job *job, const struct cl_target *targets, int count,
                    struct render_summary *summary);

/* The writing half, for a finished result (also merge's). */
void render_write_outputs(const struct render_outputs *outputs, const struct result *result,
                          const struct run_state *state, struct render_summary *summary);

/* The result's statistics with the state's snapshots, listed in its metadata (also merge's). */
void render_add_snapshots(struct result *result, const struct run_state *state);

/* "tracklab: bump T=0.05: 65536 configurations, ..." and warnings for unmeasured ones. */
void render_report(const struct result *result, const struct render_summary *summary, int quiet);

/* The JSON summary of a render (also merge's). */
void render_write_json(const char *path, const struct render_outputs *outputs,
                       const struct result *result, const struct render_summary *summary);

#endif
