/* Extinction profiles mu(z) on [0, 1]: the built-in shapes, piecewise-linear and piecewise-cubic
 * tables, and a volume ray's trilinear lookups in the voxel grid itself.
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
#define TL_PROFILE_TABLE 9u  /* piecewise linear through knots */
#define TL_PROFILE_GRID 10u  /* trilinear in a voxel grid along a ray's line */
#define TL_PROFILE_CUBIC 11u /* piecewise cubic: Bezier pieces, their control points as knots */
#define TL_PROFILE_KIND_COUNT 12u

/* The voxel grid of grid lookups, one float buffer: TL_GRID_HEADER values [n0, n1, n2,
 * layout, b0, b1, b2, filter] (whole numbers, exact in float): the box's voxel counts, the
 * layout, for bricks their counts per axis, and the filter (TL_GRID_TRILINEAR, or
 * TL_GRID_NEAREST: the voxel at floor(p + 1/2) per axis). The box sits inside a border of zeros
 * (the volume's background) one voxel wide below each axis and two above, so that every cell of the
 * support reads its eight corners without a bounds check: voxel (i, j, k) of the box is voxel q =
 * (i + 1, j + 1, k + 1) of the bordered box of n + 3 per axis. Layouts: TL_GRID_DENSE   the
 * bordered box dense, x fastest: q at [TL_GRID_HEADER + (q2 (n1 + 3)
 *                   + q1) (n0 + 3) + q0];
 *   TL_GRID_BRICKS  8^3 bricks over the bordered box, b = ceil((n + 3) / 8) per axis: a
 *                   dense index of b0 b1 b2 brick numbers (x fastest, exact in float up to
 *                   2^24) at TL_GRID_HEADER, then the bricks, 512 values each, x fastest;
 *                   brick 0 is all zeros, shared by every empty one. For grids whose dense
 *                   layout is beyond the device's largest allocation. */
#define TL_GRID_HEADER 8u
#define TL_GRID_DENSE 0u
#define TL_GRID_BRICKS 1u
#define TL_GRID_BRICK 8
#define TL_GRID_TRILINEAR 0u
#define TL_GRID_NEAREST 1u

/* mu(z) = scale * g(z); for a table, g interpolates the knots. The device reads scale and
 * the knots from one buffer: [scale, z_0 .. z_n-1, g_0 .. g_n-1], one such run of values per
 * profile (an image run has one per ray; each configuration names the start of its own).
 * A grid lookup's profile has three "knots": z holds the line's origin and g its direction
 * in the grid's index space (box's first voxel at 0), and g(z) is the trilinear value of
 * the grid at origin + z direction. A cubic table's 3m + 1 knots are the control polygons
 * of its m pieces: piece j runs from z_3j to z_3j+3 with Bernstein coefficients g_3j ..
 * g_3j+3 (consecutive pieces share an end), the two knots between them at its thirds, so
 * that a cubic table is also a valid linear one (its control polygon). */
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
    TL_GLOBAL const float *grid; /* grid lookups' voxels (TL_GRID_HEADER's layout) */
} tl_profile;

/* The profile whose values start at data: [scale, z_0 .. z_n-1, g_0 .. g_n-1], then, with
 * segments, their m + 1 boundaries, m majorants and m controls. */
TL_FUNC tl_profile tl_profile_at(tl_u32 kind, tl_u32 knot_count, tl_u32 segment_count,
                                 TL_GLOBAL const tl_real *data, TL_GLOBAL const float *grid)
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
                    segments + 2 * segment_count + 1,
                    grid};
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

/* The first knot of the span of `stride` knot intervals that holds z: a linear table's
 * interval (stride 1) or a cubic table's piece (stride 3), the last one up to 1. Knots evenly
 * spaced (a volume ray's, a sampled curve's) give it at once from z; where that guess is off
 * (rounding at a knot, uneven knots) a binary search finds the same span, so the value never
 * depends on which way found it. */
TL_FUNC tl_u32 tl_table_span(const tl_profile *p, tl_real z, tl_u32 stride)
{
    tl_u32 spans = (p->knot_count - 1u) / stride, last = spans - 1u;
    tl_real spot = z * (tl_real)spans;
    tl_u32 guess = spot >= (tl_real)last ? last : spot > (tl_real)0 ? (tl_u32)spot : 0u;
    tl_u32 lo = 0, hi = spans;
    if (p->knot_z[stride * guess] <= z && (guess == last || z < p->knot_z[stride * (guess + 1u)]))
        lo = hi = guess; /* skips the search */
    while (hi - lo > 1) {
        tl_u32 mid = (lo + hi) / 2;
        if (p->knot_z[stride * mid] <= z)
            lo = mid;
        else
            hi = mid;
    }
    return stride * lo;
}

