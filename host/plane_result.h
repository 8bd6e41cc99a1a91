/* Everything known about one rendered plane: its configurations, what the device measured
 * and what the closed forms predict. Writers read only this. */
#ifndef TL_PLANE_RESULT_H
#define TL_PLANE_RESULT_H

#include "analytic.h"
#include "plane.h"
#include "profile.h"
#include "runner.h"

struct plane_result {
    struct plane plane;
    const struct profile *profile;
    double transmittance; /* the target, or the profile's own where it was not scaled */
    int scaled;           /* 0 when the profile's values were kept (--transmittance none) */
    tl_u64 samples;       /* requested per configuration */
    tl_u32 seed;
    const char *estimator_name;
    const char *device_name;

    tl_config *configs;
    tl_stats *stats;
    struct rrt_reference *reference;
    struct run_totals totals;
};

/* Allocates the arrays and fills configs and references from plane and profile. */
void plane_result_init(struct plane_result *result, const struct plane *plane,
                       const struct profile *profile, tl_u64 samples);
void plane_result_free(struct plane_result *result);

/* Measured per-configuration quantities. */
double result_variance(const struct plane_result *result, int index);
double result_cost(const struct plane_result *result, int index);
/* (mean - T) / standard error from the analytic variance; the error has a floor of one
 * float rounding of T, because each sample's weight is computed in float. */
double result_zscore(const struct plane_result *result, int index);

/* One-line summary on stderr (configurations, samples, lookups, seconds, lookups/s) unless
 * quiet, and always a warning if samples were not finite. */
void plane_result_report(const struct plane_result *result, int quiet);

#endif
