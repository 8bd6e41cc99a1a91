/* The estimators' closed forms and the profiles' integrals against values derived
 * independently, by hand, for cases where the integrals are elementary (constant media,
 * ramps, one-stratum combs) or from the literature (the power-series testbed's costs). */
#include "check.h"
#include "core/estimator.h"
#include "core/profile.h"
#include "core/profile_grid.h"
#include "core/reference_math.h"

#include <complex.h>
#include <math.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

static void load(struct profile *p, const char *name, double transmittance)
{
    profile_load(p, name);
    profile_scale_to_transmittance(p, transmittance);
}

static struct estimator_reference reference(const char *estimator, const struct profile *p,
                                            double x, double y, unsigned sampling)
{
    const struct estimator *e = estimator_find(estimator);
    struct estimator_context ctx = {p, exp(-p->depth)};
    double params[ESTIMATOR_MAX_PARAMS] = {0};
    for (int i = 0; i < e->param_count; i++)
        params[i] = e->params[i].default_lo;
    params[e->x_param] = x;
    if (e->y_param >= 0)
        params[e->y_param] = y;
    struct estimator_reference r;
    r.mean = r.variance = r.log10_variance = r.log_kurtosis = NAN;
    r.cost = e->expected_points(&ctx, params, sampling);
    e->reference(&ctx, params, sampling, &r);
    r.relsd_variance = relsd_from_log_kurtosis(r.log_kurtosis, 1e6);
    return r;
}

