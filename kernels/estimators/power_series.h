/* The power-series estimator of Georgiev et al. 2019 about a control: with lambda = mubar,
 *   T = exp(-mu_c - lambda) sum_n (int (lambda + mu_c - mu))^n / n!,
 * term n estimated by the running product prod_{i<=n} (lambda + mu_c - mu(x_i)) / i at
 * independent uniform points x_i (term n reuses the points of term n - 1).
 *
 * Order sampling "cmf" (the authors' pseries-cmf): terms 0..D always, D the least n with
 * CMF(n - 1) >= threshold for the Poisson(lambda) CMF (0.99 by default, as in their
 * testbed); term j > D is kept with probability min(1, lambda / j) given term j - 1, and
 * divided by it. Sampling "poisson" draws the order K ~ Poisson(lambda) and scores term K
 * over its probability: that is residual ratio tracking, weight prod (lambda + mu_c - mu) /
 * lambda, exactly.
 * Kernel parameters: lambda, mu_c, D, exp(-lambda) (cmf) or lambda, mu_c, 1 / lambda. */
#ifndef TL_ESTIMATOR_POWER_SERIES_H
#define TL_ESTIMATOR_POWER_SERIES_H

#define TL_power_series_POINTS TL_POINTS_EITHER
#define TL_power_series_DECISIONS(sampling)                                                        \
    ((sampling) != TL_SAMPLING_POISSON ? TL_DECISIONS_EVERY_POINT : TL_DECISIONS_NONE)
#define TL_power_series_SEGMENT_WALK TL_WALK_MAJORANT

typedef struct {
    tl_u32 poisson;                                /* the order is Poisson: RRT's product */
    tl_real lambda, mu_c, fixed_terms, first_term; /* poisson: fixed_terms holds 1 / lambda */
} tl_power_series_params;

typedef struct {
    tl_vreal term, sum, index, keep; /* index: of the next term; keep: its probability */
} tl_power_series_state;

TL_FUNC void tl_power_series_prepare(tl_power_series_params *p, const TL_GLOBAL tl_config *c,
                                     tl_u32 sampling)
{
    p->poisson = sampling == TL_SAMPLING_POISSON;
    p->lambda = c->param[0];
    p->mu_c = c->param[1];
    p->fixed_terms = c->param[2];
    p->first_term = c->param[3];
}

TL_FUNC tl_real tl_power_series_step_scale(const tl_power_series_params *p)
{
    return p->fixed_terms /* 1 / lambda */;
}

TL_FUNC void tl_power_series_start(tl_power_series_state *s, tl_vmask lanes,
                                   const tl_power_series_params *p)
{
    tl_real first = p->poisson ? (tl_real)1 : p->first_term;
    s->term = lanes ? (tl_vreal)first : s->term;
    s->sum = lanes ? (tl_vreal)first : s->sum;
    s->index = lanes ? (tl_real)1 : s->index;
    s->keep = lanes ? (tl_real)1 : s->keep;
}

/* cmf: whether term `index` is computed, decided before its lookup. */
TL_FUNC tl_vmask tl_power_series_next(tl_power_series_state *s, tl_vmask lanes, tl_vreal u,
                                      tl_vreal decision, tl_vreal *x,
                                      const tl_power_series_params *p)
{
    tl_vmask fixed = TL_MASK(s->index <= p->fixed_terms);
    tl_vreal keep = fixed ? (tl_vreal)(tl_real)1 : TL_FMIN((tl_real)1, p->lambda / s->index);
    s->keep = lanes ? keep : s->keep;
    *x = u;
    return lanes & (fixed | TL_MASK(decision <= keep));
}

TL_FUNC tl_vmask tl_power_series_collide(tl_power_series_state *s, tl_vmask at, tl_vreal x,
                                         tl_vreal mu, tl_vreal decision,
                                         const tl_power_series_params *p)
{
    (void)x, (void)decision;
    if (p->poisson) {
        tl_vreal factor = (p->lambda + p->mu_c - mu) * p->fixed_terms;
        s->term = at ? s->term * factor : s->term;
        return at;
    }
    tl_vreal term = s->term * (p->lambda + p->mu_c - mu) / (s->index * s->keep);
    s->term = at ? term : s->term;
    s->sum = at ? s->sum + term : s->sum;
    s->index = at ? s->index + (tl_real)1 : s->index;
    return at;
}

TL_FUNC tl_vreal tl_power_series_finish(const tl_power_series_state *s, tl_vmask lanes,
                                        const tl_power_series_params *p)
{
    (void)lanes;
    return p->poisson ? s->term : s->sum;
}

