#define _POSIX_C_SOURCE 200809L
#include "io/partial.h"

#include "core/fail.h"
#include "core/text.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

static const unsigned char MAGIC[8] = {0x89, 'T', 'L', 'P', '\r', '\n', 0x1a, '\n'};
/* A record's bytes: 64, and 80 where the run's rays have majorant segments and so the
 * records hold their walks' crossings (older files: 64 always). */
enum { RECORD_BYTES = 64, RECORD_BYTES_CROSSINGS = 80 };

static int record_bytes(int with_crossings)
{
    return with_crossings ? RECORD_BYTES_CROSSINGS : RECORD_BYTES;
}

/* ---- little-endian bytes ---- */

struct bytes {
    unsigned char *data;
    size_t length, capacity;
};

static void reserve(struct bytes *b, size_t more)
{
    if (b->length + more <= b->capacity)
        return;
    b->capacity = 2 * (b->length + more);
    b->data = realloc(b->data, b->capacity);
    if (!b->data)
        tl_runtime_error("out of memory for a partial result");
}

static void put_u64(struct bytes *b, uint64_t v, int size)
{
    reserve(b, (size_t)size);
    for (int i = 0; i < size; i++)
        b->data[b->length++] = (unsigned char)(v >> (8 * i));
}

static void put_f64(struct bytes *b, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    put_u64(b, bits, 8);
}

static uint64_t get_u64(const unsigned char *p, int size)
{
    uint64_t v = 0;
    for (int i = 0; i < size; i++)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}

