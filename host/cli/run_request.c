#include "cli/run_request.h"

#include "cli/values.h"
#include "cli/volume_request.h"
#include "cl/grid_bricks.h"
#include "core/fail.h"
#include "io/output_files.h"
#include "io/partial.h"
#include "core/text.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const uint64_t DEFAULT_MAX_LOOKUPS = UINT64_C(1000000000000); /* 1e12 */
enum { DEFAULT_SIDE = 256 };

static const struct estimator *choose_estimator(const char *name)
{
    const struct estimator *e = estimator_find(name);
    if (!e) {
        const char *names[64];
        for (int i = 0; i < estimator_count(); i++)
            names[i] = estimator_at(i)->name;
        const char *close = closest_word(name, names, estimator_count());
        tl_usage_error("unknown estimator '%s'%s%s%s: use one of %s", text_quoted(name),
                       close ? " (did you mean '" : "", close ? close : "", close ? "'?)" : "",
                       estimator_names());
    }
    return e;
}

/* "--mubar, --mu-c" */
static const char *param_options(const struct estimator *e)
{
    static char text[256];
    text[0] = '\0';
    for (int i = 0; i < e->param_count; i++)
        snprintf(text + strlen(text), sizeof text - strlen(text), "%s%s", i ? ", " : "",
                 option_name(option_for_param(e->params[i].name)));
    return text;
}

/* A parameter option the estimator does not take is a mistake, never ignored. */
static void refuse_foreign_params(const struct estimator *e, const struct parsed_args *args)
{
    const struct option_spec *table;
    int count = option_table(&table);
    for (int i = OPT_FIXED_COUNT; i < count; i++)
        if (args->value[i] && estimator_param_index(e, table[i].param) < 0)
            tl_usage_error("%s takes no %s: its parameters are %s", e->name, table[i].name,
                           param_options(e));
}

static const char *range_text(const struct estimator_param *p)
{
    static char text[96];
    snprintf(text, sizeof text, "%s%g to %g", p->min_excluded ? "above " : "", p->min, p->max);
    return text;
}

static int in_param_range(const struct estimator_param *p, double v)
{
    return estimator_param_admits(p, v);
}

/* Scales the run's profile, just loaded at scale 1, to the transmittance (0: keep its
 * values). */
static void scale_profile(struct run_definition *run, double transmittance)
{
    run->target_transmittance = transmittance;
    double depth = run->profile.shape_depth;
    if (transmittance > 0.0 && depth > 0.0 && !isfinite(-log(transmittance) / depth))
        tl_usage_error("profile %s has optical depth %s, too small to scale to transmittance %g "
                       "within the double range; give values of a larger magnitude (the scale "
                       "is free)",
                       text_quoted(run->profile.name), text_number(depth), transmittance);
    if (transmittance > 0.0)
        profile_scale_to_transmittance(&run->profile, transmittance);
    else if (!profile_is_table(&run->profile))
        tl_usage_error("--transmittance none keeps a CSV profile's values; the built-in '%s' "
                       "needs a transmittance between 0 and 1",
                       run->profile.name);
    depth = run->profile.depth;
    if (!(exp(-depth) > 0.0))
        tl_usage_error("profile %s has optical depth %s, so its transmittance exp(-%s) is below "
                       "the double range; give a larger --transmittance or smaller values",
                       text_quoted(run->profile.name), text_number(depth), text_number(depth));
}

static void load_profile(struct run_definition *run, const char *spec, double transmittance)
{
    /* The name goes verbatim into every output's metadata, which readers take as UTF-8. */
    if (!text_is_clean_utf8(spec))
        tl_usage_error("--profile %s: the name is not UTF-8 text (or holds control "
                       "characters), which the outputs' metadata must be; rename the file",
                       text_quoted(spec));
    profile_load(&run->profile, spec);
    if (run->profile.kind == TL_PROFILE_TABLE)
        output_plan_input("--profile", spec);
    scale_profile(run, transmittance);
}

/* An axis: the option's range, or the default (per mu_max where the parameter says so). */
static struct axis_range axis_of(const struct run_definition *run, const struct estimator_param *p,
                                 const char *given, int *defaulted)
{
    const char *option = option_name(option_for_param(p->name));
    *defaulted = !given;
    if (given) {
        if (!strchr(given, ':'))
            tl_usage_error("%s is an axis of %s: give a range LO:HI (a single value fixes only "
                           "parameters off the axes)",
                           option, run->estimator->name);
        return parse_range(option, given);
    }
    double unit = p->per_mu_max ? run->profile.mu_max : 1.0;
    struct axis_range a = {p->default_lo * unit, p->default_hi * unit};
    if (!(a.lo < a.hi))
        tl_usage_error("profile %s has mu_max = %g, so the default %s axis %g:%g is empty; give "
                       "%s LO:HI",
                       text_quoted(run->profile.name), run->profile.mu_max, option, a.lo, a.hi,
                       option);
    return a;
}

