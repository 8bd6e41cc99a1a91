/* Next-flight (residual) ratio tracking: at the start and at every tentative collision x_k of
 * rate mubar, the ratio-tracking weight so far times the probability exp(-mubar (1 - x_k))
 * of flying to the end without another collision; the sample is their sum, times
 * exp(-mu_c). Unbiased for every mubar > 0; the collisions must come in order.
 * Kernel parameters: mubar, mu_c, 1 / mubar, exp(-mubar). */
#ifndef TL_ESTIMATOR_NEXT_FLIGHT_H
#define TL_ESTIMATOR_NEXT_FLIGHT_H

#define TL_next_flight_POINTS TL_POINTS_PROCESS
#define TL_next_flight_DECISIONS(sampling) TL_DECISIONS_NONE
#define TL_next_flight_SEGMENT_WALK TL_WALK_MAJORANT

typedef struct {
    tl_real mubar, mu_c, step_scale, flight_from_start;
} tl_next_flight_params;

typedef struct {
    tl_vreal weight, sum;
} tl_next_flight_state;

TL_FUNC void tl_next_flight_prepare(tl_next_flight_params *p, const TL_GLOBAL tl_config *c,
                                    tl_u32 sampling)
{
    (void)sampling;
    p->mubar = c->param[0];
    p->mu_c = c->param[1];
    p->step_scale = c->param[2];
    p->flight_from_start = c->param[3];
}

TL_FUNC tl_real tl_next_flight_step_scale(const tl_next_flight_params *p)
{
    return p->step_scale;
}

TL_FUNC void tl_next_flight_start(tl_next_flight_state *s, tl_vmask lanes,
                                  const tl_next_flight_params *p)
{
    s->weight = lanes ? (tl_real)1 : s->weight;
    s->sum = lanes ? (tl_vreal)p->flight_from_start : s->sum;
}

TL_FUNC tl_vmask tl_next_flight_collide(tl_next_flight_state *s, tl_vmask at, tl_vreal x,
                                        tl_vreal mu, tl_vreal decision,
                                        const tl_next_flight_params *p)
{
    (void)decision;
    tl_vreal factor = (tl_real)1 - (mu - p->mu_c) * p->step_scale;
    tl_vreal weight = s->weight * factor;
    s->weight = at ? weight : s->weight;
    s->sum = at ? s->sum + weight * TL_EXP(p->mubar * (x - (tl_real)1)) : s->sum;
    return at;
}

TL_FUNC tl_vreal tl_next_flight_finish(const tl_next_flight_state *s, tl_vmask lanes,
                                       const tl_next_flight_params *p)
{
    (void)lanes, (void)p;
    return s->sum;
}

#ifdef TL_HOST_ONLY
#include "core/estimator_kit.h"

/* With majorant segments the kernel runs the homogeneous problem (core/estimator_kit.h):
 * there exp(-Lambda (1 - y)) is the chance of no collision in the majorant's depth left. */
static void next_flight_kernel_params(const struct estimator_context *ctx, const double *params,
                                      unsigned sampling, double out[ESTIMATOR_MAX_PARAMS])
{
    (void)sampling;
    out[0] = params[0];
    out[1] = kernel_view_of(ctx, params[0], params[1]).mu_c;
    out[2] = 1.0 / params[0];
    out[3] = exp(-params[0]);
}

static double next_flight_expected_points(const struct estimator_context *ctx, const double *params,
                                          unsigned sampling)
{
    (void)ctx, (void)sampling;
    return params[0];
}

/* Every sample walks the whole ray, as RRT's does (core/segments.h). */
static struct segment_steps next_flight_segment_steps(const struct estimator_context *ctx,
                                                      const double *params, unsigned sampling)
{
    (void)params, (void)sampling;
    return segment_steps_through(ctx->profile);
}

/* The sum of at most K + 1 terms, each at most F^K (F the largest |factor| over the mu the
 * kernel sees). */
static double next_flight_log_weight_bound(const struct estimator_context *ctx,
                                           const double *params, double points)
{
    struct kernel_view v = kernel_view_of(ctx, params[0], params[1]);
    double f =
        fmax(fabs(1.0 - (v.mu_lo - v.mu_c) / v.mubar), fabs(1.0 - (v.mu_hi - v.mu_c) / v.mubar));
    return log(points + 1.0) + (f > 1.0 ? points * log(f) : 0.0);
}

