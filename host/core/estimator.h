/* What the host knows about an estimator: its name, parameters and plane axes, the samplings
 * it supports, its closed forms and its overlay lines. Each estimator defines its descriptor
 * in its own file, kernels/estimators/NAME.h (the host part, under TL_HOST_ONLY), and the
 * list kernels/estimators/list.h registers it; nothing else names an estimator. */
#ifndef TL_CORE_ESTIMATOR_H
#define TL_CORE_ESTIMATOR_H

#include "core/profile.h"
#include "core/segments.h"

#define ESTIMATOR_MAX_PARAMS 4 /* TL_MAX_PARAMS */
#define ESTIMATOR_MAX_OVERLAYS 4
#define OVERLAY_MAX_POINTS 8
/* About 0.1 s of closed-form arithmetic for one configuration. */
#define ESTIMATOR_MAX_CLOSED_FORM_WORK 2e7

/* A parameter of an estimator. On an axis it takes a range LO:HI, otherwise one value. */
struct estimator_param {
    const char *name;    /* CSV column and option stem: "mubar" gives --mubar */
    const char *meaning; /* "free-path-sampling coefficient" */
    const char *symbol;  /* for plots: "mubar_r", "mu_c", "M" */
    int integer;         /* a count: pixel values are whole numbers */
    double min, max;     /* allowed values */
    int min_excluded;    /* 1: values must exceed min (mubar > 0) */
    /* The default: a range (or, off an axis, lo alone), in units of the profile's mu_max
     * when per_mu_max is set (mubar 0:mu_max), else absolute (steps 1:32). */
    double default_lo, default_hi;
    int per_mu_max;
};

/* Colours and dashes: io/map_style.h (README.md, "Colour convention"). */
enum overlay_style {
    OVERLAY_BOUNDING,    /* the smallest bounding majorant */
    OVERLAY_NONNEGATIVE, /* the edge of non-negative weights */
    OVERLAY_OPTIMUM,     /* a closed-form optimum (the best constant control) */
    OVERLAY_STYLE_COUNT
};

/* The style's name in the metadata (line.NAME: STYLE x:y ...): "bounding". */
const char *overlay_style_name(enum overlay_style style);

/* A polyline in the plane's coordinates (x = the x parameter, y = the y parameter). */
struct overlay {
    const char *name; /* "bounding" */
    enum overlay_style style;
    int point_count;
    double x[OVERLAY_MAX_POINTS], y[OVERLAY_MAX_POINTS];
};

/* Closed forms of one configuration; NaN where the estimator has none. Values that can
 * leave the double range (the variance far left of the bounding line) have a log10 twin
 * that stays finite. */
struct estimator_reference {
    double mean;               /* the expected value (T for unbiased estimators) */
    double variance;           /* inf where it exceeds the double range */
    double log10_variance;     /* -inf for a zero variance */
    double log_kurtosis;       /* ln(mu4 / var^2): -inf for no variance, NaN where unknown */
    double relsd_variance;     /* predicted relative sd of the run's N-sample variance (core/run.c
                                  fills it from log_kurtosis) */
    double cost;               /* expected lookups per sample */
    double cost_variance;      /* the variance of a sample's lookup count, or a bound on it */
    double crossings;          /* expected segment ends a sample's walk crosses (0 without) */
    double crossings_variance; /* their variance; NaN where not derived */
};

/* Flags of a configuration (FLAG_*): which side of the estimator's lines it lies on. */
#define FLAG_BOUNDING 1u    /* mubar bounds |mu - mu_c| (delta: mu) */
#define FLAG_NONNEGATIVE 2u /* every weight factor is >= 0 */

/* Everything an estimator's functions may read about the run. */
struct estimator_context {
    const struct profile *profile; /* scaled, with its quadrature grid */
    double transmittance;          /* exp(-int mu) */
};

/* Estimators driven by the collision process (samplings tracking and poisson) have the
 * process's rate mubar as parameter 0. */
struct estimator {
    const char *name;         /* on the command line: "weighted-delta" */
    const char *summary;      /* one line */
    const char *citation;     /* the paper */
    const char *closed_forms; /* what the reference gives: "mean, moments 2-4, cost" */
    int unbiased;             /* E[Y] = T for every configuration */
    /* Runs on majorant segments (core/profile.h): on the homogeneous problem the driver
     * maps a ray's segments to (kernels/tl_process.h), with closed forms over them. */
    int segments;
    int param_count;
    struct estimator_param params[ESTIMATOR_MAX_PARAMS];
    int x_param, y_param; /* indices of the axes; y_param -1: a one-row plane */
    unsigned samplings;   /* bit (1 << TL_SAMPLING_*) for each supported sampling */
    unsigned default_sampling;
    const char *own_sampling; /* the name of TL_SAMPLING_OWN for this estimator, or NULL */

