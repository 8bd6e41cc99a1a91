/* The colour convention of the maps: the colour map (viridis, io/colormap.h), the colour of
 * cells without a finite value, and each overlay style's colour and dashes, in drawing order.
 * The table is generated at configure time from python/tracklab/map_style.json, which
 * matplotlib reads too (tools/map_style.cmake): edit the JSON, not C. */
#ifndef TL_IO_MAP_STYLE_H
#define TL_IO_MAP_STYLE_H

#include "io/colormap.h"

#define MAP_STYLE_MAX_DASHES 8

struct map_line_style {
    const char *style; /* the overlay style's name in the metadata: "bounding" */
    struct rgb8 colour;
    int dash_count; /* 0: solid; otherwise on, off, on, off ... in line widths (pixels) */
    double dashes[MAP_STYLE_MAX_DASHES];
};

extern const struct rgb8 map_nonfinite_colour;
extern const struct map_line_style map_line_styles[]; /* later entries drawn on top */
extern const int map_line_style_count;

/* The entry of an overlay style's name, or NULL. */
const struct map_line_style *map_line_style_named(const char *style);

#endif