static void check_axis(const struct run_definition *run, const struct estimator_param *p,
                       struct axis_range a, int pixels, int integer, int defaulted)
{
    const char *option = option_name(option_for_param(p->name));
    double first, last;
    if (integer) {
        first = a.lo;
        last = a.hi;
    } else {
        first = a.lo + 0.5 / pixels * (a.hi - a.lo);
        last = a.lo + (pixels - 0.5) / pixels * (a.hi - a.lo);
    }
    if (in_param_range(p, first) && in_param_range(p, last))
        return;
    /* Shortest round-trip numbers: %g would print 999999:1000001 as "999999:1e+06". */
    char lo[32], hi[32];
    format_shortest(lo, a.lo);
    format_shortest(hi, a.hi);
    if (defaulted)
        tl_usage_error("the default %s axis %s:%s (from mu_max = %g of profile %s at this "
                       "transmittance) puts pixel centres at %s to %s, but %s's %s must be %s; "
                       "give %s LO:HI",
                       option, lo, hi, run->profile.mu_max, text_quoted(run->profile.name),
                       text_number(first), text_number(last), run->estimator->name, p->name,
                       range_text(p), option);
    tl_usage_error("%s %s:%s puts pixel centres at %s to %s, but %s's %s must be %s%s", option, lo,
                   hi, text_number(first), text_number(last), run->estimator->name, p->name,
                   range_text(p), integer ? " (whole numbers)" : "");
}

static void set_axes(struct run_definition *run, const struct parsed_args *args, int width,
                     int height)
{
    const struct estimator *e = run->estimator;
    struct plane *plane = &run->plane;
    const struct estimator_param *px = &e->params[e->x_param];
    int x_default, y_default = 1;
    plane->x = axis_of(run, px, args->value[option_for_param(px->name)], &x_default);
    plane->x_integer = px->integer;
    if (px->integer && (plane->x.lo != floor(plane->x.lo) || plane->x.hi != floor(plane->x.hi)))
        tl_usage_error("%s %g:%g must be whole numbers", option_name(option_for_param(px->name)),
                       plane->x.lo, plane->x.hi);
    double values = plane->x.hi - plane->x.lo + 1.0;
    plane->width = width ? width : px->integer && values <= 16384 ? (int)values : DEFAULT_SIDE;
    if (px->integer && plane->width > values)
        tl_usage_error("--size %dx%d has more columns than %s %g:%g has values (%g)", plane->width,
                       height ? height : 1, option_name(option_for_param(px->name)), plane->x.lo,
                       plane->x.hi, values);
    check_axis(run, px, plane->x, plane->width, px->integer, x_default);
    plane->has_y = e->y_param >= 0;
    if (!plane->has_y) {
        if (height > 1)
            tl_usage_error("%s has one axis, so its plane has one row: give --size %dx1", e->name,
                           width);
        plane->height = 1;
        return;
    }
    const struct estimator_param *py = &e->params[e->y_param];
    plane->y = axis_of(run, py, args->value[option_for_param(py->name)], &y_default);
    plane->y_integer = py->integer;
    plane->height = height ? height : DEFAULT_SIDE;
    check_axis(run, py, plane->y, plane->height, py->integer, y_default);
}

/* Parameters off the axes: their option's single value, or the default. */
static void set_fixed_params(struct run_definition *run, const struct parsed_args *args)
{
    const struct estimator *e = run->estimator;
    for (int i = 0; i < e->param_count; i++) {
        const struct estimator_param *p = &e->params[i];
        run->fixed[i] = p->default_lo * (p->per_mu_max ? run->profile.mu_max : 1.0);
        if (i == e->x_param || i == e->y_param)
            continue;
        const char *given = args->value[option_for_param(p->name)];
        if (!given)
            continue;
        const char *option = option_name(option_for_param(p->name));
        double v = parse_real(option, given);
        if (!in_param_range(p, v))
            tl_usage_error("%s %s: %s's %s must be %s", option, text_quoted(given), e->name,
                           p->name, range_text(p));
        run->fixed[i] = v;
    }
}

