/* Unbiased ray marching (Kettunen, d'Eon, Pantaleoni, Novak 2021): the power series of
 * exp(-tau) about an online control, each power estimated from independent ray-marching
 * combs. A sample draws an order K (K = 0 with probability p_z; past 0, orders 1 and 2 are
 * always taken and order k >= 3 with probability 2 / k), then K + 1 combs of M equidistant
 * lookups with one random offset each, X_i = (1/M) sum_j mu((j + u_i) / M). Each comb in
 * turn is the control: with the differences Y_j = X_i - X_j and their elementary symmetric
 * means m_k (U-statistics),
 *   T_i = exp(-X_i) sum_{k<=K} m_k / (k! P(K >= k)),   Y = mean over i of T_i.
 * Unbiased; exact for a constant medium. Orders are capped at TL_URM_MAX_ORDER, where
 * P(K > cap) is below 1e-19. On majorant segments the combs' teeth are equidistant in the
 * majorant's depth (the driver's homogeneous problem), as ray marching's strata are.
 * Kernel parameters: M, p_z, 1 / M, 1 / (1 - p_z). */
#ifndef TL_ESTIMATOR_UNBIASED_RAY_MARCHING_H
#define TL_ESTIMATOR_UNBIASED_RAY_MARCHING_H

#define TL_unbiased_ray_marching_POINTS TL_POINTS_OWN
#define TL_unbiased_ray_marching_DECISIONS(sampling) TL_DECISIONS_FIRST_BLOCK
#define TL_unbiased_ray_marching_SEGMENT_WALK TL_WALK_SUPPORT
#define TL_URM_MAX_ORDER 24

typedef struct {
    tl_u32 comb_size;
    tl_real stop_at_zero, point_scale, first_coefficient; /* p_z, 1 / M, 1 / (1 - p_z) */
} tl_unbiased_ray_marching_params;

typedef struct {
    tl_vuint order, comb, point; /* K, the comb being marched, the next point in it */
    tl_vreal offset, sum;
    tl_real depth[TL_URM_MAX_ORDER + 1][TL_LANES]; /* X_i of the finished combs, per lane */
} tl_unbiased_ray_marching_state;

TL_FUNC void tl_unbiased_ray_marching_prepare(tl_unbiased_ray_marching_params *p,
                                              const TL_GLOBAL tl_config *c, tl_u32 sampling)
{
    (void)sampling;
    (void)sampling;
    p->comb_size = (tl_u32)c->param[0];
    p->stop_at_zero = c->param[1];
    p->point_scale = c->param[2];
    p->first_coefficient = c->param[3];
}

TL_FUNC void tl_unbiased_ray_marching_start(tl_unbiased_ray_marching_state *s, tl_vmask lanes,
                                            const tl_unbiased_ray_marching_params *p)
{
    (void)p;
    tl_vimask words = TL_IMASK(lanes);
    s->order = words ? 0u : s->order;
    s->comb = words ? 0u : s->comb;
    s->point = words ? 0u : s->point;
    s->sum = lanes ? (tl_real)0 : s->sum;
}

/* K from one uniform: the number of k >= 1 with u <= P(K >= k). P(K >= k) falls with k, so
 * the count stops at the first k that no lane reaches. */
TL_FUNC tl_vuint tl_urm_order(tl_vreal u, tl_real stop_at_zero)
{
    tl_real survive = (tl_real)1 - stop_at_zero;
    tl_vuint order = TL_ONES(TL_IMASK(TL_MASK(u <= survive))) * 2u; /* orders 1 and 2 */
    for (tl_u32 k = 3; k <= TL_URM_MAX_ORDER; k++) {
        survive *= (tl_real)2 / (tl_real)k;
        tl_vimask reached = TL_IMASK(TL_MASK(u <= survive));
        if (!TL_ANY(reached))
            break;
        order += TL_ONES(reached);
    }
    return order;
}

TL_FUNC tl_vmask tl_unbiased_ray_marching_next(tl_unbiased_ray_marching_state *s, tl_vmask lanes,
                                               tl_vreal u, tl_vreal decision, tl_vreal *x,
                                               const tl_unbiased_ray_marching_params *p)
{
    tl_vimask first = TL_IMASK(lanes) & TL_MASK(s->comb == 0u) & TL_MASK(s->point == 0u);
    if (TL_ANY(first))
        s->order = first ? tl_urm_order(decision, p->stop_at_zero) : s->order;
    tl_vimask comb_start = TL_IMASK(lanes) & TL_MASK(s->point == 0u);
    s->offset = TL_RMASK(comb_start) ? u : s->offset;
    *x = (TL_TO_REAL(s->point) + s->offset) * p->point_scale;
    return lanes;
}

