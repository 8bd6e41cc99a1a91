#include "cli/volume_request.h"

#include "cli/values.h"
#include "core/fail.h"
#include "core/text.h"
#include "io/output_files.h"
#include "volume/device_grid.h"
#include "volume/majorant_grid.h"
#include "volume/volume_source.h"
#include "volume/volume_view.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int volume_requested(const struct parsed_args *args)
{
    static const int needs_volume[] = {
        OPT_VIEW,    OPT_RAY,    OPT_DENSITY_SCALE, OPT_MAJORANT_GRID, OPT_MAJORANT_SCALE,
        OPT_CONTROL, OPT_LOOKUP, OPT_FILTER,        OPT_CAMERA};
    if (args->value[OPT_VOLUME]) {
        if (args->value[OPT_PROFILE])
            tl_usage_error("--volume and --profile both name the medium: give one of them");
        return 1;
    }
    for (size_t i = 0; i < sizeof needs_volume / sizeof needs_volume[0]; i++)
        if (args->value[needs_volume[i]])
            tl_usage_error(
                "%s is an option of a volume's medium: give --volume FILE[:GRID]|NAME too",
                option_name(needs_volume[i]));
    return 0;
}

/* "U,V", each a fraction of the view from 0 to 1. */
static void parse_ray(const char *text, double *u, double *v)
{
    const char *comma = strchr(text, ',');
    char first[256];
    if (!comma || (size_t)(comma - text) >= sizeof first)
        tl_usage_error("--ray '%s' must be U,V (fractions of the view, 0,0 the top left)",
                       text_quoted(text));
    memcpy(first, text, (size_t)(comma - text));
    first[comma - text] = '\0';
    *u = parse_real("--ray", first);
    *v = parse_real("--ray", comma + 1);
    if (!(*u >= 0.0 && *u <= 1.0 && *v >= 0.0 && *v <= 1.0))
        tl_usage_error("--ray '%s': U and V must lie in [0, 1] (fractions of the view)",
                       text_quoted(text));
}

/* The volume spec names, read once per process: advise builds a run for each of its
 * estimators, and an image's grid lookups and majorant grids ask again, all of the same
 * file, which may take seconds to read. The voxels stay until the process exits; callers
 * get the volume with them shared, read-only, and free nothing. */
static struct volume read_once(const char *spec)
{
    static struct volume volume;
    static char *read_spec;
    if (!read_spec || strcmp(read_spec, spec) != 0) {
        if (read_spec)
            volume_free(&volume);
        free(read_spec);
        read_spec = NULL;
        volume_open(&volume, spec, NULL);
        read_spec = malloc(strlen(spec) + 1);
        if (!read_spec)
            tl_runtime_error("out of memory for a volume's name");
        strcpy(read_spec, spec);
    }
    return volume;
}

/* The volume, its view and the ray point the options name (the point's defaults 0.5,0.5). */
static void open_view(const struct parsed_args *args, struct volume *volume,
                      struct volume_view *view, double *u, double *w)
{
    const char *spec = args->value[OPT_VOLUME];
    double scale = 1.0, point[2];
    volume_request_ray_point(args, point);
    *u = point[0];
    *w = point[1];
    if (args->value[OPT_DENSITY_SCALE]) {
        scale = parse_real("--density-scale", args->value[OPT_DENSITY_SCALE]);
        if (!(scale > 0.0))
            tl_usage_error("--density-scale %s: extinction is S times the density, S above 0",
                           text_quoted(args->value[OPT_DENSITY_SCALE]));
    }
    /* The spec goes verbatim into the profile's name, and so into every output's metadata. */
    if (!text_is_clean_utf8(spec))
        tl_usage_error("--volume %s: the name is not UTF-8 text (or holds control "
                       "characters), which the outputs' metadata must be; rename the file",
                       text_quoted(spec));
    *volume = read_once(spec);
    if (volume_spec_is_file(spec))
        output_plan_input("--volume", spec);
    volume->density_scale = scale;
    volume->filter = (enum volume_filter)volume_request_filter(args);
    if (args->value[OPT_CAMERA] && args->value[OPT_VIEW])
        tl_usage_error("--camera and --view both choose the view: give one of them");
    if (args->value[OPT_CAMERA]) {
        volume_view_init_camera(view, volume, "--camera", args->value[OPT_CAMERA]);
    } else
        volume_view_init(view, volume, "--view", volume_request_view(args));
}

