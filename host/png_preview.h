#ifndef TL_PNG_PREVIEW_H
#define TL_PNG_PREVIEW_H

#include <stddef.h>

#include "colormap.h"

/* False-colour PNG preview of one float map over the (mubar, mu_c) plane.

   Cells are painted with viridis; non-finite cells (NaN, +-inf) in magenta, which viridis never
   produces. Overlay lines are drawn on top at the upscaled resolution, lowest priority first:
     - control marker  (mark_control): horizontal line at mu_c = control_mu_c, red #ff3030,
                       dashed 6 px on / 4 px off along x;
     - non-negative weights line: mubar = mu_max - mu_c, white #ffffff;
     - bounding line: mubar = max(mu_max - mu_c, mu_c - mu_min), yellow #ffff00. It is drawn last:
                       below its vertex it coincides with the non-negative line and shows yellow.
   A pixel belongs to a line when the distance from its centre to the exact line, in continuous
   coordinates of the upscaled image, is at most PNG_PREVIEW_LINE_HALF_WIDTH. That is half a pixel
   plus a hair, so a centre exactly 0.5 px away is painted whatever the rounding (a line lying on
   a pixel edge is then 2 px wide). */

#define PNG_PREVIEW_LINE_HALF_WIDTH (0.5 + 1e-6)
/* Largest side, in pixels, of the upscaled image. */
#define PNG_PREVIEW_MAX_SIDE 65536

extern const struct rgb8 png_preview_bounding_colour;    /* yellow #ffff00 */
extern const struct rgb8 png_preview_nonnegative_colour; /* white #ffffff */
extern const struct rgb8 png_preview_control_colour;     /* red #ff3030 */
extern const struct rgb8 png_preview_nonfinite_colour;   /* magenta #ff00ff */

struct plane_axes {    /* pixel centres: mubar = mubar_lo + (ix+0.5)/width*(mubar_hi-mubar_lo); */
    int width, height; /* mu_c = mu_c_hi - (iy+0.5)/height*(mu_c_hi-mu_c_lo) (row 0 = top)   */
    double mubar_lo, mubar_hi, mu_c_lo, mu_c_hi; /* finite, lo < hi */
};

struct preview_request {
    const float *values; /* width*height, row-major, row 0 = top (largest mu_c) */
    struct plane_axes axes;
    double value_lo, value_hi; /* colour range: value_lo -> viridis(0), value_hi -> viridis(1),
                                  clamped; when equal, values below/at/above map to 0/0.5/1 */
    double mu_min, mu_max;     /* of the profile: for the bounding and non-negative lines */
    int mark_control;          /* draw the constant-control marker at mu_c = control_mu_c */
    double control_mu_c;
    int scale; /* integer upscaling factor >= 1: each configuration becomes scale x scale
                  pixels; lines are drawn at the upscaled resolution so they stay thin */
    const char *const *text_keys; /* PNG tEXt chunks, e.g. "quantity" = "log10 variance";
                                     keys are 1-79 printable Latin-1 characters */
    const char *const *text_values;
    int text_count;
};

/* Returns 0, or -1 with a one-line message in error; on failure no file is left at path (an
   invalid request never touches path). Writes exactly to path (the caller does temp+rename). */
int png_preview_write(const char *path, const struct preview_request *request, char *error,
                      size_t error_size);

/* For tests and tools: decode a PNG (any PNG libpng reads, converted to 8-bit RGB) into a
   malloc'd buffer of width*height*3 bytes, row 0 first. Returns 0, or -1 with a message. */
int png_read_rgb(const char *path, int *width, int *height, unsigned char **rgb, char *error,
                 size_t error_size);

/* Copies the value of the tEXt chunk named key (one written before the image data, as
   png_preview_write does) into value, truncated to value_size. Returns 0, or -1 with a message
   when the file cannot be read or has no such chunk. */
int png_read_text(const char *path, const char *key, char *value, size_t value_size, char *error,
                  size_t error_size);

#endif
