/* The walk through majorant segments costs what the host predicts: the kernel's driver,
 * built here in double with every iteration of its segment walk counted, its crossings and
 * its placements apart (TL_SEGMENT_CROSSING and TL_SEGMENT_PLACEMENT, kernels/tl_process.h),
 * runs the estimators that walk segments on profiles with segments (one of majorant 0), and
 * the mean count of each per sample agrees with estimator_segment_steps' within 5 standard
 * errors of the measured mean (from the spread of chunk totals: a false alarm below 1e-6 per
 * check), while the expectations of RRT's and delta tracking's walks (and weighted delta
 * tracking's where it is delta tracking) also equal the same sums computed here directly from
 * the segments, with the transmittance to each segment's end integrated exactly on the knots
 * (mu is linear between them). A walk that ran on past a delta collision, or past a Poisson
 * count, or an expectation that counted the segments reached instead of crossed, or a
 * crossing counted as a placement, is many standard errors off. The same
 * runs hold the host build's estimates on segments to their closed forms: each mean within 5
 * standard errors, each sample variance within 5 predicted sd where that is close to normal. */
#define TL_DOUBLE 1
#include "check.h"
#include "cl/kernel_data.h"
#include "core/estimator.h"
#include "core/fail.h"
#include "core/profile.h"
#include "core/run.h"
#include "core/segments.h"

/* The driver's walk iterations since the last reset: crossings, placements. */
static long walk_counts[2];
#define TL_SEGMENT_CROSSING() (walk_counts[0]++)
#define TL_SEGMENT_PLACEMENT() (walk_counts[1]++)
#include "../kernels/tl_estimators.h"

#define TL_DRIVER_NAME rrt
#include "../kernels/tl_driver.h"
#undef TL_DRIVER_NAME
#define TL_DRIVER_NAME delta
#include "../kernels/tl_driver.h"
#undef TL_DRIVER_NAME
#define TL_DRIVER_NAME weighted_delta
#include "../kernels/tl_driver.h"
#undef TL_DRIVER_NAME
#define TL_DRIVER_NAME next_flight
#include "../kernels/tl_driver.h"
#undef TL_DRIVER_NAME
#define TL_DRIVER_NAME power_series
#include "../kernels/tl_driver.h"
#undef TL_DRIVER_NAME
#define TL_DRIVER_NAME ray_marching
#include "../kernels/tl_driver.h"
#undef TL_DRIVER_NAME
#define TL_DRIVER_NAME jackknife
#include "../kernels/tl_driver.h"
#undef TL_DRIVER_NAME
#define TL_DRIVER_NAME unbiased_ray_marching
#include "../kernels/tl_driver.h"
#undef TL_DRIVER_NAME

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { CHUNKS = 256 }; /* of 1024 samples each */

typedef void (*chunk_function)(tl_chunk *out, const tl_config *config, const tl_profile *profile,
                               const tl_u32 *thresholds, tl_u32 seed, tl_u32 stream,
                               tl_u32 sampling, tl_u64 chunk_begin, tl_u32 chunk_size);

/* A chunk's sum of squared crossings is that of its samples run one by one (a chunk of one
 * sample at the sample's index draws that sample's numbers). Leaves walk_counts at 0. */
static void check_crossing_squares(const struct estimator *e, chunk_function run_chunk,
                                   const tl_config *record, const tl_profile *profile,
                                   const struct run_definition *run, const struct run_setup *setup,
                                   tl_u32 sampling, const tl_chunk *chunk)
{
    tl_u64 squares = 0u;
    for (tl_u32 j = 0; j < TL_CHUNK_SAMPLES; j++) {
        tl_chunk one;
        walk_counts[0] = 0;
        run_chunk(&one, record, profile, setup->poisson.words, run->seed, run->stream, sampling, j,
                  1u);
        squares += (tl_u64)walk_counts[0] * (tl_u64)walk_counts[0];
    }
    walk_counts[0] = walk_counts[1] = 0;
    CHECK(chunk->counts.crossings_squared == squares,
          "%s: the chunk's squared crossings %llu, its samples' one by one %llu", e->name,
          (unsigned long long)chunk->counts.crossings_squared, (unsigned long long)squares);
}

