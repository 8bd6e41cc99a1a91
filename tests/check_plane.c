/* Compares a plane rendered by tracklab (CSV) with the independent closed forms of
 * scripts/reference.py, or, for an estimator without closed forms, with the exact
 * transmittance T.
 *
 * usage: check_plane [--analytic-tolerance REL] MEASURED.csv [REFERENCE.csv]
 *
 * MEASURED may be a tile of the reference's plane (render --tile): its configurations are
 * compared with the reference's rows of the same ix and iy.
 * - analytic columns (parameters, ref_*, flags): relative tolerance 1e-9 by default;
 * - cost (lookups per sample), for every estimator: within 5 sd of ref_cost, the sd from the
 *   file's ref_cost_variance (the estimator's own count variance, or its bound for walks
 *   that stop early), exact where that is 0;
 * - crossings (segment ends per sample), where the run's rays have majorant segments: within
 *   5 sd of ref_crossings, the sd from the larger of ref_crossings_variance and the measured
 *   crossings_variance, exact where both are 0. The predicted one covers rare crossings no
 *   sample made (a delta walk absorbed once in 10^4 samples); the measured one those the
 *   model leaves out: a float walk may round a point across a segment's end, an extra
 *   crossing now and then (a comb's last point at the ray's end). Where the prediction is
 *   not derived (NaN: independent uniform points, the power series' cmf orders and combs of
 *   one point) the floor is half the difference: a whole count that is c but for rare other
 *   values, unseen in the sample, has a mean off c by p d and a variance of about
 *   p d^2 >= p d (d >= 1 their distance; such points cross a rarely crossed end one at a
 *   time);
 * - means, where the sample mean is close to normal: from the closed forms, excess kurtosis
 *   below 0.01 (relsd of the sample variance below 0.1) and skewness below 0.1; without
 *   them, the same criteria on the measured fourth and third moments, and, where the
 *   program has a closed-form variance, the sample variance within 5 of its measured relsd
 *   of it (a sample that has not met the tail looks normal too). There every mean lies
 *   within 5 standard errors of its expected value, and the mean of z^2 within 5 sd of 1
 *   over those whose rounding allowance is below a tenth of the statistical error. The
 *   standard error includes the configuration's rounding column (at least (points + 1) u of
 *   its precision + 4 u of double), as the program's zscore column does;
 * - variances, where the closed forms say the sample variance is close to normal (relsd and
 *   skewness of the sample variance below 0.1): within 5 predicted sd;
 * - configurations known exactly (no cost, zero variance: an image's empty rays) measure
 *   their expected mean exactly, no variance and no cost;
 * - elsewhere, with a closed-form variance, means are held to Chebyshev's bound P(|z| > k) <=
 *   1/k^2 with k chosen so that a correct estimator fails the plane with probability at most
 *   1%; without one, they are not tested (they are counted). */
#include "check.h"
#include "csv_table.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double analytic_tolerance = 1e-9;
static const double SIGMAS = 5.0;
static const double NORMAL_RELSD = 0.1;
static const double NORMAL_SKEWNESS = 0.1;
static const double HEAVY_FALSE_ALARM = 0.01;

/* Values beyond 1e300 count as one class with inf. */
static int close_relative(double a, double b)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    if (fabs(a) > 1e300 || fabs(b) > 1e300)
        return fabs(a) > 1e300 && fabs(b) > 1e300;
    return fabs(a - b) <= analytic_tolerance * fmax(fabs(a), fabs(b)) + 1e-300;
}

static double value(const struct csv_table *t, int row, const char *name)
{
    int c = csv_table_find(t, name);
    return c >= 0 ? csv_value(t, row, c) : NAN;
}

static void check_analytic(const struct csv_table *m, int mrow, const struct csv_table *r, int rrow)
{
    static const char *names[] = {"ix",
                                  "iy",
                                  "mu_c",
                                  "mubar",
                                  "steps",
                                  "p_z",
                                  "ref_mean",
                                  "ref_variance",
                                  "ref_log10_variance",
                                  "ref_cost",
                                  "bounding",
                                  "nonnegative",
                                  "ref_relsd_variance"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        if (csv_table_find(m, names[k]) < 0 || csv_table_find(r, names[k]) < 0)
            continue;
        double got = value(m, mrow, names[k]), want = value(r, rrow, names[k]);
        CHECK(close_relative(got, want), "row %d: %s: got %.17g, want %.17g", rrow, names[k], got,
              want);
    }
}

