/* Compares a plane rendered by tracklab (CSV) with the independent analytic reference
 * computed by scripts/reference.py.
 *
 * usage: check_plane [--analytic-tolerance REL] MEASURED.csv REFERENCE.csv
 *
 * - analytic columns: relative tolerance 1e-9 by default (both sides integrate to ~1e-15);
 * - cost (lookups per sample, a Poisson count of mean mubar) within 5 standard errors;
 * - means, where the sample mean is close to normal: excess kurtosis below 0.01 (it is about
 *   relsd^2, relsd the predicted relative sd of the sample variance, so relsd < 0.1) and
 *   skewness below 0.1 (at which the first Edgeworth term changes the 5-sigma tail by less
 *   than a factor 3). There every mean lies within 5 standard errors of T, the error from the
 *   analytic variance, and the mean of z^2 within 5 sd of 1 (z^2 has variance 2);
 * - variances, where the sample variance is close to normal: relsd < 0.1 and skewness of
 *   the sample variance below 0.1. There every sample variance lies within 5 predicted sd of
 *   the true variance. relsd alone is not enough: a configuration with relsd 0.07 and
 *   skewness 1e5 gave a variance 5.9 sd high (one rare huge sample);
 * - everywhere else Y is so heavy-tailed that one rare sample can move the mean by many
 *   standard errors (seen: z = 7.4 at relsd 3e4) and the sample variance means nothing.
 *   Those means are held to Chebyshev's bound P(|z| > k) <= 1/k^2, with k chosen so that a
 *   correct estimator fails the plane with probability at most 1% (k = sqrt(M / 0.01) for M
 *   such configurations); their variances are not tested, and how many there are is
 *   reported.
 * The skewness columns come from the reference (closed-form moments up to order 6). */
#include "csv_table.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double analytic_tolerance = 1e-9;
static const double SIGMAS = 5.0;
static const double NORMAL_RELSD = 0.1;
static const double NORMAL_SKEWNESS = 0.1;
static const double HEAVY_FALSE_ALARM = 0.01;

static int failures;

static void fail(const char *what, int row, double got, double want)
{
    if (failures++ < 20)
        fprintf(stderr, "FAIL row %d: %s: got %.17g, want %.17g\n", row, what, got, want);
}

/* Values beyond 1e300 count as one class with inf: which side of the double range a value
 * of e^700 lands on says nothing about the formulas. */
static int close_relative(double a, double b)
{
    if (fabs(a) > 1e300 || fabs(b) > 1e300)
        return fabs(a) > 1e300 && fabs(b) > 1e300;
    return fabs(a - b) <= analytic_tolerance * fmax(fabs(a), fabs(b)) + 1e-300;
}

struct columns {
    int ix, iy, mu_c, mubar, samples, mean, variance, cost, ref_mean, ref_variance, ref_relsd,
        zscore, bounding, nonnegative, skew_mean, skew_variance;
};

static int find_columns(const struct csv_table *t, struct columns *c, int measured)
{
    c->ix = csv_table_column(t, "ix");
    c->iy = csv_table_column(t, "iy");
    c->mu_c = csv_table_column(t, "mu_c");
    c->mubar = csv_table_column(t, "mubar");
    c->samples = csv_table_column(t, "samples");
    c->ref_mean = csv_table_column(t, "ref_mean");
    c->ref_variance = csv_table_column(t, "ref_variance");
    c->ref_relsd = csv_table_column(t, "ref_relsd_variance");
    c->bounding = csv_table_column(t, "bounding");
    c->nonnegative = csv_table_column(t, "nonnegative");
    int ok = c->ix >= 0 && c->iy >= 0 && c->mu_c >= 0 && c->mubar >= 0 && c->samples >= 0 &&
             c->ref_mean >= 0 && c->ref_variance >= 0 && c->ref_relsd >= 0 && c->bounding >= 0 &&
             c->nonnegative >= 0;
    if (measured) {
        c->mean = csv_table_column(t, "mean");
        c->variance = csv_table_column(t, "variance");
        c->cost = csv_table_column(t, "cost");
        c->zscore = csv_table_column(t, "zscore");
        ok = ok && c->mean >= 0 && c->variance >= 0 && c->cost >= 0 && c->zscore >= 0;
    } else {
        c->skew_mean = csv_table_column(t, "ref_skew_mean");
        c->skew_variance = csv_table_column(t, "ref_skew_variance");
        ok = ok && c->skew_mean >= 0 && c->skew_variance >= 0;
    }
    return ok;
}

static void check_analytic(const struct csv_table *m, const struct columns *mc,
                           const struct csv_table *r, const struct columns *rc, int row)
{
    static const char *names[] = {
        "ix",       "iy",         "mu_c", "mubar", "ref_mean", "ref_variance", "ref_relsd_variance",
        "bounding", "nonnegative"};
    int mcols[] = {mc->ix,           mc->iy,        mc->mu_c,     mc->mubar,      mc->ref_mean,
                   mc->ref_variance, mc->ref_relsd, mc->bounding, mc->nonnegative};
    int rcols[] = {rc->ix,           rc->iy,        rc->mu_c,     rc->mubar,      rc->ref_mean,
                   rc->ref_variance, rc->ref_relsd, rc->bounding, rc->nonnegative};
    for (int k = 0; k < 9; k++) {
        double got = csv_value(m, row, mcols[k]), want = csv_value(r, row, rcols[k]);
        if (!close_relative(got, want))
            fail(names[k], row, got, want);
    }
}