/* Integrals of the built-in shapes in closed form (erf for the Gaussians). */
static void test_profile_integrals(void)
{
    const double s2 = sqrt(2.0);
    struct {
        const char *name;
        double depth;
    } cases[] = {
        {"const", 1.0},
        {"ramp_up", 0.5},
        {"step", 0.625},
        {"bump", 0.1 + 0.1 * sqrt(2 * PI) * erf(0.5 / (0.1 * s2))},
        {"spike", 0.05 + 0.02 * sqrt(PI / 2) * (erf(0.68 / (0.02 * s2)) + erf(0.32 / (0.02 * s2)))},
        {"cos", 1.0},
        {"expfall", (1.0 - exp(-5.0)) / 5.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct profile p;
        profile_load(&p, cases[i].name);
        CHECK_CLOSE(p.depth, cases[i].depth, 1e-13);
        profile_free(&p);
    }
    struct profile ramp;
    profile_load(&ramp, "ramp_up");
    CHECK_CLOSE(ramp.central[2], 1.0 / 12.0, 1e-13); /* the variance of z on [0, 1] */
    CHECK_CLOSE(ramp.central[4], 1.0 / 80.0, 1e-13);
    profile_free(&ramp);
    /* A tent through knots: int = 0.5 * 1 * 2 + the base. */
    double z[3] = {0.0, 0.5, 1.0}, g[3] = {1.0, 3.0, 1.0};
    struct profile tent;
    profile_from_knots(&tent, "tent", z, g, 3);
    CHECK_CLOSE(tent.depth, 2.0, 1e-13);
    CHECK(tent.mu_min == 1.0 && tent.mu_max == 3.0, "tent extrema %g %g", tent.mu_min, tent.mu_max);
    profile_free(&tent);
}

/* A split grid with more crossings than panels: a zigzag between 0 and 1 over 400 knot
 * intervals (800 panels), each crossed at 0.3 once, so that the split outgrows its first
 * allocation. Every piece is then linear, so the rule integrates |mu - 0.3| exactly:
 * 0.3^2 / 2 + 0.7^2 / 2 = 0.29 (the unsplit grid is off by 4e-3). */
static void test_split_grid(void)
{
    enum { INTERVALS = 400 };
    double z[INTERVALS + 1], g[INTERVALS + 1];
    for (int i = 0; i <= INTERVALS; i++) {
        z[i] = (double)i / INTERVALS;
        g[i] = i % 2;
    }
    struct profile zigzag;
    profile_from_knots(&zigzag, "zigzag", z, g, INTERVALS + 1);
    double level = 0.3;
    struct profile_grid split;
    profile_grid_split(&zigzag, &level, 1, &split);
    CHECK(split.panel_count >= zigzag.grid.panel_count + INTERVALS, "%d panels, want %d or more",
          split.panel_count, zigzag.grid.panel_count + INTERVALS);
    double integral = 0.0;
    for (int k = 0; k < split.node_count; k++)
        integral += split.weight[k] * fabs(split.g[k] - 0.3);
    CHECK_CLOSE(integral, 0.29, 1e-12);
    profile_grid_free(&split);
    profile_free(&zigzag);
}

/* A cubic table (kernels/tl_profile.h): the hump 9 w (1 - w) as one Bezier piece with control
 * points 0, 3, 3, 0, then the line 3 w up from 0 as a second piece (control points 0, 1, 2, 3)
 * over [0.5, 1] with the hump on [0, 0.5]. Hump on [0, 1]: int = 3/2, int g^2 = 81/30, its top
 * 9/4 at the turn 1/2, which the extrema and the panels' split hold exactly. */
static void test_cubic_table(void)
{
    double z[4] = {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0}, g[4] = {0.0, 3.0, 3.0, 0.0};
    struct profile hump;
    profile_from_table(&hump, TL_PROFILE_CUBIC, "hump", z, g, 4);
    CHECK_CLOSE(hump.depth, 1.5, 1e-14);
    CHECK_CLOSE(hump.central[2], 81.0 / 30.0 - 2.25, 1e-13);
    CHECK(hump.mu_min == 0.0 && hump.mu_max == 2.25, "hump extrema %.17g %.17g", hump.mu_min,
          hump.mu_max);
    CHECK_CLOSE(profile_shape(&hump, 0.25), 9.0 * 0.25 * 0.75, 1e-15);
    /* int |g - 1|: the hump crosses 1 twice, at (1 -+ sqrt(5) / 3) / 2, once on each side of
     * its turn, which is a panel edge. */
    double a = (1.0 - sqrt(5.0) / 3.0) / 2.0, b = 1.0 - a, level = 1.0;
#define HUMP_MINUS_ONE(w) (4.5 * (w) * (w)-3.0 * (w) * (w) * (w) - (w))
    double exact = -HUMP_MINUS_ONE(a) + (HUMP_MINUS_ONE(b) - HUMP_MINUS_ONE(a)) -
                   (HUMP_MINUS_ONE(1.0) - HUMP_MINUS_ONE(b));
#undef HUMP_MINUS_ONE
    struct profile_grid split;
    profile_grid_split(&hump, &level, 1, &split);
    double integral = 0.0;
    for (int k = 0; k < split.node_count; k++)
        integral += split.weight[k] * fabs(split.g[k] - 1.0);
    CHECK_CLOSE(integral, exact, 1e-13);
    profile_grid_free(&split);
    /* RRT at constant mubar and mu_c: Var = T^2 (exp(int (mu - mu_c)^2 / mubar) - 1). */
    struct estimator_reference r = reference("rrt", &hump, 2.5, 1.2, TL_SAMPLING_TRACKING);
    CHECK_CLOSE(r.variance, exp(-3.0) * expm1((81.0 / 30.0 - 3.0 * 1.2 + 1.2 * 1.2) / 2.5), 1e-12);
    profile_free(&hump);

    double z2[7] = {0.0, 1.0 / 6.0, 2.0 / 6.0, 0.5, 4.0 / 6.0, 5.0 / 6.0, 1.0};
    double g2[7] = {0.0, 3.0, 3.0, 0.0, 1.0, 2.0, 3.0};
    struct profile two;
    profile_from_table(&two, TL_PROFILE_CUBIC, "two", z2, g2, 7);
    CHECK_CLOSE(two.depth, 0.5 * 1.5 + 0.5 * 1.5, 1e-14);
    CHECK(two.mu_max == 3.0, "two pieces' top %.17g", two.mu_max);
    CHECK_CLOSE(profile_shape(&two, 0.75), 1.5, 1e-15);
    profile_free(&two);
}

static void test_rrt(void)
{
    struct profile c, ramp;
    load(&c, "const", 0.25);
    load(&ramp, "ramp_up", 0.25);
    double mu = c.depth;
    struct estimator_reference r = reference("rrt", &c, 0.7, mu, TL_SAMPLING_TRACKING);
    CHECK(r.variance < 1e-28, "the perfect control: variance %g", r.variance);
    r = reference("rrt", &c, mu, 0.0, TL_SAMPLING_TRACKING); /* ratio tracking, mubar = mu */
    CHECK_CLOSE(r.variance, 0.25 * 0.75, 1e-13);             /* = delta tracking */
    r = reference("rrt", &ramp, ramp.mu_max, 0.0, TL_SAMPLING_TRACKING);
    CHECK_CLOSE(r.variance, 0.094990131236859135, 1e-12); /* the notes' ramp number */
    CHECK_CLOSE(r.cost, ramp.mu_max, 1e-15);
    /* Near-perfect control: Y = c (1 + eps)^K, almost affine in K ~ Poisson(mubar), whose
     * kurtosis is 3 + 1 / mubar, so relsd -> sqrt((2 + 1 / mubar) / N). */
    r = reference("rrt", &c, 1.0, mu * (1.0 + 1e-7), TL_SAMPLING_TRACKING);
    CHECK_CLOSE(r.relsd_variance, sqrt(3.0 / 1e6), 1e-5);
    profile_free(&c);
    profile_free(&ramp);
}

/* Constant medium mu: absorption rate min(mu, mubar). */
static void test_delta(void)
{
    struct profile c;
    load(&c, "const", 0.25);
    double mu = c.depth;
    struct estimator_reference r = reference("delta", &c, 2.0 * mu, 0.0, TL_SAMPLING_TRACKING);
    CHECK_CLOSE(r.mean, 0.25, 1e-14);
    CHECK_CLOSE(r.variance, 0.25 * 0.75, 1e-13);
    CHECK_CLOSE(r.cost, 2.0 * mu * (1.0 - exp(-mu)) / mu, 1e-12);
    r = reference("delta", &c, 0.5 * mu, 0.0, TL_SAMPLING_TRACKING); /* biased: exp(-mubar) */
    CHECK_CLOSE(r.mean, exp(-0.5 * mu), 1e-14);
    CHECK_CLOSE(r.cost, 1.0 - exp(-0.5 * mu), 1e-12); /* mubar int exp(-mubar x) */
    profile_free(&c);
}

/* Constant medium, a = (mu - mu_c) / mubar constant: E[Y^2] = exp(-2 mu_c)
 * exp(-mubar (1 - P f^2)), P f^2 = |1 - a| (|a| + |1 - a|). */
static void test_weighted_delta(void)
{
    struct profile c;
    load(&c, "const", 0.25);
    double mu = c.depth;
    struct estimator_reference r =
        reference("weighted-delta", &c, 1.5 * mu, 0.0, TL_SAMPLING_TRACKING);
    CHECK_CLOSE(r.variance, 0.25 * 0.75, 1e-12); /* bounding, no control: delta tracking */
    r = reference("weighted-delta", &c, 0.3, mu, TL_SAMPLING_TRACKING);
    /* Zero up to the quadrature's rounding of mu - mu_c (the variance is linear in it). */
    CHECK(r.variance < 1e-14 * 0.0625, "perfect control: variance %g", r.variance);
    double mubar = 0.4 * mu, mu_c = -0.2; /* a = (mu + 0.2) / mubar > 1: negative factors */
    double a = (mu - mu_c) / mubar, pf2 = fabs(1 - a) * (fabs(a) + fabs(1 - a));
    double second = exp(-2 * mu_c) * exp(-mubar * (1 - pf2));
    r = reference("weighted-delta", &c, mubar, mu_c, TL_SAMPLING_TRACKING);
    CHECK_CLOSE(r.variance, second - 0.0625, 1e-12);
    CHECK_CLOSE(r.mean, 0.25, 1e-14);
    double kill = mubar * fabs(a) / (fabs(a) + fabs(1 - a));
    CHECK_CLOSE(r.cost, mubar * (1 - exp(-kill)) / kill, 1e-12);
    profile_free(&c);
}

/* Constant medium with the perfect control: Y = sum_k exp(-mubar (1 - x_k)) exp(-mu), whose
 * second moment is T^2 (3/2 - exp(-2 mubar) / 2) (by hand, from the renewal equation). */
static void test_next_flight(void)
{
    struct profile c;
    load(&c, "const", 0.25);
    double mubar = 1.7;
    struct estimator_reference r =
        reference("next-flight", &c, mubar, c.depth, TL_SAMPLING_TRACKING);
    CHECK_CLOSE(r.variance, 0.0625 * (0.5 - 0.5 * exp(-2 * mubar)), 1e-11);
    CHECK_CLOSE(r.mean, 0.25, 1e-14);
    profile_free(&c);
}

/* The authors' testbed: lambda = 2 ln 4 costs 8.4213, ln 4 costs 6.2385 (threshold 0.99);
 * Kettunen's order distribution: 1 + E[K] = 1.31945 at p_z = 0.9. */
static void test_costs(void)
{
    struct profile c;
    load(&c, "const", 0.25);
    struct estimator_reference r =
        reference("power-series", &c, 2 * log(4.0), 0.0, TL_SAMPLING_OWN);
    CHECK(fabs(r.cost - 8.4213) < 5e-5, "power series cost %.6f, want 8.4213", r.cost);
    r = reference("power-series", &c, log(4.0), 0.0, TL_SAMPLING_OWN);
    CHECK(fabs(r.cost - 6.2385) < 5e-5, "power series cost %.6f, want 6.2385", r.cost);
    r = reference("unbiased-ray-marching", &c, 8, 0.9, TL_SAMPLING_OWN);
    CHECK(fabs(r.cost / 8 - (1 + 0.1 * (exp(2.0) - 1) / 2)) < 1e-12, "URM cost %.9g", r.cost);
    profile_free(&c);
}

/* pseries-cmf's variance from the double sum E[S^2] = sum_n E[t_n^2] (1 + 2 c_n), with
 * E[t_n t_m] = E[t_n^2] G1^(m-n) n! / m! for m > n and c_n = sum_k>=1 G1^k n! / (n + k)!
 * by backward recursion, in long double: another route than the estimator's positive-term
 * recursion for Var[S]. */
static double power_series_variance_by_double_sum(const struct profile *p, double lambda,
                                                  double mu_c, int fixed)
{
    enum { TERMS = 400 };
    long double g1 = lambda + mu_c - p->depth, g2 = g1 * g1 + p->central[2];
    long double c[TERMS + 1], q = 1.0L, second = 0.0L;
    c[TERMS] = 0.0L;
    for (int n = TERMS - 1; n >= 0; n--)
        c[n] = g1 / (n + 1) * (1.0L + c[n + 1]);
    for (int n = 0; n < TERMS; n++) {
        second += q * (1.0L + 2.0L * c[n]);
        long double keep = n + 1 <= fixed ? 1.0L : fminl(1.0L, lambda / (n + 1.0L));
        q *= g2 / ((n + 1.0L) * (n + 1.0L) * keep);
    }
    long double t0 = expl(-(long double)mu_c - lambda), mean = t0 * expl(g1);
    return (double)(t0 * t0 * second - mean * mean);
}

/* D (fixed terms) by hand from Poisson CMFs: lambda 0.5: CMF(3) = 0.9982; 1: CMF(4) = 0.9963;
 * 2: CMF(6) = 0.9955; 3: CMF(8) = 0.9962, each the first at or above 0.99. */
static void test_power_series_variance(void)
{
    struct {
        const char *profile;
        double transmittance, lambda, mu_c;
        int fixed;
    } cases[] = {
        {"const", 0.25, 0.5, 0.0, 4}, {"const", 0.25, 0.5, 1.2, 4}, {"bump", 0.25, 2.0, 0.5, 7},
        {"bump", 0.05, 1.0, 2.5, 5},  {"spike", 0.05, 3.0, 0.1, 9},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct profile p;
        load(&p, cases[i].profile, cases[i].transmittance);
        struct estimator_reference r =
            reference("power-series", &p, cases[i].lambda, cases[i].mu_c, TL_SAMPLING_OWN);
        double want =
            power_series_variance_by_double_sum(&p, cases[i].lambda, cases[i].mu_c, cases[i].fixed);
        CHECK(fabs(r.variance - want) <= 1e-10 * want,
              "%s lambda %g mu_c %g: variance %.17g, "
              "double sum %.17g",
              cases[i].profile, cases[i].lambda, cases[i].mu_c, r.variance, want);
        CHECK_CLOSE(r.mean, cases[i].transmittance, 1e-13);
        profile_free(&p);
    }
}

/* One stratum over a ramp mu = 2 tau z: X = 2 tau u, E[exp(-s X)] = (1 - exp(-2 tau s)) /
 * (2 tau s). */
static double complex ramp_transform(double tau, double complex s)
{
    return (1.0 - cexp(-2.0 * tau * s)) / (2.0 * tau * s);
}

static void test_combs(void)
{
    struct profile c, ramp;
    load(&c, "const", 0.25);
    load(&ramp, "ramp_up", 0.25);
    double tau = ramp.depth;
    struct estimator_reference r = reference("ray-marching", &c, 7, 0.0, TL_SAMPLING_OWN);
    CHECK_CLOSE(r.mean, 0.25, 1e-13);
    CHECK(r.variance < 1e-13 * 0.0625, "constant medium: variance %g", r.variance);
    r = reference("ray-marching", &ramp, 1, 0.0, TL_SAMPLING_OWN);
    double m1 = creal(ramp_transform(tau, 1.0)), m2 = creal(ramp_transform(tau, 2.0));
    CHECK_CLOSE(r.mean, m1, 1e-13);
    CHECK_CLOSE(r.variance, m2 - m1 * m1, 1e-11);
    r = reference("jackknife", &c, 5, 0.0, TL_SAMPLING_OWN);
    CHECK_CLOSE(r.mean, 0.25, 1e-13);
    r = reference("jackknife", &ramp, 1, 0.0, TL_SAMPLING_OWN);
    double complex phi = ramp_transform(tau, 0.5 - 0.5 * I);
    double mean = creal(phi * conj(phi));
    double complex phi2 = ramp_transform(tau, 1.0 - 1.0 * I);
    double second = 0.5 * pow(creal(ramp_transform(tau, 1.0)), 2) + 0.5 * creal(phi2 * conj(phi2));
    CHECK_CLOSE(r.mean, mean, 1e-13);
    CHECK_CLOSE(r.variance, second - mean * mean, 1e-10);
    profile_free(&c);
    profile_free(&ramp);
}

/* With axes normalised by mu_max, S / mubar scales with the depth: ln 20 / ln 4. */
static void test_transmittance_scaling(void)
{
    struct profile a, b;
    load(&a, "bump", 0.25);
    load(&b, "bump", 0.05);
    struct estimator_reference ra =
        reference("rrt", &a, 0.4 * a.mu_max, 0.3 * a.mu_max, TL_SAMPLING_TRACKING);
    struct estimator_reference rb =
        reference("rrt", &b, 0.4 * b.mu_max, 0.3 * b.mu_max, TL_SAMPLING_TRACKING);
    double ea = log1p(ra.variance / (ra.mean * ra.mean)),
           eb = log1p(rb.variance / (rb.mean * rb.mean));
    CHECK_CLOSE(eb / ea, log(20.0) / log(4.0), 1e-12);
    profile_free(&a);
    profile_free(&b);
}

int main(void)
{
    test_profile_integrals();
    test_split_grid();
    test_cubic_table();
    test_rrt();
    test_delta();
    test_weighted_delta();
    test_next_flight();
    test_costs();
    test_power_series_variance();
    test_combs();
    test_transmittance_scaling();
    return check_summary();
}
