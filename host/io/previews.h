/* The bare PNG maps of a result (io/png_map.h): the measured mean and the measured log10
 * variance, one pixel per configuration, with the estimator's overlay lines (the optimum on
 * the variance map only), in the colours of io/map_style.h. Decorated plots, with axes and a
 * colour bar, are tracklab plot's.
 *
 * Colour ranges are fixed so that maps compare across profiles: the mean runs from 0 to 2T
 * (T mid-scale), the log10 variance from PREVIEW_LOG10_VARIANCE_LO to _HI; values outside
 * clamp, a zero sample variance shows as the bottom of the scale, a negative one as not
 * finite. The ranges are in each PNG's text chunks. */
#ifndef TL_IO_PREVIEWS_H
#define TL_IO_PREVIEWS_H

#include "core/result.h"

#include <stddef.h>

#define PREVIEW_LOG10_VARIANCE_LO (-4.0)
#define PREVIEW_LOG10_VARIANCE_HI 4.0

/* The two maps of --png BASE: BASE (without ".png") + ".mean.png" and ".log10_variance.png".
 * A BASE that is a directory, or names one (ends in '/'), is a usage error for option. */
void preview_paths(const char *option, const char *base, char *mean_path, char *variance_path,
                   size_t size);

/* Writes both maps to the given (temporary) paths; failures are runtime errors. */
void previews_write(const char *mean_path, const char *variance_path, const struct result *result);

#endif
