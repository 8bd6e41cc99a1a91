#define _POSIX_C_SOURCE 200809L
#include "cli/render_job.h"

#include "cl/progress.h"
#include "cl/run_loop.h"
#include "core/fail.h"
#include "core/signals.h"
#include "core/text.h"
#include "io/csv_writer.h"
#include "io/exr_output.h"
#include "io/json.h"
#include "io/output_files.h"
#include "io/partial.h"
#include "io/previews.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

void render_job_plan(const struct render_job *job)
{
    const struct render_outputs *o = &job->outputs;
    if (o->csv)
        output_plan("--csv", o->csv, FORMAT_CSV);
    if (o->exr)
        output_plan("--exr", o->exr, FORMAT_EXR);
    if (o->png) {
        char mean[4096], variance[4096];
        preview_paths("--png", o->png, mean, variance, sizeof mean);
        output_plan("--png", mean, FORMAT_PNG);
        output_plan("--png", variance, FORMAT_PNG);
    }
    if (o->partial)
        output_plan("--partial", o->partial, FORMAT_PARTIAL);
    if (o->json)
        output_plan("--json", o->json, FORMAT_JSON);
    if (job->checkpoint)
        output_plan_checkpoint(job->checkpoint, job->resume);
}

/* ---- checkpoints ---- */

static volatile sig_atomic_t stop_signal;

static void note_signal(int signal_number)
{
    if (stop_signal) { /* a second signal: stop at once */
        signal(signal_number, SIG_DFL);
        raise(signal_number);
    }
    stop_signal = signal_number;
}

struct checkpointing {
    const struct render_job *job;
    const struct run_setup *setup;
    const struct metadata *metadata;
    double last;
    int kept; /* a whole checkpoint of this run is on disk: written, or the one resumed */
};

struct partial_content {
    const struct run_setup *setup;
    const struct run_state *state;
    const struct metadata *metadata;
};

static int write_partial(const char *temp, void *data)
{
    const struct partial_content *c = data;
    return partial_write(temp, c->setup->run, c->setup, c->state, c->metadata);
}

/* A checkpoint on the way that fails is a warning (the run goes on, the next may succeed); the
 * last one, at the end or on a stop signal, is the run's result: its failure is an error. */
static void write_checkpoint(struct checkpointing *c, const struct run_state *state, int last)
{
    struct partial_content content = {c->setup, state, c->metadata};
    if (output_replace_now(c->job->checkpoint, write_partial, &content) == 0) {
        c->kept = 1;
        return;
    }
    const char *name = text_quoted(c->job->checkpoint), *why = strerror(errno);
    if (last)
        tl_runtime_error("cannot write the checkpoint %s: %s; %s", name, why,
                         c->kept ? "it holds an earlier state of the run"
                                 : "no checkpoint of this run was written");
    fprintf(stderr, "tracklab: warning: cannot write the checkpoint %s: %s; %s\n", name, why,
            c->kept ? "the previous one is kept" : "none is written yet; the run goes on");
}

/* Test hook (tests/checkpoint_resume.sh): TRACKLAB_TEST_ROUND_PAUSE=SECONDS sleeps after
 * every round of a checkpointed run, so that a run of few samples lasts long enough to be
 * stopped midway, without taking the machine's time a long run would. */
static void round_pause_for_tests(void)
{
    static double pause = -1.0;
    if (pause < 0.0) {
        const char *seconds = getenv("TRACKLAB_TEST_ROUND_PAUSE");
        pause = seconds ? atof(seconds) : 0.0;
    }
    if (pause > 0.0) {
        struct timespec t = {(time_t)pause, (long)(1e9 * (pause - (double)(time_t)pause))};
        nanosleep(&t, NULL);
    }
}

static int after_round(void *data, const struct run_state *state)
{
    struct checkpointing *c = data;
    round_pause_for_tests();
    double now = monotonic_seconds();
    if (stop_signal || now - c->last >= c->job->checkpoint_every) {
        write_checkpoint(c, state, stop_signal != 0);
        c->last = now;
    }
    return stop_signal != 0;
}

static void catch_stop_signals(void)
{
    static const int signals[] = {SIGINT, SIGTERM, SIGHUP};
    handle_signals(signals, (int)(sizeof signals / sizeof signals[0]), note_signal);
}

