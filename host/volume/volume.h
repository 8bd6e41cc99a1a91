/* A scalar voxel volume on the host: the grid's voxels copied dense, its affine index-to-world
 * map, and density lookups in world space, trilinear (the renderers' default) or nearest. */
#ifndef TL_VOLUME_H
#define TL_VOLUME_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* How a point's density comes from the voxels (--filter): trilinear interpolation of the
 * eight around it (voxel values at integer index coordinates), or the voxel whose cube
 * [i - 1/2, i + 1/2)^3 holds it (the one at floor(p + 1/2) per axis). */
enum volume_filter { VOLUME_TRILINEAR, VOLUME_NEAREST };

/* Host layout: dense, x fastest (voxel (i, j, k) of the index box at
 * data[((k - lo[2]) * n[1] + (j - lo[1])) * n[0] + (i - lo[0])]), covering the bounding box
 * of the active voxels. Values outside that box are 0 (only grids with background 0 load). */
struct volume {
    char name[128]; /* the grid's name, or the built-in's */
    int lo[3];      /* index of the box's first voxel */
    int n[3];       /* voxels per axis */
    float *data;
    double index_to_world[3][4]; /* world = A index + b: columns 0-2 A, column 3 b */
    double world_to_index[3][4];
    double density_scale; /* mu = density_scale x density */
    enum volume_filter filter;
};

/* Sets the affine map (A, b) and its inverse; returns 0, or -1 where A is singular. */
int volume_set_transform(struct volume *v, const double index_to_world[3][4]);
/* Allocates data for the index box lo + [0, n) filled with zeros (exits 1 when out of
 * memory); density_scale 1, trilinear. */
void volume_allocate(struct volume *v, const char *name, const int lo[3], const int n[3]);
void volume_free(struct volume *v);

/* The voxel value at integer index coordinates (0 outside the box). */
float volume_voxel(const struct volume *v, long i, long j, long k);
/* mu at an index-space point: density_scale x the voxels' value there by the volume's
 * filter. */
double volume_mu_index(const struct volume *v, const double p[3]);
/* mu at a world-space point. */
double volume_mu_world(const struct volume *v, const double world[3]);

void volume_world_to_index(const struct volume *v, const double world[3], double index[3]);
void volume_index_to_world(const struct volume *v, const double index[3], double world[3]);

/* The trilinear support in index space: [lo - 1, lo + n] per axis (outside it mu = 0, for
 * either filter: the nearest voxels' cubes end half a voxel inside it). Views and majorant
 * grids span it whatever the filter, so that both filters see the same rays. */
void volume_support(const struct volume *v, double lo[3], double hi[3]);

/* Smallest and largest voxel value, and the number of voxels. */
void volume_value_range(const struct volume *v, double *min, double *max);
size_t volume_voxel_count(const struct volume *v);

#ifdef __cplusplus
}
#endif

#endif
