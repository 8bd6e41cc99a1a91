#include "core/estimator_kit.h"

#include "core/fail.h"

#include <stdlib.h>
#include <string.h>

/* On segments: the range of mu' = D (mu - mu_c,i) / rate_i over the segments of positive
 * rate, D the walk's depth. */
static struct kernel_view segments_view(const struct profile *p, unsigned walk)
{
    struct kernel_view v = {segment_walk_depth(p, walk), 0.0, INFINITY, -INFINITY};
    for (int i = 0; i < p->segment_count; i++) {
        double rate = segment_walk_rate(p, i, walk), lo, hi;
        if (!(rate > 0.0))
            continue; /* no point lies where the majorant is 0 */
        segment_mu_range(p, i, &lo, &hi);
        v.mu_lo = fmin(v.mu_lo, v.mubar * (lo - p->segment_control[i]) / rate);
        v.mu_hi = fmax(v.mu_hi, v.mubar * (hi - p->segment_control[i]) / rate);
    }
    if (v.mu_lo > v.mu_hi) /* no majorant anywhere: no point either */
        v.mu_lo = v.mu_hi = 0.0;
    return v;
}

struct kernel_view kernel_view_of(const struct estimator_context *ctx, double mubar, double mu_c)
{
    const struct profile *p = ctx->profile;
    if (!p->segment_count)
        return (struct kernel_view){mubar, mu_c, p->mu_min, p->mu_max};
    return segments_view(p, TL_WALK_MAJORANT);
}

struct kernel_view kernel_view_walking(const struct estimator_context *ctx, unsigned walk)
{
    const struct profile *p = ctx->profile;
    if (!p->segment_count)
        return (struct kernel_view){0.0, 0.0, p->mu_min, p->mu_max};
    return segments_view(p, walk);
}

double minus_mu_c(const double *params)
{
    return -params[1];
}

double stopping_walk_cost_variance(const struct estimator_context *ctx, const double *params,
                                   unsigned sampling)
{
    (void)ctx, (void)sampling;
    return params[0] + params[0] * params[0];
}

double stopping_walk_cost(const struct profile *p, double mubar, mu_function absorption,
                          const void *data, const double *breaks, int break_count)
{
    struct profile_grid grid;
    profile_grid_split(p, breaks, break_count, &grid);
    double *rate = malloc((size_t)grid.node_count * 2 * sizeof *rate);
    if (!rate)
        tl_runtime_error("out of memory for the closed forms");
    double *running = rate + grid.node_count;
    for (int k = 0; k < grid.node_count; k++)
        rate[k] = absorption(p->scale * grid.g[k], data);
    profile_grid_running_integral(&grid, rate, running);
    double cost = 0.0;
    for (int k = 0; k < grid.node_count; k++)
        cost += grid.weight[k] * mubar * exp(-running[k]);
    free(rate);
    profile_grid_free(&grid);
    return cost;
}

double fixed_cost_variance(const struct estimator_context *ctx, const double *params,
                           unsigned sampling)
{
    (void)ctx, (void)params, (void)sampling;
    return 0.0;
}

double residual_rounding_gain(const struct estimator_context *ctx, const double *params)
{
    const struct profile *p = ctx->profile;
    double gain = 0.0;
    for (int i = 0; i < p->segment_count; i++)
        if (p->segment_rate[i] > 0.0) /* no collisions where the majorant is 0 */
            gain = fmax(gain, (p->mu_max + fabs(p->segment_control[i])) / p->segment_rate[i]);
    return 1.0 + (p->segment_count ? gain : (p->mu_max + fabs(params[1])) / params[0]);
}

double comb_rounding_gain(const struct estimator_context *ctx, const double *params)
{
    (void)params;
    return 1.0 + ctx->profile->depth;
}

double poisson_quantile(double mean)
{
    const double target = 5.421010862427522e-20; /* 2^-64 */
    if (mean > 1e5) /* Chernoff: P(K >= mean + t) <= exp(-t^2 / (2 (mean + t / 3))) */
        return ceil(mean + 9.42 * sqrt(mean) + 30.0);
    /* The least k with P(K > k) < 2^-64: walk up from the mode, summing the tail the pmf's
     * ratio bounds (a geometric series once mean / k < 1). */
    if (!(mean > 0.0)) /* no points; NaN, which no walk ends on */
        return mean == 0.0 ? 0.0 : NAN;
    int k = (int)mean;
    double log_pmf = -mean + k * log(mean) - lgamma(k + 1.0);
    /* The walk ends within a few thousand steps for any mean up to 1e5; the cap guards it. */
    for (int steps = 0; steps < 100000; steps++, k++) {
        double ratio = mean / (k + 1.0); /* pmf(k + 1) / pmf(k) */
        double tail = ratio < 1.0 ? exp(log_pmf) * ratio / (1.0 - ratio) : INFINITY;
        if (tail < target)
            return k;
        log_pmf += log(ratio);
    }
    return ceil(mean + 9.42 * sqrt(mean) + 30.0);
}

