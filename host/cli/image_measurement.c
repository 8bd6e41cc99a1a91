#include "cli/image_measurement.h"

#include "core/fail.h"
#include "core/result.h"

#include <math.h>
#include <stdlib.h>

void image_measurement_build(struct image_measurement *m, const struct parsed_args *args,
                             const struct run_defaults *defaults, const struct cl_target *target)
{
    run_request_build(&m->request, args, defaults);
    if (!m->request.run.rays)
        tl_runtime_error("an image measurement was asked of a run that is not an image");
    run_setup_build(&m->setup, &m->request.run, target->has_fp64);
    m->stats = malloc((size_t)m->setup.count * sizeof *m->stats);
    if (!m->stats)
        tl_runtime_error("out of memory for an image of %d rays", m->setup.count);
}

void image_measure(struct image_measurement *m, const struct parsed_args *args,
                   const struct run_defaults *defaults, const struct cl_target *target, int repeat)
{
    image_measurement_build(m, args, defaults, target);
    m->timing = time_setup(&m->setup, target, &m->request.variant, repeat, m->stats);
}

void image_measurement_free(struct image_measurement *m)
{
    free(m->stats);
    run_setup_free(&m->setup);
    run_request_free(&m->request);
}

void image_ray_error(const struct config_setup *c, const struct moments *m, int unbiased, double n,
                     double *error, double *error_ref, double *error_var)
{
    if (c->empty) {
        *error = *error_ref = *error_var = 0.0; /* exact */
        return;
    }
    double t = c->context.transmittance, bias = result_mean(m) - t;
    const struct estimator_reference *ref = &c->reference;
    double ref_bias = ref->mean - t, sd = ref->relsd_variance * ref->variance;
    *error = unbiased ? result_variance(m) : n * bias * bias;
    *error_ref = unbiased ? ref->variance : ref->variance + n * ref_bias * ref_bias;
    *error_var = unbiased ? sd * sd
                          : 2.0 * ref->variance * ref->variance +
                                4.0 * n * ref_bias * ref_bias * ref->variance;
}
