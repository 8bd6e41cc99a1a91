#define _DEFAULT_SOURCE /* mkstemps */
/* Structure-aware libFuzzer harness for the partial-result reader and merge: the input is a
 * list of edits (tests/fuzz/tlp_edit.h) applied to a valid partial made here at start-up (a
 * tile of a 4x4 spike plane of 5000 samples with two snapshots and a tail, or of a 4x4 image
 * of the sphere on a majorant grid, whose rays get edits of their own); saving fixes the header
 * length and the CRC, so the edits reach the checks of every field instead of stopping at
 * the checksum. Every edited file must merge (with the seed's other tile beside it) or be
 * refused with a message; a crash, a hang or a sanitizer report is a bug. Run with
 * -detect_leaks=0 (refusals longjmp out, see fuzz_profile.c). */
#include "cli/arguments.h"
#include "cli/commands.h"
#include "cli/option_table.h"
#include "cli/run_request.h"
#include "core/fail.h"
#include "core/result.h"
#include "io/output_files.h"
#include "io/partial.h"
#include "tlp_edit.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The plane's two tiles, then an image run's (format version 2, with its rays): a seed's
 * other tile is seeds[which ^ 1]. */
static struct tlp seeds[4];
static char other_tile[64], output[64];

/* A partial of tile rows y0:y1 of the seed run (a plane, or a 4x4 image of the sphere on a
 * majorant grid), with synthetic but consistent records. */
static void make_seed(int image, int y0, int y1, const char *path)
{
    char tile[32];
    snprintf(tile, sizeof tile, "0:4,%d:%d", y0, y1);
    char *plane[] = {"render", "--profile", "spike", "--transmittance", "0.05", "--size",
                     "4x4",    "--samples", "5000",  "--seed",          "3",    "--tile",
                     tile,     NULL};
    char *view[] = {"render", "--volume",  "sphere", "--majorant-grid", "2", "--size",
                    "4x4",    "--samples", "5000",   "--seed",          "3", "--tile",
                    tile,     NULL};
    char **argv = image ? view : plane;
    static struct parsed_args args;
    static struct run_request request;
    parse_arguments(CMD_RENDER, (int)(sizeof plane / sizeof plane[0]) - 1, argv, 0, &args);
    struct run_defaults defaults = {"rrt", "bump", 0.25, 4096, 0, 0};
    run_request_build(&request, &args, &defaults);
    struct run_setup setup;
    run_setup_build(&setup, &request.run, 1);
    const uint64_t snapshots[] = {1024, 2048};
    struct run_state state;
    run_state_init(&state, setup.count, 0, 5000, snapshots, 2);
    struct moments *round = calloc((size_t)setup.count, sizeof *round);
    while (state.next_sample < state.sample_end) {
        uint64_t samples = state.sample_end - state.next_sample;
        samples = samples < TL_CHUNK_SAMPLES ? samples : TL_CHUNK_SAMPLES;
        for (int i = 0; i < setup.count; i++)
            round[i] = (struct moments){.count = samples - 3,
                                        .lookups = 40 * samples,
                                        .nonfinite = 2,
                                        .truncated = 1,
                                        .mean = 0.05 + 0.001 * i,
                                        .m2 = 0.01 * (double)samples,
                                        .m3 = 1e-4,
                                        .m4 = 1e-3 * (double)samples};
        run_state_push(&state, round, 1);
    }
    struct result result;
    result_init(&result, &request.run, &setup, NULL);
    if (partial_write(path, &request.run, &setup, &state, &result.metadata) != 0)
        abort();
    result_free(&result);
    free(round);
    run_state_free(&state);
    run_setup_free(&setup);
    run_request_free(&request);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    snprintf(other_tile, sizeof other_tile, "/tmp/tracklab-fuzz-tile-%d.tlp", (int)getpid());
    snprintf(output, sizeof output, "/tmp/tracklab-fuzz-out-%d.tlp", (int)getpid());
    for (int k = 0; k < 4; k++) {
        make_seed(k / 2, k % 2 ? 2 : 0, k % 2 ? 4 : 2, other_tile);
        if (tlp_load(&seeds[k], other_tile) != 0)
            abort();
    }
    return 0;
}

static const char *const KEYS[] = {"count",          "knot_count",
                                   "slot_count",     "has_tail",
                                   "tail_chunk",     "sample_begin",
                                   "sample_end",     "sample_target",
                                   "samples",        "block_levels",
                                   "block_indices",  "snapshots",
                                   "width",          "height",
                                   "x_lo",           "x_hi",
                                   "y_lo",           "y_hi",
                                   "has_y",          "tile",
                                   "params",         "seed",
                                   "stream",         "precision",
                                   "profile_scale",  "target_transmittance",
                                   "estimator",      "estimator_id",
                                   "sampling",       "profile_kind",
                                   "profile",        "made_by",
                                   "record_bytes",   "medium",
                                   "volume",         "view",
                                   "density_scale",  "majorant_grid",
                                   "majorant_scale", "control",
                                   "empty_rays",     "rays_digest",
                                   "ray_values",     "profile_hash"};
