/* Residual ratio tracking on TL_LANES samples of one configuration at once (device only).
 *
 * Each lane runs one sample; a lane whose sample ends starts its next one of the chunk at
 * once (lane l takes samples l, l + TL_LANES, ...), so lanes wait for each other only when
 * the chunk runs out (no measurable loss: 4096-sample chunks ran no faster). Every
 * iteration makes one Philox call per lane and uses all four of its words: four tentative
 * collisions (tracking) or four points (Poisson form). The random numbers and the
 * arithmetic per sample are those of the scalar code in rrt.h, so both count the same
 * lookups; only the order of the sums differs. */
#ifndef TL_ESTIMATOR_RRT_LANES_H
#define TL_ESTIMATOR_RRT_LANES_H

#include "../tl_lanes.h"
#include "../tl_profile.h"
#include "rrt.h"

TL_DEFINE_SHAPE(tl_shape_lanes, tl_vfloat, TL_EXP, TL_COS)

/* mu at one point per lane: built-in shapes in vector arithmetic, tables lane by lane. */
TL_FUNC tl_vfloat tl_profile_eval_lanes(const tl_profile *p, tl_vfloat z)
{
    if (p->kind != TL_PROFILE_TABLE)
        return p->scale * tl_shape_lanes(p->kind, z);
    float points[TL_LANES], values[TL_LANES];
    TL_VSTORE(z, points);
    for (int i = 0; i < TL_LANES; i++)
        values[i] = tl_table_eval(p, fmin(points[i], 1.0f)); /* finished lanes may be past 1 */
    return p->scale * TL_VLOAD(values);
}

/* Poisson(mean) counts for the lanes in `wanted`, from the count stream, exactly as
 * tl_rrt_sample_poisson draws them. */
TL_FUNC tl_vuint tl_lanes_poisson(float mean, tl_vint wanted, tl_u32 seed, tl_u32 config_index,
                                  tl_vuint sample_low, tl_u32 sample_high)
{
    tl_u32 pieces = tl_poisson_pieces(mean);
    double piece_mean = (double)mean / (double)pieces, first = exp(-piece_mean);
    tl_vuint total = 0u, words[4];
    for (tl_u32 piece = 0; piece < pieces; piece++) {
        if (piece % 4u == 0u) {
            words[0] = config_index;
            words[1] = sample_low;
            words[2] = sample_high;
            words[3] = piece / 4u;
            tl_philox_lanes(words, seed, TL_ESTIMATOR_RRT | TL_COUNT_STREAM);
        }
        tl_vdouble u = TL_TO_DOUBLE(tl_lanes_uniform_open0(words[piece % 4u]));
        tl_vdouble p = first, cdf = first;
        tl_vuint k = 0u;
        tl_vint going = wanted & TL_TO_INT_MASK(TL_DMASK(u > cdf));
        while (TL_ANY(going)) {
            tl_vlong going_wide = TL_TO_LONG_MASK(going);
            k += TL_ONES(going);
            p = going_wide ? p * (piece_mean / TL_TO_DOUBLE(k)) : p;
            cdf = going_wide ? cdf + p : cdf;
            going &= TL_TO_INT_MASK(TL_DMASK(u > cdf) & TL_DMASK(p > 0.0));
        }
        total += k;
    }
    return total;
}

/* Sums of one chunk, lane by lane. */
typedef struct {
    tl_vdouble sum, sum_sq; /* of value - shift */
    tl_vuint count, lookups, nonfinite;
} tl_lane_sums;

/* Adds the samples that ended in this iteration (lanes in `done`) to the sums. */
TL_FUNC void tl_lanes_collect(tl_lane_sums *s, tl_vint done, tl_vfloat weight, double weight_scale,
                              double shift)
{
    tl_vdouble value = weight_scale * TL_TO_DOUBLE(weight);
    tl_vint finite = TL_TO_INT_MASK(TL_DMASK(isfinite(value)));
    tl_vlong taken = TL_TO_LONG_MASK(done & finite);
    tl_vdouble d = value - shift;
    s->sum += taken ? d : 0.0;
    s->sum_sq += taken ? d * d : 0.0;
    s->count += TL_ONES(done & finite);
    s->nonfinite += TL_ONES(done & ~finite);
}

