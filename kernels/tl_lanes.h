/* SIMD lanes for the device: TL_LANES samples of one configuration advance together in
 * OpenCL vector types, so a CPU driver such as PoCL keeps its vector units busy (a loop
 * whose trip count differs per work-item is not vectorised across work-items).
 * TL_LANES is 1, 4, 8 or 16; with 1 the types are scalars (GPUs, where work-items are the
 * lanes). Masks are -1 (true) or 0 in both cases: tl_vint for 32-bit lanes (TL_MASK),
 * tl_vlong for doubles (TL_DMASK); TL_ONES(mask) is 1 where true, for counting. Device
 * only, apart from the Philox definition. */
#ifndef TL_LANES_H
#define TL_LANES_H

#include "tl_rng.h"

/* Philox4x32-10 on lanes: the same function as Random123's philox4x32 (a test checks
 * them against each other), applied to a vector of counters. */
#define TL_DEFINE_PHILOX(function, word, MUL_HI)                                                   \
    TL_FUNC void function(word c[4], tl_u32 k0, tl_u32 k1)                                         \
    {                                                                                              \
        for (int round = 0; round < 10; round++) {                                                 \
            word hi0 = MUL_HI((word)PHILOX_M4x32_0, c[0]), lo0 = (word)PHILOX_M4x32_0 * c[0];      \
            word hi1 = MUL_HI((word)PHILOX_M4x32_1, c[2]), lo1 = (word)PHILOX_M4x32_1 * c[2];      \
            c[0] = hi1 ^ c[1] ^ k0;                                                                \
            c[1] = lo1;                                                                            \
            c[2] = hi0 ^ c[3] ^ k1;                                                                \
            c[3] = lo0;                                                                            \
            k0 += PHILOX_W32_0;                                                                    \
            k1 += PHILOX_W32_1;                                                                    \
        }                                                                                          \
    }

#ifdef __OPENCL_VERSION__

#ifndef TL_LANES
#define TL_LANES 16
#endif

#define TL_CAT_(a, b) a##b
#define TL_CAT(a, b) TL_CAT_(a, b)

#if TL_LANES == 1
typedef float tl_vfloat;
typedef uint tl_vuint;
typedef int tl_vint;
typedef double tl_vdouble;
#define TL_MASK(condition) (-(int)(condition))
#define TL_ANY(mask) ((mask) != 0)
typedef long tl_vlong;
#define TL_DMASK(condition) (-(long)(condition))
#define TL_TO_DOUBLE(v) ((double)(v))
#define TL_TO_FLOAT(v) ((float)(v))
#define TL_TO_LONG_MASK(m) ((long)(m))
#define TL_TO_INT_MASK(m) ((int)(m))
#define TL_ONES(m) ((uint)(m)&1u)
#define TL_LANE_INDEX ((tl_vuint)0)
#define TL_VSTORE(v, p) (*(p) = (v))
#define TL_VLOAD(p) (*(p))
#else
typedef TL_CAT(float, TL_LANES) tl_vfloat;
typedef TL_CAT(uint, TL_LANES) tl_vuint;
typedef TL_CAT(int, TL_LANES) tl_vint;
typedef TL_CAT(double, TL_LANES) tl_vdouble;
typedef TL_CAT(long, TL_LANES) tl_vlong;
#define TL_MASK(condition) (condition)
#define TL_DMASK(condition) (condition)
#define TL_ANY(mask) any(mask)
#define TL_TO_DOUBLE(v) TL_CAT(convert_double, TL_LANES)(v)
#define TL_TO_FLOAT(v) TL_CAT(convert_float, TL_LANES)(v)
#define TL_TO_LONG_MASK(m) TL_CAT(convert_long, TL_LANES)(m)
#define TL_TO_INT_MASK(m) TL_CAT(convert_int, TL_LANES)(m)
#define TL_ONES(m) (TL_CAT(as_uint, TL_LANES)(m) & 1u)
#define TL_VSTORE(v, p) TL_CAT(vstore, TL_LANES)((v), 0, (p))
#define TL_VLOAD(p) TL_CAT(vload, TL_LANES)(0, (p))
#if TL_LANES == 4
#define TL_LANE_INDEX ((tl_vuint)(0, 1, 2, 3))
#elif TL_LANES == 8
#define TL_LANE_INDEX ((tl_vuint)(0, 1, 2, 3, 4, 5, 6, 7))
#elif TL_LANES == 16
#define TL_LANE_INDEX ((tl_vuint)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#else
#error "TL_LANES must be 1, 4, 8 or 16"
#endif
#endif

#if TL_LANES == 1
TL_DEFINE_PHILOX(tl_philox_lanes, tl_vuint, mul_hi)
#else
/* mul_hi on 32-bit vectors through one 64-bit multiply per lane, which x86 vector units
 * do natively (vpmuludq); PoCL's mul_hi for uint16 is slower. */
#define TL_WIDE_MUL_HI(a, b)                                                                       \
    TL_CAT(convert_uint, TL_LANES)                                                                 \
    ((TL_CAT(convert_ulong, TL_LANES)(a) * TL_CAT(convert_ulong, TL_LANES)(b)) >> 32)
TL_DEFINE_PHILOX(tl_philox_lanes, tl_vuint, TL_WIDE_MUL_HI)
#endif

/* (0, 1] uniforms from 32-bit words, as tl_rng_uniform_open0 does for one. */
TL_FUNC tl_vfloat tl_lanes_uniform_open0(tl_vuint bits)
{
    return TL_TO_FLOAT((bits >> 8) + 1u) * (1.0f / 16777216.0f);
}
#endif

#endif