TL_FUNC tl_vmask tl_unbiased_ray_marching_collide(tl_unbiased_ray_marching_state *s, tl_vmask at,
                                                  tl_vreal x, tl_vreal mu, tl_vreal decision,
                                                  const tl_unbiased_ray_marching_params *p)
{
    (void)x, (void)decision;
    tl_vimask at_words = TL_IMASK(at);
    s->sum = at ? s->sum + mu : s->sum;
    s->point = at_words ? s->point + 1u : s->point;
    tl_vimask done = at_words & TL_MASK(s->point == p->comb_size);
    if (TL_ANY(done)) {
        /* X_i into row i of the lanes whose comb i is done: a vector select per row up to
         * the last such comb, where a loop over the lanes' rows would be scalar. */
        tl_vreal depth = s->sum * p->point_scale;
        for (tl_u32 row = 0; TL_ANY(done & TL_MASK(s->comb >= row)); row++) {
            tl_vmask here = TL_RMASK(done & TL_MASK(s->comb == row));
            TL_VSTORE(here ? depth : TL_VLOAD(s->depth[row]), s->depth[row]);
        }
        s->sum = TL_RMASK(done) ? (tl_real)0 : s->sum;
        s->point = done ? 0u : s->point;
        s->comb = done ? s->comb + 1u : s->comb;
    }
    tl_vimask finished = done & TL_MASK(s->comb > s->order);
    return at & ~TL_RMASK(finished);
}

/* The estimate from X_0..X_K of one lane; the elementary means by the online recurrence
 * m_k += k / (n + 1) (m_{k-1} y_n - m_k) over the n-th difference y_n. */
TL_FUNC tl_real tl_urm_estimate(const tl_real *depth, int stride, tl_u32 order,
                                const tl_unbiased_ray_marching_params *p)
{
    tl_real coefficient[TL_URM_MAX_ORDER + 1], total = (tl_real)0;
    coefficient[0] = (tl_real)1;
    for (tl_u32 k = 1; k <= order; k++)
        coefficient[k] = k == 1 ? p->first_coefficient : coefficient[k - 1] * (tl_real)0.5;
    for (tl_u32 i = 0; i <= order; i++) {
        tl_real mean[TL_URM_MAX_ORDER + 1], pivot = depth[i * stride];
        mean[0] = (tl_real)1;
        for (tl_u32 k = 1; k <= order; k++)
            mean[k] = (tl_real)0;
        tl_u32 n = 0;
        for (tl_u32 j = 0; j <= order; j++) {
            if (j == i)
                continue;
            tl_real y = pivot - depth[j * stride];
            for (tl_u32 k = n + 1; k >= 1; k--)
                mean[k] += (tl_real)k / (tl_real)(n + 1) * (mean[k - 1] * y - mean[k]);
            n++;
        }
        tl_real series = (tl_real)0;
        for (tl_u32 k = 0; k <= order; k++)
            series += mean[k] * coefficient[k];
        total += TL_EXP(-pivot) * series;
    }
    return total / (tl_real)(order + 1);
}

#if TL_LANES > 1
/* tl_urm_estimate for order + 1 <= TL_LANES, with pivot i on vector lane i: every pivot takes
 * the same steps (its n-th difference is with comb n, or n + 1 past its own), so one vector
 * step does the work of order + 1 scalar ones, O(K^2) vector steps in place of O(K^3)
 * scalar ones. Each lane's arithmetic is the scalar one's, operation for operation, and the
 * exponentials stay scalar (PoCL's vector exp differs in the last bit): the same bits. */
