/* tracklab sweep: every estimator, majorant grid resolution and control of the lists on one
 * image of a volume, each measured as an image: the error summed over its rays (the
 * variance, or for a biased estimator N (mean - T)^2, which estimates N times the N-sample
 * MSE without bias), the lookups and the segment ends crossed (DDA steps) per ray and
 * sample, and the kernel's seconds, with the closed forms' error, lookups and crossings
 * where they exist; a table in CSV and Markdown, and each estimator's best (the least
 * error x lookups). */
#include "cli/commands.h"

#include "cli/arguments.h"
#include "cli/image_measurement.h"
#include "cli/volume_request.h"
#include "cli/values.h"
#include "core/fail.h"
#include "core/result.h"
#include "core/text.h"
#include "io/output_files.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_CASES = 512, MAX_LIST = 16 };

struct sweep_case {
    const struct estimator *estimator;
    int cells;
    const char *control; /* "-" for an estimator without one */
    int rays, empty;
    double samples;
    double error, error_ref, error_z; /* summed over the rays; z from the closed forms */
    double lookups, lookups_ref;      /* per ray and sample */
    double lookups_z;                 /* their difference in standard errors */
    double crossings, crossings_ref;  /* per ray and sample, measured and expected */
    double seconds;                   /* the kernel's, for the whole image */
    int best;                         /* the least error x lookups of its estimator */
};

/* "1,2,4" into whole numbers from 1 to 1 << 16. */
static int parse_cells(const char *text, int out[MAX_LIST])
{
    int count = 0;
    const char *at = text;
    while (*at) {
        char word[32];
        size_t length = strcspn(at, ",");
        if (length == 0 || length >= sizeof word || count == MAX_LIST)
            tl_usage_error("--majorant-grid %s: give up to %d cell counts N,N,... (1 = one "
                           "global majorant)",
                           text_quoted(text), MAX_LIST);
        memcpy(word, at, length);
        word[length] = '\0';
        out[count++] = (int)parse_count("--majorant-grid", word, 1, 1 << 16);
        at += length + (at[length] == ',');
    }
    return count;
}

/* "mean,none" into words of --control (checked when each run is built). */
static int parse_controls(char *text, const char *out[MAX_LIST])
{
    int count = 0;
    for (char *word = strtok(text, ","); word; word = strtok(NULL, ","))
        if (count < MAX_LIST)
            out[count++] = word;
    if (count == 0)
        tl_usage_error("--control: give one or more of none, mean, mid, min, comma-separated");
    return count;
}

static int has_control(const struct estimator *e)
{
    return estimator_param_index(e, "mu_c") >= 0;
}

static void measure(struct sweep_case *k, const struct parsed_args *args,
                    const struct cl_target *target)
{
    struct parsed_args a = *args;
    char cells[16];
    snprintf(cells, sizeof cells, "%d", k->cells);
    a.value[OPT_ESTIMATOR] = k->estimator->name;
    a.value[OPT_ESTIMATORS] = NULL;
    a.value[OPT_MAJORANT_GRID] = cells;
    a.value[OPT_CONTROL] = strcmp(k->control, "-") == 0 ? NULL : k->control;
    struct run_defaults defaults = {k->estimator->name, NULL, 0.0, 4096, 0, 0};
    if (!a.value[OPT_SIZE])
        a.value[OPT_SIZE] = "32x32";
    struct image_measurement m;
    image_measure(&m, &a, &defaults, target, 1);
    double n = (double)m.request.run.samples, error_var = 0.0, lookups = 0.0, samples = 0.0;
    double cost_var = 0.0, crossings = 0.0;
    k->rays = m.setup.count;
    k->error = k->error_ref = k->lookups_ref = k->crossings_ref = 0.0;
    for (int i = 0; i < m.setup.count; i++) {
        const struct config_setup *c = &m.setup.configs[i];
        double e, e_ref, e_var;
        image_ray_error(c, &m.stats[i], k->estimator->unbiased, n, &e, &e_ref, &e_var);
        k->empty += c->empty;
        k->error += e;
        k->error_ref += e_ref;
        error_var += e_var;
        k->lookups_ref += c->reference.cost / m.setup.count;
        cost_var += c->reference.cost_variance;
        k->crossings_ref += c->reference.crossings / m.setup.count;
        lookups += (double)m.stats[i].lookups;
        crossings += (double)m.stats[i].crossings;
        samples += (double)(m.stats[i].count + m.stats[i].nonfinite + m.stats[i].truncated);
    }
    k->samples = samples;
    k->lookups = lookups / samples;
    k->crossings = crossings / samples;
    k->error_z = (k->error - k->error_ref) / sqrt(error_var);
    /* The lookups per ray are the mean of the rays' means of N samples each. */
    double lookups_sd = sqrt(cost_var / n) / m.setup.count;
    k->lookups_z = lookups_sd > 0.0               ? (k->lookups - k->lookups_ref) / lookups_sd
                   : k->lookups == k->lookups_ref ? 0.0
                                                  : INFINITY;
    k->seconds = m.timing.seconds;
    image_measurement_free(&m);
}

