#include "runner.h"

#include "../kernels/estimator.h"
#include "progress.h"

#include <string.h>

/* The scalar C build of the kernel's code: one configuration at a time per core, dynamic
 * schedule because cost grows with mubar across the plane. */
void run_on_host(const struct run_spec *spec, tl_stats *stats, struct run_totals *totals)
{
    struct knot_table tables = profile_knot_table(spec->profile);
    tl_profile sampler = profile_sampler(spec->profile, &tables);
    memset(stats, 0, (size_t)spec->config_count * sizeof *stats);
    double start = monotonic_seconds();
#pragma omp parallel for schedule(dynamic, 1)
    for (int i = 0; i < spec->config_count; i++)
        tl_run_samples(&stats[i], spec->estimator, spec->sampling, &sampler, &spec->configs[i],
                       (tl_u32)i, 0, spec->samples, spec->seed, spec->shift);
    run_totals_sum(stats, spec->config_count, totals);
    totals->seconds = monotonic_seconds() - start;
    totals->launches = 0;
    knot_table_free(&tables);
}
