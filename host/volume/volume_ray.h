/* The exact extinction along a ray through a voxel grid. In index space the ray is
 * p(t) = o + t d; between consecutive crossings of the voxel-centre planes (integer index
 * coordinates) it stays in one interpolation cell, where trilinear interpolation of three
 * coordinates linear in t is a cubic polynomial in t; with the nearest-voxel filter it is
 * constant between crossings of the voxels' faces (halves), and jumps there. */
#ifndef TL_VOLUME_RAY_H
#define TL_VOLUME_RAY_H

#include "volume/volume.h"

/* A ray in world space, its points origin + t direction for t in [t0, t1]; the direction
 * need not be a unit vector (world distance is |direction| t). Its t is kept in index space
 * (the map is affine). */
struct volume_ray {
    double origin[3], direction[3];
    double t0, t1;
};

/* mu(t) = c[0] + c[1] s + c[2] s^2 + c[3] s^3 with s = t - t0, for t in [t0, t1]; the same
 * cubic in Bernstein form over w = (t - t0) / (t1 - t0), sum_k bezier[k] binom(3, k) w^k
 * (1 - w)^(3 - k), whose coefficients are non-negative (trilinear weights are products of
 * linear factors that stay non-negative across the piece). */
struct cubic_piece {
    double t0, t1;
    double c[4];
    double bezier[4];
};

/* The ray in index space: o and d of p(t) = o + t d. */
void volume_ray_to_index(const struct volume *v, const struct volume_ray *ray, double o[3],
                         double d[3]);

/* The part [*enter, *exit] of the ray's [t0, t1] inside the trilinear support (index box
 * [lo - 1, lo + n]); returns 0 where the ray misses it (mu = 0 all along). */
int volume_ray_clip(const struct volume *v, const struct volume_ray *ray, double *enter,
                    double *exit);

/* The pieces covering the clipped ray, in order, contiguous (one's t1 is the next's t0),
 * *pieces malloc'd (NULL when none); returns their count. Outside them mu is 0. Nearest
 * pieces are constants (c[1] = c[2] = c[3] = 0), each one voxel's value. */
int volume_ray_pieces(const struct volume *v, const struct volume_ray *ray,
                      struct cubic_piece **pieces);

double cubic_piece_value(const struct cubic_piece *piece, double t);
/* The integral of mu over the piece's t, exactly (the cubic's antiderivative). */
double cubic_piece_integral(const struct cubic_piece *piece);

/* The ray's optical depth over [t0, t1], the integral of mu over world distance
 * (|direction| times the pieces' integrals), exact up to rounding. */
double volume_ray_optical_depth(const struct volume *v, const struct volume_ray *ray);

#endif
