#include "png_preview.h"

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

const struct rgb8 png_preview_bounding_colour = {0xff, 0xff, 0x00};
const struct rgb8 png_preview_nonnegative_colour = {0xff, 0xff, 0xff};
const struct rgb8 png_preview_control_colour = {0xff, 0x30, 0x30};
const struct rgb8 png_preview_nonfinite_colour = {0xff, 0x00, 0xff};

/* Lines are built a little beyond the image so that their ends never show inside it. */
#define OVERLAY_MARGIN_PX 2.0
#define CONTROL_DASH_ON_PX 6
#define CONTROL_DASH_OFF_PX 4
#define PNG_KEYWORD_MAX 79
#define LIBPNG_MESSAGE_SIZE 200

static void set_error(char *error, size_t error_size, const char *format, ...)
{
    if (error == NULL || error_size == 0)
        return;
    va_list args;
    va_start(args, format);
    vsnprintf(error, error_size, format, args);
    va_end(args);
}

/* ---- request validation ---- */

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

static int is_valid_range(double lo, double hi)
{
    return isfinite(lo) && isfinite(hi) && lo < hi;
}

static int validate_axes(const struct plane_axes *axes, int scale, char *error, size_t error_size)
{
    if (scale < 1) {
        set_error(error, error_size, "png_preview: scale %d is not >= 1", scale);
        return -1;
    }
    if (axes->width < 1 || axes->height < 1 || axes->width > PNG_PREVIEW_MAX_SIDE / scale ||
        axes->height > PNG_PREVIEW_MAX_SIDE / scale) {
        set_error(error, error_size, "png_preview: image %dx%d at scale %d is empty or over %d px",
                  axes->width, axes->height, scale, PNG_PREVIEW_MAX_SIDE);
        return -1;
    }
    if (!is_valid_range(axes->mubar_lo, axes->mubar_hi) ||
        !is_valid_range(axes->mu_c_lo, axes->mu_c_hi)) {
        set_error(error, error_size, "png_preview: axis ranges must be finite with lo < hi");
        return -1;
    }
    return 0;
}

static int validate_text(const struct preview_request *request, char *error, size_t error_size)
{
    if (request->text_count < 0 ||
        (request->text_count > 0 && (!request->text_keys || !request->text_values))) {
        set_error(error, error_size, "png_preview: text_count %d without keys and values",
                  request->text_count);
        return -1;
    }
    for (int i = 0; i < request->text_count; i++) {
        const char *key = request->text_keys[i];
        if (key == NULL || request->text_values[i] == NULL || !is_valid_png_keyword(key)) {
            set_error(error, error_size, "png_preview: text chunk %d has an invalid key or value",
                      i);
            return -1;
        }
    }
    return 0;
}

static int validate_request(const struct preview_request *request, char *error, size_t error_size)
{
    if (request == NULL || request->values == NULL) {
        set_error(error, error_size, "png_preview: no request or no values");
        return -1;
    }
    if (validate_axes(&request->axes, request->scale, error, error_size) != 0)
        return -1;
    if (!isfinite(request->value_lo) || !isfinite(request->value_hi)) {
        set_error(error, error_size, "png_preview: colour range is not finite");
        return -1;
    }
    if (!isfinite(request->mu_min) || !isfinite(request->mu_max) ||
        request->mu_min > request->mu_max) {
        set_error(error, error_size, "png_preview: mu_min, mu_max must be finite, min <= max");
        return -1;
    }
    if (request->mark_control && !isfinite(request->control_mu_c)) {
        set_error(error, error_size, "png_preview: control_mu_c is not finite");
        return -1;
    }
    return validate_text(request, error, error_size);
}

/* ---- the image and its cells ---- */

struct rgb_image {
    unsigned char *pixels; /* width*height*3, row 0 first */
    int width, height;
};

static int image_create(struct rgb_image *image, int width, int height)
{
    image->width = width;
    image->height = height;
    image->pixels = malloc((size_t)width * (size_t)height * 3);
    return image->pixels ? 0 : -1;
}

static void image_set(struct rgb_image *image, int x, int y, struct rgb8 colour)
{
    unsigned char *pixel = image->pixels + ((size_t)y * (size_t)image->width + (size_t)x) * 3;
    pixel[0] = colour.r;
    pixel[1] = colour.g;
    pixel[2] = colour.b;
}

