/* Definitions shared by the OpenCL kernels and the C host.
 *
 * Every header under kernels/ compiles both as OpenCL C 1.2 and as C11, so the host has a
 * scalar reference of exactly the algorithm the device runs. Types that cross the
 * host/device boundary use fixed-size scalars and explicit padding; no bool, size_t, enum
 * or vector types.
 *
 * Compile-time switches of the kernel (-D), each 0 or 1 unless said otherwise:
 *   TL_DOUBLE      per-sample arithmetic in double (else float)
 *   TL_ACCUMULATE  TL_ACCUMULATE_DOUBLE or TL_ACCUMULATE_FLOAT_FLOAT: how a chunk's sums
 *                  are kept (float-float needs no fp64, for devices without it)
 *   TL_LANES       samples in flight per work-item: 1, 4, 8 or 16 (the host uses 1)
 *   TL_SAMPLING    how the collision process is drawn (TL_SAMPLING_*)
 *   TL_ESTIMATOR_NAME  the estimator's name from estimators/list.h, as a C identifier */
#ifndef TL_COMMON_H
#define TL_COMMON_H

#define TL_ACCUMULATE_DOUBLE 0
#define TL_ACCUMULATE_FLOAT_FLOAT 1

#ifndef TL_DOUBLE
#define TL_DOUBLE 0
#endif
#ifndef TL_ACCUMULATE
#define TL_ACCUMULATE TL_ACCUMULATE_DOUBLE
#endif

#ifdef __OPENCL_VERSION__
#if TL_DOUBLE || TL_ACCUMULATE == TL_ACCUMULATE_DOUBLE
#define TL_FP64 1
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#else
#define TL_FP64 0
#endif
#define TL_GLOBAL __global
typedef uint tl_u32;
typedef ulong tl_u64;
#else
#include <stddef.h>
#include <stdint.h>
#define TL_FP64 1
#define TL_GLOBAL
typedef uint32_t tl_u32;
typedef uint64_t tl_u64;
#endif
#define TL_FUNC static inline

#define TL_CAT_(a, b) a##b
#define TL_CAT(a, b) TL_CAT_(a, b)

/* Samples are accumulated in chunks of this many, always starting at multiples of it. The
 * device returns each chunk's sums; the host merges chunks in one fixed tree (see
 * host/core/moments.h), so a result never depends on launch sizes or on how the samples
 * were split into runs. */
#define TL_CHUNK_SAMPLES 1024u

/* How the tentative collisions of a Poisson process of rate mubar on [0, 1) are drawn:
 * exponential steps, or a Poisson count of independent uniform points (the same process).
 * Estimators with their own point sequence (power series, ray marching) read TL_SAMPLING
 * as their own choice, TL_SAMPLING_OWN. */
#define TL_SAMPLING_TRACKING 0u
#define TL_SAMPLING_POISSON 1u
#define TL_SAMPLING_OWN 2u
#ifndef TL_SAMPLING
#define TL_SAMPLING TL_SAMPLING_TRACKING
#endif

/* Which coordinate an estimator's own points are read in on majorant segments
 * (tl_process.h): the majorant's depth, or the length of the ray's support (the segments
 * whose majorant is positive: empty space skipped, the rest at rate 1). Collisions always
 * walk the majorant. */
#define TL_WALK_MAJORANT 0u
#define TL_WALK_SUPPORT 1u

/* Random streams: the key is (seed, stream | purpose), the stream being an estimator's id.
 * Points and steps use the plain stream, the Poisson count and per-point decisions
 * (absorb or not, keep a term or not) their own, so that adding decisions to an estimator
 * never changes where its points fall. */
#define TL_PURPOSE_POINTS 0u
#define TL_PURPOSE_COUNT 0x80000000u
#define TL_PURPOSE_DECISIONS 0x40000000u

/* The parameters of one configuration, in the order of the estimator's descriptor, and the
 * shift its samples are summed about. Defined for float and for double kernels. */
