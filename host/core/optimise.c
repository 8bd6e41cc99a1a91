#include "core/optimise.h"

#include "core/fail.h"
#include "core/reference_math.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum {
    GRID = 24,       /* points per real axis of the first grid */
    EXHAUSTIVE = 64, /* every step count up to this one, then a geometric sequence */
};
const struct search_limits SEARCH_DEFAULTS = {16.0, 256};
static const double FINEST_STEP = 1e-6; /* of an axis, where the pattern search stops */

int cost_model_prices_walk(const struct cost_model *c)
{
    return !isnan(c->per_crossing) && !isnan(c->per_placement);
}

/* A term not measured (NaN) charges its steps nothing; no steps cost nothing either way. */
static double walk_term(double per_step, double steps)
{
    return steps > 0.0 && !isnan(per_step) ? per_step * steps : 0.0;
}

double cost_model_seconds(const struct cost_model *c, double samples, double lookups,
                          struct segment_steps steps)
{
    return c->per_sample * samples + c->per_lookup * lookups +
           walk_term(c->per_crossing, steps.crossings) +
           walk_term(c->per_placement, steps.placements);
}

double budget_samples(const struct budget *b, double seconds_per_sample)
{
    return b->in_seconds ? floor(b->amount / seconds_per_sample) : b->amount;
}

int prediction_better(const struct prediction *a, const struct prediction *b)
{
    if (isnan(a->efficiency))
        return 0;
    return isnan(b->efficiency) || a->efficiency > b->efficiency;
}

static void reference_of(const struct estimator *e, unsigned sampling,
                         const struct estimator_context *ctx, const double *params,
                         struct estimator_reference *ref)
{
    ref->mean = ref->variance = ref->log10_variance = ref->log_kurtosis = NAN;
    ref->relsd_variance = ref->cost_variance = NAN; /* the search needs neither */
    ref->crossings = ref->crossings_variance = NAN;
    ref->cost = e->expected_points(ctx, params, sampling);
    if (e->reference)
        e->reference(ctx, params, sampling, ref);
}

int has_closed_form_variance(const struct estimator *e, unsigned sampling,
                             const struct advise_medium *m)
{
    double params[ESTIMATOR_MAX_PARAMS];
    default_params(e, m, NULL, params);
    struct estimator_reference ref;
    reference_of(e, sampling, &m->rays[0], params, &ref);
    return !isnan(ref.variance);
}

/* The relative sd of the summed sample variances of an image, N samples per ray, from each
 * ray's variance and log kurtosis (NaN where one is unknown). */
static double summed_relsd(const double *variance, const double *log_kurtosis, int count,
                           double samples)
{
    double total = 0.0, spread = 0.0;
    for (int r = 0; r < count; r++) {
        double sd = relsd_from_log_kurtosis(log_kurtosis[r], samples) * variance[r];
        total += variance[r];
        spread += variance[r] > 0.0 ? sd * sd : 0.0;
    }
    return sqrt(spread) / total;
}

/* An image's figures are its rays' summed: variance, bias, lookups and segment steps (of
 * one sample of every ray), and the error sum_r (Var_r + N bias_r^2), N x the image's
 * summed MSE; one sample of every ray costs the per-sample overhead once per ray. */
