/* Orthographic views through a volume: --view +x|-x|+y|-y|+z|-z looks along that world axis
 * through the world box of the trilinear support (the active voxels' box widened by half a
 * voxel: where mu can be non-zero), one ray per image point across the whole box. The
 * image's axes are the other two in cyclic order (for z: x, y; for x: y, z; for y: z, x),
 * U left to right and V top to bottom (row 0 at the largest coordinate): for +z,
 * x = x0 + U (x1 - x0), y = y1 - V (y1 - y0), the ray from z0 (t = 0) to z1 (t = 1). */
#ifndef TL_VOLUME_VIEW_H
#define TL_VOLUME_VIEW_H

#include "volume/volume.h"
#include "volume/volume_ray.h"

struct volume_view {
    int axis, sign;      /* the world axis looked along, +1 or -1 (an ortho view) */
    double lo[3], hi[3]; /* the support's world box */
    /* A pinhole camera (--camera) in place of an ortho view: the eye, and the directions to
     * the view's centre and to its right and top edges' middles (forward + right points at
     * the middle of the right edge). */
    int camera;
    double eye[3], forward[3], right[3], up[3];
    const struct volume *volume; /* a camera's, whose support its rays are cut to */
};

/* "+z" and the others; anything else is a usage error naming option. */
void volume_view_init(struct volume_view *view, const struct volume *v, const char *option,
                      const char *text);

/* A pinhole camera, "EYE:TARGET:FOV": the eye and the point it looks at (world x,y,z each)
 * and the angle in degrees (0 to 180, open) the view spans across its width and its height
 * alike, so that, as for the ortho views, (u, v) are fractions of one view whatever the
 * image's size; up is world +y (+z where the camera looks along y). Anything else is a
 * usage error naming option. */
void volume_view_init_camera(struct volume_view *view, const struct volume *v, const char *option,
                             const char *text);

/* The ray through the view's point (u, v), both in [0, 1]: t in [0, 1] crosses the box, or
 * for a camera the part of the ray from the eye inside the support (a ray that misses it
 * meets no density). */
struct volume_ray volume_view_ray(const struct volume_view *view, double u, double v);

/* The world length of a view's ray over t in [0, 1]: the profile's unit. */
double volume_view_ray_length(const struct volume_view *view, const struct volume_ray *ray);

/* The ray as a 1D profile on [0, 1]: z = t and mu scaled by the ray's length L, so that
 * every optical depth is kept, as knots (z increasing from 0 to 1): for the nearest voxel,
 * linear (constant) between the voxels' faces, with two knots at one z at each jump, along
 * any ray; for trilinear interpolation along an index axis of the grid, linear between the
 * voxel-centre planes; along any other ray (a rotated grid's) and along every camera's ray
 * (so that an image's rays are of one kind) trilinear mu is cubic between the planes, and the
 * knots are a cubic table's control points (*cubic 1, kernels/tl_profile.h). Returns the knot
 * count; *z and *mu malloc'd. */
int volume_view_profile(const struct volume *v, const struct volume_view *view, double u, double vv,
                        double **z, double **mu, int *cubic);

#endif
