/* A volume's voxels in the layout the kernels' grid lookups read (kernels/tl_profile.h,
 * TL_GRID_HEADER): the box's voxel counts, then the voxels dense, x fastest. Dense, since
 * the host already holds the box dense and every volume the project loads fits a device's
 * largest allocation whole; a larger one is refused where the device is opened. */
#ifndef TL_VOLUME_DEVICE_GRID_H
#define TL_VOLUME_DEVICE_GRID_H

#include "volume/volume.h"

#include <stddef.h>

/* The buffer (malloc'd; exits 1 when out of memory); *values gets its length in floats. */
float *device_grid_build(const struct volume *v, size_t *values);

#endif
