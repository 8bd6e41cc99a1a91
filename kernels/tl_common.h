/* Definitions shared by the OpenCL kernels and the C host.
 *
 * Every header under kernels/ compiles both as OpenCL C 1.2 and as C11, so the host has a
 * scalar reference of exactly the algorithm the device runs. Types that cross the
 * host/device boundary use fixed-size scalars and explicit padding; no bool, size_t, enum
 * or vector types. */
#ifndef TL_COMMON_H
#define TL_COMMON_H

#ifdef __OPENCL_VERSION__
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#define TL_GLOBAL __global
#define TL_FUNC static inline
typedef uint tl_u32;
typedef ulong tl_u64;
#define TL_LOG(x) log(x)
#define TL_EXP(x) exp(x)
#define TL_COS(x) cos(x)
#define TL_ISFINITE(x) isfinite(x)
#else
#include <math.h>
#include <stdint.h>
#define TL_GLOBAL
#define TL_FUNC static inline
typedef uint32_t tl_u32;
typedef uint64_t tl_u64;
#define TL_LOG(x) logf(x)
#define TL_EXP(x) expf(x)
#define TL_COS(x) cosf(x)
#define TL_ISFINITE(x) isfinite(x)
#endif

/* Samples are accumulated in chunks of this many, always starting at multiples of it, and
 * each chunk is merged into the running statistics in order. Launches cover whole chunks,
 * so a result never depends on how many chunks a launch (a batch) holds. */
#define TL_CHUNK_SAMPLES 1024u

/* Estimator ids, passed to the kernel as -DTL_ESTIMATOR and used as the random stream. */
#define TL_ESTIMATOR_RRT 1u

/* How tentative collisions are drawn (-DTL_SAMPLING): exponential steps of rate mubar, or
 * a Poisson(mubar) count of independent uniform points. Both are the same Poisson process,
 * so the estimator has the same distribution. */
#define TL_SAMPLING_TRACKING 0u
#define TL_SAMPLING_POISSON 1u

/* The Poisson count draws its uniforms from its own stream: key (seed, stream | this). */
#define TL_COUNT_STREAM 0x80000000u

/* A Poisson count is drawn by inversion in pieces of mean at most this, which keeps
 * exp(-mean) and the sum of the CDF far from the ends of the double range. */
#define TL_POISSON_PIECE_MEAN 64.0f

/* One configuration of the estimator. weight_scale is exp(-mu_c * d), computed in double on
 * the host because it is common to every sample of the configuration. */
typedef struct {
    double weight_scale;
    float mubar;
    float mu_c;
} tl_config;

/* Running statistics of one configuration, merged chunk by chunk (Chan, Golub, LeVeque). */
typedef struct {
    tl_u64 count;     /* finite samples */
    tl_u64 lookups;   /* extinction evaluations over all samples */
    tl_u64 nonfinite; /* samples dropped because their value was NaN or infinite */
    tl_u64 padding;
    double mean;
    double m2; /* sum of squared deviations from the mean */
} tl_stats;

#endif
