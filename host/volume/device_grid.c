#include "volume/device_grid.h"

#include "core/fail.h"

#include "../kernels/tl_profile.h"

#include <stdlib.h>
#include <string.h>

float *device_grid_build(const struct volume *v, size_t *values)
{
    size_t m[3];
    for (int a = 0; a < 3; a++)
        m[a] = (size_t)v->n[a] + 3u; /* the border: one voxel below, two above */
    *values = TL_GRID_HEADER + m[0] * m[1] * m[2];
    float *grid = calloc(*values, sizeof *grid);
    if (!grid)
        tl_runtime_error("out of memory for the device's copy of %dx%dx%d voxels", v->n[0], v->n[1],
                         v->n[2]);
    for (int a = 0; a < 3; a++)
        grid[a] = (float)v->n[a];
    grid[3] = (float)TL_GRID_DENSE;
    grid[7] = (float)(v->filter == VOLUME_NEAREST ? TL_GRID_NEAREST : TL_GRID_TRILINEAR);
    for (size_t k = 0; k < (size_t)v->n[2]; k++)
        for (size_t j = 0; j < (size_t)v->n[1]; j++)
            memcpy(grid + TL_GRID_HEADER + ((k + 1) * m[1] + j + 1) * m[0] + 1,
                   v->data + (k * (size_t)v->n[1] + j) * (size_t)v->n[0],
                   (size_t)v->n[0] * sizeof *grid);
    return grid;
}