/* g at z of a linear table, between the knots of its interval. */
TL_FUNC tl_real tl_table_eval(const tl_profile *p, tl_real z)
{
    tl_u32 lo = tl_table_span(p, z, 1u);
    tl_real z0 = p->knot_z[lo], z1 = p->knot_z[lo + 1];
    tl_real t = (z - z0) / (z1 - z0);
    return p->knot_g[lo] + t * (p->knot_g[lo + 1] - p->knot_g[lo]);
}

/* g at z of a cubic table: its piece in Bernstein form with w = (z - z_3j) / (z_3j+3 -
 * z_3j), every term non-negative where the control points are. */
TL_FUNC tl_real tl_cubic_eval(const tl_profile *p, tl_real z)
{
    tl_u32 first = tl_table_span(p, z, 3u);
    TL_GLOBAL const tl_real *b = p->knot_g + first;
    tl_real z0 = p->knot_z[first], w = (z - z0) / (p->knot_z[first + 3u] - z0);
    tl_real v = (tl_real)1 - w;
    return v * v * (v * b[0] + (tl_real)3 * w * b[1]) + w * w * ((tl_real)3 * v * b[2] + w * b[3]);
}

/* The bricked layout's voxel at bordered coordinates q (bricks: where the bricks start). */
TL_FUNC TL_GLOBAL const float *tl_grid_brick_voxel(TL_GLOBAL const float *grid,
                                                   TL_GLOBAL const float *bricks, const int q[3])
{
    size_t b0 = (size_t)grid[4], b1 = (size_t)grid[5];
    size_t brick = ((size_t)(q[2] / TL_GRID_BRICK) * b1 + (size_t)(q[1] / TL_GRID_BRICK)) * b0 +
                   (size_t)(q[0] / TL_GRID_BRICK);
    size_t inside =
        ((size_t)(q[2] % TL_GRID_BRICK) * TL_GRID_BRICK + (size_t)(q[1] % TL_GRID_BRICK)) *
            TL_GRID_BRICK +
        (size_t)(q[0] % TL_GRID_BRICK);
    size_t number = (size_t)grid[TL_GRID_HEADER + brick];
    return bricks + number * TL_GRID_BRICK * TL_GRID_BRICK * TL_GRID_BRICK + inside;
}

/* From the bricked layout, the eight corners of the cell whose first corner is at bordered
 * coordinates q, corner c at q + (c & 1, c >> 1 & 1, c >> 2). Where the cell lies in one
 * brick (7 of the 8 positions per axis) its number is read once, else once per corner. */
TL_FUNC void tl_grid_brick_corners(TL_GLOBAL const float *grid, const int q[3], tl_real out[8])
{
    TL_GLOBAL const float *bricks =
        grid + TL_GRID_HEADER + (size_t)grid[4] * (size_t)grid[5] * (size_t)grid[6];
    int last = TL_GRID_BRICK - 1;
    if (q[0] % TL_GRID_BRICK != last && q[1] % TL_GRID_BRICK != last &&
        q[2] % TL_GRID_BRICK != last) {
        TL_GLOBAL const float *first = tl_grid_brick_voxel(grid, bricks, q);
        for (int corner = 0; corner < 8; corner++)
            out[corner] = (tl_real)first[(corner & 1) + (corner >> 1 & 1) * TL_GRID_BRICK +
                                         (corner >> 2) * TL_GRID_BRICK * TL_GRID_BRICK];
        return;
    }
    for (int corner = 0; corner < 8; corner++) {
        int at[3] = {q[0] + (corner & 1), q[1] + (corner >> 1 & 1), q[2] + (corner >> 2)};
        out[corner] = (tl_real)*tl_grid_brick_voxel(grid, bricks, at);
    }
}

/* Trilinear interpolation of the voxels at box coordinates p (voxel centres at whole
 * numbers), as volume_mu_index computes it on the host. p is clamped into [-1, n], where the
 * support ends (outside it every corner is 0), which keeps its corners in the border. */
