#include "cli/commands.h"

#include "cl/ceiling.h"
#include "cl/run_loop.h"
#include "cli/cost_fit.h"
#include "cli/run_request.h"
#include "cli/values.h"
#include "core/fail.h"
#include "core/precision.h"
#include "core/result.h"
#include "io/json.h"
#include "io/output_files.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#else
static void omp_set_num_threads(int threads)
{
    (void)threads;
}
static int omp_get_max_threads(void)
{
    return 1;
}
#endif

/* The human-readable report: stdout, or stderr when the JSON summary goes to stdout. */
static FILE *report;

enum { MAX_REPEAT = 64 };

struct side {
    const char *label;
    double seconds[MAX_REPEAT], median;
    struct run_totals totals;
    struct moments *stats;
};

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(const double *values, int count)
{
    double sorted[MAX_REPEAT];
    memcpy(sorted, values, (size_t)count * sizeof *values);
    qsort(sorted, (size_t)count, sizeof *sorted, compare_doubles);
    return count % 2 ? sorted[count / 2] : 0.5 * (sorted[count / 2 - 1] + sorted[count / 2]);
}

static void collect(const struct run_state *state, struct moments *stats)
{
    for (int i = 0; i < state->count; i++)
        run_state_result(state, i, &stats[i]);
}

/* One timed kernel run of the setup (the kernels already built). */
static void time_kernel(const struct run_setup *setup, struct device_runner *runner,
                        struct run_totals *totals, struct moments *stats)
{
    struct run_state state;
    run_state_init(&state, setup->count, 0, setup->run->samples, NULL, 0);
    struct run_loop_options options = {.quiet = 1};
    run_loop(&state, setup, runner, 1, &options, totals);
    collect(&state, stats);
    run_state_free(&state);
}

static void time_host(const struct run_setup *setup, const struct config_class classes[2],
                      struct run_totals *totals, struct moments *stats)
{
    struct run_state state;
    run_state_init(&state, setup->count, 0, setup->run->samples, NULL, 0);
    run_loop_host(&state, setup, classes, totals);
    collect(&state, stats);
    run_state_free(&state);
}

static void print_side(const struct side *s)
{
    fprintf(report, "%-8s %9.3f s  %12.5g lookups  %12.5g lookups/s  %12.5g samples/s\n", s->label,
            s->median, (double)s->totals.lookups, (double)s->totals.lookups / s->median,
            (double)s->totals.samples / s->median);
}

/* Lookups against the closed-form cost: within 5 sd of the total, by the estimators' count
 * variances (Poisson where they give none; exact for fixed costs), and kernel against
 * host: the same random numbers give the same lookups but where a device's log or exp
 * rounds a step across the segment's end. */
static int check_lookups(const struct run_setup *setup, const struct side *kernel,
                         const struct side *host, struct json_writer *json)
{
    double expected = 0.0, variance = 0.0, samples = (double)setup->run->samples;
    for (int i = 0; i < setup->count; i++) {
        const struct config_setup *c = &setup->configs[i];
        expected += samples * c->reference.cost;
        variance += samples * c->reference.cost_variance;
    }
    double deviation = (double)kernel->totals.lookups - expected;
    double z = variance > 0.0                       ? deviation / sqrt(variance)
               : fabs(deviation) <= 1e-9 * expected ? 0.0
                                                    : INFINITY;
    double difference = fabs((double)kernel->totals.lookups - (double)host->totals.lookups) /
                        fmax((double)host->totals.lookups, 1.0);
    int ok = fabs(z) < 5.0 && difference <= 1e-5;
    fprintf(report,
            "lookups: kernel %.8g, host %.8g (relative difference %.2g), expected %.8g: z = %+.2f "
            "%s\n",
            (double)kernel->totals.lookups, (double)host->totals.lookups, difference, expected, z,
            ok ? "ok" : "MISMATCH");
    json_real(json, "lookups_expected", expected);
    json_real(json, "lookups_zscore", z);
    json_real(json, "lookups_relative_difference", difference);
    return ok;
}

/* The relative rounding error of one sample's value: the rounding allowance of a sample with
 * as many points as a sample exceeds with probability 2^-64 (the huge weights that carry a
 * heavy-tailed mean are those of long paths). */
