#include "cli/advise_calibrate.h"

#include "cli/cost_fit.h"
#include "cli/image_measurement.h"
#include "cli/run_request.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
    CALIBRATION_REPEAT = 3,
    PROFILE_SAMPLES = 1 << 22, /* a profile's calibration plane, in all */
    IMAGE_SAMPLES = 16384,     /* per ray of a volume's calibration image */
    /* A volume's c0 and c1: the lookups per sample of the calibration image's two runs
     * differ by this factor. On the cloud a tracking sample of one ray looks up mu some 4
     * times at mubar = the largest voxel, so that a factor 2 left the difference of the
     * two times (c1 x 4 lookups) within the noise of a shared machine. */
    LOOKUP_FACTOR = 4,
    SEGMENT_CELLS = 32, /* c2's grid: some 32 segments per sample, less than one lookup */
    /* c3's: the same grid at this majorant scale, whose walk places some 16 times the points
     * it places at scale 1 and crosses the same segments (the crossings of RRT's walk, every
     * segment once, and of delta's, the ends it survives to, do not depend on the scale). */
    PLACEMENT_SCALE = 16,
};

/* A volume's calibration image (build_calibration_image), as options. */
static const struct {
    const char *volume, *view, *density_scale, *size;
} IMAGE = {"cloud", "+z", "4", "16x16"};

/* Test hook (tests/advise.sh, tests/advise_volume.sh): TRACKLAB_TEST_QUICK_CALIBRATION
 * times each workload once at an eighth of its samples. Those tests check what a
 * calibration times, keeps and uses, never how near its terms come (a loaded machine
 * decides that), and the full workloads were most of their time. */
static int quick_calibration(void)
{
    return getenv("TRACKLAB_TEST_QUICK_CALIBRATION") != NULL;
}

static int calibration_repeats(void)
{
    return quick_calibration() ? 1 : CALIBRATION_REPEAT;
}

static int calibration_samples(int samples)
{
    return quick_calibration() ? samples / 8 : samples;
}

/* The model through two timings that differ in lookups per sample, `dear` with more than
 * `cheap`. Where timing noise swamped their difference (a fit not positive), all of dear's
 * time goes to its lookups. */
static struct cost_model positive_fit(const struct estimator *e, const struct plane_timing *dear,
                                      const struct plane_timing *cheap)
{
    struct cost_model c = cost_model_fit(dear, cheap);
    if (c.per_sample >= 0.0 && c.per_lookup > 0.0)
        return c;
    double per_lookup = dear->seconds / dear->lookups;
    fprintf(stderr,
            "tracklab: warning: %s's cost fit was not positive (%.3g ns per sample, %.3g per "
            "lookup); taking %.3g ns per lookup and nothing per sample (advise --recalibrate "
            "measures it again)\n",
            e->name, 1e9 * c.per_sample, 1e9 * c.per_lookup, 1e9 * per_lookup);
    return (struct cost_model){0.0, per_lookup, NAN, NAN};
}

/* bench's cost model on bench's workload (bump, T = 0.05) on a smaller plane: at most 64x64
 * of the default axes, 2^22 samples in all, against the plane of half its x range, the two
 * timed in turns. */
