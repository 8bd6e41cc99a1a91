/* tracklab advise: for a medium, every estimator's best parameters by predicted efficiency
 * (core/optimise.h, or a pilot run where there is no closed-form variance), with the
 * device's cost model (cli/advise_calibrate.h, cached by cli/cost_cache.h), ranked; --verify
 * renders each recommendation at the budget and compares. The medium is a profile, one ray
 * of a volume (--volume --ray, a profile too), or the image of a volume's view (--volume
 * without --ray): its rays' errors and costs add up. */
#include "cli/advise.h"
#include "cli/advise_calibrate.h"
#include "cli/commands.h"
#include "cli/cost_cache.h"
#include "cli/cost_fit.h"
#include "cli/image_measurement.h"
#include "cli/run_request.h"
#include "cli/values.h"
#include "cli/volume_request.h"
#include "core/fail.h"
#include "core/result.h"
#include "core/text.h"
#include "io/output_files.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
    MIN_SAMPLES = 1024, /* one chunk: the least a variance at the budget is measured from */
    VERIFY_REPEAT = 3,
    VERIFY_COPIES = 64,
    PILOT_SAMPLES = 4096,
    IMAGE_SIDE = 16,       /* the default image of a volume's view */
    IMAGE_MAX_RAYS = 1024, /* each ray is a profile with its quadrature grid */
};
static const double DEFAULT_BUDGET = 1048576.0;
static const double PILOT_TRUST_RELSD = 0.1; /* a pilot's s^2 this reliable is used */

/* One estimator's share of the command. */
struct job {
    const struct estimator *e;
    struct parsed_args args; /* the command's options, its parameters taken out */
    struct run_request request;
    double fixed[ESTIMATOR_MAX_PARAMS]; /* NaN: searched */
    int grids;                          /* searched on majorant grids of N > 1 cells */
    struct advice advice;
};

static struct job jobs[64];
static int job_count;
/* On a volume: the search over majorant grids (cli/advise_grid.c), when grid_on; grid_fixed
 * where --majorant-grid gives one of N > 1 cells; grid_only where the estimators on segments
 * are advised on the grids alone: a fixed grid, or a camera's image, whose rays differ in
 * length, so that even one cell gives each ray its own majorant (a constant mubar in the
 * rays' units is no choice there; one cell is then a grid searched as the others). */
static struct grid_search grid;
static int grid_on, grid_fixed, grid_only;
static FILE *report;
static int quiet;

/* --budget N (samples) or Ns (seconds). */
static struct budget parse_budget(const char *text)
{
    struct budget b = {0, DEFAULT_BUDGET};
    if (!text)
        return b;
    size_t length = strlen(text);
    if (length > 1 && text[length - 1] == 's') {
        char number[64];
        snprintf(number, sizeof number, "%.*s", (int)(length - 1), text);
        b.in_seconds = 1;
        b.amount = parse_real("--budget", number);
        if (!(b.amount > 0.0) || !isfinite(b.amount))
            tl_usage_error("--budget '%s': give a positive number of seconds ('2s') or of "
                           "samples ('1048576')",
                           text_quoted(text));
        return b;
    }
    b.amount = (double)parse_count("--budget", text, 2, UINT64_C(1) << 48);
    if (b.amount < MIN_SAMPLES)
        tl_usage_error("--budget %s is too small to measure anything: a sample variance at the "
                       "budget needs one chunk of %d samples; give --budget %d or more",
                       text_quoted(text), MIN_SAMPLES, MIN_SAMPLES);
    return b;
}

/* --cost-model NS,NS[,NS[,NS]]: per sample, per lookup, and per crossing and per placement
 * of the segment walk (NaN where not given: the caller decides what that means). */
static int parse_cost_model(const char *text, struct cost_model *out)
{
    if (!text)
        return 0;
    double ns[4] = {0.0, 0.0, NAN, NAN};
    int count = 0;
    const char *at = text;
    for (; count < 4; count++) {
        size_t length = strcspn(at, ",");
        char word[64];
        if (length == 0 || length >= sizeof word)
            break;
        snprintf(word, sizeof word, "%.*s", (int)length, at);
        ns[count] = parse_real("--cost-model", word);
        at += length;
        if (*at != ',') {
            count++;
            break;
        }
        at++;
    }
    if (count < 2 || *at || text[strlen(text) - 1] == ',') /* "5,2," names no third term */
        tl_usage_error("--cost-model '%s': give nanoseconds per sample and per lookup, and "
                       "optionally per segment crossing and per placement, as '5,2', '5,2,1' "
                       "or '5,2,1,4'",
                       text_quoted(text));
    int walk_ok = 1;
    for (int k = 2; k < count; k++)
        walk_ok &= ns[k] >= 0.0 && isfinite(ns[k]);
    if (!(ns[0] >= 0.0) || !(ns[1] > 0.0) || !isfinite(ns[0]) || !isfinite(ns[1]) || !walk_ok)
        tl_usage_error("--cost-model '%s': nanoseconds per sample must be >= 0, per lookup > 0 "
                       "and per segment crossing and placement >= 0",
                       text_quoted(text));
    *out = (struct cost_model){1e-9 * ns[0], 1e-9 * ns[1], 1e-9 * ns[2], 1e-9 * ns[3]};
    return 1;
}

