/* One work-item per configuration: runs a batch of samples and merges them into that
 * configuration's statistics, which persist in `stats` across launches.
 *
 * Compile-time constants (-D): TL_ESTIMATOR (estimator id), TL_PROFILE_KIND, TL_SAMPLING,
 * and TL_LANES: 0 runs one sample at a time (estimator.h), 1, 4, 8 or 16 that many samples
 * in flight per work-item (estimators/rrt_lanes.h). */
#include "estimator.h"
#if TL_LANES > 0
#include "estimators/rrt_lanes.h"
#endif

__kernel void tl_estimate(__global const tl_config *configs, __global tl_stats *stats,
                          tl_u32 config_count, float profile_scale, tl_u32 knot_count,
                          __global const float *knot_z, __global const float *knot_mu,
                          tl_u64 sample_begin, tl_u64 sample_end, tl_u32 seed, double shift)
{
    tl_u32 index = (tl_u32)get_global_id(0);
    if (index >= config_count)
        return;
    tl_profile profile = {TL_PROFILE_KIND, knot_count, profile_scale, knot_z, knot_mu};
    tl_config config = configs[index];
    tl_stats local_stats = stats[index];
#if TL_LANES > 0
    tl_rrt_lanes_run(&local_stats, TL_SAMPLING, &profile, &config, index, sample_begin, sample_end,
                     seed, shift);
#else
    tl_run_samples(&local_stats, TL_ESTIMATOR, TL_SAMPLING, &profile, &config, index, sample_begin,
                   sample_end, seed, shift);
#endif
    stats[index] = local_stats;
}

/* Writes the device's view of the shared structs' layout, so a test can compare it with the
 * host's: sizes and field offsets of tl_config and tl_stats. */
#define TL_OFFSET(object, field) ((tl_u32)((char *)&(object).field - (char *)&(object)))

__kernel void tl_layout(__global tl_u32 *out)
{
    tl_config c;
    tl_stats s;
    out[0] = (tl_u32)sizeof(tl_config);
    out[1] = TL_OFFSET(c, weight_scale);
    out[2] = TL_OFFSET(c, mubar);
    out[3] = TL_OFFSET(c, mu_c);
    out[4] = (tl_u32)sizeof(tl_stats);
    out[5] = TL_OFFSET(s, count);
    out[6] = TL_OFFSET(s, lookups);
    out[7] = TL_OFFSET(s, nonfinite);
    out[8] = TL_OFFSET(s, mean);
    out[9] = TL_OFFSET(s, m2);
}

#if TL_LANES > 0
/* Philox on lanes for a test: work-item i, lane l computes counter (i, i * TL_LANES + l,
 * ~i, l) with key (k0, k1) and writes the four words to out[4 * (i * TL_LANES + l) + w]. */
__kernel void tl_philox_check(__global tl_u32 *out, tl_u32 k0, tl_u32 k1)
{
    tl_u32 i = (tl_u32)get_global_id(0);
    tl_vuint words[4] = {i, i * TL_LANES + TL_LANE_INDEX, ~i, TL_LANE_INDEX};
    tl_philox_lanes(words, k0, k1);
    tl_u32 w0[TL_LANES], w1[TL_LANES], w2[TL_LANES], w3[TL_LANES];
    TL_VSTORE(words[0], w0);
    TL_VSTORE(words[1], w1);
    TL_VSTORE(words[2], w2);
    TL_VSTORE(words[3], w3);
    for (int l = 0; l < TL_LANES; l++) {
        __global tl_u32 *o = out + 4 * (i * TL_LANES + l);
        o[0] = w0[l];
        o[1] = w1[l];
        o[2] = w2[l];
        o[3] = w3[l];
    }
}
#endif