static void calibrate_profile(const struct parsed_args *args, const struct estimator *e,
                              const struct cl_target *target, struct calibration *out)
{
    struct parsed_args a = *args;
    a.value[OPT_PROFILE] = "bump";
    a.value[OPT_VOLUME] = a.value[OPT_VIEW] = a.value[OPT_RAY] = a.value[OPT_DENSITY_SCALE] = NULL;
    a.value[OPT_FILTER] = NULL;
    a.value[OPT_TRANSMITTANCE] = "0.05";
    const struct estimator_param *x = &e->params[e->x_param];
    int width = x->integer ? (int)fmin(x->default_hi - x->default_lo + 1, 64) : 64;
    int height = e->y_param >= 0 ? 64 : 1;
    char size[32], samples[32];
    snprintf(size, sizeof size, "%dx%d", width, height);
    snprintf(samples, sizeof samples, "%d",
             calibration_samples(PROFILE_SAMPLES) / (width * height));
    a.value[OPT_SIZE] = size;
    a.value[OPT_SAMPLES] = samples;
    static struct run_request calibration;
    struct run_defaults defaults = {e->name, "bump", 0.05, 1024, 0, 0};
    run_request_build(&calibration, &a, &defaults);
    struct run_definition half_run = half_x_plane(&calibration.run);
    struct run_setup full, half;
    run_setup_build(&full, &calibration.run, target->has_fp64);
    run_setup_build(&half, &half_run, target->has_fp64);
    const struct run_setup *setups[] = {&full, &half};
    struct plane_timing timing[2];
    time_setups(setups, 2, target, &calibration.variant, calibration_repeats(), NULL, timing);
    for (int k = 0; k < 2; k++)
        timing[k] = timing_on_device(timing[k]); /* what the model predicts (cli/advise.h) */
    run_setup_free(&full);
    run_setup_free(&half);
    snprintf(out->timed, sizeof out->timed, "%.64s at T = %g: a %s plane and its half x range",
             calibration.run.profile.name, run_transmittance(&calibration.run), size);
    run_request_free(&calibration);
    out->model = positive_fit(e, &timing[0], &timing[1]);
}

/* A volume's calibration image: the built-in cloud at density scale 4, 16x16 rays (164 of
 * them meet density), IMAGE_SAMPLES samples each, the mean control where the estimator takes one,
 * on a majorant grid of `cells`, and the x parameter at x_value (NULL: the image run's
 * default). The built-in rather than the advised volume: the cache keeps one model per
 * device, estimator and medium kind, not per volume, so the model must mean the same
 * whichever volume came first, on every machine; and this image takes a second or two,
 * where an advised image may hold 1024 rays of a large file. */
static void build_calibration_image(const struct parsed_args *args, const struct estimator *e,
                                    const char *cells, const char *scale, const char *x_value,
                                    const struct cl_target *target, struct image_measurement *m)
{
    struct parsed_args a = *args;
    a.value[OPT_PROFILE] = a.value[OPT_RAY] = a.value[OPT_TRANSMITTANCE] = NULL;
    a.value[OPT_VOLUME] = IMAGE.volume;
    a.value[OPT_VIEW] = IMAGE.view;
    a.value[OPT_DENSITY_SCALE] = IMAGE.density_scale;
    a.value[OPT_SIZE] = IMAGE.size;
    static char samples[32]; /* the measurement may keep the options */
    snprintf(samples, sizeof samples, "%d", calibration_samples(IMAGE_SAMPLES));
    a.value[OPT_SAMPLES] = samples;
    a.value[OPT_MAJORANT_GRID] = cells;
    a.value[OPT_MAJORANT_SCALE] = scale;
    a.value[OPT_CONTROL] = estimator_param_index(e, "mu_c") >= 0 ? "mean" : NULL;
    a.value[option_for_param(e->params[e->x_param].name)] = x_value; /* args fix no other */
    struct run_defaults defaults = {e->name, NULL, 0.0, 0, 0, 0};    /* --samples is given */
    image_measurement_build(m, &a, &defaults, target);
}

/* A calibration image's timing, of the rays that run: those that miss density the host
 * fills in, so the timing's own count of samples, which has them, would spread c0 over
 * rays that a prediction does not charge it for. steps: of the segment walk, as the
 * closed forms expect them (core/segments.h). */
struct image_timing {
    struct plane_timing timing;
    struct segment_steps steps;
};

