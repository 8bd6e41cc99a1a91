/* Residual ratio tracking (Novak, Selle, Jarosz 2014) on the segment [0, 1].
 *
 * Each tentative collision of rate mubar multiplies the weight by 1 - (mu(x) - mu_c) / mubar;
 * the host scales by exp(-mu_c). Ratio tracking is the case mu_c = 0. Unbiased for any
 * mubar > 0 (Galtier et al. 2013); the weight may exceed 1 or turn negative when mubar does
 * not bound |mu - mu_c|.
 * Kernel parameters: mubar, mu_c, 1 / mubar. */
#ifndef TL_ESTIMATOR_RRT_H
#define TL_ESTIMATOR_RRT_H

#define TL_rrt_POINTS TL_POINTS_PROCESS
#define TL_rrt_DECISIONS(sampling) TL_DECISIONS_NONE
#define TL_rrt_SEGMENT_WALK TL_WALK_MAJORANT

typedef struct {
    tl_real mubar, mu_c, step_scale;
} tl_rrt_params;

typedef struct {
    tl_vreal weight;
} tl_rrt_state;

TL_FUNC void tl_rrt_prepare(tl_rrt_params *p, const TL_GLOBAL tl_config *c, tl_u32 sampling)
{
    (void)sampling;
    p->mubar = c->param[0];
    p->mu_c = c->param[1];
    p->step_scale = c->param[2];
}

TL_FUNC tl_real tl_rrt_step_scale(const tl_rrt_params *p)
{
    return p->step_scale;
}

TL_FUNC void tl_rrt_start(tl_rrt_state *s, tl_vmask lanes, const tl_rrt_params *p)
{
    (void)p;
    s->weight = lanes ? (tl_real)1 : s->weight;
}

TL_FUNC tl_vmask tl_rrt_collide(tl_rrt_state *s, tl_vmask at, tl_vreal x, tl_vreal mu,
                                tl_vreal decision, const tl_rrt_params *p)
{
    (void)x, (void)decision;
    tl_vreal factor = (tl_real)1 - (mu - p->mu_c) * p->step_scale;
    s->weight = at ? s->weight * factor : s->weight;
    return at;
}

TL_FUNC tl_vreal tl_rrt_finish(const tl_rrt_state *s, tl_vmask lanes, const tl_rrt_params *p)
{
    (void)lanes, (void)p;
    return s->weight;
}

#ifdef TL_HOST_ONLY
#include "core/estimator_kit.h"

/* R_j = int (mu - mu_c)^j from the central moments, with d = mean - mu_c:
 * sum_i binom(j, i) C_i d^(j - i). Stable when mu_c is close to the mean. */
static double rrt_residual_moment(const struct profile *p, double mu_c, int j)
{
    static const double binomial[5][5] = {{1}, {1, 1}, {1, 2, 1}, {1, 3, 3, 1}, {1, 4, 6, 4, 1}};
    double d = p->depth - mu_c, sum = 0.0;
    for (int i = 0; i <= j; i++)
        sum += binomial[j][i] * p->central[i] * pow(d, j - i);
    return sum;
}

/* With majorant segments the kernel runs the homogeneous problem (core/estimator_kit.h). */
static void rrt_kernel_params(const struct estimator_context *ctx, const double *params,
                              unsigned sampling, double out[ESTIMATOR_MAX_PARAMS])
{
    (void)sampling;
    out[0] = params[0];
    out[1] = kernel_view_of(ctx, params[0], params[1]).mu_c;
    out[2] = 1.0 / params[0];
}

static double rrt_expected_points(const struct estimator_context *ctx, const double *params,
                                  unsigned sampling)
{
    (void)ctx, (void)sampling;
    return params[0];
}

/* Every sample walks the whole ray (a factor of 0 does not end it); Poisson points each
 * walk from the start (core/segments.h). */
static struct segment_steps rrt_segment_steps(const struct estimator_context *ctx,
                                              const double *params, unsigned sampling)
{
    (void)params;
    return sampling == TL_SAMPLING_POISSON ? segment_steps_uniform(ctx->profile)
                                           : segment_steps_through(ctx->profile);
}