void predict(const struct estimator *e, unsigned sampling, const struct advise_medium *m,
             const double *params, const struct cost_model *cost, const struct budget *b,
             struct prediction *out)
{
    memset(out, 0, sizeof *out);
    memcpy(out->params, params, sizeof out->params);
    out->log_kurtosis = NAN; /* of a sum over rays (an image): unknown */
    double *variance = malloc(2 * (size_t)m->ray_count * sizeof *variance), bias_squares = 0.0;
    if (!variance)
        tl_runtime_error("out of memory for the predictions");
    double *log_kurtosis = variance + m->ray_count;
    for (int r = 0; r < m->ray_count; r++) {
        struct estimator_reference ref;
        double ray_params[ESTIMATOR_MAX_PARAMS];
        memcpy(ray_params, params, sizeof ray_params);
        estimator_segment_params(e, m->rays[r].profile, ray_params);
        for (int i = 0; i < ESTIMATOR_MAX_PARAMS; i++)
            out->ray_params[i] += ray_params[i];
        reference_of(e, sampling, &m->rays[r], ray_params, &ref);
        struct segment_steps steps = estimator_segment_steps(e, &m->rays[r], ray_params, sampling);
        out->steps.crossings += steps.crossings;
        out->steps.placements += steps.placements;
        double bias = e->unbiased ? 0.0 : ref.mean - m->rays[r].transmittance;
        out->mean += ref.mean;
        out->variance += ref.variance;
        out->bias += bias;
        bias_squares += bias * bias;
        out->lookups += ref.cost;
        variance[r] = ref.variance;
        log_kurtosis[r] = ref.log_kurtosis;
        if (m->ray_count == 1)
            out->log_kurtosis = ref.log_kurtosis;
    }
    for (int i = 0; i < ESTIMATOR_MAX_PARAMS; i++)
        out->ray_params[i] /= m->ray_count;
    out->seconds_per_sample = cost_model_seconds(cost, m->ray_count, out->lookups, out->steps);
    out->samples = budget_samples(b, out->seconds_per_sample);
    out->error = out->variance + out->samples * bias_squares;
    out->mse = out->error / out->samples;
    out->efficiency = 1.0 / (out->error * out->seconds_per_sample);
    out->relsd_variance =
        m->ray_count == 1
            ? relsd_from_log_kurtosis(out->log_kurtosis, fmax(out->samples, 2.0))
            : summed_relsd(variance, log_kurtosis, m->ray_count, fmax(out->samples, 2.0));
    free(variance);
}

static void medium_range(const struct advise_medium *m, double *lo, double *hi, double *mean)
{
    *lo = INFINITY, *hi = -INFINITY, *mean = 0.0;
    for (int r = 0; r < m->ray_count; r++) {
        const struct profile *p = m->rays[r].profile;
        *lo = fmin(*lo, p->mu_min);
        *hi = fmax(*hi, p->mu_max);
        *mean += p->depth / m->ray_count; /* the segment is [0, 1] */
    }
}

void default_params(const struct estimator *e, const struct advise_medium *m, const double *fixed,
                    double params[ESTIMATOR_MAX_PARAMS])
{
    double lo, hi, mean;
    medium_range(m, &lo, &hi, &mean);
    for (int i = 0; i < ESTIMATOR_MAX_PARAMS; i++)
        params[i] = 0.0;
    for (int i = 0; i < e->param_count; i++) {
        const struct estimator_param *p = &e->params[i];
        double unit = p->per_mu_max ? hi : 1.0;
        /* Axis parameters start mid-axis; the others take their fixed default. */
        params[i] = i == e->x_param || i == e->y_param
                        ? 0.5 * (p->default_lo + p->default_hi) * unit
                        : p->default_lo * unit;
        if (p->integer)
            params[i] = fmax(p->min, round(params[i]));
        if (fixed && !isnan(fixed[i]))
            params[i] = fixed[i];
    }
}

int search_axes(const struct estimator *e, const struct advise_medium *m, const double *fixed,
                const struct search_limits *limits, struct search_axis axes[2])
{
    if (!limits)
        limits = &SEARCH_DEFAULTS;
    double lo, hi, mean;
    medium_range(m, &lo, &hi, &mean);
    int count = 0;
    int on_plane[2] = {e->x_param, e->y_param};
    for (int k = 0; k < 2; k++) {
        int i = on_plane[k];
        if (i < 0 || (fixed && !isnan(fixed[i])))
            continue;
        const struct estimator_param *p = &e->params[i];
        struct search_axis a = {.param = i, .integer = p->integer};
        if (p->integer) {
            a.lo = fmax(p->min, 1.0);
            a.hi = fmin(p->max, limits->step_cap);
        } else if (strcmp(p->name, "mubar") == 0) {
            /* A rate: from far below to far above the extinction's scale. */
            a.log_scale = 1;
            a.lo = hi / limits->rate_span;
            a.hi = hi * limits->rate_span;
        } else if (strcmp(p->name, "mu_c") == 0) {
            double width = fmax(hi - lo, 0.5 * hi);
            a.lo = lo - width;
            a.hi = hi + width;
        } else {
            a.lo = p->min;
            a.hi = p->max;
        }
        if (!p->integer) {
            double margin = 1e-9 * (a.hi - a.lo);
            a.lo = fmax(a.lo, p->min + (p->min_excluded ? margin : 0.0));
            a.hi = fmin(a.hi, p->max);
        }
        axes[count++] = a;
    }
    return count;
}

