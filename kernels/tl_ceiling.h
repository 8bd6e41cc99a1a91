/* The roofline of a lookup (tracklab bench --ceiling): a loop that does only what no
 * estimator can skip at each point it looks up, with every lane busy and no sample ever
 * starting or ending. Per lookup:
 *   - a quarter of a Philox block: the driver draws four uniforms per call, as here;
 *   - for estimators whose points come from the collision process, the free flight
 *     x += -log(u) / mubar (own-point estimators step by a constant instead);
 *   - the profile at x, through the same tl_profile_eval as every estimator;
 *   - one multiply-add of the weight, RRT's 1 - (mu - mu_c) / mubar.
 * The point wraps into [0, 1) (one floor), standing in for the segment's end without the
 * branch that would end a sample. The weights are summed and written so that no compiler
 * can drop the work. Everything a real estimator does beyond this - starting and finishing
 * samples, accumulating moments, refilling lanes, counting points, masks - is overhead the
 * bench measures against this kernel. */
#ifndef TL_CEILING_H
#define TL_CEILING_H

#include "tl_profile.h"

/* Work-item i runs `blocks` blocks of four lookups on each lane and writes the sum of its
 * lanes' weights to out[i]. */
__kernel void tl_ceiling(__global tl_real *out, __global const tl_real *profile_data,
                         tl_u32 profile_kind, tl_u32 knot_count, tl_u32 blocks, tl_real step,
                         tl_real mu_c, tl_u32 flights, tl_u32 seed, __global const float *grid)
{
    tl_u32 item = (tl_u32)get_global_id(0);
    tl_profile profile = tl_profile_at(profile_kind, knot_count, 0u, profile_data, grid);
    tl_vuint sample = item * (tl_u32)TL_LANES + TL_LANE_INDEX;
    tl_vreal x = (tl_real)0, weight = (tl_real)1, total = (tl_real)0;
    for (tl_u32 block = 0; block < blocks; block++) {
        tl_vreal u[4];
        tl_uniforms(u, item, sample, 0u, (tl_vuint)block, seed, 0u);
        for (int j = 0; j < 4; j++) {
            x += flights ? -TL_LOG(u[j]) * step : (tl_vreal)step;
            x -= floor(x);
            tl_vreal mu = tl_profile_eval(&profile, x);
            weight *= (tl_real)1 - (mu - mu_c) * step;
        }
        /* Restarted now and then (one add per 64 lookups) so that the product neither
         * overflows nor vanishes. */
        if (block % 16u == 15u) {
            total += weight;
            weight = (tl_vreal)(tl_real)1;
        }
    }
    tl_real lanes[TL_LANES];
    TL_VSTORE(total + weight, lanes);
    tl_real sum = (tl_real)0;
    for (int l = 0; l < TL_LANES; l++)
        sum += lanes[l];
    out[item] = sum;
}

#endif
