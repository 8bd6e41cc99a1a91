/* The run a partial result belongs to: rebuilt from its header, and compared with a run. */
#include "io/partial.h"

#include "core/fail.h"
#include "core/segments.h"
#include "core/text.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *text_of(const struct partial *p, const char *key)
{
    const struct json_member *m = json_get(&p->header, key);
    return m && m->kind == JSON_STRING ? m->string : "";
}

static double number_of(const struct partial *p, const char *key)
{
    const struct json_member *m = json_get(&p->header, key);
    return m && (m->kind == JSON_NUMBER || m->kind == JSON_BOOLEAN) ? m->number : NAN;
}

static const struct json_member *array_of(const struct partial *p, const char *key)
{
    const struct json_member *m = json_get(&p->header, key);
    return m && m->kind == JSON_ARRAY ? m : NULL;
}

static const char *provenance_version(const struct partial *p)
{
    return text_of(p, "made_by");
}

static int is_whole(double v, double lo, double hi)
{
    return v >= lo && v <= hi && v == floor(v);
}

/* The header's plane, tile and samples, checked as the command line checks its options, so
 * that nothing downstream (closed forms, Poisson tables, loops over the plane) sees a value
 * no render could have written. */
static void check_run(const struct partial *p, const char *name, const struct run_definition *run)
{
    const struct estimator *e = run->estimator;
    const struct plane *pl = &run->plane;
    const double max_side = 16384.0, samples_max = 281474976710656.0;
    if (!is_whole(number_of(p, "width"), 1, max_side) ||
        !is_whole(number_of(p, "height"), 1, max_side) ||
        pl->has_y != (p->image || e->y_param >= 0) || (!pl->has_y && pl->height != 1))
        tl_usage_error("partial result %s: its plane size is not one %s can have", name, e->name);
    /* An image's axes are the view's u, 0 to 1, and v, 1 down to 0 (cli/run_request.c). */
    if (p->image && !(pl->x.lo == 0.0 && pl->x.hi == 1.0 && pl->y.lo == 1.0 && pl->y.hi == 0.0))
        tl_usage_error("partial result %s: its axes are not an image's u 0:1 and v 1:0 (damaged "
                       "or crafted); render the part again",
                       name);
    for (int axis = 0; !p->image && axis < 1 + pl->has_y; axis++) {
        const struct estimator_param *param = &e->params[axis ? e->y_param : e->x_param];
        const struct axis_range *a = axis ? &pl->y : &pl->x;
        int pixels = axis ? pl->height : pl->width, integer = axis ? pl->y_integer : pl->x_integer;
        double first = axis ? plane_y(pl, 0) : plane_x(pl, 0);
        double last = axis ? plane_y(pl, pixels - 1) : plane_x(pl, pixels - 1);
        if (!(isfinite(a->lo) && isfinite(a->hi) && a->lo < a->hi) ||
            (integer &&
             (a->lo != floor(a->lo) || a->hi != floor(a->hi) || pixels > a->hi - a->lo + 1.0)) ||
            !estimator_param_admits(param, first) || !estimator_param_admits(param, last))
            tl_usage_error("partial result %s: its %s axis is not one %s can run (damaged or "
                           "crafted); render the part again",
                           name, param->name, e->name);
    }
    const struct json_member *params = array_of(p, "params");
    if (!params || params->count != e->param_count)
        tl_usage_error("partial result %s: it has %d parameter values, %s takes %d", name,
                       params ? params->count : 0, e->name, e->param_count);
    for (int i = 0; i < e->param_count; i++)
        if ((p->image || (i != e->x_param && i != e->y_param)) &&
            !estimator_param_admits(&e->params[i], run->fixed[i]))
            tl_usage_error("partial result %s: its %s is not a value %s can run", name,
                           e->params[i].name, e->name);
    const struct json_member *tile = array_of(p, "tile");
    for (int i = 0; i < 4; i++)
        if (!tile || tile->count != 4 || !is_whole(tile->numbers[i], 0, max_side))
            tl_usage_error("partial result %s: its tile is missing or not pixel indices", name);
    const struct tile *t = &run->tile;
    if (!(t->x0 < t->x1 && t->x1 <= pl->width && t->y0 < t->y1 && t->y1 <= pl->height) ||
        tile_size(t) != p->count)
        tl_usage_error("partial result %s: its tile %d:%d,%d:%d is empty, leaves the %dx%d plane "
                       "or does not hold its %d configurations",
                       name, t->x0, t->x1, t->y0, t->y1, pl->width, pl->height, p->count);
    if (!is_whole(number_of(p, "samples"), 2, samples_max) || run->sample_end > run->samples ||
        run->sample_begin % TL_CHUNK_SAMPLES != 0 ||
        (run->sample_end % TL_CHUNK_SAMPLES != 0 && run->sample_end != run->samples) ||
        (p->state.next_sample % TL_CHUNK_SAMPLES != 0 && p->state.next_sample != run->samples))
        tl_usage_error("partial result %s: its sample range %llu:%llu (of a run to %llu, of %s "
                       "samples) is not one a run makes",
                       name, (unsigned long long)run->sample_begin,
                       (unsigned long long)p->state.next_sample,
                       (unsigned long long)run->sample_end, text_of(p, "samples"));
}

