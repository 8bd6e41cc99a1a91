/* A volume's voxels in the layout the kernels' grid lookups read (kernels/tl_profile.h,
 * TL_GRID_HEADER): the box's voxel counts, then the voxels dense, x fastest, in a border of
 * zeros. Dense, as the host holds the box; one beyond the device's largest allocation is
 * refused (device_runner_check_grid). */
#ifndef TL_VOLUME_DEVICE_GRID_H
#define TL_VOLUME_DEVICE_GRID_H

#include "volume/volume.h"

#include <stddef.h>

/* The buffer (malloc'd; exits 1 when out of memory); *values gets its length in floats. */
float *device_grid_build(const struct volume *v, size_t *values);

#endif