static double colour_position(double value, double lo, double hi)
{
    if (lo == hi) /* empty range: a step at lo, so a constant map still renders */
        return value < lo ? 0.0 : (value > lo ? 1.0 : 0.5);
    return (value - lo) / (hi - lo); /* colormap_viridis clamps */
}

static struct rgb8 cell_colour(float value, double lo, double hi)
{
    if (!isfinite(value))
        return png_preview_nonfinite_colour;
    return colormap_viridis(colour_position(value, lo, hi));
}

static void paint_block(struct rgb_image *image, int x0, int y0, int size, struct rgb8 colour)
{
    for (int y = y0; y < y0 + size; y++)
        for (int x = x0; x < x0 + size; x++)
            image_set(image, x, y, colour);
}

static void paint_cells(struct rgb_image *image, const struct preview_request *request)
{
    const struct plane_axes *axes = &request->axes;
    int scale = request->scale;
    for (int iy = 0; iy < axes->height; iy++) {
        for (int ix = 0; ix < axes->width; ix++) {
            float value = request->values[(size_t)iy * (size_t)axes->width + (size_t)ix];
            struct rgb8 colour = cell_colour(value, request->value_lo, request->value_hi);
            paint_block(image, ix * scale, iy * scale, scale, colour);
        }
    }
}

/* ---- overlay lines ---- */

/* Continuous coordinates of the upscaled image: x in [0, width] rightwards, y in [0, height]
   downwards; pixel (ix, iy) has its centre at (ix + 0.5, iy + 0.5). */
struct image_point {
    double x, y;
};

struct line_style {
    struct rgb8 colour;
    int dash_on, dash_off; /* pixels along x; dash_off == 0 for a solid line */
};

/* Maps plane configurations to image coordinates of the upscaled image. */
struct plane_mapping {
    const struct plane_axes *axes;
    double width_px, height_px;
};

static struct plane_mapping plane_mapping_of(const struct preview_request *request)
{
    struct plane_mapping mapping = {&request->axes, (double)request->axes.width * request->scale,
                                    (double)request->axes.height * request->scale};
    return mapping;
}

static struct image_point image_point_of(const struct plane_mapping *mapping, double mubar,
                                         double mu_c)
{
    const struct plane_axes *axes = mapping->axes;
    struct image_point point = {
        (mubar - axes->mubar_lo) / (axes->mubar_hi - axes->mubar_lo) * mapping->width_px,
        (axes->mu_c_hi - mu_c) / (axes->mu_c_hi - axes->mu_c_lo) * mapping->height_px};
    return point;
}

static double mu_c_at_image_y(const struct plane_mapping *mapping, double y)
{
    const struct plane_axes *axes = mapping->axes;
    return axes->mu_c_hi - y / mapping->height_px * (axes->mu_c_hi - axes->mu_c_lo);
}

static double distance_to_segment(struct image_point p, struct image_point a, struct image_point b)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    double length_squared = dx * dx + dy * dy;
    double t = 0.0;
    if (length_squared > 0.0) {
        t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / length_squared;
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    }
    return hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

/* First pixel index whose centre is >= lo, and last whose centre is <= hi, clipped to
   [0, count - 1]; an empty span has first > last. */
static void pixel_span(double lo, double hi, int count, int *first, int *last)
{
    double first_index = ceil(lo - 0.5), last_index = floor(hi - 0.5);
    *first = first_index < 0.0 ? 0 : (first_index > count ? count : (int)first_index);
    *last = last_index > count - 1 ? count - 1 : (last_index < -1.0 ? -1 : (int)last_index);
}

static int dash_covers(const struct line_style *style, int x)
{
    if (style->dash_off == 0)
        return 1;
    return x % (style->dash_on + style->dash_off) < style->dash_on;
}

/* Paints every pixel whose centre lies within the half-width of segment ab, scanning only the
   segment's bounding box. */