static double get_f64(const unsigned char *p)
{
    uint64_t bits = get_u64(p, 8);
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

static void put_record(struct bytes *b, const struct moments *m, int with_crossings)
{
    put_u64(b, m->count, 8);
    put_u64(b, m->lookups, 8);
    put_u64(b, m->nonfinite, 8);
    put_u64(b, m->truncated, 8);
    put_f64(b, m->mean);
    put_f64(b, m->m2);
    put_f64(b, m->m3);
    put_f64(b, m->m4);
    if (with_crossings) {
        put_u64(b, m->crossings, 8);
        put_u64(b, m->crossings_squared, 8);
    }
}

static void get_record(const unsigned char *p, struct moments *m, int with_crossings)
{
    m->count = get_u64(p, 8);
    m->lookups = get_u64(p + 8, 8);
    m->nonfinite = get_u64(p + 16, 8);
    m->truncated = get_u64(p + 24, 8);
    m->mean = get_f64(p + 32);
    m->m2 = get_f64(p + 40);
    m->m3 = get_f64(p + 48);
    m->m4 = get_f64(p + 56);
    m->crossings = with_crossings ? get_u64(p + 64, 8) : 0;
    m->crossings_squared = with_crossings ? get_u64(p + 72, 8) : 0;
}

/* ---- the header ---- */

/* The doubles of a ray in the rays section: its knots, and its segments where it has any. */
static uint64_t ray_values(uint64_t knots, uint64_t segments)
{
    return 2 * knots + (segments > 0 ? 3 * segments + 1 : 0);
}

static uint64_t rays_values(const struct run_definition *run, const struct run_setup *setup)
{
    uint64_t values = 0;
    for (int i = 0; i < setup->count; i++) {
        const struct profile *ray = run_profile_at(run, setup->configs[i].index);
        values += ray_values((uint64_t)ray->knot_count, (uint64_t)ray->segment_count);
    }
    return values;
}

/* An image run's medium: what rebuilds it and what tells another apart (host/core/run.h). */
static void write_image(struct json_writer *w, const struct run_definition *run,
                        const struct run_setup *setup)
{
    const struct image_source *m = &run->image;
    json_string(w, "medium", "image");
    json_string(w, "volume", m->volume);
    json_string(w, "view", m->view);
    if (strcmp(m->view, "camera") == 0)
        json_string(w, "camera", m->camera);
    json_real(w, "density_scale", m->density_scale);
    json_integer(w, "majorant_grid", m->majorant_grid);
    json_real(w, "majorant_scale", m->majorant_scale);
    json_string(w, "control", m->control);
    if (strcmp(m->filter, "nearest") == 0) /* trilinear, the default, as before filters */
        json_string(w, "filter", m->filter);
    json_integer(w, "empty_rays", m->empty_rays);
    char digest[32];
    snprintf(digest, sizeof digest, "%016llx", (unsigned long long)m->digest);
    json_string(w, "rays_digest", digest);
    json_integer(w, "ray_values", (int64_t)rays_values(run, setup));
}

static void write_header(FILE *f, const struct run_definition *run, const struct run_setup *setup,
                         const struct run_state *state, const struct metadata *metadata)
{
    const struct estimator *e = run->estimator;
    const struct profile *p = &run->profile;
    struct json_writer w;
    json_begin(&w, f);
    json_string(&w, "format", "tracklab partial result");
    json_integer(&w, "version", run->rays ? PARTIAL_VERSION_IMAGE : PARTIAL_VERSION_PLANE);
    json_string(&w, "estimator", e->name);
    json_integer(&w, "estimator_id", estimator_id(e));
    json_string(&w, "sampling", estimator_sampling_name(e, run->sampling));
    if (run->grid_lookup) /* table lookups, the default, as before the lookup was recorded */
        json_string(&w, "lookup", "grid");
    json_integer(&w, "stream", run->stream);
    json_integer(&w, "seed", run->seed);
    json_string(&w, "profile", p->name);
    json_string(&w, "profile_kind",
                p->kind == TL_PROFILE_CUBIC   ? "cubic"
                : p->kind == TL_PROFILE_TABLE ? "table"
                                              : "builtin");
    char hash[32];
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)p->hash);
    json_string(&w, "profile_hash", hash);
    json_real(&w, "profile_scale", p->scale);
    json_real(&w, "target_transmittance", run->target_transmittance);
    json_real(&w, "depth", p->depth);
    json_array(&w, "params");
    for (int i = 0; i < e->param_count; i++)
        json_real(&w, NULL, run->fixed[i]);
    json_close(&w);
    const struct plane *pl = &run->plane;
    json_integer(&w, "width", pl->width);
    json_integer(&w, "height", pl->height);
    json_real(&w, "x_lo", pl->x.lo);
    json_real(&w, "x_hi", pl->x.hi);
    json_real(&w, "y_lo", pl->y.lo);
    json_real(&w, "y_hi", pl->y.hi);
    json_boolean(&w, "has_y", pl->has_y);
    json_array(&w, "tile");
    int tile[4] = {run->tile.x0, run->tile.x1, run->tile.y0, run->tile.y1};
    for (int i = 0; i < 4; i++)
        json_integer(&w, NULL, tile[i]);
    json_close(&w);
    json_string(&w, "precision", precision_policy_name(run->precision));
    json_integer(&w, "samples", (int64_t)run->samples);
    json_integer(&w, "sample_begin", (int64_t)state->sample_begin);
    json_integer(&w, "sample_end", (int64_t)state->next_sample);   /* what the part holds */
    json_integer(&w, "sample_target", (int64_t)state->sample_end); /* where its run goes */
    json_integer(&w, "chunk_samples", TL_CHUNK_SAMPLES);
    json_integer(&w, "count", setup->count);
    json_integer(&w, "slot_count", state->shape.count);
    json_array(&w, "block_levels");
    for (int i = 0; i < state->shape.count; i++)
        json_integer(&w, NULL, state->shape.level[i]);
    json_close(&w);
    json_array(&w, "block_indices");
    for (int i = 0; i < state->shape.count; i++)
        json_integer(&w, NULL, (int64_t)state->shape.index[i]);
    json_close(&w);
    json_boolean(&w, "has_tail", state->shape.has_tail);
    json_integer(&w, "tail_chunk", (int64_t)state->shape.tail_chunk);
    json_array(&w, "snapshots");
    for (int i = 0; i < state->snapshots_taken; i++)
        json_integer(&w, NULL, (int64_t)state->snapshot_at[i]);
    json_close(&w);
    json_array(&w, "snapshot_plan"); /* every one the run takes: a resume takes the rest */
    for (int i = 0; i < state->snapshot_count; i++)
        json_integer(&w, NULL, (int64_t)state->snapshot_at[i]);
    json_close(&w);
    json_integer(&w, "knot_count", profile_is_table(p) ? p->knot_count : 0);
    json_integer(&w, "record_bytes", record_bytes(run_walks_segments(run)));
    json_string(&w, "byte_order", "little");
    if (run->rays)
        write_image(&w, run, setup);
    json_string(&w, "made_by", TRACKLAB_VERSION);
    /* Provenance, flat (the header is one flat object): "meta.KEY". */
    for (int i = 0; i < metadata->count; i++) {
        const struct metadata_item *item = &metadata->items[i];
        char key[64];
        snprintf(key, sizeof key, "meta.%s", item->key);
        if (item->kind == METADATA_TEXT)
            json_string(&w, key, item->text);
        else if (item->kind == METADATA_INTEGER)
            json_integer(&w, key, item->integer);
        else
            json_real(&w, key, item->real);
    }
    json_end(&w);
}