static unsigned choose_sampling(const struct estimator *e, const char *name)
{
    if (!name)
        return e->default_sampling;
    char names[128] = "";
    for (unsigned s = 0; s <= TL_SAMPLING_OWN; s++) {
        if (!(e->samplings & 1u << s))
            continue;
        const char *word = estimator_sampling_name(e, s);
        if (strcmp(name, word) == 0)
            return s;
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", names[0] ? ", " : "",
                 word);
    }
    tl_usage_error("--sampling '%s': %s supports %s", text_quoted(name), e->name, names);
}

static void set_samples(struct run_definition *run, const struct parsed_args *args,
                        uint64_t default_samples)
{
    const char *given = args->value[OPT_SAMPLES];
    run->samples = given ? parse_count("--samples", given, 2, UINT64_C(1) << 48) : default_samples;
    run->sample_begin = 0;
    run->sample_end = run->samples;
    if (!args->value[OPT_SAMPLE_RANGE])
        return;
    parse_sample_range("--sample-range", args->value[OPT_SAMPLE_RANGE], &run->sample_begin,
                       &run->sample_end);
    if (run->sample_begin % TL_CHUNK_SAMPLES != 0)
        tl_usage_error("--sample-range %s: A must be a multiple of the chunk size %u",
                       text_quoted(args->value[OPT_SAMPLE_RANGE]), TL_CHUNK_SAMPLES);
    if (run->sample_end > run->samples)
        tl_usage_error("--sample-range %s ends past --samples %llu",
                       text_quoted(args->value[OPT_SAMPLE_RANGE]),
                       (unsigned long long)run->samples);
    if (run->sample_end % TL_CHUNK_SAMPLES != 0 && run->sample_end != run->samples)
        tl_usage_error("--sample-range %s: B must be a multiple of %u or the run's --samples %llu",
                       text_quoted(args->value[OPT_SAMPLE_RANGE]), TL_CHUNK_SAMPLES,
                       (unsigned long long)run->samples);
}

static void set_tile(struct run_definition *run, const struct parsed_args *args)
{
    struct plane *p = &run->plane;
    run->tile = (struct tile){0, p->width, 0, p->height};
    if (!args->value[OPT_TILE])
        return;
    run->tile = parse_tile("--tile", args->value[OPT_TILE]);
    if (run->tile.x1 > p->width || run->tile.y1 > p->height)
        tl_usage_error("--tile %s leaves the %dx%d plane", text_quoted(args->value[OPT_TILE]),
                       p->width, p->height);
}

/* An image run's parameters, the same on every pixel: mubar the majorant, mu_c the control,
 * any other the middle of its default range (rounded for counts); an option's single value
 * takes precedence over each. */
static void set_image_params(struct run_definition *run, const struct parsed_args *args,
                             const struct image_medium *m)
{
    const struct estimator *e = run->estimator;
    for (int i = 0; i < e->param_count; i++) {
        const struct estimator_param *p = &e->params[i];
        double middle = 0.5 * (p->default_lo + p->default_hi) * (p->per_mu_max ? m->majorant : 1.0);
        run->fixed[i] = strcmp(p->name, "mubar") == 0  ? m->majorant
                        : strcmp(p->name, "mu_c") == 0 ? m->control
                        : p->integer                   ? floor(middle)
                                                       : middle;
        const char *given = args->value[option_for_param(p->name)];
        const char *option = option_name(option_for_param(p->name));
        if (given && strchr(given, ':'))
            tl_usage_error("%s %s: an image run fixes every parameter on every pixel; give one "
                           "value (a plane of parameters is a --ray run)",
                           option, text_quoted(given));
        if (given)
            run->fixed[i] = parse_real(option, given);
        if (!in_param_range(p, run->fixed[i]) ||
            (p->integer && run->fixed[i] != floor(run->fixed[i])))
            tl_usage_error("%s's %s %s is out of its range %s%s: give %s", e->name, p->name,
                           text_number(run->fixed[i]), range_text(p),
                           p->integer ? " (whole numbers)" : "", option);
    }
}

