/* The statistics' arithmetic: Pebay's pairwise merge against a two-pass computation, chunk
 * sums to moments, and the block tree: any chunk-aligned split of a run, merged block by
 * block, and any run resumed from its state, give the same bits as the run in one piece. */
#include "check.h"
#include "core/moments.h"
#include "core/run_state.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double next_value(uint64_t *state) /* a heavy-ish tail: 1 / (uniform) */
{
    *state = *state * 6364136223846793005u + 1442695040888963407u;
    double u = ((*state >> 11) + 1.0) * (1.0 / 9007199254740992.0);
    return 0.25 + 0.01 / u;
}

/* A chunk's record of values[0..n) the way the kernel and host make them: sums about shift. */
static struct moments chunk_of(const double *values, int n, double shift)
{
    double sums[4] = {0, 0, 0, 0};
    for (int i = 0; i < n; i++) {
        double d = values[i] - shift;
        sums[0] += d, sums[1] += d * d, sums[2] += d * d * d, sums[3] += d * d * d * d;
    }
    struct moments m;
    tl_chunk_counts counts = {.count = (tl_u32)n,
                              .lookups = (tl_u64)(3 * n),
                              .crossings = (tl_u64)(2 * n),
                              .crossings_squared = (tl_u64)(5 * n)};
    moments_from_sums(&m, &counts, sums, shift, 1.0);
    return m;
}

static void two_pass(const double *v, int n, double out[4])
{
    double mean = 0.0;
    for (int i = 0; i < n; i++)
        mean += v[i];
    mean /= n;
    out[0] = mean, out[1] = out[2] = out[3] = 0.0;
    for (int i = 0; i < n; i++) {
        double d = v[i] - mean;
        out[1] += d * d, out[2] += d * d * d, out[3] += d * d * d * d;
    }
}

static void test_pairwise_merge(void)
{
    enum { N = 1 << 14 };
    static double v[N];
    uint64_t state = 7;
    for (int i = 0; i < N; i++)
        v[i] = next_value(&state);
    double want[4];
    two_pass(v, N, want);
    struct moments all = chunk_of(v, 0, 0.25);
    for (int at = 0; at < N; at += 1000) { /* uneven pieces, merged left to right */
        int n = N - at < 1000 ? N - at : 1000;
        struct moments piece = chunk_of(v + at, n, 0.25);
        moments_merge(&all, &piece);
    }
    CHECK(all.count == N && all.lookups == 3u * N, "counts %llu, lookups %llu",
          (unsigned long long)all.count, (unsigned long long)all.lookups);
    CHECK(all.crossings == 2u * N && all.crossings_squared == 5u * N,
          "crossings %llu, their squares %llu", (unsigned long long)all.crossings,
          (unsigned long long)all.crossings_squared);
    CHECK_CLOSE(all.mean, want[0], 1e-13);
    CHECK_CLOSE(all.m2, want[1], 1e-11);
    CHECK_CLOSE(all.m3, want[2], 1e-9);
    CHECK_CLOSE(all.m4, want[3], 1e-9);
    struct moments empty = {0};
    struct moments copy = all;
    moments_merge(&copy, &empty);
    CHECK(memcmp(&copy, &all, sizeof all) == 0, "merging nothing changes nothing");
}

/* The records of chunks [first, end) of a synthetic run, chunk c from its own values. */
static void chunk_records(uint64_t first, uint64_t end, struct moments *out)
{
    for (uint64_t c = first; c < end; c++) {
        double values[64];
        uint64_t state = 1000 + c;
        for (int i = 0; i < 64; i++)
            values[i] = next_value(&state);
        out[c - first] = chunk_of(values, 64, 0.25);
    }
}

/* One configuration through run_state, chunks [0, chunks). */
static void run_in_one(uint64_t chunks, struct moments *result)
{
    struct run_state s;
    run_state_init(&s, 1, 0, chunks * TL_CHUNK_SAMPLES, NULL, 0);
    struct moments *records = malloc(chunks * sizeof *records);
    chunk_records(0, chunks, records);
    run_state_push(&s, records, (int)chunks);
    run_state_result(&s, 0, result);
    free(records);
    run_state_free(&s);
}

/* Parts [cut_k, cut_k+1), each its own state, then their blocks pushed into one. */
static void run_in_parts(const uint64_t *cuts, int parts, struct moments *result)
{
    uint64_t end = cuts[parts];
    struct run_state merged;
    run_state_init(&merged, 1, 0, end * TL_CHUNK_SAMPLES, NULL, 0);
    for (int p = 0; p < parts; p++) {
        struct run_state part;
        run_state_init(&part, 1, cuts[p] * TL_CHUNK_SAMPLES, cuts[p + 1] * TL_CHUNK_SAMPLES, NULL,
                       0);
        int chunks = (int)(cuts[p + 1] - cuts[p]);
        struct moments *records = malloc((size_t)chunks * sizeof *records);
        chunk_records(cuts[p], cuts[p + 1], records);
        run_state_push(&part, records, chunks);
        for (int b = 0; b < part.shape.count; b++) {
            block_stats_push(merged.blocks, &merged.shape, part.shape.level[b], part.shape.index[b],
                             &part.blocks[b]);
            block_shape_push(&merged.shape, part.shape.level[b], part.shape.index[b]);
        }
        free(records);
        run_state_free(&part);
    }
    run_state_result(&merged, 0, result);
    run_state_free(&merged);
}