static void paint_segment(struct rgb_image *image, struct image_point a, struct image_point b,
                          const struct line_style *style)
{
    const double half_width = PNG_PREVIEW_LINE_HALF_WIDTH;
    if (!isfinite(a.x) || !isfinite(a.y) || !isfinite(b.x) || !isfinite(b.y))
        return;
    int x_first, x_last, y_first, y_last;
    pixel_span(fmin(a.x, b.x) - half_width, fmax(a.x, b.x) + half_width, image->width, &x_first,
               &x_last);
    pixel_span(fmin(a.y, b.y) - half_width, fmax(a.y, b.y) + half_width, image->height, &y_first,
               &y_last);
    for (int y = y_first; y <= y_last; y++) {
        for (int x = x_first; x <= x_last; x++) {
            struct image_point centre = {x + 0.5, y + 0.5};
            if (distance_to_segment(centre, a, b) <= half_width && dash_covers(style, x))
                image_set(image, x, y, style->colour);
        }
    }
}

static void paint_polyline(struct rgb_image *image, const struct image_point *points, int count,
                           const struct line_style *style)
{
    for (int i = 0; i + 1 < count; i++)
        paint_segment(image, points[i], points[i + 1], style);
}

static double bounding_mubar(double mu_c, double mu_min, double mu_max)
{
    return fmax(mu_max - mu_c, mu_c - mu_min);
}

/* The V: its two ends just beyond the top and bottom edges, and the vertex between them when
   it lies in that band (elsewhere the visible part is straight). */
static void paint_bounding_line(struct rgb_image *image, const struct plane_mapping *mapping,
                                const struct preview_request *request)
{
    double mu_c_top = mu_c_at_image_y(mapping, -OVERLAY_MARGIN_PX);
    double mu_c_bottom = mu_c_at_image_y(mapping, mapping->height_px + OVERLAY_MARGIN_PX);
    double mu_c_vertex = 0.5 * (request->mu_min + request->mu_max);
    struct image_point points[3];
    int count = 0;
    points[count++] = image_point_of(
        mapping, bounding_mubar(mu_c_top, request->mu_min, request->mu_max), mu_c_top);
    if (mu_c_vertex < mu_c_top && mu_c_vertex > mu_c_bottom)
        points[count++] =
            image_point_of(mapping, 0.5 * (request->mu_max - request->mu_min), mu_c_vertex);
    points[count++] = image_point_of(
        mapping, bounding_mubar(mu_c_bottom, request->mu_min, request->mu_max), mu_c_bottom);
    struct line_style style = {png_preview_bounding_colour, 0, 0};
    paint_polyline(image, points, count, &style);
}

static void paint_nonnegative_line(struct rgb_image *image, const struct plane_mapping *mapping,
                                   const struct preview_request *request)
{
    double mu_c_top = mu_c_at_image_y(mapping, -OVERLAY_MARGIN_PX);
    double mu_c_bottom = mu_c_at_image_y(mapping, mapping->height_px + OVERLAY_MARGIN_PX);
    struct image_point points[2] = {
        image_point_of(mapping, request->mu_max - mu_c_top, mu_c_top),
        image_point_of(mapping, request->mu_max - mu_c_bottom, mu_c_bottom)};
    struct line_style style = {png_preview_nonnegative_colour, 0, 0};
    paint_polyline(image, points, 2, &style);
}

static void paint_control_marker(struct rgb_image *image, const struct plane_mapping *mapping,
                                 const struct preview_request *request)
{
    double y = image_point_of(mapping, 0.0, request->control_mu_c).y;
    struct image_point points[2] = {{-OVERLAY_MARGIN_PX, y},
                                    {mapping->width_px + OVERLAY_MARGIN_PX, y}};
    struct line_style style = {png_preview_control_colour, CONTROL_DASH_ON_PX, CONTROL_DASH_OFF_PX};
    paint_polyline(image, points, 2, &style);
}

/* Lowest priority first, so the bounding line ends up on top. */
static void paint_overlays(struct rgb_image *image, const struct preview_request *request)
{
    struct plane_mapping mapping = plane_mapping_of(request);
    if (request->mark_control)
        paint_control_marker(image, &mapping, request);
    paint_nonnegative_line(image, &mapping, request);
    paint_bounding_line(image, &mapping, request);
}

/* ---- libpng plumbing ----
   libpng reports errors by longjmp. Everything that must survive the jump lives in a state
   struct owned by the caller of the function that calls setjmp, so it is never indeterminate. */