/* render --volume without --ray: one ray per pixel of the view (--size, default 64x64). */
static void build_image_run(struct run_request *r, const struct parsed_args *args)
{
    if (args->value[OPT_TRANSMITTANCE])
        tl_usage_error("--transmittance is not available for an image run (render --volume "
                       "without --ray): its rays keep the volume's values (scale them with "
                       "--density-scale), or give --ray U,V for one ray's plane");
    struct run_definition *run = &r->run;
    int width = 64, height = 64;
    if (args->value[OPT_SIZE])
        parse_size("--size", args->value[OPT_SIZE], &width, &height);
    const struct estimator *e = run->estimator;
    int takes_control = estimator_param_index(e, "mu_c") >= 0;
    if (args->value[OPT_CONTROL] && !takes_control)
        tl_usage_error("%s takes no control (mu_c): drop --control", e->name);
    volume_request_image_medium(args, width, height, takes_control, &r->image);
    const struct image_medium *m = &r->image;
    if (m->segmented && !e->segments)
        tl_usage_error("%s does not run on majorant segments (--majorant-grid %d%s): give "
                       "--majorant-grid 1%s, or an estimator that does (%s)",
                       e->name, m->majorant_cells, args->value[OPT_CAMERA] ? ", --camera" : "",
                       args->value[OPT_CAMERA] ? " and --view" : "", estimator_segment_names());
    if (m->segmented && !e->unbiased && m->majorant_scale < 1.0)
        tl_usage_error("%s on majorant segments needs majorants that bound mu: give "
                       "--majorant-scale 1 or more",
                       e->name);
    if (m->densest < 0)
        tl_usage_error("no ray of the %dx%d image of %s meets density: check --view and "
                       "'tracklab volumes %s'",
                       width, height, text_quoted(args->value[OPT_VOLUME]),
                       text_quoted(args->value[OPT_VOLUME]));
    run->rays = m->rays;
    const struct profile *deepest = &m->rays[m->densest];
    char name[512], looking[160];
    volume_request_looking(args, looking, sizeof looking);
    snprintf(name, sizeof name, "%s %s, image %dx%d, densest ray %.17g,%.17g",
             args->value[OPT_VOLUME], looking, width, height, (m->densest % width + 0.5) / width,
             (m->densest / width + 0.5) / height);
    /* The run's own profile, which the metadata describes, is the densest ray's. */
    profile_from_table(&run->profile, deepest->kind, name, deepest->knot_z, deepest->knot_g,
                       deepest->knot_count);
    run->plane = (struct plane){.width = width, .height = height, .has_y = 1};
    /* u left to right, v top to bottom: plane_y gives v with the y axis from 1 down to 0. */
    run->plane.x = (struct axis_range){0.0, 1.0};
    run->plane.y = (struct axis_range){1.0, 0.0};
    set_image_params(run, args, m);
    struct image_source *source = &run->image;
    snprintf(source->volume, sizeof source->volume, "%s", args->value[OPT_VOLUME]);
    snprintf(source->view, sizeof source->view, "%s", volume_request_view(args));
    if (args->value[OPT_CAMERA]) {
        if (strlen(args->value[OPT_CAMERA]) >= sizeof source->camera)
            tl_usage_error("--camera '%s' is longer than the %zu characters a partial result "
                           "keeps of it: give its numbers with fewer digits",
                           text_quoted(args->value[OPT_CAMERA]), sizeof source->camera - 1);
        snprintf(source->camera, sizeof source->camera, "%s", args->value[OPT_CAMERA]);
    }
    source->density_scale = args->value[OPT_DENSITY_SCALE]
                                ? parse_real("--density-scale", args->value[OPT_DENSITY_SCALE])
                                : 1.0;
    source->majorant_grid = m->majorant_cells;
    source->majorant_scale = m->majorant_scale;
    snprintf(source->control, sizeof source->control, "%s", m->control_kind);
    snprintf(source->filter, sizeof source->filter, "%s",
             FILTER_NAMES[volume_request_filter(args)]);
    source->empty_rays = m->empty;
    source->digest = run_image_digest(m->rays, m->count);
    run_image_choice(run);
    set_tile(run, args);
}