/* The row of the reference with the configuration (ix, iy), looked for at guess first. */
static int find_configuration(const struct csv_table *r, int rx, int ry, double ix, double iy,
                              int guess)
{
    if (guess < r->rows && csv_value(r, guess, rx) == ix && csv_value(r, guess, ry) == iy)
        return guess;
    for (int k = 0; k < r->rows; k++)
        if (csv_value(r, k, rx) == ix && csv_value(r, k, ry) == iy)
            return k;
    return -1;
}

/* The reference row of each measured configuration, rows of them from row first on: the
 * same row for a whole plane, the reference's row of the same ix and iy for a tile of it
 * (the `tile` metadata). NULL (with a failed check) where one has none. */
static int *match_reference_rows(const struct csv_table *m, int first, int rows,
                                 const struct csv_table *r)
{
    int mx = csv_table_find(m, "ix"), my = csv_table_find(m, "iy");
    int rx = csv_table_find(r, "ix"), ry = csv_table_find(r, "iy");
    CHECK(mx >= 0 && my >= 0 && rx >= 0 && ry >= 0, "no ix and iy columns to match rows by");
    int *match =
        mx >= 0 && my >= 0 && rx >= 0 && ry >= 0 ? malloc((size_t)rows * sizeof *match) : NULL;
    for (int row = 0; match && row < rows; row++) {
        double ix = csv_value(m, first + row, mx), iy = csv_value(m, first + row, my);
        match[row] = find_configuration(r, rx, ry, ix, iy, row);
        CHECK(match[row] >= 0, "configuration (%g, %g) is not in the reference", ix, iy);
        if (match[row] < 0) {
            free(match);
            match = NULL;
        }
    }
    return match;
}

/* |measured - expected| in standard errors se: 0 or infinite where se is 0. */
static double deviation(double measured, double expected, double se)
{
    return se > 0.0 ? fabs(measured - expected) / se : measured == expected ? 0.0 : INFINITY;
}

struct stats {
    int normal_means, z2_count, rounding_dominated, heavy, heavy_untested, normal_variances,
        cost_checked, crossings_checked, exact;
    double z2_sum, worst_z, worst_heavy_z, worst_variance, worst_cost, worst_crossings;
};