/* The ray's line in the grid's box coordinates, z in [0, 1] for its t, and the unit that
 * turns the trilinear value into the profile's g (the knots' units: world values times the
 * ray's length). */
static struct profile_line ray_line(const struct volume *volume, const struct volume_view *view,
                                    double u, double w)
{
    struct volume_ray ray = volume_view_ray(view, u, w);
    double o[3], d[3];
    volume_ray_to_index(volume, &ray, o, d);
    struct profile_line line;
    line.unit = volume->density_scale * volume_view_ray_length(view, &ray);
    for (int a = 0; a < 3; a++) {
        line.origin[a] = o[a] + ray.t0 * d[a] - volume->lo[a];
        line.direction[a] = (ray.t1 - ray.t0) * d[a];
    }
    return line;
}

/* The profile of the view's ray through (u, w). */
static void ray_profile(const struct parsed_args *args, const struct volume *volume,
                        const struct volume_view *view, double u, double w, struct profile *profile)
{
    double *z, *mu;
    int cubic;
    int knots = volume_view_profile(volume, view, u, w, &z, &mu, &cubic);
    char name[400], looking[160];
    volume_request_looking(args, looking, sizeof looking);
    run_ray_name(name, sizeof name, args->value[OPT_VOLUME], looking, u, w, volume->density_scale,
                 FILTER_NAMES[volume->filter]);
    profile_from_table(profile, cubic ? TL_PROFILE_CUBIC : TL_PROFILE_TABLE, name, z, mu, knots);
    profile->line = ray_line(volume, view, u, w);
    free(z);
    free(mu);
}

const char *const FILTER_NAMES[] = {"trilinear", "nearest", NULL};

const char *volume_request_view(const struct parsed_args *args)
{
    return args->value[OPT_CAMERA] ? "camera"
           : args->value[OPT_VIEW] ? args->value[OPT_VIEW]
                                   : "+z";
}

void volume_request_looking(const struct parsed_args *args, char *out, size_t size)
{
    run_looking(out, size, volume_request_view(args), args->value[OPT_CAMERA]);
}

int volume_request_filter(const struct parsed_args *args)
{
    return args->value[OPT_FILTER] ? parse_choice("--filter", args->value[OPT_FILTER], FILTER_NAMES)
                                   : VOLUME_TRILINEAR;
}

enum control_kind parse_control_kind(const char *text)
{
    return (enum control_kind)parse_choice("--control", text, CONTROL_NAMES);
}

/* A majorant cell's control of that kind, from its bound, minorant and mean. */
static double cell_control(enum control_kind kind, double max, double min, double mean)
{
    return kind == CONTROL_MEAN  ? mean
           : kind == CONTROL_MID ? 0.5 * (min + max)
           : kind == CONTROL_MIN ? min
                                 : 0.0;
}

/* Knots (z, mu) with the boundaries b[0..m] added, mu interpolated there (it is linear
 * between knots, so the profile is the same); a boundary within 1e-12 of a knot moves onto
 * it. Returns the new count; *out_z, *out_mu malloc'd. */
static int knots_with_boundaries(const double *z, const double *mu, int n, double *b, int m,
                                 double **out_z, double **out_mu)
{
    *out_z = malloc((size_t)(n + m + 1) * 2 * sizeof **out_z);
    if (!*out_z)
        tl_runtime_error("out of memory for a ray's knots");
    *out_mu = *out_z + n + m + 1;
    int count = 0, k = 0;
    for (int j = 0; j <= m; j++) {
        while (k < n && z[k] < b[j] - 1e-12) {
            (*out_z)[count] = z[k];
            (*out_mu)[count++] = mu[k++];
        }
        if (k < n && fabs(z[k] - b[j]) <= 1e-12) {
            b[j] = z[k];
            continue; /* taken as the next knot */
        }
        double t = (b[j] - z[k - 1]) / (z[k] - z[k - 1]);
        (*out_z)[count] = b[j];
        (*out_mu)[count++] = mu[k - 1] + t * (mu[k] - mu[k - 1]);
    }
    while (k < n) {
        (*out_z)[count] = z[k];
        (*out_mu)[count++] = mu[k++];
    }
    return count;
}

