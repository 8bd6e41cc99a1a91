/* Everything known about a rendered tile: its configurations, what the device measured
 * and what the closed forms predict, the overlays and the metadata. Writers read only
 * this, through the column table (core/columns.h). */
#ifndef TL_CORE_RESULT_H
#define TL_CORE_RESULT_H

#include "core/metadata.h"
#include "core/moments.h"
#include "core/run.h"

struct result {
    const struct run_definition *run;
    const struct run_setup *setup;
    const struct moments *stats; /* setup->count, final */
    /* Snapshots: snapshot_count sets of setup->count statistics, at snapshot_at samples. */
    int snapshot_count;
    const uint64_t *snapshot_at;
    const struct moments *snapshots;
    struct overlay overlays[ESTIMATOR_MAX_OVERLAYS];
    int overlay_count;
    struct metadata metadata;
};

/* Fills overlays and the run's metadata (core/metadata.h) from the run; the caller adds
 * device facts. */
void result_init(struct result *r, const struct run_definition *run, const struct run_setup *setup,
                 const struct moments *stats);
void result_free(struct result *r);

/* A configuration is measured when every one of its samples was finite and within the
 * point cap; otherwise its measured columns are NaN (the summary counts them). */
int result_measured(const struct moments *m);

/* Measured quantities of statistics m of configuration i (NaN where not measured). */
double result_mean(const struct moments *m);
double result_variance(const struct moments *m);
double result_cost(const struct moments *m);
/* Segment ends crossed per sample (DDA steps), and the sample variance of a sample's count. */
double result_crossings(const struct moments *m);
double result_crossings_variance(const struct moments *m);
/* From the measured central moments (as unreliable as they are where tails are heavy): the
 * relative sd of the sample variance, and the skewness of Y. */
double result_relsd_variance(const struct moments *m);
double result_skewness(const struct moments *m);
/* 1 / (MSE x cost), MSE = variance (+ (mean - T)^2 for biased estimators). */
double result_efficiency(const struct result *r, int i, const struct moments *m);
/* (mean - expected) / standard error, the error from the closed-form variance where there
 * is one (else the measured), with a floor of the configuration's rounding bias; NaN where
 * not measured or nothing is expected. */
double result_zscore(const struct result *r, int i, const struct moments *m);
/* The same against the exact T: the bias of a biased estimator in standard errors. */
double result_bias_zscore(const struct result *r, int i, const struct moments *m);
double result_ref_efficiency(const struct result *r, int i);

/* Counts of configurations that are not measured (a nonfinite or truncated sample). */
int result_unmeasured(const struct result *r);

#endif
