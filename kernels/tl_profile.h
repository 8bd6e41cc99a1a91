/* Extinction profiles mu(z) on [0, 1]: the built-in shapes and piecewise-linear tables.
 * tl_profile never crosses the host/device boundary: each side builds its own. */
#ifndef TL_PROFILE_H
#define TL_PROFILE_H

#include "tl_lanes.h"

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

/* mu(z) = scale * g(z); for a table, g interpolates the knots. The device reads scale and
 * the knots from one buffer: [scale, z_0 .. z_n-1, g_0 .. g_n-1], one such run of values per
 * profile (an image run has one per ray; each configuration names the start of its own). */
typedef struct {
    tl_u32 kind;
    tl_u32 knot_count;
    tl_real scale;
    TL_GLOBAL const tl_real *knot_z; /* strictly increasing, from 0 to 1 */
    TL_GLOBAL const tl_real *knot_g;
    /* Piecewise-constant majorant and control along the ray (a majorant grid's cells, as
     * pbrt-v4's DDA walks them), or none (segment_count 0: the configuration's own
     * constants): segment i is [segment_z[i], segment_z[i + 1]), with majorant
     * segment_rate[i] and control segment_control[i], in mu's units. */
    tl_u32 segment_count;
    TL_GLOBAL const tl_real *segment_z, *segment_rate, *segment_control;
} tl_profile;

/* The profile whose values start at data: [scale, z_0 .. z_n-1, g_0 .. g_n-1], then, with
 * segments, their m + 1 boundaries, m majorants and m controls. */
TL_FUNC tl_profile tl_profile_at(tl_u32 kind, tl_u32 knot_count, tl_u32 segment_count,
                                 TL_GLOBAL const tl_real *data)
{
    TL_GLOBAL const tl_real *segments = data + 1 + 2 * knot_count;
    tl_profile p = {kind,
                    knot_count,
                    data[0],
                    data + 1,
                    data + 1 + knot_count,
                    segment_count,
                    segments,
                    segments + segment_count + 1,
                    segments + 2 * segment_count + 1};
    return p;
}

/* The built-in shapes g(z), defined once for any real type: the kernel evaluates them on
 * lanes of its precision, the host integrates the double version for the references. The
 * kind is the same for every lane, so the switch is a plain branch. */
#define TL_DEFINE_SHAPE(function, real, scalar, EXP, COS)                                          \
    TL_FUNC real function(tl_u32 kind, real z)                                                     \
    {                                                                                              \
        real bump = (z - (scalar)0.5) / (scalar)0.1;                                               \
        real spike = (z - (scalar)0.32) / (scalar)0.02;                                            \
        switch (kind) {                                                                            \
        case TL_PROFILE_RAMP_UP:                                                                   \
            return z;                                                                              \
        case TL_PROFILE_RAMP_DOWN:                                                                 \
            return (scalar)1 - z;                                                                  \
        case TL_PROFILE_STEP:                                                                      \
            return z < (scalar)0.5 ? (real)(scalar)0.25 : (real)(scalar)1;                         \
        case TL_PROFILE_BUMP:                                                                      \
            return (scalar)0.1 + EXP((scalar)-0.5 * bump * bump);                                  \
        case TL_PROFILE_SPIKE:                                                                     \
            return (scalar)0.05 + EXP((scalar)-0.5 * spike * spike);                               \
        case TL_PROFILE_HOLE:                                                                      \
            return (scalar)1 - (scalar)0.9 * EXP((scalar)-0.5 * bump * bump);                      \
        case TL_PROFILE_COS:                                                                       \
            return (scalar)1 + (scalar)0.9 * COS((scalar)31.415926535897932 * z);                  \
        case TL_PROFILE_EXPFALL:                                                                   \
            return EXP((scalar)-5 * z);                                                            \
        default:                                                                                   \
            return (real)(scalar)1;                                                                \
        }                                                                                          \
    }

TL_DEFINE_SHAPE(tl_shape_lanes, tl_vreal, tl_real, TL_EXP, TL_COS)
#ifndef __OPENCL_VERSION__
TL_DEFINE_SHAPE(tl_shape_double, double, double, exp, cos)
#endif

/* g at z in the knot interval [z_lo, z_lo+1]: lo the largest index below the last with
 * z_lo <= z. Knots evenly spaced (a volume ray's, a sampled curve's) give it at once from
 * z (n - 1); where that guess is off (rounding at a knot, uneven knots) a binary search
 * finds the same interval, so the value never depends on which way found it. */
TL_FUNC tl_real tl_table_eval(const tl_profile *p, tl_real z)
{
    tl_u32 last = p->knot_count - 2u;
    tl_real spot = z * (tl_real)(p->knot_count - 1u);
    tl_u32 guess = spot >= (tl_real)last ? last : spot > (tl_real)0 ? (tl_u32)spot : 0u;
    tl_u32 lo = 0, hi = p->knot_count - 1;
    if (p->knot_z[guess] <= z && (guess == last || z < p->knot_z[guess + 1u]))
        lo = hi = guess; /* skips the search */
    while (hi - lo > 1) {
        tl_u32 mid = (lo + hi) / 2;
        if (p->knot_z[mid] <= z)
            lo = mid;
        else
            hi = mid;
    }
    tl_real z0 = p->knot_z[lo], z1 = p->knot_z[lo + 1];
    tl_real t = (z - z0) / (z1 - z0);
    return p->knot_g[lo] + t * (p->knot_g[lo + 1] - p->knot_g[lo]);
}

/* mu at one point per lane: built-in shapes in vector arithmetic, tables lane by lane.
 * Points of lanes that take no lookup may lie anywhere (past 1, or NaN): tables clamp them
 * into [0, 1], and their values are never used. */
TL_FUNC tl_vreal tl_profile_eval(const tl_profile *p, tl_vreal z)
{
    if (p->kind != TL_PROFILE_TABLE)
        return p->scale * tl_shape_lanes(p->kind, z);
    tl_real points[TL_LANES], values[TL_LANES];
    TL_VSTORE(z, points);
    for (int i = 0; i < TL_LANES; i++)
        values[i] = tl_table_eval(p, TL_FMAX(TL_FMIN(points[i], (tl_real)1), (tl_real)0));
    return p->scale * TL_VLOAD(values);
}

#endif
