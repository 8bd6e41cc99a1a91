/* Closed forms and profile integrals against numbers known independently
 * (estimators.md in the project notes, and the Python reference). */
#include "analytic.h"
#include "check.h"
#include "profile.h"

static void load(struct profile *p, const char *name, double transmittance)
{
    profile_load(p, name);
    profile_scale_to_transmittance(p, transmittance);
}

static void test_depths(void)
{
    for (int i = 0; i < profile_builtin_count(); i++) {
        struct profile p;
        load(&p, profile_builtin_name(i), 0.05);
        CHECK_CLOSE(p.depth, -log(0.05), 1e-14);
        CHECK(p.mu_min <= p.mu_max && p.mu_min >= 0.0, "%s: min %g max %g", p.name, p.mu_min,
              p.mu_max);
        profile_free(&p);
    }
}

static void test_perfect_control(void)
{
    struct profile p;
    load(&p, "const", 0.25);
    struct rrt_reference r;
    for (double mubar = 0.1; mubar < 10.0; mubar *= 3.0) {
        rrt_reference_compute(&p, mubar, p.depth, 1e6, &r);
        /* Zero up to the rounding of the quadrature's depth (~1e-16 of mu, squared). */
        CHECK(r.variance < 1e-28 * r.mean * r.mean, "const, mu_c = mu: var %g", r.variance);
        CHECK_CLOSE(r.mean, 0.25, 1e-15);
    }
    /* RT on a constant medium with mubar = mu equals delta tracking: T (1 - T). */
    rrt_reference_compute(&p, p.depth, 0.0, 1e6, &r);
    CHECK_CLOSE(r.variance, 0.25 * 0.75, 1e-14);
    /* Near-perfect control: Y = c (1 + eps)^K is then almost affine in K ~ Poisson(mubar),
     * whose kurtosis is 3 + 1 / mubar, so relsd -> sqrt((2 + 1 / mubar) / N). This needs
     * the fourth moment without cancellation (eps = 1e-7). */
    rrt_reference_compute(&p, 1.0, p.depth * (1.0 + 1e-7), 1e6, &r);
    CHECK_CLOSE(r.relsd_variance, sqrt(3.0 / 1e6), 1e-5);
    profile_free(&p);
}

static void test_ramp(void)
{
    struct profile up, down;
    load(&up, "ramp_up", 0.25);
    load(&down, "ramp_down", 0.25);
    struct rrt_reference r, s;
    rrt_reference_compute(&up, up.mu_max, 0.0, 1e6, &r);
    CHECK_CLOSE(r.variance, 0.094990131236859135, 1e-12);
    CHECK_CLOSE(r.cost, up.mu_max, 0.0);
    /* Variance depends on the profile through its moments only: order along z is free. */
    rrt_reference_compute(&down, 1.3, 0.7, 1e4, &s);
    rrt_reference_compute(&up, 1.3, 0.7, 1e4, &r);
    CHECK_CLOSE(s.variance, r.variance, 1e-13);
    CHECK_CLOSE(s.relsd_variance, r.relsd_variance, 1e-11);
    profile_free(&up);
    profile_free(&down);
}

/* With axes normalised by mu_max, S / mubar scales with the depth. */
static void test_transmittance_scaling(void)
{
    struct profile a, b;
    load(&a, "bump", 0.25);
    load(&b, "bump", 0.05);
    struct rrt_reference ra, rb;
    rrt_reference_compute(&a, 0.4 * a.mu_max, 0.3 * a.mu_max, 1e4, &ra);
    rrt_reference_compute(&b, 0.4 * b.mu_max, 0.3 * b.mu_max, 1e4, &rb);
    double exponent_a = log1p(ra.variance / (ra.mean * ra.mean));
    double exponent_b = log1p(rb.variance / (rb.mean * rb.mean));
    CHECK_CLOSE(exponent_b / exponent_a, log(20.0) / log(4.0), 1e-12);
    profile_free(&a);
    profile_free(&b);
}

/* Where nothing cancels, relsd must agree with the raw-moment formula
 * mu4 = E[W^4] - 4 E[W^3] + 6 E[W^2] - 3 computed here from the residual integrals. */
static void test_fourth_moment(void)
{
    struct profile p;
    load(&p, "bump", 0.25);
    double mubar = 0.8 * p.mu_max, mu_c = 0.2 * p.mu_max, n = 1e4;
    double r2 = 0, r3 = 0, r4 = 0, h = 1.0 / 200000;
    for (int i = 0; i < 200000; i++) { /* midpoint rule: smooth integrand, ~1e-10 */
        double r = profile_eval(&p, (i + 0.5) * h) - mu_c;
        r2 += r * r * h, r3 += r * r * r * h, r4 += r * r * r * r * h;
    }
    double a2 = r2 / mubar, a3 = 3 * r2 / mubar - r3 / (mubar * mubar);
    double a4 = 6 * r2 / mubar - 4 * r3 / (mubar * mubar) + r4 / (mubar * mubar * mubar);
    double v = exp(a2) - 1, mu4 = exp(a4) - 4 * exp(a3) + 6 * exp(a2) - 3;
    double want = sqrt((mu4 - v * v * (n - 3) / (n - 1)) / n) / v;
    struct rrt_reference r;
    rrt_reference_compute(&p, mubar, mu_c, n, &r);
    CHECK_CLOSE(r.relsd_variance, want, 1e-7);
    CHECK_CLOSE(r.log10_variance, log10(r.variance), 1e-12);
    profile_free(&p);
}

static void test_lines(void)
{
    struct profile p;
    load(&p, "step", 0.25); /* mu in {0.25 s, s} */
    double s = p.mu_max, vertex = 0.625 * s;
    CHECK_CLOSE(p.mu_min, 0.25 * s, 1e-15);
    CHECK_CLOSE(rrt_bounding_mubar(&p, vertex), 0.375 * s, 1e-14);
    struct rrt_reference r;
    rrt_reference_compute(&p, 0.376 * s, vertex, 1e4, &r);
    CHECK(r.bounding && r.nonnegative, "just right of the vertex");
    rrt_reference_compute(&p, 0.374 * s, vertex, 1e4, &r);
    CHECK(!r.bounding && !r.nonnegative, "just left of the vertex");
    rrt_reference_compute(&p, 0.2 * s, 0.9 * s, 1e4, &r);
    CHECK(!r.bounding && r.nonnegative, "above the vertex, between the lines");
    profile_free(&p);
}

/* Overflow far left of the line: the log variance stays finite. */
static void test_overflow(void)
{
    struct profile p;
    load(&p, "spike", 0.05);
    struct rrt_reference r;
    rrt_reference_compute(&p, 0.01, 0.0, 2e4, &r);
    CHECK(isinf(r.variance) && isfinite(r.log10_variance) && r.log10_variance > 300,
          "variance %g log10 %g", r.variance, r.log10_variance);
    profile_free(&p);
}

int main(void)
{
    test_depths();
    test_perfect_control();
    test_ramp();
    test_transmittance_scaling();
    test_fourth_moment();
    test_lines();
    test_overflow();
    return check_summary();
}