/* The images' kernels timed in turns (cli/cost_fit.h), and then freed. */
static void time_calibration_images(struct image_measurement *images, int count,
                                    const struct estimator *e, const struct cl_target *target,
                                    struct image_timing *out)
{
    const struct run_setup *setups[4];
    struct plane_timing timing[4];
    for (int k = 0; k < count; k++)
        setups[k] = &images[k].setup;
    time_setups(setups, count, target, &images[0].request.variant, calibration_repeats(), NULL,
                timing);
    for (int k = 0; k < count; k++) {
        const struct run_definition *run = &images[k].request.run;
        double n = (double)run->samples;
        out[k] = (struct image_timing){timing_on_device(timing[k]), {0.0, 0.0, 0.0}};
        out[k].timing.samples = 0.0;
        for (int i = 0; i < images[k].setup.count; i++) {
            const struct config_setup *c = &images[k].setup.configs[i];
            if (c->empty)
                continue;
            out[k].timing.samples += n;
            struct segment_steps steps =
                estimator_segment_steps(e, &c->context, c->params, run->sampling);
            out[k].steps.crossings += n * steps.crossings;
            out[k].steps.placements += n * steps.placements;
        }
        image_measurement_free(&images[k]);
    }
}

/* The x parameter's value with about LOOKUP_FACTOR times (or 1 / LOOKUP_FACTOR times) the
 * lookups of x: that multiple of x where its range allows, else that fraction. */
static double other_x(const struct estimator *e, double x)
{
    const struct estimator_param *p = &e->params[e->x_param];
    double other = LOOKUP_FACTOR * x <= p->max ? LOOKUP_FACTOR * x : x / LOOKUP_FACTOR;
    return p->integer ? floor(other) : other;
}

/* A walk term fitted: positive and finite, else (timing noise swamped it) nothing, with a
 * warning. */
static double positive_term(const struct estimator *e, const char *name, double seconds)
{
    if (seconds > 0.0 && isfinite(seconds))
        return seconds;
    fprintf(stderr,
            "tracklab: warning: %s's segment walk measured no time per %s beyond its lookups "
            "(%.3g ns); taking nothing per %s (advise --recalibrate measures it again)\n",
            e->name, name, 1e9 * seconds, name);
    return 0.0;
}

/* The walk's terms from the calibration image on SEGMENT_CELLS^3 cells at majorant scales 1
 * and PLACEMENT_SCALE (fine[0], fine[1]) against `one`, the image on one cell, which walks
 * no segments: the samples, and with them c0, are the same, so each grid image's time beyond
 * one's and beyond c1 x its extra lookups is c2 x its crossings + c3 x its placements. The
 * scales' difference, whose crossings are (about) the same and whose placements grow, gives
 * c3; then one cell against scale 1, which mostly crosses, gives c2. Only the terms that are
 * NaN in *c are fitted (a known c2 leaves `one` unused). */
static void walk_fit(const struct estimator *e, const struct image_timing *one,
                     const struct image_timing fine[2], struct cost_model *c)
{
    double extra[2], x[2], p[2];
    for (int k = 0; k < 2; k++) {
        extra[k] = fine[k].timing.seconds - one->timing.seconds -
                   c->per_lookup * (fine[k].timing.lookups - one->timing.lookups);
        x[k] = fine[k].steps.crossings;
        p[k] = fine[k].steps.placements;
    }
    if (isnan(c->per_crossing)) {
        double det = x[0] * p[1] - x[1] * p[0];
        double c2 = isnan(c->per_placement) ? (extra[0] * p[1] - extra[1] * p[0]) / det
                                            : (extra[0] - c->per_placement * p[0]) / x[0];
        if (isnan(c->per_placement))
            c->per_placement =
                positive_term(e, "segment placement", (x[0] * extra[1] - x[1] * extra[0]) / det);
        c->per_crossing = positive_term(e, "segment crossing", c2);
    } else if (isnan(c->per_placement)) {
        c->per_placement =
            positive_term(e, "segment placement",
                          (extra[1] - extra[0] - c->per_crossing * (x[1] - x[0])) / (p[1] - p[0]));
    }
}

