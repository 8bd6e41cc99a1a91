#include "io/png_map.h"

#include "io/png_file.h"
#include "io/png_library.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define PNG_KEYWORD_MAX 79

/* ---- request validation: all of it before the path is touched ---- */

static int is_valid_png_keyword(const char *key)
{
    size_t length = strlen(key);
    if (length == 0 || length > PNG_KEYWORD_MAX || key[0] == ' ' || key[length - 1] == ' ')
        return 0;
    for (size_t i = 0; i < length; i++) {
        unsigned char c = (unsigned char)key[i];
        if (c < 32 || (c > 126 && c < 161)) /* PNG keywords are printable Latin-1 */
            return 0;
    }
    return 1;
}

/* The width must be finite too: positions divide by it. */
static int is_valid_range(double lo, double hi)
{
    return isfinite(lo) && isfinite(hi) && lo < hi && isfinite(hi - lo);
}

static int validate_lines(const struct map_request *r, char *error, size_t error_size)
{
    if (r->line_count < 0 || (r->line_count > 0 && r->lines == NULL))
        return png_file_fail(error, error_size, "png_map: line_count %d without lines",
                             r->line_count);
    for (int i = 0; i < r->line_count; i++) {
        const struct map_line *line = &r->lines[i];
        if (line->style == NULL)
            return png_file_fail(error, error_size, "png_map: line %d has no style", i);
        if (line->point_count < 2 || line->point_count > PNG_MAP_MAX_POINTS)
            return png_file_fail(error, error_size, "png_map: line %d has %d points, not 2 to %d",
                                 i, line->point_count, PNG_MAP_MAX_POINTS);
        for (int j = 0; j < line->point_count; j++)
            if (!isfinite(line->x[j]) || !isfinite(line->y[j]))
                return png_file_fail(error, error_size, "png_map: line %d point %d is not finite",
                                     i, j);
    }
    return 0;
}

static int validate_text(const struct map_request *r, char *error, size_t error_size)
{
    if (r->text_count < 0 || (r->text_count > 0 && (!r->text_keys || !r->text_values)))
        return png_file_fail(error, error_size, "png_map: text_count %d without keys and values",
                             r->text_count);
    for (int i = 0; i < r->text_count; i++)
        if (r->text_keys[i] == NULL || r->text_values[i] == NULL ||
            !is_valid_png_keyword(r->text_keys[i]))
            return png_file_fail(error, error_size,
                                 "png_map: text chunk %d has an invalid key or value", i);
    return 0;
}

static int validate_request(const struct map_request *r, char *error, size_t error_size)
{
    if (r == NULL || r->values == NULL)
        return png_file_fail(error, error_size, "png_map: no request or no values");
    if (r->width < 1 || r->height < 1 || r->width > PNG_MAP_MAX_SIDE ||
        r->height > PNG_MAP_MAX_SIDE)
        return png_file_fail(error, error_size, "png_map: map %dx%d is empty or over %d px",
                             r->width, r->height, PNG_MAP_MAX_SIDE);
    if (!is_valid_range(r->x_lo, r->x_hi) || !is_valid_range(r->y_lo, r->y_hi))
        return png_file_fail(error, error_size,
                             "png_map: plotted ranges must be finite with lo < hi");
    if (!is_valid_range(r->value_lo, r->value_hi))
        return png_file_fail(error, error_size,
                             "png_map: colour range must be finite with lo < hi");
    if (validate_lines(r, error, error_size) != 0)
        return -1;
    return validate_text(r, error, error_size);
}

/* ---- the image ---- */

struct image {
    unsigned char *pixels; /* RGB, rows top first */
    int width, height;
};

static void set_pixel(const struct image *image, int x, int y, struct rgb8 colour)
{
    unsigned char *p = image->pixels + ((size_t)y * (size_t)image->width + (size_t)x) * 3;
    p[0] = colour.r;
    p[1] = colour.g;
    p[2] = colour.b;
}

static void paint_cells(const struct image *image, const struct map_request *r)
{
    for (int iy = 0; iy < r->height; iy++) {
        for (int ix = 0; ix < r->width; ix++) {
            double value = r->values[(size_t)iy * (size_t)r->width + (size_t)ix];
            /* colormap_viridis clamps */
            struct rgb8 colour =
                isfinite(value)
                    ? colormap_viridis((value - r->value_lo) / (r->value_hi - r->value_lo))
                    : map_nonfinite_colour;
            set_pixel(image, ix, iy, colour);
        }
    }
}

/* ---- overlay lines, in image coordinates ---- */

struct image_point {
    double x, y;
};