/* log(|e^u - e^w|) or log(e^u + e^w) without overflow. */
static double log_difference(double u, double w)
{
    double hi = fmax(u, w), lo = fmin(u, w);
    return hi == -INFINITY ? -INFINITY : hi + log1p(-exp(lo - hi));
}

static double log_sum(double u, double w)
{
    double hi = fmax(u, w), lo = fmin(u, w);
    return hi == -INFINITY ? -INFINITY : hi + log1p(exp(lo - hi));
}

/* What the variance's integrand needs at a node z: the rate and r = mu - mu_c there, the
 * running integrals int_0^z r and int_0^z r^2 / mubar, and the majorant's depth from z to 1. */
struct next_flight_node {
    double mubar, r, r_before, q_before, rest;
};

/* With segments, the running integrals at the start of the segment the nodes have reached. */
struct next_flight_walk {
    int segment;
    double start, r, q, depth, mu, mu2; /* int_0^start r, r^2 / mubar, mubar, mu, mu^2 */
};

static void next_flight_walk_to(const struct profile *p, struct next_flight_walk *w, double z)
{
    while (w->segment + 1 < p->segment_count && z >= p->segment_z[w->segment + 1]) {
        int i = w->segment;
        double rate = p->segment_rate[i], c = p->segment_control[i];
        w->r += segment_moment(p, i, c, 1);
        w->q += rate > 0.0 ? segment_moment(p, i, c, 2) / rate : 0.0;
        w->depth += rate * (p->segment_z[i + 1] - p->segment_z[i]);
        w->mu += segment_moment(p, i, 0.0, 1);
        w->mu2 += segment_moment(p, i, 0.0, 2);
        w->start = p->segment_z[++w->segment];
    }
}

/* Node k of the profile's grid, at the configuration's mubar and mu_c or, with segments,
 * at its segment's (mubar then the majorant's whole depth); the integrals of r and r^2 follow
 * from the grid's running integrals of mu and mu^2. */
static struct next_flight_node next_flight_node(const struct profile *p, int k, double mubar,
                                                double mu_c, struct next_flight_walk *w)
{
    const struct profile_grid *g = profile_grid_of(p);
    double z = g->z[k], s = p->scale, su = p->unit_scale;
    if (!p->segment_count) {
        double r2_before =
            su * su * g->running_g2[k] - 2.0 * mu_c * s * g->running_g[k] + mu_c * mu_c * z;
        return (struct next_flight_node){mubar, s * g->g[k] - mu_c, s * g->running_g[k] - mu_c * z,
                                         r2_before / mubar, mubar * (1.0 - z)};
    }
    next_flight_walk_to(p, w, z);
    double rate = p->segment_rate[w->segment], c = p->segment_control[w->segment];
    double dz = z - w->start, mu_in = s * g->running_g[k] - w->mu;
    double r2_in = su * su * g->running_g2[k] - w->mu2 - 2.0 * c * mu_in + c * c * dz;
    return (struct next_flight_node){rate, s * g->g[k] - c, w->r + mu_in - c * dz,
                                     rate > 0.0 ? w->q + r2_in / rate : 0.0,
                                     mubar - (w->depth + rate * dz)};
}

/* Whether every term of the variance's integrand is a double (below e^600): |int r| <= R and
 * int r^2 / mubar <= max R^2 / mubar, R the largest |r|, per segment with segments. */
static int next_flight_direct(const struct profile *p, double mubar, double mu_c)
{
    if (!p->segment_count) {
        double largest_r = fmax(fabs(p->mu_max - mu_c), fabs(p->mu_min - mu_c));
        return 3.0 * largest_r + largest_r * largest_r / mubar < 600.0;
    }
    double largest_r = 0.0, largest_q = 0.0;
    for (int i = 0; i < p->segment_count; i++) {
        double lo, hi, rate = p->segment_rate[i], c = p->segment_control[i];
        segment_mu_range(p, i, &lo, &hi);
        double r = fmax(fabs(hi - c), fabs(lo - c));
        largest_r = fmax(largest_r, r);
        largest_q = rate > 0.0 ? fmax(largest_q, r * r / rate) : largest_q;
    }
    return 3.0 * largest_r + largest_q < 600.0;
}

