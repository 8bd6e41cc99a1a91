/* The best configuration of an estimator for a medium: its predicted error and wall-time cost
 * from the closed forms and a device's cost model, and the search over its parameters for
 * the largest predicted efficiency. Used by 'tracklab advise'. */
#ifndef TL_CORE_OPTIMISE_H
#define TL_CORE_OPTIMISE_H

#include "core/estimator.h"

/* Wall time of a sample on a device: per_sample + per_lookup x lookups (bench's fit) +
 * per_crossing x the walk's crossings of segment ends + per_placement x the points it places
 * in their segments (core/segments.h), which only a run on majorant segments makes. A
 * placement is priced apart from a crossing: it computes the point, and where the walk
 * mostly places (a large majorant scale) it costs several times what a crossing does. A term
 * is NaN where it was not measured. */
struct cost_model {
    double per_sample, per_lookup, per_crossing, per_placement; /* seconds */
};

/* Whether the model has both of the walk's terms. */
int cost_model_prices_walk(const struct cost_model *c);

/* The seconds of `samples` samples (an image: one per ray) that look up `lookups` times and
 * walk `steps` through segments in all (a NaN term charges its steps nothing). */
double cost_model_seconds(const struct cost_model *c, double samples, double lookups,
                          struct segment_steps steps);

/* The budget per estimator: samples, or seconds (then it gets as many samples as fit). */
struct budget {
    int in_seconds;
    double amount;
};

/* What the advice is for: rays, each with its context; error and cost add up over them. A
 * profile is one ray, and so is a volume's ray; a volume's image is one per pixel. */
struct advise_medium {
    int ray_count;
    const struct estimator_context *rays;
};

/* A configuration's predicted figures (NaN where there is no closed form). */
struct prediction {
    double params[ESTIMATOR_MAX_PARAMS];
    /* The rays' mean of the parameters each runs with: on majorant segments, mubar and mu_c
     * its segments' optical depths (estimator_segment_params); elsewhere params. */
    double ray_params[ESTIMATOR_MAX_PARAMS];
    double mean, variance, bias; /* per sample, summed over the rays */
    double lookups;              /* expected lookups per sample */
    struct segment_steps steps;  /* expected iterations of the segment walk per sample */
    double seconds_per_sample;   /* by the cost model (an image: one sample of every ray) */
    double samples;              /* N at the budget */
    double error;                /* variance + N bias^2: N x the MSE at the budget */
    double mse;                  /* error / N */
    double efficiency;           /* 1 / (error x seconds per sample); inf for no error */
    double log_kurtosis;         /* NaN where unknown */
    double relsd_variance;       /* of the sample variance of N samples */
    double error_se;             /* of error itself: 0 from closed forms, a pilot's spread */
};

/* The samples a configuration costing seconds_per_sample gets from the budget. */
double budget_samples(const struct budget *b, double seconds_per_sample);

/* The prediction for params from the closed forms (the estimator must have a variance). On
 * a ray with majorant segments the run takes its rate and control from them
 * (estimator_segment_params), and so does the prediction. */
void predict(const struct estimator *e, unsigned sampling, const struct advise_medium *m,
             const double *params, const struct cost_model *cost, const struct budget *b,
             struct prediction *out);

/* 1 if the estimator's closed forms give a variance (else a pilot run is needed). */
int has_closed_form_variance(const struct estimator *e, unsigned sampling,
                             const struct advise_medium *m);

/* Where the search looks for a parameter: [lo, hi], on a log scale for rates (mubar), whole
 * numbers for counts. Parameters off the estimator's plane stay at their default. */
struct search_axis {
    int param;
    double lo, hi;
    int log_scale, integer;
};

/* The search's box: rates (mubar) from mu_max / rate_span to mu_max x rate_span, counts
 * (steps) from 1 to step_cap. Both bound the cost of the closed forms (the power series'
 * is O(mubar^2), a comb's O(steps)); the efficiency of many estimators still grows at the
 * box's edge (RRT's does for every mubar), which the advice then says. */
struct search_limits {
    double rate_span;
    int step_cap;
};
extern const struct search_limits SEARCH_DEFAULTS;

/* The free parameters' axes (those on the estimator's plane that fixed[] leaves NaN);
 * returns how many (0 to 2). */
int search_axes(const struct estimator *e, const struct advise_medium *m, const double *fixed,
                const struct search_limits *limits, struct search_axis axes[2]);

/* Parameters at their default, fixed[] where it is not NaN. */
void default_params(const struct estimator *e, const struct advise_medium *m, const double *fixed,
                    double params[ESTIMATOR_MAX_PARAMS]);

/* The search: a grid over the axes, with the profile's known optima (mu_c = the mean of mu,
 * its min, max and midpoint) among the candidates, then a pattern search that shrinks around
 * the best point down to a relative step of 1e-6 of an axis (every whole number near the
 * best for counts). Returns the evaluations made. */
int optimise(const struct estimator *e, unsigned sampling, const struct advise_medium *m,
             const double *fixed, const struct search_limits *limits, const struct cost_model *cost,
             const struct budget *b, struct prediction *best);

/* A search along one axis [lo, hi] (a log scale where log_scale) of a family of media or
 * configurations: evaluate(v, data, out) predicts the one at v. The grid and the pattern
 * search of optimise(), on one real axis; *best_v gets the best v (lo where lo == hi, one
 * evaluation). Returns the evaluations made. */
typedef void (*line_evaluate)(double v, void *data, struct prediction *out);
int optimise_line(double lo, double hi, int log_scale, line_evaluate evaluate, void *data,
                  struct prediction *best, double *best_v);

/* Zero error up to the closed forms' rounding (error below 1e-12 T^2): the estimator is
 * exact for this medium (const, step), and its efficiency measures rounding. */
int prediction_exact(const struct prediction *p, const struct advise_medium *m);

/* 1 if a is better than b (larger efficiency; NaN loses). */
int prediction_better(const struct prediction *a, const struct prediction *b);

#endif
