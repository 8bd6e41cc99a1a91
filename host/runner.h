/* Runs the estimator over a set of configurations on an OpenCL device, in batches of whole
 * chunks, and returns each configuration's merged statistics. */
#ifndef TL_RUNNER_H
#define TL_RUNNER_H

#include "cl_device.h"
#include "profile.h"
#include "../kernels/tl_common.h"

#include <stddef.h>

struct run_spec {
    const struct profile *profile;
    const tl_config *configs;
    int config_count;
    tl_u64 samples; /* per configuration */
    tl_u32 seed;
    tl_u32 estimator;
    tl_u32 sampling;   /* TL_SAMPLING_* */
    int lanes;         /* samples in flight per work-item: 0 the simple kernel, else 1,4,8,16 */
    double shift;      /* the analytic mean: samples are summed about it */
    int batch_chunks;  /* chunks of TL_CHUNK_SAMPLES per launch; 0 adapts to the device */
    int local_size;    /* work-group size; 0 chooses */
    int quiet;         /* no progress lines */
    const char *label; /* names the run in progress lines */
};

struct run_totals {
    double seconds;
    tl_u64 samples, lookups, nonfinite;
    int launches;
};

/* The -D options that specialise the kernel source (kernels/tracklab.cl). */
void kernel_build_options(char *options, size_t size, tl_u32 estimator, tl_u32 profile_kind,
                          tl_u32 sampling, int lanes);

/* Fills stats[config_count]. */
void run_on_device(const struct cl_target *target, const struct run_spec *spec, tl_stats *stats,
                   struct run_totals *totals);

/* The same computation with the shared estimator code on the host's cores (OpenMP). */
void run_on_host(const struct run_spec *spec, tl_stats *stats, struct run_totals *totals);

void run_totals_sum(const tl_stats *stats, int count, struct run_totals *totals);

#endif