int main(int argc, char **argv)
{
    if (argc >= 3 && strcmp(argv[1], "--analytic-tolerance") == 0) {
        analytic_tolerance = atof(argv[2]);
        argv += 2;
        argc -= 2;
    }
    if (argc != 2 && argc != 3) {
        fprintf(stderr, "usage: check_plane [--analytic-tolerance REL] MEASURED.csv "
                        "[REFERENCE.csv]\n");
        return 2;
    }
    struct csv_table m, r;
    if (csv_table_read(argv[1], &m) || (argc == 3 && csv_table_read(argv[2], &r)))
        return 1;
    int has_reference = argc == 3;
    const char *estimator = csv_table_meta(&m, "estimator");
    const char *sampling = csv_table_meta(&m, "sampling");
    const char *t_text = csv_table_meta(&m, "transmittance");
    CHECK(estimator && sampling && t_text, "the CSV lacks its metadata");
    if (!estimator || !sampling || !t_text)
        return check_summary();
    int rows = has_reference ? r.rows : m.rows;
    const char *tile = csv_table_meta(&m, "tile");
    int x0, x1, y0, y1;
    if (has_reference && tile && sscanf(tile, "%d:%d,%d:%d", &x0, &x1, &y0, &y1) == 4)
        rows = (x1 - x0) * (y1 - y0);
    CHECK(m.rows >= rows && rows > 0, "%d measured rows, %d reference rows", m.rows, rows);
    if (!(m.rows >= rows && rows > 0))
        return check_summary();
    int first = m.rows - rows; /* snapshots come first: the final rows are the last */
    int *reference_row = has_reference ? match_reference_rows(&m, first, rows, &r) : NULL;
    if (has_reference && !reference_row)
        return check_summary();
    CHECK(csv_table_find(&m, "ref_cost_variance") >= 0, "the CSV lacks ref_cost_variance");

    int has_crossings = csv_table_find(&m, "crossings") >= 0;

    int heavy_total = 0;
    for (int row = 0; row < rows; row++) {
        int rr = has_reference ? reference_row[row] : row;
        double relsd = has_reference ? value(&r, rr, "ref_relsd_variance") : NAN;
        double skew = has_reference ? value(&r, rr, "ref_skew_mean") : NAN;
        /* Without a closed-form fourth moment (NaN), the measured moments decide, so any
         * such row may be counted heavy. */
        heavy_total += has_reference &&
                       (isnan(relsd) || !(relsd < NORMAL_RELSD && fabs(skew) < NORMAL_SKEWNESS));
    }
    if (!has_reference) /* which rows are heavy is known only as they are read: all may be */
        heavy_total = rows;
    double heavy_limit = sqrt((heavy_total ? heavy_total : 1) / HEAVY_FALSE_ALARM);

    struct stats s = {0};
    for (int row = 0; row < rows; row++) {
        int rr = has_reference ? reference_row[row] : row;
        int mr = first + row;
        if (has_reference)
            check_analytic(&m, mr, &r, rr);
        double n = value(&m, mr, "samples"), mean = value(&m, mr, "mean");
        double expected = has_reference ? value(&r, rr, "ref_mean") : value(&m, mr, "ref_mean");
        /* Without reference planes, the program's own closed-form variance where it has one
         * (it sets the scale of the z-scores; its agreement with the sample variance is
         * checked below). */
        double ref_var =
            has_reference ? value(&r, rr, "ref_variance") : value(&m, mr, "ref_variance");
        double measured_var = value(&m, mr, "variance");
        double cost = value(&m, mr, "cost"), ref_cost = value(&m, mr, "ref_cost");
        if (ref_cost == 0.0 && ref_var == 0.0) {
            /* An image's empty ray: every value is 1 and nothing runs, exactly. */
            double crossings = has_crossings ? value(&m, mr, "crossings") : 0.0;
            CHECK(mean == expected && measured_var == 0.0 && cost == 0.0 && crossings == 0.0,
                  "row %d: an exact configuration (no cost, no variance) measured mean %.17g, "
                  "variance %.17g, cost %.17g, crossings %.17g",
                  row, mean, measured_var, cost, crossings);
            s.exact++;
            continue;
        }
        double unit =
            value(&m, mr, "precision") == 64 ? 1.1102230246251565e-16 : 5.960464477539063e-08;
        /* The program's rounding allowance, no smaller than the least model's: a roundoff per
         * lookup and four in the host's double arithmetic. */
        double least_rounding = (ref_cost + 1.0) * unit + 4.0 * 1.1102230246251565e-16;
        double rounding = value(&m, mr, "rounding");
        CHECK(rounding >= least_rounding * (1.0 - 1e-12), "row %d: rounding %.17g below %.17g", row,
              rounding, least_rounding);

        /* The zscore column as result.c computes it (closed-form variance where there is one,
         * through its log10). */
        double log10_v = value(&m, mr, "ref_log10_variance");
        double own_mean = value(&m, mr, "ref_mean"); /* the file's own closed form */
        double column_rel_var = isnan(log10_v) ? measured_var / (own_mean * own_mean)
                                               : exp(log10_v * log(10.0) - 2.0 * log(own_mean));
        double column_z = (mean / own_mean - 1.0) / sqrt(column_rel_var / n + rounding * rounding);
        double zscore = value(&m, mr, "zscore");
        CHECK(fabs(zscore - column_z) <= 1e-6 * fmax(1.0, fabs(column_z)) ||
                  (isnan(zscore) && isnan(column_z)),
              "row %d: zscore column %.17g, recomputed %.17g", row, zscore, column_z);

        double cost_dev = deviation(cost, ref_cost, sqrt(value(&m, mr, "ref_cost_variance") / n));
        s.cost_checked++;
        s.worst_cost = fmax(s.worst_cost, cost_dev);
        CHECK(cost_dev < SIGMAS, "row %d: cost %.17g, expected %.17g (%.3g sd)", row, cost,
              ref_cost, cost_dev);
        if (has_crossings) {
            double crossings = value(&m, mr, "crossings");
            double expected_crossings = value(&m, mr, "ref_crossings");
            double predicted = value(&m, mr, "ref_crossings_variance");
            double floor =
                isnan(predicted) ? 0.5 * fabs(crossings - expected_crossings) : predicted;
            double crossings_variance = fmax(value(&m, mr, "crossings_variance"), floor);
            /* Crossings are counted over every sample, finite or not. */
            double all = n + value(&m, mr, "nonfinite") + value(&m, mr, "truncated");
            double crossings_dev =
                deviation(crossings, expected_crossings, sqrt(crossings_variance / all));
            s.crossings_checked++;
            s.worst_crossings = fmax(s.worst_crossings, crossings_dev);
            CHECK(crossings_dev < SIGMAS, "row %d: crossings %.17g, expected %.17g (%.3g sd)", row,
                  crossings, expected_crossings, crossings_dev);
        }

        double v = isfinite(ref_var) ? ref_var : measured_var;
        int normal;
        if (has_reference && !isnan(value(&r, rr, "ref_relsd_variance")))
            normal = value(&r, rr, "ref_relsd_variance") < NORMAL_RELSD &&
                     fabs(value(&r, rr, "ref_skew_mean")) < NORMAL_SKEWNESS;
        else {
            /* The measured moments can look normal where the tail has not been sampled (the
             * heavy-tail trap): with a closed-form variance, they must also agree with it. */
            double measured_relsd = value(&m, mr, "relsd_variance");
            normal = measured_relsd < NORMAL_RELSD &&
                     fabs(value(&m, mr, "skewness")) / sqrt(n) < NORMAL_SKEWNESS &&
                     (!isfinite(ref_var) ||
                      fabs(measured_var / ref_var - 1.0) < SIGMAS * measured_relsd);
        }
        double z =
            (mean / expected - 1.0) / sqrt(v / (n * expected * expected) + rounding * rounding);
        if (!(v > 0.0) && mean == expected)
            z = 0.0;
        if (ref_var == 0.0) /* exact by the closed forms: only rounding may move the mean */
            normal = 1;
        if (isnan(expected)) {
            s.heavy_untested++;
        } else if (normal) {
            s.normal_means++;
            /* Where the rounding allowance is not small beside the statistical error, z is
             * no standard normal: such means are held to |z| < 5 but not to E[z^2] = 1. */
            if (rounding * rounding < 0.01 * v / (n * expected * expected)) {
                s.z2_count++;
                s.z2_sum += z * z;
            } else {
                s.rounding_dominated++;
            }
            s.worst_z = fmax(s.worst_z, fabs(z));
            CHECK(fabs(z) < SIGMAS, "row %d: mean %.17g, expected %.17g: z = %.3g", row, mean,
                  expected, z);
        } else if (isfinite(ref_var)) {
            s.heavy++;
            s.worst_heavy_z = fmax(s.worst_heavy_z, fabs(z));
            CHECK(fabs(z) < heavy_limit,
                  "row %d: heavy-tailed mean z = %.3g beyond Chebyshev's %.3g", row, z,
                  heavy_limit);
        } else {
            s.heavy_untested++;
        }
        if (has_reference && value(&r, rr, "ref_relsd_variance") < NORMAL_RELSD &&
            fabs(value(&r, rr, "ref_skew_variance")) < NORMAL_SKEWNESS && ref_var > 0.0) {
            double relsd = value(&r, rr, "ref_relsd_variance");
            double dev = (measured_var - ref_var) / (relsd * ref_var);
            s.normal_variances++;
            s.worst_variance = fmax(s.worst_variance, fabs(dev));
            CHECK(fabs(dev) < SIGMAS, "row %d: variance %.17g, want %.17g (%.3g predicted sd)", row,
                  measured_var, ref_var, dev);
        }
    }
    double z2_mean = s.z2_count ? s.z2_sum / s.z2_count : 1.0;
    double z2_limit = SIGMAS * sqrt(2.0 / (s.z2_count ? s.z2_count : 1));
    CHECK(s.normal_means > 0, "no configuration has a nearly normal mean: nothing tested");
    CHECK(fabs(z2_mean - 1.0) < z2_limit, "mean z^2 = %.4g over %d configurations, want 1 +- %.3g",
          z2_mean, s.z2_count, z2_limit);
    printf("%s, %d configurations: %d normal means (largest |z| %.2f; mean z^2 %.3f over %d, "
           "1 +- %.3f; %d rounding-dominated); %d heavy-tailed (largest |z| %.3g, bound %.0f), "
           "%d untested; %d variances (largest %.2f sd); %d costs (largest %.2f sd); %d crossings "
           "(largest %.2f sd); %d exact\n",
           estimator, rows, s.normal_means, s.worst_z, z2_mean, s.z2_count, z2_limit,
           s.rounding_dominated, s.heavy, s.worst_heavy_z, heavy_limit, s.heavy_untested,
           s.normal_variances, s.worst_variance, s.cost_checked, s.worst_cost, s.crossings_checked,
           s.worst_crossings, s.exact);
    free(reference_row);
    csv_table_free(&m);
    if (has_reference)
        csv_table_free(&r);
    return check_summary();
}
