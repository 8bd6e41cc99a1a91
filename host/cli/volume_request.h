/* The medium of a run given as one ray of a volume (--volume, --view, --ray,
 * --density-scale): its profile, built exactly from the voxels (volume/ray_profile.h). */
#ifndef TL_CLI_VOLUME_REQUEST_H
#define TL_CLI_VOLUME_REQUEST_H

#include "cli/arguments.h"
#include "core/profile.h"

/* Whether the options name a volume; usage errors for volume options without --volume,
 * or --volume beside --profile. */
int volume_requested(const struct parsed_args *args);

/* Loads the volume and builds the ray's profile (scale 1, the volume's own values; all 0
 * where the ray meets no density). */
void volume_request_profile(const struct parsed_args *args, struct profile *profile);

/* The image of the view (--view) of the volume, width x height pixels: the rays through
 * the pixel centres (u = (ix + 0.5) / width, v = (iy + 0.5) / height) that meet density,
 * as profiles (*profiles malloc'd, free each with profile_free). Returns how many; *empty
 * gets how many rays missed (T = 1 exactly, nothing to estimate); *densest the index of the
 * ray of largest optical depth and (u, v) its point. */
int volume_request_image(const struct parsed_args *args, int width, int height,
                         struct profile **profiles, int *empty, double densest[2]);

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
};

/* controls 0: the estimator takes no control (mu_c), so segments get none. */
void volume_request_image_medium(const struct parsed_args *args, int width, int height,
                                 int controls, struct image_medium *out);
void image_medium_free(struct image_medium *m);

#endif