/* A parameter option fixes that parameter of every estimator that takes it. */
static void take_fixed_params(const struct parsed_args *all)
{
    const struct option_spec *table;
    int options = option_table(&table);
    for (int i = OPT_FIXED_COUNT; i < options; i++) {
        const char *given = all->value[i];
        if (!given)
            continue;
        if (strchr(given, ':'))
            tl_usage_error("%s %s: advise searches the parameters; give one value to fix %s, "
                           "or drop it",
                           table[i].name, text_quoted(given), table[i].param);
        double v = parse_real(table[i].name, given);
        int used = 0;
        for (int k = 0; k < job_count; k++) {
            int p = estimator_param_index(jobs[k].e, table[i].param);
            if (p < 0)
                continue;
            const struct estimator_param *param = &jobs[k].e->params[p];
            if (!((param->min_excluded ? v > param->min : v >= param->min) && v <= param->max &&
                  (!param->integer || v == floor(v))))
                tl_usage_error("%s %s: %s's %s must be %s%g to %g%s", table[i].name,
                               text_quoted(given), jobs[k].e->name, param->name,
                               param->min_excluded ? "above " : "", param->min, param->max,
                               param->integer ? " (whole numbers)" : "");
            jobs[k].fixed[p] = v;
            used = 1;
        }
        if (!used)
            tl_usage_error("no estimator of --estimators takes %s: drop it or add one that does",
                           table[i].name);
    }
}

/* The options for one estimator: its name, no parameter options (advise fixes those itself),
 * the profile's default plane. */
static void build_job(struct job *j, const struct parsed_args *all, const struct estimator *e)
{
    j->e = e;
    j->args = *all;
    j->args.value[OPT_ESTIMATOR] = e->name;
    const struct option_spec *table;
    int options = option_table(&table);
    for (int i = OPT_FIXED_COUNT; i < options; i++)
        j->args.value[i] = NULL;
    /* The grid's options are advise's to choose; runs that need them set them. */
    j->args.value[OPT_MAJORANT_GRID] = j->args.value[OPT_CONTROL] = NULL;
    j->args.value[OPT_MAJORANT_SCALE] = NULL;
    for (int i = 0; i < ESTIMATOR_MAX_PARAMS; i++)
        j->fixed[i] = NAN;
    struct run_defaults defaults = {e->name, NULL, 0.25, PILOT_SAMPLES, 0, 0};
    run_request_build(&j->request, &j->args, &defaults);
}

static struct estimator_context context_of(const struct job *j)
{
    return (struct estimator_context){&j->request.run.profile, run_transmittance(&j->request.run)};
}

/* A plane axis reduced to the one value v on every pixel. */
static void pin_axis(struct axis_range *a, int *pixels, int count, double v)
{
    *a = (struct axis_range){v, v};
    *pixels = count;
}

/* The run of the job's estimator at params alone: copies configurations of samples each (a
 * plane of one configuration would time a device's launches, not its throughput). */
static struct run_definition copies_run(const struct job *j, const double *params, int copies,
                                        uint64_t samples)
{
    struct run_definition run = j->request.run;
    const struct estimator *e = j->e;
    for (int i = 0; i < e->param_count; i++)
        run.fixed[i] = params[i];
    pin_axis(&run.plane.x, &run.plane.width, copies, params[e->x_param]);
    if (run.plane.has_y)
        pin_axis(&run.plane.y, &run.plane.height, 1, params[e->y_param]);
    run.tile = (struct tile){0, run.plane.width, 0, run.plane.height};
    run.samples = run.sample_end = samples;
    run.sample_begin = 0;
    return run;
}

/* The model printed: "48.3 ns per sample + 2.29 ns per lookup + 1.06 ns per segment
 * crossing + 40.2 ns per segment placement", the walk's terms where measured. */
static const char *cost_text(const struct cost_model *c)
{
    static char text[200];
    snprintf(text, sizeof text, "%.3g ns per sample + %.3g ns per lookup", 1e9 * c->per_sample,
             1e9 * c->per_lookup);
    if (!isnan(c->per_crossing))
        snprintf(text + strlen(text), sizeof text - strlen(text), " + %.3g ns per segment crossing",
                 1e9 * c->per_crossing);
    if (!isnan(c->per_placement))
        snprintf(text + strlen(text), sizeof text - strlen(text),
                 " + %.3g ns per segment placement", 1e9 * c->per_placement);
    return text;
}

/* The job's model: --cost-model's, the cache's for the medium kind, or calibrated on that
 * kind and kept. segments: the advice walks segments (an estimator on them, a volume's
 * medium), so the model needs the walk's terms, which a volume's calibration measures; of a
 * cached volume model without them (an older build's) only those are calibrated. */
static void choose_cost_model(struct job *j, const struct cost_model *given,
                              const struct cl_target *target, enum cost_medium medium,
                              int recalibrate, int segments)
{
    struct advice *a = &j->advice;
    if (given) {
        a->cost = *given;
        a->cost_source = "--cost-model";
        if (segments && isnan(a->cost.per_crossing))
            a->cost.per_crossing = 0.0; /* the caller said so once */
        if (segments && isnan(a->cost.per_placement))
            a->cost.per_placement = 0.0;
        return;
    }
    const char *key = cost_cache_device_key(target), *kind = cost_medium_name(medium);
    int found = !recalibrate && cost_cache_find(key, j->e->name, medium, &a->cost);
    int cached = found && !(segments && !cost_model_prices_walk(&a->cost));
    struct calibration calibration = {.timed = ""};
    if (!cached) {
        if (!quiet)
            fprintf(stderr, "tracklab: calibrating %s of %s for a %s on %s\n",
                    found ? "the segment walk's terms of the cost model" : "the cost model",
                    j->e->name, kind, target->name);
        advise_calibrate(&j->args, j->e, medium, target, found ? &a->cost : NULL, &calibration);
        a->cost = calibration.model;
        cost_cache_store(key, j->e->name, medium, &a->cost);
    }
    a->cost_source = cached ? "cache" : "calibrated";
    a->cost_medium = kind;
    if (!quiet)
        fprintf(stderr, "tracklab: %s: %s (%s model, %s%s%s)\n", j->e->name, cost_text(&a->cost),
                kind, a->cost_source, cached ? "" : " on ", calibration.timed);
}

