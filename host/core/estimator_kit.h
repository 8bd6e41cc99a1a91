/* What the estimators' host parts share: the common parameters, the residual lines of the
 * (mubar, mu_c) plane, and the closed-form arithmetic. Included by kernels/estimators/NAME.h
 * under TL_HOST_ONLY. */
#ifndef TL_CORE_ESTIMATOR_KIT_H
#define TL_CORE_ESTIMATOR_KIT_H

#include "core/estimator.h"
#include "core/fail.h"
#include "core/profile_grid.h"
#include "core/reference_math.h"
#include "core/segments.h"

#include <complex.h>
#include <math.h>

/* The free-path-sampling coefficient (majorant where it bounds) and the control extinction;
 * both default to 0:mu_max. exp(-mu_c) must be a double. */
#define MUBAR_PARAM                                                                                \
    {                                                                                              \
        "mubar", "free-path-sampling coefficient", "mubar", 0, 0.0, 1e15, 1, 0.0, 1.0, 1           \
    }
#define MU_C_PARAM                                                                                 \
    {                                                                                              \
        "mu_c", "control extinction", "mu_c", 0, -700.0, 700.0, 0, 0.0, 1.0, 1                     \
    }

/* The problem an estimator's kernel runs (kernels/tl_process.h): without segments the
 * profile's mu at the configuration's mubar and mu_c; on a ray with majorant segments the
 * homogeneous problem the driver maps it to, mu' = Lambda (mu - mu_c,i) / mubar_i at rate
 * Lambda, the majorant's depth (parameter 0 of the process estimators there), and control 0,
 * the controls' depth being the host's factor exp(-mu_c). */
struct kernel_view {
    double mubar, mu_c;  /* the rate and the control the kernel runs with */
    double mu_lo, mu_hi; /* the least and the largest mu it sees */
};
struct kernel_view kernel_view_of(const struct estimator_context *ctx, double mubar, double mu_c);
/* The same for an estimator with its own points walking TL_WALK_* (kernels/tl_common.h):
 * without segments mu itself (mubar 0); on them mu' with the walk's rates and depth. */
struct kernel_view kernel_view_walking(const struct estimator_context *ctx, unsigned walk);

/* log_weight_scale of the estimators with a control: the host multiplies by exp(-mu_c),
 * mu_c being parameter 1. */
double minus_mu_c(const double *params);

/* cost_variance of the walks that stop early (delta, weighted delta): at most the N ~
 * Poisson(mubar) tentative collisions of the whole segment, so Var <= E[N^2] = mubar +
 * mubar^2. */
double stopping_walk_cost_variance(const struct estimator_context *ctx, const double *params,
                                   unsigned sampling);

/* The expected lookups of a walk of tentative collisions of rate mubar that is absorbed at
 * rate absorption(mu) (at most mubar): int_0^1 mubar exp(-int_0^x absorption(mu)) dx. The
 * absorption rate may have kinks where mu crosses the break values: the quadrature is split
 * there. */
double stopping_walk_cost(const struct profile *profile, double mubar, mu_function absorption,
                          const void *data, const double *breaks, int break_count);

/* cost_variance of a fixed number of lookups per sample. */
double fixed_cost_variance(const struct estimator_context *ctx, const double *params,
                           unsigned sampling);

/* rounding_gain of the estimators with factors 1 - (mu - mu_c) / mubar (mubar parameter 0,
 * mu_c parameter 1): a rounding of mu or mu_c moves a factor by u (|mu| + |mu_c|) / mubar,
 * so 1 + (mu_max + |mu_c|) / mubar. */
double residual_rounding_gain(const struct estimator_context *ctx, const double *params);

/* rounding_gain of the ray-marching combs: the optical depth X of M lookups is off by M u X
 * at most, which exp(-X) turns into a relative M u X: 1 + the profile's optical depth per
 * lookup. */
double comb_rounding_gain(const struct estimator_context *ctx, const double *params);

/* A count that Poisson(mean) exceeds with probability below 2^-64 (Chernoff). */
double poisson_quantile(double mean);
/* points_quantile of the estimators driven by the collision process of rate params[0]. */
double process_points_quantile(const struct estimator_context *ctx, const double *params,
                               unsigned sampling);

/* The lines of a (mubar, mu_c) plane: the smallest bounding majorant
 * mubar = max(mu_max - mu_c, mu_c - mu_min) (a V), the edge of non-negative weights
 * mubar = mu_max - mu_c, and the best constant control mu_c = mean of mu. */
int residual_overlays(const struct estimator_context *ctx, const double axes[4],
                      struct overlay out[ESTIMATOR_MAX_OVERLAYS]);

/* The flags of the residual estimators: bounding when mubar >= max(mu_max - mu_c,
 * mu_c - mu_min), non-negative when mubar >= mu_max - mu_c. */
unsigned residual_flags(const struct estimator_context *ctx, const double *params);

/* A vertical line x = at over the axes' y range (a one-row plane spans y 0:1). */
int vertical_overlay(const char *name, enum overlay_style style, double at, const double axes[4],
                     struct overlay *out);

/* The closed forms of a stratified comb, Y = prod_j Y_j over M independent strata with
 * Y_j = exp(-mu(z_j) / M), z_j uniform in stratum j: log E[Y], the log-moments
 * A_k = log E[W^k] of W = Y / E[Y] (k = 2, 3, 4 in a[0..2]) and A4 - 4 A3 + 6 A2, from each
 * stratum's central moments taken about its mean of mu, so that nothing cancels and a
 * stratum where mu is constant contributes exactly 0. */
void stratified_moments(const struct profile *profile, int strata, double *log_mean, double a[3],
                        double *linear4);

/* log Psi(s) = sum_j log E[exp(-s (mu(z_j) - c_j) / M)] for each complex s, c_j the mean of
 * mu in stratum j, and C = sum_j c_j / M, so that E[exp(-s X)] = exp(-s C) Psi(s) for the
 * comb's X = (1/M) sum_j mu(z_j); exactly 0 where mu is constant. */
void stratified_centered_transform(const struct profile *profile, int strata,
                                   const double complex *s, int count, double complex *log_psi,
                                   double *offset);

/* For the comb's X = C + xi (C as above) and F = exp(-s xi): log E[F], and the mixed central
 * moments of F / E[F] - 1 = prod_j (1 + e_j) - 1, multiplied up stratum by stratum from each
 * stratum's own (complex_moments_of_product), so that they keep their size however small
 * they are (at 5e5 strata the fourth is 1e-35). Returns 0 where a stratum's moments leave the
 * double range (mu varying by hundreds within a stratum). */
int stratified_product_moments(const struct profile *profile, int strata, double complex s,
                               double *offset, double complex *log_mean,
                               struct complex_moments *out);

/* log C(n, k). */
double log_binomial(int n, int k);

#endif
