/* The medium of a run given as one ray of a volume (--volume, --view, --ray,
 * --density-scale): its profile, built exactly from the voxels (volume/ray_profile.h). */
#ifndef TL_CLI_VOLUME_REQUEST_H
#define TL_CLI_VOLUME_REQUEST_H

#include "cli/arguments.h"
#include "core/profile.h"
#include "core/run.h"

/* Whether the options name a volume; usage errors for volume options without --volume,
 * or --volume beside --profile. */
int volume_requested(const struct parsed_args *args);

/* Loads the volume and builds the ray's profile (scale 1, the volume's own values; all 0
 * where the ray meets no density). */
void volume_request_profile(const struct parsed_args *args, struct profile *profile);

/* The image of the view (--view) of the volume, width x height pixels: the rays through
 * the pixel centres (u = (ix + 0.5) / width, v = (iy + 0.5) / height) that meet density,
 * as profiles (*profiles malloc'd, free each with profile_free). Returns how many; *empty
 * gets how many rays missed (T = 1 exactly, nothing to estimate); *densest the point
 * (u, v) of the ray of largest optical depth; *points (malloc'd) every ray's, 2 each. */
int volume_request_image(const struct parsed_args *args, int width, int height,
                         struct profile **profiles, int *empty, double densest[2], double **points);

/* The volume's voxels as grid lookups read them (volume/device_grid.h), malloc'd; *values
 * gets their count. The rays' profiles hold their lines through it (profile.line). */
float *volume_request_grid(const struct parsed_args *args, size_t *values);

/* --filter's words, in the order of volume/volume.h's enum volume_filter, and the option's
 * choice (default trilinear); another word is a usage error. */
extern const char *const FILTER_NAMES[];
int volume_request_filter(const struct parsed_args *args);

/* The options' view: --view's axis (default +z), or "camera" where --camera is given. */
const char *volume_request_view(const struct parsed_args *args);
/* How the options look at the volume, in words (core/run.h's run_looking): "view +z" or
 * "camera EYE:TARGET:FOV". */
void volume_request_looking(const struct parsed_args *args, char *out, size_t size);

/* --ray's point (u, v) (default 0.5,0.5). */
void volume_request_ray_point(const struct parsed_args *args, double point[2]);

/* --control's word (core/run.h's CONTROL_NAMES); another is a usage error. */
enum control_kind parse_control_kind(const char *text);
/* --majorant-grid N (a whole number from 1; the volume's limit is checked where the grid
 * is built) and --majorant-scale S (in (0, 1e6]); others are usage errors. */
int parse_majorant_grid(const char *text);
double parse_majorant_scale(const char *text);

/* The options' volume and view, opened once for several questions of them (advise's
 * majorant grids: the finest, the global constants and every grid's rays); close with
 * volume_request_close. */
struct opened_volume;
struct opened_volume *volume_request_open(const struct parsed_args *args);
void volume_request_close(struct opened_volume *v);

/* The finest majorant grid the volume allows (one voxel per cell along its shortest
 * axis). */
int volume_request_finest_grid(const struct opened_volume *v);

/* One global majorant of the view (--majorant-grid 1): `scale` times the volume's largest
 * value, and the volume's control of that kind, in the rays' units (the values times the
 * ray's length), as an image run sets its mubar and mu_c. */
void volume_request_global(const struct opened_volume *v, enum control_kind kind, double scale,
                           double *majorant, double *control);

/* Rays of the view through a majorant grid of `cells` per axis: plain[i], the
 * profile of the view's ray through (points[2i], points[2i + 1]), with its segments through
 * the cells, and each segment's cell bound, minorant and mean kept, so that grid_rays_set
 * gives them any control and majorant scale without building them again. */
struct grid_rays {
    int count, cells;
    double *lengths;      /* each ray's world length: its profile's unit */
    struct profile *rays; /* with segments */
    double **cells_of;    /* per ray, 3 per segment: the cell's max, min and mean */
};
void volume_request_grid_rays(const struct opened_volume *v, int cells, const struct profile *plain,
                              const double *points, int count, struct grid_rays *out);
/* Every segment's majorant `scale` times its cell's bound, its control of that kind, as an
 * image run sets them (--majorant-scale, --control). */
void grid_rays_set(struct grid_rays *g, enum control_kind kind, double scale);
void grid_rays_free(struct grid_rays *g);

/* An image run's medium (render --volume without --ray): the rays through the centres of
 * the view's width x height pixels, u = (ix + 0.5) / width, v = (iy + 0.5) / height, and
 * the majorant and control that --majorant-grid, --majorant-scale and --control choose:
 * with one cell, constants; with more, each ray's segments through the cells (its profile's
 * segments). All in the rays' profile units (world values times the ray's length). */
struct image_medium {
    struct profile *rays; /* width x height, row 0 at the top; free with image_medium_free */
    int count, empty;     /* rays, and those of zero depth */
    int densest;          /* the ray of largest optical depth (-1 where every one is empty) */
    double majorant;      /* bounds mu on every ray times --majorant-scale */
    double control;       /* --control's value (0 for none) */
    char control_kind[8]; /* none, mean, mid or min */
    int majorant_cells;   /* --majorant-grid */
    double majorant_scale;
    int segmented; /* rays with segments: a grid above one cell, or a camera's rays */
};

/* controls 0: the estimator takes no control (mu_c), so segments get none. */
void volume_request_image_medium(const struct parsed_args *args, int width, int height,
                                 int controls, struct image_medium *out);
void image_medium_free(struct image_medium *m);

#endif
