/* tracklab advise's calibration of a device's cost model (core/optimise.h) for one estimator
 * on one kind of medium: seconds = c0 x samples + c1 x lookups + c2 x the segment walk's
 * crossings + c3 x its placements. A profile's c0 and c1 come from bench's workload (bump);
 * a volume's from an image of a built-in volume, whose kernel costs more per sample and per
 * lookup (many rays, each a table of knots), with c2 and c3 beside them for an estimator
 * that runs on segments. */
#ifndef TL_CLI_ADVISE_CALIBRATE_H
#define TL_CLI_ADVISE_CALIBRATE_H

#include "cli/arguments.h"
#include "cli/cost_cache.h"

struct calibration {
    struct cost_model model;
    char timed[200]; /* what was timed: "bump at T = 0.05: a 64x64 plane and its half x range" */
};

/* The model of estimator e on target for that kind of medium, timed with the execution
 * options of args (device, kernel requests; args fix no parameter of e); a fit that timing
 * noise made meaningless is replaced by a cruder one, with a warning. known, where not
 * NULL, is a volume's model of an older build: its terms that are not NaN are kept and only
 * the others measured (a model without c3 times the grid's two images alone). */
void advise_calibrate(const struct parsed_args *args, const struct estimator *e,
                      enum cost_medium medium, const struct cl_target *target,
                      const struct cost_model *known, struct calibration *out);

#endif
