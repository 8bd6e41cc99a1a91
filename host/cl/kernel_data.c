#include "cl/kernel_data.h"

#include "core/fail.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define FILL_RECORD(record, c, real, first, knots)                                                 \
    do {                                                                                           \
        (record)->index = (tl_u32)(c)->index;                                                      \
        (record)->profile_first = (first);                                                         \
        (record)->knot_count = (knots);                                                            \
        (record)->segment_count = (tl_u32)(c)->context.profile->segment_count;                     \
        (record)->poisson_first = (c)->poisson_first;                                              \
        (record)->poisson_pieces = (c)->poisson_pieces;                                            \
        (record)->max_points = (tl_u32)(c)->points_quantile;                                       \
        for (int p = 0; p < TL_MAX_PARAMS; p++)                                                    \
            (record)->param[p] = (real)(c)->kernel_params[p];                                      \
        (record)->shift = (real)(c)->shift;                                                        \
    } while (0)

/* Appends a profile's kernel values to the class's buffer; returns where they start. */
static tl_u32 append_profile(struct config_class *c, const struct profile *p, int grid_lookup,
                             size_t *capacity, tl_u32 *knots)
{
    int values, count;
    void *data = profile_kernel_data(p, c->use_double, grid_lookup, &values, &count);
    size_t size = c->use_double ? sizeof(double) : sizeof(float);
    if ((size_t)c->profile_values + (size_t)values > UINT32_MAX)
        tl_usage_error("the rays' profiles need more than 2^32 values: use a smaller --size");
    if ((size_t)(c->profile_values + values) > *capacity) {
        *capacity = 2 * (size_t)(c->profile_values + values);
        c->profile = realloc(c->profile, *capacity * size);
        if (!c->profile)
            tl_runtime_error("out of memory for the rays' profiles");
    }
    memcpy((char *)c->profile + (size_t)c->profile_values * size, data, (size_t)values * size);
    free(data);
    tl_u32 first = (tl_u32)c->profile_values;
    c->profile_values += values;
    if (count > c->knot_count)
        c->knot_count = count;
    *knots = (tl_u32)count;
    return first;
}

void config_classes_build(struct config_class classes[2], const struct run_setup *s)
{
    for (int d = 0; d < 2; d++) {
        struct config_class *c = &classes[d];
        memset(c, 0, sizeof *c);
        c->use_double = d;
        c->record_size = d ? sizeof(tl_config_f64) : sizeof(tl_config_f32);
        c->members = malloc((size_t)s->count * sizeof *c->members);
        c->records = calloc((size_t)s->count, c->record_size);
        if (!c->members || !c->records)
            tl_runtime_error("out of memory for %d configurations", s->count);
        /* A plane run's configurations share the run's profile; an image run's each read
         * their own ray. Empty rays run nothing and are in no class. */
        size_t capacity = 0;
        tl_u32 shared_first = 0, shared_knots = 0;
        int grid = s->run->grid != NULL;
        if (!s->run->rays)
            shared_first = append_profile(c, &s->run->profile, grid, &capacity, &shared_knots);
        for (int i = 0; i < s->count; i++) {
            const struct config_setup *setup = &s->configs[i];
            if (setup->use_double != d || setup->empty)
                continue;
            tl_u32 first = shared_first, knots = shared_knots;
            if (s->run->rays)
                first = append_profile(c, setup->context.profile, grid, &capacity, &knots);
            if (d)
                FILL_RECORD((tl_config_f64 *)c->records + c->count, setup, double, first, knots);
            else
                FILL_RECORD((tl_config_f32 *)c->records + c->count, setup, float, first, knots);
            c->members[c->count++] = i;
        }
        if (c->profile_values == 0) /* OpenCL buffers cannot be empty */
            append_profile(c, &s->run->profile, grid, &capacity, &shared_knots);
    }
}

void config_classes_free(struct config_class classes[2])
{
    for (int d = 0; d < 2; d++) {
        free(classes[d].members);
        free(classes[d].records);
        free(classes[d].profile);
        memset(&classes[d], 0, sizeof classes[d]);
    }
}

double config_class_shift(const struct config_class *c, int m)
{
    return c->use_double ? ((const tl_config_f64 *)c->records)[m].shift
                         : (double)((const tl_config_f32 *)c->records)[m].shift;
}

static tl_u32 member_max_points(const struct config_class *c, int m)
{
    return c->use_double ? ((const tl_config_f64 *)c->records)[m].max_points
                         : ((const tl_config_f32 *)c->records)[m].max_points;
}

int config_class_pieces(const struct config_class *c, tl_u64 loop_budget)
{
    tl_u32 fewest = TL_CHUNK_SAMPLES;
    for (int m = 0; m < c->count; m++) {
        tl_u32 samples = tl_piece_samples(member_max_points(c, m), loop_budget);
        if (samples < fewest)
            fewest = samples;
    }
    return (int)(TL_CHUNK_SAMPLES / fewest);
}

/* One record's moments; returns whether its work-item's loops all ran to their end. */
static int record_moments(const void *chunks, size_t at, int float_float, double shift,
                          double scale, struct moments *out)
{
    if (float_float) {
        const tl_chunk_ff *ch = (const tl_chunk_ff *)chunks + at;
        double sums[4];
        for (int j = 0; j < 4; j++)
            sums[j] = (double)ch->hi[j] + (double)ch->lo[j];
        moments_from_sums(out, &ch->counts, sums, shift, scale);
        return ch->counts.complete != 0u;
    }
    const tl_chunk_f64 *ch = (const tl_chunk_f64 *)chunks + at;
    moments_from_sums(out, &ch->counts, ch->sum, shift, scale);
    return ch->counts.complete != 0u;
}

int chunks_to_moments(const struct config_class *c, const struct run_setup *s, int first, int count,
                      int chunk_count, int pieces, int float_float, const void *chunks,
                      struct moments *out)
{
    int incomplete = 0;
    for (int m = 0; m < count; m++) {
        const struct config_setup *setup = &s->configs[c->members[first + m]];
        double shift = config_class_shift(c, first + m), scale = exp(setup->log_scale);
        for (int k = 0; k < chunk_count; k++) {
            size_t chunk = (size_t)m * (size_t)chunk_count + (size_t)k;
            struct moments *total = &out[chunk];
            incomplete +=
                !record_moments(chunks, chunk * (size_t)pieces, float_float, shift, scale, total);
            for (int p = 1; p < pieces; p++) {
                struct moments piece;
                incomplete += !record_moments(chunks, chunk * (size_t)pieces + (size_t)p,
                                              float_float, shift, scale, &piece);
                moments_merge(total, &piece);
            }
        }
    }
    return incomplete;
}

tl_launch launch_template(const struct run_setup *s)
{
    tl_launch launch;
    memset(&launch, 0, sizeof launch);
    launch.sample_end = s->run->sample_end;
    launch.seed = s->run->seed;
    launch.stream = s->run->stream;
    launch.profile_kind = s->run->grid ? TL_PROFILE_GRID : s->run->profile.kind;
    launch.loop_budget = UINT64_MAX;
    launch.pieces = 1u;
    launch.loop_check = 2u;
    return launch;
}
