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

/* A volume's calibration image (build_calibration_image), as options. */
static const struct {
    const char *volume, *view, *density_scale, *size, *samples;
} IMAGE = {"cloud", "+z", "4", "16x16", "16384"};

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
    return (struct cost_model){0.0, per_lookup, NAN};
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
    struct run_definition half_run = half_x_plane(&calibration.run);
    struct run_setup full, half;
    run_setup_build(&full, &calibration.run, target->has_fp64);
    run_setup_build(&half, &half_run, target->has_fp64);
    const struct run_setup *setups[] = {&full, &half};
    struct plane_timing timing[2];
    time_setups(setups, 2, target, &calibration.variant, CALIBRATION_REPEAT, NULL, timing);
    run_setup_free(&full);
    run_setup_free(&half);
    snprintf(out->timed, sizeof out->timed, "%.64s at T = %g: a %s plane and its half x range",
             calibration.run.profile.name, run_transmittance(&calibration.run), size);
    run_request_free(&calibration);
    out->model = positive_fit(e, &timing[0], &timing[1]);
}

/* A volume's calibration image: the built-in cloud at density scale 4, 16x16 rays (164 of
 * them meet density), 16384 samples each, the mean control where the estimator takes one,
 * on a majorant grid of `cells`, and the x parameter at x_value (NULL: the image run's
 * default). The built-in rather than the advised volume: the cache keeps one model per
 * device, estimator and medium kind, not per volume, so the model must mean the same
 * whichever volume came first, on every machine; and this image takes a second or two,
 * where an advised image may hold 1024 rays of a large file. */
static void build_calibration_image(const struct parsed_args *args, const struct estimator *e,
                                    const char *cells, const char *x_value,
                                    const struct cl_target *target, struct image_measurement *m)
{
    struct parsed_args a = *args;
    a.value[OPT_PROFILE] = a.value[OPT_RAY] = a.value[OPT_TRANSMITTANCE] = NULL;
    a.value[OPT_VOLUME] = IMAGE.volume;
    a.value[OPT_VIEW] = IMAGE.view;
    a.value[OPT_DENSITY_SCALE] = IMAGE.density_scale;
    a.value[OPT_SIZE] = IMAGE.size;
    a.value[OPT_SAMPLES] = IMAGE.samples;
    a.value[OPT_MAJORANT_GRID] = cells;
    a.value[OPT_MAJORANT_SCALE] = NULL;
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
    double steps;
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
    time_setups(setups, count, target, &images[0].request.variant, CALIBRATION_REPEAT, NULL,
                timing);
    for (int k = 0; k < count; k++) {
        const struct run_definition *run = &images[k].request.run;
        double n = (double)run->samples;
        out[k] = (struct image_timing){timing[k], 0.0};
        out[k].timing.samples = 0.0;
        for (int i = 0; i < images[k].setup.count; i++) {
            const struct config_setup *c = &images[k].setup.configs[i];
            if (c->empty)
                continue;
            out[k].timing.samples += n;
            out[k].steps += n * estimator_segment_steps(e, &c->context, c->params, run->sampling);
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

/* The per-segment term: `fine`, the calibration image on a grid of SEGMENT_CELLS^3 = 32^3
 * cells, whose walk crosses some 32 segments per sample and looks up mu less than once,
 * against `one`, the same image on one cell. Their difference in time beyond c1 x their
 * difference in lookups, over the segment steps, is the walk's: the samples, and with them
 * c0, are the same. */
static double per_segment_fit(const struct estimator *e, const struct cost_model *c,
                              const struct image_timing *one, const struct image_timing *fine)
{
    double per_segment = (fine->timing.seconds - one->timing.seconds -
                          c->per_lookup * (fine->timing.lookups - one->timing.lookups)) /
                         fine->steps;
    if (per_segment > 0.0 && isfinite(per_segment))
        return per_segment;
    fprintf(stderr,
            "tracklab: warning: %s's segment walk measured no time beyond its lookups (%.3g ns "
            "per segment step); taking nothing per segment step (advise --recalibrate measures "
            "it again)\n",
            e->name, 1e9 * per_segment);
    return 0.0;
}

/* What calibrate_volume times, for the advice's note. */
static void describe_volume_calibration(const struct estimator *e, double x, double other,
                                        struct calibration *out)
{
    int length =
        snprintf(out->timed, sizeof out->timed,
                 "%s view %s, %s rays at density scale %s: %s %.4g and %.4g", IMAGE.volume,
                 IMAGE.view, IMAGE.size, IMAGE.density_scale, e->params[e->x_param].name, x, other);
    if (e->segments)
        snprintf(out->timed + length, sizeof out->timed - (size_t)length, ", and on %d^3 cells",
                 SEGMENT_CELLS);
}

/* c0 and c1 from the calibration image on one cell at two values of the x parameter (mubar,
 * or the steps of a comb) LOOKUP_FACTOR apart, which change the lookups per sample and not
 * the samples; then c2, for an estimator on segments, against those. The images take turns
 * on the device, so that a change of its other load between them does not land on c1. */
static void calibrate_volume(const struct parsed_args *args, const struct estimator *e,
                             const struct cl_target *target, struct calibration *out)
{
    struct image_measurement images[3];
    build_calibration_image(args, e, "1", NULL, target, &images[0]);
    double x = images[0].request.run.fixed[e->x_param], other = other_x(e, x);
    char other_text[32], cells[16];
    snprintf(other_text, sizeof other_text, "%.17g", other);
    snprintf(cells, sizeof cells, "%d", SEGMENT_CELLS);
    build_calibration_image(args, e, "1", other_text, target, &images[1]);
    int count = 2;
    if (e->segments)
        build_calibration_image(args, e, cells, NULL, target, &images[count++]);
    describe_volume_calibration(e, x, other, out);
    struct image_timing timing[3];
    time_calibration_images(images, count, e, target, timing);
    int dear = timing[1].timing.lookups > timing[0].timing.lookups;
    out->model = positive_fit(e, &timing[dear].timing, &timing[1 - dear].timing);
    if (e->segments)
        out->model.per_segment = per_segment_fit(e, &out->model, &timing[0], &timing[2]);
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
