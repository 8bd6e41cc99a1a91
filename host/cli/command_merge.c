/* tracklab merge: partial results of one run, split by tiles and by sample ranges, merged
 * in the one block tree of core/moments.h, so that the outputs equal the one-piece run's. */
#include "cli/commands.h"

#include "cl/progress.h"
#include "cli/arguments.h"
#include "cli/render_job.h"
#include "core/fail.h"
#include "core/text.h"
#include "io/output_files.h"
#include "io/partial.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct part {
    const char *path;
    struct partial partial;
    struct tile tile;
};

static int same_tile(const struct tile *a, const struct tile *b)
{
    return a->x0 == b->x0 && a->x1 == b->x1 && a->y0 == b->y0 && a->y1 == b->y1;
}

static int tiles_overlap(const struct tile *a, const struct tile *b)
{
    return a->x0 < b->x1 && b->x0 < a->x1 && a->y0 < b->y1 && b->y0 < a->y1;
}

static int by_tile_then_range(const void *x, const void *y)
{
    const struct part *a = x, *b = y;
    int keys_a[5] = {a->tile.y0, a->tile.x0, a->tile.y1, a->tile.x1, 0};
    int keys_b[5] = {b->tile.y0, b->tile.x0, b->tile.y1, b->tile.x1, 0};
    for (int i = 0; i < 4; i++)
        if (keys_a[i] != keys_b[i])
            return keys_a[i] < keys_b[i] ? -1 : 1;
    uint64_t sa = a->partial.state.sample_begin, sb = b->partial.state.sample_begin;
    return (sa > sb) - (sa < sb);
}

/* The kernel a part's samples were rendered with, by precision ("kernel_float" or
 * "kernel_double"), or "" where its configurations had none of that precision. */
static const char *kernel_of(const struct part *p, const char *key)
{
    char name[64];
    snprintf(name, sizeof name, "meta.%s", key);
    const struct json_member *v = json_get(&p->partial.header, name);
    return v && v->kind == JSON_STRING ? v->string : "";
}

/* Sample ranges of one tile add up to the one-piece render bit for bit only from the same
 * kernel variant: lane width, per-sample precision and sums (README, Limits: lane width). */
static void check_same_kernel(const struct part *p, const struct part *first)
{
    static const char *const keys[] = {"kernel_float", "kernel_double"};
    for (int k = 0; k < 2; k++)
        if (strcmp(kernel_of(p, keys[k]), kernel_of(first, keys[k])) != 0)
            tl_usage_error("merge: %s was rendered with the kernel '%s' and %s, another sample "
                           "range of its tile, with '%s': their sum would match no render bit "
                           "for bit; render every sample range of a tile with the same --lanes, "
                           "--precision and --accumulate",
                           text_quoted(p->path), kernel_of(p, keys[k]), text_quoted(first->path),
                           kernel_of(first, keys[k]));
}

/* The tiles' sample ranges, checked: contiguous or (allowed) with gaps, never overlapping,
 * a partial last chunk only at the very end; the same ranges for every tile. Returns the
 * number of parts per tile and writes the gaps. */
