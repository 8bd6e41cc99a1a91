#include "cli/advise_calibrate.h"

#include "cli/cost_fit.h"
#include "cli/image_measurement.h"
#include "cli/run_request.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

enum {
    CALIBRATION_REPEAT = 3,
    /* A volume's c0 and c1: the lookups per sample of the calibration image's two runs
     * differ by this factor. On the cloud a tracking sample of one ray looks up mu some 4
     * times at mubar = the largest voxel, so that a factor 2 left the difference of the
     * two times (c1 x 4 lookups) within the noise of a shared machine. */
    LOOKUP_FACTOR = 4,
    SEGMENT_CELLS = 32, /* c2's grid: some 32 segments per sample, less than one lookup */
};

/* The model through two timings of the same samples, `dear` with more lookups than `cheap`.
 * Where timing noise swamped their difference (a fit not positive), all of dear's time goes
 * to its lookups. */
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
    return (struct cost_model){0.0, per_lookup, NAN};
}

/* bench's cost model on bench's workload (bump, T = 0.05) on a smaller plane: at most 64x64
 * of the default axes, 2^22 samples in all, against the plane of half its x range. */
static void calibrate_profile(const struct parsed_args *args, const struct estimator *e,
                              const struct cl_target *target, struct calibration *out)
{
    struct parsed_args a = *args;
    a.value[OPT_PROFILE] = "bump";
    a.value[OPT_VOLUME] = a.value[OPT_VIEW] = a.value[OPT_RAY] = a.value[OPT_DENSITY_SCALE] = NULL;
    a.value[OPT_TRANSMITTANCE] = "0.05";
    const struct estimator_param *x = &e->params[e->x_param];
    int width = x->integer ? (int)fmin(x->default_hi - x->default_lo + 1, 64) : 64;
    int height = e->y_param >= 0 ? 64 : 1;
    char size[32], samples[32];
    snprintf(size, sizeof size, "%dx%d", width, height);
    snprintf(samples, sizeof samples, "%d", (1 << 22) / (width * height));
    a.value[OPT_SIZE] = size;
    a.value[OPT_SAMPLES] = samples;
    static struct run_request calibration;
    struct run_defaults defaults = {e->name, "bump", 0.05, 1024, 0, 0};
    run_request_build(&calibration, &a, &defaults);
    struct plane_timing full =
        time_plane(&calibration.run, target, &calibration.variant, CALIBRATION_REPEAT, NULL);
    struct run_definition half_run = half_x_plane(&calibration.run);
    struct plane_timing half =
        time_plane(&half_run, target, &calibration.variant, CALIBRATION_REPEAT, NULL);
    snprintf(out->timed, sizeof out->timed, "%.64s at T = %g: a %s plane and its half x range",
             calibration.run.profile.name, run_transmittance(&calibration.run), size);
    run_request_free(&calibration);
    out->model = positive_fit(e, &full, &half);
}

/* A volume's calibration image: the built-in cloud at density scale 4, 16x16 rays (164 of
 * them meet density), 16384 samples each, the mean control where the estimator takes one,
 * on a majorant grid of `cells`, and the x parameter at x_value (NULL: the image run's
 * default). The built-in rather than the advised volume: the cache keeps one model per
 * device, estimator and medium kind, not per volume, so the model must mean the same
 * whichever volume came first, on every machine; and this image takes 1 to 3 s, where an
 * advised image may hold 1024 rays of a large file. */
struct image_timing {
    struct plane_timing timing; /* of the rays that run (those that miss density do not) */
    double steps;   /* of the segment walk, as the closed forms expect them (core/segments.h) */
    double x;       /* the x parameter it ran at */
    char image[96]; /* "cloud view +z, 16x16 rays at density scale 4" */
};

