/* Residual ratio tracking (Novak, Selle, Jarosz 2014) on the segment [0, 1].
 *
 * Tentative collisions are drawn by exponential steps of rate mubar; each multiplies the
 * weight by 1 - (mu(x) - mu_c) / mubar. The caller scales by exp(-mu_c). Ratio tracking is
 * the case mu_c = 0. Unbiased for any mubar > 0; the weight may exceed 1 or turn negative
 * when mubar does not bound |mu - mu_c|. */
#ifndef TL_ESTIMATOR_RRT_H
#define TL_ESTIMATOR_RRT_H

#include "../tl_common.h"
#include "../tl_profile.h"
#include "../tl_rng.h"

typedef struct {
    float weight;   /* before scaling by exp(-mu_c) */
    tl_u32 lookups; /* evaluations of mu */
} tl_sample;

/* The stepping form, as the paper writes the algorithm. */
TL_FUNC tl_sample tl_rrt_sample_tracking(const tl_profile *profile, float mubar, float mu_c,
                                         tl_rng *rng)
{
    float step_scale = 1.0f / mubar;
    float x = 0.0f;
    tl_sample s = {1.0f, 0u};
    for (;;) {
        x -= TL_LOG(tl_rng_uniform_open0(rng)) * step_scale;
        if (x >= 1.0f)
            break;
        float residual = tl_profile_eval(profile, x) - mu_c;
        s.weight *= 1.0f - residual * step_scale;
        s.lookups++;
    }
    return s;
}

/* The number of pieces a Poisson(mean) count is split into (see TL_POISSON_PIECE_MEAN). */
TL_FUNC tl_u32 tl_poisson_pieces(float mean)
{
    return (tl_u32)(mean / TL_POISSON_PIECE_MEAN) + 1u;
}

/* Poisson(piece_mean) by inversion of one uniform u in (0, 1]. In double: a count sits on
 * a step of the inverse CDF, and float rounding (a device exp one ulp off the host's)
 * would move samples across steps, so that device and host disagree on whole samples. */
TL_FUNC tl_u32 tl_poisson_inverse(double piece_mean, float u)
{
    double p = exp(-piece_mean), cdf = p;
    tl_u32 k = 0;
    while ((double)u > cdf && p > 0.0) {
        k++;
        p *= piece_mean / (double)k;
        cdf += p;
    }
    return k;
}

/* The Poisson form: K ~ Poisson(mubar) from the count stream, then K independent uniform
 * points. No step depends on the one before. */
TL_FUNC tl_sample tl_rrt_sample_poisson(const tl_profile *profile, float mubar, float mu_c,
                                        tl_rng *rng, tl_rng *count_rng)
{
    tl_u32 pieces = tl_poisson_pieces(mubar), count = 0;
    for (tl_u32 i = 0; i < pieces; i++)
        count +=
            tl_poisson_inverse((double)mubar / (double)pieces, tl_rng_uniform_open0(count_rng));
    float step_scale = 1.0f / mubar;
    tl_sample s = {1.0f, count};
    for (tl_u32 i = 0; i < count; i++) {
        float residual = tl_profile_eval(profile, tl_rng_uniform_open0(rng)) - mu_c;
        s.weight *= 1.0f - residual * step_scale;
    }
    return s;
}

#endif