static int check_ranges(const struct part *parts, int count, int allow_gaps, char *gaps,
                        size_t gaps_size)
{
    int per_tile = 1;
    while (per_tile < count && same_tile(&parts[per_tile].tile, &parts[0].tile))
        per_tile++;
    if (count % per_tile != 0)
        tl_usage_error("merge: the tiles hold different numbers of sample ranges (%s has %d "
                       "parts); give every tile the same ranges",
                       text_quoted(parts[0].path), per_tile);
    gaps[0] = '\0';
    for (int t = 0; t < count; t += per_tile) {
        for (int k = 0; k < per_tile; k++) {
            const struct part *p = &parts[t + k], *first = &parts[k];
            if (!same_tile(&p->tile, &parts[t].tile))
                tl_usage_error("merge: the tiles hold different numbers of sample ranges (%s)",
                               text_quoted(p->path));
            const struct run_state *s = &p->partial.state;
            if (s->sample_begin != first->partial.state.sample_begin ||
                s->next_sample != first->partial.state.next_sample)
                tl_usage_error("merge: %s holds samples %llu:%llu, but %s holds %llu:%llu; "
                               "every tile needs the same sample ranges",
                               text_quoted(p->path), (unsigned long long)s->sample_begin,
                               (unsigned long long)s->next_sample, text_quoted(first->path),
                               (unsigned long long)first->partial.state.sample_begin,
                               (unsigned long long)first->partial.state.next_sample);
            if (k == 0)
                continue;
            check_same_kernel(p, &parts[t]);
            const struct run_state *previous = &parts[t + k - 1].partial.state;
            if (previous->shape.has_tail)
                tl_usage_error("merge: %s ends mid-chunk at sample %llu; only the last part of "
                               "a run may",
                               text_quoted(parts[t + k - 1].path),
                               (unsigned long long)previous->next_sample);
            if (s->sample_begin < previous->next_sample)
                tl_usage_error("merge: %s (samples %llu:%llu) overlaps %s (samples %llu:%llu)",
                               text_quoted(p->path), (unsigned long long)s->sample_begin,
                               (unsigned long long)s->next_sample,
                               text_quoted(parts[t + k - 1].path),
                               (unsigned long long)previous->sample_begin,
                               (unsigned long long)previous->next_sample);
            if (s->sample_begin > previous->next_sample) {
                if (!allow_gaps)
                    tl_usage_error("merge: samples %llu:%llu are missing between %s and %s; "
                                   "render them, or merge with --allow-gaps",
                                   (unsigned long long)previous->next_sample,
                                   (unsigned long long)s->sample_begin,
                                   text_quoted(parts[t + k - 1].path), text_quoted(p->path));
                if (t == 0)
                    snprintf(gaps + strlen(gaps), gaps_size - strlen(gaps), "%s%llu:%llu",
                             gaps[0] ? "," : "", (unsigned long long)previous->next_sample,
                             (unsigned long long)s->sample_begin);
            }
        }
    }
    return per_tile;
}

/* The bounding rectangle of the tiles, which they must fill exactly. */
static struct tile union_of(const struct part *parts, int count, int per_tile)
{
    struct tile u = parts[0].tile;
    long area = 0;
    for (int t = 0; t < count; t += per_tile) {
        const struct tile *a = &parts[t].tile;
        for (int s = 0; s < t; s += per_tile)
            if (tiles_overlap(a, &parts[s].tile))
                tl_usage_error("merge: the tiles of %s and %s overlap", text_quoted(parts[t].path),
                               text_quoted(parts[s].path));
        u.x0 = a->x0 < u.x0 ? a->x0 : u.x0;
        u.y0 = a->y0 < u.y0 ? a->y0 : u.y0;
        u.x1 = a->x1 > u.x1 ? a->x1 : u.x1;
        u.y1 = a->y1 > u.y1 ? a->y1 : u.y1;
        area += tile_size(a);
    }
    if (area != tile_size(&u))
        tl_usage_error("merge: the tiles do not fill the rectangle %d:%d,%d:%d; add the missing "
                       "tiles",
                       u.x0, u.x1, u.y0, u.y1);
    return u;
}

/* Where configuration i of a part lies in the merged tile (its index is checked to be its
 * tile's, row by row, by partial_run_definition). */
static size_t merged_position(const struct part *p, int i, const struct tile *u, int plane_width)
{
    int ix = (int)(p->partial.index[i] % (uint32_t)plane_width) - u->x0;
    int iy = (int)(p->partial.index[i] / (uint32_t)plane_width) - u->y0;
    return (size_t)iy * (size_t)(u->x1 - u->x0) + (size_t)ix;
}

/* Pushes every part's blocks, tile by tile in lockstep, into the merged state. */
static void merge_states(struct run_state *merged, const struct part *parts, int count,
                         int per_tile, const struct tile *u, int plane_width)
{
    for (int k = 0; k < per_tile; k++) {
        const struct run_state *reference = &parts[k].partial.state;
        for (int b = 0; b < reference->shape.count; b++) {
            int level = reference->shape.level[b];
            uint64_t index = reference->shape.index[b];
            for (int t = 0; t < count; t += per_tile) {
                const struct part *p = &parts[t + k];
                const struct run_state *s = &p->partial.state;
                for (int i = 0; i < s->count; i++) {
                    size_t at = merged_position(p, i, u, plane_width) * (size_t)merged->capacity;
                    block_stats_push(&merged->blocks[at], &merged->shape, level, index,
                                     &s->blocks[(size_t)i * (size_t)s->capacity + (size_t)b]);
                }
            }
            block_shape_push(&merged->shape, level, index);
        }
        for (int t = 0; reference->shape.has_tail && t < count; t += per_tile) {
            const struct part *p = &parts[t + k];
            for (int i = 0; i < p->partial.state.count; i++)
                merged->tail[merged_position(p, i, u, plane_width)] = p->partial.state.tail[i];
        }
        if (reference->shape.has_tail) {
            merged->shape.has_tail = 1;
            merged->shape.tail_chunk = reference->shape.tail_chunk;
        }
    }
    merged->next_sample = parts[per_tile - 1].partial.state.next_sample;
}

