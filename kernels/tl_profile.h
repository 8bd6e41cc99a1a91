/* Extinction profiles mu(z) on [0, 1]: the built-in shapes and piecewise-linear tables.
 * tl_profile itself never crosses the host/device boundary: each side builds its own. */
#ifndef TL_PROFILE_H
#define TL_PROFILE_H

#include "tl_common.h"

#define TL_PROFILE_CONST 0u
#define TL_PROFILE_RAMP_UP 1u
#define TL_PROFILE_RAMP_DOWN 2u
#define TL_PROFILE_STEP 3u
#define TL_PROFILE_BUMP 4u
#define TL_PROFILE_SPIKE 5u
#define TL_PROFILE_HOLE 6u
#define TL_PROFILE_COS 7u
#define TL_PROFILE_EXPFALL 8u
#define TL_PROFILE_TABLE 9u /* piecewise linear through knots */
#define TL_PROFILE_KIND_COUNT 10u

/* mu(z) = scale * g(z); for a table, g interpolates the knots. */
typedef struct {
    tl_u32 kind;
    tl_u32 knot_count;
    float scale;
    TL_GLOBAL const float *knot_z;  /* knot_count strictly increasing values, 0 ... 1 */
    TL_GLOBAL const float *knot_mu; /* knot_count values */
} tl_profile;

/* The built-in shapes g(z), defined once for any real type: the device samples the float
 * version, the host integrates the double one for the analytic references. The switch
 * folds away on the device, where the kind is a compile-time constant. */
#define TL_DEFINE_SHAPE(function, real, EXP, COS)                                                  \
    TL_FUNC real function(tl_u32 kind, real z)                                                     \
    {                                                                                              \
        real bump = (z - (real)0.5) / (real)0.1;                                                   \
        real spike = (z - (real)0.32) / (real)0.02;                                                \
        switch (kind) {                                                                            \
        case TL_PROFILE_RAMP_UP:                                                                   \
            return z;                                                                              \
        case TL_PROFILE_RAMP_DOWN:                                                                 \
            return (real)1 - z;                                                                    \
        case TL_PROFILE_STEP:                                                                      \
            return z < (real)0.5 ? (real)0.25 : (real)1;                                           \
        case TL_PROFILE_BUMP:                                                                      \
            return (real)0.1 + EXP((real)-0.5 * bump * bump);                                      \
        case TL_PROFILE_SPIKE:                                                                     \
            return (real)0.05 + EXP((real)-0.5 * spike * spike);                                   \
        case TL_PROFILE_HOLE:                                                                      \
            return (real)1 - (real)0.9 * EXP((real)-0.5 * bump * bump);                            \
        case TL_PROFILE_COS:                                                                       \
            return (real)1 + (real)0.9 * COS((real)31.415926535897932 * z);                        \
        case TL_PROFILE_EXPFALL:                                                                   \
            return EXP((real)-5 * z);                                                              \
        default:                                                                                   \
            return (real)1;                                                                        \
        }                                                                                          \
    }

TL_DEFINE_SHAPE(tl_shape_float, float, TL_EXP, TL_COS)
#ifndef __OPENCL_VERSION__
TL_DEFINE_SHAPE(tl_shape_double, double, exp, cos)
#endif

/* Index i of the knot interval [z_i, z_i+1] holding z (binary search). */
TL_FUNC tl_u32 tl_table_interval(const tl_profile *p, float z)
{
    tl_u32 lo = 0, hi = p->knot_count - 1;
    while (hi - lo > 1) {
        tl_u32 mid = (lo + hi) / 2;
        if (p->knot_z[mid] <= z)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

TL_FUNC float tl_table_eval(const tl_profile *p, float z)
{
    tl_u32 i = tl_table_interval(p, z);
    float z0 = p->knot_z[i], z1 = p->knot_z[i + 1];
    float t = (z - z0) / (z1 - z0);
    return p->knot_mu[i] + t * (p->knot_mu[i + 1] - p->knot_mu[i]);
}

TL_FUNC float tl_profile_eval(const tl_profile *p, float z)
{
    float g = p->kind == TL_PROFILE_TABLE ? tl_table_eval(p, z) : tl_shape_float(p->kind, z);
    return p->scale * g;
}

#endif