double process_points_quantile(const struct estimator_context *ctx, const double *params,
                               unsigned sampling)
{
    (void)ctx, (void)sampling;
    return poisson_quantile(params[0]);
}

static double bounding_mubar(const struct profile *p, double mu_c)
{
    return fmax(p->mu_max - mu_c, mu_c - p->mu_min);
}

unsigned residual_flags(const struct estimator_context *ctx, const double *params)
{
    const struct profile *p = ctx->profile;
    if (p->segment_count) { /* every segment's own */
        unsigned flags = FLAG_BOUNDING | FLAG_NONNEGATIVE;
        for (int i = 0; i < p->segment_count; i++) {
            double lo, hi, rate = p->segment_rate[i], c = p->segment_control[i];
            segment_mu_range(p, i, &lo, &hi);
            if (!(rate >= fmax(hi - c, c - lo)))
                flags &= ~FLAG_BOUNDING;
            if (!(rate >= hi - c))
                flags &= ~FLAG_NONNEGATIVE;
        }
        return flags;
    }
    double mubar = params[0], mu_c = params[1];
    return (mubar >= bounding_mubar(p, mu_c) ? FLAG_BOUNDING : 0u) |
           (mubar >= p->mu_max - mu_c ? FLAG_NONNEGATIVE : 0u);
}

int residual_overlays(const struct estimator_context *ctx, const double axes[4],
                      struct overlay out[ESTIMATOR_MAX_OVERLAYS])
{
    const struct profile *p = ctx->profile;
    double y_lo = axes[2], y_hi = axes[3], vertex = 0.5 * (p->mu_min + p->mu_max);
    struct overlay *bounding = &out[0];
    memset(out, 0, 3 * sizeof *out);
    bounding->name = "bounding";
    bounding->style = OVERLAY_BOUNDING;
    double ys[3] = {y_lo, vertex, y_hi};
    for (int i = 0; i < 3; i++) {
        if (i == 1 && !(vertex > y_lo && vertex < y_hi))
            continue;
        int n = bounding->point_count++;
        bounding->x[n] = bounding_mubar(p, ys[i]);
        bounding->y[n] = ys[i];
    }
    struct overlay *nonnegative = &out[1];
    nonnegative->name = "nonnegative";
    nonnegative->style = OVERLAY_NONNEGATIVE;
    nonnegative->point_count = 2;
    nonnegative->x[0] = p->mu_max - y_lo;
    nonnegative->y[0] = y_lo;
    nonnegative->x[1] = p->mu_max - y_hi;
    nonnegative->y[1] = y_hi;
    struct overlay *control = &out[2];
    control->name = "best_control";
    control->style = OVERLAY_OPTIMUM;
    control->point_count = 2;
    control->x[0] = axes[0];
    control->x[1] = axes[1];
    control->y[0] = control->y[1] = p->depth; /* the mean of mu over the unit segment */
    return 3;
}

int vertical_overlay(const char *name, enum overlay_style style, double at, const double axes[4],
                     struct overlay *out)
{
    memset(out, 0, sizeof *out);
    out->name = name;
    out->style = style;
    out->point_count = 2;
    out->x[0] = out->x[1] = at;
    out->y[0] = axes[2];
    out->y[1] = axes[3];
    return 1;
}

/* The nodes and weights of stratum j of M (reused buffers), and with segments the segment
 * the strata have reached and the homogeneous coordinate y at its start. */
struct stratum_nodes {
    double *mu, *weight;
    int count, capacity;
    int segment;
    double segment_start;
};

/* The value moments are taken about: the stratum's mean of mu, so that what is summed is
 * small, or its one value where mu is constant there, so that it is exactly 0. */
static double stratum_centre(const struct stratum_nodes *n, int strata)
{
    double lo = n->mu[0], hi = n->mu[0], mean = 0.0;
    for (int k = 0; k < n->count; k++) {
        lo = fmin(lo, n->mu[k]);
        hi = fmax(hi, n->mu[k]);
        mean += strata * n->weight[k] * n->mu[k];
    }
    return lo == hi ? lo : fmin(fmax(mean, lo), hi);
}