static const char *const VALUES[] = {"-1",
                                     "0",
                                     "1",
                                     "2",
                                     "3",
                                     "7",
                                     "8",
                                     "16",
                                     "1024",
                                     "2048",
                                     "4096",
                                     "4904",
                                     "5000",
                                     "5001",
                                     "1e12",
                                     "-1e308",
                                     "1e308",
                                     "281474976710656",
                                     "281474976710657",
                                     "4294967296",
                                     "null",
                                     "1.5",
                                     "true",
                                     "false",
                                     "\"\"",
                                     "\"float\"",
                                     "\"table\"",
                                     "\"rrt\"",
                                     "[]",
                                     "[0]",
                                     "[2,0]",
                                     "[12,1]",
                                     "[1024,2048]",
                                     "[2048,1024]",
                                     "[0,4,0,2]",
                                     "[-2,2,0,4]",
                                     "[0,4,2,4]",
                                     "[0,4,0,4]",
                                     "[0,1e12,0,2]",
                                     "[1,1,1]",
                                     "0.05",
                                     "1e-300",
                                     "\"image\"",
                                     "\"+z\"",
                                     "\"none\"",
                                     "\"mean\"",
                                     "\"0123456789abcdef\"",
                                     "500",
                                     "12"};
static const uint64_t NUMBERS[] = {0,
                                   1,
                                   2,
                                   3,
                                   4,
                                   15,
                                   16,
                                   17,
                                   1023,
                                   1024,
                                   1025,
                                   904,
                                   4096,
                                   5000,
                                   UINT32_MAX,
                                   UINT64_MAX,
                                   UINT64_C(1) << 63};

static uint8_t next(const uint8_t **data, size_t *size)
{
    if (*size == 0)
        return 0;
    (*size)--;
    return *(*data)++;
}

static void edit(struct tlp *t, const uint8_t **data, size_t *size)
{
    uint8_t op = next(data, size) % 8, a = next(data, size), b = next(data, size);
    int count = 8, slots = 2; /* the seed tiles: 8 configurations, one block (and beyond) */
    enum tlp_field field = (enum tlp_field)(b % 8);
    uint64_t number = NUMBERS[a % (sizeof NUMBERS / sizeof NUMBERS[0])];
    double real = (double[]){NAN, -1.0, INFINITY, -INFINITY, 0.0, 1e308, -0.0, 5e-324}[a % 8];
    switch (op) {
    case 0:
        tlp_set_member(t, KEYS[a % (sizeof KEYS / sizeof KEYS[0])],
                       VALUES[b % (sizeof VALUES / sizeof VALUES[0])]);
        break;
    case 1:
        tlp_put_u32(t, tlp_index_at(t, b % count) + (a & 1) * 4, (uint32_t)number);
        break;
    case 2:
        if (field <= TLP_TRUNCATED)
            tlp_put_u64(t, tlp_block_at(t, a % count, a / count % slots, field), number);
        else
            tlp_put_f64(t, tlp_block_at(t, a % count, a / count % slots, field), real);
        break;
    case 3:
        if (field <= TLP_TRUNCATED)
            tlp_put_u64(t,
                        a & 1 ? tlp_tail_at(t, b % count, field)
                              : tlp_snapshot_at(t, a / 2 % 2, b % count, field),
                        number);
        else
            tlp_put_f64(t,
                        a & 1 ? tlp_tail_at(t, b % count, field)
                              : tlp_snapshot_at(t, a / 2 % 2, b % count, field),
                        real);
        break;
    case 6: /* an image's rays: a knot or segment count */
        tlp_put_u32(t, tlp_ray_counts_at(t, b % count) + (a & 1) * 4, (uint32_t)number);
        break;
    case 7: { /* an image's rays: one of a ray's first 16 values */
        uint32_t knots, segments;
        tlp_put_f64(t, tlp_ray_at(t, b % count, &knots, &segments) + (size_t)(a / 8 % 16) * 8,
                    b & 1 ? real : (double)(a % 5) * 0.25);
        break;
    }
    case 4:
        if (t->body_length > 0)
            t->body[((size_t)a << 8 | b) % t->body_length] ^= (uint8_t)(1u << (a % 8));
        break;
    default:
        tlp_insert(t, ((size_t)a << 8 | b) % (t->body_length + 1), (size_t)(a % 2 ? 64 : 8));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 256)
        return 0;
    uint8_t which = next(&data, &size) % 4;
    struct tlp t;
    size_t length;
    unsigned char *bytes = tlp_bytes(&seeds[which], &length);
    if (!bytes || tlp_parse(&t, bytes, length) != 0)
        abort();
    free(bytes);
    for (int k = 0; k < 16 && size > 0; k++)
        edit(&t, &data, &size);
    char path[] = "/tmp/tracklab-fuzz-XXXXXX.tlp";
    int fd = mkstemps(path, 4);
    if (fd < 0) {
        tlp_free(&t);
        return 0;
    }
    close(fd);
    tlp_save(&t, path);
    tlp_free(&t);
    /* The other tile is the seed's own; merged, the pair must fill the plane or be refused. */
    if (tlp_save(&seeds[which ^ 1], other_tile) != 0)
        abort();
    char *argv[] = {"merge", "--quiet", path, other_tile, "--partial", output, NULL};
    jmp_buf refused;
    if (setjmp(refused) == 0) {
        tl_fail_catch(&refused);
        command_merge((int)(sizeof argv / sizeof argv[0]) - 1, argv);
    }
    tl_fail_catch(NULL);
    outputs_discard();
    unlink(path);
    unlink(output);
    return 0;
}