/* What calibrate_volume times, for the advice's note. */
static void describe_volume_calibration(const struct estimator *e, int base, int walk,
                                        int grid_lookup, double x, double other,
                                        struct calibration *out)
{
    int length = snprintf(out->timed, sizeof out->timed,
                          "%s view %s, %s rays at density scale %s%s", IMAGE.volume, IMAGE.view,
                          IMAGE.size, IMAGE.density_scale, grid_lookup ? " with grid lookups" : "");
    if (base)
        length += snprintf(out->timed + length, sizeof out->timed - (size_t)length,
                           ": %s %.4g and %.4g", e->params[e->x_param].name, x, other);
    if (walk)
        snprintf(out->timed + length, sizeof out->timed - (size_t)length,
                 "%s on %d^3 cells at majorant scales 1 and %d%s", base ? ", and" : ":",
                 SEGMENT_CELLS, PLACEMENT_SCALE,
                 e->params[e->x_param].integer ? " (the latter at the other steps)" : "");
}

/* c0 and c1 from the calibration image on one cell at two values of the x parameter (mubar,
 * or the steps of a comb) LOOKUP_FACTOR apart, which change the lookups per sample and not
 * the samples; then, for an estimator on segments, c2 and c3 (walk_fit) from the image on a
 * grid at two majorant scales (an estimator whose x is a count, whose placements the scale
 * does not change, takes the other steps there too) against those. The images take turns
 * on the device, so that a change of its other load between them does not land on one
 * term. The terms of `known` that are not NaN are kept, and only what the others need is
 * timed. */
static void calibrate_volume(const struct parsed_args *args, const struct estimator *e,
                             const struct cl_target *target, const struct cost_model *known,
                             struct calibration *out)
{
    struct cost_model model = known ? *known : (struct cost_model){NAN, NAN, NAN, NAN};
    int base = isnan(model.per_sample) || isnan(model.per_lookup);
    int walk = e->segments && !cost_model_prices_walk(&model);
    int one = base || (walk && isnan(model.per_crossing)); /* the one-cell image at x */
    struct image_measurement images[4];
    struct image_timing timing[4];
    int count = 0, at_one = -1, at_other = -1, at_fine = -1;
    build_calibration_image(args, e, "1", NULL, NULL, target, &images[0]);
    double x = images[0].request.run.fixed[e->x_param], other = other_x(e, x);
    int grid_lookup = images[0].request.run.grid_lookup; /* --lookup, as args give it */
    char other_text[32], cells[16], scale[16];
    snprintf(other_text, sizeof other_text, "%.17g", other);
    snprintf(cells, sizeof cells, "%d", SEGMENT_CELLS);
    snprintf(scale, sizeof scale, "%d", PLACEMENT_SCALE);
    if (one)
        at_one = count++;
    else
        image_measurement_free(&images[0]);
    if (base)
        build_calibration_image(args, e, "1", NULL, other_text, target,
                                &images[at_other = count++]);
    if (walk) {
        at_fine = count;
        build_calibration_image(args, e, cells, NULL, NULL, target, &images[count++]);
        build_calibration_image(args, e, cells, scale,
                                e->params[e->x_param].integer ? other_text : NULL, target,
                                &images[count++]);
    }
    describe_volume_calibration(e, base, walk, grid_lookup, x, other, out);
    time_calibration_images(images, count, e, target, timing);
    if (base) {
        int dear = timing[at_other].timing.lookups > timing[at_one].timing.lookups;
        struct cost_model fit = positive_fit(e, &timing[dear ? at_other : at_one].timing,
                                             &timing[dear ? at_one : at_other].timing);
        model.per_sample = fit.per_sample;
        model.per_lookup = fit.per_lookup;
    }
    if (walk) {
        struct image_timing none = {.steps = {0.0, 0.0, 0.0}}; /* unused: c2 known */
        walk_fit(e, at_one >= 0 ? &timing[at_one] : &none, &timing[at_fine], &model);
    }
    out->model = model;
}

void advise_calibrate(const struct parsed_args *args, const struct estimator *e,
                      enum cost_medium medium, const struct cl_target *target,
                      const struct cost_model *known, struct calibration *out)
{
    if (medium != COST_PROFILE) /* the calibration image takes --lookup from args */
        calibrate_volume(args, e, target, known, out);
    else
        calibrate_profile(args, e, target, out);
}
