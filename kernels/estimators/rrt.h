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

TL_FUNC tl_sample tl_rrt_sample(const tl_profile *profile, float mubar, float mu_c, tl_rng *rng)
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

#endif