/* One best per estimator: of equal rows (a control of min where the minorant is 0 is none)
 * the first; a row without a finite error x lookups is never one. */
static void mark_best(struct sweep_case *cases, int count)
{
    for (int i = 0; i < count; i++) {
        double mine = cases[i].error * cases[i].lookups;
        cases[i].best = isfinite(mine);
        for (int j = 0; j < count && cases[i].best; j++) {
            double theirs = cases[j].error * cases[j].lookups;
            if (cases[j].estimator == cases[i].estimator && isfinite(theirs) &&
                (theirs < mine || (theirs == mine && j < i)))
                cases[i].best = 0;
        }
    }
}

static const char *const CSV_HEADER =
    "estimator,majorant_grid,control,rays,empty_rays,samples,error,ref_error,error_z,lookups,"
    "ref_lookups,lookups_z,crossings,ref_crossings,seconds,error_x_lookups,error_x_seconds,best\n";

/* error x seconds: the image's error times the kernel's seconds per sample of every ray. */
static double error_seconds(const struct sweep_case *k)
{
    return k->error * k->seconds / (k->samples / k->rays);
}

static void write_csv(FILE *f, const struct sweep_case *cases, int count)
{
    fputs(CSV_HEADER, f);
    for (int i = 0; i < count; i++) {
        const struct sweep_case *k = &cases[i];
        fprintf(f,
                "%s,%d,%s,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                "%.17g,%d\n",
                k->estimator->name, k->cells, k->control, k->rays, k->empty, k->samples, k->error,
                k->error_ref, k->error_z, k->lookups, k->lookups_ref, k->lookups_z, k->crossings,
                k->crossings_ref, k->seconds, k->error * k->lookups, error_seconds(k), k->best);
    }
}

static void write_markdown(FILE *f, const struct sweep_case *cases, int count, const char *title)
{
    fprintf(f, "%s\n\n", title);
    fputs("| estimator | majorant grid | control | image error | closed form | lookups per "
          "ray | crossings per ray | error x lookups | error x seconds | best |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n",
          f);
    for (int i = 0; i < count; i++) {
        const struct sweep_case *k = &cases[i];
        fprintf(f, "| %s | %d | %s | %.4g | %.4g | %.4g | %.4g | %.4g | %.4g | %s |\n",
                k->estimator->name, k->cells, k->control, k->error, k->error_ref, k->lookups,
                k->crossings, k->error * k->lookups, error_seconds(k), k->best ? "yes" : "");
    }
}

static void write_output(const char *path, const struct sweep_case *cases, int count,
                         const char *title, int markdown)
{
    FILE *f = fopen(output_temp(path), "w");
    if (!f)
        tl_runtime_error("cannot write %s", text_quoted(path));
    if (markdown)
        write_markdown(f, cases, count, title);
    else
        write_csv(f, cases, count);
    output_close_checked(f, path);
}