/* Axis coordinates: u in [0, 1] to the parameter and back. */
static double axis_value(const struct search_axis *a, double u)
{
    u = fmin(fmax(u, 0.0), 1.0);
    double v = a->log_scale ? a->lo * pow(a->hi / a->lo, u) : a->lo + u * (a->hi - a->lo);
    return a->integer ? round(v) : v;
}

static double axis_coordinate(const struct search_axis *a, double v)
{
    return a->log_scale ? log(v / a->lo) / log(a->hi / a->lo) : (v - a->lo) / (a->hi - a->lo);
}

struct search {
    const struct estimator *e;
    unsigned sampling;
    const struct advise_medium *m;
    const struct cost_model *cost;
    const struct budget *b;
    double base[ESTIMATOR_MAX_PARAMS];
    int evaluations;
    struct prediction best;
};

/* Evaluates the parameters at axis values v[] and keeps the best; returns 1 if it is. */
static int try_point(struct search *s, const struct search_axis *axes, int count, const double *v)
{
    double params[ESTIMATOR_MAX_PARAMS];
    memcpy(params, s->base, sizeof params);
    for (int k = 0; k < count; k++)
        params[axes[k].param] = v[k];
    struct prediction p;
    predict(s->e, s->sampling, s->m, params, s->cost, s->b, &p);
    s->evaluations++;
    if (!prediction_better(&p, &s->best))
        return 0;
    s->best = p;
    return 1;
}

/* Every whole number up to EXHAUSTIVE, then a sequence growing by 5%, then every whole
 * number between the best one's neighbours in it. */
static void search_count(struct search *s, const struct search_axis *a)
{
    double previous = a->lo, next = a->hi, best = a->lo, last = 0.0;
    for (double v = a->lo; v <= a->hi;
         v = v == a->hi ? a->hi + 1.0 : fmin(v < EXHAUSTIVE ? v + 1.0 : ceil(v * 1.05), a->hi)) {
        if (try_point(s, a, 1, &v)) {
            previous = last;
            best = v;
        } else if (best == last) {
            next = v;
        }
        last = v;
    }
    for (double v = fmax(previous, a->lo); v <= fmin(next, a->hi); v++)
        try_point(s, a, 1, &v);
}

/* A pattern search on the coordinates from the best grid point: the 3x3 stencil of step h
 * around it moves to its best point; where the centre is best, h halves. */
static void refine(struct search *s, const struct search_axis *axes, int count)
{
    double u[2] = {0.0, 0.0}, h = 1.0 / GRID;
    for (int k = 0; k < count; k++)
        u[k] = axis_coordinate(&axes[k], s->best.params[axes[k].param]);
    while (h > FINEST_STEP) {
        double centre[2] = {u[0], u[1]};
        int moved = 0, reach = count > 1 ? 1 : 0;
        for (int i = -1; i <= 1; i++)
            for (int j = -reach; j <= reach; j++) {
                if (i == 0 && j == 0)
                    continue;
                double w[2] = {fmin(fmax(centre[0] + i * h, 0.0), 1.0),
                               fmin(fmax(centre[1] + j * h, 0.0), 1.0)};
                double v[2];
                for (int k = 0; k < count; k++)
                    v[k] = axis_value(&axes[k], w[k]);
                if (try_point(s, axes, count, v)) {
                    u[0] = w[0], u[1] = w[1];
                    moved = 1;
                }
            }
        if (!moved)
            h /= 2.0;
    }
}

