/* A volume's voxels in the layout the kernels' grid lookups read (kernels/tl_profile.h,
 * TL_GRID_HEADER): dense, as the host holds the box, in a border of zeros. A device whose
 * largest allocation that exceeds gets them as bricks (cl/grid_bricks.h). */
#ifndef TL_VOLUME_DEVICE_GRID_H
#define TL_VOLUME_DEVICE_GRID_H

#include "volume/volume.h"

#include <stddef.h>

/* The dense buffer (malloc'd; exits 1 when out of memory); *values gets its length in
 * floats. */
float *device_grid_build(const struct volume *v, size_t *values);

#endif