/* The blocks a run over [begin, end) holds: the maximal aligned blocks, left to right, as
 * core/moments.h builds them whatever the split (at most 2 per bit of the chunk index). */
static void expected_shape(uint64_t begin, uint64_t end, struct block_shape *shape)
{
    memset(shape, 0, sizeof *shape);
    uint64_t chunk = begin / TL_CHUNK_SAMPLES, last = end / TL_CHUNK_SAMPLES;
    while (chunk < last && shape->count < MAX_BLOCKS) {
        int level = 0;
        while (level < 63 && chunk % (UINT64_C(2) << level) == 0 &&
               chunk + (UINT64_C(2) << level) <= last)
            level++;
        shape->level[shape->count] = level;
        shape->index[shape->count++] = chunk >> level;
        chunk += UINT64_C(1) << level;
    }
    shape->has_tail = end % TL_CHUNK_SAMPLES != 0;
    shape->tail_chunk = shape->has_tail ? last : 0;
}

/* A record of `samples` samples: its counts add up to them, its crossings' squares are
 * those of whole counts (c^2 >= c each, and their sum at least (sum c)^2 / samples), its
 * moments are those of its count (zero when empty; a finite mean, M2 and M4 not negative or
 * NaN otherwise; M3 and M4 may overflow to inf or NaN, as the merge formulas can). */
static int record_holds(const struct moments *m, uint64_t samples)
{
    if (m->count > samples || m->nonfinite > samples || m->truncated > samples ||
        m->count + m->nonfinite + m->truncated != samples)
        return 0;
    double c = (double)m->crossings;
    if (m->crossings_squared < m->crossings ||
        (double)m->crossings_squared * (double)samples < c * c * (1.0 - 1e-12))
        return 0;
    if (m->count == 0)
        return m->mean == 0.0 && m->m2 == 0.0 && m->m3 == 0.0 && m->m4 == 0.0;
    return isfinite(m->mean) && m->m2 >= 0.0 && !(m->m4 < 0.0);
}

/* Every configuration's index, flags and records against the header: the configurations of
 * the tile once each, in order, and records that hold the samples their blocks say. */
