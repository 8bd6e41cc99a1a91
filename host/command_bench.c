#include "commands.h"

#include "cl_device.h"
#include "fail.h"
#include "options.h"
#include "plane_result.h"
#include "profile.h"
#include "render.h"
#include "run_options.h"
#include "runner.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char BENCH_HELP[] =
    "usage: tracklab bench [options]\n"
    "\n"
    "Times the OpenCL kernel and the scalar C build of the same estimator code (OpenMP over\n"
    "configurations, dynamic schedule) on one workload, in one process, and checks that\n"
    "both count the expected lookups and agree statistically.\n"
    "Default workload: bump at T = 0.05, a 256x256 plane on the default axes, 1024 samples.\n"
    "\n"
    "  --profile NAME|FILE.csv  workload profile (default bump)\n"
    "  --transmittance T|none   (default 0.05)\n"
    "  --repeat R               time each side R times and print the median (default 3)\n"
    "  --host-threads N         OpenMP threads for the C reference (default: all cores)\n"
    "  --size, --samples, --seed, --device, --sampling, --lanes, --local-size as for\n"
    "                           render (size 256x256, samples 1024)\n";

struct bench_side {
    const char *label;
    double seconds[64];
    struct run_totals totals;
    tl_stats *stats;
};

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(const double *values, int count)
{
    double sorted[64];
    memcpy(sorted, values, (size_t)count * sizeof *values);
    qsort(sorted, (size_t)count, sizeof *sorted, compare_doubles);
    return count % 2 ? sorted[count / 2] : 0.5 * (sorted[count / 2 - 1] + sorted[count / 2]);
}

static void print_side(const struct bench_side *side, int repeat)
{
    double seconds = median(side->seconds, repeat);
    printf("%-8s %9.3f s  %12.5g lookups  %12.5g lookups/s  %12.5g samples/s\n", side->label,
           seconds, (double)side->totals.lookups, (double)side->totals.lookups / seconds,
           (double)side->totals.samples / seconds);
}

/* Counted lookups against sum(samples * mubar): a Poisson total, so within 5 of its sd. */
static int check_lookups(const struct plane_result *r, const struct bench_side *side)
{
    double expected = 0.0;
    for (int i = 0; i < plane_size(&r->plane); i++)
        expected += (double)r->samples * r->reference[i].cost;
    double z = ((double)side->totals.lookups - expected) / sqrt(expected);
    printf("%-8s lookups %.6g vs expected %.6g: z = %+.2f %s\n", side->label,
           (double)side->totals.lookups, expected, z, fabs(z) < 5.0 ? "ok" : "MISMATCH");
    return fabs(z) < 5.0;
}

/* Means of the two runs, compared as if independent (they share random numbers, so this is
 * conservative): within 5 standard errors of the difference wherever the sample mean is
 * close to normal (predicted relsd of the sample variance below 0.1; elsewhere one rare
 * sample, drawn differently because a device's log or exp rounds differently, can move a
 * mean by many standard errors). */
static int check_agreement(const struct plane_result *r, const tl_stats *a, const tl_stats *b)
{
    double worst = 0.0;
    int count = plane_size(&r->plane), worst_index = 0, compared = 0;
    for (int i = 0; i < count; i++) {
        if (!(r->reference[i].relsd_variance < 0.1))
            continue;
        compared++;
        double se = sqrt(r->reference[i].variance / (double)a[i].count +
                         r->reference[i].variance / (double)b[i].count);
        double z = se > 0.0 ? fabs(a[i].mean - b[i].mean) / se : 0.0;
        if (z > worst) {
            worst = z;
            worst_index = i;
        }
    }
    printf("kernel vs host means: largest |z| = %.3g over the %d of %d configurations with a "
           "nearly normal mean %s\n",
           worst, compared, count, worst < 5.0 ? "ok" : "MISMATCH");
    if (compared == 0)
        return 1; /* nothing to compare: the lookup checks still apply */
    int ix = worst_index % r->plane.width, iy = worst_index / r->plane.width;
    printf("  at ix=%d iy=%d (mubar %.6g, mu_c %.6g): means %.10g and %.10g, %llu and %llu "
           "samples\n",
           ix, iy, plane_mubar(&r->plane, ix), plane_mu_c(&r->plane, iy), a[worst_index].mean,
           b[worst_index].mean, (unsigned long long)a[worst_index].count,
           (unsigned long long)b[worst_index].count);
    return worst < 5.0;
}