#define TL_MAX_PARAMS 4
#define TL_DEFINE_CONFIG(name, real)                                                               \
    typedef struct {                                                                               \
        tl_u32 index;          /* in the whole plane: the random counter's first word */           \
        tl_u32 poisson_first;  /* this configuration's Poisson thresholds (TL_SAMPLING_POISSON) */ \
        tl_u32 poisson_pieces; /* the count is a sum of this many Poisson(mean / pieces) */        \
        tl_u32 max_points;     /* a sample that needs more points is stopped and counted */        \
        tl_u32 profile_first;  /* its profile's values in the profile buffer (tl_profile.h) */     \
        tl_u32 knot_count;     /* and that profile's knots */                                      \
        tl_u32 segment_count;  /* and its majorant segments (0: the constants in param) */         \
        tl_u32 reserved;       /* keeps param 16-byte aligned */                                   \
        real param[TL_MAX_PARAMS];                                                                 \
        real shift; /* the expected weight: samples are summed as weight - shift */                \
        real padding[3];                                                                           \
    } name;

TL_DEFINE_CONFIG(tl_config_f32, float)
#if TL_FP64
TL_DEFINE_CONFIG(tl_config_f64, double)
#endif

/* What the device returns for one chunk of one configuration: its counts, then the sums of
 * d, d^2, d^3, d^4 with d = weight - shift, in double or as float-float pairs. */
typedef struct {
    tl_u32 count;             /* samples with a finite weight */
    tl_u32 nonfinite;         /* samples whose weight was NaN or infinite (left out of the sums) */
    tl_u32 truncated;         /* samples stopped at max_points (left out of the sums) */
    tl_u32 complete;          /* 1: no loop of the work-item was cut short (see tl_estimate) */
    tl_u64 lookups;           /* extinction evaluations of every sample of the chunk */
    tl_u64 crossings;         /* segment ends their walks crossed (DDA steps; 0 without segments) */
    tl_u64 crossings_squared; /* the sum over samples of a sample's crossings squared */
} tl_chunk_counts;

typedef struct {
    tl_chunk_counts counts;
    float hi[4], lo[4];
} tl_chunk_ff;

#if TL_FP64
typedef struct {
    tl_chunk_counts counts;
    double sum[4];
} tl_chunk_f64;
#endif

/* The scalar arguments of a launch, passed by value. Configurations [config_first,
 * config_first + config_count) of the buffer each run chunks [0, chunk_count) starting at
 * sample_begin; samples at or past sample_end are not run (the run's last chunk may be
 * partial). Each chunk is `pieces` work-items along dimension 1, one per piece of the chunk
 * (tl_piece_samples); a configuration with fewer pieces leaves the rest empty. */
typedef struct {
    tl_u64 sample_begin; /* a multiple of TL_CHUNK_SAMPLES */
    tl_u64 sample_end;
    tl_u64 loop_budget; /* driver-loop rounds a work-item may run (tl_piece_samples) */
    tl_u32 config_first;
    tl_u32 config_count;
    tl_u32 chunk_count;
    tl_u32 pieces; /* work-items per chunk */
    tl_u32 seed;
    tl_u32 stream;
    tl_u32 profile_kind;
    tl_u32 loop_check; /* 2: the trips of the loop that tells whether any loop was cut */
    tl_u32 padding[2];
} tl_launch;

/* Some drivers cap the loop iterations of a work-item (Mesa's llvmpipe: 65535 in all, every
 * loop counting, and every loop after the cap cut short). On such a device a chunk is run
 * as pieces, each in its own work-item: the most samples, a power of two dividing the chunk,
 * whose rounds of the driver loop (a sample of at most max_points points takes at most
 * max_points / 4 + 2) stay within the budget the host derived from the cap. Elsewhere the
 * budget is unlimited and a chunk is one piece. Integer arithmetic, so the host and every
 * device agree; a configuration's pieces never depend on the launch it is in. */
TL_FUNC tl_u32 tl_piece_samples(tl_u32 max_points, tl_u64 loop_budget)
{
    tl_u64 rounds = (tl_u64)max_points / 4u + 2u;
    tl_u32 samples = TL_CHUNK_SAMPLES;
    while (samples > 1u && (tl_u64)samples * rounds > loop_budget)
        samples /= 2u;
    return samples;
}

/* The arguments of the tl_estimate kernel, by position. */
#define TL_ARG_CONFIGS 0
#define TL_ARG_PROFILE 1
#define TL_ARG_THRESHOLDS 2
#define TL_ARG_CHUNKS 3
#define TL_ARG_LAUNCH 4
#define TL_ARG_GRID 5 /* grid lookups' voxels (tl_profile.h); a dummy value otherwise */

#endif