/* Reduces the lanes in a fixed order and merges the chunk into the statistics. */
TL_FUNC void tl_lanes_merge(tl_stats *stats, const tl_lane_sums *s, double shift)
{
    double sum[TL_LANES], sum_sq[TL_LANES];
    tl_u32 count[TL_LANES], lookups[TL_LANES], nonfinite[TL_LANES];
    TL_VSTORE(s->sum, sum);
    TL_VSTORE(s->sum_sq, sum_sq);
    TL_VSTORE(s->count, count);
    TL_VSTORE(s->lookups, lookups);
    TL_VSTORE(s->nonfinite, nonfinite);
    double total = 0.0, total_sq = 0.0;
    tl_u64 n = 0;
    for (int i = 0; i < TL_LANES; i++) {
        total += sum[i];
        total_sq += sum_sq[i];
        n += count[i];
        stats->lookups += lookups[i];
        stats->nonfinite += nonfinite[i];
    }
    if (n > 0) {
        double mean_offset = total / (double)n;
        double m2 = total_sq - total * mean_offset;
        tl_stats_merge(stats, n, shift + mean_offset, m2 > 0.0 ? m2 : 0.0);
    }
}

TL_FUNC void tl_rrt_lanes_run(tl_stats *stats, tl_u32 sampling, const tl_profile *profile,
                              const tl_config *config, tl_u32 config_index, tl_u64 sample_begin,
                              tl_u64 sample_end, tl_u32 seed, double shift)
{
    const float step_scale = 1.0f / config->mubar, mu_c = config->mu_c;
    for (tl_u64 chunk = sample_begin; chunk < sample_end; chunk += TL_CHUNK_SAMPLES) {
        tl_u32 chunk_size = (tl_u32)min((tl_u64)TL_CHUNK_SAMPLES, sample_end - chunk);
        /* chunk is a multiple of TL_CHUNK_SAMPLES, so low word + offset cannot carry. */
        tl_u32 sample_low = (tl_u32)chunk, sample_high = (tl_u32)(chunk >> 32);
        tl_vuint offset = TL_LANE_INDEX, block = 0u, remaining = 0u;
        tl_vint active = TL_MASK(offset < chunk_size);
        tl_vfloat x = 0.0f, weight = 1.0f;
        tl_lane_sums sums = {0.0, 0.0, 0u, 0u, 0u};
        if (sampling == TL_SAMPLING_POISSON)
            remaining = tl_lanes_poisson(config->mubar, active, seed, config_index,
                                         sample_low + offset, sample_high);
        while (TL_ANY(active)) {
            tl_vuint words[4] = {config_index, sample_low + offset, sample_high, block};
            tl_philox_lanes(words, seed, TL_ESTIMATOR_RRT);
            block += 1u;
            tl_vint done;
            if (sampling == TL_SAMPLING_POISSON) {
                for (tl_u32 j = 0; j < 4u; j++) {
                    tl_vint inside = active & TL_MASK(j < remaining);
                    tl_vfloat z = tl_lanes_uniform_open0(words[j]);
                    tl_vfloat factor =
                        1.0f - (tl_profile_eval_lanes(profile, z) - mu_c) * step_scale;
                    weight = inside ? weight * factor : weight;
                    sums.lookups += TL_ONES(inside);
                }
                remaining = remaining > 4u ? remaining - 4u : 0u;
                done = active & TL_MASK(remaining == 0u);
            } else {
                for (int j = 0; j < 4; j++) {
                    x -= TL_LOG(tl_lanes_uniform_open0(words[j])) * step_scale;
                    tl_vint inside = active & TL_MASK(x < 1.0f);
                    tl_vfloat factor =
                        1.0f - (tl_profile_eval_lanes(profile, x) - mu_c) * step_scale;
                    weight = inside ? weight * factor : weight;
                    sums.lookups += TL_ONES(inside);
                }
                done = active & TL_MASK(x >= 1.0f);
            }
            if (!TL_ANY(done))
                continue; /* most iterations on long paths: skip the double work */
            tl_lanes_collect(&sums, done, weight, config->weight_scale, shift);

            /* Lanes whose sample ended take their next one, if the chunk has it. */
            offset = done ? offset + (tl_u32)TL_LANES : offset;
            active = done ? TL_MASK(offset < chunk_size) : active;
            block = done ? 0u : block;
            x = done ? 0.0f : x;
            weight = done ? 1.0f : weight;
            if (sampling == TL_SAMPLING_POISSON) {
                tl_vuint fresh = tl_lanes_poisson(config->mubar, done & active, seed, config_index,
                                                  sample_low + offset, sample_high);
                remaining = (done & active) ? fresh : remaining;
            }
        }
        tl_lanes_merge(stats, &sums, shift);
    }
}

#endif