static void set_kernel_requests(struct run_request *r, const struct parsed_args *args)
{
    static const char *const precisions[] = {"auto", "float", "double", NULL};
    static const char *const accumulations[] = {"double", "float-float", "auto", NULL};
    struct run_definition *run = &r->run;
    run->precision = args->value[OPT_PRECISION]
                         ? (enum precision_policy)parse_choice(
                               "--precision", args->value[OPT_PRECISION], precisions)
                         : PRECISION_AUTO;
    r->variant.lanes = 0;
    if (args->value[OPT_LANES] && strcmp(args->value[OPT_LANES], "auto") != 0) {
        r->variant.lanes = (int)parse_count("--lanes", args->value[OPT_LANES], 1, 16);
        if (r->variant.lanes != 1 && r->variant.lanes != 4 && r->variant.lanes != 8 &&
            r->variant.lanes != 16)
            tl_usage_error("--lanes '%s' must be 1, 4, 8, 16 or auto", args->value[OPT_LANES]);
    }
    r->variant.accumulate = -1;
    if (args->value[OPT_ACCUMULATE]) {
        int a = parse_choice("--accumulate", args->value[OPT_ACCUMULATE], accumulations);
        r->variant.accumulate = a == 2 ? -1 : a; /* TL_ACCUMULATE_DOUBLE 0, FLOAT_FLOAT 1 */
    }
    r->variant.local_size =
        args->value[OPT_LOCAL_SIZE]
            ? (int)parse_count("--local-size", args->value[OPT_LOCAL_SIZE], 1, 1024)
            : 0;
    r->fixed_chunks = args->value[OPT_BATCH]
                          ? (int)parse_count("--batch", args->value[OPT_BATCH], 1, 1 << 20)
                          : 0;
    r->device_spec = args->value[OPT_DEVICE];
}

/* --lookup grid: the volume's voxels for the kernels (volume_requested has checked that
 * there is a volume). A run built from the options reads them itself, so it may resume a
 * checkpoint of grid lookups: the partial's rays digest and lookup are checked against it
 * (partial_mismatch), which tells another volume or lookup apart. */
static void set_lookup(struct run_request *r, const struct parsed_args *args)
{
    static const char *const lookups[] = {"table", "grid", NULL};
    if (!args->value[OPT_LOOKUP] || parse_choice("--lookup", args->value[OPT_LOOKUP], lookups) == 0)
        return;
    r->grid = volume_request_grid(args, &r->run.grid_values);
    r->run.grid = r->grid;
    r->run.grid_lookup = 1;
    r->run.grid_brick_values = grid_brick_values(r->grid, &r->run.grid_brick_count);
}

static void build_run(struct run_request *r, const struct parsed_args *args)
{
    struct run_definition *run = &r->run;
    int width = 0, height = 0;
    if (args->value[OPT_SIZE])
        parse_size("--size", args->value[OPT_SIZE], &width, &height);
    set_axes(run, args, width, height);
    set_fixed_params(run, args);
    set_tile(run, args);
}

void run_request_build(struct run_request *r, const struct parsed_args *args,
                       const struct run_defaults *d)
{
    memset(r, 0, sizeof *r);
    struct run_definition *run = &r->run;
    const char *name = args->value[OPT_ESTIMATOR] ? args->value[OPT_ESTIMATOR] : d->estimator;
    run->estimator = choose_estimator(name);
    refuse_foreign_params(run->estimator, args);
    run->sampling = choose_sampling(run->estimator, args->value[OPT_SAMPLING]);
    run->seed = args->value[OPT_SEED]
                    ? (uint32_t)parse_count("--seed", args->value[OPT_SEED], 0, UINT32_MAX)
                    : 1u;
    run->stream = estimator_id(args->value[OPT_STREAM] ? choose_estimator(args->value[OPT_STREAM])
                                                       : run->estimator);
    run->max_lookups =
        args->value[OPT_MAX_LOOKUPS]
            ? parse_count("--max-lookups", args->value[OPT_MAX_LOOKUPS], 1, UINT64_MAX / 2)
            : DEFAULT_MAX_LOOKUPS;
    set_samples(run, args, d->samples);
    set_kernel_requests(r, args);
    r->quiet = args->value[OPT_QUIET] != NULL;
    r->verbose = args->value[OPT_VERBOSE] != NULL;
    if (volume_requested(args) &&
        (args->command == CMD_RENDER || args->command == CMD_SWEEP ||
         args->command == CMD_ADVISE) &&
        !args->value[OPT_RAY]) {
        build_image_run(r, args);
        set_lookup(r, args);
        return;
    }
    if (volume_requested(args)) {
        /* A volume's values are the medium's own: kept unless a transmittance is asked for. */
        volume_request_profile(args, &run->profile);
        if (!(run->profile.depth > 0.0))
            tl_usage_error("%s meets no density: choose another --ray ('tracklab volumes %s' "
                           "gives the grid's bounding boxes)",
                           text_quoted(run->profile.name), text_quoted(args->value[OPT_VOLUME]));
        scale_profile(run, args->value[OPT_TRANSMITTANCE]
                               ? parse_transmittance(args->value[OPT_TRANSMITTANCE])
                               : 0.0);
        build_run(r, args);
        set_lookup(r, args);
        return;
    }
    const char *profile = args->value[OPT_PROFILE] ? args->value[OPT_PROFILE] : d->profile;
    if (!profile)
        tl_usage_error("%s needs --profile NAME|FILE.csv (or --volume): see 'tracklab %s --help'",
                       command_spec(args->command)->name, command_spec(args->command)->name);
    double t = args->value[OPT_TRANSMITTANCE] ? parse_transmittance(args->value[OPT_TRANSMITTANCE])
                                              : d->transmittance;
    load_profile(run, profile, t);
    build_run(r, args);
}