static int is_at_bound(const struct job *j, const struct advise_medium *m)
{
    struct search_axis axes[2];
    int count = search_axes(j->e, m, j->fixed, NULL, axes);
    int at = 0;
    for (int k = 0; k < count; k++) {
        double v = j->advice.prediction.params[axes[k].param], width = axes[k].hi - axes[k].lo;
        at |= fabs(v - axes[k].lo) <= 1e-6 * width || fabs(v - axes[k].hi) <= 1e-6 * width;
    }
    return at;
}

/* Without a closed-form variance: the estimator's default plane (small), measured; the best
 * measured efficiency among the configurations whose sample variance is reliable. */
static void pilot(struct job *j, const struct cl_target *target, const struct budget *b)
{
    struct run_definition run = j->request.run;
    const struct estimator *e = j->e;
    run.plane.width = run.plane.x_integer ? (int)fmin(run.plane.x.hi - run.plane.x.lo + 1, 32) : 16;
    run.plane.height = run.plane.has_y ? 8 : 1;
    for (int i = 0; i < e->param_count; i++)
        if (!isnan(j->fixed[i]))
            run.fixed[i] = j->fixed[i];
    if (!isnan(j->fixed[e->x_param]))
        pin_axis(&run.plane.x, &run.plane.width, 1, j->fixed[e->x_param]);
    if (run.plane.has_y && !isnan(j->fixed[e->y_param]))
        pin_axis(&run.plane.y, &run.plane.height, 1, j->fixed[e->y_param]);
    run.tile = (struct tile){0, run.plane.width, 0, run.plane.height};
    run.samples = run.sample_end = PILOT_SAMPLES;
    int count = plane_size(&run.plane);
    struct moments *stats = malloc((size_t)count * sizeof *stats);
    if (!stats)
        tl_runtime_error("out of memory");
    time_plane(&run, target, &j->request.variant, 1, stats);
    struct estimator_context ctx = context_of(j);
    struct advice *a = &j->advice;
    a->prediction.efficiency = NAN;
    int trusted = 0;
    for (int pass = 0; pass < 2 && !trusted; pass++)
        for (int iy = 0; iy < run.plane.height; iy++)
            for (int ix = 0; ix < run.plane.width; ix++) {
                const struct moments *m = &stats[iy * run.plane.width + ix];
                double relsd = result_relsd_variance(m);
                if (!result_measured(m) || (pass == 0 && !(relsd < PILOT_TRUST_RELSD)))
                    continue;
                trusted += pass == 0;
                struct prediction p = {0};
                run_config_params(&run, ix, iy, p.params);
                p.mean = result_mean(m);
                p.variance = result_variance(m);
                p.bias = e->unbiased ? 0.0 : p.mean - ctx.transmittance;
                p.lookups = e->expected_points(&ctx, p.params, run.sampling);
                p.seconds_per_sample = cost_model_seconds(&a->cost, 1.0, p.lookups,
                                                          (struct segment_steps){0.0, 0.0, 0.0});
                p.samples = budget_samples(b, p.seconds_per_sample);
                p.error = p.variance + p.samples * p.bias * p.bias;
                p.mse = p.error / p.samples;
                p.efficiency = 1.0 / (p.error * p.seconds_per_sample);
                p.log_kurtosis = NAN;
                /* relsd^2 of s^2 falls as 1/N: from the pilot's N to the budget's. */
                p.relsd_variance = relsd * sqrt((double)m->count / fmax(p.samples, 2.0));
                p.error_se = relsd * p.variance; /* the pilot's own, as a prediction's error */
                if (prediction_better(&p, &a->prediction))
                    a->prediction = p;
            }
    free(stats);
    a->source = "pilot";
    snprintf(a->source_detail, sizeof a->source_detail,
             "pilot run: %dx%d plane of %s's default axes, %d samples each; best measured "
             "efficiency among %s",
             run.plane.width, run.plane.height, e->name, PILOT_SAMPLES,
             trusted ? "those with a reliable sample variance" : "all (none was reliable)");
}

static void advise_job(struct job *j, const struct advise_medium *m, const struct budget *b,
                       const struct cl_target *target)
{
    struct advice *a = &j->advice;
    a->estimator = j->e;
    a->sampling = j->request.run.sampling;
    if (grid_only && j->grids) {
        /* --majorant-grid N > 1, or a camera's image: one global majorant is no choice; the
         * grids' search (advise_on_grids) finds the best, from none. */
        a->prediction = (struct prediction){.efficiency = NAN};
        a->source = "closed forms";
        snprintf(a->source_detail, sizeof a->source_detail, "closed forms");
        return;
    }
    if (has_closed_form_variance(j->e, a->sampling, m)) {
        int evaluations =
            optimise(j->e, a->sampling, m, j->fixed, NULL, &a->cost, b, &a->prediction);
        a->source = "closed forms";
        snprintf(a->source_detail, sizeof a->source_detail,
                 "closed forms: grid and pattern search, %d evaluations", evaluations);
        a->at_bound = is_at_bound(j, m);
    } else {
        pilot(j, target, b);
    }
    /* One global majorant: mubar and mu_c the constants searched (or fixed); S is mubar over
     * the bound, and 1 for an estimator without a majorant of its own (advise_grid.c). */
    int mubar = estimator_param_index(j->e, "mubar");
    if (a->on_grid)
        a->choice =
            (struct grid_choice){1, estimator_param_index(j->e, "mu_c") >= 0 ? grid.control : -1,
                                 mubar >= 0 ? a->prediction.params[mubar] / grid.bound : 1.0, 0};
    a->exact = prediction_exact(&a->prediction, m);
}

/* Each estimator's best gets at least one chunk at the budget; returns the smallest budget
 * (in seconds) that gives every one a chunk, or 0 if this one does. */
