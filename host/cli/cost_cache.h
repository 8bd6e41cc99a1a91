/* Cost models kept between runs, per device and estimator, in the user's cache directory
 * ($XDG_CACHE_HOME/tracklab/cost-models.tsv, else ~/.cache/...): one line each, device key,
 * estimator, seconds per sample, seconds per lookup, seconds per segment step ("-" where not
 * measured: an estimator that does not run on segments). A line of an older build, without
 * the last field, reads with per_segment NaN (advise measures that model again where it
 * needs the term); a line that does not parse is ignored (and dropped at the next store). */
#ifndef TL_CLI_COST_CACHE_H
#define TL_CLI_COST_CACHE_H

#include "cl/cl_device.h"
#include "core/optimise.h"

/* The cache file's path, or NULL where neither XDG_CACHE_HOME nor HOME is set. */
const char *cost_cache_path(void);

/* "NAME | PLATFORM | DRIVER": what identifies a device's speed. */
const char *cost_cache_device_key(const struct cl_target *target);

/* 1 and *out if the cache has the model, else 0. */
int cost_cache_find(const char *device_key, const char *estimator, struct cost_model *out);

/* Adds or replaces the model; returns 0, or -1 (with a warning) if it could not be kept. */
int cost_cache_store(const char *device_key, const char *estimator, const struct cost_model *model);

#endif