#ifdef TL_HOST_ONLY
#include "core/estimator_kit.h"
#include "rrt.h" /* rrt_reference: the closed forms of Poisson orders, whatever the list's order */

/* D: the least n with CMF(n - 1) >= threshold for Poisson(lambda), CMF(-1) = 0. */
static int power_series_fixed_terms(double lambda, double threshold)
{
    double log_p = -lambda, cmf = 0.0; /* log pmf of k, CMF(k - 1) */
    int n = 0;
    while (cmf < threshold && n < 100000000) {
        cmf += exp(log_p);
        n++;
        log_p += log(lambda) - log((double)n);
    }
    return n;
}

static double power_series_threshold(const double *params)
{
    return params[2];
}

/* With majorant segments the kernel runs the homogeneous problem (core/estimator_kit.h):
 * lambda is the majorant's depth Lambda and the uniform points lie in its coordinate, so
 * that a factor is Lambda - mu' = Lambda (1 - (mu - mu_c,i) / mubar_i), the integrand over
 * the density mubar_i / Lambda of a point at the segments' rates. */
static void power_series_kernel_params(const struct estimator_context *ctx, const double *params,
                                       unsigned sampling, double out[ESTIMATOR_MAX_PARAMS])
{
    double lambda = params[0];
    out[0] = lambda;
    out[1] = kernel_view_of(ctx, lambda, params[1]).mu_c;
    if (sampling == TL_SAMPLING_POISSON) {
        out[2] = 1.0 / lambda;
        out[3] = 0.0;
    } else {
        out[2] = power_series_fixed_terms(lambda, power_series_threshold(params));
        out[3] = exp(-lambda);
    }
}

/* D + sum_{j > D} prod_{k = D+1..j} min(1, lambda / k). */
static double power_series_expected_points(const struct estimator_context *ctx,
                                           const double *params, unsigned sampling)
{
    (void)ctx;
    double lambda = params[0];
    if (sampling == TL_SAMPLING_POISSON)
        return lambda;
    int fixed = power_series_fixed_terms(lambda, power_series_threshold(params));
    double total = fixed, keep = 1.0;
    for (int j = fixed + 1; keep > 1e-18 * total && j < fixed + 100000000; j++) {
        keep *= fmin(1.0, lambda / j);
        total += keep;
    }
    return total;
}

/* cmf: D + J lookups, J the kept terms past D, P(J >= j) = prod_{k = D+1..D+j} min(1,
 * lambda / k): Var[J] = sum_j (2j - 1) P(J >= j) - E[J]^2. Poisson orders: lambda. */
static double power_series_cost_variance(const struct estimator_context *ctx, const double *params,
                                         unsigned sampling)
{
    (void)ctx;
    double lambda = params[0];
    if (sampling == TL_SAMPLING_POISSON)
        return lambda;
    int fixed = power_series_fixed_terms(lambda, power_series_threshold(params));
    double keep = 1.0, mean = 0.0, square = 0.0;
    for (int j = 1; j < 100000000; j++) {
        keep *= fmin(1.0, lambda / (fixed + j));
        mean += keep;
        square += (2.0 * j - 1.0) * keep;
        if (keep < 1e-18 * (mean + 1.0))
            break;
    }
    return square - mean * mean;
}

/* Poisson orders walk as RRT's Poisson points do; cmf's uniform points each walk on from the
 * one before where they lie beyond it (core/segments.h). */
static struct segment_steps power_series_segment_steps(const struct estimator_context *ctx,
                                                       const double *params, unsigned sampling)
{
    return sampling == TL_SAMPLING_POISSON
               ? segment_steps_uniform(ctx->profile)
               : segment_steps_own_uniform(ctx->profile,
                                           power_series_expected_points(ctx, params, sampling));
}

static double power_series_points_quantile(const struct estimator_context *ctx,
                                           const double *params, unsigned sampling)
{
    return poisson_quantile(sampling == TL_SAMPLING_POISSON
                                ? params[0]
                                : power_series_expected_points(ctx, params, sampling));
}

/* Term j is at most exp(-lambda) G^j / j! while fixed and gains G / lambda per kept term
 * after, G the largest |lambda + mu_c - mu| over the mu the kernel sees; the sum of K + 1
 * such terms. */
