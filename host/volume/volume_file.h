/* The grids of volume files, read by the libraries' C++ units behind a C interface: no C++
 * exception crosses it; each call returns 0, or -1 with a one-line message in error. */
#ifndef TL_VOLUME_FILE_H
#define TL_VOLUME_FILE_H

#include "volume/volume.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VOLUME_MESSAGE_SIZE 512

struct volume_grid_info {
    char name[128];
    char type[48]; /* "float", "float (half on disk)", "double", "vec3s", ... */
    int scalar;    /* float or double values: loadable */
    int linear;    /* the transform is affine */
    char map[48];  /* the transform's map type, e.g. "UniformScaleMap" */
    double background;
    unsigned long long active_voxels;
    int index_min[3], index_max[3]; /* active voxels, inclusive */
    double value_min, value_max;    /* of the active values (scalar grids) */
    double index_to_world[3][4];    /* linear grids: world = A index + b */
};

/* Every grid of an OpenVDB file (*grids malloc'd, count in *count). OpenVDB is loaded on the
 * first of these three calls (host/volume/openvdb_module.c): linked into the program, its
 * loading cost every process some 50 ms, most of a small render's start. */
int openvdb_list(const char *path, struct volume_grid_info **grids, int *count, char *error);
/* The grid called name: its info, and (scalar grids with linear transforms) its voxels
 * over the active bounding box into v. A double grid converts, with a line in note. */
int openvdb_load(const char *path, const char *name, struct volume_grid_info *info,
                 struct volume *v, char *note, char *error);

/* Writes v as one float grid called grid, every voxel of its box active (so that reading it
 * back gives the same box), background 0, its affine map as the transform. */
int openvdb_write(const char *path, const struct volume *v, const char *grid, char *error);

/* Allocates v for the grid's box of active voxels (filled with zeros), as both readers copy
 * voxels into it (host/volume/volume_source.c). */
void volume_allocate_grid(struct volume *v, const char *name, const struct volume_grid_info *info);

/* The OpenVDB module (tracklab_openvdb.so, host/volume/openvdb_file.cpp): its one symbol,
 * OPENVDB_MODULE_ENTRY, takes the program's allocator and gives the three calls above. The
 * name carries the interface's version, so that a module of another build does not load. */
#define OPENVDB_MODULE_ENTRY "tracklab_openvdb_module_1"
struct openvdb_module {
    void (*allocate_grid)(struct volume *v, const char *name,
                          const struct volume_grid_info *info); /* the program's */
    int (*list)(const char *path, struct volume_grid_info **grids, int *count, char *error);
    int (*load)(const char *path, const char *name, struct volume_grid_info *info, struct volume *v,
                char *note, char *error);
    int (*write)(const char *path, const struct volume *v, const char *grid, char *error);
};

int nanovdb_list(const char *path, struct volume_grid_info **grids, int *count, char *error);
int nanovdb_load(const char *path, const char *name, struct volume_grid_info *info,
                 struct volume *v, char *note, char *error);

#ifdef __cplusplus
}
#endif

#endif