/* The variance by renewal at the first collision. For a walk starting fresh at s, with
 * a(s) = exp(-int_s^1 mubar) its next-flight term, r = mu - mu_c, f = 1 - r / mubar and
 * m(s) = exp(-int_s^1 r) its mean, the variance v(s) of its score obeys
 *   v' = beta v - mubar (a - r m / mubar)^2,  v(1) = 0,  beta = mubar (1 - f^2) = 2 r - r^2/mubar,
 * so v(0) = int_0^1 exp(-int_0^t beta) mubar (a - r m / mubar)^2 dt: positive terms, summed in
 * logs where they could overflow (mu_c far from mu). Returns log(v(0) / m(0)^2). The equation
 * is local in s, so with segments mubar and mu_c are those of the segment at t (a segment of
 * majorant 0, where a bounding majorant leaves mu = mu_c = 0, adds nothing). */
static double next_flight_log_relative_variance(const struct profile *p, double mubar, double mu_c)
{
    const struct profile_grid *grid = profile_grid_of(p);
    double total_r = p->depth - mu_c; /* with segments mu_c is the controls' depth */
    int direct = next_flight_direct(p, mubar, mu_c);
    struct next_flight_walk walk = {0};
    double v = 0.0, log_v = -INFINITY;
    for (int k = 0; k < grid->node_count; k++) {
        struct next_flight_node n = next_flight_node(p, k, mubar, mu_c, &walk);
        if (!(n.mubar > 0.0))
            continue;
        double beta_before = 2.0 * n.r_before - n.q_before;
        if (direct) {
            double a = exp(-n.rest), m = exp(-(total_r - n.r_before));
            double term = a - n.r * m / n.mubar;
            v += grid->weight[k] * n.mubar * exp(-beta_before) * term * term;
            continue;
        }
        double log_a = -n.rest;
        double log_rm = log(fabs(n.r)) - (total_r - n.r_before) - log(n.mubar);
        double log_term = n.r > 0.0 ? log_difference(log_a, log_rm) : log_sum(log_a, log_rm);
        log_v = log_sum(log_v, log(grid->weight[k] * n.mubar) - beta_before + 2.0 * log_term);
    }
    return (direct ? log(v) : log_v) + 2.0 * total_r;
}

static void next_flight_reference(const struct estimator_context *ctx, const double *params,
                                  unsigned sampling, struct estimator_reference *out)
{
    (void)sampling;
    const struct profile *p = ctx->profile;
    double log_relative = next_flight_log_relative_variance(p, params[0], params[1]);
    /* A2 = log(E[W^2]) = log(1 + Var / T^2) */
    double a2 =
        log_relative > 0.0 ? log_relative + log1p(exp(-log_relative)) : log1p(exp(log_relative));
    out->mean = ctx->transmittance;
    variance_from_log_moment(-p->depth, a2, &out->variance, &out->log10_variance);
}

static const struct estimator tl_next_flight_estimator = {
    .name = "next-flight",
    .summary = "next-flight residual ratio tracking: the sum over the start and every "
               "collision of the ratio weight times exp(-mubar (1 - x))",
    .citation = "Novak, Selle, Jarosz 2014 (next-flight and residual ratio tracking); Cramer "
                "1978, Application of the fictitious scattering radiation transport model",
    .short_label = "NF",
    .colour = "#2ca02c",
    .marker = "^",
    .closed_forms = "mean, variance, cost",
    .unbiased = 1,
    .segments = 1,
    .param_count = 2,
    .params = {MUBAR_PARAM, MU_C_PARAM},
    .x_param = 0,
    .y_param = 1,
    .samplings = 1u << TL_SAMPLING_TRACKING,
    .default_sampling = TL_SAMPLING_TRACKING,
    .kernel_params = next_flight_kernel_params,
    .log_weight_scale = minus_mu_c,
    .expected_points = next_flight_expected_points,
    .segment_steps = next_flight_segment_steps,
    .points_quantile = process_points_quantile,
    .log_weight_bound = next_flight_log_weight_bound,
    .rounding_gain = residual_rounding_gain,
    .reference = next_flight_reference,
    .overlays = residual_overlays,
    .flag_set = FLAG_BOUNDING | FLAG_NONNEGATIVE,
    .flags = residual_flags,
};
#endif

#endif