static void check_records(const struct partial *p, const char *name,
                          const struct run_definition *run)
{
    const struct run_state *s = &p->state;
    if (json_get(&p->header, "meta.sample_gaps"))
        tl_usage_error("partial result %s: it is a merge with sample gaps (%s): its statistics "
                       "are not a run's, so it cannot be merged or resumed exactly",
                       name, text_of(p, "meta.sample_gaps"));
    struct block_shape shape;
    expected_shape(s->sample_begin, s->next_sample, &shape);
    int same = shape.count == s->shape.count && shape.has_tail == s->shape.has_tail &&
               (!shape.has_tail || shape.tail_chunk == s->shape.tail_chunk);
    for (int b = 0; same && b < shape.count; b++)
        same = shape.level[b] == s->shape.level[b] && shape.index[b] == s->shape.index[b];
    if (!same)
        tl_usage_error("partial result %s: its block layout is not the one of samples %llu:%llu "
                       "(damaged or crafted); render the part again",
                       name, (unsigned long long)s->sample_begin,
                       (unsigned long long)s->next_sample);
    const struct tile *t = &run->tile;
    int tile_width = t->x1 - t->x0;
    for (int i = 0; i < p->count; i++) {
        uint32_t index =
            (uint32_t)((t->y0 + i / tile_width) * run->plane.width + t->x0 + i % tile_width);
        if (p->index[i] != index || p->flags[i] > 1)
            tl_usage_error("partial result %s: configuration %d has plane index %u (flags %u), "
                           "not %u, the tile's configurations row by row; render the part again",
                           name, i, p->index[i], p->flags[i], index);
        const char *fault = NULL;
        for (int b = 0; !fault && b < shape.count; b++)
            if (!record_holds(&s->blocks[(size_t)i * (size_t)s->capacity + (size_t)b],
                              (UINT64_C(1) << shape.level[b]) * TL_CHUNK_SAMPLES))
                fault = "a block";
        if (!fault && shape.has_tail &&
            !record_holds(&s->tail[i], s->next_sample - shape.tail_chunk * TL_CHUNK_SAMPLES))
            fault = "its tail";
        for (int k = 0; !fault && k < s->snapshots_taken; k++)
            if (!record_holds(&s->snapshots[(size_t)k * (size_t)p->count + (size_t)i],
                              s->snapshot_at[k] - s->sample_begin))
                fault = "a snapshot";
        if (fault)
            tl_usage_error(
                "partial result %s: %s of configuration %d has counts that do not add "
                "up to its samples or impossible moments or crossings (damaged or crafted)",
                name, fault, i);
    }
}

static void check_snapshots(const struct partial *p, const char *name)
{
    const struct run_state *s = &p->state;
    for (int k = 0; k < p->snapshot_plan_count; k++)
        if (!(p->snapshot_plan[k] > s->sample_begin && p->snapshot_plan[k] <= p->sample_target &&
              p->snapshot_plan[k] % TL_CHUNK_SAMPLES == 0 &&
              (k == 0 || p->snapshot_plan[k] > p->snapshot_plan[k - 1])))
            tl_usage_error("partial result %s: its snapshot_plan is not increasing multiples of "
                           "%u within its run's samples",
                           name, TL_CHUNK_SAMPLES);
    for (int k = 0; k < s->snapshots_taken; k++)
        if (!(s->snapshot_at[k] > s->sample_begin && s->snapshot_at[k] <= s->next_sample &&
              (k == 0 || s->snapshot_at[k] > s->snapshot_at[k - 1])))
            tl_usage_error("partial result %s: its snapshots are not increasing sample counts "
                           "within %llu:%llu",
                           name, (unsigned long long)s->sample_begin,
                           (unsigned long long)s->next_sample);
}

/* ---- an image run's medium ---- */

