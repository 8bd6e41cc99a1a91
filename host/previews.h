/* PNG previews of a plane: the measured mean and the measured log10 variance in viridis,
 * with the bounding polyline (yellow), the non-negative-weights line (white) and, on the
 * variance map, the best constant control mu_c = mean(mu) (dashed red).
 *
 * Colour ranges are fixed so that maps compare across profiles: the mean runs from 0 to 2T
 * (T mid-scale), the log10 variance from PREVIEW_LOG10_VARIANCE_LO to _HI; values outside
 * clamp, a zero sample variance shows as the bottom of the scale, and NaN as magenta. The
 * ranges are written into each PNG's text chunks. */
#ifndef TL_PREVIEWS_H
#define TL_PREVIEWS_H

#include "plane_result.h"

#define PREVIEW_LOG10_VARIANCE_LO (-4.0)
#define PREVIEW_LOG10_VARIANCE_HI 4.0

/* Paths of the two previews for a --png PATH: PATH without ".png", then ".mean.png" and
 * ".log10_variance.png". */
void preview_paths(const char *base, char *mean_path, char *variance_path, size_t size);

/* Writes both previews to the given (temporary) paths; failures are runtime errors. */
void previews_write(const char *mean_path, const char *variance_path,
                    const struct plane_result *result);

#endif
