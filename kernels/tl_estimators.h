/* Everything an estimator file builds on, then every estimator of estimators/list.h (the
 * build generates tl_estimator_files.h, one include per line of the list). */
#ifndef TL_ESTIMATORS_H
#define TL_ESTIMATORS_H

#include "tl_accumulate.h"
#include "tl_process.h"
#include "tl_profile.h"

/* Where an estimator's points come from (TL_NAME_POINTS; see tl_driver.h). */
#define TL_POINTS_PROCESS 0
#define TL_POINTS_OWN 1
#define TL_POINTS_EITHER 2

/* Which points read a decision uniform (TL_NAME_DECISIONS(sampling); see tl_driver.h). */
#define TL_DECISIONS_NONE 0
#define TL_DECISIONS_EVERY_POINT 1
#define TL_DECISIONS_FIRST_BLOCK 2 /* only the points of a sample's first block */

/* Whether the driver draws this iteration's decisions: `going` the lanes that look up
 * points, at `block` of their samples. */
TL_FUNC int tl_draws_decisions(int decides, tl_vmask going, tl_vuint block)
{
    if (decides == TL_DECISIONS_FIRST_BLOCK)
        return TL_ANY(TL_IMASK(going) & TL_MASK(block == 0u));
    return decides == TL_DECISIONS_EVERY_POINT;
}

#include "tl_estimator_files.h"

#endif