static double smallest_seconds(const struct budget *b)
{
    if (!b->in_seconds)
        return 0.0;
    double need = 0.0;
    for (int k = 0; k < job_count; k++)
        if (jobs[k].advice.prediction.samples < MIN_SAMPLES)
            need = fmax(need, MIN_SAMPLES * jobs[k].advice.prediction.seconds_per_sample);
    return need;
}

/* The majorant grids, controls and scales, for the jobs on them. */
static void advise_on_grids(const struct advise_medium *m, const struct budget *b)
{
    if (!grid_on)
        return;
    struct advice *list[64];
    int count = 0;
    for (int k = 0; k < job_count; k++)
        if (jobs[k].grids)
            list[count++] = &jobs[k].advice;
    advise_grids(&grid, list, count, b);
    for (int k = 0; k < job_count; k++)
        jobs[k].advice.exact = prediction_exact(&jobs[k].advice.prediction, m);
}

static void advise_all(const struct advise_medium *m, struct budget *b,
                       const struct cl_target *target)
{
    for (int k = 0; k < job_count; k++)
        advise_job(&jobs[k], m, b, target);
    advise_on_grids(m, b);
    double need = smallest_seconds(b);
    if (need == 0.0)
        return;
    /* The best configurations move with the budget: search at the candidate until it works. */
    struct budget trial = *b;
    for (int round = 0; round < 8 && need > 0.0; round++) {
        /* Up to 3 significant digits, rounded up, so that the number printed works. */
        double unit = pow(10.0, floor(log10(need * 1.01)) - 2.0);
        trial.amount = ceil(need * 1.01 / unit) * unit;
        for (int k = 0; k < job_count; k++)
            if (!strcmp(jobs[k].advice.source, "closed forms"))
                advise_job(&jobs[k], m, &trial, target);
        advise_on_grids(m, &trial);
        need = smallest_seconds(&trial);
    }
    tl_usage_error("--budget %gs is too small to measure anything: an estimator gets fewer than "
                   "one chunk of %d samples in it; give --budget %.3gs or more",
                   b->amount, MIN_SAMPLES, trial.amount);
}

static int compare_advice(const void *x, const void *y)
{
    const struct job *a = x, *b = y;
    return prediction_better(&a->advice.prediction, &b->advice.prediction)   ? -1
           : prediction_better(&b->advice.prediction, &a->advice.prediction) ? 1
                                                                             : 0;
}

/* The image of a volume's view: its rays that meet density, each a profile. */
struct image {
    int count, empty, width, height;
    struct profile *profiles;
    double *points; /* each ray's (u, v) */
    struct estimator_context *rays;
    double transmittance; /* the mean over every pixel, empty ones (T = 1) included */
    char name[320], densest[64], size[32]; /* size: --size, WxH */
};

/* What a verification measured, before it is held to the prediction. */
struct measured {
    struct moments stats;                          /* one configuration's (an image: unused) */
    double samples, seconds, spread, wall_seconds; /* seconds: the device's (cli/advise.h) */
    double mean, variance, variance_se, bias, bias_se, error, error_se, lookups, lookups_se;
};

/* The recommendation at the budget: the budget's samples as VERIFY_COPIES copies of the
 * configuration (at least a chunk each), whose statistics merge into those of one run of all
 * the samples. */
static void measure_configuration(struct job *j, const struct cl_target *target,
                                  struct measured *out)
{
    const struct prediction *p = &j->advice.prediction;
    uint64_t samples = (uint64_t)fmax(p->samples, 2.0);
    int copies = (int)fmax(fmin(VERIFY_COPIES, floor(p->samples / MIN_SAMPLES)), 1.0);
    struct run_definition run = copies_run(j, p->params, copies, samples / (uint64_t)copies);
    struct estimator_context ctx = context_of(j);
    /* On a grid, the ray's segments (its parameters their depths, as predicted). */
    const struct grid_choice *choice = &j->advice.choice;
    if (j->advice.on_grid && choice->segments) {
        struct grid_rays *rays = grid_search_rays(&grid, choice->cells);
        grid_rays_set(rays,
                      choice->control >= 0 ? (enum control_kind)choice->control : CONTROL_NONE,
                      choice->scale);
        run.profile = rays->rays[0];
        ctx.profile = &rays->rays[0];
    }
    struct moments *stats = malloc((size_t)copies * sizeof *stats), m;
    if (!stats)
        tl_runtime_error("out of memory");
    struct plane_timing t = time_plane(&run, target, &j->request.variant, VERIFY_REPEAT, stats);
    m = stats[0];
    for (int i = 1; i < copies; i++)
        moments_merge(&m, &stats[i]);
    free(stats);
    double n = (double)(m.count + m.nonfinite + m.truncated);
    int statistical = !strcmp(advice_trust(&j->advice), "trustworthy");
    double relsd = statistical ? p->relsd_variance : result_relsd_variance(&m);
    double variance = result_variance(&m), sd_variance = statistical ? p->variance : variance;
    double bias = result_mean(&m) - ctx.transmittance;
    /* N bias^2 estimated without the sample mean's own spread: E[N b^2] = N bias^2 + Var. */
    double bias_term = j->e->unbiased ? 0.0 : fmax(n * bias * bias - variance, 0.0);
    double cost_variance =
        j->e->cost_variance ? j->e->cost_variance(&ctx, p->params, run.sampling) : p->lookups;
    *out = (struct measured){
        .stats = m,
        .samples = n,
        .seconds = t.device_seconds,
        .spread = t.device_spread,
        .wall_seconds = t.seconds,
        .mean = result_mean(&m),
        .variance = variance,
        .variance_se = relsd * sd_variance,
        .bias = bias,
        .bias_se = sqrt(sd_variance / n),
        .error = variance + bias_term,
        .lookups = result_cost(&m),
        .lookups_se = sqrt(cost_variance / n),
    };
    out->error_se = sqrt(
        out->variance_se * out->variance_se +
        (j->e->unbiased ? 0.0
                        : 4.0 * n * bias * bias * sd_variance + 2.0 * sd_variance * sd_variance));
}