static double sample_rounding_bound(const struct run_setup *setup, int i)
{
    const struct config_setup *c = &setup->configs[i];
    const struct estimator *e = setup->run->estimator;
    double gain = e->rounding_gain ? e->rounding_gain(&setup->context, c->params) : 1.0;
    return precision_rounding_bias(c->points_quantile, gain, c->use_double);
}

/* Kernel and host run the same source on the same random numbers, so a configuration's two
 * means differ by rounding alone (core/precision.h), and by the samples whose path a
 * rounding changed (a branch flip: core/moments.h). A flip that moves a step across a
 * segment's end changes the lookup count, by one at least, so the counts' difference
 * bounds those; one that moves a uniform across a 0/1 decision's threshold may leave the
 * count as it was, so a configuration of random paths (a lookup count with variance) that
 * only one flipped sample explains is counted as such. Every sample's thresholds move by at most
 * its rounding bound r, so a lookup flips with probability at most 2 r: all flips together stay
 * within a Poisson bound (5 sd) of the sum of 2 r over the lookups, where a biased kernel would
 * move almost every configuration. Every configuration with measured means on both sides is
 * compared, and a run with none compared fails. */
static int check_agreement(const struct run_setup *setup, const struct side *kernel,
                           const struct side *host, struct json_writer *json)
{
    double worst = 0.0, flips_expected = 0.0;
    int compared = 0, beyond = 0;
    uint64_t counted_flips = 0, inferred_flips = 0;
    for (int i = 0; i < setup->count; i++) {
        const struct moments *a = &kernel->stats[i], *b = &host->stats[i];
        if (!result_measured(a) || !result_measured(b))
            continue;
        compared++;
        double rounding = sample_rounding_bound(setup, i);
        flips_expected +=
            2.0 * rounding * (double)(a->lookups > b->lookups ? a->lookups : b->lookups);
        uint64_t flips =
            a->lookups > b->lookups ? a->lookups - b->lookups : b->lookups - a->lookups;
        counted_flips += flips;
        double ratio = moments_paired_ratio(a, b, rounding, (double)flips);
        int random_path = setup->configs[i].reference.cost_variance > 0.0;
        if (!(ratio <= 1.0) && flips == 0 && random_path) {
            double one_flip = moments_paired_ratio(a, b, rounding, 1.0);
            if (one_flip <= 1.0) {
                inferred_flips++;
                ratio = one_flip;
            }
        }
        if (!(ratio <= 1.0))
            beyond++;
        worst = isnan(ratio) ? INFINITY : fmax(worst, ratio);
    }
    double flip_limit = flips_expected + 5.0 * sqrt(flips_expected) + 5.0;
    double flips = (double)(counted_flips + inferred_flips);
    int ok = compared > 0 && beyond == 0 && flips <= flip_limit;
    fprintf(report,
            "kernel vs host means (paired): largest |difference| / allowance = %.3g over %d of %d "
            "configurations, %d beyond it; branch flips %.0f (%.0f in the lookup counts, %.0f "
            "inferred), at most %.3g expected %s\n",
            worst, compared, setup->count, beyond, flips, (double)counted_flips,
            (double)inferred_flips, flip_limit, ok ? "ok" : "MISMATCH");
    json_real(json, "agreement_largest_ratio", worst);
    json_integer(json, "agreement_compared", compared);
    json_integer(json, "agreement_beyond", beyond);
    json_real(json, "agreement_flips", flips);
    json_real(json, "agreement_flip_limit", flip_limit);
    return ok;
}

/* The cost model through this plane and one of half its x range (cli/cost_fit.h); returns
 * the seconds per sample. */
static double report_cost_fit(const struct side *kernel, const struct plane_timing *h,
                              struct json_writer *json)
{
    struct plane_timing full = {.seconds = kernel->median,
                                .samples = (double)kernel->totals.samples,
                                .lookups = (double)kernel->totals.lookups};
    struct cost_model c = cost_model_fit(&full, h);
    fprintf(report,
            "cost model (kernel): %.3g ns per sample + %.3g ns per lookup (from this plane and "
            "one of half its x range: %.4g s for %.4g lookups)\n",
            1e9 * c.per_sample, 1e9 * c.per_lookup, h->seconds, h->lookups);
    json_real(json, "seconds_per_sample", c.per_sample);
    json_real(json, "seconds_per_lookup", c.per_lookup);
    return c.per_sample;
}

