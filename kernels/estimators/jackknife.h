/* Jackknife transmittance (Peters 2025), as in the author's code: two independent stratified
 * ray-marching estimates X1, X2 of the optical depth, N jittered lookups each, and
 *   Y = cos(|X1 - X2| / 2) exp(-(X1 + X2) / 2),
 * unbiased when the estimates are normal and nearly so otherwise (the variance term of the
 * bias of exp(-X) cancels). Y = Re(exp(-a X1) conj(exp(-a X2))), a = (1 - i) / 2, and the
 * independence of the strata give every moment from one-dimensional integrals (below). On
 * majorant segments both estimates march in the majorant's depth, as ray marching does.
 * Kernel parameters: N, 1 / N. */
#ifndef TL_ESTIMATOR_JACKKNIFE_H
#define TL_ESTIMATOR_JACKKNIFE_H

#define TL_jackknife_POINTS TL_POINTS_OWN
#define TL_jackknife_DECISIONS(sampling) TL_DECISIONS_NONE
#define TL_jackknife_SEGMENT_WALK TL_WALK_MAJORANT

typedef struct {
    tl_u32 steps;
    tl_real step_scale;
} tl_jackknife_params;

typedef struct {
    tl_vuint point; /* 0 .. 2N - 1: the first N for X1, the next N for X2 */
    tl_vreal first, second;
} tl_jackknife_state;

TL_FUNC void tl_jackknife_prepare(tl_jackknife_params *p, const TL_GLOBAL tl_config *c,
                                  tl_u32 sampling)
{
    (void)sampling;
    p->steps = (tl_u32)c->param[0];
    p->step_scale = c->param[1];
}

TL_FUNC void tl_jackknife_start(tl_jackknife_state *s, tl_vmask lanes, const tl_jackknife_params *p)
{
    (void)p;
    s->point = TL_IMASK(lanes) ? 0u : s->point;
    s->first = lanes ? (tl_real)0 : s->first;
    s->second = lanes ? (tl_real)0 : s->second;
}

TL_FUNC tl_vmask tl_jackknife_next(tl_jackknife_state *s, tl_vmask lanes, tl_vreal u,
                                   tl_vreal decision, tl_vreal *x, const tl_jackknife_params *p)
{
    (void)decision;
    tl_vuint stratum = s->point < p->steps ? s->point : s->point - p->steps;
    *x = (TL_TO_REAL(stratum) + u) * p->step_scale;
    return lanes;
}

TL_FUNC tl_vmask tl_jackknife_collide(tl_jackknife_state *s, tl_vmask at, tl_vreal x, tl_vreal mu,
                                      tl_vreal decision, const tl_jackknife_params *p)
{
    (void)x, (void)decision;
    tl_vmask first = at & TL_RMASK(TL_MASK(s->point < p->steps));
    s->first = first ? s->first + mu : s->first;
    s->second = at & ~first ? s->second + mu : s->second;
    s->point = TL_IMASK(at) ? s->point + 1u : s->point;
    return at & TL_RMASK(TL_MASK(s->point < 2u * p->steps));
}

TL_FUNC tl_vreal tl_jackknife_finish(const tl_jackknife_state *s, tl_vmask lanes,
                                     const tl_jackknife_params *p)
{
    (void)lanes;
    tl_vreal x1 = s->first * p->step_scale, x2 = s->second * p->step_scale;
    return TL_COS((tl_real)0.5 * TL_FABS(x1 - x2)) * TL_EXP((tl_real)-0.5 * (x1 + x2));
}

#ifdef TL_HOST_ONLY
#include "core/estimator_kit.h"

static void jackknife_kernel_params(const struct estimator_context *ctx, const double *params,
                                    unsigned sampling, double out[ESTIMATOR_MAX_PARAMS])
{
    (void)ctx, (void)sampling;
    out[0] = params[0];
    out[1] = 1.0 / params[0];
}

static double jackknife_expected_points(const struct estimator_context *ctx, const double *params,
                                        unsigned sampling)
{
    (void)ctx, (void)sampling;
    return 2.0 * params[0];
}

/* Two combs a sample, in the majorant's depth on segments (core/segments.h). */
static struct segment_steps jackknife_segment_steps(const struct estimator_context *ctx,
                                                    const double *params, unsigned sampling)
{
    (void)sampling;
    return segment_steps_combs(ctx->profile, TL_jackknife_SEGMENT_WALK, (int)params[0], 2.0, 0.0);
}

/* |cos| <= 1 and (X1 + X2) / 2 >= the least mu the kernel sees. */
static double jackknife_log_weight_bound(const struct estimator_context *ctx, const double *params,
                                         double points)
{
    (void)params, (void)points;
    return -kernel_view_walking(ctx, TL_jackknife_SEGMENT_WALK).mu_lo;
}

/* The moments from the transform Phi at the 14 points s, in logs: for combs whose strata
 * leave the range of the central moments below. Its fourth moment cancels where the
 * variance is small (many steps). */