static void on_libpng_error(png_structp png, png_const_charp message)
{
    char *buffer = png_get_error_ptr(png);
    snprintf(buffer, LIBPNG_MESSAGE_SIZE, "%s", message);
    png_longjmp(png, 1);
}

static void on_libpng_warning(png_structp png, png_const_charp message)
{
    (void)png;
    (void)message; /* warnings do not affect the result; keep stderr quiet */
}

struct png_write_state {
    FILE *file;
    png_structp png;
    png_infop info;
    png_textp texts;
    char message[LIBPNG_MESSAGE_SIZE];
};

static png_textp make_png_texts(const struct preview_request *request)
{
    png_textp texts =
        calloc(request->text_count > 0 ? (size_t)request->text_count : 1, sizeof *texts);
    if (texts == NULL)
        return NULL;
    for (int i = 0; i < request->text_count; i++) {
        texts[i].compression = PNG_TEXT_COMPRESSION_NONE;
        texts[i].key = (png_charp)request->text_keys[i]; /* libpng copies, never writes */
        texts[i].text = (png_charp)request->text_values[i];
    }
    return texts;
}

static int write_png_guarded(struct png_write_state *state, const struct rgb_image *image,
                             int text_count)
{
    if (setjmp(png_jmpbuf(state->png)))
        return -1;
    png_init_io(state->png, state->file);
    png_set_IHDR(state->png, state->info, (png_uint_32)image->width, (png_uint_32)image->height, 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    if (text_count > 0)
        png_set_text(state->png, state->info, state->texts, text_count);
    png_write_info(state->png, state->info);
    size_t row_bytes = (size_t)image->width * 3;
    for (int y = 0; y < image->height; y++)
        png_write_row(state->png, image->pixels + (size_t)y * row_bytes);
    png_write_end(state->png, state->info);
    return 0;
}

static int write_png_file(const char *path, const struct rgb_image *image,
                          const struct preview_request *request, char *error, size_t error_size)
{
    struct png_write_state state = {0};
    state.texts = make_png_texts(request);
    if (state.texts == NULL) {
        set_error(error, error_size, "png_preview: out of memory");
        return -1;
    }
    state.file = fopen(path, "wb");
    if (state.file == NULL) {
        set_error(error, error_size, "png_preview: cannot create %s: %s", path, strerror(errno));
        free(state.texts);
        return -1;
    }
    int status = -1;
    snprintf(state.message, sizeof state.message, "cannot set up libpng");
    state.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state.message, on_libpng_error,
                                        on_libpng_warning);
    if (state.png != NULL)
        state.info = png_create_info_struct(state.png);
    if (state.info != NULL)
        status = write_png_guarded(&state, image, request->text_count);
    png_destroy_write_struct(&state.png, &state.info);
    if (fclose(state.file) != 0 && status == 0) {
        snprintf(state.message, sizeof state.message, "%s", strerror(errno));
        status = -1;
    }
    free(state.texts);
    if (status != 0) {
        remove(path);
        set_error(error, error_size, "png_preview: writing %s failed: %s", path, state.message);
    }
    return status;
}

int png_preview_write(const char *path, const struct preview_request *request, char *error,
                      size_t error_size)
{
    if (path == NULL) {
        set_error(error, error_size, "png_preview: no path");
        return -1;
    }
    if (validate_request(request, error, error_size) != 0)
        return -1;
    struct rgb_image image;
    if (image_create(&image, request->axes.width * request->scale,
                     request->axes.height * request->scale) != 0) {
        set_error(error, error_size, "png_preview: out of memory for the image");
        return -1;
    }
    paint_cells(&image, request);
    paint_overlays(&image, request);
    int status = write_png_file(path, &image, request, error, error_size);
    free(image.pixels);
    return status;
}

/* ---- reading back ---- */

struct png_read_state {
    FILE *file;
    png_structp png;
    png_infop info;
    unsigned char *rgb;
    int width, height;
    char message[LIBPNG_MESSAGE_SIZE];
};

