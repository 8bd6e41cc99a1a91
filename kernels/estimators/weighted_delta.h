/* Weighted delta tracking (Galtier et al. 2013), with a control mu_c: at a tentative collision
 * of rate mubar with a = (mu(x) - mu_c) / mubar the walk goes on (a null collision) with
 * probability P = |1 - a| / (|a| + |1 - a|) and multiplies its weight by (1 - a) / P, and
 * otherwise scores 0; the score on leaving the segment is exp(-mu_c) times the weight.
 * Unbiased for every mubar > 0 and every mu_c. With mu_c = 0 and a bounding mubar, P = 1 - a
 * and the factor is 1: delta tracking, decision for decision.
 * Kernel parameters: mubar, mu_c, 1 / mubar. */
#ifndef TL_ESTIMATOR_WEIGHTED_DELTA_H
#define TL_ESTIMATOR_WEIGHTED_DELTA_H

#define TL_weighted_delta_POINTS TL_POINTS_PROCESS
#define TL_weighted_delta_DECISIONS(sampling) TL_DECISIONS_EVERY_POINT
#define TL_weighted_delta_SEGMENT_WALK TL_WALK_MAJORANT

typedef struct {
    tl_real mubar, mu_c, step_scale;
} tl_weighted_delta_params;

typedef struct {
    tl_vreal weight;
} tl_weighted_delta_state;

TL_FUNC void tl_weighted_delta_prepare(tl_weighted_delta_params *p, const TL_GLOBAL tl_config *c,
                                       tl_u32 sampling)
{
    (void)sampling;
    p->mubar = c->param[0];
    p->mu_c = c->param[1];
    p->step_scale = c->param[2];
}

TL_FUNC tl_real tl_weighted_delta_step_scale(const tl_weighted_delta_params *p)
{
    return p->step_scale;
}

TL_FUNC void tl_weighted_delta_start(tl_weighted_delta_state *s, tl_vmask lanes,
                                     const tl_weighted_delta_params *p)
{
    (void)p;
    s->weight = lanes ? (tl_real)1 : s->weight;
}

TL_FUNC tl_vmask tl_weighted_delta_collide(tl_weighted_delta_state *s, tl_vmask at, tl_vreal x,
                                           tl_vreal mu, tl_vreal decision,
                                           const tl_weighted_delta_params *p)
{
    (void)x;
    tl_vreal a = (mu - p->mu_c) * p->step_scale, rest = (tl_real)1 - a;
    /* |a| + |1 - a| is exactly 1 for 0 <= a <= 1: no rounding where the walk is delta
     * tracking. */
    tl_vmask bounded = TL_MASK(a >= (tl_real)0) & TL_MASK(a <= (tl_real)1);
    tl_vreal total = bounded ? (tl_vreal)(tl_real)1 : TL_FABS(a) + TL_FABS(rest);
    tl_vmask null = at & TL_MASK(decision <= TL_FABS(rest) / total);
    tl_vreal factor = rest >= (tl_real)0 ? total : -total; /* (1 - a) / P */
    s->weight = null ? s->weight * factor : at ? (tl_vreal)(tl_real)0 : s->weight;
    return null;
}

TL_FUNC tl_vreal tl_weighted_delta_finish(const tl_weighted_delta_state *s, tl_vmask lanes,
                                          const tl_weighted_delta_params *p)
{
    (void)lanes, (void)p;
    return s->weight;
}

#ifdef TL_HOST_ONLY
#include "core/estimator_kit.h"

struct weighted_delta_case {
    double mubar, mu_c;
};