/* A profile on knots z_k = k / (n - 1) with mu from `mu`, and segments at every `every`-th
 * knot, each with majorant `scale` times its largest mu (0 where mu is 0 throughout) and
 * its mean as control (which an estimator without one, delta, must not get: the driver
 * hands it (mu - control) / rate, as an image run with --control none does). */
static void segmented_profile(struct profile *p, const double *mu, int n, int every, double scale)
{
    double z[64], b[64], rate[64], control[64];
    for (int k = 0; k < n; k++)
        z[k] = (double)k / (n - 1);
    profile_from_knots(p, "segments", z, mu, n);
    int m = 0;
    for (int k = 0; k + every < n; k += every)
        b[m++] = z[k];
    b[m] = 1.0;
    for (int i = 0; i < m; i++)
        rate[i] = control[i] = 0.0;
    profile_set_segments(p, m, b, rate, control);
    for (int i = 0; i < m; i++) {
        double lo, hi;
        segment_mu_range(p, i, &lo, &hi);
        p->segment_rate[i] = scale * hi;
        p->segment_control[i] = segment_moment(p, i, 0.0, 1) / (b[i + 1] - b[i]);
    }
}

/* int_0^z mu, exact for a piecewise-linear mu (the trapezoid rule on its knots). */
static double depth_to(const struct profile *p, double z)
{
    double depth = 0.0;
    for (int k = 0; k + 1 < p->knot_count && p->knot_z[k] < z; k++) {
        double a = p->knot_z[k], b = fmin(p->knot_z[k + 1], z);
        double mu_b = p->knot_g[k] + (p->knot_g[k + 1] - p->knot_g[k]) * (b - a) /
                                         (p->knot_z[k + 1] - p->knot_z[k]);
        depth += 0.5 * (p->knot_g[k] + mu_b) * (b - a) * p->scale;
    }
    return depth;
}

/* The expectations computed from the segments alone, crossings and placements: through
 * (RRT tracking), uniform (Poisson) and absorbed (delta), the last's placements int rate T
 * by composite Simpson. */
static void direct_steps(const struct profile *p, struct segment_steps out[3])
{
    for (int k = 0; k < 3; k++)
        out[k] = (struct segment_steps){0.0, 0.0, 0.0};
    for (int i = 0; i < p->segment_count; i++) {
        double a = p->segment_z[i], b = p->segment_z[i + 1], r = p->segment_rate[i];
        out[0].crossings += 1.0;
        out[0].placements += r * (b - a);
        out[1].crossings += i * r * (b - a);
        out[1].placements += r * (b - a);
        out[2].crossings += exp(-depth_to(p, b));
        const int n = 2000; /* Simpson's error: far below the 1e-9 asked */
        double h = (b - a) / n, sum = 0.0;
        for (int k = 0; k <= n; k++)
            sum += (k == 0 || k == n ? 1 : k % 2 ? 4 : 2) * exp(-depth_to(p, a + k * h));
        out[2].placements += r * sum * h / 3.0;
    }
}

/* What CHUNKS chunks of a configuration measured: the walk's crossings and placements per
 * sample and the estimate's mean, each with its standard error (from the spread of chunk
 * totals), the sample variance, and the closed forms. */
struct measured {
    double steps[2], steps_se[2], mean, mean_se, variance;
    /* A sample's crossings: their variance (the mean of the chunks' sample variances, from
     * the chunk's counted squares) and its se from those variances' spread. */
    double crossings_variance, crossings_variance_se;
    double measured_relsd; /* of the sample variance, from the sample's fourth moment */
    struct estimator_reference reference;
};

