/* The kernels. tl_estimate runs, for every configuration of the launch and every piece of
 * it (dimension 0) and every chunk (dimension 1), those samples of the estimator and writes
 * their sums. The work-items of a work-group are configurations (a vector of them on CPU
 * drivers), and consecutive work-groups take the pieces of the same configurations: with
 * the piece index as a dimension of its own, llvmpipe ran half as fast, as if each of its
 * threads took a contiguous range of work-groups, most of them empty pieces.
 *
 * Compile-time constants (-D, see tl_common.h): TL_ESTIMATOR_NAME, TL_DOUBLE, TL_ACCUMULATE,
 * TL_LANES, TL_SAMPLING. An unknown estimator name does not compile. */
#ifdef TL_TEST_BROKEN_KERNEL
#error "a broken kernel, as the test hook TRACKLAB_TEST_BROKEN_KERNEL asked"
#endif
#include "tl_common.h"

/* The rounds a loop of `trips` rounds runs. Where a driver caps a work-item's loop
 * iterations, every loop after the cap is cut short, so such a loop run last comes up short
 * exactly when some loop before it may have been cut. Volatile, so that the compiler
 * neither unrolls nor folds it. */
TL_FUNC tl_u32 tl_loops_run(tl_u32 trips)
{
    volatile tl_u32 rounds = 0u;
    for (tl_u32 i = 0; i < trips; i++)
        rounds = rounds + 1u;
    return rounds;
}

/* How many rounds of a loop of io[0] rounds one work-item runs, into io[0]: fewer where the
 * driver caps a work-item's loop iterations (the host sizes pieces of chunks from it). */
__kernel void tl_loop_probe(__global tl_u32 *io)
{
    io[0] = tl_loops_run(io[0]);
}

/* Built with -DTL_LOOP_PROBE_ONLY, the program is the probe alone: one small program per
 * device, where in every estimator's own program PoCL compiled the probe once more. With
 * -DTL_CEILING_ONLY (and the variant's precision, sums and lanes, no estimator) it is bench's
 * ceiling alone, one program for every estimator: in every estimator's program, keeping the
 * program (host/cl/program_cache.h) compiled it too. */
#if defined(TL_CEILING_ONLY)
#include "tl_ceiling.h"
#elif defined(TL_TEST_KERNELS)
/* The tests' kernels, a program of their own (-DTL_TEST_KERNELS, tests/device_test.h), with the
 * headers every estimator's program has but no estimator: a program's first keeping
 * (host/cl/program_cache.h) compiles every kernel in it, and the driver was most of that. */
#include "tl_estimators.h"

/* The device's view of the shared structs' layout, for a test to compare with the host's. */
#define TL_OFFSET(object, field) ((tl_u32)((char *)&(object).field - (char *)&(object)))

__kernel void tl_layout(__global tl_u32 *out)
{
    tl_config c;
    tl_chunk k;
    tl_launch l;
    out[0] = (tl_u32)sizeof(tl_config);
    out[1] = TL_OFFSET(c, index);
    out[2] = TL_OFFSET(c, max_points);
    out[3] = TL_OFFSET(c, param);
    out[4] = TL_OFFSET(c, shift);
    out[5] = (tl_u32)sizeof(tl_chunk);
    out[6] = TL_OFFSET(k, counts.count);
    out[7] = TL_OFFSET(k, counts.truncated);
    out[8] = TL_OFFSET(k, counts.lookups);
#if TL_ACCUMULATE == TL_ACCUMULATE_DOUBLE
    out[9] = TL_OFFSET(k, sum);
#else
    out[9] = TL_OFFSET(k, hi);
#endif
    out[10] = (tl_u32)sizeof(tl_launch);
    out[11] = TL_OFFSET(l, sample_end);
    out[12] = TL_OFFSET(l, config_count);
    out[13] = TL_OFFSET(l, profile_kind);
    out[14] = TL_OFFSET(l, loop_budget);
    out[15] = TL_OFFSET(l, loop_check);
    out[16] = TL_OFFSET(k, counts.complete);
    out[17] = TL_OFFSET(c, profile_first);
    out[18] = TL_OFFSET(k, counts.crossings_squared);
}

/* Philox on lanes for a test: work-item i, lane l computes counter (i, i * TL_LANES + l,
 * ~i, l) with key (k0, k1) and writes the four words to out[4 * (i * TL_LANES + l) + w]. */
