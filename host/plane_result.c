#include "plane_result.h"

#include "fail.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void plane_result_init(struct plane_result *r, const struct plane *plane,
                       const struct profile *profile, tl_u64 samples)
{
    size_t count = (size_t)plane_size(plane);
    r->plane = *plane;
    r->profile = profile;
    r->samples = samples;
    r->configs = calloc(count, sizeof *r->configs);
    r->stats = calloc(count, sizeof *r->stats);
    r->reference = calloc(count, sizeof *r->reference);
    if (!r->configs || !r->stats || !r->reference)
        tl_runtime_error("out of memory for a %dx%d plane", plane->width, plane->height);
    for (int iy = 0; iy < plane->height; iy++) {
        for (int ix = 0; ix < plane->width; ix++) {
            int i = iy * plane->width + ix;
            double mubar = plane_mubar(plane, ix), mu_c = plane_mu_c(plane, iy);
            r->configs[i].mubar = (float)mubar;
            r->configs[i].mu_c = (float)mu_c;
            r->configs[i].weight_scale = exp(-mu_c);
            rrt_reference_compute(profile, mubar, mu_c, (double)samples, &r->reference[i]);
        }
    }
}

void plane_result_free(struct plane_result *r)
{
    free(r->configs);
    free(r->stats);
    free(r->reference);
}

double result_variance(const struct plane_result *r, int i)
{
    const tl_stats *s = &r->stats[i];
    return s->count > 1 ? s->m2 / (double)(s->count - 1) : NAN;
}

double result_cost(const struct plane_result *r, int i)
{
    const tl_stats *s = &r->stats[i];
    tl_u64 total = s->count + s->nonfinite;
    return total > 0 ? (double)s->lookups / (double)total : NAN;
}

double result_zscore(const struct plane_result *r, int i)
{
    const struct rrt_reference *ref = &r->reference[i];
    double n = (double)r->stats[i].count;
    double rounding = FLT_EPSILON * ref->mean;
    double error = sqrt(ref->variance / n + rounding * rounding);
    return (r->stats[i].mean - ref->mean) / error;
}

void plane_result_report(const struct plane_result *r, int quiet)
{
    const struct run_totals *t = &r->totals;
    if (!quiet)
        fprintf(stderr,
                "tracklab: %s T=%.4g: %d configurations, %.4g samples, %.4g lookups in %.2f s "
                "(%.4g lookups/s, %.4g samples/s) on %s\n",
                r->profile->name, r->transmittance, plane_size(&r->plane), (double)t->samples,
                (double)t->lookups, t->seconds, (double)t->lookups / t->seconds,
                (double)t->samples / t->seconds, r->device_name);
    if (t->nonfinite > 0)
        fprintf(stderr,
                "tracklab: warning: %.0f samples were not finite and were left out of the "
                "statistics (counted in the EXR attribute 'nonfinite')\n",
                (double)t->nonfinite);
}
