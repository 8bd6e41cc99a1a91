/* The cost model of a device (bench's): wall time = per_sample x samples + per_lookup x
 * lookups, fitted through the kernel's times on a plane and on the plane of half its x range,
 * whose samples cost fewer lookups. bench reports it; advise calibrates with it. */
#ifndef TL_CLI_COST_FIT_H
#define TL_CLI_COST_FIT_H

#include "cl/cl_device.h"
#include "core/optimise.h"
#include "core/moments.h"
#include "core/run.h"

struct plane_timing {
    double seconds; /* the median of the runs */
    double spread;  /* half the range of the runs */
    double samples, lookups;
    /* The same of the device's busy time in each run (its launches and their transfers,
     * cl/device_runner.h): the wall time less the host's between launches, which a short
     * run pays out of proportion to its samples. */
    double device_seconds, device_spread;
};

/* The timing on the device's clock: device_seconds and device_spread as seconds and
 * spread (advise's cost model and its verification count the device's time). */
struct plane_timing timing_on_device(struct plane_timing t);

/* The kernel's time for the run's plane on target (kernels built once, then repeat runs of
 * the same samples); stats, where not NULL, gets every configuration's statistics. */
struct plane_timing time_plane(const struct run_definition *run, const struct cl_target *target,
                               const struct variant_request *variant, int repeat,
                               struct moments *stats);

/* The same for a setup already built (its closed forms computed once for both). */
struct plane_timing time_setup(const struct run_setup *setup, const struct cl_target *target,
                               const struct variant_request *variant, int repeat,
                               struct moments *stats);

/* The same for `count` setups, their runs taking turns (run 1 of each, then run 2 of
 * each, ...), so that a change in the device's other load moves all their times alike,
 * as a fit through their differences needs; stats NULL, or each setup's array (or NULL). */
void time_setups(const struct run_setup *const setups[], int count, const struct cl_target *target,
                 const struct variant_request *variant, int repeat, struct moments *const stats[],
                 struct plane_timing out[]);

/* The run on half its x range (whole numbers for a count). */
struct run_definition half_x_plane(const struct run_definition *run);

/* The model through the two timings. */
struct cost_model cost_model_fit(const struct plane_timing *full, const struct plane_timing *half);

#endif
