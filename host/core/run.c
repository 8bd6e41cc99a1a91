#include "core/run.h"

#include "core/clock.h"
#include "core/fnv.h"
#include "core/fail.h"
#include "core/reference_math.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const CONTROL_NAMES[CONTROL_KINDS + 1] = {"none", "mean", "mid", "min", NULL};

const char *control_kind_name(enum control_kind kind)
{
    return CONTROL_NAMES[kind];
}

double run_transmittance(const struct run_definition *run)
{
    return exp(-run->profile.depth);
}

uint64_t run_ray_digest(const struct profile *ray)
{
    int counts[2] = {ray->knot_count, ray->segment_count};
    size_t knots = (size_t)ray->knot_count * sizeof(double);
    size_t segments = (size_t)ray->segment_count * sizeof(double);
    uint64_t h = fnv1a(FNV1A_OFFSET, counts, sizeof counts);
    h = fnv1a(fnv1a(h, ray->knot_z, knots), ray->knot_g, knots);
    if (ray->segment_count > 0) {
        h = fnv1a(h, ray->segment_z, segments + sizeof(double));
        h = fnv1a(fnv1a(h, ray->segment_rate, segments), ray->segment_control, segments);
    }
    return h;
}

uint64_t run_image_digest(const struct profile *rays, int count)
{
    uint64_t h = UINT64_C(0xcbf29ce484222325);
    for (int i = 0; i < count; i++) {
        uint64_t r = run_ray_digest(&rays[i]);
        h = fnv1a(h, &r, sizeof r);
    }
    return h;
}

/* Whether a filter's name is the default, which names and choices leave out. */
static int default_filter(const char *filter)
{
    return !filter || !filter[0] || strcmp(filter, "trilinear") == 0;
}

void run_image_choice(struct run_definition *run)
{
    const struct image_source *m = &run->image;
    snprintf(run->image_choice, sizeof run->image_choice,
             "majorant grid %d, majorant scale %.17g, control %s%s%s", m->majorant_grid,
             m->majorant_scale, m->control, default_filter(m->filter) ? "" : ", filter ",
             default_filter(m->filter) ? "" : m->filter);
}

void run_ray_name(char *out, size_t size, const char *volume, const char *looking, double u,
                  double v, double density_scale, const char *filter)
{
    snprintf(out, size, "%s %s ray %.17g,%.17g density scale %.17g%s%s", volume, looking, u, v,
             density_scale, default_filter(filter) ? "" : " filter ",
             default_filter(filter) ? "" : filter);
}

int run_image_segmented(int majorant_grid, const char *view)
{
    return majorant_grid > 1 || strcmp(view, "camera") == 0;
}

int run_walks_segments(const struct run_definition *run)
{
    return run->rays && run_image_segmented(run->image.majorant_grid, run->image.view);
}

void run_looking(char *out, size_t size, const char *view, const char *camera)
{
    if (strcmp(view, "camera") == 0)
        snprintf(out, size, "camera %s", camera);
    else
        snprintf(out, size, "view %s", view);
}

const struct profile *run_profile_at(const struct run_definition *run, int index)
{
    return run->rays ? &run->rays[index] : &run->profile;
}

void run_config_params(const struct run_definition *run, int ix, int iy,
                       double params[ESTIMATOR_MAX_PARAMS])
{
    const struct estimator *e = run->estimator;
    memcpy(params, run->fixed, sizeof run->fixed);
    if (run->rays) { /* an image: the pixels are rays, not parameters */
        /* With segments, each ray's own majorant and control depths. */
        estimator_segment_params(e, &run->rays[iy * run->plane.width + ix], params);
        return;
    }
    params[e->x_param] = plane_x(&run->plane, ix);
    if (e->y_param >= 0)
        params[e->y_param] = plane_y(&run->plane, iy);
}

/* "mubar 2e+07, mu_c 0" */
static const char *describe_params(const struct estimator *e, const double *params)
{
    static char text[256];
    text[0] = '\0';
    for (int i = 0; i < e->param_count; i++)
        snprintf(text + strlen(text), sizeof text - strlen(text), "%s%s %.6g", i ? ", " : "",
                 e->params[i].name, params[i]);
    return text;
}

static void refuse(const struct run_definition *run, const struct config_setup *c, const char *why)
{
    const char *hint = c->use_double == -2
                           ? "run it on a device with fp64 ('tracklab devices' says which have it)"
                       : run->precision == PRECISION_FLOAT
                           ? "use --precision auto (double where float is not enough)"
                           : "narrow the axes or change the profile";
    tl_usage_error("%s at pixel (%d, %d) (%s) cannot run in %s precision: %s; %s",
                   run->estimator->name, c->index % run->plane.width, c->index / run->plane.width,
                   describe_params(run->estimator, c->params),
                   run->precision == PRECISION_AUTO ? "float or double"
                                                    : precision_policy_name(run->precision),
                   why, hint);
}

