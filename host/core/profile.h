/* The extinction profile of a plane: which function mu(z) the kernel samples, and the
 * integrals the closed forms need. */
#ifndef TL_CORE_PROFILE_H
#define TL_CORE_PROFILE_H

#include "core/profile_grid.h"

#include "../kernels/tl_profile.h"

#include <stdint.h>

/* Tables with at most this many knots are written out in full into the outputs' metadata. */
#define PROFILE_SMALL_TABLE 64

/* A volume ray's line through the voxel grid, for grid lookups (--lookup grid): the shape
 * g(z) is unit times the grid's trilinear value at origin + z direction, in box coordinates
 * (the box's first voxel at 0); the knots give the same g exactly (rays along an index
 * axis). unit 0: the profile is no volume ray. */
struct profile_line {
    double unit, origin[3], direction[3];
};

struct profile {
    char name[256]; /* built-in name, or the CSV file's path */
    tl_u32 kind;    /* TL_PROFILE_* */
    int knot_count; /* tables: knots of the unscaled shape g (a cubic's control points) */
    double *knot_z, *knot_g;
    uint64_t hash; /* FNV-1a of the knots' doubles (tables) or of the name (built-ins) */
    double scale;  /* mu(z) = scale * g(z) */

    /* Of the scaled profile mu on [0, 1]: */
    double depth;      /* optical depth, int mu = mean of mu */
    double central[5]; /* central moments int (mu - depth)^j dz, j = 0..4 */
    double mu_min, mu_max;

    /* Of the unscaled shape g, from which the above follow for any scale. The powers of g
     * (shape_central, the grid's running_g2) are of g / shape_unit, a power of two at the
     * shape's maximum, so that they stay in the double range whatever the file's units
     * (knots of 1e200 have a fourth moment of 1e800); unit_scale = scale * shape_unit. */
    double shape_depth, shape_central[5], shape_min, shape_max, shape_unit, unit_scale;
    struct profile_grid grid; /* read through profile_grid_of */
    int grid_on_demand;       /* 1: profile_grid_drop frees it, profile_grid_of rebuilds it */

    /* Majorant segments (a majorant grid's cells along a volume ray; core/segments.h), or
     * none (segment_count 0): segment i is [segment_z[i], segment_z[i + 1]) with majorant
     * segment_rate[i] and control segment_control[i], in units of mu. Their boundaries are
     * knots, so that no quadrature panel straddles one. segment_stats holds what the closed
     * forms need of mu on each (SEGMENT_STATS values per segment, core/segments.h), measured
     * once when the segments are set (and again at a new scale), so that the closed forms of
     * any majorant and control on them are sums over the segments. */
    int segment_count;
    double *segment_z, *segment_rate, *segment_control, *segment_stats;
    struct profile_line line;
};

int profile_builtin_count(void);
const char *profile_builtin_name(int index);
/* "const, ramp_up, ..." for messages. */
const char *profile_builtin_names(void);

/* Loads a built-in by name or a CSV file (header "z,mu", knots from z = 0 to z = 1) with
 * scale 1. Bad names and malformed files are usage errors. */
void profile_load(struct profile *profile, const char *spec);

/* Whether a table's knots z are in order: from 0 to 1, never decreasing, a z at most twice
 * (a jump: mu takes the second knot's value from there on), and no jump at 0 or 1. */
int profile_knots_in_order(const double *z, int count);

/* A table of kind TL_PROFILE_TABLE (linear between the knots) or TL_PROFILE_CUBIC (3m + 1
 * knots, strictly increasing in z: the control points of m Bezier pieces, kernels/tl_profile.h)
 * from knots already made (a volume ray's, a partial result's copy), validated like a file's;
 * name is what the outputs call it. profile_from_knots: a linear one. */
void profile_from_table(struct profile *profile, tl_u32 kind, const char *name, const double *z,
                        const double *g, int count);
void profile_from_knots(struct profile *profile, const char *name, const double *z, const double *g,
                        int count);

/* Whether the profile is a table (linear or cubic), whose knots the outputs carry. */
int profile_is_table(const struct profile *profile);

/* g at z in knot interval `interval` (z_interval <= z <= z_interval+1) of a table: linear
 * there, or the cubic piece that holds the interval. */
double profile_table_value(const struct profile *profile, int interval, double z);

/* A cubic table's piece (knots 3 piece .. 3 piece + 3): the z where it turns (its
 * derivative's roots strictly inside, in order; returns how many, at most 2), and its least and
 * largest value. */
int profile_piece_turns(const struct profile *profile, int piece, double turns[2]);
void profile_piece_range(const struct profile *profile, int piece, double *lo, double *hi);

/* Scales mu so that exp(-int mu) = transmittance; a profile of zero depth is a usage error. */
void profile_scale_to_transmittance(struct profile *profile, double transmittance);

void profile_set_scale(struct profile *profile, double scale);

/* g(z) and mu(z) = scale * g(z), in double precision. */
double profile_shape(const struct profile *profile, double z);
double profile_eval(const struct profile *profile, double z);

/* The buffer the kernel reads ([scale, z_0 .. z_n-1, g_0 .. g_n-1], a dummy pair of knots
 * for built-ins, since OpenCL buffers cannot be empty) in float or double; with grid_lookup
 * (a volume ray's line), TL_PROFILE_GRID's three: the line's origin and direction. Returns
 * the number of values; *knots gets the knot count. free() the buffer. */
void *profile_kernel_data(const struct profile *profile, int double_precision, int grid_lookup,
                          int *values, int *knots);

/* A built-in's shape g(z) as a formula ("z", "exp(-5 z)"), NULL for a table. */
const char *profile_shape_formula(const struct profile *profile);

/* Attaches segments (copied; boundaries from 0 to 1, each one a knot of the table) and
 * measures mu on them. Their rates and controls may be changed in place afterwards. */
void profile_set_segments(struct profile *profile, int count, const double *z, const double *rate,
                          const double *control);

void profile_free(struct profile *profile);

#endif