static struct image_timing time_calibration_image(const struct parsed_args *args,
                                                  const struct estimator *e, const char *cells,
                                                  const char *x_value,
                                                  const struct cl_target *target)
{
    struct parsed_args a = *args;
    a.value[OPT_PROFILE] = a.value[OPT_RAY] = a.value[OPT_TRANSMITTANCE] = NULL;
    a.value[OPT_VOLUME] = "cloud";
    a.value[OPT_VIEW] = "+z";
    a.value[OPT_DENSITY_SCALE] = "4";
    a.value[OPT_SIZE] = "16x16";
    a.value[OPT_MAJORANT_GRID] = cells;
    a.value[OPT_MAJORANT_SCALE] = NULL;
    a.value[OPT_CONTROL] = estimator_param_index(e, "mu_c") >= 0 ? "mean" : NULL;
    a.value[option_for_param(e->params[e->x_param].name)] = x_value; /* args fix no other */
    a.value[OPT_SAMPLES] = "16384";
    struct run_defaults defaults = {e->name, NULL, 0.0, 16384, 0, 0};
    struct image_measurement m;
    image_measure(&m, &a, &defaults, target, CALIBRATION_REPEAT);
    double n = (double)m.request.run.samples;
    struct image_timing t = {m.timing, 0.0, m.request.run.fixed[e->x_param], ""};
    snprintf(t.image, sizeof t.image, "%s view %s, %s rays at density scale %s",
             a.value[OPT_VOLUME], a.value[OPT_VIEW], a.value[OPT_SIZE], a.value[OPT_DENSITY_SCALE]);
    /* The timing counts the samples of empty rays too, which the host fills in and the
     * kernel never runs; a prediction pays c0 for the rays that meet density. */
    t.timing.samples = 0.0;
    for (int i = 0; i < m.setup.count; i++) {
        const struct config_setup *c = &m.setup.configs[i];
        if (c->empty)
            continue;
        t.timing.samples += n;
        t.steps += n * estimator_segment_steps(e, &c->context, c->params, m.request.run.sampling);
    }
    image_measurement_free(&m);
    return t;
}

/* The x parameter's value with about LOOKUP_FACTOR times (or 1 / LOOKUP_FACTOR times) the
 * lookups of x: that multiple of x where its range allows, else that fraction. */
static void other_x(const struct estimator *e, double x, char *text, size_t size)
{
    const struct estimator_param *p = &e->params[e->x_param];
    double other = LOOKUP_FACTOR * x <= p->max ? LOOKUP_FACTOR * x : x / LOOKUP_FACTOR;
    snprintf(text, size, "%.17g", p->integer ? floor(other) : other);
}

/* The per-segment term, for an estimator that runs on segments: the calibration image on a
 * grid of SEGMENT_CELLS^3 = 32^3 cells, whose walk crosses some 32 segments per sample and looks up
 * mu less than once, against `one`, the same image on one cell. Their difference in time beyond c1
 * x their difference in lookups, over the segment steps, is the walk's: the samples, and
 * with them c0, are the same. */
static double calibrate_segments(const struct parsed_args *args, const struct estimator *e,
                                 const struct cost_model *c, const struct image_timing *one,
                                 const struct cl_target *target)
{
    char cells[16];
    snprintf(cells, sizeof cells, "%d", SEGMENT_CELLS);
    struct image_timing fine = time_calibration_image(args, e, cells, NULL, target);
    double per_segment = (fine.timing.seconds - one->timing.seconds -
                          c->per_lookup * (fine.timing.lookups - one->timing.lookups)) /
                         fine.steps;
    if (per_segment > 0.0 && isfinite(per_segment))
        return per_segment;
    fprintf(stderr,
            "tracklab: warning: %s's segment walk measured no time beyond its lookups (%.3g ns "
            "per segment step); taking nothing per segment step (advise --recalibrate measures "
            "it again)\n",
            e->name, 1e9 * per_segment);
    return 0.0;
}

/* c0 and c1 from the calibration image on one cell at two values of the x parameter (mubar,
 * or the steps of a comb) LOOKUP_FACTOR apart, which change the lookups per sample and not
 * the samples; then c2, for an estimator on segments, against those. */
static void calibrate_volume(const struct parsed_args *args, const struct estimator *e,
                             const struct cl_target *target, struct calibration *out)
{
    struct image_timing base = time_calibration_image(args, e, "1", NULL, target);
    char x[32];
    other_x(e, base.x, x, sizeof x);
    struct image_timing other = time_calibration_image(args, e, "1", x, target);
    struct cost_model *c = &out->model;
    *c = other.timing.lookups > base.timing.lookups ? positive_fit(e, &other.timing, &base.timing)
                                                    : positive_fit(e, &base.timing, &other.timing);
    snprintf(out->timed, sizeof out->timed, "%s: %s %.4g and %.4g", base.image,
             e->params[e->x_param].name, base.x, other.x);
    if (!e->segments)
        return;
    c->per_segment = calibrate_segments(args, e, c, &base, target);
    snprintf(out->timed + strlen(out->timed), sizeof out->timed - strlen(out->timed),
             ", and on %d^3 cells", SEGMENT_CELLS);
}

void advise_calibrate(const struct parsed_args *args, const struct estimator *e,
                      enum cost_medium medium, const struct cl_target *target,
                      struct calibration *out)
{
    if (medium == COST_VOLUME)
        calibrate_volume(args, e, target, out);
    else
        calibrate_profile(args, e, target, out);
}