/* Runs CHUNKS chunks of the configuration with the instrumented driver. */
static void measure(const struct estimator *e, chunk_function run_chunk, const struct profile *p,
                    const double *params, unsigned sampling, struct measured *out)
{
    struct run_definition run = {0};
    run.estimator = e;
    run.profile = *p;
    memcpy(run.fixed, params, sizeof run.fixed);
    run.plane = (struct plane){.width = 1, .height = 1, .has_y = e->y_param >= 0};
    run.plane.x = (struct axis_range){run.fixed[e->x_param], run.fixed[e->x_param]};
    if (e->y_param >= 0)
        run.plane.y = (struct axis_range){run.fixed[e->y_param], run.fixed[e->y_param]};
    run.tile = (struct tile){0, 1, 0, 1};
    run.sampling = sampling;
    run.precision = PRECISION_DOUBLE;
    run.seed = 7;
    run.stream = estimator_id(e);
    run.samples = run.sample_end = (uint64_t)CHUNKS * TL_CHUNK_SAMPLES;
    run.max_lookups = UINT64_C(1) << 40;
    struct run_setup setup;
    run_setup_build(&setup, &run, 1);
    struct config_class classes[2];
    config_classes_build(classes, &setup);
    const struct config_class *c = classes[0].count ? &classes[0] : &classes[1];
    const tl_config *record = (const tl_config *)c->records;
    tl_profile profile = tl_profile_at(p->kind, record->knot_count, record->segment_count,
                                       (const tl_real *)c->profile + record->profile_first, NULL);
    const struct config_setup *config = &setup.configs[0];
    double scale = exp(config->log_scale), n = (double)CHUNKS * TL_CHUNK_SAMPLES;
    double steps[2] = {0.0}, step_squares[2] = {0.0}, mean = 0.0, mean_squares = 0.0;
    double d[4] = {0.0};
    double finite = 0.0, chunk_variances = 0.0, chunk_variance_squares = 0.0;
    for (int k = 0; k < CHUNKS; k++) {
        tl_chunk chunk;
        walk_counts[0] = walk_counts[1] = 0;
        run_chunk(&chunk, record, &profile, setup.poisson.words, run.seed, run.stream, sampling,
                  (tl_u64)k * TL_CHUNK_SAMPLES, TL_CHUNK_SAMPLES);
        finite += chunk.counts.count;
        /* The chunk's own count of crossings is the walk's. */
        CHECK(chunk.counts.crossings == (tl_u64)walk_counts[0],
              "%s: the chunk counted %llu crossings where the walk made %ld", e->name,
              (unsigned long long)chunk.counts.crossings, walk_counts[0]);
        for (int j = 0; j < 2; j++) {
            double per_sample = (double)walk_counts[j] / TL_CHUNK_SAMPLES;
            steps[j] += per_sample;
            step_squares[j] += per_sample * per_sample;
        }
        if (k == 0)
            check_crossing_squares(e, run_chunk, record, &profile, &run, &setup, sampling, &chunk);
        double c = (double)chunk.counts.crossings, size = TL_CHUNK_SAMPLES;
        double chunk_variance =
            ((double)chunk.counts.crossings_squared - c * c / size) / (size - 1);
        chunk_variances += chunk_variance;
        chunk_variance_squares += chunk_variance * chunk_variance;
        double chunk_mean = scale * (record->shift + chunk.sum[0] / TL_CHUNK_SAMPLES);
        mean += chunk_mean;
        mean_squares += chunk_mean * chunk_mean;
        for (int j = 0; j < 4; j++)
            d[j] += chunk.sum[j];
    }
    CHECK(finite == n, "%s: %.0f samples had no finite weight", e->name, n - finite);
    for (int j = 0; j < 2; j++) {
        out->steps[j] = steps[j] / CHUNKS;
        out->steps_se[j] = sqrt(
            fmax(step_squares[j] / CHUNKS - out->steps[j] * out->steps[j], 0.0) / (CHUNKS - 1));
    }
    out->crossings_variance = chunk_variances / CHUNKS;
    out->crossings_variance_se = sqrt(
        fmax(chunk_variance_squares / CHUNKS - out->crossings_variance * out->crossings_variance,
             0.0) /
        (CHUNKS - 1));
    out->mean = mean / CHUNKS;
    out->mean_se = sqrt(fmax(mean_squares / CHUNKS - out->mean * out->mean, 0.0) / (CHUNKS - 1));
    double o = d[0] / n, m2 = d[1] / n - o * o; /* central moments of d, about its mean o */
    double m4 = d[3] / n - 4.0 * o * d[2] / n + 6.0 * o * o * d[1] / n - 3.0 * o * o * o * o;
    out->variance = scale * scale * m2 * n / (n - 1.0);
    out->measured_relsd = sqrt(fmax(m4 - m2 * m2 * (n - 3.0) / (n - 1.0), 0.0) / n) / m2;
    out->reference = config->reference;
    config_classes_free(classes);
    run_setup_free(&setup);
}

/* The estimate against its closed forms: the mean within 5 standard errors, and the sample
 * variance within 5 sd where it is close to normal, its sd predicted by the closed forms or,
 * where they have no fourth moment, by the sample's (as tests/check_plane.c does). */
