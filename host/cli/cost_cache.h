/* Cost models kept between runs, per device, estimator and medium kind, in the user's cache
 * directory ($XDG_CACHE_HOME/tracklab/cost-models.tsv, else ~/.cache/...): one line each,
 * device key, estimator, medium kind ("profile", "volume" or "volume-grid": what it was
 * calibrated on),
 * seconds per sample, seconds per lookup, seconds per crossing and per placement of the
 * segment walk ("-" where not measured: an estimator that does not run on segments, or a
 * profile's model). Lines of older builds still read: without the medium kind (four or
 * five fields) a profile's; with it, six fields, without the placements' term. Their
 * segment step term, calibrated where the walk mostly crosses, reads as per_crossing; a
 * term a line lacks is NaN (not measured, so that advise measures it). A line that does
 * not parse is ignored (and dropped at the next store). */
#ifndef TL_CLI_COST_CACHE_H
#define TL_CLI_COST_CACHE_H

#include "cl/cl_device.h"
#include "core/optimise.h"

/* The cache file's path, or NULL where neither XDG_CACHE_HOME nor HOME is set. */
const char *cost_cache_path(void);

/* "NAME | PLATFORM | DRIVER": what identifies a device's speed. */
const char *cost_cache_device_key(const struct cl_target *target);

/* What a model was calibrated on, and is used for: a profile's plane, or a volume's image
 * (whose kernel costs more per sample and per lookup: many rays, each a table of knots), or
 * one with grid lookups (--lookup grid: each lookup a trilinear interpolation of voxels). */
enum cost_medium { COST_PROFILE, COST_VOLUME, COST_VOLUME_GRID };
/* "profile", "volume", "volume-grid": the cache's field. */
const char *cost_medium_name(enum cost_medium medium);

/* 1 and *out if the cache has the model, else 0. */
int cost_cache_find(const char *device_key, const char *estimator, enum cost_medium medium,
                    struct cost_model *out);

/* Adds or replaces the model; returns 0, or -1 (with a warning) if it could not be kept. */
int cost_cache_store(const char *device_key, const char *estimator, enum cost_medium medium,
                     const struct cost_model *model);

#endif
