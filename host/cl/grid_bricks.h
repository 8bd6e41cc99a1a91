/* The bricked layout of grid lookups (kernels/tl_profile.h, TL_GRID_BRICKS) made from the
 * dense one (volume/device_grid.h): 8^3 bricks under a dense index, every empty brick the
 * one shared zero brick, for a device whose largest allocation the dense grid exceeds. */
#ifndef TL_CL_GRID_BRICKS_H
#define TL_CL_GRID_BRICKS_H

#include <stddef.h>

/* The most bricks the layout's index numbers: its floats hold whole numbers exactly up to
 * 2^24. */
#define GRID_MAX_BRICKS ((size_t)1 << 24)

/* The length in floats of a dense buffer's bricked layout; *bricks gets how many bricks it
 * holds, the shared zero brick included. One pass over the voxels: count once. */
size_t grid_brick_values(const float *dense, size_t *bricks);
/* The bricked layout of a dense buffer, `values` floats as grid_brick_values counts them
 * (malloc'd; exits 1 when out of memory). */
float *grid_bricks(const float *dense, size_t values);

#endif