TL_FUNC tl_real tl_urm_estimate_pivots(const tl_real *depth, int stride, tl_u32 order,
                                       const tl_unbiased_ray_marching_params *p)
{
    tl_real x[TL_LANES], series[TL_LANES], coefficient = (tl_real)1, total = (tl_real)0;
    for (tl_u32 i = 0; i < TL_LANES; i++)
        x[i] = i <= order ? depth[i * stride] : (tl_real)0;
    tl_vreal pivot = TL_VLOAD(x), mean[TL_LANES];
    mean[0] = (tl_real)1;
    for (tl_u32 k = 1; k <= order; k++)
        mean[k] = (tl_real)0;
    for (tl_u32 n = 0; n < order; n++) {
        tl_vmask past_own = TL_RMASK(TL_MASK(TL_LANE_INDEX <= n)); /* pivots i <= n */
        tl_vreal y = pivot - (past_own ? (tl_vreal)x[n + 1] : (tl_vreal)x[n]);
        for (tl_u32 k = n + 1; k >= 1; k--)
            mean[k] += (tl_real)k / (tl_real)(n + 1) * (mean[k - 1] * y - mean[k]);
    }
    tl_vreal sum = (tl_real)0;
    for (tl_u32 k = 0; k <= order; k++) {
        coefficient = k == 0   ? (tl_real)1
                      : k == 1 ? p->first_coefficient
                               : coefficient * (tl_real)0.5;
        sum += mean[k] * coefficient;
    }
    TL_VSTORE(sum, series);
    for (tl_u32 i = 0; i <= order; i++)
        total += TL_EXP(-x[i]) * series[i];
    return total / (tl_real)(order + 1);
}
#endif

TL_FUNC tl_vreal tl_unbiased_ray_marching_finish(const tl_unbiased_ray_marching_state *s,
                                                 tl_vmask lanes,
                                                 const tl_unbiased_ray_marching_params *p)
{
    tl_u32 wanted[TL_LANES], order[TL_LANES];
    tl_real out[TL_LANES];
    TL_VSTORE(TL_ONES(TL_IMASK(lanes)), wanted);
    TL_VSTORE(s->order, order);
    for (int l = 0; l < TL_LANES; l++) {
        const tl_real *depth = &s->depth[0][l];
        out[l] = (tl_real)0;
        if (!wanted[l])
            continue;
#if TL_LANES > 1
        if (order[l] < TL_LANES) {
            out[l] = tl_urm_estimate_pivots(depth, TL_LANES, order[l], p);
            continue;
        }
#endif
        out[l] = tl_urm_estimate(depth, TL_LANES, order[l], p);
    }
    return TL_VLOAD(out);
}

#ifdef TL_HOST_ONLY
#include "core/estimator_kit.h"

/* P(K >= k) for k = 0..TL_URM_MAX_ORDER. */
static void urm_order_tail(double stop_at_zero, double tail[TL_URM_MAX_ORDER + 1])
{
    tail[0] = 1.0;
    for (int k = 1; k <= TL_URM_MAX_ORDER; k++)
        tail[k] = k <= 2 ? 1.0 - stop_at_zero : tail[k - 1] * 2.0 / k;
}

static double urm_expected_order(double stop_at_zero)
{
    double tail[TL_URM_MAX_ORDER + 1], sum = 0.0;
    urm_order_tail(stop_at_zero, tail);
    for (int k = 1; k <= TL_URM_MAX_ORDER; k++)
        sum += tail[k];
    return sum;
}

/* Var[K], E[K^2] = sum_k (2k - 1) P(K >= k). */
static double urm_order_variance(double stop_at_zero)
{
    double tail[TL_URM_MAX_ORDER + 1], mean = 0.0, square = 0.0;
    urm_order_tail(stop_at_zero, tail);
    for (int k = 1; k <= TL_URM_MAX_ORDER; k++) {
        mean += tail[k];
        square += (2.0 * k - 1.0) * tail[k];
    }
    return square - mean * mean;
}

/* M (1 + K) lookups: M^2 Var[K]. */
static double urm_cost_variance(const struct estimator_context *ctx, const double *params,
                                unsigned sampling)
{
    (void)ctx, (void)sampling;
    return params[0] * params[0] * urm_order_variance(params[1]);
}

static void urm_kernel_params(const struct estimator_context *ctx, const double *params,
                              unsigned sampling, double out[ESTIMATOR_MAX_PARAMS])
{
    (void)ctx, (void)sampling;
    out[0] = params[0];
    out[1] = params[1];
    out[2] = 1.0 / params[0];
    out[3] = 1.0 / (1.0 - params[1]);
}

static double urm_expected_points(const struct estimator_context *ctx, const double *params,
                                  unsigned sampling)
{
    (void)ctx, (void)sampling;
    return params[0] * (1.0 + urm_expected_order(params[1]));
}

