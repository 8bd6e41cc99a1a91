#include "analytic.h"

#include <float.h>
#include <math.h>

/* R_j = int (mu - mu_c)^j from the central moments, with d = mean - mu_c:
 * sum_i binom(j, i) C_i d^(j - i). Stable when mu_c is close to the mean. */
static double residual_moment(const struct profile *p, double mu_c, int j)
{
    static const double binomial[5][5] = {{1}, {1, 1}, {1, 2, 1}, {1, 3, 3, 1}, {1, 4, 6, 4, 1}};
    double d = p->depth - mu_c, sum = 0.0;
    for (int i = 0; i <= j; i++)
        sum += binomial[j][i] * p->central[i] * pow(d, j - i);
    return sum;
}

/* log(expm1(a)) for a >= 0, finite for large a. */
static double log_expm1(double a)
{
    return a > 30.0 ? a + log1p(-exp(-a)) : log(expm1(a));
}

/* e^x - 1 - x without cancellation for small x. */
static double expm1_minus_x(double x)
{
    if (fabs(x) >= 0.5)
        return expm1(x) - x;
    /* For |x| < 0.5 the terms x^k / k! fall below 1e-17 of the sum by k = 20. */
    double term = x * x / 2.0, sum = 0.0;
    for (int k = 3; k <= 24; k++) {
        sum += term;
        term *= x / k;
    }
    return sum;
}

/* Relative sd of the unbiased sample variance of N samples of W = Y / T, from the exact
 * log-moments A_k = log E[W^k]. The central fourth moment E[(W-1)^4] =
 * e^A4 - 4 e^A3 + 6 e^A2 - 3 is written as R4/mubar^3 + t(A4) - 4 t(A3) + 6 t(A2) with
 * t(x) = e^x - 1 - x: the linear terms cancel exactly to R4/mubar^3, so nothing is lost when
 * the A_k are small (mu_c close to a near-constant mu). Far left of the bounding line mu4
 * overflows; there e^A4 dominates to many digits and the ratio is taken in logs. */
static double relsd_of_variance(double a2, double a3, double a4, double m4_linear, double samples)
{
    double v = expm1(a2);
    if (v == 0.0)
        return 0.0;
    double n = samples;
    if (a4 < 700.0) {
        double mu4 =
            m4_linear + expm1_minus_x(a4) - 4.0 * expm1_minus_x(a3) + 6.0 * expm1_minus_x(a2);
        double var_s2 = (mu4 - v * v * (n - 3.0) / (n - 1.0)) / n;
        return sqrt(fmax(var_s2, 0.0)) / v;
    }
    return exp(0.5 * (a4 - log(n)) - log_expm1(a2));
}

double rrt_bounding_mubar(const struct profile *p, double mu_c)
{
    return fmax(p->mu_max - mu_c, mu_c - p->mu_min);
}

void rrt_reference_compute(const struct profile *p, double mubar, double mu_c, double samples,
                           struct rrt_reference *out)
{
    double r2 = residual_moment(p, mu_c, 2);
    double r3 = residual_moment(p, mu_c, 3);
    double r4 = residual_moment(p, mu_c, 4);
    double a2 = r2 / mubar;
    double a3 = 3.0 * r2 / mubar - r3 / (mubar * mubar);
    double a4 = 6.0 * r2 / mubar - 4.0 * r3 / (mubar * mubar) + r4 / (mubar * mubar * mubar);
    double t = exp(-p->depth);

    out->mean = t;
    out->variance = t * t * expm1(a2);
    out->log10_variance = a2 > 0.0 ? (2.0 * log(t) + log_expm1(a2)) / log(10.0) : -INFINITY;
    out->relsd_variance = relsd_of_variance(a2, a3, a4, r4 / (mubar * mubar * mubar), samples);
    out->cost = mubar;
    out->bounding = mubar >= rrt_bounding_mubar(p, mu_c);
    out->nonnegative = mubar >= p->mu_max - mu_c;
}