/* Appends the nodes of [a, b] on the ray, each mu and weight mapped as mu * mu_scale +
 * mu_shift and weight * weight_scale. */
static void append_range_nodes(const struct profile *p, double a, double b, double mu_scale,
                               double mu_shift, double weight_scale, struct stratum_nodes *n)
{
    int count = profile_range_nodes(p, a, b, NULL, NULL, 0);
    if (n->count + count > n->capacity) {
        n->capacity = 2 * (n->count + count);
        n->mu = realloc(n->mu, (size_t)n->capacity * sizeof *n->mu);
        n->weight = realloc(n->weight, (size_t)n->capacity * sizeof *n->weight);
        if (!n->mu || !n->weight)
            tl_runtime_error("out of memory for a closed form");
    }
    profile_range_nodes(p, a, b, n->mu + n->count, n->weight + n->count, count);
    for (int k = n->count; k < n->count + count; k++) {
        n->mu[k] = n->mu[k] * mu_scale + mu_shift;
        n->weight[k] *= weight_scale;
    }
    n->count += count;
}

/* With segments the strata are those of the homogeneous problem (kernels/tl_process.h): of
 * y, the majorant's depth over Lambda, where mu' = Lambda (mu - mu_c,i) / mubar_i and dy =
 * mubar_i / Lambda dz. Stratum j is cut into its segments' pieces; j comes in order. */
static void segment_stratum_nodes(const struct profile *p, double a, double b,
                                  struct stratum_nodes *n)
{
    double total = segment_rate_depth(p);
    for (; n->segment < p->segment_count; n->segment++) {
        int i = n->segment;
        double rate = p->segment_rate[i], z0 = p->segment_z[i], z1 = p->segment_z[i + 1];
        double end = n->segment_start + rate * (z1 - z0) / total, lo = fmax(a, n->segment_start);
        double hi = fmin(b, end);
        if (rate > 0.0 && hi > lo) /* none where the majorant is 0 */
            append_range_nodes(p, z0 + (lo - n->segment_start) * total / rate,
                               fmin(z1, z0 + (hi - n->segment_start) * total / rate), total / rate,
                               -total * p->segment_control[i] / rate, rate / total, n);
        if (end > b)
            return; /* the next stratum starts in this segment */
        n->segment_start = end;
    }
}

static void stratum_nodes(const struct profile *p, int j, int strata, struct stratum_nodes *n)
{
    double a = (double)j / strata, b = (double)(j + 1) / strata;
    n->count = 0;
    if (p->segment_count) {
        segment_stratum_nodes(p, a, b, n);
        return;
    }
    int count = profile_range_nodes(p, a, b, NULL, NULL, 0);
    if (count > n->capacity) {
        n->capacity = count;
        n->mu = realloc(n->mu, (size_t)count * sizeof *n->mu);
        n->weight = realloc(n->weight, (size_t)count * sizeof *n->weight);
        if (!n->mu || !n->weight)
            tl_runtime_error("out of memory for a closed form");
    }
    n->count = profile_range_nodes(p, a, b, n->mu, n->weight, count);
}

void stratified_moments(const struct profile *p, int strata, double *log_mean, double a[3],
                        double *linear4)
{
    struct stratum_nodes n = {0};
    *log_mean = a[0] = a[1] = a[2] = *linear4 = 0.0;
    for (int j = 0; j < strata; j++) {
        stratum_nodes(p, j, strata, &n);
        /* Y_j = exp(-c / M) (1 + e), e = expm1(-(mu - c) / M): the mean of e, then the
         * central moments of w = Y_j / E[Y_j] - 1 = (e - mean) / (1 + mean). */
        double c = stratum_centre(&n, strata), mean_e = 0.0;
        for (int k = 0; k < n.count; k++)
            mean_e += strata * n.weight[k] * expm1(-(n.mu[k] - c) / strata);
        double c2 = 0.0, c3 = 0.0, c4 = 0.0;
        for (int k = 0; k < n.count; k++) {
            double w = (expm1(-(n.mu[k] - c) / strata) - mean_e) / (1.0 + mean_e);
            double ww = strata * n.weight[k] * w * w;
            c2 += ww;
            c3 += ww * w;
            c4 += ww * w * w;
        }
        /* E[(1 + w)^k] - 1 for k = 2, 3, 4 */
        double p2 = c2, p3 = 3.0 * c2 + c3, p4 = 6.0 * c2 + 4.0 * c3 + c4;
        *log_mean += -c / strata + log1p(mean_e);
        a[0] += log1p(p2);
        a[1] += log1p(p3);
        a[2] += log1p(p4);
        /* log1p(p4) - 4 log1p(p3) + 6 log1p(p2), whose first-order part is c4 */
        *linear4 += c4 + log1p_minus_x(p4) - 4.0 * log1p_minus_x(p3) + 6.0 * log1p_minus_x(p2);
    }
    free(n.mu);
    free(n.weight);
}