    /* The parameters the kernel reads (tl_config.param), from the estimator's parameters:
     * derived constants are computed here in double. out comes zeroed. */
    void (*kernel_params)(const struct estimator_context *ctx, const double *params,
                          unsigned sampling, double out[ESTIMATOR_MAX_PARAMS]);
    /* log of the factor the host multiplies each weight by (-mu_c for RRT), or NULL for 0. */
    double (*log_weight_scale)(const double *params);
    /* Expected lookups per sample (for precision and the work bound); a point count that a
     * sample exceeds with probability below 2^-64 (the kernel's cap); and a bound on
     * log |weight| that holds for samples within that count (host/core/precision.c). */
    double (*expected_points)(const struct estimator_context *ctx, const double *params,
                              unsigned sampling);
    double (*points_quantile)(const struct estimator_context *ctx, const double *params,
                              unsigned sampling);
    double (*log_weight_bound)(const struct estimator_context *ctx, const double *params,
                               double points_quantile);
    /* On a profile with majorant segments (estimators with .segments): the expected
     * iterations per sample of the kernel's walk through them, its crossings and its
     * placements (core/segments.h), which the cost model prices apart; NULL for none. */
    struct segment_steps (*segment_steps)(const struct estimator_context *ctx, const double *params,
                                          unsigned sampling);
    /* The variance of a sample's lookup count, or an upper bound on it (NULL: that of a
     * Poisson count, the expected count), for the benchmark's check of the lookups. */
    double (*cost_variance)(const struct estimator_context *ctx, const double *params,
                            unsigned sampling);
    /* How many unit roundoffs of relative error one lookup's rounding can put into the
     * weight (NULL: 1); it scales the precision model's drift and rounding allowance. */
    double (*rounding_gain)(const struct estimator_context *ctx, const double *params);
    /* The steps the closed forms of a configuration take (loop iterations, about), or NULL
     * where that is bounded by the profile's grid; planning refuses a configuration above
     * ESTIMATOR_MAX_CLOSED_FORM_WORK before computing any. */
    double (*closed_form_work)(const struct estimator_context *ctx, const double *params,
                               unsigned sampling);
    /* Closed forms, or NULL; out comes with NaN in every field the estimator leaves, and
     * with the cost, the estimator's expected_points, already filled in. */
    void (*reference)(const struct estimator_context *ctx, const double *params, unsigned sampling,
                      struct estimator_reference *out);
    /* Overlay lines over the axes [x_lo, x_hi] x [y_lo, y_hi]; returns how many. */
    int (*overlays)(const struct estimator_context *ctx, const double axes[4],
                    struct overlay out[ESTIMATOR_MAX_OVERLAYS]);
    /* The flags that apply (a CSV column each), and a configuration's. */
    unsigned flag_set;
    unsigned (*flags)(const struct estimator_context *ctx, const double *params);
    /* How plots show it (optional: NULL takes estimator_short_label's and the others'
     * defaults): a label of a few letters, a "#rrggbb" colour, a matplotlib marker. */
    const char *short_label, *colour, *marker;
};

/* The registry, in the order of kernels/estimators/list.h. */
int estimator_count(void);
const struct estimator *estimator_at(int index);
/* By command-line name; NULL if none. */
const struct estimator *estimator_find(const char *name);
/* The kernel's identifier (-DTL_ESTIMATOR=...) and the random stream (the list's id). */
const char *estimator_ident(const struct estimator *e);
unsigned estimator_id(const struct estimator *e);
/* "rrt, delta, ..." for messages. */
const char *estimator_names(void);
/* "rrt, delta": the estimators that run on majorant segments (.segments). */
const char *estimator_segment_names(void);
/* The estimator's cost_variance, that of a Poisson count where it has none. */
double estimator_cost_variance(const struct estimator *e, const struct estimator_context *ctx,
                               const double *params, unsigned sampling);
/* The estimator's segment_steps on a profile with segments, else none (the kernel walks
 * none). */
struct segment_steps estimator_segment_steps(const struct estimator *e,
                                             const struct estimator_context *ctx,
                                             const double *params, unsigned sampling);
/* On a ray with majorant segments, params[] as the run gives them: the process's rate
 * (mubar, parameter 0 where the estimator has one) and the control (mu_c, where it has one)
 * are the segments' optical depths, sum_i rate_i |i| and sum_i control_i |i|. Unchanged
 * without segments. */
void estimator_segment_params(const struct estimator *e, const struct profile *ray,
                              double params[ESTIMATOR_MAX_PARAMS]);
/* The name of a sampling for this estimator ("tracking", "poisson", or its own). */
const char *estimator_sampling_name(const struct estimator *e, unsigned sampling);
/* The index of the parameter called name, or -1. */
int estimator_param_index(const struct estimator *e, const char *name);
/* Whether v is an allowed value of the parameter (its range; whole numbers for counts). */
int estimator_param_admits(const struct estimator_param *p, double v);
/* How plots show the estimator: its own choice, else derived from its name and place in
 * the list (the initials of a hyphenated name, "RRT" for a short one; colours and markers
 * in list order), so that a new estimator needs no entry anywhere else. */
const char *estimator_short_label(const struct estimator *e);
const char *estimator_colour(const struct estimator *e);
const char *estimator_marker(const struct estimator *e);

#endif
