/* A run: everything that defines its numbers (what a partial result records and a merge
 * checks), and what the host derives from it per configuration before anything runs:
 * parameters, closed forms, the precision, the point cap, the shift. */
#ifndef TL_CORE_RUN_H
#define TL_CORE_RUN_H

#include "core/estimator.h"
#include "core/plane.h"
#include "core/poisson.h"
#include "core/precision.h"
#include "core/profile.h"

#include <stdint.h>

/* The kinds of control a majorant grid's cell gives a segment (--control): 0 (ratio
 * tracking), the mean of mu over the cell, the midpoint of its minorant and bound, the
 * minorant. Their words, NULL-terminated, are --control's and the partial results'. */
enum control_kind { CONTROL_NONE, CONTROL_MEAN, CONTROL_MID, CONTROL_MIN, CONTROL_KINDS };
extern const char *const CONTROL_NAMES[CONTROL_KINDS + 1];
const char *control_kind_name(enum control_kind kind);

/* What defines an image run's medium beyond its rays, as its partial results record it: a
 * merge or a resume rebuilds the run from them and refuses parts of another medium. */
struct image_source {
    char volume[256]; /* --volume as given (a path may differ between machines: not compared) */
    char view[32];
    double density_scale, majorant_scale;
    int majorant_grid;
    char control[8];  /* --control's kind (none where the estimator takes none) */
    char filter[12];  /* --filter: trilinear or nearest */
    char camera[128]; /* --camera's EYE:TARGET:FOV where view is "camera" */
    int empty_rays;   /* rays of zero density in the whole image, not only the tile */
    uint64_t digest;  /* run_image_digest of the whole image's rays */
};

struct run_definition {
    const struct estimator *estimator;
    double fixed[ESTIMATOR_MAX_PARAMS]; /* every parameter's value off the axes */
    struct plane plane;
    struct tile tile; /* the configurations this run renders */
    struct profile profile;
    /* An image run (a view of a volume): pixel (ix, iy) sees its own ray, rays[iy * width +
     * ix], and every parameter is fixed; a ray of zero depth is empty (T = 1, nothing to
     * run). NULL for a plane run, where every configuration sees `profile`. */
    struct profile *rays;
    struct image_source image;
    /* Grid lookups (--lookup grid): the kernels look mu up in the volume's voxels
     * (kernels/tl_profile.h's grid layout, grid_values floats) along each ray's line
     * (profile.line) in place of its knots; NULL for table lookups. The closed forms use
     * the knots either way. */
    const float *grid;
    size_t grid_values;
    /* The run's lookups are grid lookups: set with grid, and in a run read back from grid
     * lookups' partial results, which hold no voxels (merge runs no kernel; resume refuses). */
    int grid_lookup;
    /* Its bricked layout (host/cl/grid_bricks.h), counted once: floats and bricks. */
    size_t grid_brick_values, grid_brick_count;
    char image_choice[128];      /* how its mubar and mu_c were chosen: "majorant grid 1, ..." */
    double target_transmittance; /* 0 where the profile's own values are kept */
    unsigned sampling;
    enum precision_policy precision;
    uint32_t seed, stream;
    uint64_t samples;                  /* N per configuration of the whole run */
    uint64_t sample_begin, sample_end; /* the samples this run renders */
    uint64_t max_lookups;              /* the work bound */
};

/* One configuration, host side. */
struct config_setup {
    int index;                        /* in the whole plane: iy * width + ix */
    struct estimator_context context; /* its medium */
    int empty;                        /* its ray meets no density: T = 1 exactly, not run */
    double params[ESTIMATOR_MAX_PARAMS];
    double kernel_params[ESTIMATOR_MAX_PARAMS];
    double log_scale; /* Y = exp(log_scale) * weight */
    double shift;     /* the expected weight */
    double expected_points, points_quantile;
    struct segment_steps steps; /* its walk through majorant segments (none without them) */
    int use_double;
    double rounding_bias; /* bound on the relative bias from per-sample rounding */
    unsigned flags;       /* FLAG_* */
    uint32_t poisson_first, poisson_pieces;
    struct estimator_reference reference;
};

struct run_setup {
    const struct run_definition *run;
    struct estimator_context context; /* the run's profile (an image run's densest ray) */
    int count;                        /* configurations of the tile, row by row */
    struct config_setup *configs;
    struct poisson_tables poisson;
    int double_count;
    double expected_lookups; /* of the samples in [sample_begin, sample_end) */
    /* Wall time of the set-up: the closed forms (costs, means, moments) and the rest (the
     * kernels' parameters, precision, Poisson tables). */
    double closed_form_seconds, planning_seconds;
};

/* The parameters of plane pixel (ix, iy): the fixed ones with the axes' values. */
void run_config_params(const struct run_definition *run, int ix, int iy,
                       double params[ESTIMATOR_MAX_PARAMS]);

/* Derives every configuration of the tile. A configuration the precision policy cannot run,
 * or a run beyond max_lookups, is a usage error naming the limit and what to change. */
void run_setup_build(struct run_setup *setup, const struct run_definition *run,
                     int device_has_fp64);

/* Every refusal run_setup_build would make (precision, Poisson pieces, the work bound),
 * without the closed forms, which take the time: the scale of the weights is taken from T
 * where a closed-form mean would set it. */
void run_setup_check(const struct run_definition *run, int device_has_fp64);
void run_setup_free(struct run_setup *setup);

/* The transmittance exp(-int mu) of the run's profile. */
double run_transmittance(const struct run_definition *run);

/* FNV-1a of a ray's knots and majorant segments (boundaries, majorants, controls), and of
 * an image's rays (count of them, row by row) through their digests: equal digests, the
 * same medium. */
uint64_t run_ray_digest(const struct profile *ray);
uint64_t run_image_digest(const struct profile *rays, int count);

/* Writes image_choice from the run's image source (its majorant grid, scale and control). */
void run_image_choice(struct run_definition *run);

/* A volume ray's profile name, the same wherever a ray is made (volume_request.c) or read
 * back (a partial result): "VOLUME LOOKING ray U,V density scale S", LOOKING "view +z" or
 * "camera EYE:TARGET:FOV" (run_looking), and " filter nearest" for the nearest-voxel filter
 * (trilinear, the default, adds nothing). */
void run_ray_name(char *out, size_t size, const char *volume, const char *looking, double u,
                  double v, double density_scale, const char *filter);

/* Whether an image's rays carry majorant segments: on a grid above one cell, or a camera's
 * rays (view "camera"), which differ in length and so carry their majorants as one each. */
int run_image_segmented(int majorant_grid, const char *view);

/* Whether the run's rays carry majorant segments (an image run, run_image_segmented), whose
 * walks the kernels count: its crossings are columns and its records hold them. */
int run_walks_segments(const struct run_definition *run);

/* How an image source looks at its volume, in words: "view +z", or "camera EYE:TARGET:FOV"
 * where its view is "camera". */
void run_looking(char *out, size_t size, const char *view, const char *camera);

/* The profile plane pixel `index` sees. */
const struct profile *run_profile_at(const struct run_definition *run, int index);

#endif