/* ---- resuming ---- */

/* --resume's file for a run built from the options: read, checked in every field against
 * its header, and held to the run (its medium, estimator, axes, tile and sample range). */
static struct partial *resumed_for_options(const char *path, const struct run_definition *run)
{
    struct partial *p = malloc(sizeof *p);
    if (!p)
        tl_runtime_error("out of memory for --resume's file");
    char error[512];
    if (partial_read(path, p, error, sizeof error) != 0)
        tl_usage_error("--resume: %s", error);
    struct run_definition recorded;
    partial_run_definition(p, path, &recorded);
    const char *why = partial_mismatch(p, run);
    const struct tile *t = &recorded.tile;
    int same_part = t->x0 == run->tile.x0 && t->x1 == run->tile.x1 && t->y0 == run->tile.y0 &&
                    t->y1 == run->tile.y1 && recorded.sample_begin == run->sample_begin;
    partial_run_free(&recorded);
    if (why)
        tl_usage_error("--resume %s belongs to another run: %s", text_quoted(path), why);
    if (!same_part)
        tl_usage_error("--resume %s holds another tile or sample range than this run",
                       text_quoted(path));
    return p;
}

void render_job_check_resume(struct render_job *job)
{
    if (!job->resume || job->resumed)
        return;
    const struct run_definition *run = &job->request->run;
    /* A run built from the file (run_request_resume) read it already. */
    struct partial *p =
        job->request->resumed ? job->request->resumed : resumed_for_options(job->resume, run);
    job->request->resumed = NULL;
    const char *name = text_quoted(job->resume);
    if (p->state.next_sample > run->sample_end)
        tl_usage_error("--resume %s already holds %llu samples, more than --samples %llu; give "
                       "at least that many",
                       name, (unsigned long long)p->state.next_sample,
                       (unsigned long long)run->sample_end);
    job->resumed = p;
}

static void resume_state(struct render_job *job, const struct run_setup *setup,
                         struct run_state *state)
{
    render_job_check_resume(job);
    struct partial *p = job->resumed;
    const struct run_definition *run = setup->run;
    int same = p->count == setup->count;
    for (int i = 0; same && i < p->count; i++)
        same = p->index[i] == (uint32_t)setup->configs[i].index;
    if (!same)
        tl_usage_error("--resume %s holds other configurations than this run",
                       text_quoted(job->resume));
    /* The snapshots still to take: --snapshots where given, else the ones the run planned. */
    if (job->snapshot_count > 0)
        run_state_continue(state, &p->state, run->sample_end, job->snapshots, job->snapshot_count);
    else
        run_state_continue(state, &p->state, run->sample_end, p->snapshot_plan,
                           p->snapshot_plan_count);
    partial_free(p);
    free(p);
    job->resumed = NULL;
}

/* ---- the run ---- */

static void add_device_metadata(struct result *r, const struct device_runner *runners, int count,
                                const struct run_setup *setup)
{
    char devices[1024] = "", platforms[1024] = "", drivers[1024] = "";
    for (int i = 0; i < count; i++) {
        const struct cl_target *t = &runners[i].target;
        snprintf(devices + strlen(devices), sizeof devices - strlen(devices), "%s%s", i ? "; " : "",
                 t->name);
        snprintf(platforms + strlen(platforms), sizeof platforms - strlen(platforms), "%s%s %s",
                 i ? "; " : "", t->platform_name, t->platform_version);
        snprintf(drivers + strlen(drivers), sizeof drivers - strlen(drivers), "%s%s, driver %s",
                 i ? "; " : "", t->version, t->driver_version);
    }
    metadata_text(&r->metadata, "device", "%s", devices);
    metadata_text(&r->metadata, "platform", "%s", platforms);
    metadata_text(&r->metadata, "driver", "%s", drivers);
    for (int d = 0; d < 2; d++) {
        if (!runners[0].kernels[d].program)
            continue;
        char variant[256];
        device_kernel_describe(&runners[0].kernels[d], setup, d, variant, sizeof variant);
        metadata_text(&r->metadata, d ? "kernel_double" : "kernel_float", "%s", variant);
    }
}

