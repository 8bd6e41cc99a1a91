/* Crafted partial results, one per class of damage that a well-formed file can carry (each
 * with a valid CRC): craft_partial SEED.tlp DIR writes DIR/NAME.tlp for each class and prints
 * "NAME<TAB>what the refusal must say", for tests/crafted_partials.sh, which expects merge
 * and render --resume to refuse every one with exit status 2 and that line. DIR/unchanged.tlp
 * is the seed re-saved (it must still be accepted). The seed needs at least 4
 * configurations, a tail and two snapshots; an image run's seed (format version 2) gets the
 * classes of its medium (image_classes) instead, and for a cubic image's (a camera's trilinear
 * rays) those of its cubic tables (cubic_classes) too. */
#define _POSIX_C_SOURCE 200809L /* strdup */
#include "tlp_edit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *dir;

static void emit(const struct tlp *t, const char *name, const char *message)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s.tlp", dir, name);
    if (tlp_save(t, path) != 0) {
        fprintf(stderr, "craft_partial: cannot write %s\n", path);
        exit(1);
    }
    printf("%s\t%s\n", name, message);
}

static struct tlp copy(const struct tlp *seed)
{
    struct tlp t = {seed->version, strdup(seed->header), malloc(seed->body_length + 1),
                    seed->body_length};
    memcpy(t.body, seed->body, seed->body_length);
    return t;
}

static void member(const struct tlp *seed, const char *name, const char *key, const char *value,
                   const char *message)
{
    struct tlp t = copy(seed);
    if (tlp_set_member(&t, key, value) != 0) {
        fprintf(stderr, "craft_partial: the seed has no member %s\n", key);
        exit(1);
    }
    emit(&t, name, message);
    tlp_free(&t);
}

/* An f64 of configuration c's ray: value k of its values (tlp_edit.h), set, or added to. */
static void ray_value(const struct tlp *seed, const char *name, int c, int k, double value, int add,
                      const char *message)
{
    struct tlp t = copy(seed);
    uint32_t knots, segments;
    size_t at = tlp_ray_at(&t, c, &knots, &segments) + (size_t)k * 8;
    if (add) {
        double v;
        uint64_t bits = 0;
        for (int i = 7; i >= 0; i--)
            bits = bits << 8 | t.body[at + (size_t)i];
        memcpy(&v, &bits, sizeof v);
        value += v;
    }
    tlp_put_f64(&t, at, value);
    emit(&t, name, message);
    tlp_free(&t);
}

