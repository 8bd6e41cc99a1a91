/* A coarse grid of N^3 cells over a volume's trilinear support (index box [lo - 1, lo + n]),
 * as pbrt-v4's MajorantGrid: each cell holds the max of the voxels whose interpolation
 * (trilinear hats, or the nearest voxel's box) reaches into it, so that it bounds mu
 * everywhere in the cell, and for controls the min of the same voxels (a minorant) and the
 * exact mean of mu over the cell. A DDA walks a ray through the cells. */
#ifndef TL_MAJORANT_GRID_H
#define TL_MAJORANT_GRID_H

#include "volume/volume.h"
#include "volume/volume_ray.h"

struct majorant_grid {
    int n;                    /* cells per axis */
    double lo[3], hi[3];      /* the index box the cells divide */
    double *max, *min, *mean; /* cell (x, y, z) at [(z * n + y) * n + x]; mu units */
};

/* The finest grid a volume allows: one voxel per cell along its shortest axis. */
int majorant_grid_finest(const struct volume *v);
/* Builds the grid; cells from 1 to majorant_grid_finest (else exit 2). */
void majorant_grid_build(struct majorant_grid *grid, const struct volume *v, int cells);
void majorant_grid_free(struct majorant_grid *grid);

struct majorant_segment {
    double t0, t1;
    double max, min, mean;
};

/* The segments of the ray's part inside the support, one per cell crossed, in order and
 * contiguous: the first starts where the ray enters, each ends where the next starts, the
 * last ends where the ray leaves (volume_ray_clip). *segments malloc'd (NULL when none);
 * returns their count. */
int majorant_grid_segments(const struct majorant_grid *grid, const struct volume *v,
                           const struct volume_ray *ray, struct majorant_segment **segments);

#endif