/* The recommendation rendered on the image itself, every ray at the budget's samples, its
 * figures summed over the rays as the prediction sums them (lookups: of one sample of every
 * ray). A biased estimator's error is sum N (mean - T)^2, whose expectation is the
 * predicted sum Var + N bias^2; the standard errors come from the rays' closed forms. */
static void measure_image(struct job *j, const struct image *im, const struct cl_target *target,
                          struct measured *out)
{
    const struct prediction *p = &j->advice.prediction;
    const struct estimator *e = j->e;
    const struct grid_choice *choice = &j->advice.choice;
    struct parsed_args a = j->args;
    char values[ESTIMATOR_MAX_PARAMS][32], samples[32], cells[16], scale[32];
    /* On a grid the segments set mubar and mu_c: the image run gets the grid, control and
     * scale instead, as a render of the recommendation would. */
    int segmented = j->advice.on_grid && choice->segments;
    for (int i = 0; i < e->param_count; i++) {
        const char *name = e->params[i].name;
        if (segmented && (i == 0 || strcmp(name, "mu_c") == 0))
            continue;
        snprintf(values[i], sizeof values[i], "%.17g", p->params[i]);
        a.value[option_for_param(name)] = values[i];
    }
    if (segmented) {
        snprintf(cells, sizeof cells, "%d", choice->cells);
        snprintf(scale, sizeof scale, "%.17g", choice->scale);
        a.value[OPT_MAJORANT_GRID] = cells;
        a.value[OPT_MAJORANT_SCALE] = scale;
        a.value[OPT_CONTROL] =
            choice->control >= 0 ? control_kind_name((enum control_kind)choice->control) : NULL;
    }
    snprintf(samples, sizeof samples, "%.0f", fmax(p->samples, 2.0));
    a.value[OPT_SAMPLES] = samples;
    a.value[OPT_RAY] = NULL;
    a.value[OPT_SIZE] = im->size;
    struct run_defaults defaults = {e->name, NULL, 0.0, 4096, 0, 0};
    struct image_measurement image;
    image_measure(&image, &a, &defaults, target, VERIFY_REPEAT);
    double n = (double)image.request.run.samples, variance_var = 0.0, bias_var = 0.0;
    double error_var = 0.0, lookups = 0.0, cost_var = 0.0;
    *out = (struct measured){.samples = n,
                             .seconds = image.timing.device_seconds,
                             .spread = image.timing.device_spread,
                             .wall_seconds = image.timing.seconds};
    for (int i = 0; i < image.setup.count; i++) {
        const struct config_setup *c = &image.setup.configs[i];
        const struct moments *stats = &image.stats[i];
        double error, error_ref, ray_error_var;
        image_ray_error(c, stats, e->unbiased, n, &error, &error_ref, &ray_error_var);
        double sd = c->empty ? 0.0 : c->reference.relsd_variance * c->reference.variance;
        out->mean += result_mean(stats);
        out->variance += result_variance(stats);
        out->bias += result_mean(stats) - c->context.transmittance;
        out->error += error;
        variance_var += sd * sd;
        bias_var += c->reference.variance / n;
        error_var += ray_error_var;
        lookups += (double)stats->lookups;
        cost_var += c->reference.cost_variance / n;
    }
    out->variance_se = sqrt(variance_var);
    out->bias_se = sqrt(bias_var);
    out->error_se = sqrt(error_var);
    out->lookups = lookups / n;
    out->lookups_se = sqrt(cost_var);
    image_measurement_free(&image);
}

/* Measured against predicted; see struct verification. */
static void verify_job(struct job *j, const struct image *im, const struct cl_target *target)
{
    struct advice *a = &j->advice;
    const struct prediction *p = &a->prediction;
    struct verification *v = &a->check;
    struct measured m;
    if (im->count)
        measure_image(j, im, target, &m);
    else
        measure_configuration(j, target, &m);
    double n = m.samples;
    v->samples = n;
    v->seconds = m.seconds;
    v->seconds_spread = m.spread;
    v->mean = m.mean;
    v->variance = m.variance;
    v->statistical = !strcmp(advice_trust(a), "trustworthy");
    v->variance_se = m.variance_se;
    v->bias = m.bias;
    v->bias_se = m.bias_se;
    v->error = m.error;
    v->error_se = m.error_se;
    v->lookups = m.lookups;
    v->lookups_se = m.lookups_se;
    v->seconds_per_sample = m.seconds / n;
    v->seconds_per_sample_se = m.spread / n;
    v->seconds_ratio = v->seconds_per_sample / p->seconds_per_sample;
    v->wall_seconds = m.wall_seconds;
    v->wall_ratio = m.wall_seconds / n / p->seconds_per_sample;
    v->efficiency = 1.0 / (v->error * v->seconds_per_sample);
    double rel_error = v->error_se / v->error, rel_time = m.spread / m.seconds;
    v->efficiency_se = v->efficiency * sqrt(rel_error * rel_error + rel_time * rel_time);
    v->error_z = (v->error - p->error) / hypot(v->error_se, p->error_se);
    v->variance_z = (v->variance - p->variance) / hypot(v->variance_se, p->error_se);
    v->bias_z = (v->bias - p->bias) / v->bias_se;
    v->lookups_z = v->lookups_se > 0.0        ? (v->lookups - p->lookups) / v->lookups_se
                   : v->lookups == p->lookups ? 0.0
                                              : INFINITY;
    /* 1 / (error x lookups), measured over predicted, in its relative standard error. */
    double ratio = (p->error * p->lookups) / (v->error * v->lookups);
    double rel_lookups = v->lookups_se / v->lookups;
    double rel_predicted = p->error_se / p->error;
    v->lookup_efficiency_z =
        (ratio - 1.0) /
        sqrt(rel_error * rel_error + rel_lookups * rel_lookups + rel_predicted * rel_predicted);
    if (p->error == 0.0 && v->error == 0.0)
        v->error_z = v->variance_z = v->lookup_efficiency_z = 0.0;
    a->verified = 1;
}

