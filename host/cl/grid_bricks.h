/* The bricked layout of grid lookups (kernels/tl_profile.h, TL_GRID_BRICKS) made from the
 * dense one (volume/device_grid.h): 8^3 bricks under a dense index, every empty brick the
 * one shared zero brick, for a device whose largest allocation the dense grid exceeds. */
#ifndef TL_CL_GRID_BRICKS_H
#define TL_CL_GRID_BRICKS_H

#include <stddef.h>

/* The length in floats of a dense buffer's bricked layout. */
size_t grid_brick_values(const float *dense);
/* The bricked layout of a dense buffer (malloc'd; exits 1 when out of memory); *values gets
 * its length. */
float *grid_bricks(const float *dense, size_t *values);

#endif