/* Snapshots are the statistics of samples [0, s) of a configuration: a part that begins at
 * sample 0 holds them whole, the one-piece run's own, and tiles put side by side give the
 * plane's exactly. A part that begins later holds only a piece of them, which no merge makes
 * exact: refused. */
static void check_snapshots(const struct part *parts, int count)
{
    const struct run_state *first = &parts[0].partial.state;
    for (int i = 0; i < count; i++) {
        const struct run_state *s = &parts[i].partial.state;
        if (s->snapshots_taken > 0 && s->sample_begin > 0)
            tl_usage_error("merge: %s holds snapshots of samples %llu:%llu, not of the run from "
                           "sample 0, so they cannot be merged exactly; render snapshots only in "
                           "the parts that begin at sample 0",
                           text_quoted(parts[i].path), (unsigned long long)s->sample_begin,
                           (unsigned long long)s->next_sample);
        int same = s->sample_begin > 0 || s->snapshots_taken == first->snapshots_taken;
        for (int k = 0; same && k < s->snapshots_taken; k++)
            same = s->snapshot_at[k] == first->snapshot_at[k];
        if (!same)
            tl_usage_error("merge: %s holds snapshots at other sample counts than %s; render "
                           "every tile with the same --snapshots",
                           text_quoted(parts[i].path), text_quoted(parts[0].path));
    }
}

static void merge_snapshots(struct run_state *merged, const struct part *parts, int count,
                            const struct tile *u, int plane_width)
{
    for (int t = 0; t < count; t++) {
        const struct run_state *s = &parts[t].partial.state;
        for (int k = 0; k < s->snapshots_taken; k++)
            for (int i = 0; i < s->count; i++)
                merged->snapshots[(size_t)k * (size_t)merged->count +
                                  merged_position(&parts[t], i, u, plane_width)] =
                    s->snapshots[(size_t)k * (size_t)s->count + (size_t)i];
    }
    merged->snapshots_taken = merged->snapshot_count;
}

/* The device facts of the parts, which made the numbers (where parts differ, all of them),
 * and the seconds they took, summed. */
static void copy_provenance(struct metadata *m, const struct part *parts, int count)
{
    static const char *const keys[] = {"device", "platform", "driver", "kernel_float",
                                       "kernel_double"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        char key[64], text[2048] = "";
        snprintf(key, sizeof key, "meta.%s", keys[k]);
        for (int i = 0; i < count; i++) {
            const struct json_member *v = json_get(&parts[i].partial.header, key);
            if (!v || v->kind != JSON_STRING || strstr(text, v->string))
                continue;
            snprintf(text + strlen(text), sizeof text - strlen(text), "%s%s", text[0] ? " | " : "",
                     v->string);
        }
        if (text[0])
            metadata_text(m, keys[k], "%s", text);
    }
    /* The rendering time of the whole, as the cost models of figure 4 read it: the parts'. */
    double seconds = 0.0;
    int timed = 0;
    for (int i = 0; i < count; i++) {
        const struct json_member *v = json_get(&parts[i].partial.header, "meta.seconds");
        if (v && v->kind == JSON_NUMBER) {
            seconds += v->number;
            timed++;
        }
    }
    if (timed == count)
        metadata_real(m, "seconds", seconds);
}