static double power_series_log_weight_bound(const struct estimator_context *ctx,
                                            const double *params, double points)
{
    double lambda = params[0];
    struct kernel_view v = kernel_view_of(ctx, lambda, params[1]);
    double g = fmax(fabs(lambda + v.mu_c - v.mu_lo), fabs(lambda + v.mu_c - v.mu_hi));
    int fixed = power_series_fixed_terms(lambda, power_series_threshold(params));
    double log_term = -lambda, largest = -lambda;
    for (int j = 1; j <= (int)points; j++) {
        log_term += j <= fixed ? log(g) - log((double)j) : log(g) - fmin(log(lambda), log(j));
        largest = fmax(largest, log_term);
    }
    return fmax(largest, 0.0) + log(points + 1.0);
}

/* C2 = int (g - G1)^2 of g = lambda + mu_c - mu at a uniform point: the central second
 * moment of mu, or with segments that of the homogeneous problem's mu' = Lambda (mu -
 * mu_c,i) / mubar_i over y, sum_i (Lambda / mubar_i) int_i (mu - mu_c,i - D mubar_i /
 * Lambda)^2 with D = int mu' = tau - sum_i mu_c,i |i| (lambda is Lambda there). */
static double power_series_spread(const struct profile *p, double lambda, double mu_c)
{
    if (!p->segment_count)
        return p->central[2];
    double mean = p->depth - mu_c, c2 = 0.0;
    for (int i = 0; i < p->segment_count; i++) {
        double rate = p->segment_rate[i];
        if (rate > 0.0) /* no point lies where the majorant is 0 */
            c2 += lambda / rate *
                  segment_moment(p, i, p->segment_control[i] + mean * rate / lambda, 2);
    }
    return c2;
}

/* M_m = E[1 + Y_{m+1} (1 + Y_{m+2} (...))] = sum_k G1^k m! / (m + k)! = 1F1(1; m + 1; G1), the
 * expected tail of the sum after term m relative to that term, summed in positive terms:
 * directly for G1 >= 0, by Kummer's transformation e^G1 sum_k m / (m + k) |G1|^k / k! below. */
static double power_series_tail_mean(int m, double g1, long *steps)
{
    if (m == 0)
        return exp(g1);
    double x = fabs(g1), term = 1.0, sum = 0.0;
    for (int k = 0; k < 100000000; k++) {
        double addend = g1 >= 0.0 ? term : term * m / (m + k);
        sum += addend;
        *steps += 1;
        if (k > x && addend <= 1e-17 * sum)
            break;
        term *= g1 >= 0.0 ? x / (m + k + 1) : x / (k + 1);
    }
    return g1 >= 0.0 ? sum : exp(g1) * sum;
}

/* cmf: term n is t_n = t_{n-1} Y_n with independent factors Y_n = g(x_n) / (n k_n) kept with
 * probability k_n (1 up to D), g = lambda + mu_c - mu, so E[Y_n] = G1 / n, E[Y_n^2] =
 * G2 / (n^2 k_n) with G1 = int g, G2 = int g^2 = G1^2 + C2 (C2 the central second moment of
 * mu). The sum S = t_0 (1 + Y_1 (1 + Y_2 (...))) has
 *   Var[S] / t_0^2 = sum_m prod_{i <= m} E[Y_i^2] Var[Y_{m+1}] M_{m+1}^2,
 *   Var[Y_n] = (C2 + (1 - k_n) G1^2) / (n^2 k_n),
 * positive terms (no cancellation), and E[S] = t_0 e^G1, so W = S / E[S] has
 * E[W^2] = 1 + that sum e^(-2 G1). Summed in logs until past the terms' peak (near
 * n = G2 / lambda, where the kept terms stop growing). */
static double power_series_cmf_log_moment2(const struct profile *p, double lambda, double mu_c,
                                           int fixed, long *steps)
{
    double g1 = lambda + mu_c - p->depth, c2 = power_series_spread(p, lambda, mu_c);
    double g2 = g1 * g1 + c2;
    if (!(g2 > 0.0))
        return 0.0;
    double log_product = 0.0, log_sum = -INFINITY, largest = -INFINITY;
    for (int n = 1; n < 100000000; n++) {
        double keep = n <= fixed ? 1.0 : fmin(1.0, lambda / n);
        double var_y = (c2 + (1.0 - keep) * g1 * g1) / ((double)n * n * keep);
        *steps += 1;
        double tail = power_series_tail_mean(n, g1, steps);
        double log_term = log_product + log(var_y) + 2.0 * log(fabs(tail));
        if (var_y > 0.0) {
            double hi = fmax(log_sum, log_term), lo = fmin(log_sum, log_term);
            log_sum = hi + log1p(exp(lo - hi));
            largest = fmax(largest, log_term);
        }
        double log_ratio = log(g2) - 2.0 * log((double)n) - log(keep);
        log_product += log_ratio;
        if (n > fixed && log_ratio < -0.7 && log_product < largest - 45.0)
            break;
    }
    double log_relative = log_sum - 2.0 * g1; /* Var[W] */
    return log_relative > 0.0 ? log_relative + log1p(exp(-log_relative)) : log1p(exp(log_relative));
}