static void check_estimate(const char *name, const char *walk, const struct measured *m)
{
    const struct estimator_reference *r = &m->reference;
    CHECK(fabs(m->mean - r->mean) <= 5.0 * m->mean_se,
          "%s, %s: the mean is %.8g +- %.2g, its closed form %.8g", name, walk, m->mean, m->mean_se,
          r->mean);
    double relsd = isnan(r->relsd_variance) ? m->measured_relsd : r->relsd_variance;
    if (relsd < 0.1 && isfinite(r->variance))
        CHECK(fabs(m->variance - r->variance) <= 5.0 * relsd * r->variance,
              "%s, %s: the variance is %.8g, its closed form %.8g (relsd %.2g)", name, walk,
              m->variance, r->variance, relsd);
}

/* A walk to check: its estimator, sampling, whether its segments keep their mean controls
 * (else 0, as for an estimator without one), whether it needs bounding majorants, which of
 * direct_steps' sums it must equal (-1: none), and its steps where it takes them. */
struct walk_case {
    const char *estimator;
    chunk_function run_chunk;
    unsigned sampling;
    int controls, bounding, direct, steps;
    const char *walk;
};

/* The case's parameters: each one's default, the case's steps, p_z 0.5, and on the segments
 * the process's rate and control depths. */
static void case_params(const struct estimator *e, const struct walk_case *w,
                        const struct profile *p, double params[ESTIMATOR_MAX_PARAMS])
{
    for (int i = 0; i < ESTIMATOR_MAX_PARAMS; i++)
        params[i] = i < e->param_count ? e->params[i].default_lo : 0.0;
    int steps = estimator_param_index(e, "steps"), p_z = estimator_param_index(e, "p_z");
    if (steps >= 0)
        params[steps] = w->steps;
    if (p_z >= 0)
        params[p_z] = 0.5;
    estimator_segment_params(e, p, params);
}