static void test_splits_are_exact(void)
{
    struct moments whole, split;
    run_in_one(37, &whole);
    uint64_t cut_sets[][5] = {{0, 37}, {0, 16, 37}, {0, 1, 2, 37}, {0, 5, 13, 30, 37}, {0, 36, 37}};
    int part_counts[] = {1, 2, 3, 4, 2};
    for (int k = 0; k < 5; k++) {
        run_in_parts(cut_sets[k], part_counts[k], &split);
        CHECK(memcmp(&whole, &split, sizeof whole) == 0,
              "split %d: mean %.17g vs %.17g, m2 %.17g vs %.17g", k, split.mean, whole.mean,
              split.m2, whole.m2);
    }
}

static void test_resume_is_exact(void)
{
    struct moments whole, resumed;
    run_in_one(21, &whole);
    struct run_state first, second;
    run_state_init(&first, 1, 0, 9 * TL_CHUNK_SAMPLES, NULL, 0);
    struct moments records[21];
    chunk_records(0, 21, records);
    run_state_push(&first, records, 9);
    run_state_continue(&second, &first, 21 * TL_CHUNK_SAMPLES, NULL, 0);
    CHECK(second.next_sample == 9 * TL_CHUNK_SAMPLES, "resumes at %llu",
          (unsigned long long)second.next_sample);
    run_state_push(&second, records + 9, 12);
    run_state_result(&second, 0, &resumed);
    CHECK(memcmp(&whole, &resumed, sizeof whole) == 0, "resumed mean %.17g vs %.17g", resumed.mean,
          whole.mean);
    run_state_free(&first);
    run_state_free(&second);
}

/* A partial last chunk is kept as the tail, and dropped (run again whole) when a resumed
 * run goes further. */
static void test_tail(void)
{
    struct run_state s, longer;
    run_state_init(&s, 1, 0, 2 * TL_CHUNK_SAMPLES + 100, NULL, 0);
    struct moments records[3];
    chunk_records(0, 3, records);
    run_state_push(&s, records, 3);
    CHECK(s.shape.has_tail && s.shape.tail_chunk == 2 && s.next_sample == s.sample_end,
          "tail of chunk %llu", (unsigned long long)s.shape.tail_chunk);
    run_state_continue(&longer, &s, 4 * TL_CHUNK_SAMPLES, NULL, 0);
    CHECK(!longer.shape.has_tail && longer.next_sample == 2 * TL_CHUNK_SAMPLES,
          "the tail is dropped: resume at %llu", (unsigned long long)longer.next_sample);
    run_state_free(&s);
    run_state_free(&longer);
}

/* Snapshots are prefixes: the statistics at N equal a run of N samples. */
static void test_snapshots(void)
{
    uint64_t at[2] = {4 * TL_CHUNK_SAMPLES, 8 * TL_CHUNK_SAMPLES};
    struct run_state s;
    run_state_init(&s, 1, 0, 13 * TL_CHUNK_SAMPLES, at, 2);
    struct moments records[13], short_run;
    chunk_records(0, 13, records);
    run_state_push(&s, records, 13);
    CHECK(s.snapshots_taken == 2, "%d snapshots", s.snapshots_taken);
    run_in_one(8, &short_run);
    CHECK(memcmp(&s.snapshots[1], &short_run, sizeof short_run) == 0,
          "snapshot at 8 chunks equals an 8-chunk run");
    run_state_free(&s);
}

/* The paired comparison of two runs of the same random numbers: values rounded within the
 * bound agree; one sample that took another path agrees only where a flip is allowed; a
 * bias of 1e-5 on every value, far below one flip's allowance, is beyond rounding. */
static void test_paired_ratio(void)
{
    enum { N = 4096 };
    static double exact[N], rounded[N], flipped[N], biased[N];
    uint64_t state = 7;
    const double rounding = 1e-7;
    for (int i = 0; i < N; i++) {
        state = state * 6364136223846793005u + 1442695040888963407u;
        exact[i] = 0.5 + (double)(state >> 11) * (1.0 / 9007199254740992.0); /* in [0.5, 1.5) */
        rounded[i] = exact[i] * (1.0 + rounding * 0.99); /* the worst case: all off one way */
        flipped[i] = rounded[i];
        biased[i] = exact[i] * (1.0 + 1e-5);
    }
    flipped[N / 2] = 2.0 * exact[N / 2] + 3.0; /* its path went on */
    struct moments a = chunk_of(exact, N, 0.25), b = chunk_of(rounded, N, 0.25),
                   f = chunk_of(flipped, N, 0.25), c = chunk_of(biased, N, 0.25);
    double same = moments_paired_ratio(&a, &b, rounding, 0.0);
    CHECK(same <= 1.0, "rounded within the bound: ratio %.3g", same);
    CHECK(moments_paired_ratio(&a, &a, 0.0, 0.0) == 0.0, "identical runs: ratio 0");
    double strict = moments_paired_ratio(&a, &f, rounding, 0.0);
    double allowed = moments_paired_ratio(&a, &f, rounding, 1.0);
    CHECK(strict > 1.0 && allowed <= 1.0,
          "one flipped sample: ratio %.3g without a flip, %.3g with", strict, allowed);
    double bias = moments_paired_ratio(&a, &c, rounding, 0.0);
    CHECK(bias > 1.0, "a bias of 1e-5 beyond rounding of 1e-7: ratio %.3g", bias);
    struct moments empty = {0};
    CHECK(isnan(moments_paired_ratio(&a, &empty, rounding, 0.0)), "no samples: NaN");
}

int main(void)
{
    test_pairwise_merge();
    test_splits_are_exact();
    test_resume_is_exact();
    test_tail();
    test_snapshots();
    test_paired_ratio();
    return check_summary();
}