/* The predicted order holds where no estimator measured clearly (2 standard errors) more
 * efficient than one ranked above it. */
static int ranking_holds(char *note, size_t size)
{
    for (int i = 0; i < job_count; i++)
        for (int k = i + 1; k < job_count; k++) {
            const struct verification *a = &jobs[i].advice.check, *b = &jobs[k].advice.check;
            if (isinf(a->efficiency))
                continue;
            double se =
                sqrt(a->efficiency_se * a->efficiency_se + b->efficiency_se * b->efficiency_se);
            if (b->efficiency - a->efficiency > 2.0 * se) {
                snprintf(note, size, "%s measured %.3g +- %.2g, more than %s's %.3g +- %.2g",
                         jobs[k].e->name, b->efficiency, b->efficiency_se, jobs[i].e->name,
                         a->efficiency, a->efficiency_se);
                return 0;
            }
        }
    snprintf(note, size,
             "no estimator measured more efficient (by 2 standard errors) than one "
             "ranked above it");
    return 1;
}

/* For --volume without --ray: the image's rays (--size, default 16x16) as the medium. The
 * jobs' own runs (calibration, pilots) take the densest ray; estimators without a closed-form
 * variance are left out, since a pilot measures one ray, not an image. */
static void take_image(struct parsed_args *args, struct image *im, const struct estimator **chosen,
                       int *count)
{
    im->width = im->height = IMAGE_SIDE;
    if (args->value[OPT_SIZE])
        parse_size("--size", args->value[OPT_SIZE], &im->width, &im->height);
    if ((long)im->width * im->height > IMAGE_MAX_RAYS)
        tl_usage_error("--size %s: advise sums closed forms over at most %d rays (32x32); give "
                       "a smaller image",
                       text_quoted(args->value[OPT_SIZE]), IMAGE_MAX_RAYS);
    double densest[2];
    im->count = volume_request_image(args, im->width, im->height, &im->profiles, &im->empty,
                                     densest, &im->points);
    if (im->count == 0)
        tl_usage_error("no ray of the %dx%d image of %s meets density: check --view and "
                       "'tracklab volumes %s'",
                       im->width, im->height, text_quoted(args->value[OPT_VOLUME]),
                       text_quoted(args->value[OPT_VOLUME]));
    im->rays = malloc((size_t)im->count * sizeof *im->rays);
    if (!im->rays)
        tl_runtime_error("out of memory");
    double total = im->empty;
    for (int i = 0; i < im->count; i++) {
        im->rays[i] = (struct estimator_context){&im->profiles[i], exp(-im->profiles[i].depth)};
        total += im->rays[i].transmittance;
    }
    im->transmittance = total / (im->width * im->height);
    snprintf(im->name, sizeof im->name,
             "%s view %s, image %dx%d (%d rays meet density, %d miss it)", args->value[OPT_VOLUME],
             volume_request_view(args), im->width, im->height, im->count, im->empty);
    snprintf(im->densest, sizeof im->densest, "%.17g,%.17g", densest[0], densest[1]);
    snprintf(im->size, sizeof im->size, "%dx%d", im->width, im->height);
    args->value[OPT_RAY] = im->densest;
    args->value[OPT_SIZE] = NULL;
    int kept = 0;
    const struct estimator *left_out[64];
    int left = 0;
    for (int k = 0; k < *count; k++) {
        struct advise_medium probe = {1, &im->rays[0]};
        if (has_closed_form_variance(chosen[k], chosen[k]->default_sampling, &probe))
            chosen[kept++] = chosen[k];
        else
            left_out[left++] = chosen[k];
    }
    if (kept == 0)
        tl_usage_error("none of the estimators has closed forms for an image; give --ray U,V");
    for (int k = 0; k < left && !quiet; k++)
        fprintf(stderr,
                "tracklab: %s has no closed-form variance, and a pilot measures one ray: advise "
                "it on a ray (--ray U,V)\n",
                left_out[k]->name);
    *count = kept;
}

static void image_free(struct image *im)
{
    for (int i = 0; i < im->count; i++)
        profile_free(&im->profiles[i]);
    free(im->profiles);
    free(im->points);
    free(im->rays);
}

/* "rrt, delta": the jobs' estimators for which `test` holds. */
static const char *job_names(int (*test)(const struct job *))
{
    static char names[512];
    names[0] = '\0';
    for (int k = 0; k < job_count; k++)
        if (test(&jobs[k]))
            snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s",
                     names[0] ? ", " : "", jobs[k].e->name);
    return names;
}

static int lacks_segments(const struct job *j)
{
    return !j->e->segments;
}

/* An estimator on segments held to one global majorant by --mubar or --mu-c: a constant
 * that the segments would set. */
static int held_by_constants(const struct job *j)
{
    int mubar = estimator_param_index(j->e, "mubar"), mu_c = estimator_param_index(j->e, "mu_c");
    return j->e->segments && ((mubar >= 0 && !isnan(j->fixed[mubar]) && isnan(grid.scale)) ||
                              (mu_c >= 0 && !isnan(j->fixed[mu_c]) && grid.control < 0));
}

/* A biased estimator on segments held to one global majorant by --majorant-scale below 1:
 * on segments it needs majorants that bound mu. */
static int held_by_scale(const struct job *j)
{
    return j->e->segments && !j->e->unbiased && grid.scale < 1.0;
}