/* A cubic table's control points (z, mu; 3 per piece and the end) with the boundaries
 * b[0..m] made ends of pieces: a piece a boundary cuts is split there by de Casteljau's rule
 * (the two halves are the same cubic), and a boundary within 1e-12 of a piece's end moves
 * onto it, as for linear knots. Returns the new count; *out_z, *out_mu malloc'd. */
static int cubic_knots_with_boundaries(const double *z, const double *mu, int n, double *b, int m,
                                       double **out_z, double **out_mu)
{
    *out_z = malloc((size_t)(n + 3 * m + 3) * 2 * sizeof **out_z);
    if (!*out_z)
        tl_runtime_error("out of memory for a ray's knots");
    *out_mu = *out_z + n + 3 * m + 3;
    int count = 0, j = 0;
    for (int piece = 0; 3 * piece + 1 < n; piece++) {
        double z0 = z[3 * piece], z3 = z[3 * piece + 3], c[4];
        for (int k = 0; k < 4; k++)
            c[k] = mu[3 * piece + k];
        while (j <= m && b[j] <= z0 + 1e-12) {
            if (fabs(b[j] - z0) <= 1e-12)
                b[j] = z0;
            j++;
        }
        for (; j <= m && b[j] < z3 - 1e-12; j++) {
            /* The left part [z0, b] out, the right one [b, z3] kept as the piece. */
            double w = (b[j] - z0) / (z3 - z0), v = 1.0 - w;
            double p01 = v * c[0] + w * c[1], p12 = v * c[1] + w * c[2], p23 = v * c[2] + w * c[3];
            double p012 = v * p01 + w * p12, p123 = v * p12 + w * p23;
            double left[3] = {c[0], p01, p012};
            for (int k = 0; k < 3; k++) {
                (*out_z)[count] = k == 0 ? z0 : z0 + (b[j] - z0) * k / 3.0;
                (*out_mu)[count++] = left[k];
            }
            c[0] = v * p012 + w * p123;
            c[1] = p123;
            c[2] = p23;
            z0 = b[j];
        }
        for (int k = 0; k < 3; k++) {
            (*out_z)[count] = k == 0 ? z0 : z0 + (z3 - z0) * k / 3.0;
            (*out_mu)[count++] = c[k];
        }
    }
    (*out_z)[count] = z[n - 1];
    (*out_mu)[count++] = mu[n - 1];
    for (; j <= m; j++) /* the last boundary, 1, is the last knot */
        if (fabs(b[j] - z[n - 1]) <= 1e-12)
            b[j] = z[n - 1];
    return count;
}

/* The plain ray (a profile of the view through (u, w), scale 1 or another) through the
 * cells of a majorant grid: *ray its profile with the cells' segments, their rates and
 * controls still 0, *cells the bound, minorant and mean of each segment's cell (3 per
 * segment, the volume's units, malloc'd), and *length the ray's world length (the
 * profile's unit; a camera's rays differ in it). Returns the segment count. */