/* The header's image fields, each as the command line would have taken it. */
static void image_source_of(const struct partial *p, const char *name, struct run_definition *run)
{
    struct image_source *m = &run->image;
    const struct estimator *e = run->estimator;
    snprintf(m->volume, sizeof m->volume, "%s", text_of(p, "volume"));
    snprintf(m->view, sizeof m->view, "%s", text_of(p, "view"));
    if (!m->volume[0] || !m->view[0] || strlen(text_of(p, "view")) >= sizeof m->view ||
        !text_is_clean_utf8(m->volume) || !text_is_clean_utf8(m->view))
        tl_usage_error("partial result %s: its volume or view is missing or not a name", name);
    int camera = strcmp(m->view, "camera") == 0;
    const char *spec = text_of(p, "camera");
    if (camera != (spec[0] != '\0') || strlen(spec) >= sizeof m->camera ||
        !text_is_clean_utf8(spec))
        tl_usage_error("partial result %s: its camera is missing, out of place or not text", name);
    snprintf(m->camera, sizeof m->camera, "%s", spec);
    m->density_scale = number_of(p, "density_scale");
    if (!(isfinite(m->density_scale) && m->density_scale > 0.0))
        tl_usage_error("partial result %s: its density_scale is missing or not above 0", name);
    double grid = number_of(p, "majorant_grid");
    m->majorant_scale = number_of(p, "majorant_scale");
    if (!is_whole(grid, 1, 1 << 16) || !(m->majorant_scale > 0.0 && m->majorant_scale <= 1e6))
        tl_usage_error("partial result %s: its majorant_grid or majorant_scale is missing or out "
                       "of range",
                       name);
    m->majorant_grid = (int)grid;
    if (run_image_segmented(m->majorant_grid, m->view) &&
        (!e->segments || (!e->unbiased && m->majorant_scale < 1.0)))
        tl_usage_error("partial result %s: %s cannot run on majorant grid %d at majorant scale %s "
                       "(damaged or crafted)",
                       name, e->name, m->majorant_grid, text_number(m->majorant_scale));
    int control = -1;
    for (int k = 0; k < CONTROL_KINDS; k++)
        if (strcmp(text_of(p, "control"), CONTROL_NAMES[k]) == 0)
            control = k;
    int takes_control = estimator_param_index(e, "mu_c") >= 0;
    if (control < 0 || (!takes_control && control != 0))
        tl_usage_error("partial result %s: its control '%s' is not one %s takes", name,
                       text_quoted(text_of(p, "control")), e->name);
    snprintf(m->control, sizeof m->control, "%s", CONTROL_NAMES[control]);
    const char *filter = text_of(p, "filter"); /* absent: trilinear */
    if (filter[0] && strcmp(filter, "nearest") != 0)
        tl_usage_error("partial result %s: its filter '%s' is not nearest (or absent, for "
                       "trilinear)",
                       name, text_quoted(filter));
    snprintf(m->filter, sizeof m->filter, "%s", filter[0] ? filter : "trilinear");
    double empty = number_of(p, "empty_rays");
    if (!is_whole(empty, 0, (double)plane_size(&run->plane)))
        tl_usage_error("partial result %s: its empty_rays is missing or more than its %dx%d rays",
                       name, run->plane.width, run->plane.height);
    m->empty_rays = (int)empty;
    const char *digest = text_of(p, "rays_digest");
    char *end;
    m->digest = strtoull(digest, &end, 16);
    if (strlen(digest) != 16 || *end != '\0' || strspn(digest, "0123456789abcdef") != 16)
        tl_usage_error("partial result %s: its rays_digest is missing or not 16 hex digits", name);
    run_image_choice(run);
}

/* Whether v (n of them) increases from 0 to 1: a ray's segments' bounds. */
static int increasing_span(const double *v, int n)
{
    for (int i = 1; i < n; i++)
        if (!(v[i] > v[i - 1]))
            return 0;
    return v[0] == 0.0 && v[n - 1] == 1.0;
}

/* Whether every one of v is finite and not negative: mu at knots, majorants, controls. */
static int finite_not_negative(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!(isfinite(v[i]) && v[i] >= 0.0))
            return 0;
    return 1;
}

/* Whether every boundary is a knot (both increasing), as profile_set_segments needs: for a
 * cubic table (stride 3) the end of a piece. */
static int boundaries_are_knots(const double *b, int segments, const double *z, int knots,
                                int stride)
{
    int k = 0;
    for (int i = 0; i <= segments; i++) {
        while (k < knots && z[k] < b[i])
            k += stride;
        if (k >= knots || z[k] != b[i])
            return 0;
    }
    return 1;
}

/* Whether z (n of them) are a cubic table's: 3m + 1 of them, strictly increasing. */
static int cubic_knots(const double *z, int n)
{
    if (n < 4 || (n - 1) % 3 != 0)
        return 0;
    for (int i = 1; i < n; i++)
        if (!(z[i] > z[i - 1]))
            return 0;
    return 1;
}