int command_merge(int argc, char **argv)
{
    double start = monotonic_seconds();
    struct parsed_args args;
    if (parse_arguments_or_help(CMD_MERGE, argc, argv, MAX_POSITIONAL, &args))
        return TL_EXIT_OK;
    if (args.positional_count == 0)
        tl_usage_error("merge needs the partial results to merge: tracklab merge PART.tlp... "
                       "--csv FILE (see 'tracklab merge --help')");
    struct render_outputs outputs = {args.value[OPT_EXR], args.value[OPT_CSV], args.value[OPT_PNG],
                                     args.value[OPT_PARTIAL], args.value[OPT_JSON]};
    if (!outputs.exr && !outputs.csv && !outputs.png && !outputs.partial && !outputs.json)
        tl_usage_error("merge writes nothing without --exr, --csv, --png, --partial or --json");
    for (int i = 0; i < args.positional_count; i++)
        output_plan_input("part", args.positional[i]);
    struct render_job plan = {.outputs = outputs};
    render_job_plan(&plan);

    int count = args.positional_count;
    struct part *parts = calloc((size_t)count, sizeof *parts);
    if (!parts)
        tl_runtime_error("out of memory");
    static struct run_definition run;
    for (int i = 0; i < count; i++) {
        parts[i].path = args.positional[i];
        char error[512];
        if (partial_read(parts[i].path, &parts[i].partial, error, sizeof error) != 0)
            tl_usage_error("merge: %s", error);
        if (i == 0)
            partial_run_definition(&parts[0].partial, parts[0].path, &run);
        const char *why = partial_mismatch(&parts[i].partial, &run);
        if (why)
            tl_usage_error("merge: %s does not belong with %s: %s", text_quoted(parts[i].path),
                           text_quoted(parts[0].path), why);
        struct run_definition part_run;
        partial_run_definition(&parts[i].partial, parts[i].path, &part_run);
        if (part_run.samples != run.samples)
            tl_usage_error("merge: %s belongs to a run of %llu samples, %s to one of %llu",
                           text_quoted(parts[i].path), (unsigned long long)part_run.samples,
                           text_quoted(parts[0].path), (unsigned long long)run.samples);
        parts[i].tile = part_run.tile;
        if (run.rays) /* an image run: the rays of every part's tile */
            partial_take_rays(&run, &part_run, parts[i].path);
        partial_run_free(&part_run);
    }
    qsort(parts, (size_t)count, sizeof *parts, by_tile_then_range);
    char gaps[1024];
    int per_tile =
        check_ranges(parts, count, args.value[OPT_ALLOW_GAPS] != NULL, gaps, sizeof gaps);
    run.tile = union_of(parts, count, per_tile);
    if (run.rays && tile_size(&run.tile) == plane_size(&run.plane))
        partial_check_image(&run, "merge: the parts");
    run.sample_begin = parts[0].partial.state.sample_begin;
    run.sample_end = parts[per_tile - 1].partial.state.next_sample;

    struct run_setup setup;
    run_setup_build(&setup, &run, 1);
    int width = run.tile.x1 - run.tile.x0;
    for (int i = 0; i < count; i++)
        for (int c = 0; c < parts[i].partial.count; c++) {
            uint32_t index = parts[i].partial.index[c];
            int ix = (int)(index % (uint32_t)run.plane.width) - run.tile.x0;
            int iy = (int)(index / (uint32_t)run.plane.width) - run.tile.y0;
            if ((int)(parts[i].partial.flags[c] & 1u) != setup.configs[iy * width + ix].use_double)
                tl_usage_error("merge: %s ran pixel (%d, %d) in another precision than this "
                               "tracklab would; it cannot be merged exactly",
                               text_quoted(parts[i].path), ix + run.tile.x0, iy + run.tile.y0);
        }
    check_snapshots(parts, count);
    const struct run_state *first = &parts[0].partial.state;
    struct run_state merged;
    run_state_init(&merged, setup.count, run.sample_begin, run.sample_end, first->snapshot_at,
                   first->snapshots_taken);
    merge_states(&merged, parts, count, per_tile, &run.tile, run.plane.width);
    merge_snapshots(&merged, parts, count, &run.tile, run.plane.width);

    struct moments *stats = malloc((size_t)setup.count * sizeof *stats);
    if (!stats)
        tl_runtime_error("out of memory");
    for (int i = 0; i < setup.count; i++)
        run_state_result(&merged, i, &stats[i]);
    struct result result;
    result_init(&result, &run, &setup, stats);
    copy_provenance(&result.metadata, parts, count);
    render_add_snapshots(&result, &merged);
    metadata_integer(&result.metadata, "merged_parts", count);
    if (gaps[0])
        metadata_text(&result.metadata, "sample_gaps", "%s", gaps);
    struct render_summary summary;
    memset(&summary, 0, sizeof summary);
    for (int i = 0; i < setup.count; i++) {
        summary.samples += stats[i].count + stats[i].nonfinite + stats[i].truncated;
        summary.lookups += stats[i].lookups;
        summary.crossings += stats[i].crossings;
    }
    render_write_outputs(&outputs, &result, &merged, &summary);
    int quiet = args.value[OPT_QUIET] != NULL;
    if (!quiet) {
        fprintf(stderr, "tracklab: merged %d parts (%d tiles x %d sample ranges)%s%s\n", count,
                count / per_tile, per_tile, gaps[0] ? ", gaps " : "", gaps);
        report_resources(start, summary.outputs);
    }
    result_free(&result);
    free(stats);
    run_state_free(&merged);
    run_setup_free(&setup);
    for (int i = 0; i < count; i++)
        partial_free(&parts[i].partial);
    free(parts);
    partial_run_free(&run);
    return TL_EXIT_OK;
}