/* The ceiling kernel on the precision class most configurations use; returns its median
 * lookups/s. */
static double report_ceiling(struct device_runner *runner, int repeat)
{
    int use_double = runner->classes[0].count == 0;
    double seconds[MAX_REPEAT];
    struct ceiling ceiling;
    ceiling_measure(runner, use_double, repeat, 0.3, seconds, &ceiling);
    double rate = ceiling.lookups / median(seconds, repeat);
    fprintf(report,
            "ceiling:  %12.5g lookups/s (kernels/tl_ceiling.h: a quarter Philox block, %s, the "
            "profile and a weight update per lookup; %d lanes, %s, every lane busy)\n",
            rate, ceiling.flights ? "a free flight" : "a constant step",
            runner->kernels[use_double].variant.lanes, use_double ? "double" : "float");
    return rate;
}

/* The kernel's time split by the cost fit and the ceiling: lookups at the ceiling's rate,
 * the per-sample term of the fit, and the rest (work per lookup above the ceiling). */
static void report_split(const struct side *kernel, double ceiling_rate, double per_sample,
                         struct json_writer *json)
{
    double total = kernel->median, lookups = (double)kernel->totals.lookups;
    double irreducible = lookups / ceiling_rate;
    double samples = per_sample * (double)kernel->totals.samples;
    double rest = total - irreducible - samples;
    fprintf(report,
            "kernel at %.1f%% of the ceiling; its time: lookups at the ceiling %.1f%%, per-sample "
            "work %.1f%% (%.3g lookups' worth per sample), the rest %.1f%%\n",
            100.0 * irreducible / total, 100.0 * irreducible / total, 100.0 * samples / total,
            per_sample * ceiling_rate, 100.0 * rest / total);
    json_real(json, "ceiling_fraction", irreducible / total);
    json_real(json, "per_sample_lookups_worth", per_sample * ceiling_rate);
}

/* The JSON summary's file (NULL without --json: the writer then writes nothing). */
static FILE *open_json(const char *path, struct json_writer *json)
{
    FILE *file = NULL;
    if (path && !(file = fopen(output_temp(path), "w")))
        tl_runtime_error("cannot write %s", path);
    json_begin(json, file);
    return file;
}

static void close_json(FILE *file, const char *path)
{
    if (!file)
        return;
    output_close_checked(file, path);
    outputs_commit();
}