__kernel void tl_philox_check(__global tl_u32 *out, tl_u32 k0, tl_u32 k1)
{
    tl_u32 i = (tl_u32)get_global_id(0);
    tl_vuint words[4] = {i, i * TL_LANES + TL_LANE_INDEX, ~i, TL_LANE_INDEX};
    tl_philox_lanes(words, k0, k1);
    tl_u32 w[4][TL_LANES];
    for (int j = 0; j < 4; j++)
        TL_VSTORE(words[j], w[j]);
    for (int l = 0; l < TL_LANES; l++)
        for (int j = 0; j < 4; j++)
            out[4 * (i * TL_LANES + l) + j] = w[j][l];
}

/* The grid lookup for a test: out[i] is the value of the grid (by its filter) at box coordinates
 * points[3i .. 3i + 2]. */
__kernel void tl_grid_check(__global const float *grid, __global const tl_real *points,
                            __global tl_real *out)
{
    size_t i = get_global_id(0);
    tl_real p[3] = {points[3 * i], points[3 * i + 1], points[3 * i + 2]};
    out[i] = tl_grid_value(grid, p);
}

/* The chunk accumulator on given weights, for a test: lane l of the one work-item adds
 * weights l, l + TL_LANES, ... (count of them) about shift, and the chunk is written. */
__kernel void tl_accumulate_check(__global const tl_real *weights, tl_u32 count, tl_real shift,
                                  __global tl_chunk *out)
{
    tl_lane_totals totals;
    tl_lane_totals_clear(&totals);
    for (tl_u32 i = 0; i < count; i += TL_LANES) {
        tl_real w[TL_LANES];
        tl_u32 take[TL_LANES];
        for (int l = 0; l < TL_LANES; l++) {
            take[l] = i + (tl_u32)l < count;
            w[l] = take[l] ? weights[i + (tl_u32)l] : (tl_real)0;
        }
        tl_vmask lanes = TL_RMASK(TL_MASK(TL_VLOAD(take) != 0u));
        tl_lane_totals_add(&totals, lanes, TL_VLOAD(w), shift, (tl_vuint)0u, (tl_vmask)0);
    }
    tl_lane_totals_write(&totals, out);
}
#elif !defined(TL_LOOP_PROBE_ONLY)
#include "tl_estimators.h"

#define TL_DRIVER_NAME TL_ESTIMATOR_NAME
#include "tl_driver.h"

/* Argument order: TL_ARG_* in tl_common.h. */
__kernel void tl_estimate(__global const tl_config *configs, __global const tl_real *profile_data,
                          __global const tl_u32 *thresholds, __global tl_chunk *chunks,
                          tl_launch launch, __global const float *grid)
{
    /* Work-group g of dimension 0 holds piece g % pieces of configurations from
     * (g / pieces) * local size on, one per work-item. */
    tl_u32 group = (tl_u32)get_group_id(0), width = (tl_u32)get_local_size(0);
    tl_u32 piece = group % launch.pieces, k = (tl_u32)get_global_id(1);
    tl_u32 c = group / launch.pieces * width + (tl_u32)get_local_id(0);
    if (c >= launch.config_count || k >= launch.chunk_count)
        return;
    const __global tl_config *config = &configs[launch.config_first + c];
    tl_profile profile =
        tl_profile_at(launch.profile_kind, config->knot_count, config->segment_count,
                      profile_data + config->profile_first, grid);
    tl_u32 piece_samples = tl_piece_samples(config->max_points, launch.loop_budget);
    /* Pieces past this configuration's last run no samples: an empty record. */
    tl_u64 begin =
        launch.sample_begin + (tl_u64)k * TL_CHUNK_SAMPLES + (tl_u64)piece * piece_samples;
    tl_u64 rest = launch.sample_end > begin && piece < TL_CHUNK_SAMPLES / piece_samples
                      ? launch.sample_end - begin
                      : 0u;
    tl_u32 size = rest < piece_samples ? (tl_u32)rest : piece_samples;
    __global tl_chunk *out = &chunks[((size_t)c * launch.chunk_count + k) * launch.pieces + piece];
    TL_E(run_chunk)
    (out, config, &profile, thresholds, launch.seed, launch.stream, TL_SAMPLING, begin, size);
    out->counts.complete = tl_loops_run(launch.loop_check) == launch.loop_check;
}


#endif /* TL_CEILING_ONLY, TL_TEST_KERNELS, TL_LOOP_PROBE_ONLY */