static void jackknife_reference_in_logs(const struct estimator_context *ctx, int steps,
                                        struct estimator_reference *out)
{
    double complex s[14]; /* (k - i (k - 2j)) / 2 for k = 1..4, j = 0..k */
    int count = 0;
    for (int k = 1; k <= 4; k++)
        for (int j = 0; j <= k; j++)
            s[count++] = 0.5 * (k - I * (k - 2 * j));
    /* Phi(s) = exp(-s C) Psi(s) and Re s = k / 2, so E[Y^k] = exp(-k C) E[Z^k] with
     * E[Z^k] = 2^-k sum_j C(k, j) |Psi|^2: e[k] = E[Z^k] - 1 in small terms. */
    double complex log_psi[14];
    double offset;
    stratified_centered_transform(ctx->profile, steps, s, count, log_psi, &offset);
    double e[5] = {0};
    for (int k = 1, at = 0; k <= 4; k++)
        for (int j = 0; j <= k; j++, at++)
            e[k] += exp(log_binomial(k, j) - k * log(2.0)) * expm1(2.0 * creal(log_psi[at]));
    /* q[k] = E[W^k] - 1 for W = Z / E[Z] = Y / E[Y] */
    double log_z1 = log1p(e[1]), q[5];
    for (int k = 2; k <= 4; k++)
        q[k] = (e[k] - expm1(k * log_z1)) / exp(k * log_z1);
    double log_mean = -offset + log_z1;
    double linear4 = (q[4] - 4.0 * q[3] + 6.0 * q[2]) + log1p_minus_x(q[4]) -
                     4.0 * log1p_minus_x(q[3]) + 6.0 * log1p_minus_x(q[2]);
    out->mean = exp(log_mean);
    variance_from_log_moment(log_mean, log1p(q[2]), &out->variance, &out->log10_variance);
    out->log_kurtosis =
        log_kurtosis_from_log_moments(log1p(q[2]), log1p(q[3]), log1p(q[4]), linear4);
}

/* Z = Y e^C = Re(F1 conj(F2)) with F = exp(-a xi), a = (1 - i) / 2, for the combs'
 * X = C + xi: with F = E[F] (1 + eps), W = Y / E[Y] = Re((1 + eps1)(1 + conj(eps2))), so
 * w = W - 1 has E[w] = 0 and Re(w)^k = 2^-k sum_j C(k, j) u^(k-j) conj(u)^j for
 * u = (1 + eps1)(1 + conj(eps2)) - 1: its moments are those of a product of independent
 * factors with the central moments of eps and of conj(eps), with nothing that cancels. */
static void jackknife_reference(const struct estimator_context *ctx, const double *params,
                                unsigned sampling, struct estimator_reference *out)
{
    (void)sampling;
    int steps = (int)params[0];
    double offset;
    double complex log_m;
    struct complex_moments eps, conj_eps, u;
    if (!stratified_product_moments(ctx->profile, steps, 0.5 - 0.5 * I, &offset, &log_m, &eps)) {
        jackknife_reference_in_logs(ctx, steps, out);
        return;
    }
    for (int p = 0; p <= 4; p++)
        for (int q = 0; p + q <= 4; q++)
            conj_eps.m[p][q] = eps.m[q][p]; /* E[conj(eps)^p eps^q] */
    complex_moments_of_product(&eps, &conj_eps, &u);
    double central[5] = {1.0, 0.0, 0.0, 0.0, 0.0};
    for (int k = 2; k <= 4; k++)
        for (int j = 0; j <= k; j++)
            central[k] += exp(log_binomial(k, j) - k * log(2.0)) * creal(u.m[k - j][j]);
    double log_mean = -offset + 2.0 * creal(log_m);
    out->mean = exp(log_mean);
    variance_from_log_moment(log_mean, log1p(central[2]), &out->variance, &out->log10_variance);
    out->log_kurtosis =
        central[2] > 0.0 ? log(fmax(central[4], 0.0)) - 2.0 * log(central[2]) : -INFINITY;
}

static const struct estimator tl_jackknife_estimator = {
    .name = "jackknife",
    .summary = "jackknife transmittance: cos(|X1 - X2| / 2) exp(-(X1 + X2) / 2) from two "
               "stratified ray-marching estimates of N lookups each; nearly unbiased",
    .citation = "Peters 2025, Jackknife transmittance and MIS weight estimation",
    .short_label = "JK",
    .colour = "#17becf",
    .marker = "*",
    .closed_forms = "mean (nearly unbiased), moments 2-4, cost",
    .unbiased = 0,
    .segments = 1,
    .param_count = 1,
    .params = {{"steps", "lookups per estimate (2 N per sample)", "N", 1, 1.0, 500000.0, 0, 1.0,
                32.0, 0}},
    .x_param = 0,
    .y_param = -1,
    .samplings = 1u << TL_SAMPLING_OWN,
    .default_sampling = TL_SAMPLING_OWN,
    .own_sampling = "stratified",
    .kernel_params = jackknife_kernel_params,
    .expected_points = jackknife_expected_points,
    .segment_steps = jackknife_segment_steps,
    .points_quantile = jackknife_expected_points,
    .cost_variance = fixed_cost_variance,
    .log_weight_bound = jackknife_log_weight_bound,
    .rounding_gain = comb_rounding_gain,
    .reference = jackknife_reference,
};
#endif

#endif