static int kept_off_grids(const struct job *j)
{
    return held_by_constants(j) || held_by_scale(j);
}

/* A parameter option and the grid option that sets the same parameter. */
static void refuse_both(const struct parsed_args *args, const char *param, int option)
{
    int p = option_for_param(param);
    if (p >= 0 && args->value[p] && args->value[option])
        tl_usage_error("%s and %s both set %s: give one of them", option_name(p),
                       option_name(option), param);
}

/* At one global majorant --control gives mu_c and --majorant-scale mubar to every job that
 * takes them (as an image run does); on finer grids they fix the segments' choice. Returns
 * whether any job takes the option's parameter. */
static int fix_at_one_cell(const char *param, double value)
{
    int used = 0;
    for (int k = 0; k < job_count; k++) {
        int p = estimator_param_index(jobs[k].e, param);
        if (p >= 0 && isnan(jobs[k].fixed[p]))
            jobs[k].fixed[p] = value;
        used |= p >= 0;
    }
    return used;
}

/* The grids to search: --majorant-grid's where it gives N > 1 (or any N, from_one), none
 * where it gives 1, else 2, 4, ... up to the finest, from 1 with from_one (a camera's image).
 * Returns how many. */
static int grids_to_search(int fixed, int finest, int from_one, int cells[24])
{
    int count = 0;
    if (fixed > 1 || (fixed == 1 && from_one))
        cells[count++] = fixed;
    for (int n = from_one ? 1 : 2; !fixed && n <= finest && count < 24; n *= 2)
        cells[count++] = n;
    return count;
}

/* On a volume: the grids to search (1, 2, 4, ... up to the finest the volume allows, or
 * --majorant-grid's), what --control and --majorant-scale fix, and which jobs are searched
 * on grids above one cell; then each grid's rays, for those jobs, built once from one
 * opening of the volume. The medium's rays: plain, each through its point of the view. */
static void take_grid_options(const struct parsed_args *args, const struct profile *plain,
                              const double *points, int count, int camera_image)
{
    const char *cells = args->value[OPT_MAJORANT_GRID], *kind = args->value[OPT_CONTROL];
    const char *scale = args->value[OPT_MAJORANT_SCALE];
    grid = (struct grid_search){.control = kind ? (int)parse_control_kind(kind) : -1,
                                .scale = scale ? parse_majorant_scale(scale) : NAN};
    struct opened_volume *volume = volume_request_open(args);
    int fixed = cells ? parse_majorant_grid(cells) : 0, finest = volume_request_finest_grid(volume);
    if (fixed > finest)
        tl_usage_error("--majorant-grid %d: give 1 to %d cells per axis (one voxel per cell at "
                       "most along the volume's shortest axis)",
                       fixed, finest);
    refuse_both(args, "mubar", OPT_MAJORANT_SCALE);
    refuse_both(args, "mu_c", OPT_CONTROL);
    double control = 0.0; /* the rays' units; a --ray's transmittance scales them */
    volume_request_global(volume,
                          grid.control >= 0 ? (enum control_kind)grid.control : CONTROL_NONE, 1.0,
                          &grid.bound, &control);
    grid.bound *= plain[0].scale;
    if (kind && !fix_at_one_cell("mu_c", control * plain[0].scale))
        tl_usage_error("no estimator of --estimators takes a control (mu_c), which --control "
                       "sets: drop it or add one that does");
    if (scale && !fix_at_one_cell("mubar", grid.scale * grid.bound))
        tl_usage_error("no estimator of --estimators takes mubar, which --majorant-scale sets: "
                       "drop it or add one that does");
    int grid_cells[24], grid_count = grids_to_search(fixed, finest, camera_image, grid_cells);
    grid_fixed = fixed > 1;
    grid_only = grid_fixed || camera_image;
    grid_on = grid_count > 0;
    int on_segments = 0, searched = 0;
    for (int k = 0; k < job_count; k++) {
        jobs[k].advice.on_grid = jobs[k].e->segments;
        jobs[k].grids = jobs[k].advice.on_grid && grid_on && !kept_off_grids(&jobs[k]);
        on_segments |= jobs[k].advice.on_grid;
        searched |= jobs[k].grids;
    }
    if (camera_image && job_names(held_by_constants)[0])
        tl_usage_error("--camera: a camera's rays differ in length, so each takes mubar and mu_c "
                       "from the majorant grid's cells, which --mubar or --mu-c would fix for %s: "
                       "drop them (--majorant-scale and --control choose the cells' values)",
                       job_names(held_by_constants));
    if (camera_image && job_names(held_by_scale)[0])
        tl_usage_error("--camera: %s takes its majorant from the majorant grid's cells on a "
                       "camera's rays, and there it needs majorants that bound mu: give "
                       "--majorant-scale 1 or more",
                       job_names(held_by_scale));
    if (grid_fixed && job_names(held_by_constants)[0])
        tl_usage_error("--majorant-grid %d: on a grid the segments set mubar and mu_c, which "
                       "--mubar or --mu-c fixes for %s: drop one of them",
                       fixed, job_names(held_by_constants));
    if (grid_fixed && job_names(held_by_scale)[0])
        tl_usage_error("--majorant-grid %d: %s on majorant segments needs majorants that bound "
                       "mu: give --majorant-scale 1 or more",
                       fixed, job_names(held_by_scale));
    if (grid_fixed && !on_segments)
        tl_usage_error("--majorant-grid %d: no estimator of --estimators runs on majorant "
                       "segments; drop it or add one that does (%s)",
                       fixed, estimator_segment_names());
    for (int c = 0; searched && c < grid_count; c++) {
        struct grid_rays rays;
        volume_request_grid_rays(volume, grid_cells[c], plain, points, count, &rays);
        grid_search_add(&grid, &rays);
    }
    volume_request_close(volume);
}