static int mean_is_normal(const struct csv_table *r, const struct columns *c, int row)
{
    return csv_value(r, row, c->ref_relsd) < NORMAL_RELSD &&
           fabs(csv_value(r, row, c->skew_mean)) < NORMAL_SKEWNESS &&
           csv_value(r, row, c->ref_variance) > 0.0;
}

static int variance_is_normal(const struct csv_table *r, const struct columns *c, int row)
{
    return csv_value(r, row, c->ref_relsd) < NORMAL_RELSD &&
           fabs(csv_value(r, row, c->skew_variance)) < NORMAL_SKEWNESS &&
           csv_value(r, row, c->ref_variance) > 0.0;
}

int main(int argc, char **argv)
{
    if (argc == 5 && strcmp(argv[1], "--analytic-tolerance") == 0) {
        analytic_tolerance = atof(argv[2]);
        argv += 2;
        argc -= 2;
    }
    if (argc != 3) {
        fprintf(stderr, "usage: check_plane [--analytic-tolerance REL] MEASURED.csv "
                        "REFERENCE.csv\n");
        return 2;
    }
    struct csv_table measured, reference;
    struct columns mc, rc;
    if (csv_table_read(argv[1], &measured) || csv_table_read(argv[2], &reference) ||
        !find_columns(&measured, &mc, 1) || !find_columns(&reference, &rc, 0))
        return 1;
    if (measured.rows != reference.rows || measured.rows == 0) {
        fprintf(stderr, "FAIL: %d measured rows, %d reference rows\n", measured.rows,
                reference.rows);
        return 1;
    }

    int heavy_total = 0;
    for (int row = 0; row < reference.rows; row++)
        heavy_total += !mean_is_normal(&reference, &rc, row);
    double heavy_limit = sqrt(heavy_total / HEAVY_FALSE_ALARM);

    int normal_means = 0, normal_variances = 0, heavy_beyond_5 = 0;
    double z2_sum = 0.0, worst_z = 0.0, worst_heavy_z = 0.0, worst_variance = 0.0;
    for (int row = 0; row < measured.rows; row++) {
        check_analytic(&measured, &mc, &reference, &rc, row);
        double n = csv_value(&measured, row, mc.samples);
        double t = csv_value(&reference, row, rc.ref_mean);
        double v = csv_value(&reference, row, rc.ref_variance);
        double relsd = csv_value(&reference, row, rc.ref_relsd);
        double mubar = csv_value(&reference, row, rc.mubar);
        if (n != csv_value(&reference, row, rc.samples))
            fail("samples", row, n, csv_value(&reference, row, rc.samples));

        double rounding = FLT_EPSILON * t;
        double z = (csv_value(&measured, row, mc.mean) - t) / sqrt(v / n + rounding * rounding);
        if (!(fabs(csv_value(&measured, row, mc.zscore) - z) <= 1e-6 * fmax(1.0, fabs(z))))
            fail("zscore column", row, csv_value(&measured, row, mc.zscore), z);
        double cost_z = (csv_value(&measured, row, mc.cost) - mubar) / sqrt(mubar / n);
        if (!(fabs(cost_z) < SIGMAS))
            fail("cost z-score", row, cost_z, 0.0);

        if (mean_is_normal(&reference, &rc, row)) {
            normal_means++;
            z2_sum += z * z;
            worst_z = fmax(worst_z, fabs(z));
            if (!(fabs(z) < SIGMAS))
                fail("mean z-score", row, z, 0.0);
        } else {
            heavy_beyond_5 += fabs(z) >= SIGMAS;
            worst_heavy_z = fmax(worst_heavy_z, fabs(z));
            if (!(fabs(z) < heavy_limit))
                fail("mean z-score of a heavy-tailed configuration (Chebyshev)", row, z, 0.0);
        }
        if (variance_is_normal(&reference, &rc, row)) {
            normal_variances++;
            double dev = (csv_value(&measured, row, mc.variance) - v) / (relsd * v);
            worst_variance = fmax(worst_variance, fabs(dev));
            if (!(fabs(dev) < SIGMAS))
                fail("variance, in predicted sd", row, dev, 0.0);
        }
    }
    double z2_mean = normal_means ? z2_sum / normal_means : 1.0;
    double z2_limit = SIGMAS * sqrt(2.0 / (normal_means ? normal_means : 1));
    if (normal_means == 0 || !(fabs(z2_mean - 1.0) < z2_limit))
        fail("mean z^2 over configurations with a normal mean", -1, z2_mean, 1.0);

    printf("%d configurations. Means: %d nearly normal, largest |z| %.2f, mean z^2 = %.3f "
           "(1 +- %.3f); %d heavy-tailed, largest |z| %.3g (Chebyshev bound %.0f), %d beyond 5. "
           "Variances: %d tested, largest deviation %.2f sd; %d not tested (relsd >= %.1f or "
           "skewness >= %.1f)\n",
           measured.rows, normal_means, worst_z, z2_mean, z2_limit, heavy_total, worst_heavy_z,
           heavy_limit, heavy_beyond_5, normal_variances, worst_variance,
           measured.rows - normal_variances, NORMAL_RELSD, NORMAL_SKEWNESS);
    csv_table_free(&measured);
    csv_table_free(&reference);
    if (failures)
        fprintf(stderr, "%d checks failed\n", failures);
    return failures ? 1 : 0;
}