int command_sweep(int argc, char **argv)
{
    struct parsed_args args;
    if (parse_arguments_or_help(CMD_SWEEP, argc, argv, 0, &args))
        return TL_EXIT_OK;
    if (!args.value[OPT_VOLUME])
        tl_usage_error("sweep needs --volume FILE[:GRID]|NAME: see 'tracklab sweep --help'");
    const struct estimator *estimators[64];
    int estimator_count = parse_estimators(
        args.value[OPT_ESTIMATORS] ? args.value[OPT_ESTIMATORS] : "all", estimators, 0);
    int cells[MAX_LIST];
    int cell_count = parse_cells(
        args.value[OPT_MAJORANT_GRID] ? args.value[OPT_MAJORANT_GRID] : "1,2,4,8,16,32,64", cells);
    char control_text[256];
    snprintf(control_text, sizeof control_text, "%s",
             args.value[OPT_CONTROL] ? args.value[OPT_CONTROL] : "mean");
    const char *controls[MAX_LIST];
    int control_count = parse_controls(control_text, controls);
    if (args.value[OPT_CSV])
        output_plan("--csv", args.value[OPT_CSV], FORMAT_CSV);
    if (args.value[OPT_OUT])
        output_plan("--out", args.value[OPT_OUT], FORMAT_MARKDOWN);

    /* Estimators that do not run on segments take one global majorant only; those without
     * a control, none. */
    struct sweep_case *cases = calloc(MAX_CASES, sizeof *cases);
    if (!cases)
        tl_runtime_error("out of memory");
    int count = 0;
    for (int e = 0; e < estimator_count; e++)
        for (int g = 0; g < cell_count; g++) {
            if (cells[g] > 1 && !estimators[e]->segments)
                continue;
            for (int c = 0; c < (has_control(estimators[e]) ? control_count : 1); c++)
                if (count < MAX_CASES)
                    cases[count++] = (struct sweep_case){
                        .estimator = estimators[e],
                        .cells = cells[g],
                        .control = has_control(estimators[e]) ? controls[c] : "-"};
        }
    if (count == 0)
        tl_usage_error("sweep: no estimator of --estimators runs on these majorant grids; add "
                       "1 to --majorant-grid");
    struct cl_target target;
    cl_choose_device(args.value[OPT_DEVICE], &target);
    for (int i = 0; i < count; i++) {
        measure(&cases[i], &args, &target);
        if (!args.value[OPT_QUIET])
            fprintf(stderr,
                    "tracklab: sweep %d of %d: %s, majorant grid %d, control %s: error "
                    "%.4g, %.4g lookups per ray\n",
                    i + 1, count, cases[i].estimator->name, cases[i].cells, cases[i].control,
                    cases[i].error, cases[i].lookups);
    }
    mark_best(cases, count);
    char title[512], looking[160];
    volume_request_looking(&args, looking, sizeof looking);
    int grid_lookup = args.value[OPT_LOOKUP] && strcmp(args.value[OPT_LOOKUP], "grid") == 0;
    snprintf(title, sizeof title, "Sweep of %s, %s, image %s, %s samples per ray%s",
             args.value[OPT_VOLUME], looking, args.value[OPT_SIZE] ? args.value[OPT_SIZE] : "32x32",
             args.value[OPT_SAMPLES] ? args.value[OPT_SAMPLES] : "4096",
             grid_lookup ? ", grid lookups" : "");
    if (args.value[OPT_CSV])
        write_output(args.value[OPT_CSV], cases, count, title, 0);
    if (args.value[OPT_OUT])
        write_output(args.value[OPT_OUT], cases, count, title, 1);
    if (!args.value[OPT_CSV] && !args.value[OPT_OUT])
        write_markdown(stdout, cases, count, title);
    const char *written = outputs_commit();
    if (!args.value[OPT_QUIET] && written[0])
        fprintf(stderr, "tracklab: wrote %s\n", written);
    free(cases);
    return TL_EXIT_OK;
}