static int segment_ray(const struct volume *volume, const struct volume_view *view,
                       const struct majorant_grid *grid, const struct profile *plain, double u,
                       double w, struct profile *ray, double **cells_out, double *length)
{
    struct volume_ray line = volume_view_ray(view, u, w);
    *length = volume_view_ray_length(view, &line);
    struct majorant_segment *cells;
    int m = majorant_grid_segments(grid, volume, &line, &cells);
    if (m <= 0 && !view->camera)
        tl_runtime_error("the ray through %g,%g crosses no majorant cell", u, w);
    if (m <= 0) { /* a camera's ray that misses the support: one segment of nothing */
        cells = malloc(sizeof *cells);
        if (!cells)
            tl_runtime_error("out of memory for a ray's segments");
        *cells = (struct majorant_segment){0.0, 1.0, 0.0, 0.0, 0.0};
        m = 1;
    }
    double *b = malloc((size_t)(3 * m + 1) * sizeof *b);
    *cells_out = malloc((size_t)(3 * m) * sizeof **cells_out);
    if (!b || !*cells_out)
        tl_runtime_error("out of memory for a ray's segments");
    double *zero = b + m + 1, *kept_cells = *cells_out;
    int kept = 0; /* cells the ray only grazes (no length) are left out */
    for (int i = 0; i < m; i++) {
        if (!(cells[i].t1 - cells[i].t0 > 1e-12) && m > 1)
            continue;
        b[kept] = kept == 0 ? 0.0 : cells[i].t0; /* the ray spans the support: t 0 to 1 */
        zero[kept] = zero[kept + m] = 0.0;
        kept_cells[3 * kept] = cells[i].max;
        kept_cells[3 * kept + 1] = cells[i].min;
        kept_cells[3 * kept + 2] = cells[i].mean;
        kept++;
    }
    m = kept;
    b[m] = 1.0;
    free(cells);
    double *z, *mu;
    int knots =
        plain->kind == TL_PROFILE_CUBIC
            ? cubic_knots_with_boundaries(plain->knot_z, plain->knot_g, plain->knot_count, b, m, &z,
                                          &mu)
            : knots_with_boundaries(plain->knot_z, plain->knot_g, plain->knot_count, b, m, &z, &mu);
    profile_from_table(ray, plain->kind, plain->name, z, mu, knots);
    ray->line = plain->line;
    if (plain->scale != 1.0)
        profile_set_scale(ray, plain->scale);
    profile_set_segments(ray, m, b, zero, zero + m);
    free(z);
    free(b);
    return m;
}

/* Segment i's majorant `scale` times its cell's bound and its control of that kind, in the
 * profile's units: the volume's values times the ray's length (and the profile's own scale,
 * where a transmittance set one). */
static void set_segment_constants(struct profile *ray, const double *cells, double length,
                                  enum control_kind kind, double scale)
{
    for (int i = 0; i < ray->segment_count; i++) {
        const double *c = cells + 3 * i;
        ray->segment_rate[i] = scale * c[0] * length;
        ray->segment_control[i] = cell_control(kind, c[0], c[1], c[2]) * length;
        if (ray->scale != 1.0) {
            ray->segment_rate[i] *= ray->scale;
            ray->segment_control[i] *= ray->scale;
        }
    }
}

void volume_request_profile(const struct parsed_args *args, struct profile *profile)
{
    struct volume volume;
    struct volume_view view;
    double u, w;
    open_view(args, &volume, &view, &u, &w);
    ray_profile(args, &volume, &view, u, w, profile);
}

/* The view's rays through the pixel centres of a width x height image, row by row. With
 * keep_grids 0 each ray's quadrature grid is freed once it is measured, and built again
 * only where a closed form reads it (core/profile_grid.h), so that an image holds its knots
 * (the grids of a 64x64 image took 800 MB). */
static void image_ray(const struct parsed_args *args, const struct volume *volume,
                      const struct volume_view *view, int width, int height, struct profile *rays,
                      int keep_grids, int i)
{
    ray_profile(args, volume, view, (i % width + 0.5) / width, (i / width + 0.5) / height,
                &rays[i]);
    rays[i].grid_on_demand = !keep_grids;
    profile_grid_drop(&rays[i]);
}

static void image_rays(const struct parsed_args *args, const struct volume *volume,
                       const struct volume_view *view, int width, int height, struct profile *rays,
                       int keep_grids)
{
    /* The first alone: a view's refusal (the same for every ray) comes from this thread,
     * and the quadrature rule every ray shares is set up once. */
    image_ray(args, volume, view, width, height, rays, keep_grids, 0);
#pragma omp parallel for schedule(dynamic, 16)
    for (int i = 1; i < width * height; i++)
        image_ray(args, volume, view, width, height, rays, keep_grids, i);
}

static struct profile *allocate_rays(int width, int height)
{
    struct profile *rays = calloc((size_t)width * (size_t)height, sizeof *rays);
    if (!rays)
        tl_runtime_error("out of memory for %dx%d rays", width, height);
    return rays;
}