static void report_kernels(const struct device_runner *runners, int count,
                           const struct run_setup *setup)
{
    for (int i = 0; i < count; i++)
        for (int d = 0; d < 2; d++) {
            const struct device_kernel *k = &runners[i].kernels[d];
            if (!k->program)
                continue;
            char variant[256];
            device_kernel_describe(k, setup, d, variant, sizeof variant);
            fprintf(stderr,
                    "tracklab: device [%d] kernel for %d configurations: %s (build "
                    "options %s%s)\n",
                    runners[i].target.index, runners[i].classes[d].count, variant, k->options,
                    k->kept_binary ? "; the binary kept by an earlier run" : "");
        }
}

/* "outputs": the paths the job writes ("-" for stdout). */
static void json_outputs(struct json_writer *w, const struct render_outputs *o,
                         const char *checkpoint)
{
    json_array(w, "outputs");
    const char *paths[] = {o->exr, o->csv, o->partial, o->json, checkpoint};
    for (size_t i = 0; i < sizeof paths / sizeof paths[0]; i++)
        if (paths[i])
            json_string(w, NULL, paths[i]);
    if (o->png) {
        char mean[4096], variance[4096];
        preview_paths("--png", o->png, mean, variance, sizeof mean);
        json_string(w, NULL, mean);
        json_string(w, NULL, variance);
    }
    json_close(w);
}

void render_job_dry_run(const struct render_job *job, const struct cl_target *targets, int count)
{
    const struct run_request *request = job->request;
    const struct run_definition *run = &request->run;
    int has_fp64 = 1;
    for (int i = 0; i < count; i++) {
        cl_check_variant_request(&targets[i], &request->variant);
        device_runner_check_grid(&targets[i], run);
        has_fp64 &= targets[i].has_fp64;
    }
    struct run_setup setup;
    run_setup_build(&setup, run, has_fp64);
    const struct tile *t = &run->tile;
    struct json_writer w;
    json_begin(&w, stdout);
    json_string(&w, "estimator", run->estimator->name);
    json_string(&w, "sampling", estimator_sampling_name(run->estimator, run->sampling));
    json_string(&w, "profile", run->profile.name);
    json_real(&w, "transmittance", run_transmittance(run));
    json_integer(&w, "width", run->plane.width);
    json_integer(&w, "height", run->plane.height);
    json_array(&w, "tile");
    json_integer(&w, NULL, t->x0);
    json_integer(&w, NULL, t->x1);
    json_integer(&w, NULL, t->y0);
    json_integer(&w, NULL, t->y1);
    json_close(&w);
    json_integer(&w, "configurations", setup.count);
    json_integer(&w, "double_precision_configurations", setup.double_count);
    json_integer(&w, "samples", (int64_t)run->samples);
    json_array(&w, "sample_range");
    json_integer(&w, NULL, (int64_t)run->sample_begin);
    json_integer(&w, NULL, (int64_t)run->sample_end);
    json_close(&w);
    json_real(&w, "expected_lookups", setup.expected_lookups);
    json_array(&w, "devices");
    for (int i = 0; i < count; i++)
        json_string(&w, NULL, targets[i].name);
    json_close(&w);
    json_outputs(&w, &job->outputs, job->checkpoint);
    json_end(&w);
    run_setup_free(&setup);
}

/* Where a render's wall time went, for -v: what runs outside the kernels is what a faster
 * kernel cannot win back. */
struct time_split {
    double start, medium, devices, builds, writing;
};

static void report_time_split(const struct time_split *s, const struct run_setup *setup,
                              double kernels)
{
    double total = monotonic_seconds() - s->start;
    double outside = total - kernels;
    double rest = outside - s->medium - s->devices - setup->closed_form_seconds -
                  setup->planning_seconds - s->builds - s->writing;
    fprintf(stderr,
            "tracklab: time: %.2f s in all; kernels %.2f s, outside them %.2f s (%.0f%%): "
            "medium %.2f s, devices %.2f s, closed forms %.2f s, planning %.2f s, kernel "
            "builds %.2f s, writing %.2f s, the rest %.2f s\n",
            total, kernels, outside, total > 0.0 ? 100.0 * outside / total : 0.0, s->medium,
            s->devices, setup->closed_form_seconds, setup->planning_seconds, s->builds, s->writing,
            rest);
}