/* An empty ray's configuration: its one value is 1, so T, its mean and every sample are
 * known exactly and nothing runs (run_loop.c fills its moments). */
static void setup_empty(const struct estimator *e, struct config_setup *c)
{
    c->flags = e->flags ? e->flags(&c->context, c->params) : 0u;
    struct estimator_reference *ref = &c->reference;
    ref->mean = 1.0;
    ref->variance = ref->cost = ref->cost_variance = ref->relsd_variance = 0.0;
    ref->crossings = ref->crossings_variance = 0.0;
    ref->log10_variance = -INFINITY;
    ref->log_kurtosis = NAN;
    c->shift = 1.0;
    c->log_scale = 0.0;
    c->use_double = 0;
}

/* The closed forms of a configuration, its cost already known: NaN where there are none. */
static void closed_forms_of(const struct run_setup *s, struct config_setup *c, int closed_forms)
{
    const struct run_definition *run = s->run;
    const struct estimator *e = run->estimator;
    struct estimator_reference *ref = &c->reference;
    ref->mean = ref->variance = ref->log10_variance = ref->log_kurtosis = NAN;
    ref->cost = c->expected_points;
    ref->cost_variance = estimator_cost_variance(e, &c->context, c->params, run->sampling);
    ref->crossings = c->steps.crossings;
    ref->crossings_variance = c->steps.crossings_variance;
    if (e->reference && closed_forms)
        e->reference(&c->context, c->params, run->sampling, ref);
    ref->relsd_variance = relsd_from_log_kurtosis(ref->log_kurtosis, (double)run->samples);
    profile_grid_drop(c->context.profile); /* an image's ray: built again only where used */
}

/* Everything else but the Poisson tables, which are shared and so built in order afterwards:
 * the kernel's parameters, the shift (from the closed-form mean) and the precision. */
/* It reads the profile's knots and measures, never its grid. */
static const char *setup_config(const struct run_setup *s, struct config_setup *c,
                                const char *const run_limit[2], int device_has_fp64)
{
    const struct run_definition *run = s->run;
    const struct estimator *e = run->estimator;
    const struct estimator_context *ctx = &c->context;
    e->kernel_params(ctx, c->params, run->sampling, c->kernel_params);
    c->log_scale = e->log_weight_scale ? e->log_weight_scale(c->params) : 0.0;
    c->points_quantile = e->points_quantile(ctx, c->params, run->sampling);
    const struct estimator_reference *ref = &c->reference;
    double mean = isfinite(ref->mean) && ref->mean > 0.0 ? ref->mean : ctx->transmittance;
    double log_shift = log(mean) - c->log_scale;
    c->shift = exp(log_shift);
    struct precision_input in = {
        .context = ctx,
        .kernel_params = c->kernel_params,
        .log_shift = log_shift,
        .expected_points = c->expected_points,
        .points_quantile = c->points_quantile,
        .log_weight_bound = e->log_weight_bound(ctx, c->params, c->points_quantile),
        .rounding_gain = e->rounding_gain ? e->rounding_gain(ctx, c->params) : 1.0,
        .profile_limit = {run->rays ? precision_profile_limit(ctx->profile, 0) : run_limit[0],
                          run->rays ? precision_profile_limit(ctx->profile, 1) : run_limit[1]},
    };
    c->flags = e->flags ? e->flags(ctx, c->params) : 0u;
    const char *why;
    c->use_double = precision_choose(&in, run->precision, device_has_fp64, &why);
    c->rounding_bias = precision_rounding_bias(c->expected_points, in.rounding_gain, c->use_double);
    return c->use_double < 0 ? why : NULL;
}

/* The work bound and the cost of the closed forms, checked for every configuration before
 * any closed form is computed: a run refused for either is refused at once, and no closed
 * form takes more than ESTIMATOR_MAX_CLOSED_FORM_WORK steps. Fills every configuration's
 * parameters and expected points (a quadrature for the walks that stop early, so computed
 * once) and returns the run's lookups. */