static void put_doubles(struct bytes *b, const double *v, int count)
{
    for (int i = 0; i < count; i++)
        put_f64(b, v[i]);
}

static void put_rays(struct bytes *b, const struct run_definition *run,
                     const struct run_setup *setup)
{
    for (int i = 0; i < setup->count; i++) {
        const struct profile *ray = run_profile_at(run, setup->configs[i].index);
        put_u64(b, (uint64_t)ray->knot_count, 4);
        put_u64(b, (uint64_t)ray->segment_count, 4);
    }
    for (int i = 0; i < setup->count; i++) {
        const struct profile *ray = run_profile_at(run, setup->configs[i].index);
        put_doubles(b, ray->knot_z, ray->knot_count);
        put_doubles(b, ray->knot_g, ray->knot_count);
        if (ray->segment_count == 0)
            continue;
        put_doubles(b, ray->segment_z, ray->segment_count + 1);
        put_doubles(b, ray->segment_rate, ray->segment_count);
        put_doubles(b, ray->segment_control, ray->segment_count);
    }
}

int partial_write(const char *path, const struct run_definition *run, const struct run_setup *setup,
                  const struct run_state *state, const struct metadata *metadata)
{
    char *header = NULL;
    size_t header_length = 0;
    FILE *memory = open_memstream(&header, &header_length);
    if (!memory)
        return -1;
    write_header(memory, run, setup, state, metadata);
    fclose(memory);

    struct bytes b = {0};
    reserve(&b, 16 + header_length + 8);
    memcpy(b.data, MAGIC, 8);
    b.length = 8;
    put_u64(&b, run->rays ? PARTIAL_VERSION_IMAGE : PARTIAL_VERSION_PLANE, 4);
    put_u64(&b, header_length, 4);
    reserve(&b, header_length + 8);
    memcpy(b.data + b.length, header, header_length);
    b.length += header_length;
    free(header);
    while (b.length % 8)
        b.data[b.length++] = 0;
    for (int i = 0; i < setup->count; i++) {
        put_u64(&b, (uint64_t)setup->configs[i].index, 4);
        put_u64(&b, (uint64_t)(setup->configs[i].use_double ? 1 : 0), 4);
    }
    const struct profile *p = &run->profile;
    for (int k = 0; profile_is_table(p) && k < p->knot_count; k++) {
        put_f64(&b, p->knot_z[k]);
        put_f64(&b, p->knot_g[k]);
    }
    int crossings = run_walks_segments(run);
    for (int i = 0; i < state->count; i++)
        for (int s = 0; s < state->shape.count; s++)
            put_record(&b, &state->blocks[(size_t)i * (size_t)state->capacity + (size_t)s],
                       crossings);
    for (int i = 0; state->shape.has_tail && i < state->count; i++)
        put_record(&b, &state->tail[i], crossings);
    for (int s = 0; s < state->snapshots_taken; s++)
        for (int i = 0; i < state->count; i++)
            put_record(&b, &state->snapshots[(size_t)s * (size_t)state->count + (size_t)i],
                       crossings);
    if (run->rays)
        put_rays(&b, run, setup);
    put_u64(&b, crc32(0L, b.data, (uInt)b.length), 4);

    FILE *f = fopen(path, "wb");
    int status = f && fwrite(b.data, 1, b.length, f) == b.length ? 0 : -1;
    int saved = errno;
    if (f && (fflush(f) != 0 || ferror(f)))
        status = -1, saved = errno;
    if (f && fclose(f) != 0 && status == 0)
        status = -1, saved = errno;
    free(b.data);
    errno = saved;
    return status;
}

/* ---- reading ---- */

static int fault(char *error, size_t size, const char *path, const char *what)
{
    snprintf(error, size, "partial result %s: %s", text_quoted(path), what);
    return -1;
}