/* Value k of configuration c's ray. */
static double ray_get(const struct tlp *t, int c, int k)
{
    uint32_t knots, segments;
    size_t at = tlp_ray_at(t, c, &knots, &segments) + (size_t)k * 8;
    uint64_t bits = 0;
    for (int i = 7; i >= 0; i--)
        bits = bits << 8 | t->body[at + (size_t)i];
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

/* The classes of a cubic image's seed (a camera's trilinear rays, 3m + 1 knots each: its
 * pieces' control points), configuration 5 a ray with segments: a jump (two knots at one
 * z, which a linear table may have), a boundary at a piece's third, not its end, and the
 * header's kind made linear. */
static void cubic_classes(const struct tlp *seed)
{
    uint32_t knots, segments;
    tlp_ray_at(seed, 5, &knots, &segments);
    int b = 2 * (int)knots;
    ray_value(seed, "cubic_jump", 5, 2, ray_get(seed, 5, 1), 0,
              "knots are no cubic pieces' control points");
    ray_value(seed, "cubic_boundary_third", 5, b + 1, ray_get(seed, 5, 1), 0,
              "segment boundaries do not increase from 0 to 1 through its knots (its pieces' "
              "ends)");
    member(seed, "cubic_as_table", "profile_kind", "\"table\"", "its profile_hash");
}

/* The classes of an image run's seed (version 2: its medium's header fields and rays
 * section); the seed is a whole image (so that its rays' digest is checked) of majorant
 * grid 2 with empty rays, configuration 5 a ray that meets density. */
static void image_classes(const struct tlp *seed)
{
    if (tlp_record_bytes(seed) != 80) {
        fprintf(stderr, "craft_partial: the image seed's records are not 80 bytes (crossings)\n");
        exit(2);
    }
    /* An earlier tracklab's file: the same records without their crossings. */
    struct tlp old = copy(seed);
    size_t records = tlp_record_count(seed), first = tlp_block_at(seed, 0, 0, TLP_COUNT);
    for (size_t r = records; r-- > 0;)
        tlp_remove(&old, first + r * 80 + 64, 16);
    tlp_set_member(&old, "record_bytes", "64");
    emit(&old, "image_records_old", "an earlier tracklab's 64-byte records");
    tlp_free(&old);
    member(seed, "image_record_bytes_odd", "record_bytes", "72", "neither 64 nor 80");
    struct tlp low = copy(seed);
    for (int c = 0; c < (int)tlp_number(seed, "count"); c++)
        tlp_put_u64(&low, tlp_block_at(&low, c, 0, TLP_CROSSINGS_SQUARED), 0);
    emit(&low, "image_crossings_squared_low", "impossible moments or crossings");
    tlp_free(&low);
    member(seed, "image_grid_one", "majorant_grid", "1", "segments do not match its majorant_grid");
    member(seed, "image_grid_zero", "majorant_grid", "0", "majorant_grid or majorant_scale");
    member(seed, "image_scale_negative", "majorant_scale", "-1", "majorant_grid or majorant_scale");
    member(seed, "image_density_zero", "density_scale", "0", "density_scale is missing");
    member(seed, "image_density_null", "density_scale", "null", "density_scale is missing");
    member(seed, "image_control_unknown", "control", "\"max\"", "its control 'max' is not one");
    member(seed, "image_empty_huge", "empty_rays", "1e6", "its empty_rays is missing or more");
    member(seed, "image_empty_fewer", "empty_rays", "1", "of its rays are empty, more than");
    member(seed, "image_empty_more", "empty_rays", "13", "rays make another medium");
    member(seed, "image_digest_short", "rays_digest", "\"12ab\"", "not 16 hex digits");
    member(seed, "image_digest_other", "rays_digest", "\"0123456789abcdef\"",
           "rays make another medium");
    member(seed, "image_ray_values_zero", "ray_values", "0", "ray_values is missing");
    member(seed, "image_ray_values_more", "ray_values", "3000", "length does not match");
    member(seed, "image_medium_plane", "medium", "\"plane\"", "version 2 but its medium");
    member(seed, "image_no_view", "view", "\"\"", "its volume or view is missing");
    if (strstr(seed->header, "\"view\": \"camera\"")) /* a camera's seed loses its camera */
        member(seed, "image_camera_missing", "camera", "\"\"", "its camera is missing");
    else
        member(seed, "image_camera_missing", "view", "\"camera\"", "its camera is missing");
    member(seed, "image_axes", "y_lo", "0", "axes are not an image's");
    member(seed, "image_other_profile", "profile_hash", "\"0000000000000000\"",
           "its profile_hash 0000000000000000 is not its profile's");
    struct tlp t = copy(seed);
    t.version = 1;
    emit(&t, "image_version_one", "version 1 but names a medium");
    tlp_free(&t);
    t = copy(seed);
    tlp_put_u32(&t, tlp_ray_counts_at(&t, 0), 1);
    emit(&t, "image_one_knot", "a ray's knot or segment count is out of range");
    tlp_free(&t);
    t = copy(seed);
    tlp_put_u32(&t, tlp_ray_counts_at(&t, 0), tlp_get_u32(&t, tlp_ray_counts_at(&t, 0)) + 1);
    emit(&t, "image_knots_beyond_values", "do not add up to its ray_values");
    tlp_free(&t);
    uint32_t knots, segments;
    tlp_ray_at(seed, 5, &knots, &segments);
    if (knots < 3 || segments < 1) {
        fprintf(stderr, "craft_partial: the image seed's ray 5 has %u knots, %u segments\n", knots,
                segments);
        exit(2);
    }
    int k = (int)knots, g = k, b = 2 * k, rate = b + (int)segments + 1;
    ray_value(seed, "image_first_z", 5, 0, 0.5, 0, "knots do not run in order from z 0 to 1");
    ray_value(seed, "image_z_back", 5, 1, 0.0, 0, "knots do not run in order from z 0 to 1");
    ray_value(seed, "image_mu_negative", 5, g + 1, -1.0, 0, "a negative or non-finite mu");
    ray_value(seed, "image_mu_nan", 5, g + 1, NAN, 0, "a negative or non-finite mu");
    ray_value(seed, "image_mu_raised", 5, g + k / 2, 1.0, 1, "rays make another medium");
    ray_value(seed, "image_boundary_off_knot", 5, b + 1, 0.123456789, 0,
              "segment boundaries do not increase");
    ray_value(seed, "image_boundary_end", 5, b + (int)segments, 0.999, 0,
              "segment boundaries do not increase");
    ray_value(seed, "image_majorant_nan", 5, rate, NAN, 0, "non-finite majorant or control");
    ray_value(seed, "image_control_negative", 5, rate + (int)segments, -1.0, 0,
              "non-finite majorant or control");
    ray_value(seed, "image_majorant_raised", 5, rate, 1.0, 1, "rays make another medium");
}

int main(int argc, char **argv)
{
    struct tlp seed;
    if (argc != 3 || tlp_load(&seed, argv[1]) != 0) {
        fprintf(stderr, "usage: craft_partial SEED.tlp DIR (a readable partial result)\n");
        return 2;
    }
    dir = argv[2];
    int count = (int)tlp_number(&seed, "count"), slots = (int)tlp_number(&seed, "slot_count");
    if (count < 4 || slots < 1 || tlp_number(&seed, "has_tail") != 1.0) {
        fprintf(stderr, "craft_partial: the seed needs 4 configurations, a block and a tail\n");
        return 2;
    }
    emit(&seed, "unchanged", "");
    if (seed.version == 2) {
        image_classes(&seed);
        if (strstr(seed.header, "\"profile_kind\": \"cubic\""))
            cubic_classes(&seed);
        tlp_free(&seed);
        return 0;
    }

    /* The header, field by field. */
    member(&seed, "other_version", "made_by", "\"0.0.1\"", "was made by tracklab 0.0.1, this is");
    member(&seed, "negative_knot_count", "knot_count", "-1",
           "knot_count is missing or out of range");
    member(&seed, "negative_has_tail", "has_tail", "-1", "has_tail or tail_chunk");
    member(&seed, "huge_slot_count", "slot_count", "1e9", "slot_count is missing or out of range");
    member(&seed, "no_configurations", "count", "0", "configuration count");
    member(&seed, "nan_axis", "x_lo", "null", "axis is not one");
    member(&seed, "negative_tile", "tile", "[-2,2,0,4]", "tile is missing or not pixel indices");
    member(&seed, "tile_outside", "tile", "[0,2,0,2]", "does not hold its");
    member(&seed, "huge_width", "width", "1e12", "plane size");
    member(&seed, "negative_samples", "samples", "-5", "is not one a run makes");
    member(&seed, "target_before_end", "sample_target", "1024", "ends past the run's");
    member(&seed, "snapshots_decreasing", "snapshots", "[2048,1024]",
           "snapshots are not increasing");
    member(&seed, "unknown_precision", "precision", "\"quad\"", "precision policy");
    member(&seed, "nan_scale", "profile_scale", "null", "profile scale");
    member(&seed, "fractional_seed", "seed", "1.5", "seed or random stream");
    member(&seed, "plane_record_crossings", "record_bytes", "80", "which only an image run's have");

    /* A negative knot count with the file's length to match it: 16 bytes fewer. */
    struct tlp t = copy(&seed);
    tlp_set_member(&t, "knot_count", "-1");
    tlp_remove(&t, 0, 16);
    emit(&t, "negative_knot_count_matching", "knot_count is missing or out of range");
    tlp_free(&t);

    /* The configuration table. */
    t = copy(&seed);
    uint32_t first = (uint32_t)t.body[0] | (uint32_t)t.body[1] << 8 | (uint32_t)t.body[2] << 16 |
                     (uint32_t)t.body[3] << 24;
    tlp_put_u32(&t, tlp_index_at(&t, 1), first);
    emit(&t, "duplicate_index", "configuration 1 has plane index");
    tlp_free(&t);
    t = copy(&seed);
    tlp_put_u32(&t, tlp_index_at(&t, count - 1), 1u << 30);
    emit(&t, "index_outside_tile", "has plane index");
    tlp_free(&t);
    t = copy(&seed);
    tlp_put_u32(&t, tlp_index_at(&t, 2) + 4, 6);
    emit(&t, "unknown_flags", "(flags 6)");
    tlp_free(&t);

    /* Records: counts and moments. */
    static const struct {
        const char *name;
        enum tlp_field field;
        double value; /* added to a count; set for a moment */
        const char *message;
    } records[] = {
        {"count_beyond_range", TLP_COUNT, 1, "do not add up"},
        {"truncated_above_count", TLP_TRUNCATED, 1e6, "do not add up"},
        {"nan_mean", TLP_MEAN, NAN, "impossible moments"},
        {"negative_m2", TLP_M2, -1.0, "impossible moments"},
        {"negative_m4", TLP_M4, -1.0, "impossible moments"},
    };
    for (size_t r = 0; r < sizeof records / sizeof records[0]; r++) {
        size_t at = tlp_block_at(&seed, 3, 0, records[r].field);
        t = copy(&seed);
        if (records[r].field <= TLP_TRUNCATED) {
            uint64_t v = 0;
            for (int i = 7; i >= 0; i--)
                v = v << 8 | t.body[at + (size_t)i];
            tlp_put_u64(&t, at, v + (uint64_t)records[r].value);
        } else {
            tlp_put_f64(&t, at, records[r].value);
        }
        emit(&t, records[r].name, records[r].message);
        tlp_free(&t);
    }
    t = copy(&seed);
    tlp_put_u64(&t, tlp_tail_at(&t, 0, TLP_NONFINITE), 1);
    emit(&t, "tail_count_beyond_range", "its tail of configuration 0");
    tlp_free(&t);
    t = copy(&seed);
    tlp_put_f64(&t, tlp_snapshot_at(&t, 1, 2, TLP_M2), -2.0);
    emit(&t, "snapshot_negative_m2", "a snapshot of configuration 2");
    tlp_free(&t);

    /* One more block slot for every configuration, with records and arrays to match. */
    t = copy(&seed);
    char number[32], levels[256], indices[256];
    snprintf(number, sizeof number, "%d", slots + 1);
    tlp_set_member(&t, "slot_count", number);
    /* The seed's arrays with an extra level-0 block after them. */
    const char *lv = strstr(seed.header, "\"block_levels\":");
    const char *ix = strstr(seed.header, "\"block_indices\":");
    if (!lv || !ix) {
        fprintf(stderr, "craft_partial: the seed has no block arrays\n");
        return 2;
    }
    lv = strchr(lv, '[');
    ix = strchr(ix, '[');
    snprintf(levels, sizeof levels, "%.*s,0]", (int)(strchr(lv, ']') - lv), lv);
    snprintf(indices, sizeof indices, "%.*s,99]", (int)(strchr(ix, ']') - ix), ix);
    tlp_set_member(&t, "block_levels", levels);
    tlp_set_member(&t, "block_indices", indices);
    for (int i = count - 1; i >= 0; i--)
        tlp_insert(&t, tlp_block_at(&seed, i, slots, TLP_COUNT), 64);
    emit(&t, "inflated_slot_count", "block layout");
    tlp_free(&t);

    tlp_free(&seed);
    return 0;
}