/* The steps of power_series_cmf_log_moment2, from above: its terms run past their peak, near
 * n = sqrt(2 G2) while every order is kept (n <= lambda) and n = 2 G2 / lambda after, and
 * each term's tail mean sums about |G1| + 10 sqrt|G1| + 60 terms; the fixed orders D, below
 * lambda + 10 sqrt(lambda) + 10, take a step each. At mubar 1e-9 that is 4e9 terms. */
static double power_series_closed_form_work(const struct estimator_context *ctx,
                                            const double *params, unsigned sampling)
{
    if (sampling == TL_SAMPLING_POISSON)
        return 0.0;
    double lambda = params[0], mu_c = params[1];
    double g1 = lambda + mu_c - ctx->profile->depth;
    double g2 = g1 * g1 + power_series_spread(ctx->profile, lambda, mu_c);
    double fixed = lambda + 10.0 * sqrt(lambda) + 10.0;
    double peak = sqrt(2.0 * g2) <= lambda ? sqrt(2.0 * g2) : 2.0 * g2 / lambda;
    double terms = fmax(fixed, peak) + 100.0;
    return terms * (fabs(g1) + 10.0 * sqrt(fabs(g1)) + 60.0) + fixed;
}

/* The Poisson order is RRT in distribution (its closed forms); cmf has the mean, the second
 * moment and the cost. */
static void power_series_reference(const struct estimator_context *ctx, const double *params,
                                   unsigned sampling, struct estimator_reference *out)
{
    if (sampling == TL_SAMPLING_POISSON) {
        rrt_reference(ctx, params, TL_SAMPLING_POISSON, out);
        return;
    }
    double lambda = params[0], mu_c = params[1];
    int fixed = power_series_fixed_terms(lambda, power_series_threshold(params));
    long steps = 0; /* tests/test_planning_bounds.c counts them */
    double a2 = power_series_cmf_log_moment2(ctx->profile, lambda, mu_c, fixed, &steps);
    out->mean = ctx->transmittance;
    variance_from_log_moment(-ctx->profile->depth, a2, &out->variance, &out->log10_variance);
}

static const struct estimator tl_power_series_estimator = {
    .name = "power-series",
    .summary = "power series of exp(-int (mu - mu_c)) about mubar, terms at uniform points, "
               "orders by the Poisson CMF and Russian roulette (pseries-cmf)",
    .citation = "Georgiev, Misso, Hachisuka, Nowrouzezahrai, Krivanek, Jarosz 2019, Integral "
                "formulations of volumetric transmittance (ACM TOG 38(6))",
    .short_label = "PS",
    .colour = "#d62728",
    .marker = "v",
    .closed_forms = "mean, variance, cost (sampling poisson: those of rrt)",
    .unbiased = 1,
    .segments = 1,
    .param_count = 3,
    /* mubar up to 1e7, not MUBAR_PARAM's 1e15: planning walks the orders one by one (the
     * fixed orders D, about mubar of them, and the weight bound over the point cap), so
     * each configuration costs up to about 3 mubar steps, and their loops stop at 1e8. */
    .params = {{"mubar", "free-path-sampling coefficient", "mubar", 0, 0.0, 1e7, 1, 0.0, 1.0, 1},
               MU_C_PARAM,
               {"cmf_threshold", "Poisson CMF below which every order is taken", "theta", 0, 0.0,
                0.999999, 1, 0.99, 0.99, 0}},
    .x_param = 0,
    .y_param = 1,
    .samplings = 1u << TL_SAMPLING_OWN | 1u << TL_SAMPLING_POISSON,
    .default_sampling = TL_SAMPLING_OWN,
    .own_sampling = "cmf",
    .kernel_params = power_series_kernel_params,
    .log_weight_scale = minus_mu_c,
    .expected_points = power_series_expected_points,
    .segment_steps = power_series_segment_steps,
    .points_quantile = power_series_points_quantile,
    .cost_variance = power_series_cost_variance,
    .log_weight_bound = power_series_log_weight_bound,
    .rounding_gain = residual_rounding_gain,
    .reference = power_series_reference,
    .closed_form_work = power_series_closed_form_work,
    .overlays = residual_overlays,
    .flag_set = FLAG_BOUNDING | FLAG_NONNEGATIVE,
    .flags = residual_flags,
};
#endif

#endif