/* Configuration i's ray from the rays section at *at (advanced past it), checked. */
static void read_ray(const struct partial *p, const char *name, const struct run_definition *run,
                     int i, uint64_t *at, struct profile *ray)
{
    int knots = (int)p->ray_knots[i], segments = (int)p->ray_segments[i];
    const double *z = p->ray_values + *at, *g = z + knots, *b = g + knots; /* b: past g */
    const double *rate = segments > 0 ? b + segments + 1 : b;
    const double *control = rate + segments;
    *at += 2 * (uint64_t)knots + (segments > 0 ? 3 * (uint64_t)segments + 1 : 0);
    int ix = (int)p->index[i] % run->plane.width, iy = (int)p->index[i] / run->plane.width;
    /* An image's rays are of its profile's kind (its densest ray's). */
    int cubic = run->profile.kind == TL_PROFILE_CUBIC;
    const char *fault = NULL;
    if (!profile_knots_in_order(z, knots) || !finite_not_negative(g, knots))
        fault = "knots do not run in order from z 0 to 1 or have a negative or non-finite mu";
    else if (cubic && !cubic_knots(z, knots))
        fault = "knots are no cubic pieces' control points (3m + 1 of them, z increasing)";
    else if ((segments > 0) != run_image_segmented(run->image.majorant_grid, run->image.view) ||
             (run->image.majorant_grid == 1 && segments > 1)) /* a camera's ray: one cell */
        fault = "segments do not match its majorant_grid";
    else if (segments > 0 && (!increasing_span(b, segments + 1) ||
                              !boundaries_are_knots(b, segments, z, knots, cubic ? 3 : 1)))
        fault =
            "segment boundaries do not increase from 0 to 1 through its knots (its pieces' ends)";
    else if (segments > 0 &&
             (!finite_not_negative(rate, segments) || !finite_not_negative(control, segments)))
        fault = "segments have a negative or non-finite majorant or control";
    if (!fault) {
        char ray_name[400], looking[160];
        run_looking(looking, sizeof looking, run->image.view, run->image.camera);
        run_ray_name(ray_name, sizeof ray_name, run->image.volume, looking,
                     (ix + 0.5) / run->plane.width, (iy + 0.5) / run->plane.height,
                     run->image.density_scale, run->image.filter);
        profile_from_table(ray, cubic ? TL_PROFILE_CUBIC : TL_PROFILE_TABLE, ray_name, z, g, knots);
        if (segments > 0)
            profile_set_segments(ray, segments, b, rate, control);
        /* On a grid the segments' majorants are the only ones: a biased estimator needs them
         * to bound mu, as --majorant-scale 1 or more makes them. */
        if (segments > 0 && !run->estimator->unbiased && !segments_bound(ray))
            fault = "segments have majorants below mu, which no majorant grid makes";
        ray->grid_on_demand = 1; /* measured; built again where a closed form reads it */
        profile_grid_drop(ray);
    }
    if (fault)
        tl_usage_error("partial result %s: the ray of pixel (%d, %d): its %s (damaged or "
                       "crafted); render the part again",
                       name, ix, iy, fault);
}

/* An image run's source and the rays of its tile, in a plane's array; where the tile is
 * the whole image, the medium it records is checked against them. */
static void image_definition(const struct partial *p, const char *name, struct run_definition *run)
{
    image_source_of(p, name, run);
    run->rays = calloc((size_t)plane_size(&run->plane), sizeof *run->rays);
    if (!run->rays)
        tl_runtime_error("out of memory for %dx%d rays", run->plane.width, run->plane.height);
    uint64_t at = 0;
    int empty = 0;
    for (int i = 0; i < p->count; i++) {
        struct profile *ray = &run->rays[p->index[i]];
        read_ray(p, name, run, i, &at, ray);
        empty += !(ray->mu_max > 0.0);
    }
    /* Whether the records count crossings follows from the rays, checked above. */
    int segmented = run_image_segmented(run->image.majorant_grid, run->image.view);
    if (segmented && !p->crossings)
        tl_usage_error("partial result %s: its rays have majorant segments, but its records lack "
                       "their crossings (an earlier tracklab's 64-byte records): render the part "
                       "again",
                       name);
    if (!segmented && p->crossings)
        tl_usage_error("partial result %s: its records hold crossings, but its rays have no "
                       "majorant segments (damaged or crafted)",
                       name);
    if (empty > run->image.empty_rays)
        tl_usage_error("partial result %s: %d of its rays are empty, more than its empty_rays %d "
                       "of the whole image (damaged or crafted)",
                       name, empty, run->image.empty_rays);
    char what[1100];
    snprintf(what, sizeof what, "partial result %s", name);
    if (p->count == plane_size(&run->plane))
        partial_check_image(run, what);
}