static double urm_points_quantile(const struct estimator_context *ctx, const double *params,
                                  unsigned sampling)
{
    (void)ctx, (void)sampling;
    return params[0] * (TL_URM_MAX_ORDER + 1);
}

/* 1 + E[K] combs a sample, in the majorant's depth on segments (core/segments.h). */
static struct segment_steps urm_segment_steps(const struct estimator_context *ctx,
                                              const double *params, unsigned sampling)
{
    (void)sampling;
    return segment_steps_combs(ctx->profile, TL_unbiased_ray_marching_SEGMENT_WALK, (int)params[0],
                               1.0 + urm_expected_order(params[1]), urm_order_variance(params[1]));
}

/* Every X_i lies in [lo, hi], the range of the mu the kernel sees, so |m_k| <= (hi - lo)^k
 * and |T_i| <= exp(-lo) (1 + c_1 sum_k range^k / 2^(k-1)). */
static double urm_log_weight_bound(const struct estimator_context *ctx, const double *params,
                                   double points)
{
    (void)points;
    struct kernel_view v = kernel_view_walking(ctx, TL_unbiased_ray_marching_SEGMENT_WALK);
    double range = v.mu_hi - v.mu_lo, sum = 1.0, term = 2.0 / (1.0 - params[1]);
    for (int k = 1; k <= TL_URM_MAX_ORDER; k++) {
        term *= range / 2.0;
        sum += term;
    }
    return -v.mu_lo + log(sum);
}

/* Unbiased: the mean is T (the cost is expected_points'). */
static void urm_reference(const struct estimator_context *ctx, const double *params,
                          unsigned sampling, struct estimator_reference *out)
{
    (void)params, (void)sampling;
    out->mean = ctx->transmittance;
}

/* Kettunen et al.'s comb size: N(tau) = ceil(cbrt((tau + 0.015)(tau + 0.65)(tau + 60.3)))
 * lookups per sample, M = N / (1 + E[K]), as a curve over p_z. */
static int urm_overlays(const struct estimator_context *ctx, const double axes[4],
                        struct overlay out[ESTIMATOR_MAX_OVERLAYS])
{
    double tau = ctx->profile->depth;
    double lookups = ceil(cbrt((tau + 0.015) * (tau + 0.65) * (tau + 60.3)));
    struct overlay *o = &out[0];
    *o = (struct overlay){.name = "kettunen_m", .style = OVERLAY_OPTIMUM};
    for (int i = 0; i < OVERLAY_MAX_POINTS; i++) {
        double p_z = axes[2] + (axes[3] - axes[2]) * i / (OVERLAY_MAX_POINTS - 1);
        o->x[i] = lookups / (1.0 + urm_expected_order(p_z));
        o->y[i] = p_z;
    }
    o->point_count = OVERLAY_MAX_POINTS;
    return 1;
}

static const struct estimator tl_unbiased_ray_marching_estimator = {
    .name = "unbiased-ray-marching",
    .summary = "power series about an online control from K + 1 ray-marching combs of M "
               "lookups, U-statistics, rarely sampled higher orders",
    .citation = "Kettunen, d'Eon, Pantaleoni, Novak 2021, An unbiased ray-marching transmittance "
                "estimator (ACM TOG 40(4))",
    .short_label = "URM",
    .colour = "#9467bd",
    .marker = "D",
    .closed_forms = "mean, cost",
    .unbiased = 1,
    .segments = 1,
    .param_count = 2,
    .params = {{"steps", "lookups per comb", "M", 1, 1.0, 4096.0, 0, 1.0, 32.0, 0},
               {"p_z", "probability of order 0", "p_z", 0, 0.0, 0.999999, 1, 0.05, 0.95, 0}},
    .x_param = 0,
    .y_param = 1,
    .samplings = 1u << TL_SAMPLING_OWN,
    .default_sampling = TL_SAMPLING_OWN,
    .own_sampling = "combs",
    .kernel_params = urm_kernel_params,
    .expected_points = urm_expected_points,
    .segment_steps = urm_segment_steps,
    .points_quantile = urm_points_quantile,
    .cost_variance = urm_cost_variance,
    .log_weight_bound = urm_log_weight_bound,
    .rounding_gain = comb_rounding_gain,
    .reference = urm_reference,
    .overlays = urm_overlays,
};
#endif

#endif