int volume_request_image(const struct parsed_args *args, int width, int height,
                         struct profile **profiles, int *empty, double densest[2], double **points)
{
    struct volume volume;
    struct volume_view view;
    double u, w;
    open_view(args, &volume, &view, &u, &w);
    *profiles = allocate_rays(width, height);
    image_rays(args, &volume, &view, width, height, *profiles, 1);
    int count = 0;
    double deepest = 0.0;
    *empty = 0;
    *points = malloc((size_t)width * (size_t)height * 2 * sizeof **points);
    if (!*points)
        tl_runtime_error("out of memory for %dx%d rays", width, height);
    for (int i = 0; i < width * height; i++) {
        struct profile *p = &(*profiles)[i];
        if (!(p->depth > 0.0)) {
            profile_free(p);
            ++*empty;
            continue;
        }
        double u = (i % width + 0.5) / width, w = (i / width + 0.5) / height;
        if (p->depth > deepest) {
            deepest = p->depth;
            densest[0] = u;
            densest[1] = w;
        }
        (*points)[2 * count] = u;
        (*points)[2 * count + 1] = w;
        (*profiles)[count++] = *p;
    }
    return count;
}

float *volume_request_grid(const struct parsed_args *args, size_t *values)
{
    struct volume volume;
    struct volume_view view;
    double u, w;
    open_view(args, &volume, &view, &u, &w);
    float *grid = device_grid_build(&volume, values);
    return grid;
}

/* One cell over the whole support (a grid of 1): its majorant (scale x the largest voxel)
 * and its control of `kind`, in a ray's units (times the ray's length along the view; a
 * camera's rays have lengths of their own, so for it the world values themselves). */
static void global_constants(const struct majorant_grid *grid, const struct volume_view *view,
                             enum control_kind kind, double scale, double *majorant,
                             double *control)
{
    double length = view->camera ? 1.0 : view->hi[view->axis] - view->lo[view->axis];
    *majorant = scale * grid->max[0] * length;
    *control = cell_control(kind, grid->max[0], grid->min[0], grid->mean[0]) * length;
}

void volume_request_ray_point(const struct parsed_args *args, double point[2])
{
    point[0] = point[1] = 0.5;
    if (args->value[OPT_RAY])
        parse_ray(args->value[OPT_RAY], &point[0], &point[1]);
}

struct opened_volume {
    struct volume volume;
    struct volume_view view;
};

struct opened_volume *volume_request_open(const struct parsed_args *args)
{
    struct opened_volume *v = malloc(sizeof *v);
    if (!v)
        tl_runtime_error("out of memory for a volume");
    double u, w;
    open_view(args, &v->volume, &v->view, &u, &w);
    return v;
}

void volume_request_close(struct opened_volume *v)
{
    free(v);
}

int volume_request_finest_grid(const struct opened_volume *v)
{
    return majorant_grid_finest(&v->volume);
}

void volume_request_global(const struct opened_volume *v, enum control_kind kind, double scale,
                           double *majorant, double *control)
{
    struct majorant_grid grid;
    majorant_grid_build(&grid, &v->volume, 1);
    global_constants(&grid, &v->view, kind, scale, majorant, control);
    majorant_grid_free(&grid);
}

void volume_request_grid_rays(const struct opened_volume *v, int cells, const struct profile *plain,
                              const double *points, int count, struct grid_rays *out)
{
    struct majorant_grid grid;
    majorant_grid_build(&grid, &v->volume, cells);
    const struct volume_view *view = &v->view;
    *out = (struct grid_rays){count, cells, NULL, NULL, NULL};
    out->rays = allocate_rays(count, 1);
    out->cells_of = calloc((size_t)count, sizeof *out->cells_of);
    out->lengths = malloc((size_t)count * sizeof *out->lengths);
    if (!out->cells_of || !out->lengths)
        tl_runtime_error("out of memory for %d rays' segments", count);
    for (int i = 0; i < count; i++)
        segment_ray(&v->volume, view, &grid, &plain[i], points[2 * i], points[2 * i + 1],
                    &out->rays[i], &out->cells_of[i], &out->lengths[i]);
    majorant_grid_free(&grid);
}

void grid_rays_set(struct grid_rays *g, enum control_kind kind, double scale)
{
    for (int i = 0; i < g->count; i++)
        set_segment_constants(&g->rays[i], g->cells_of[i], g->lengths[i], kind, scale);
}

