/* Stratified (jittered) ray marching, the production baseline: the optical depth estimated
 * from M lookups, one uniformly jittered in each of M equal strata,
 * X = (1/M) sum_j mu((j + u_j) / M), and Y = exp(-X). Biased upwards (Jensen); the bias
 * falls with M. The strata are independent, so every moment is a product of one-dimensional
 * integrals: E[Y^k] = prod_j M int_stratum_j exp(-k mu / M). On majorant segments the
 * strata are those of the majorant's depth (the driver's homogeneous problem): equal
 * majorant depth per step, none in empty cells.
 * Kernel parameters: M, 1 / M. */
#ifndef TL_ESTIMATOR_RAY_MARCHING_H
#define TL_ESTIMATOR_RAY_MARCHING_H

#define TL_ray_marching_POINTS TL_POINTS_OWN
#define TL_ray_marching_DECISIONS(sampling) TL_DECISIONS_NONE
#define TL_ray_marching_SEGMENT_WALK TL_WALK_MAJORANT

typedef struct {
    tl_u32 steps;
    tl_real step_scale;
} tl_ray_marching_params;

typedef struct {
    tl_vuint point;
    tl_vreal sum;
} tl_ray_marching_state;

TL_FUNC void tl_ray_marching_prepare(tl_ray_marching_params *p, const TL_GLOBAL tl_config *c,
                                     tl_u32 sampling)
{
    (void)sampling;
    p->steps = (tl_u32)c->param[0];
    p->step_scale = c->param[1];
}

TL_FUNC void tl_ray_marching_start(tl_ray_marching_state *s, tl_vmask lanes,
                                   const tl_ray_marching_params *p)
{
    (void)p;
    s->point = TL_IMASK(lanes) ? 0u : s->point;
    s->sum = lanes ? (tl_real)0 : s->sum;
}

TL_FUNC tl_vmask tl_ray_marching_next(tl_ray_marching_state *s, tl_vmask lanes, tl_vreal u,
                                      tl_vreal decision, tl_vreal *x,
                                      const tl_ray_marching_params *p)
{
    (void)decision;
    *x = (TL_TO_REAL(s->point) + u) * p->step_scale;
    return lanes;
}

TL_FUNC tl_vmask tl_ray_marching_collide(tl_ray_marching_state *s, tl_vmask at, tl_vreal x,
                                         tl_vreal mu, tl_vreal decision,
                                         const tl_ray_marching_params *p)
{
    (void)x, (void)decision;
    s->sum = at ? s->sum + mu : s->sum;
    s->point = TL_IMASK(at) ? s->point + 1u : s->point;
    return at & TL_RMASK(TL_MASK(s->point < p->steps));
}

TL_FUNC tl_vreal tl_ray_marching_finish(const tl_ray_marching_state *s, tl_vmask lanes,
                                        const tl_ray_marching_params *p)
{
    (void)lanes;
    return TL_EXP(-s->sum * p->step_scale);
}

#ifdef TL_HOST_ONLY
#include "core/estimator_kit.h"

static void ray_marching_kernel_params(const struct estimator_context *ctx, const double *params,
                                       unsigned sampling, double out[ESTIMATOR_MAX_PARAMS])
{
    (void)ctx, (void)sampling;
    out[0] = params[0];
    out[1] = 1.0 / params[0];
}

static double ray_marching_expected_points(const struct estimator_context *ctx,
                                           const double *params, unsigned sampling)
{
    (void)ctx, (void)sampling;
    return params[0];
}

/* One comb a sample (core/segments.h). */
static struct segment_steps ray_marching_segment_steps(const struct estimator_context *ctx,
                                                       const double *params, unsigned sampling)
{
    (void)sampling;
    return segment_steps_combs(ctx->profile, TL_ray_marching_SEGMENT_WALK, (int)params[0], 1.0,
                               0.0);
}

static double ray_marching_log_weight_bound(const struct estimator_context *ctx,
                                            const double *params, double points)
{
    (void)params, (void)points;
    return -kernel_view_walking(ctx, TL_ray_marching_SEGMENT_WALK)
                .mu_lo; /* exp(-X) with X >= the least mu seen */
}

/* E[Y^k] = prod_j M int_stratum_j exp(-k mu / M), in central moments per stratum; with
 * segments the strata of the homogeneous problem's y (core/estimator_kit.h). */
static void ray_marching_reference(const struct estimator_context *ctx, const double *params,
                                   unsigned sampling, struct estimator_reference *out)
{
    (void)sampling;
    int steps = (int)params[0];
    double log_mean, a[3], linear4;
    stratified_moments(ctx->profile, steps, &log_mean, a, &linear4);
    out->mean = exp(log_mean);
    variance_from_log_moment(log_mean, a[0], &out->variance, &out->log10_variance);
    out->log_kurtosis = log_kurtosis_from_log_moments(a[0], a[1], a[2], linear4);
}

static const struct estimator tl_ray_marching_estimator = {
    .name = "ray-marching",
    .summary = "stratified jittered ray marching, exp(-(optical depth from M lookups)): "
               "biased, the production baseline",
    .citation = "Perlin, Hoffert 1989, Hypertexture (SIGGRAPH); Pauly, Kollig, Keller 2000, "
                "Metropolis light transport for participating media (jittered marching)",
    .short_label = "RM",
    .colour = "#e377c2",
    .marker = "X",
    .closed_forms = "mean (biased), moments 2-4, cost",
    .unbiased = 0,
    .segments = 1,
    .param_count = 1,
    .params = {{"steps", "lookups per sample", "M", 1, 1.0, 1000000.0, 0, 1.0, 32.0, 0}},
    .x_param = 0,
    .y_param = -1,
    .samplings = 1u << TL_SAMPLING_OWN,
    .default_sampling = TL_SAMPLING_OWN,
    .own_sampling = "stratified",
    .kernel_params = ray_marching_kernel_params,
    .expected_points = ray_marching_expected_points,
    .segment_steps = ray_marching_segment_steps,
    .points_quantile = ray_marching_expected_points,
    .cost_variance = fixed_cost_variance,
    .log_weight_bound = ray_marching_log_weight_bound,
    .rounding_gain = comb_rounding_gain,
    .reference = ray_marching_reference,
};
#endif

#endif