static int open_png_reader(struct png_read_state *state, const char *path)
{
    unsigned char signature[8];
    state->file = fopen(path, "rb");
    if (state->file == NULL) {
        snprintf(state->message, sizeof state->message, "%s", strerror(errno));
        return -1;
    }
    if (fread(signature, 1, sizeof signature, state->file) != sizeof signature ||
        png_sig_cmp(signature, 0, sizeof signature) != 0) {
        snprintf(state->message, sizeof state->message, "not a PNG file");
        return -1;
    }
    snprintf(state->message, sizeof state->message, "cannot set up libpng");
    state->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, state->message, on_libpng_error,
                                        on_libpng_warning);
    if (state->png != NULL)
        state->info = png_create_info_struct(state->png);
    return state->info != NULL ? 0 : -1;
}

static void close_png_reader(struct png_read_state *state)
{
    if (state->png != NULL)
        png_destroy_read_struct(&state->png, state->info ? &state->info : NULL, NULL);
    if (state->file != NULL)
        fclose(state->file);
}

/* Reads the header and asks libpng to convert whatever it holds to 8-bit RGB. */
static void read_header_as_rgb8(struct png_read_state *state)
{
    png_init_io(state->png, state->file);
    png_set_sig_bytes(state->png, 8);
    png_read_info(state->png, state->info);
    png_set_expand(state->png);
    png_set_strip_16(state->png);
    png_set_strip_alpha(state->png);
    png_set_gray_to_rgb(state->png);
}

static int read_rgb_guarded(struct png_read_state *state)
{
    if (setjmp(png_jmpbuf(state->png)))
        return -1;
    read_header_as_rgb8(state);
    int passes = png_set_interlace_handling(state->png);
    png_read_update_info(state->png, state->info);
    if (png_get_channels(state->png, state->info) != 3 ||
        png_get_bit_depth(state->png, state->info) != 8)
        png_error(state->png, "cannot convert to 8-bit RGB");
    state->width = (int)png_get_image_width(state->png, state->info);
    state->height = (int)png_get_image_height(state->png, state->info);
    size_t row_bytes = (size_t)state->width * 3;
    if (state->width < 1 || state->height < 1 || (size_t)state->height > SIZE_MAX / row_bytes)
        png_error(state->png, "image size out of range");
    state->rgb = malloc(row_bytes * (size_t)state->height);
    if (state->rgb == NULL)
        png_error(state->png, "out of memory");
    for (int pass = 0; pass < passes; pass++)
        for (int y = 0; y < state->height; y++)
            png_read_row(state->png, state->rgb + (size_t)y * row_bytes, NULL);
    png_read_end(state->png, NULL);
    return 0;
}

int png_read_rgb(const char *path, int *width, int *height, unsigned char **rgb, char *error,
                 size_t error_size)
{
    struct png_read_state state = {0};
    int status = open_png_reader(&state, path);
    if (status == 0)
        status = read_rgb_guarded(&state);
    close_png_reader(&state);
    if (status != 0) {
        free(state.rgb);
        set_error(error, error_size, "png_read_rgb: %s: %s", path, state.message);
        return -1;
    }
    *width = state.width;
    *height = state.height;
    *rgb = state.rgb;
    return 0;
}

static int read_text_guarded(struct png_read_state *state, const char *key, char *value,
                             size_t value_size)
{
    if (setjmp(png_jmpbuf(state->png)))
        return -1;
    png_init_io(state->png, state->file);
    png_set_sig_bytes(state->png, 8);
    png_read_info(state->png, state->info);
    png_textp texts = NULL;
    int count = png_get_text(state->png, state->info, &texts, NULL);
    for (int i = 0; i < count; i++) {
        if (strcmp(texts[i].key, key) == 0) {
            snprintf(value, value_size, "%s", texts[i].text ? texts[i].text : "");
            return 0;
        }
    }
    snprintf(state->message, sizeof state->message, "no tEXt chunk \"%s\"", key);
    return -1;
}

int png_read_text(const char *path, const char *key, char *value, size_t value_size, char *error,
                  size_t error_size)
{
    struct png_read_state state = {0};
    int status = open_png_reader(&state, path);
    if (status == 0)
        status = read_text_guarded(&state, key, value, value_size);
    close_png_reader(&state);
    if (status != 0)
        set_error(error, error_size, "png_read_text: %s: %s", path, state.message);
    return status;
}