/* A header field that must be a whole number within [lo, hi]: the header is checked before
 * any size is computed from it, so that no field can overflow a size or drive a loop. */
static int whole(const struct partial *p, const char *key, double lo, double hi, double *out)
{
    const struct json_member *m = json_get(&p->header, key);
    if (!m || (m->kind != JSON_NUMBER && m->kind != JSON_BOOLEAN))
        return 0;
    *out = m->number;
    return m->number >= lo && m->number <= hi && m->number == floor(m->number);
}

static int whole_array(const struct json_member *m, double lo, double hi)
{
    if (!m || m->kind != JSON_ARRAY)
        return 0;
    for (int i = 0; i < m->count; i++)
        if (!(m->numbers[i] >= lo && m->numbers[i] <= hi && m->numbers[i] == floor(m->numbers[i])))
            return 0;
    return 1;
}

static int read_file(const char *path, unsigned char **data, size_t *length)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    size_t capacity = 1 << 16;
    *data = malloc(capacity);
    *length = 0;
    size_t got;
    while (*data && (got = fread(*data + *length, 1, capacity - *length, f)) > 0) {
        *length += got;
        if (*length == capacity)
            *data = realloc(*data, capacity *= 2);
    }
    int status = *data && !ferror(f) ? 0 : -1;
    fclose(f);
    return status;
}

/* The header's layout fields, each within what a run can make; the sizes they give. */
struct layout {
    double count, knots, slots, tail, tail_chunk, begin, end, target;
    double ray_values; /* an image run's (version 2); 0 for a plane run */
    double record_bytes;
    const struct json_member *levels, *indices, *snapshots, *plan;
};

static const char *read_layout(const struct partial *p, struct layout *l)
{
    const double samples_max = 281474976710656.0; /* 2^48, the --samples limit */
    if (!whole(p, "count", 1, PARTIAL_MAX_CONFIGURATIONS, &l->count))
        return "its configuration count is missing or out of range";
    if (!whole(p, "knot_count", 0, PARTIAL_MAX_KNOTS, &l->knots))
        return "its knot_count is missing or out of range";
    if (!whole(p, "slot_count", 0, MAX_BLOCKS, &l->slots))
        return "its slot_count is missing or out of range";
    if (!whole(p, "has_tail", 0, 1, &l->tail) ||
        !whole(p, "tail_chunk", 0, samples_max / TL_CHUNK_SAMPLES, &l->tail_chunk))
        return "its has_tail or tail_chunk is missing or out of range";
    if (!whole(p, "sample_begin", 0, samples_max, &l->begin) ||
        !whole(p, "sample_end", 0, samples_max, &l->end))
        return "its sample range is missing or out of range";
    /* The end of the run it is a part of (older files: what it holds). */
    l->target = l->end;
    if (json_get(&p->header, "sample_target") &&
        !whole(p, "sample_target", 0, samples_max, &l->target))
        return "its sample_target is out of range";
    l->levels = json_get(&p->header, "block_levels");
    l->indices = json_get(&p->header, "block_indices");
    l->snapshots = json_get(&p->header, "snapshots");
    if (!whole_array(l->levels, 0, 63) || !whole_array(l->indices, 0, samples_max) ||
        l->levels->count != (int)l->slots || l->indices->count != (int)l->slots)
        return "its block_levels or block_indices are missing or contradict slot_count";
    if (!whole_array(l->snapshots, 1, samples_max))
        return "its snapshots are missing or not sample counts";
    l->plan = json_get(&p->header, "snapshot_plan"); /* older files: none */
    if (l->plan && !whole_array(l->plan, 1, samples_max))
        return "its snapshot_plan is not sample counts";
    if (!(l->begin < l->end && l->end <= l->target))
        return "its sample range is empty or ends past the run's";
    const struct json_member *medium = json_get(&p->header, "medium");
    int image = medium && medium->kind == JSON_STRING && strcmp(medium->string, "image") == 0;
    if (image != (p->image != 0))
        return p->image ? "it is of format version 2 but its medium is not \"image\""
                        : "it is of format version 1 but names a medium (version 2's)";
    l->record_bytes = RECORD_BYTES; /* older files: no crossings */
    if (json_get(&p->header, "record_bytes") &&
        !(whole(p, "record_bytes", RECORD_BYTES, RECORD_BYTES_CROSSINGS, &l->record_bytes) &&
          (l->record_bytes == RECORD_BYTES || l->record_bytes == RECORD_BYTES_CROSSINGS)))
        return "its record_bytes is neither 64 nor 80 (records with the crossings)";
    if (l->record_bytes == RECORD_BYTES_CROSSINGS && !image)
        return "its records hold crossings, which only an image run's have";
    l->ray_values = 0;
    if (image && !whole(p, "ray_values", 4 * l->count, PARTIAL_MAX_RAY_VALUES, &l->ray_values))
        return "its ray_values is missing or out of range (below 2 knots a ray?)";
    return NULL;
}