/* The grid, with the medium's special controls (the mean of mu, the optimum of RRT-like
 * estimators, where the variance may vanish) as extra values on a mu_c axis. */
static void search_grid(struct search *s, const struct search_axis *axes, int count)
{
    double lo, hi, mean;
    medium_range(s->m, &lo, &hi, &mean);
    double values[2][GRID + 5];
    int n[2] = {1, 1};
    for (int k = 0; k < count; k++) {
        n[k] = 0;
        for (int i = 0; i < GRID; i++)
            values[k][n[k]++] = axis_value(&axes[k], (i + 0.5) / GRID);
        if (strcmp(s->e->params[axes[k].param].name, "mu_c") == 0) {
            double special[] = {mean, lo, hi, 0.5 * (lo + hi)};
            for (int i = 0; i < 4; i++)
                if (special[i] >= axes[k].lo && special[i] <= axes[k].hi)
                    values[k][n[k]++] = special[i];
        }
    }
    for (int i = 0; i < n[0]; i++)
        for (int j = 0; j < n[1]; j++) {
            double v[2] = {values[0][i], count > 1 ? values[1][j] : 0.0};
            try_point(s, axes, count, v);
        }
}

int prediction_exact(const struct prediction *p, const struct advise_medium *m)
{
    double t = 0.0;
    for (int r = 0; r < m->ray_count; r++)
        t += m->rays[r].transmittance;
    return p->error <= 1e-12 * t * t;
}

int optimise(const struct estimator *e, unsigned sampling, const struct advise_medium *m,
             const double *fixed, const struct search_limits *limits, const struct cost_model *cost,
             const struct budget *b, struct prediction *best)
{
    struct search s = {.e = e, .sampling = sampling, .m = m, .cost = cost, .b = b};
    s.best.efficiency = NAN;
    default_params(e, m, fixed, s.base);
    struct search_axis axes[2];
    int count = search_axes(e, m, fixed, limits, axes);
    if (count == 0) {
        try_point(&s, axes, 0, NULL);
    } else if (count == 1 && axes[0].integer) {
        search_count(&s, &axes[0]);
    } else {
        search_grid(&s, axes, count);
        if (isfinite(s.best.efficiency))
            refine(&s, axes, count);
    }
    *best = s.best;
    return s.evaluations;
}

struct line_search {
    struct search_axis axis;
    line_evaluate evaluate;
    void *data;
    int evaluations;
    double best_u;
    struct prediction best;
};

/* Evaluates at axis coordinate u and keeps the best; returns 1 if it is. */
static int try_line(struct line_search *s, double u)
{
    u = fmin(fmax(u, 0.0), 1.0);
    struct prediction p;
    s->evaluate(axis_value(&s->axis, u), s->data, &p);
    s->evaluations++;
    if (!prediction_better(&p, &s->best))
        return 0;
    s->best = p;
    s->best_u = u;
    return 1;
}

int optimise_line(double lo, double hi, int log_scale, line_evaluate evaluate, void *data,
                  struct prediction *best, double *best_v)
{
    struct line_search s = {
        .axis = {.lo = lo, .hi = hi, .log_scale = log_scale}, .evaluate = evaluate, .data = data};
    s.best.efficiency = NAN;
    if (!(hi > lo)) {
        try_line(&s, 0.0);
    } else {
        for (int i = 0; i < GRID; i++)
            try_line(&s, (i + 0.5) / GRID);
        for (double h = 1.0 / GRID; h > FINEST_STEP && isfinite(s.best.efficiency);) {
            double centre = s.best_u;
            int moved = try_line(&s, centre - h);
            moved |= try_line(&s, centre + h);
            if (!moved)
                h /= 2.0;
        }
    }
    *best = s.best;
    *best_v = axis_value(&s.axis, s.best_u);
    return s.evaluations;
}