void partial_check_image(const struct run_definition *run, const char *what)
{
    int count = plane_size(&run->plane), empty = 0, densest = -1;
    for (int i = 0; i < count; i++) {
        const struct profile *ray = &run->rays[i];
        empty += !(ray->mu_max > 0.0);
        if (ray->depth > 0.0 && (densest < 0 || ray->depth > run->rays[densest].depth))
            densest = i;
    }
    uint64_t digest = run_image_digest(run->rays, count);
    if (digest != run->image.digest || empty != run->image.empty_rays || densest < 0 ||
        run->rays[densest].hash != run->profile.hash)
        tl_usage_error("%s: the rays make another medium than the header records (digest "
                       "%016llx, not %016llx; %d empty rays, not %d; or another densest ray than "
                       "its profile): damaged or crafted; render it again",
                       what, (unsigned long long)digest, (unsigned long long)run->image.digest,
                       empty, run->image.empty_rays);
}

void partial_take_rays(struct run_definition *run, struct run_definition *part, const char *path)
{
    const struct tile *t = &part->tile;
    for (int iy = t->y0; iy < t->y1; iy++)
        for (int ix = t->x0; ix < t->x1; ix++) {
            struct profile *ours = &run->rays[iy * run->plane.width + ix];
            struct profile *theirs = &part->rays[iy * run->plane.width + ix];
            if (ours->knot_count == 0) {
                *ours = *theirs;
                memset(theirs, 0, sizeof *theirs);
            } else if (run_ray_digest(ours) != run_ray_digest(theirs)) {
                tl_usage_error("merge: %s holds another ray at pixel (%d, %d) than another part "
                               "of its tile: another medium; render it again",
                               text_quoted(path), ix, iy);
            }
        }
}

void partial_run_definition(const struct partial *p, const char *path, struct run_definition *run)
{
    memset(run, 0, sizeof *run);
    char quoted[1024]; /* text_quoted's buffers rotate: an image's rays use them too */
    snprintf(quoted, sizeof quoted, "%s", text_quoted(path));
    const char *name = quoted;
    if (strcmp(provenance_version(p), TRACKLAB_VERSION) != 0)
        tl_usage_error("partial result %s was made by tracklab %s, this is %s: use that version "
                       "with it, or render the part again",
                       name, text_quoted(provenance_version(p)), TRACKLAB_VERSION);
    run->estimator = estimator_find(text_of(p, "estimator"));
    if (!run->estimator || !is_whole(number_of(p, "estimator_id"), 0, UINT32_MAX) ||
        estimator_id(run->estimator) != (unsigned)number_of(p, "estimator_id"))
        tl_usage_error("partial result %s: estimator '%s' is not one of this tracklab's (%s)", name,
                       text_quoted(text_of(p, "estimator")), estimator_names());
    const struct estimator *e = run->estimator;
    run->sampling = TL_SAMPLING_OWN + 1;
    for (unsigned s = 0; s <= TL_SAMPLING_OWN; s++)
        if (e->samplings & 1u << s &&
            strcmp(estimator_sampling_name(e, s), text_of(p, "sampling")) == 0)
            run->sampling = s;
    if (run->sampling > TL_SAMPLING_OWN)
        tl_usage_error("partial result %s: sampling '%s' is not one of %s's", name,
                       text_quoted(text_of(p, "sampling")), e->name);
    const char *lookup = text_of(p, "lookup"); /* absent: table lookups */
    if (lookup[0] && strcmp(lookup, "grid") != 0)
        tl_usage_error("partial result %s: its lookup '%s' is not grid (or absent, for table)",
                       name, text_quoted(lookup));
    run->grid_lookup = lookup[0] != '\0';
    if (!is_whole(number_of(p, "seed"), 0, UINT32_MAX) ||
        !is_whole(number_of(p, "stream"), 0, UINT32_MAX))
        tl_usage_error("partial result %s: its seed or random stream is not a 32-bit count", name);
    run->seed = (uint32_t)number_of(p, "seed");
    run->stream = (uint32_t)number_of(p, "stream");
    double scale = number_of(p, "profile_scale"), t = number_of(p, "target_transmittance");
    if (!(isfinite(scale) && scale > 0.0) || !(t >= 0.0 && t < 1.0))
        tl_usage_error("partial result %s: its profile scale or transmittance is out of range",
                       name);
    const char *kind = text_of(p, "profile_kind");
    if (strcmp(kind, "table") == 0 || strcmp(kind, "cubic") == 0)
        profile_from_table(&run->profile, kind[0] == 'c' ? TL_PROFILE_CUBIC : TL_PROFILE_TABLE,
                           text_of(p, "profile"), p->knot_z, p->knot_g, p->knot_count);
    else
        profile_load(&run->profile, text_of(p, "profile"));
    profile_set_scale(&run->profile, scale);
    char hash[32]; /* of the knots read, or of the built-in's name */
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)run->profile.hash);
    if (strcmp(text_of(p, "profile_hash"), hash) != 0)
        tl_usage_error("partial result %s: its profile_hash %s is not its profile's %s (damaged or "
                       "crafted); render the part again",
                       name, text_quoted(text_of(p, "profile_hash")), hash);
    run->target_transmittance = t;
    const struct json_member *params = array_of(p, "params");
    for (int i = 0; params && i < params->count && i < ESTIMATOR_MAX_PARAMS; i++)
        run->fixed[i] = params->numbers[i];
    struct plane *pl = &run->plane;
    pl->width = is_whole(number_of(p, "width"), 1, 16384) ? (int)number_of(p, "width") : 0;
    pl->height = is_whole(number_of(p, "height"), 1, 16384) ? (int)number_of(p, "height") : 0;
    pl->x = (struct axis_range){number_of(p, "x_lo"), number_of(p, "x_hi")};
    pl->y = (struct axis_range){number_of(p, "y_lo"), number_of(p, "y_hi")};
    pl->has_y = number_of(p, "has_y") != 0.0;
    pl->x_integer = !p->image && e->params[e->x_param].integer;
    pl->y_integer = !p->image && e->y_param >= 0 && e->params[e->y_param].integer;
    const struct json_member *tile = array_of(p, "tile");
    if (tile && tile->count == 4)
        run->tile = (struct tile){(int)fmin(fmax(tile->numbers[0], -1), 16385),
                                  (int)fmin(fmax(tile->numbers[1], -1), 16385),
                                  (int)fmin(fmax(tile->numbers[2], -1), 16385),
                                  (int)fmin(fmax(tile->numbers[3], -1), 16385)};
    const char *precision = text_of(p, "precision");
    int policy = -1;
    for (int i = PRECISION_AUTO; i <= PRECISION_DOUBLE; i++)
        if (strcmp(precision_policy_name((enum precision_policy)i), precision) == 0)
            policy = i;
    if (policy < 0)
        tl_usage_error("partial result %s: precision policy '%s' is not one of this tracklab's",
                       name, text_quoted(precision));
    run->precision = (enum precision_policy)policy;
    double samples = number_of(p, "samples");
    run->samples = is_whole(samples, 2, 281474976710656.0) ? (uint64_t)samples : 0;
    run->sample_begin = p->state.sample_begin;
    run->sample_end = p->sample_target;
    run->max_lookups = UINT64_MAX;
    check_run(p, name, run);
    check_snapshots(p, name);
    check_records(p, name, run);
    if (p->image)
        image_definition(p, name, run);
}