static double check_work(struct run_setup *s, int closed_forms)
{
    const struct run_definition *run = s->run;
    const struct estimator *e = run->estimator;
    const struct tile *t = &run->tile;
    int tile_width = t->x1 - t->x0;
    int costly = -1;
    double costly_work = 0.0;
#pragma omp parallel for schedule(dynamic, 16)
    for (int i = 0; i < s->count; i++) {
        struct config_setup *c = &s->configs[i];
        int ix = t->x0 + i % tile_width, iy = t->y0 + i / tile_width;
        c->index = iy * run->plane.width + ix;
        run_config_params(run, ix, iy, c->params);
        c->context.profile = run_profile_at(run, c->index);
        c->context.transmittance = exp(-c->context.profile->depth);
        c->empty = run->rays && !(c->context.profile->mu_max > 0.0);
        if (c->empty)
            continue; /* no lookups, no closed forms */
        /* On segments a sample's lookups are the points its walk places (core/segments.h),
         * so one computation gives both (weighted delta tracking's is a quadrature). */
        c->steps = estimator_segment_steps(e, &c->context, c->params, run->sampling);
        c->expected_points = c->context.profile->segment_count && e->segment_steps
                                 ? c->steps.placements
                                 : e->expected_points(&c->context, c->params, run->sampling);
        double work = closed_forms && e->reference && e->closed_form_work
                          ? e->closed_form_work(&c->context, c->params, run->sampling)
                          : 0.0;
        profile_grid_drop(c->context.profile);
        if (!(work <= ESTIMATOR_MAX_CLOSED_FORM_WORK)) {
#pragma omp critical
            if (costly < 0 || i < costly) {
                costly = i;
                costly_work = work;
            }
        }
    }
    double samples = (double)(run->sample_end - run->sample_begin), total = 0.0;
    for (int i = 0; i < s->count; i++)
        total += s->configs[i].expected_points * samples; /* in order: the same sum on every run */
    if (total > (double)run->max_lookups)
        tl_usage_error("this run needs about %.3g lookups (%.3g hours at 1e8 lookups/s), more "
                       "than --max-lookups %.3g; give a larger --max-lookups to run it",
                       total, total / 1e8 / 3600.0, (double)run->max_lookups);
    if (costly >= 0) {
        const struct config_setup *c = &s->configs[costly];
        tl_usage_error("%s at pixel (%d, %d) (%s): its closed forms need about %.3g steps, more "
                       "than the %.3g a configuration may take; narrow the axes",
                       e->name, c->index % run->plane.width, c->index / run->plane.width,
                       describe_params(e, c->params), costly_work, ESTIMATOR_MAX_CLOSED_FORM_WORK);
    }
    return total;
}

static void build(struct run_setup *s, const struct run_definition *run, int device_has_fp64,
                  int closed_forms)
{
    memset(s, 0, sizeof *s);
    s->run = run;
    s->context.profile = &run->profile;
    s->context.transmittance = run_transmittance(run);
    const struct tile *t = &run->tile;
    s->count = tile_size(t);
    s->configs = calloc((size_t)s->count, sizeof *s->configs);
    if (!s->configs)
        tl_runtime_error("out of memory for %d configurations", s->count);
    double start = monotonic_seconds();
    s->expected_lookups = check_work(s, closed_forms);
#pragma omp parallel for schedule(dynamic, 16)
    for (int i = 0; i < s->count; i++)
        if (!s->configs[i].empty)
            closed_forms_of(s, &s->configs[i], closed_forms);
    double planning_start = monotonic_seconds();
    s->closed_form_seconds = planning_start - start;
    /* Copied: precision_profile_limit's message lives in a per-thread slot. An image's rays
     * are checked one by one (setup_config). */
    char limit_texts[2][512];
    const char *run_limit[2] = {NULL, NULL};
    for (int d = 0; d < 2 && !run->rays; d++) {
        const char *limit = precision_profile_limit(&run->profile, d);
        if (limit)
            run_limit[d] = strcpy(limit_texts[d], limit);
    }
    int refused = -1;
    char why[1200] = "";
#pragma omp parallel for schedule(dynamic, 16)
    for (int i = 0; i < s->count; i++) {
        struct config_setup *c = &s->configs[i];
        if (c->empty) {
            setup_empty(run->estimator, c);
            continue;
        }
        const char *limit = setup_config(s, c, run_limit, device_has_fp64);
        if (limit) {
#pragma omp critical
            if (refused < 0 || i < refused) {
                refused = i;
                snprintf(why, sizeof why, "%s", limit);
            }
        }
    }
    if (refused >= 0)
        refuse(run, &s->configs[refused], why);

    poisson_tables_init(&s->poisson);
    for (int i = 0; i < s->count; i++) {
        struct config_setup *c = &s->configs[i];
        s->double_count += c->use_double;
        if (run->sampling != TL_SAMPLING_POISSON || c->empty)
            continue;
        double mean = c->params[0]; /* mubar, the process's rate (core/estimator.h) */
        c->poisson_pieces = poisson_pieces(mean);
        if (c->poisson_pieces == 0)
            refuse(run, c, "its Poisson count needs more than 2^32 pieces");
        c->poisson_first = poisson_tables_find(&s->poisson, mean / c->poisson_pieces);
    }
    if (s->poisson.count == 0)
        poisson_tables_find(&s->poisson, 1.0); /* OpenCL buffers cannot be empty */
    s->planning_seconds = monotonic_seconds() - planning_start;
}

void run_setup_build(struct run_setup *s, const struct run_definition *run, int device_has_fp64)
{
    build(s, run, device_has_fp64, 1);
}

void run_setup_check(const struct run_definition *run, int device_has_fp64)
{
    struct run_setup s;
    build(&s, run, device_has_fp64, 0);
    run_setup_free(&s);
}

void run_setup_free(struct run_setup *s)
{
    free(s->configs);
    poisson_tables_free(&s->poisson);
    memset(s, 0, sizeof *s);
}
