/* The estimators tracklab can run, and the per-configuration work shared by the kernel and
 * the host reference: run a range of samples chunk by chunk and merge them into the
 * configuration's statistics.
 *
 * To add an estimator: put its per-sample function in estimators/NAME.h, give it an id in
 * tl_common.h and a case in tl_estimator_sample. The kernel is compiled with the id as a
 * constant, so the dispatch costs nothing on the device. */
#ifndef TL_ESTIMATOR_H
#define TL_ESTIMATOR_H

#include "tl_common.h"
#include "tl_profile.h"
#include "tl_rng.h"
#include "estimators/rrt.h"

/* One sample of the configuration's estimator; its random numbers are those of
 * (seed, estimator stream, configuration, sample). */
TL_FUNC tl_sample tl_estimator_sample(tl_u32 estimator, tl_u32 sampling, const tl_profile *profile,
                                      const tl_config *config, tl_u32 seed, tl_u32 config_index,
                                      tl_u64 sample)
{
    tl_rng rng;
    tl_rng_init(&rng, seed, estimator, config_index, sample);
    switch (estimator) {
    default:
        if (sampling == TL_SAMPLING_POISSON) {
            tl_rng count_rng;
            tl_rng_init(&count_rng, seed, estimator | TL_COUNT_STREAM, config_index, sample);
            return tl_rrt_sample_poisson(profile, config->mubar, config->mu_c, &rng, &count_rng);
        }
        return tl_rrt_sample_tracking(profile, config->mubar, config->mu_c, &rng);
    }
}

/* Chan et al.'s pairwise update: merge a chunk (n, mean, m2) into the running statistics. */
TL_FUNC void tl_stats_merge(tl_stats *acc, tl_u64 n, double mean, double m2)
{
    if (n == 0)
        return;
    double total = (double)(acc->count + n);
    double delta = mean - acc->mean;
    double fraction = (double)n / total;
    acc->mean += delta * fraction;
    acc->m2 += m2 + delta * delta * (double)acc->count * fraction;
    acc->count += n;
}

/* Runs samples [sample_begin, sample_end) of one configuration; sample_begin must be a
 * multiple of TL_CHUNK_SAMPLES. Within a chunk, sums are taken about `shift` (the analytic
 * mean), which keeps the one-pass variance free of cancellation. */
TL_FUNC void tl_run_samples(tl_stats *stats, tl_u32 estimator, tl_u32 sampling,
                            const tl_profile *profile, const tl_config *config, tl_u32 config_index,
                            tl_u64 sample_begin, tl_u64 sample_end, tl_u32 seed, double shift)
{
    for (tl_u64 chunk = sample_begin; chunk < sample_end; chunk += TL_CHUNK_SAMPLES) {
        tl_u64 chunk_end =
            chunk + TL_CHUNK_SAMPLES < sample_end ? chunk + TL_CHUNK_SAMPLES : sample_end;
        tl_u64 n = 0;
        double sum = 0.0, sum_sq = 0.0;
        for (tl_u64 sample = chunk; sample < chunk_end; sample++) {
            tl_sample s = tl_estimator_sample(estimator, sampling, profile, config, seed,
                                              config_index, sample);
            double value = config->weight_scale * (double)s.weight;
            stats->lookups += s.lookups;
            if (!TL_ISFINITE(value)) {
                stats->nonfinite++;
                continue;
            }
            double d = value - shift;
            sum += d;
            sum_sq += d * d;
            n++;
        }
        if (n > 0) {
            double mean_offset = sum / (double)n;
            double m2 = sum_sq - sum * mean_offset;
            tl_stats_merge(stats, n, shift + mean_offset, m2 > 0.0 ? m2 : 0.0);
        }
    }
}

#endif