/* Adds a node's terms of the log moments below, given a and the node's weight times mubar. */
static void weighted_delta_add_node(double a, double w, double out[4])
{
    if (a >= 0.0 && a <= 1.0) { /* delta tracking: small, in closed form */
        out[0] += w * a;
        out[1] += w * 2.0 * a;
        out[2] += w * 3.0 * a;
        out[3] += w * a;
        return;
    }
    /* P f^k = sign(1 - a)^k |1 - a| t^(k - 1), t = |a| + |1 - a| */
    double rest = 1.0 - a, t = fabs(a) + fabs(rest), sign = rest < 0.0 ? -1.0 : 1.0;
    double p2 = fabs(rest) * t, p3 = sign * p2 * t, p4 = p2 * t * t;
    out[0] += w * (p2 - 1.0 + 2.0 * a);
    out[1] += w * (p3 - 1.0 + 3.0 * a);
    out[2] += w * (p4 - 1.0 + 4.0 * a);
    out[3] += w * (p4 - 4.0 * p3 + 6.0 * p2 - 3.0 + 4.0 * a);
}

/* Where a = (mu - mu_c) / mubar crosses 0 and 1 (the kinks): per segment with segments. */
static double *weighted_delta_breaks(const struct profile *p, double mubar, double mu_c,
                                     double single[2])
{
    if (!p->segment_count) {
        single[0] = mu_c;
        single[1] = mu_c + mubar;
        return single;
    }
    double *breaks = malloc((size_t)2 * p->segment_count * sizeof *breaks);
    if (!breaks)
        tl_runtime_error("out of memory for the closed forms");
    for (int i = 0; i < p->segment_count; i++) {
        breaks[2 * i] = p->segment_control[i];
        breaks[2 * i + 1] = p->segment_control[i] + p->segment_rate[i];
    }
    return breaks;
}

/* A_k = log E[(Y/T)^k] = int mubar (P f^k - 1 + k a) with P f^k = sign(1 - a)^k |1 - a|
 * (|a| + |1 - a|)^(k - 1), a = (mu - mu_c) / mubar, for k = 2, 3, 4, and A4 - 4 A3 + 6 A2;
 * in closed form where the walk is delta tracking (0 <= a <= 1), where they are small and
 * would cancel. With segments mubar and mu_c are each segment's (none from a segment of
 * majorant 0, which no collision reaches). One pass over the grid split at the kinks. */
static void weighted_delta_log_moments(const struct profile *p, double mubar, double mu_c,
                                       double out[4])
{
    double single[2], *breaks = weighted_delta_breaks(p, mubar, mu_c, single);
    struct profile_grid grid;
    if (p->segment_count)
        profile_grid_split_segments(p, breaks, 2, &grid);
    else
        profile_grid_split(p, breaks, 2, &grid);
    for (int j = 0; j < 4; j++)
        out[j] = 0.0;
    for (int k = 0, s = 0; k < grid.node_count; k++) {
        if (p->segment_count) {
            s = segment_at(p, grid.z[k], s);
            mubar = p->segment_rate[s];
            mu_c = p->segment_control[s];
            if (!(mubar > 0.0))
                continue;
        }
        weighted_delta_add_node((p->scale * grid.g[k] - mu_c) / mubar, grid.weight[k] * mubar, out);
    }
    if (breaks != single)
        free(breaks);
    profile_grid_free(&grid);
}

static void weighted_delta_kernel_params(const struct estimator_context *ctx, const double *params,
                                         unsigned sampling, double out[ESTIMATOR_MAX_PARAMS])
{
    (void)sampling;
    out[0] = params[0];
    out[1] = kernel_view_of(ctx, params[0], params[1]).mu_c;
    out[2] = 1.0 / params[0];
}

/* mubar (1 - P) = mubar |a| / (|a| + |1 - a|), a = residual / mubar: the rate at which the
 * walk is absorbed. */
static double weighted_delta_kill_rate(double residual, double mubar)
{
    double a = residual / mubar;
    return mubar * fabs(a) / (fabs(a) + fabs(1.0 - a));
}

static double weighted_delta_absorption(double mu, const void *data)
{
    const struct weighted_delta_case *c = data;
    return weighted_delta_kill_rate(mu - c->mu_c, c->mubar);
}