void render_job_run(struct render_job *job, const struct cl_target *targets, int count,
                    struct render_summary *summary)
{
    struct run_request *request = job->request;
    const struct run_definition *run = &request->run;
    int has_fp64 = 1;
    for (int i = 0; i < count; i++)
        has_fp64 &= targets[i].has_fp64;
    for (int i = 0; i < count; i++) {
        cl_check_variant_request(&targets[i], &request->variant);
        device_runner_check_grid(&targets[i], run);
    }
    struct time_split split = {.start = job->started > 0.0 ? job->started : monotonic_seconds(),
                               .medium = job->medium_seconds,
                               .devices = job->device_seconds};
    struct run_setup setup;
    run_setup_build(&setup, run, has_fp64);
    if (!request->quiet && !job->quiet_devices)
        for (int i = 0; i < count; i++)
            fprintf(stderr, "tracklab: device [%d] %s (%s)\n", targets[i].index, targets[i].name,
                    targets[i].platform_name);
    struct config_class classes[2];
    config_classes_build(classes, &setup);
    struct run_state state;
    if (job->resume)
        resume_state(job, &setup, &state);
    else
        run_state_init(&state, setup.count, run->sample_begin, run->sample_end, job->snapshots,
                       job->snapshot_count);

    struct device_runner *runners = calloc((size_t)count, sizeof *runners);
    if (!runners)
        tl_runtime_error("out of memory");
    double builds_start = monotonic_seconds();
    for (int i = 0; i < count; i++)
        device_runner_open(&runners[i], &targets[i], &setup, classes, &request->variant);
    split.builds = monotonic_seconds() - builds_start;

    struct result result;
    result_init(&result, run, &setup, NULL);
    add_device_metadata(&result, runners, count, &setup);
    /* An existing checkpoint is the file this run resumes (render_job_plan). */
    struct checkpointing checkpointing = {job, &setup, &result.metadata, monotonic_seconds(),
                                          job->checkpoint && access(job->checkpoint, F_OK) == 0};
    if (request->verbose)
        report_kernels(runners, count, &setup);
    struct run_loop_options options = {.quiet = request->quiet,
                                       .verbose = request->verbose && !request->quiet,
                                       .label = job->label,
                                       .fixed_chunks = request->fixed_chunks};
    if (job->checkpoint) {
        catch_stop_signals();
        options.after_round = after_round;
        options.data = &checkpointing;
    }
    struct run_totals totals;
    run_loop(&state, &setup, runners, count, &options, &totals);
    if (stop_signal) {
        fprintf(stderr, "tracklab: stopped by signal %d; checkpoint %s holds %llu samples\n",
                (int)stop_signal, text_quoted(job->checkpoint),
                (unsigned long long)state.next_sample);
        outputs_discard();
        signal(stop_signal, SIG_DFL);
        raise(stop_signal);
    }
    if (job->checkpoint)
        write_checkpoint(&checkpointing, &state, 1);

    struct moments *stats = malloc((size_t)setup.count * sizeof *stats);
    if (!stats)
        tl_runtime_error("out of memory");
    for (int i = 0; i < setup.count; i++)
        run_state_result(&state, i, &stats[i]);
    result.stats = stats;
    memset(summary, 0, sizeof *summary);
    summary->seconds = totals.seconds;
    summary->samples = totals.samples;
    summary->lookups = totals.lookups;
    summary->crossings = totals.crossings;
    metadata_real(&result.metadata, "seconds", totals.seconds);
    render_add_snapshots(&result, &state);
    double writing_start = monotonic_seconds();
    render_write_outputs(&job->outputs, &result, &state, summary);
    split.writing = monotonic_seconds() - writing_start;
    render_report(&result, summary, request->quiet);
    if (request->verbose && !request->quiet)
        report_time_split(&split, &setup, totals.seconds);

    result_free(&result);
    free(stats);
    for (int i = 0; i < count; i++)
        device_runner_close(&runners[i]);
    free(runners);
    run_state_free(&state);
    config_classes_free(classes);
    run_setup_free(&setup);
}

