#include "volume/device_grid.h"

#include "core/fail.h"

#include "../kernels/tl_profile.h"

#include <stdlib.h>
#include <string.h>

float *device_grid_build(const struct volume *v, size_t *values)
{
    size_t voxels = volume_voxel_count(v);
    *values = TL_GRID_HEADER + voxels;
    float *grid = malloc(*values * sizeof *grid);
    if (!grid)
        tl_runtime_error("out of memory for the device's copy of %dx%dx%d voxels", v->n[0], v->n[1],
                         v->n[2]);
    for (unsigned a = 0; a < TL_GRID_HEADER; a++)
        grid[a] = a < 3 ? (float)v->n[a] : 0.0f;
    memcpy(grid + TL_GRID_HEADER, v->data, voxels * sizeof *grid);
    return grid;
}
