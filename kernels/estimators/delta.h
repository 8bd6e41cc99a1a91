/* Delta (Woodcock) tracking as a transmittance estimator: at each tentative collision of
 * rate mubar the walk is absorbed with probability mu(x) / mubar (clamped to 1), and the
 * sample scores 1 if it leaves the segment, else 0. Unbiased when mubar bounds mu; with a
 * smaller mubar the clamp makes it biased, E[Y] = exp(-int min(mu, mubar)) > T.
 * Kernel parameters: mubar, 1 / mubar. */
#ifndef TL_ESTIMATOR_DELTA_H
#define TL_ESTIMATOR_DELTA_H

#define TL_delta_POINTS TL_POINTS_PROCESS
#define TL_delta_DECISIONS(sampling) TL_DECISIONS_EVERY_POINT
#define TL_delta_SEGMENT_WALK TL_WALK_MAJORANT

typedef struct {
    tl_real mubar, step_scale;
} tl_delta_params;

typedef struct {
    tl_vreal weight; /* 1 while the walk goes on, 0 once absorbed */
} tl_delta_state;

TL_FUNC void tl_delta_prepare(tl_delta_params *p, const TL_GLOBAL tl_config *c, tl_u32 sampling)
{
    (void)sampling;
    p->mubar = c->param[0];
    p->step_scale = c->param[1];
}

TL_FUNC tl_real tl_delta_step_scale(const tl_delta_params *p)
{
    return p->step_scale;
}

TL_FUNC void tl_delta_start(tl_delta_state *s, tl_vmask lanes, const tl_delta_params *p)
{
    (void)p;
    s->weight = lanes ? (tl_real)1 : s->weight;
}

/* A null collision goes on when the decision is at most 1 - mu / mubar, exactly as
 * weighted delta tracking decides with mu_c = 0 and a bounding mubar. */
TL_FUNC tl_vmask tl_delta_collide(tl_delta_state *s, tl_vmask at, tl_vreal x, tl_vreal mu,
                                  tl_vreal decision, const tl_delta_params *p)
{
    (void)x;
    tl_vmask null = at & TL_MASK(decision <= (tl_real)1 - mu * p->step_scale);
    s->weight = at & ~null ? (tl_real)0 : s->weight;
    return null;
}

TL_FUNC tl_vreal tl_delta_finish(const tl_delta_state *s, tl_vmask lanes, const tl_delta_params *p)
{
    (void)lanes, (void)p;
    return s->weight;
}

#ifdef TL_HOST_ONLY
#include "core/estimator_kit.h"

static double delta_clamped_mu(double mu, const void *data)
{
    return fmin(mu, *(const double *)data);
}

/* With majorant segments parameter 0 is their depth Lambda, the homogeneous problem's rate
 * (core/estimator_kit.h). */
static void delta_kernel_params(const struct estimator_context *ctx, const double *params,
                                unsigned sampling, double out[ESTIMATOR_MAX_PARAMS])
{
    (void)ctx, (void)sampling;
    out[0] = params[0];
    out[1] = 1.0 / params[0];
}

/* The walk looks up mu at every tentative collision until it is absorbed, at the rate
 * min(mu, mubar): the cost depends on the direction. */
static double delta_cost(const struct profile *p, double mubar)
{
    return stopping_walk_cost(p, mubar, delta_clamped_mu, &mubar, &mubar, 1);
}

static double delta_expected_points(const struct estimator_context *ctx, const double *params,
                                    unsigned sampling)
{
    (void)sampling;
    return ctx->profile->segment_count ? segment_walk_cost(ctx->profile)
                                       : delta_cost(ctx->profile, params[0]);
}

/* The walk stops at the real collision (the segments bound mu, which the run checks). */
static struct segment_steps delta_segment_steps(const struct estimator_context *ctx,
                                                const double *params, unsigned sampling)
{
    (void)params, (void)sampling;
    return segment_steps_absorbed(ctx->profile);
}

static double delta_log_weight_bound(const struct estimator_context *ctx, const double *params,
                                     double points)
{
    (void)ctx, (void)params, (void)points;
    return 0.0; /* the weight is 0 or 1 */
}

/* Y is Bernoulli(m), m = exp(-int min(mu, mubar)); with segments, which must bound mu
 * (the run refuses others), m = T. */
static void delta_reference(const struct estimator_context *ctx, const double *params,
                            unsigned sampling, struct estimator_reference *out)
{
    (void)sampling;
    double mubar = params[0];
    double depth = ctx->profile->segment_count
                       ? ctx->profile->depth
                       : profile_integrate(ctx->profile, delta_clamped_mu, &mubar, &mubar, 1);
    double m = exp(-depth), q = -expm1(-depth); /* 1 - m without cancellation */
    out->mean = m;
    out->variance = m * q;
    out->log10_variance = out->variance > 0.0 ? log10(out->variance) : -INFINITY;
    double mu4 = m * q * (1.0 - 3.0 * m * q);
    out->log_kurtosis = out->variance > 0.0 ? log(mu4) - 2.0 * log(out->variance) : -INFINITY;
}

static int delta_overlays(const struct estimator_context *ctx, const double axes[4],
                          struct overlay out[ESTIMATOR_MAX_OVERLAYS])
{
    return vertical_overlay("bounding", OVERLAY_BOUNDING, ctx->profile->mu_max, axes, out);
}

static unsigned delta_flags(const struct estimator_context *ctx, const double *params)
{
    if (ctx->profile->segment_count)
        return segments_bound(ctx->profile) ? FLAG_BOUNDING : 0u;
    return params[0] >= ctx->profile->mu_max ? FLAG_BOUNDING : 0u;
}

static const struct estimator tl_delta_estimator = {
    .name = "delta",
    .summary = "delta (Woodcock) tracking: scores 1 if the walk leaves the segment; biased "
               "where mubar does not bound mu (absorption probability clamped to 1)",
    .citation = "Woodcock, Murphy, Hemmings, Longworth 1965, Techniques used in the GEM code "
                "for Monte Carlo neutronics calculations",
    .short_label = "DT",
    .colour = "#8c564b",
    .marker = "P",
    .closed_forms = "mean (biased below mu_max), moments, cost",
    .unbiased = 0,
    .segments = 1,
    .param_count = 1,
    .params = {{"mubar", "free-path-sampling coefficient (majorant where >= mu_max)", "mubar", 0,
                0.0, 1e15, 1, 0.0, 2.0, 1}},
    .x_param = 0,
    .y_param = -1,
    .samplings = 1u << TL_SAMPLING_TRACKING,
    .default_sampling = TL_SAMPLING_TRACKING,
    .kernel_params = delta_kernel_params,
    .expected_points = delta_expected_points,
    .segment_steps = delta_segment_steps,
    .points_quantile = process_points_quantile,
    .cost_variance = stopping_walk_cost_variance,
    .log_weight_bound = delta_log_weight_bound,
    .reference = delta_reference,
    .overlays = delta_overlays,
    .flag_set = FLAG_BOUNDING,
    .flags = delta_flags,
};
#endif

#endif