void render_add_snapshots(struct result *r, const struct run_state *state)
{
    r->snapshot_count = state->snapshots_taken;
    r->snapshot_at = state->snapshot_at;
    r->snapshots = state->snapshots;
    if (state->snapshots_taken == 0)
        return;
    char list[JSON_MAX_ARRAY * 24] = "";
    for (int s = 0; s < state->snapshots_taken; s++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%llu", s ? "," : "",
                 (unsigned long long)state->snapshot_at[s]);
    metadata_text(&r->metadata, "snapshots", "%s", list);
}

/* Test hook (tests/interruption.sh): TRACKLAB_TEST_PAUSE_WRITING=SECONDS pauses after the
 * first output's temporary is written, so that a signal can arrive mid-write. */
static void pause_for_tests(void)
{
    const char *seconds = getenv("TRACKLAB_TEST_PAUSE_WRITING");
    if (!seconds)
        return;
    fprintf(stderr, "tracklab: test hook: pausing %s s while writing\n", seconds);
    sleep((unsigned)atoi(seconds));
}

void render_write_outputs(const struct render_outputs *o, const struct result *r,
                          const struct run_state *state, struct render_summary *summary)
{
    summary->configurations = r->setup->count;
    summary->unmeasured = result_unmeasured(r);
    summary->double_count = r->setup->double_count;
    if (o->csv)
        csv_write_result(output_temp(o->csv), o->csv, r);
    pause_for_tests();
    if (o->exr)
        exr_write_result(output_temp(o->exr), o->exr, r);
    if (o->png) {
        char mean[4096], variance[4096];
        preview_paths("--png", o->png, mean, variance, sizeof mean);
        previews_write(output_temp(mean), output_temp(variance), r);
    }
    if (o->partial &&
        partial_write(output_temp(o->partial), r->run, r->setup, state, &r->metadata) != 0)
        tl_runtime_error("cannot write %s: %s", text_quoted(o->partial), strerror(errno));
    if (o->json)
        render_write_json(output_temp(o->json), o, r, summary);
    snprintf(summary->outputs, sizeof summary->outputs, "%s", outputs_commit());
}

/* ", N segment crossings" where the run's rays have majorant segments, else nothing. */
static const char *crossings_words(const struct run_definition *run, const struct render_summary *s)
{
    static char words[64];
    words[0] = '\0';
    if (run_walks_segments(run))
        snprintf(words, sizeof words, ", %.4g segment crossings", (double)s->crossings);
    return words;
}

void render_report(const struct result *r, const struct render_summary *s, int quiet)
{
    if (!quiet)
        fprintf(stderr,
                "tracklab: %s on %s T=%.4g: %d configurations (%d in double), %.4g samples, "
                "%.4g lookups%s in %.2f s (%.4g lookups/s)\n",
                r->run->estimator->name, r->run->profile.name, r->setup->context.transmittance,
                s->configurations, s->double_count, (double)s->samples, (double)s->lookups,
                crossings_words(r->run, s), s->seconds,
                s->seconds > 0 ? (double)s->lookups / s->seconds : 0.0);
    if (s->unmeasured > 0)
        fprintf(stderr,
                "tracklab: warning: %d configurations had samples that were not finite or ran "
                "into the point cap; their measured columns are NaN (see the nonfinite and "
                "truncated columns)\n",
                s->unmeasured);
}

void render_write_json(const char *path, const struct render_outputs *o, const struct result *r,
                       const struct render_summary *s)
{
    FILE *file = fopen(path, "w");
    if (!file)
        tl_runtime_error("cannot write %s: %s", text_quoted(output_named(path)), strerror(errno));
    struct json_writer w;
    json_begin(&w, file);
    json_integer(&w, "configurations", s->configurations);
    json_integer(&w, "double_precision_configurations", s->double_count);
    json_integer(&w, "unmeasured_configurations", s->unmeasured);
    json_integer(&w, "samples", (int64_t)s->samples);
    json_integer(&w, "lookups", (int64_t)s->lookups);
    if (run_walks_segments(r->run))
        json_integer(&w, "crossings", (int64_t)s->crossings);
    json_real(&w, "seconds", s->seconds);
    json_real(&w, "lookups_per_second", s->seconds > 0 ? (double)s->lookups / s->seconds : 0.0);
    json_outputs(&w, o, NULL);
    json_object(&w, "metadata");
    json_metadata(&w, &r->metadata);
    json_close(&w);
    json_end(&w);
    output_close_checked(file, path);
}