void run_request_resume(struct run_request *r, const struct parsed_args *args, const char *path)
{
    static const int run_options[] = {
        OPT_ESTIMATOR, OPT_TRANSMITTANCE, OPT_SIZE,          OPT_SEED,           OPT_STREAM,
        OPT_SAMPLING,  OPT_PRECISION,     OPT_TILE,          OPT_SAMPLE_RANGE,   OPT_VIEW,
        OPT_RAY,       OPT_DENSITY_SCALE, OPT_MAJORANT_GRID, OPT_MAJORANT_SCALE, OPT_CONTROL,
        OPT_LOOKUP,    OPT_FILTER,        OPT_CAMERA};
    const struct option_spec *table;
    int count = option_table(&table);
    for (int i = 0; i < count; i++) {
        int defining = i >= OPT_FIXED_COUNT;
        for (size_t k = 0; k < sizeof run_options / sizeof run_options[0]; k++)
            defining |= i == run_options[k];
        if (defining && args->value[i])
            tl_usage_error("--resume %s takes the run from the file: drop %s (or give --profile "
                           "or --volume and the run's every option, which are then checked "
                           "against it)",
                           text_quoted(path), table[i].name);
    }
    output_plan_input("--resume", path);
    memset(r, 0, sizeof *r);
    r->resumed = malloc(sizeof *r->resumed);
    if (!r->resumed)
        tl_runtime_error("out of memory for --resume's file");
    char error[512];
    if (partial_read(path, r->resumed, error, sizeof error) != 0)
        tl_usage_error("--resume: %s", error);
    struct run_definition *run = &r->run;
    partial_run_definition(r->resumed, path, run);
    /* Partial results hold no voxels. */
    if (run->grid_lookup)
        tl_usage_error("--resume %s holds grid lookups, and a partial result holds no voxels: "
                       "give --volume and the run's options again with --lookup grid, which "
                       "read them and are checked against the file",
                       text_quoted(path));
    /* An image run's rays, those of its tile, are the request's to free. */
    r->image.rays = run->rays;
    r->image.count = run->rays ? plane_size(&run->plane) : 0;
    enum precision_policy precision = run->precision;
    set_kernel_requests(r, args);
    run->precision = precision;
    run->max_lookups =
        args->value[OPT_MAX_LOOKUPS]
            ? parse_count("--max-lookups", args->value[OPT_MAX_LOOKUPS], 1, UINT64_MAX / 2)
            : DEFAULT_MAX_LOOKUPS;
    if (args->value[OPT_SAMPLES]) {
        uint64_t samples = parse_count("--samples", args->value[OPT_SAMPLES], 2, UINT64_C(1) << 48);
        /* The run's own --samples is consistent; another takes a whole run further. */
        if (samples != run->samples && (run->sample_end != run->samples || run->sample_begin != 0))
            tl_usage_error("--resume %s holds the sample range %llu:%llu of a run of %llu: it "
                           "cannot go past it; drop --samples",
                           text_quoted(path), (unsigned long long)run->sample_begin,
                           (unsigned long long)run->sample_end, (unsigned long long)run->samples);
        if (samples != run->samples)
            run->samples = run->sample_end = samples;
    }
    r->quiet = args->value[OPT_QUIET] != NULL;
    r->verbose = args->value[OPT_VERBOSE] != NULL;
}

void run_request_reprofile(struct run_request *r, const struct parsed_args *args,
                           const char *profile, double transmittance)
{
    profile_free(&r->run.profile);
    load_profile(&r->run, profile, transmittance);
    build_run(r, args);
}

void run_request_free(struct run_request *r)
{
    if (r->resumed)
        partial_free(r->resumed);
    free(r->resumed);
    r->resumed = NULL;
    profile_free(&r->run.profile);
    image_medium_free(&r->image);
    free(r->grid);
    r->grid = NULL;
    r->run.rays = NULL;
    r->run.grid = NULL;
}