/* The rays section: every ray's counts within bounds, adding up to ray_values. */
static const char *read_rays(struct partial *out, const struct layout *l, const unsigned char *data,
                             size_t at)
{
    size_t count = (size_t)out->count;
    out->ray_knots = malloc(count * sizeof *out->ray_knots);
    out->ray_segments = malloc(count * sizeof *out->ray_segments);
    out->ray_values = malloc((size_t)l->ray_values * sizeof *out->ray_values);
    if (!out->ray_knots || !out->ray_segments || !out->ray_values)
        tl_runtime_error("out of memory for a partial result's rays");
    uint64_t values = 0;
    for (size_t i = 0; i < count; i++, at += 8) {
        out->ray_knots[i] = (uint32_t)get_u64(data + at, 4);
        out->ray_segments[i] = (uint32_t)get_u64(data + at + 4, 4);
        if (out->ray_knots[i] < 2 || out->ray_knots[i] > PARTIAL_MAX_KNOTS ||
            out->ray_segments[i] > PARTIAL_MAX_KNOTS)
            return "a ray's knot or segment count is out of range";
        values += ray_values(out->ray_knots[i], out->ray_segments[i]);
    }
    if (values != (uint64_t)l->ray_values)
        return "its rays' knot and segment counts do not add up to its ray_values";
    for (uint64_t v = 0; v < values; v++, at += 8)
        out->ray_values[v] = get_f64(data + at);
    return NULL;
}

static size_t read_body(struct partial *out, const struct layout *l, const unsigned char *data,
                        size_t at)
{
    int slots = (int)l->slots, tail = (int)l->tail, snapshots = l->snapshots->count;
    int crossings = out->crossings, bytes = record_bytes(crossings);
    uint64_t *snapshot_at = malloc(((size_t)snapshots + 1) * sizeof *snapshot_at);
    if (!snapshot_at)
        tl_runtime_error("out of memory for a partial result");
    for (int s = 0; s < snapshots; s++)
        snapshot_at[s] = (uint64_t)l->snapshots->numbers[s];
    run_state_init(&out->state, out->count, (uint64_t)l->begin, (uint64_t)l->end, snapshot_at,
                   snapshots);
    free(snapshot_at);
    out->sample_target = (uint64_t)l->target;
    out->snapshot_plan_count = l->plan ? l->plan->count : 0;
    for (int s = 0; s < out->snapshot_plan_count; s++)
        out->snapshot_plan[s] = (uint64_t)l->plan->numbers[s];
    struct run_state *st = &out->state;
    st->next_sample = (uint64_t)l->end;
    st->shape.count = slots;
    for (int s = 0; s < slots; s++) {
        st->shape.level[s] = (int)l->levels->numbers[s];
        st->shape.index[s] = (uint64_t)l->indices->numbers[s];
    }
    st->shape.has_tail = tail;
    st->shape.tail_chunk = (uint64_t)l->tail_chunk;
    st->snapshots_taken = snapshots;
    out->index = malloc((size_t)out->count * sizeof *out->index);
    out->flags = malloc((size_t)out->count * sizeof *out->flags);
    out->knot_z = malloc(((size_t)out->knot_count + 1) * sizeof *out->knot_z);
    out->knot_g = malloc(((size_t)out->knot_count + 1) * sizeof *out->knot_g);
    if (!out->index || !out->flags || !out->knot_z || !out->knot_g)
        tl_runtime_error("out of memory for a partial result");
    for (int i = 0; i < out->count; i++, at += 8) {
        out->index[i] = (uint32_t)get_u64(data + at, 4);
        out->flags[i] = (uint32_t)get_u64(data + at + 4, 4);
    }
    for (int k = 0; k < out->knot_count; k++, at += 16) {
        out->knot_z[k] = get_f64(data + at);
        out->knot_g[k] = get_f64(data + at + 8);
    }
    for (int i = 0; i < out->count; i++)
        for (int s = 0; s < slots; s++, at += bytes)
            get_record(data + at, &st->blocks[(size_t)i * (size_t)st->capacity + (size_t)s],
                       crossings);
    for (int i = 0; tail && i < out->count; i++, at += bytes)
        get_record(data + at, &st->tail[i], crossings);
    for (int s = 0; s < snapshots; s++)
        for (int i = 0; i < out->count; i++, at += bytes)
            get_record(data + at, &st->snapshots[(size_t)s * (size_t)out->count + (size_t)i],
                       crossings);
    return at;
}