void partial_run_free(struct run_definition *run)
{
    profile_free(&run->profile);
    for (int i = 0; run->rays && i < plane_size(&run->plane); i++)
        profile_free(&run->rays[i]);
    free(run->rays);
    run->rays = NULL;
}

static char mismatch[512];

static const char *differs(const char *what, const char *theirs, const char *ours)
{
    snprintf(mismatch, sizeof mismatch, "another %s (%s, not %s)", what, theirs, ours);
    return mismatch;
}

static const char *differs_number(const char *what, double theirs, double ours)
{
    char a[32], b[32];
    format_shortest(a, theirs);
    format_shortest(b, ours);
    return differs(what, a, b);
}

/* An image run's medium, field by field (the volume's name is not compared: a path may
 * differ between the machines that rendered the parts; the rays' digest tells volumes apart). */
static const char *image_mismatch(const struct partial *p, const struct run_definition *run)
{
    const struct image_source *m = &run->image;
    if (!p->image || !run->rays)
        return differs("medium", p->image ? "an image" : "a plane",
                       run->rays ? "an image" : "a plane");
    if (strcmp(text_of(p, "view"), m->view) != 0)
        return differs("view", text_of(p, "view"), m->view);
    if (strcmp(text_of(p, "camera"), m->camera) != 0)
        return differs("camera", text_of(p, "camera"), m->camera);
    if (number_of(p, "width") != run->plane.width || number_of(p, "height") != run->plane.height) {
        char theirs[64], ours[64];
        snprintf(theirs, sizeof theirs, "%.0fx%.0f", number_of(p, "width"), number_of(p, "height"));
        snprintf(ours, sizeof ours, "%dx%d", run->plane.width, run->plane.height);
        return differs("image size", theirs, ours);
    }
    if (number_of(p, "density_scale") != m->density_scale)
        return differs_number("density scale", number_of(p, "density_scale"), m->density_scale);
    if (number_of(p, "majorant_grid") != m->majorant_grid)
        return differs_number("majorant grid", number_of(p, "majorant_grid"), m->majorant_grid);
    if (number_of(p, "majorant_scale") != m->majorant_scale)
        return differs_number("majorant scale", number_of(p, "majorant_scale"), m->majorant_scale);
    if (strcmp(text_of(p, "control"), m->control) != 0)
        return differs("control", text_of(p, "control"), m->control);
    const char *filter = text_of(p, "filter")[0] ? text_of(p, "filter") : "trilinear";
    if (strcmp(filter, m->filter) != 0)
        return differs("filter", filter, m->filter);
    char digest[32];
    snprintf(digest, sizeof digest, "%016llx", (unsigned long long)m->digest);
    if (strcmp(text_of(p, "rays_digest"), digest) != 0)
        return differs("medium: the rays' digest", text_of(p, "rays_digest"), digest);
    return NULL;
}

