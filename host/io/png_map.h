#ifndef TL_PNG_MAP_H
#define TL_PNG_MAP_H

#include <stddef.h>

#include "io/map_style.h"

/* The bare PNG map of one quantity over a plane of configurations (x, y): one pixel per
   configuration, no axes, ticks, colour bar or text in the image (plots with those are
   matplotlib's: tracklab plot). Colours follow io/map_style.h: values through viridis
   (value_lo -> viridis(0), value_hi -> viridis(1), clamped), non-finite values (NaN, +-inf)
   in map_nonfinite_colour.

   Overlay polylines are drawn on the map in the order given (later ones on top), clipped to
   it. A pixel belongs to a line when the distance from its centre to one of the line's
   segments, in image coordinates (x in [0, width] rightwards, y in [0, height] downwards,
   pixel (i, j) centred at (i + 0.5, j + 0.5)), is at most PNG_MAP_LINE_HALF_WIDTH: half a
   pixel plus a hair, so that a centre exactly 0.5 px away is painted whatever the rounding
   (a line lying on a pixel edge is then 2 px wide). A dashed style is on and off for its
   dash lengths in pixels, measured along the polyline from its first point (the projection
   of the pixel centre onto the segment decides). */

#define PNG_MAP_LINE_HALF_WIDTH (0.5 + 1e-6)
#define PNG_MAP_MAX_POINTS 8
#define PNG_MAP_MAX_SIDE 65536

/* An overlay polyline in plane coordinates; points may lie outside the plotted range. */
struct map_line {
    const struct map_line_style *style;
    int point_count;                                     /* 2 .. PNG_MAP_MAX_POINTS */
    double x[PNG_MAP_MAX_POINTS], y[PNG_MAP_MAX_POINTS]; /* finite */
};

struct map_request {
    const double *values; /* width*height, row-major, row 0 = top (largest y) */
    int width, height;    /* configurations = pixels, 1 .. PNG_MAP_MAX_SIDE */
    /* Plotted range, finite with lo < hi: pixel column ix covers x from
       x_lo + ix/width*(x_hi-x_lo) to x_lo + (ix+1)/width*(x_hi-x_lo), and row iy covers y
       downwards from y_hi in the same way. */
    double x_lo, x_hi, y_lo, y_hi;
    double value_lo, value_hi; /* colour range, finite, lo < hi */
    const struct map_line *lines;
    int line_count;
    const char *const *text_keys; /* PNG tEXt chunks, e.g. "quantity" = "log10 variance";
                                     keys are 1-79 printable Latin-1 characters, no leading or
                                     trailing space; values are not NULL */
    const char *const *text_values;
    int text_count;
};

/* Returns 0, or -1 with a one-line message in error. An invalid request never touches
   path; a failure while writing removes what was written (unless path is not a regular
   file, such as a device). Writes exactly to path (the caller does temp+rename). */
int png_map_write(const char *path, const struct map_request *request, char *error,
                  size_t error_size);

#endif