/* What the grid search leaves out, and a given cost model without the segments' term. */
static void note_grids(const struct cost_model *given)
{
    if (!grid_on || quiet)
        return;
    const char *off = job_names(lacks_segments);
    if (off[0])
        fprintf(stderr,
                "tracklab: %s do%s not run on majorant segments: advised on one global "
                "majorant\n",
                off, strchr(off, ',') ? "" : "es");
    if (job_names(held_by_constants)[0])
        fprintf(stderr,
                "tracklab: %s: one global majorant only, whose constant --mubar or --mu-c "
                "fixes\n",
                job_names(held_by_constants));
    if (job_names(held_by_scale)[0])
        fprintf(stderr,
                "tracklab: %s: one global majorant only, since on segments it needs "
                "--majorant-scale 1 or more\n",
                job_names(held_by_scale));
    int segments = 0;
    for (int k = 0; k < job_count; k++)
        segments |= jobs[k].grids;
    if (segments && given && isnan(given->per_crossing))
        fprintf(stderr, "tracklab: --cost-model gives no nanoseconds per segment crossing or "
                        "placement: the walk through the majorant grids is charged nothing "
                        "(give NS,NS,NS,NS)\n");
    else if (segments && given && isnan(given->per_placement))
        fprintf(stderr, "tracklab: --cost-model gives no nanoseconds per segment placement: "
                        "the walk's placements are charged nothing (give NS,NS,NS,NS)\n");
}

int command_advise(int argc, char **argv)
{
    struct parsed_args args;
    if (parse_arguments_or_help(CMD_ADVISE, argc, argv, 0, &args))
        return TL_EXIT_OK;
    quiet = args.value[OPT_QUIET] != NULL;
    const struct estimator *chosen[64];
    job_count = parse_estimators(args.value[OPT_ESTIMATORS] ? args.value[OPT_ESTIMATORS] : "all",
                                 chosen, 0);
    struct budget budget = parse_budget(args.value[OPT_BUDGET]);
    struct cost_model given;
    int has_given = parse_cost_model(args.value[OPT_COST_MODEL], &given);
    struct image image = {0};
    int volume = volume_requested(&args);
    double point[2];
    volume_request_ray_point(&args, point); /* before take_image sets --ray to its densest */
    if (volume && !args.value[OPT_RAY])
        take_image(&args, &image, chosen, &job_count);
    for (int k = 0; k < job_count; k++)
        build_job(&jobs[k], &args, chosen[k]);
    take_fixed_params(&args);
    struct profile ray = jobs[0].request.run.profile; /* a --ray's medium (jobs get sorted) */
    if (volume && image.count)
        take_grid_options(&args, image.profiles, image.points, image.count,
                          args.value[OPT_CAMERA] != NULL);
    else if (volume)
        take_grid_options(&args, &ray, point, 1, 0);
    const char *json = args.value[OPT_JSON], *csv = args.value[OPT_CSV];
    if (json)
        output_plan("--json", json, FORMAT_JSON);
    if (csv)
        output_plan("--csv", csv, FORMAT_CSV);
    note_grids(has_given ? &given : NULL);
    report = (json && !strcmp(json, "-")) || (csv && !strcmp(csv, "-")) ? stderr : stdout;

    struct estimator_context ctx = context_of(&jobs[0]);
    struct advise_medium medium = {1, &ctx};
    if (image.count)
        medium = (struct advise_medium){image.count, image.rays};
    int needs_device = !has_given || args.value[OPT_VERIFY];
    for (int k = 0; k < job_count; k++)
        needs_device |= !has_closed_form_variance(jobs[k].e, jobs[k].request.run.sampling, &medium);
    struct cl_target target;
    if (needs_device)
        cl_choose_device(jobs[0].request.device_spec, &target);
    for (int k = 0; k < job_count; k++)
        choose_cost_model(&jobs[k], has_given ? &given : NULL, &target,
                          !volume                           ? COST_PROFILE
                          : jobs[0].request.run.grid_lookup ? COST_VOLUME_GRID
                                                            : COST_VOLUME,
                          args.value[OPT_RECALIBRATE] != NULL, jobs[k].grids);
    advise_all(&medium, &budget, &target);

    qsort(jobs, (size_t)job_count, sizeof jobs[0], compare_advice);
    struct advice ranked[64];
    for (int k = 0; k < job_count; k++) {
        struct advice *a = &jobs[k].advice;
        double best = jobs[0].advice.prediction.efficiency, e = a->prediction.efficiency;
        a->relative = isinf(best) ? (isinf(e) ? 1.0 : 0.0) : e / best;
    }
    struct advise_report r = {image.count ? image.name : jobs[0].request.run.profile.name,
                              image.count ? image.transmittance : ctx.transmittance,
                              &budget,
                              needs_device ? target.name : NULL,
                              ranked,
                              job_count,
                              -1,
                              ""};
    if (args.value[OPT_VERIFY]) {
        for (int k = 0; k < job_count; k++) {
            if (!quiet)
                fprintf(stderr, "tracklab: verifying %s at %.0f samples\n", jobs[k].e->name,
                        jobs[k].advice.prediction.samples);
            verify_job(&jobs[k], &image, &target);
        }
        r.ranking_holds = ranking_holds(r.ranking_note, sizeof r.ranking_note);
    }
    for (int k = 0; k < job_count; k++)
        ranked[k] = jobs[k].advice;
    advise_print_table(report, &r);
    if (json)
        advise_write_json(json, &r);
    if (csv)
        advise_write_csv(csv, &r);
    if (json || csv)
        outputs_commit();
    for (int k = 0; k < job_count; k++)
        run_request_free(&jobs[k].request);
    grid_search_free(&grid);
    image_free(&image);
    return TL_EXIT_OK;
}