void grid_rays_free(struct grid_rays *g)
{
    for (int i = 0; i < g->count; i++) {
        profile_free(&g->rays[i]);
        free(g->cells_of[i]);
    }
    free(g->rays);
    free(g->cells_of);
    free(g->lengths);
    memset(g, 0, sizeof *g);
}

int parse_majorant_grid(const char *text)
{
    return (int)parse_count("--majorant-grid", text, 1, 1 << 16);
}

double parse_majorant_scale(const char *text)
{
    double scale = parse_real("--majorant-scale", text);
    if (!(scale > 0.0 && scale <= 1e6))
        tl_usage_error("--majorant-scale %s must lie in (0, 1e6]: the majorant is S times the "
                       "grid's bound",
                       text_quoted(text));
    return scale;
}

/* --majorant-grid N, --majorant-scale S and --control KIND (default mean: the seed's best
 * constant control) of an image run; returns the control's kind. */
static enum control_kind parse_majorant_options(const struct parsed_args *args,
                                                struct image_medium *m)
{
    const char *cells = args->value[OPT_MAJORANT_GRID], *scale = args->value[OPT_MAJORANT_SCALE];
    m->majorant_cells = cells ? parse_majorant_grid(cells) : 1;
    m->majorant_scale = scale ? parse_majorant_scale(scale) : 1.0;
    enum control_kind kind =
        args->value[OPT_CONTROL] ? parse_control_kind(args->value[OPT_CONTROL]) : CONTROL_MEAN;
    snprintf(m->control_kind, sizeof m->control_kind, "%s", control_kind_name(kind));
    return kind;
}

void volume_request_image_medium(const struct parsed_args *args, int width, int height,
                                 int takes_control, struct image_medium *m)
{
    memset(m, 0, sizeof *m);
    enum control_kind kind = parse_majorant_options(args, m);
    if (!takes_control)
        kind = CONTROL_NONE;
    struct volume volume;
    struct volume_view view;
    double u, w;
    open_view(args, &volume, &view, &u, &w);
    m->count = width * height;
    m->rays = allocate_rays(width, height);
    struct majorant_grid grid;
    majorant_grid_build(&grid, &volume, m->majorant_cells);
    image_rays(args, &volume, &view, width, height, m->rays, 0);
    /* A camera's rays differ in length, so even one cell gives each its own majorant: as
     * a segment, in its own units. */
    m->segmented = run_image_segmented(m->majorant_cells, volume_request_view(args));
    if (m->segmented) {
#pragma omp parallel for schedule(dynamic, 16)
        for (int i = 0; i < m->count; i++) {
            struct profile plain = m->rays[i];
            double *cells, length, u = (i % width + 0.5) / width, w = (i / width + 0.5) / height;
            segment_ray(&volume, &view, &grid, &plain, u, w, &m->rays[i], &cells, &length);
            set_segment_constants(&m->rays[i], cells, length, kind, m->majorant_scale);
            m->rays[i].grid_on_demand = 1; /* measured, as in image_rays */
            profile_grid_drop(&m->rays[i]);
            free(cells);
            profile_free(&plain);
        }
        majorant_grid_free(&grid);
        majorant_grid_build(&grid, &volume, 1);
    }
    /* The run's constants are those of one cell over the whole support: its bound is the
     * largest voxel, and its controls the volume's own (volume/majorant_grid.h); every ray
     * crosses it whole, so in the rays' units each is the world value times the ray's
     * length. With finer grids each ray has its segments, and these give its mubar and mu_c
     * (their optical depths, core/run.c); the constants then only describe the volume. */
    global_constants(&grid, &view, kind, m->majorant_scale, &m->majorant, &m->control);
    majorant_grid_free(&grid);
    m->densest = -1;
    for (int i = 0; i < m->count; i++) {
        const struct profile *p = &m->rays[i];
        m->empty += !(p->mu_max > 0.0);
        if (p->depth > 0.0 && (m->densest < 0 || p->depth > m->rays[m->densest].depth))
            m->densest = i;
    }
}

void image_medium_free(struct image_medium *m)
{
    for (int i = 0; i < m->count; i++)
        profile_free(&m->rays[i]);
    free(m->rays);
    memset(m, 0, sizeof *m);
}