static int parse(const char *path, const unsigned char *data, size_t length, struct partial *out,
                 char *error, size_t size)
{
    if (length < 24 || memcmp(data, MAGIC, 8) != 0)
        return fault(error, size, path, "not a tracklab partial result (no magic)");
    uint64_t version = get_u64(data + 8, 4);
    if (version != PARTIAL_VERSION_PLANE && version != PARTIAL_VERSION_IMAGE)
        return fault(error, size, path, "made by another version of the format");
    out->image = version == PARTIAL_VERSION_IMAGE;
    if ((uint32_t)get_u64(data + length - 4, 4) != (uint32_t)crc32(0L, data, (uInt)(length - 4)))
        return fault(error, size, path, "checksum mismatch (the file is damaged or truncated)");
    size_t header_length = get_u64(data + 12, 4);
    char json_error[256];
    if (header_length > length - 20 || json_parse((const char *)data + 16, header_length,
                                                  &out->header, json_error, sizeof json_error) != 0)
        return fault(error, size, path, "its header is not readable");
    struct layout l;
    const char *why = read_layout(out, &l);
    if (why)
        return fault(error, size, path, why);
    out->count = (int)l.count;
    out->knot_count = (int)l.knots;
    out->crossings = l.record_bytes == RECORD_BYTES_CROSSINGS;
    /* Bounded fields: the sizes fit 64 bits (2^28 configurations x 291 records x 80 bytes). */
    uint64_t records = (uint64_t)l.slots + (uint64_t)l.tail + (uint64_t)l.snapshots->count;
    uint64_t at = (16 + header_length + 7) / 8 * 8;
    uint64_t need = at + (uint64_t)l.count * 8 + (uint64_t)l.knots * 16 +
                    (uint64_t)l.count * records * (uint64_t)l.record_bytes + 4;
    if (out->image)
        need += (uint64_t)l.count * 8 + (uint64_t)l.ray_values * 8;
    if (need != length)
        return fault(error, size, path, "its length does not match its header (truncated?)");
    uint64_t first = (uint64_t)l.begin / TL_CHUNK_SAMPLES;
    uint64_t last = ((uint64_t)l.end + TL_CHUNK_SAMPLES - 1) / TL_CHUNK_SAMPLES;
    if (l.slots > block_capacity(first, last))
        return fault(error, size, path, "it has more block slots than its sample range makes");
    at = read_body(out, &l, data, (size_t)at);
    why = out->image ? read_rays(out, &l, data, (size_t)at) : NULL;
    return why ? fault(error, size, path, why) : 0;
}

int partial_read(const char *path, struct partial *out, char *error, size_t size)
{
    memset(out, 0, sizeof *out);
    unsigned char *data = NULL;
    size_t length = 0;
    if (read_file(path, &data, &length) != 0) {
        free(data);
        snprintf(error, size, "cannot read partial result %s: %s", text_quoted(path),
                 strerror(errno));
        return -1;
    }
    int status = parse(path, data, length, out, error, size);
    free(data);
    if (status != 0)
        partial_free(out);
    return status;
}

void partial_free(struct partial *p)
{
    json_object_free(&p->header);
    free(p->index);
    free(p->flags);
    free(p->knot_z);
    free(p->knot_g);
    free(p->ray_knots);
    free(p->ray_segments);
    free(p->ray_values);
    if (p->state.blocks)
        run_state_free(&p->state);
    memset(p, 0, sizeof *p);
}