const char *partial_mismatch(const struct partial *p, const struct run_definition *run)
{
    const struct estimator *e = run->estimator;
    if (strcmp(provenance_version(p), TRACKLAB_VERSION) != 0)
        return differs("tracklab version", provenance_version(p), TRACKLAB_VERSION);
    /* An image's medium first: another one has another profile (its densest ray) too. */
    const char *image = p->image || run->rays ? image_mismatch(p, run) : NULL;
    if (image)
        return image;
    if (strcmp(text_of(p, "estimator"), e->name) != 0)
        return differs("estimator", text_of(p, "estimator"), e->name);
    if (strcmp(text_of(p, "sampling"), estimator_sampling_name(e, run->sampling)) != 0)
        return differs("sampling", text_of(p, "sampling"),
                       estimator_sampling_name(e, run->sampling));
    const char *lookup = text_of(p, "lookup")[0] ? text_of(p, "lookup") : "table";
    if (strcmp(lookup, run->grid_lookup ? "grid" : "table") != 0)
        return differs("lookup", lookup, run->grid_lookup ? "grid" : "table");
    if (number_of(p, "seed") != run->seed)
        return differs_number("seed", number_of(p, "seed"), run->seed);
    if (number_of(p, "stream") != run->stream)
        return differs_number("random stream", number_of(p, "stream"), run->stream);
    char hash[32];
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)run->profile.hash);
    if (strcmp(text_of(p, "profile_hash"), hash) != 0)
        return differs("profile", text_of(p, "profile"), run->profile.name);
    if (number_of(p, "profile_scale") != run->profile.scale)
        return differs_number("profile scale (transmittance)", number_of(p, "profile_scale"),
                              run->profile.scale);
    const struct plane *pl = &run->plane;
    if (number_of(p, "width") != pl->width)
        return differs_number("plane width", number_of(p, "width"), pl->width);
    if (number_of(p, "height") != pl->height)
        return differs_number("plane height", number_of(p, "height"), pl->height);
    if (number_of(p, "x_lo") != pl->x.lo || number_of(p, "x_hi") != pl->x.hi)
        return differs_number("x axis start", number_of(p, "x_lo"), pl->x.lo);
    if (pl->has_y && (number_of(p, "y_lo") != pl->y.lo || number_of(p, "y_hi") != pl->y.hi))
        return differs_number("y axis start", number_of(p, "y_lo"), pl->y.lo);
    const struct json_member *params = array_of(p, "params");
    for (int i = 0; i < e->param_count; i++)
        if (!params || params->count != e->param_count || params->numbers[i] != run->fixed[i])
            return differs("value of a parameter off the axes", e->params[i].name, "this run's");
    if (strcmp(text_of(p, "precision"), precision_policy_name(run->precision)) != 0)
        return differs("precision policy", text_of(p, "precision"),
                       precision_policy_name(run->precision));
    return NULL;
}
