/* An image of a volume measured as a whole (sweep, advise --verify): the image run the
 * options define, rendered with its closed forms, and each ray's share of the image's
 * error. */
#ifndef TL_CLI_IMAGE_MEASUREMENT_H
#define TL_CLI_IMAGE_MEASUREMENT_H

#include "cli/cost_fit.h"
#include "cli/run_request.h"

struct image_measurement {
    struct run_request request;
    struct run_setup setup; /* its configurations are the rays, with their closed forms */
    struct moments *stats;  /* every ray's */
    struct plane_timing timing;
};

/* Builds the run (args must name a volume without --ray), its setup, and times `repeat`
 * runs of it on target; free with image_measurement_free. */
void image_measure(struct image_measurement *m, const struct parsed_args *args,
                   const struct run_defaults *defaults, const struct cl_target *target, int repeat);
/* The same without the timing (time_setups times several measurements' setups in turns). */
void image_measurement_build(struct image_measurement *m, const struct parsed_args *args,
                             const struct run_defaults *defaults, const struct cl_target *target);
void image_measurement_free(struct image_measurement *m);

/* Ray i's share of the image's error, measured and from the closed forms, and the variance
 * of the measured one from the closed forms (NaN where they give none). Unbiased
 * estimators: the sample variance. Biased ones: N (mean - T)^2, whose expectation is exactly
 * Var + N bias^2 (N times the N-sample MSE), so that a sum over rays estimates the image's
 * without the upward bias of a per-ray max(Var, N bias^2); its variance is 2 Var^2 +
 * 4 N bias^2 Var (a non-central chi-square of the mean's normal error). Empty rays: 0. */
void image_ray_error(const struct config_setup *c, const struct moments *m, int unbiased, double n,
                     double *error, double *error_ref, double *error_var);

#endif