int command_bench(int argc, char **argv)
{
    struct parsed_args args;
    if (parse_arguments_or_help(CMD_BENCH, argc, argv, 0, &args))
        return TL_EXIT_OK;
    static struct run_request request;
    struct run_defaults defaults = {"rrt", "bump", 0.05, 1024, 0, 0};
    /* A one-row plane has 256 configurations, not 65536: as many samples in all. */
    const struct estimator *chosen =
        estimator_find(args.value[OPT_ESTIMATOR] ? args.value[OPT_ESTIMATOR] : "rrt");
    if (chosen && chosen->y_param < 0)
        defaults.samples = 1024 * 256;
    run_request_build(&request, &args, &defaults);
    int repeat = args.value[OPT_REPEAT]
                     ? (int)parse_count("--repeat", args.value[OPT_REPEAT], 1, MAX_REPEAT)
                     : 3;
    if (args.value[OPT_HOST_THREADS])
        omp_set_num_threads(
            (int)parse_count("--host-threads", args.value[OPT_HOST_THREADS], 1, 1024));
    report = stdout;
    if (args.value[OPT_JSON]) {
        output_plan("--json", args.value[OPT_JSON], FORMAT_JSON);
        if (strcmp(args.value[OPT_JSON], "-") == 0)
            report = stderr;
    }

    struct cl_target target;
    cl_choose_device(request.device_spec, &target);
    const struct run_definition *run = &request.run;
    struct run_setup setup;
    run_setup_build(&setup, run, target.has_fp64);
    struct config_class classes[2];
    config_classes_build(classes, &setup);
    struct device_runner runner;
    device_runner_open(&runner, &target, &setup, classes, &request.variant);

    fprintf(report,
            "workload: %s on %s T=%g, %dx%d plane, %llu samples per configuration, seed %u\n",
            run->estimator->name, run->profile.name, run_transmittance(run), run->plane.width,
            run->plane.height, (unsigned long long)run->samples, run->seed);
    for (int d = 0; d < 2; d++)
        if (runner.kernels[d].program)
            fprintf(report, "kernel:   [%d] %s (%s), %d configurations in %s: %s\n", target.index,
                    target.name, target.platform_name, classes[d].count, d ? "double" : "float",
                    runner.kernels[d].variant.reason);
    fprintf(report, "host:     scalar C, %s, %d thread%s\n",
#ifdef _OPENMP
            "OpenMP",
#else
            "no OpenMP",
#endif
            omp_get_max_threads(), omp_get_max_threads() == 1 ? "" : "s");

    if (args.value[OPT_CEILING]) {
        double rate = report_ceiling(&runner, repeat);
        struct json_writer json;
        FILE *json_file = open_json(args.value[OPT_JSON], &json);
        json_string(&json, "device", target.name);
        json_real(&json, "ceiling_lookups_per_second", rate);
        json_end(&json);
        close_json(json_file, args.value[OPT_JSON]);
        device_runner_close(&runner);
        config_classes_free(classes);
        run_setup_free(&setup);
        run_request_free(&request);
        return TL_EXIT_OK;
    }
    size_t bytes = (size_t)setup.count * sizeof(struct moments);
    struct side kernel = {.label = "kernel", .stats = malloc(bytes)};
    struct side host = {.label = "host", .stats = malloc(bytes)};
    if (!kernel.stats || !host.stats)
        tl_runtime_error("out of memory");
    /* Every kernel run before the host's: OpenMP's threads, which spin a while after a
     * parallel region, would otherwise take cores from the device's threads. */
    for (int i = 0; i < repeat; i++) {
        time_kernel(&setup, &runner, &kernel.totals, kernel.stats);
        kernel.seconds[i] = kernel.totals.seconds;
    }
    struct run_definition half_run = half_x_plane(&request.run);
    struct plane_timing half = time_plane(&half_run, &target, &request.variant, repeat, NULL);
    double ceiling_rate = report_ceiling(&runner, repeat);
    for (int i = 0; i < repeat; i++) {
        time_host(&setup, classes, &host.totals, host.stats);
        host.seconds[i] = host.totals.seconds;
    }
    kernel.median = median(kernel.seconds, repeat);
    host.median = median(host.seconds, repeat);
    fprintf(report, "median of %d runs:\n", repeat);
    print_side(&kernel);
    print_side(&host);
    double ratio = host.median / kernel.median;
    fprintf(report, "ratio kernel/host (lookups per second): %.2f\n", ratio);

    struct json_writer json;
    FILE *json_file = open_json(args.value[OPT_JSON], &json);
    json_string(&json, "estimator", run->estimator->name);
    json_string(&json, "profile", run->profile.name);
    json_real(&json, "transmittance", run_transmittance(run));
    json_integer(&json, "configurations", setup.count);
    json_integer(&json, "samples", (int64_t)run->samples);
    json_string(&json, "device", target.name);
    json_string(&json, "variant", runner.kernels[setup.double_count == setup.count].variant.reason);
    json_real(&json, "kernel_seconds", kernel.median);
    json_real(&json, "host_seconds", host.median);
    json_real(&json, "kernel_lookups_per_second", (double)kernel.totals.lookups / kernel.median);
    json_real(&json, "host_lookups_per_second", (double)host.totals.lookups / host.median);
    json_real(&json, "ratio", ratio);
    json_integer(&json, "lookups", (int64_t)kernel.totals.lookups);
    int ok = check_lookups(&setup, &kernel, &host, &json) &
             check_agreement(&setup, &kernel, &host, &json);
    double per_sample = report_cost_fit(&kernel, &half, &json);
    json_real(&json, "ceiling_lookups_per_second", ceiling_rate);
    report_split(&kernel, ceiling_rate, per_sample, &json);
    json_boolean(&json, "ok", ok);
    json_end(&json);
    close_json(json_file, args.value[OPT_JSON]);

    free(kernel.stats);
    free(host.stats);
    device_runner_close(&runner);
    config_classes_free(classes);
    run_setup_free(&setup);
    run_request_free(&request);
    return ok ? TL_EXIT_OK : TL_EXIT_RUNTIME;
}