static void check_walks(const char *name, const double *mu, int n, int every, double scale)
{
    static const struct walk_case cases[] = {
        {"rrt", tl_rrt_run_chunk, TL_SAMPLING_TRACKING, 1, 0, 0, 0, "rrt tracking"},
        {"rrt", tl_rrt_run_chunk, TL_SAMPLING_POISSON, 1, 0, 1, 0, "rrt poisson"},
        {"delta", tl_delta_run_chunk, TL_SAMPLING_TRACKING, 0, 1, 2, 0, "delta tracking"},
        /* Without controls and with bounding majorants weighted delta tracking is delta
         * tracking; with them it is absorbed at its own rate. */
        {"weighted-delta", tl_weighted_delta_run_chunk, TL_SAMPLING_TRACKING, 0, 1, 2, 0,
         "weighted delta tracking, no control"},
        {"weighted-delta", tl_weighted_delta_run_chunk, TL_SAMPLING_TRACKING, 1, 0, -1, 0,
         "weighted delta tracking, mean controls"},
        /* Next flight walks the whole ray, as RRT does. */
        {"next-flight", tl_next_flight_run_chunk, TL_SAMPLING_TRACKING, 1, 0, 0, 0,
         "next-flight tracking"},
        /* The power series' Poisson orders are RRT's Poisson points; its cmf orders are its
         * own points, uniform in the majorant's depth. */
        {"power-series", tl_power_series_run_chunk, TL_SAMPLING_POISSON, 1, 0, 1, 0,
         "power series, poisson"},
        {"power-series", tl_power_series_run_chunk, TL_SAMPLING_OWN, 1, 0, -1, 0,
         "power series, cmf"},
        /* Ray marching's combs in the majorant's depth: of 16 steps, and of one, whose
         * points are independent. */
        {"ray-marching", tl_ray_marching_run_chunk, TL_SAMPLING_OWN, 0, 1, -1, 16,
         "ray marching, 16 steps"},
        {"ray-marching", tl_ray_marching_run_chunk, TL_SAMPLING_OWN, 0, 1, -1, 1,
         "ray marching, 1 step"},
        /* The jackknife's two combs, of which the second walks from 0 again from two steps on. */
        {"jackknife", tl_jackknife_run_chunk, TL_SAMPLING_OWN, 0, 1, -1, 16, "jackknife, 16 steps"},
        {"jackknife", tl_jackknife_run_chunk, TL_SAMPLING_OWN, 0, 1, -1, 1, "jackknife, 1 step"},
        /* Unbiased ray marching's 1 + K combs (p_z 0.5) on the ray's support. */
        {"unbiased-ray-marching", tl_unbiased_ray_marching_run_chunk, TL_SAMPLING_OWN, 0, 0, -1, 16,
         "unbiased ray marching, 16 steps"},
        {"unbiased-ray-marching", tl_unbiased_ray_marching_run_chunk, TL_SAMPLING_OWN, 0, 0, -1, 1,
         "unbiased ray marching, 1 step"},
    };
    struct profile p;
    segmented_profile(&p, mu, n, every, scale);
    struct estimator_context ctx = {&p, exp(-p.depth)};
    struct segment_steps direct[3];
    double means[64];
    direct_steps(&p, direct);
    memcpy(means, p.segment_control, (size_t)p.segment_count * sizeof *means);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const struct walk_case *w = &cases[c];
        const struct estimator *e = estimator_find(w->estimator);
        if (w->bounding && scale < 1.0)
            continue; /* delta on segments needs bounding majorants */
        for (int i = 0; i < p.segment_count; i++)
            p.segment_control[i] = w->controls ? means[i] : 0.0;
        double params[ESTIMATOR_MAX_PARAMS];
        case_params(e, w, &p, params);
        struct segment_steps steps = estimator_segment_steps(e, &ctx, params, w->sampling);
        double predicted[2] = {steps.crossings, steps.placements};
        struct measured m;
        measure(e, w->run_chunk, &p, params, w->sampling, &m);
        for (int j = 0; j < 2; j++) {
            const char *kind = j ? "placements" : "crossings";
            if (w->direct >= 0) {
                double sum = j ? direct[w->direct].placements : direct[w->direct].crossings;
                CHECK(fabs(predicted[j] - sum) <= 1e-9 * sum,
                      "%s, %s: the host expects %.15g %s, the segments' sum is %.15g", name,
                      w->walk, predicted[j], kind, sum);
            }
            /* And the se below 1% of the count (of one step where the count is below one):
             * 5 se is then a sharp check. RRT's crossings, every segment once, have se 0. */
            CHECK(fabs(m.steps[j] - predicted[j]) <= 5.0 * m.steps_se[j] &&
                      m.steps_se[j] < 0.01 * fmax(predicted[j], 1.0),
                  "%s, %s: the kernel's walk made %.6g +- %.2g %s per sample, predicted %.6g", name,
                  w->walk, m.steps[j], m.steps_se[j], kind, predicted[j]);
        }
        /* The crossings' variance where the host derives it (core/segments.h): within 5 se of
         * the chunks' mean sample variance, exactly 0 where the count is fixed. */
        if (!isnan(steps.crossings_variance))
            CHECK(steps.crossings_variance == 0.0
                      ? m.crossings_variance == 0.0
                      : fabs(m.crossings_variance - steps.crossings_variance) <=
                                5.0 * m.crossings_variance_se &&
                            m.crossings_variance_se < 0.02 * steps.crossings_variance,
                  "%s, %s: a sample's crossings vary by %.6g +- %.2g, predicted %.6g", name,
                  w->walk, m.crossings_variance, m.crossings_variance_se, steps.crossings_variance);
        check_estimate(name, w->walk, &m);
    }
    profile_free(&p);
}

int main(void)
{
    /* A zero stretch (one segment of majorant 0), a peak and a tail; depth about 1.2. */
    static const double bumps[21] = {0.2, 0.4, 0.9, 1.6, 1.1, 0.6, 0.0, 0.0, 0.0, 0.0, 0.5,
                                     2.4, 3.0, 2.2, 1.0, 0.7, 0.9, 1.3, 0.8, 0.3, 0.1};
    check_walks("6 segments", bumps, 21, 3, 1.0);
    check_walks("6 loose segments", bumps, 21, 3, 2.5);
    check_walks("6 segments below mu", bumps, 21, 3, 0.6); /* RRT only */
    /* Many short segments, as a fine grid gives: each knot interval one; depth about 3. */
    double many[41];
    for (int k = 0; k < 41; k++)
        many[k] = 3.0 * (1.0 + sin(0.7 * k)) * (k % 9 == 4 ? 0.0 : 1.0);
    check_walks("40 segments", many, 41, 1, 1.0);
    return check_summary();
}