int command_bench(int argc, char **argv)
{
    struct plane_request request;
    plane_request_defaults(&request);
    request.profile_spec = "bump";
    request.transmittance = 0.05;
    request.samples = 1024;
    request.quiet = 1;
    struct run_options run = {0};
    struct arguments args = {argc, argv, 1, "bench"};
    int repeat = 3, host_threads = 0;
    const char *value;
    while (args.next < args.count) {
        if (take_flag(&args, "--help") || take_flag(&args, "-h")) {
            fputs(BENCH_HELP, stdout);
            return TL_EXIT_OK;
        } else if (take_option(&args, "--profile", &value)) {
            request.profile_spec = value;
        } else if (take_option(&args, "--transmittance", &value)) {
            request.transmittance = parse_transmittance(value);
        } else if (take_option(&args, "--repeat", &value)) {
            repeat = (int)parse_count("--repeat", value, 1, 64);
        } else if (take_option(&args, "--host-threads", &value)) {
            host_threads = (int)parse_count("--host-threads", value, 1, 1024);
        } else if (!take_run_option(&args, &request, &run)) {
            reject_argument(&args);
        }
    }
    if (host_threads > 0)
        omp_set_num_threads(host_threads);

    struct plane_job job;
    plane_job_prepare(&job, &request);
    const struct profile *profile = &job.profile;
    const struct plane *plane = &job.plane;
    struct plane_result result;
    plane_result_init(&result, plane, profile, request.samples);

    struct cl_target target;
    cl_choose_device(run.device_spec, &target);
    struct run_spec spec = {.profile = profile,
                            .configs = result.configs,
                            .config_count = plane_size(plane),
                            .samples = request.samples,
                            .seed = request.seed,
                            .estimator = TL_ESTIMATOR_RRT,
                            .sampling = request.sampling,
                            .lanes = plane_request_lanes(&request, &target),
                            .shift = result.reference[0].mean,
                            .local_size = request.local_size,
                            .quiet = 1};

    printf("workload: %s T=%g, %dx%d plane, %llu samples per configuration, seed %u\n",
           profile->name, exp(-profile->depth), plane->width, plane->height,
           (unsigned long long)request.samples, request.seed);
    printf("kernel:   [%d] %s (%s), %s, sampling %s\n", target.index, target.name,
           target.platform_name, spec.lanes > 0 ? "lanes kernel" : "simple kernel",
           spec.sampling == TL_SAMPLING_POISSON ? "poisson" : "tracking");
    if (spec.lanes > 0)
        printf("          %d lanes per work-item\n", spec.lanes);
    printf("host:     scalar C, OpenMP, %d threads\n", omp_get_max_threads());

    size_t bytes = (size_t)plane_size(plane) * sizeof(tl_stats);
    struct bench_side kernel = {.label = "kernel", .stats = malloc(bytes)};
    struct bench_side host = {.label = "host", .stats = malloc(bytes)};
    if (!kernel.stats || !host.stats)
        tl_runtime_error("out of memory");
    for (int i = 0; i < repeat; i++) {
        run_on_device(&target, &spec, kernel.stats, &kernel.totals);
        kernel.seconds[i] = kernel.totals.seconds;
        run_on_host(&spec, host.stats, &host.totals);
        host.seconds[i] = host.totals.seconds;
    }
    printf("median of %d runs:\n", repeat);
    print_side(&kernel, repeat);
    print_side(&host, repeat);
    printf("ratio kernel/host (lookups per second): %.2f\n",
           median(host.seconds, repeat) / median(kernel.seconds, repeat));
    int ok = check_lookups(&result, &kernel) & check_lookups(&result, &host) &
             check_agreement(&result, kernel.stats, host.stats);

    free(kernel.stats);
    free(host.stats);
    plane_result_free(&result);
    profile_free(&job.profile);
    return ok ? TL_EXIT_OK : TL_EXIT_RUNTIME;
}