static struct image_point image_point_of(const struct map_request *r, double x, double y)
{
    struct image_point point = {(x - r->x_lo) / (r->x_hi - r->x_lo) * r->width,
                                (r->y_hi - y) / (r->y_hi - r->y_lo) * r->height};
    return point;
}

/* Distance from p to segment ab; *t is where the nearest point lies on it, in [0, 1]. */
static double segment_distance(struct image_point p, struct image_point a, struct image_point b,
                               double *t)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    double length_squared = dx * dx + dy * dy;
    *t = 0.0;
    if (length_squared > 0.0) {
        *t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / length_squared;
        *t = *t < 0.0 ? 0.0 : (*t > 1.0 ? 1.0 : *t);
    }
    return hypot(p.x - (a.x + *t * dx), p.y - (a.y + *t * dy));
}

/* First pixel index whose centre is >= lo, and last whose centre is <= hi, clipped to
   [0, count - 1]; an empty span has first > last. */
static void pixel_span(double lo, double hi, int count, int *first, int *last)
{
    double first_index = ceil(lo - 0.5), last_index = floor(hi - 0.5);
    *first = first_index < 0.0 ? 0 : (first_index > count ? count : (int)first_index);
    *last = last_index > count - 1 ? count - 1 : (last_index < -1.0 ? -1 : (int)last_index);
}

/* Whether the style is on at this arc length from the polyline's first point. */
static int dash_covers(const struct map_line_style *style, double distance)
{
    if (style->dash_count == 0)
        return 1;
    double period = 0.0;
    for (int i = 0; i < style->dash_count; i++)
        period += style->dashes[i];
    double along = fmod(distance, period);
    for (int i = 0; i < style->dash_count; i++) {
        if (along < style->dashes[i])
            return i % 2 == 0;
        along -= style->dashes[i];
    }
    return 0;
}

/* Paints the pixels whose centres lie within the half-width of segment ab, scanning only
   its bounding box clipped to the map; start is the arc length at a, for the dashes. */
static void paint_segment(const struct image *image, struct image_point a, struct image_point b,
                          const struct map_line_style *style, double start)
{
    const double half_width = PNG_MAP_LINE_HALF_WIDTH;
    if (!isfinite(a.x) || !isfinite(a.y) || !isfinite(b.x) || !isfinite(b.y))
        return; /* only for points absurdly far out, beyond what a double maps */
    double length = hypot(b.x - a.x, b.y - a.y);
    int x_first, x_last, y_first, y_last;
    pixel_span(fmin(a.x, b.x) - half_width, fmax(a.x, b.x) + half_width, image->width, &x_first,
               &x_last);
    pixel_span(fmin(a.y, b.y) - half_width, fmax(a.y, b.y) + half_width, image->height, &y_first,
               &y_last);
    for (int y = y_first; y <= y_last; y++) {
        for (int x = x_first; x <= x_last; x++) {
            struct image_point centre = {x + 0.5, y + 0.5};
            double t;
            if (segment_distance(centre, a, b, &t) <= half_width &&
                dash_covers(style, start + t * length))
                set_pixel(image, x, y, style->colour);
        }
    }
}

static void paint_line(const struct image *image, const struct map_request *r,
                       const struct map_line *line)
{
    double start = 0.0;
    struct image_point a = image_point_of(r, line->x[0], line->y[0]);
    for (int i = 1; i < line->point_count; i++) {
        struct image_point b = image_point_of(r, line->x[i], line->y[i]);
        paint_segment(image, a, b, line->style, start);
        start += hypot(b.x - a.x, b.y - a.y);
        a = b;
    }
}

int png_map_write(const char *path, const struct map_request *request, char *error,
                  size_t error_size)
{
    if (path == NULL)
        return png_file_fail(error, error_size, "png_map: no path");
    if (validate_request(request, error, error_size) != 0)
        return -1;
    size_t pixel_count = (size_t)request->width * (size_t)request->height;
    struct image image = {pixel_count <= SIZE_MAX / 3 ? malloc(pixel_count * 3) : NULL,
                          request->width, request->height};
    if (image.pixels == NULL)
        return png_file_fail(error, error_size, "png_map: out of memory for a %dx%d image",
                             image.width, image.height);
    paint_cells(&image, request);
    for (int i = 0; i < request->line_count; i++)
        paint_line(&image, request, &request->lines[i]);
    struct png_rgb_image rgb = {image.pixels, image.width, image.height, image.width};
    struct png_text_chunks chunks = {request->text_keys, request->text_values, request->text_count};
    int status = png_file_write_rgb(path, &rgb, &chunks, error, error_size);
    free(image.pixels);
    return status;
}