/* Lookups until the walk is absorbed; the rate has kinks where a crosses 0 and 1. */
static double weighted_delta_cost(const struct profile *p, double mubar, double mu_c)
{
    struct weighted_delta_case c = {mubar, mu_c};
    double breaks[2] = {mu_c, mu_c + mubar};
    return stopping_walk_cost(p, mubar, weighted_delta_absorption, &c, breaks, 2);
}

static double weighted_delta_expected_points(const struct estimator_context *ctx,
                                             const double *params, unsigned sampling)
{
    (void)sampling;
    struct segment_steps reached;
    return ctx->profile->segment_count
               ? segment_absorbed_walk(ctx->profile, weighted_delta_kill_rate, &reached)
               : weighted_delta_cost(ctx->profile, params[0], params[1]);
}

/* The walk stops where it is absorbed: it crosses the segment ends it reaches, and places
 * each of its lookups, the tentative collisions up to the absorbing one (core/segments.h). */
static struct segment_steps weighted_delta_segment_steps(const struct estimator_context *ctx,
                                                         const double *params, unsigned sampling)
{
    (void)params, (void)sampling;
    struct segment_steps steps;
    steps.placements = segment_absorbed_walk(ctx->profile, weighted_delta_kill_rate, &steps);
    return steps;
}

/* |factor| = |a| + |1 - a|, largest at one end of the range of the mu the kernel sees. */
static double weighted_delta_log_weight_bound(const struct estimator_context *ctx,
                                              const double *params, double points)
{
    struct kernel_view v = kernel_view_of(ctx, params[0], params[1]);
    double lo = (v.mu_lo - v.mu_c) / v.mubar, hi = (v.mu_hi - v.mu_c) / v.mubar;
    double f = fmax(fabs(lo) + fabs(1.0 - lo), fabs(hi) + fabs(1.0 - hi));
    return f > 1.0 ? points * log(f) : 0.0;
}

static void weighted_delta_reference(const struct estimator_context *ctx, const double *params,
                                     unsigned sampling, struct estimator_reference *out)
{
    (void)sampling;
    const struct profile *p = ctx->profile;
    double mubar = params[0], mu_c = params[1];
    double a[4]; /* A2, A3, A4, A4 - 4 A3 + 6 A2 */
    weighted_delta_log_moments(p, mubar, mu_c, a);
    out->mean = ctx->transmittance;
    variance_from_log_moment(-p->depth, a[0], &out->variance, &out->log10_variance);
    out->log_kurtosis = log_kurtosis_from_log_moments(a[0], a[1], a[2], a[3]);
}

static const struct estimator tl_weighted_delta_estimator = {
    .name = "weighted-delta",
    .summary = "weighted delta tracking with a control: null collisions with probability "
               "|1-a|/(|a|+|1-a|), a = (mu - mu_c)/mubar, and the weight corrected",
    .citation = "Galtier, Blanco, Caliot, Coustet, Dauchet, El Hafi, Eymet, Fournier, Roger "
                "2013, Integral formulation of null-collision Monte Carlo algorithms (JQSRT 125)",
    .short_label = "WDT",
    .colour = "#ff7f0e",
    .marker = "s",
    .closed_forms = "mean, moments 2-4, cost",
    .unbiased = 1,
    .segments = 1,
    .param_count = 2,
    .params = {MUBAR_PARAM, MU_C_PARAM},
    .x_param = 0,
    .y_param = 1,
    .samplings = 1u << TL_SAMPLING_TRACKING,
    .default_sampling = TL_SAMPLING_TRACKING,
    .kernel_params = weighted_delta_kernel_params,
    .log_weight_scale = minus_mu_c,
    .expected_points = weighted_delta_expected_points,
    .segment_steps = weighted_delta_segment_steps,
    .points_quantile = process_points_quantile,
    .cost_variance = stopping_walk_cost_variance,
    .log_weight_bound = weighted_delta_log_weight_bound,
    .rounding_gain = residual_rounding_gain,
    .reference = weighted_delta_reference,
    .overlays = residual_overlays,
    .flag_set = FLAG_BOUNDING | FLAG_NONNEGATIVE,
    .flags = residual_flags,
};
#endif

#endif