TL_FUNC tl_real tl_grid_trilinear(TL_GLOBAL const float *grid, const tl_real p[3])
{
    int n[3] = {(int)grid[0], (int)grid[1], (int)grid[2]}, q[3];
    int dense = (tl_u32)grid[3] == TL_GRID_DENSE;
    size_t stride[3] = {1u, (size_t)n[0] + 3u, ((size_t)n[0] + 3u) * ((size_t)n[1] + 3u)};
    size_t base = TL_GRID_HEADER;
    tl_real f[3];
    for (int a = 0; a < 3; a++) {
        tl_real x = TL_FMAX(TL_FMIN(p[a], (tl_real)n[a]), (tl_real)-1);
        tl_real low = floor(x);
        q[a] = (int)low + 1;
        base += (size_t)q[a] * stride[a];
        f[a] = x - low;
    }
    tl_real corners[8];
    if (dense)
        for (int corner = 0; corner < 8; corner++)
            corners[corner] =
                (tl_real)grid[base + (size_t)(corner & 1) + (size_t)(corner >> 1 & 1) * stride[1] +
                              (size_t)(corner >> 2) * stride[2]];
    else
        tl_grid_brick_corners(grid, q, corners);
    tl_real value = (tl_real)0;
    for (int corner = 0; corner < 8; corner++) {
        int dx = corner & 1, dy = corner >> 1 & 1, dz = corner >> 2;
        tl_real w = (dx ? f[0] : (tl_real)1 - f[0]) * (dy ? f[1] : (tl_real)1 - f[1]) *
                    (dz ? f[2] : (tl_real)1 - f[2]);
        value += w * corners[corner];
    }
    return value;
}

/* The nearest voxel to box coordinates p, floor(p + 1/2) per axis, as volume_mu_index
 * takes it on the host; p is clamped into the support as for trilinear lookups, so the
 * voxel lies in the box or its border of zeros. */
TL_FUNC tl_real tl_grid_nearest(TL_GLOBAL const float *grid, const tl_real p[3])
{
    int n[3] = {(int)grid[0], (int)grid[1], (int)grid[2]}, q[3];
    for (int a = 0; a < 3; a++)
        q[a] = (int)floor(TL_FMAX(TL_FMIN(p[a], (tl_real)n[a]), (tl_real)-1) + (tl_real)0.5) + 1;
    if ((tl_u32)grid[3] == TL_GRID_DENSE)
        return (
            tl_real)grid[TL_GRID_HEADER +
                         ((size_t)q[2] * ((size_t)n[1] + 3u) + (size_t)q[1]) * ((size_t)n[0] + 3u) +
                         (size_t)q[0]];
    TL_GLOBAL const float *bricks =
        grid + TL_GRID_HEADER + (size_t)grid[4] * (size_t)grid[5] * (size_t)grid[6];
    return (tl_real)*tl_grid_brick_voxel(grid, bricks, q);
}

/* The grid's value at box coordinates p by its filter (the header's last value). */
TL_FUNC tl_real tl_grid_value(TL_GLOBAL const float *grid, const tl_real p[3])
{
    return (tl_u32)grid[7] == TL_GRID_NEAREST ? tl_grid_nearest(grid, p)
                                              : tl_grid_trilinear(grid, p);
}

/* g at z of a grid lookup's line: the grid's value at origin + z direction. */
TL_FUNC tl_real tl_grid_eval(const tl_profile *p, tl_real z)
{
    tl_real point[3];
    for (int a = 0; a < 3; a++)
        point[a] = p->knot_z[a] + z * p->knot_g[a];
    return tl_grid_value(p->grid, point);
}

/* mu at one point per lane: built-in shapes in vector arithmetic, tables and grids lane by
 * lane. Points of lanes that take no lookup may lie anywhere (past 1, or NaN): tables and
 * grids clamp them into [0, 1], and their values are never used. */
TL_FUNC tl_vreal tl_profile_eval(const tl_profile *p, tl_vreal z)
{
    if (p->kind != TL_PROFILE_TABLE && p->kind != TL_PROFILE_GRID && p->kind != TL_PROFILE_CUBIC)
        return p->scale * tl_shape_lanes(p->kind, z);
    tl_real points[TL_LANES], values[TL_LANES];
    TL_VSTORE(z, points);
    for (int i = 0; i < TL_LANES; i++) {
        tl_real at = TL_FMAX(TL_FMIN(points[i], (tl_real)1), (tl_real)0);
        values[i] = p->kind == TL_PROFILE_GRID    ? tl_grid_eval(p, at)
                    : p->kind == TL_PROFILE_CUBIC ? tl_cubic_eval(p, at)
                                                  : tl_table_eval(p, at);
    }
    return p->scale * TL_VLOAD(values);
}

#endif