/* |weight| <= F^K with F the largest |1 - (mu - mu_c) / mubar| over the mu the kernel sees
 * (with segments each segment's own mu at its own constants: the profile's whole range at a
 * small cell's majorant would bound factors no point has), at one end of their range. */
static double rrt_log_weight_bound(const struct estimator_context *ctx, const double *params,
                                   double points)
{
    struct kernel_view v = kernel_view_of(ctx, params[0], params[1]);
    double f =
        fmax(fabs(1.0 - (v.mu_lo - v.mu_c) / v.mubar), fabs(1.0 - (v.mu_hi - v.mu_c) / v.mubar));
    return f > 1.0 ? points * log(f) : 0.0;
}

/* Adds one stretch's terms of the log moments, given its R_j = int (mu - mu_c)^j. */
static void rrt_add_log_moments(double r2, double r3, double r4, double mubar, double a[4])
{
    a[0] += r2 / mubar;
    a[1] += 3.0 * r2 / mubar - r3 / (mubar * mubar);
    a[2] += 6.0 * r2 / mubar - 4.0 * r3 / (mubar * mubar) + r4 / (mubar * mubar * mubar);
    a[3] += r4 / (mubar * mubar * mubar);
}

/* E[(Y/T)^k] = exp( int sum_{j=2..k} C(k,j) (-r)^j / mubar^(j-1) ), r = mu - mu_c: with
 * segments, the sum of each segment's integral at its own mubar_i and mu_c,i (none from a
 * segment of majorant 0, where a bounding majorant leaves mu = mu_c = 0). */
static void rrt_reference(const struct estimator_context *ctx, const double *params,
                          unsigned sampling, struct estimator_reference *out)
{
    (void)sampling;
    const struct profile *p = ctx->profile;
    double a[4] = {0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < p->segment_count; i++) {
        double c = p->segment_control[i];
        if (!(p->segment_rate[i] > 0.0))
            continue;
        rrt_add_log_moments(segment_moment(p, i, c, 2), segment_moment(p, i, c, 3),
                            segment_moment(p, i, c, 4), p->segment_rate[i], a);
    }
    if (!p->segment_count)
        rrt_add_log_moments(rrt_residual_moment(p, params[1], 2),
                            rrt_residual_moment(p, params[1], 3),
                            rrt_residual_moment(p, params[1], 4), params[0], a);
    out->mean = ctx->transmittance;
    variance_from_log_moment(-p->depth, a[0], &out->variance, &out->log10_variance);
    out->log_kurtosis = log_kurtosis_from_log_moments(a[0], a[1], a[2], a[3]);
}

static const struct estimator tl_rrt_estimator = {
    .name = "rrt",
    .summary = "residual ratio tracking: weight prod (1 - (mu - mu_c) / mubar) over the "
               "collisions of rate mubar, times exp(-mu_c)",
    .citation = "Novak, Selle, Jarosz 2014, Residual ratio tracking for estimating attenuation "
                "in participating media (ACM TOG 33(6))",
    .short_label = "RRT",
    .colour = "#1f77b4",
    .marker = "o",
    .closed_forms = "mean, moments 2-4, cost",
    .unbiased = 1,
    .segments = 1,
    .param_count = 2,
    .params = {MUBAR_PARAM, MU_C_PARAM},
    .x_param = 0,
    .y_param = 1,
    .samplings = 1u << TL_SAMPLING_TRACKING | 1u << TL_SAMPLING_POISSON,
    .default_sampling = TL_SAMPLING_TRACKING,
    .kernel_params = rrt_kernel_params,
    .log_weight_scale = minus_mu_c,
    .expected_points = rrt_expected_points,
    .segment_steps = rrt_segment_steps,
    .points_quantile = process_points_quantile,
    .log_weight_bound = rrt_log_weight_bound,
    .rounding_gain = residual_rounding_gain,
    .reference = rrt_reference,
    .overlays = residual_overlays,
    .flag_set = FLAG_BOUNDING | FLAG_NONNEGATIVE,
    .flags = residual_flags,
};
#endif

#endif