/* e^z - 1 and log(1 + z) for complex z, without cancellation for small z. */
static double complex complex_expm1(double complex z)
{
    double x = creal(z), y = cimag(z), half_sin = sin(0.5 * y);
    return expm1(x) * cos(y) - 2.0 * half_sin * half_sin + I * exp(x) * sin(y);
}

/* e^z - 1 - z, by its series where |z| is small. */
static double complex complex_expm1_minus_z(double complex z)
{
    if (cabs(z) >= 0.5)
        return complex_expm1(z) - z;
    double complex term = 0.5 * z * z, sum = 0.0;
    for (int k = 3; k <= 24; k++) {
        sum += term;
        term *= z / k;
    }
    return sum;
}

static double complex complex_log1p(double complex z)
{
    double x = creal(z), y = cimag(z);
    return 0.5 * log1p(2.0 * x + x * x + y * y) + I * atan2(y, 1.0 + x);
}

void stratified_centered_transform(const struct profile *p, int strata, const double complex *s,
                                   int count, double complex *log_psi, double *offset)
{
    struct stratum_nodes n = {0};
    for (int c = 0; c < count; c++)
        log_psi[c] = 0.0;
    *offset = 0.0;
    for (int j = 0; j < strata; j++) {
        stratum_nodes(p, j, strata, &n);
        double centre = stratum_centre(&n, strata), mean_deviation = 0.0;
        *offset += centre / strata;
        for (int k = 0; k < n.count; k++)
            mean_deviation += strata * n.weight[k] * (n.mu[k] - centre);
        /* E[e^z - 1] = E[z] + E[e^z - 1 - z], z = -s (mu - c) / M: E[z] is (nearly) 0 and the
         * rest shares the phase of s^2, so nothing cancels. */
        for (int c = 0; c < count; c++) {
            double complex sum = -s[c] * mean_deviation / strata;
            for (int k = 0; k < n.count; k++)
                sum += strata * n.weight[k] *
                       complex_expm1_minus_z(-s[c] * (n.mu[k] - centre) / strata);
            log_psi[c] += complex_log1p(sum);
        }
    }
    free(n.mu);
    free(n.weight);
}

int stratified_product_moments(const struct profile *p, int strata, double complex s,
                               double *offset, double complex *log_mean,
                               struct complex_moments *out)
{
    struct stratum_nodes n = {0};
    struct complex_moments product = {{{1.0}}};
    *offset = 0.0;
    *log_mean = 0.0;
    int finite = 1;
    for (int j = 0; j < strata && finite; j++) {
        stratum_nodes(p, j, strata, &n);
        double centre = stratum_centre(&n, strata);
        *offset += centre / strata;
        /* f = exp(-s eta) = 1 + e, eta = (mu - c) / M: E[f] = 1 + mean_e, and f / E[f] - 1 =
         * (e - mean_e) / (1 + mean_e), formed without cancellation. */
        double complex mean_e = 0.0;
        for (int k = 0; k < n.count; k++)
            mean_e += strata * n.weight[k] * complex_expm1(-s * (n.mu[k] - centre) / strata);
        struct complex_moments stratum = {{{0}}};
        for (int k = 0; k < n.count; k++) {
            double complex e =
                (complex_expm1(-s * (n.mu[k] - centre) / strata) - mean_e) / (1.0 + mean_e);
            double complex power_e = strata * n.weight[k];
            for (int a = 0; a <= 4; a++, power_e *= e) {
                double complex term = power_e;
                for (int b = 0; a + b <= 4; b++, term *= conj(e))
                    stratum.m[a][b] += term;
            }
        }
        stratum.m[0][0] = 1.0;
        stratum.m[1][0] = stratum.m[0][1] = 0.0; /* the mean, 0 up to rounding */
        *log_mean += complex_log1p(mean_e);
        complex_moments_of_product(&product, &stratum, &product);
        for (int a = 0; a <= 4; a++)
            for (int b = 0; a + b <= 4; b++)
                finite &= isfinite(creal(product.m[a][b])) && isfinite(cimag(product.m[a][b]));
    }
    free(n.mu);
    free(n.weight);
    *out = product;
    return finite;
}

double log_binomial(int n, int k)
{
    return lgamma(n + 1.0) - lgamma(k + 1.0) - lgamma(n - k + 1.0);
}
