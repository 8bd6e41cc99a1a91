/* Tests for the bare PNG map (io/png_map.h) and the colour convention it draws with
   (io/map_style.h, generated from python/tracklab/map_style.json): one pixel per
   configuration, values through viridis, non-finite cells and overlay lines in the
   convention's colours and dashes, exact line geometry computed independently of the
   writer, and requests refused before the path is touched. tests/python/test_plot.py checks
   the same maps, written by tracklab render, against matplotlib's reading of the JSON.
   Usage: test_png_map SCRATCH_DIR (made if missing; the PNGs are left there). */
#define _POSIX_C_SOURCE 200809L /* mkdir */

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "core/estimator.h"
#include "io/colormap.h"
#include "io/png_map.h"
#include "png_reader.h"

/* ---- scratch files and decoded images ---- */

static const char *scratch_dir = ".";

static void scratch_path(char *path, size_t size, const char *name)
{
    snprintf(path, size, "%s/%s", scratch_dir, name);
}

struct decoded {
    int width, height;
    unsigned char *rgb;
};

static int colours_equal(struct rgb8 a, struct rgb8 b)
{
    return a.r == b.r && a.g == b.g && a.b == b.b;
}

/* Outside the image: a colour the writer never uses, so a wrongly sized image fails checks
   instead of crashing the test. */
static struct rgb8 pixel_at(const struct decoded *image, int x, int y)
{
    if (x < 0 || y < 0 || x >= image->width || y >= image->height)
        return (struct rgb8){0x01, 0x02, 0x03};
    const unsigned char *p = image->rgb + ((size_t)y * (size_t)image->width + (size_t)x) * 3;
    return (struct rgb8){p[0], p[1], p[2]};
}

static int is_colour(const struct decoded *image, int x, int y, struct rgb8 colour)
{
    return colours_equal(pixel_at(image, x, y), colour);
}

/* Writes the request to name and decodes it, checking that the image has one pixel per
   configuration; returns 0, or -1 after a failed check. */
static int write_and_read(const char *name, const struct map_request *request,
                          struct decoded *image)
{
    char path[4200], error[256] = "";
    scratch_path(path, sizeof path, name);
    image->rgb = NULL;
    if (png_map_write(path, request, error, sizeof error) != 0) {
        CHECK(0, "%s: png_map_write failed: %s", name, error);
        return -1;
    }
    if (png_read_rgb(path, &image->width, &image->height, &image->rgb, error, sizeof error) != 0) {
        CHECK(0, "%s: png_read_rgb failed: %s", name, error);
        return -1;
    }
    int sized = image->width == request->width && image->height == request->height;
    CHECK(sized, "%s: %dx%d pixels for %dx%d configurations", name, image->width, image->height,
          request->width, request->height);
    if (!sized) {
        free(image->rgb);
        image->rgb = NULL;
    }
    return sized ? 0 : -1;
}

/* ---- the gradient plane the line tests draw on ---- */

enum { PLANE_WIDTH = 64, PLANE_HEIGHT = 48 };
static double gradient[PLANE_WIDTH * PLANE_HEIGHT]; /* column 0 exactly 0, the last exactly 1 */

static struct map_request plane_request(double x_lo, double x_hi, double y_lo, double y_hi)
{
    for (int iy = 0; iy < PLANE_HEIGHT; iy++)
        for (int ix = 0; ix < PLANE_WIDTH; ix++)
            gradient[iy * PLANE_WIDTH + ix] = (double)ix / (PLANE_WIDTH - 1);
    struct map_request request = {.values = gradient,
                                  .width = PLANE_WIDTH,
                                  .height = PLANE_HEIGHT,
                                  .x_lo = x_lo,
                                  .x_hi = x_hi,
                                  .y_lo = y_lo,
                                  .y_hi = y_hi,
                                  .value_hi = 1.0};
    return request;
}

static struct map_line make_line(const struct map_line_style *style, int count, const double *x,
                                 const double *y)
{
    struct map_line line = {style, count, {0}, {0}};
    for (int i = 0; i < count; i++) {
        line.x[i] = x[i];
        line.y[i] = y[i];
    }
    return line;
}

/* Solid styles of the tests' own, so that geometry checks see which line is on top. */
static const struct map_line_style solid_blue = {"blue", {0x00, 0x80, 0xff}, 0, {0}};
static const struct map_line_style solid_red = {"red", {0xff, 0x00, 0x00}, 0, {0}};
static const struct map_line_style solid_white = {"white", {0xff, 0xff, 0xff}, 0, {0}};
static const struct map_line_style solid_black = {"black", {0x00, 0x00, 0x00}, 0, {0}};

/* ---- independent geometry, in image coordinates ---- */

struct point {
    double x, y;
};

static struct point image_point(const struct map_request *r, double x, double y)
{
    struct point p = {(x - r->x_lo) / (r->x_hi - r->x_lo) * r->width,
                      (r->y_hi - y) / (r->y_hi - r->y_lo) * r->height};
    return p;
}

static double distance_to_segment(struct point p, struct point a, struct point b)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy);
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}

static double distance_to_line(const struct map_request *r, const struct map_line *line,
                               struct point p)
{
    double best = INFINITY;
    for (int i = 0; i + 1 < line->point_count; i++)
        best = fmin(best, distance_to_segment(p, image_point(r, line->x[i], line->y[i]),
                                              image_point(r, line->x[i + 1], line->y[i + 1])));
    return best;
}

/* Pixels this close to 0.5 px from a line are neither surely on nor surely off it: the writer
   documents a hair over 0.5, and the two computations round differently. */
#define BORDER_BAND 1e-4

static int surely_on(double distance)
{
    return distance <= 0.5 - BORDER_BAND;
}

static int surely_off(double distance)
{
    return distance > 0.5 + BORDER_BAND;
}

/* ---- the convention ---- */

static void test_viridis(void)
{
    struct rgb8 at0 = {0x44, 0x01, 0x54}, at_half = {0x21, 0x91, 0x8c}, at1 = {0xfd, 0xe7, 0x25};
    CHECK(colours_equal(colormap_viridis(0.0), at0), "viridis(0) is not #440154");
    CHECK(colours_equal(colormap_viridis(0.5), at_half), "viridis(0.5) is not #21918c");
    CHECK(colours_equal(colormap_viridis(1.0), at1), "viridis(1) is not #fde725");
    CHECK(colours_equal(colormap_viridis(-3.0), at0), "viridis(-3) is not clamped to viridis(0)");
    CHECK(colours_equal(colormap_viridis(7.0), at1), "viridis(7) is not clamped to viridis(1)");
    CHECK(colours_equal(colormap_viridis(NAN), at0), "viridis(NaN) is not viridis(0)");
}

/* Every overlay style has an entry, and no colour of the convention is a viridis colour, so
   that a pixel of a map says what it shows. */
static void test_convention(void)
{
    for (int s = 0; s < OVERLAY_STYLE_COUNT; s++)
        CHECK(map_line_style_named(overlay_style_name((enum overlay_style)s)) != NULL,
              "overlay style %s has no entry in python/tracklab/map_style.json",
              overlay_style_name((enum overlay_style)s));
    CHECK(map_line_style_named("no such style") == NULL, "an unknown style has an entry");
    for (int i = 0; i < 256; i++) {
        struct rgb8 v = colormap_viridis((i + 0.5) / 256.0);
        CHECK(!colours_equal(v, map_nonfinite_colour), "the non-finite colour is viridis %d", i);
        for (int s = 0; s < map_line_style_count; s++)
            CHECK(!colours_equal(v, map_line_styles[s].colour), "line %s is viridis entry %d",
                  map_line_styles[s].style, i);
    }
}

/* Row 0: a ramp over [2, 4] hitting both ends; row 1: clamping; row 2: non-finite cells. */
static void test_colour_mapping(void)
{
    static const double values[3][5] = {{2.0, 2.5, 3.0, 3.5, 4.0},
                                        {-1e300, 1.0, 5.0, 1e300, 3.0},
                                        {NAN, INFINITY, -INFINITY, 3.0, NAN}};
    struct map_request request = {.values = &values[0][0],
                                  .width = 5,
                                  .height = 3,
                                  .x_hi = 1.0,
                                  .y_hi = 1.0,
                                  .value_lo = 2.0,
                                  .value_hi = 4.0};
    struct decoded image;
    if (write_and_read("colours.png", &request, &image) != 0)
        return;
    struct rgb8 at0 = colormap_viridis(0.0), at1 = colormap_viridis(1.0);
    CHECK(is_colour(&image, 0, 0, at0) && is_colour(&image, 4, 0, at1), "ramp ends");
    for (int ix = 1; ix < 4; ix++)
        CHECK(is_colour(&image, ix, 0, colormap_viridis(ix / 4.0)), "ramp cell %d", ix);
    CHECK(is_colour(&image, 0, 1, at0) && is_colour(&image, 1, 1, at0), "low values clamp");
    CHECK(is_colour(&image, 2, 1, at1) && is_colour(&image, 3, 1, at1), "high values clamp");
    for (int ix = 0; ix < 5; ix++)
        CHECK(is_colour(&image, ix, 2, ix == 3 ? colormap_viridis(0.5) : map_nonfinite_colour),
              "non-finite row, cell %d", ix);
    free(image.rgb);
}

/* One pixel per configuration whatever the shape, one-row planes and single cells too; a
   256-cell ramp lands on all 256 viridis entries in order. */
static void test_sizes(void)
{
    static double ramp[256];
    for (int i = 0; i < 256; i++)
        ramp[i] = i + 0.5;
    int shapes[][2] = {{1, 1}, {256, 1}, {16, 16}, {3, 85}};
    for (size_t k = 0; k < sizeof shapes / sizeof shapes[0]; k++) {
        struct map_request request = {.values = ramp,
                                      .width = shapes[k][0],
                                      .height = shapes[k][1],
                                      .x_hi = 1.0,
                                      .y_hi = 1.0,
                                      .value_hi = 256.0};
        char name[64];
        snprintf(name, sizeof name, "size_%dx%d.png", shapes[k][0], shapes[k][1]);
        struct decoded image;
        if (write_and_read(name, &request, &image) != 0)
            continue;
        int wrong = 0;
        for (int i = 0; i < image.width * image.height; i++)
            wrong += !is_colour(&image, i % image.width, i / image.width,
                                colormap_viridis((i + 0.5) / 256.0));
        CHECK(wrong == 0, "%s: %d cells off their viridis entry", name, wrong);
        free(image.rgb);
    }
}

/* ---- overlay lines ---- */

/* Whole map: each pixel has the colour of the topmost line surely covering it, or its cell's
   colour when every line is surely off; pixels on a line's border are skipped. */
static void check_every_pixel(const char *name, const struct map_request *request)
{
    struct decoded image;
    if (write_and_read(name, request, &image) != 0)
        return;
    int wrong = 0, first_x = -1, first_y = -1, on_counts[PNG_MAP_MAX_POINTS] = {0};
    for (int y = 0; y < image.height; y++) {
        for (int x = 0; x < image.width; x++) {
            struct point centre = {x + 0.5, y + 0.5};
            struct rgb8 expected = colormap_viridis(request->values[y * request->width + x]);
            int known = 1;
            for (int i = request->line_count - 1; i >= 0; i--) {
                double d = distance_to_line(request, &request->lines[i], centre);
                if (surely_on(d)) {
                    expected = request->lines[i].style->colour;
                    on_counts[i]++;
                    break;
                }
                if (!surely_off(d)) {
                    known = 0;
                    break;
                }
            }
            if (known && !is_colour(&image, x, y, expected) && wrong++ == 0) {
                first_x = x;
                first_y = y;
            }
        }
    }
    CHECK(wrong == 0, "%s: %d pixels wrong, first (%d, %d)", name, wrong, first_x, first_y);
    for (int i = 0; i < request->line_count; i++)
        CHECK(on_counts[i] >= 20, "%s: line %d is visible on only %d pixels", name, i,
              on_counts[i]);
    free(image.rgb);
}

/* Horizontal with both ends inside (round caps), vertical and diagonal running far outside
   (clipped), and a three-point V, on a plane with an offset range. */
static void test_lines_every_pixel(void)
{
    struct map_line lines[4] = {
        make_line(&solid_white, 2, (double[]){-0.3, 2.9}, (double[]){2.2, 2.2}),
        make_line(&solid_red, 2, (double[]){1.7, 1.7}, (double[]){-5.0, 9.0}),
        make_line(&solid_black, 2, (double[]){-3.0, 6.0}, (double[]){-1.0, 5.0}),
        make_line(&solid_blue, 3, (double[]){3.5, 2.0, 3.6}, (double[]){3.9, 2.0, 0.1})};
    struct map_request request = plane_request(-1.0, 4.0, 0.5, 3.5);
    request.lines = lines;
    request.line_count = 4;
    check_every_pixel("lines.png", &request);
}

/* A line on a pixel edge is 2 px wide (centres exactly 0.5 px away are painted); one wholly
   outside the plotted range paints nothing. */
static void test_edges_and_clipping(void)
{
    struct map_request request = plane_request(0.0, 64.0, 0.0, 48.0);
    struct map_line lines[2] = {
        make_line(&solid_white, 2, (double[]){4.0, 60.0},
                  (double[]){38.0, 38.0}), /* y = 38: the edge between rows 9 and 10 */
        make_line(&solid_red, 2, (double[]){70.0, 90.0}, (double[]){-10.0, 60.0})};
    request.lines = lines;
    request.line_count = 2;
    struct decoded image;
    if (write_and_read("edges.png", &request, &image) != 0)
        return;
    int edge_rows = 0, others = 0, red = 0;
    for (int y = 0; y < image.height; y++) {
        for (int x = 0; x < image.width; x++) {
            int white = is_colour(&image, x, y, solid_white.colour);
            int expected = (y == 9 || y == 10) && x >= 4 && x <= 59;
            edge_rows += white && expected;
            others += white != expected;
            red += is_colour(&image, x, y, solid_red.colour);
        }
    }
    CHECK(edge_rows == 2 * 56 && others == 0, "edge line: %d of 112 pixels, %d wrong", edge_rows,
          others);
    CHECK(red == 0, "a line outside the plotted range painted %d pixels", red);
    free(image.rgb);
}

/* Whether arc length s is on in the pattern, walked segment by segment from the start. */
static int pattern_on(const struct map_line_style *style, double s)
{
    if (style->dash_count == 0)
        return 1;
    double start = 0.0;
    for (int i = 0;; i = (i + 1) % style->dash_count) {
        if (s < start + style->dashes[i])
            return i % 2 == 0;
        start += style->dashes[i];
    }
}

/* Each style of the convention along a row of a plane where image and plane coordinates
   agree (y flipped): pixel x is its colour exactly where the style's pattern is on at arc
   length x + 0.5, and the rows beside stay clear. */
static void test_convention_dashes(void)
{
    for (int s = 0; s < map_line_style_count; s++) {
        const struct map_line_style *style = &map_line_styles[s];
        struct map_request request = plane_request(0.0, 64.0, 0.0, 48.0);
        struct map_line line =
            make_line(style, 2, (double[]){0.0, 64.0}, (double[]){48.0 - 10.5, 48.0 - 10.5});
        request.lines = &line;
        request.line_count = 1;
        char name[64];
        snprintf(name, sizeof name, "style_%s.png", style->style);
        struct decoded image;
        if (write_and_read(name, &request, &image) != 0)
            continue;
        int row_wrong = 0, on = 0, neighbours = 0;
        for (int x = 0; x < image.width; x++) {
            int painted = is_colour(&image, x, 10, style->colour);
            row_wrong += painted != pattern_on(style, x + 0.5);
            on += painted;
            neighbours +=
                is_colour(&image, x, 9, style->colour) + is_colour(&image, x, 11, style->colour);
        }
        CHECK(row_wrong == 0, "%s: %d pixels off its dash pattern", style->style, row_wrong);
        CHECK(on > 0 && (style->dash_count == 0) == (on == image.width),
              "%s: %d of %d pixels on, with %d dash lengths", style->style, on, image.width,
              style->dash_count);
        CHECK(neighbours == 0, "%s: %d pixels in the rows beside it", style->style, neighbours);
        free(image.rgb);
    }
}

/* The pattern runs on round a corner (after a first leg of 23.5 px, so that a pattern
   restarting there would differ). */
static void test_dashes_round_corner(void)
{
    static const struct map_line_style dashed = {"dashed", {0xff, 0x00, 0x00}, 2, {6.0, 4.0}};
    struct map_request request = plane_request(0.0, 64.0, 0.0, 48.0);
    struct map_line line = make_line(&dashed, 3, (double[]){0.0, 23.5, 23.5},
                                     (double[]){48.0 - 30.5, 48.0 - 30.5, 0.0});
    request.lines = &line;
    request.line_count = 1;
    struct decoded image;
    if (write_and_read("dashes_corner.png", &request, &image) != 0)
        return;
    int wrong = 0;
    for (int x = 0; x <= 23; x++) /* along the first leg the arc length is x + 0.5 */
        wrong += is_colour(&image, x, 30, dashed.colour) != (fmod(x + 0.5, 10.0) < 6.0);
    for (int y = 31; y < image.height; y++) /* down the second: 23.5 + (y - 30) */
        wrong += is_colour(&image, 23, y, dashed.colour) != (fmod(y - 6.5, 10.0) < 6.0);
    CHECK(wrong == 0, "dashed corner: %d pixels off the pattern", wrong);
    free(image.rgb);
}

/* Two lines crossing at pixel (20, 20): the later one is on top there, either way round. */
static void test_drawing_order(void)
{
    struct map_request request = plane_request(0.0, 64.0, 0.0, 48.0);
    struct map_line lines[2] = {
        make_line(&solid_red, 2, (double[]){5.0, 40.0}, (double[]){27.5, 27.5}),
        make_line(&solid_white, 2, (double[]){20.5, 20.5}, (double[]){5.0, 40.0})};
    request.lines = lines;
    request.line_count = 2;
    struct decoded image;
    for (int order = 0; order < 2; order++) {
        if (write_and_read(order ? "order_swapped.png" : "order.png", &request, &image) != 0)
            return;
        CHECK(is_colour(&image, 20, 20, request.lines[1].style->colour), "order %d: crossing",
              order);
        CHECK(is_colour(&image, 10, 20, solid_red.colour) &&
                  is_colour(&image, 20, 12, solid_white.colour),
              "order %d: the lines away from the crossing", order);
        free(image.rgb);
        struct map_line first = lines[0];
        lines[0] = lines[1];
        lines[1] = first;
    }
}

/* ---- text chunks and refused requests ---- */

static void test_text_chunks(void)
{
    const char *keys[] = {"quantity", "range"}, *values[] = {"log10 variance", "-4:4"};
    struct map_request request = plane_request(0.0, 1.0, 0.0, 1.0);
    request.text_keys = keys;
    request.text_values = values;
    request.text_count = 2;
    struct decoded image;
    if (write_and_read("text.png", &request, &image) != 0)
        return;
    free(image.rgb);
    char path[4200], value[64] = "", error[256] = "";
    scratch_path(path, sizeof path, "text.png");
    for (int i = 0; i < 2; i++)
        CHECK(png_read_text(path, keys[i], value, sizeof value, error, sizeof error) == 0 &&
                  strcmp(value, values[i]) == 0,
              "text chunk %s: %s %s", keys[i], value, error);
}

/* Each request is refused with a message naming the problem, and no file appears. */
static void test_refused(void)
{
    static const char *bad_key[] = {" leading space"}, *value[] = {"v"};
    for (int k = 0; k < 7; k++) {
        struct map_request r = plane_request(0.0, 1.0, 0.0, 1.0);
        struct map_line line = make_line(&solid_red, 2, (double[]){0, 1}, (double[]){0, 1});
        r.lines = &line;
        r.line_count = 1;
        switch (k) {
        case 0:
            r.value_hi = r.value_lo;
            break;
        case 1:
            r.width = 0;
            break;
        case 2:
            r.x_hi = NAN;
            break;
        case 3:
            line.point_count = 1;
            break;
        case 4:
            line.y[1] = INFINITY;
            break;
        case 5:
            line.style = NULL;
            break;
        default:
            r.text_keys = bad_key;
            r.text_values = value;
            r.text_count = 1;
        }
        char name[64], path[4200], error[256] = "";
        snprintf(name, sizeof name, "refused_%d.png", k);
        scratch_path(path, sizeof path, name);
        struct stat info;
        CHECK(png_map_write(path, &r, error, sizeof error) == -1 &&
                  strncmp(error, "png_map: ", 9) == 0 && stat(path, &info) != 0,
              "request %d: not refused cleanly (%s)", k, error);
    }
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        scratch_dir = argv[1];
        if (mkdir(scratch_dir, 0700) != 0 && errno != EEXIST) {
            fprintf(stderr, "cannot create %s: %s\n", scratch_dir, strerror(errno));
            return 1;
        }
    }
    test_viridis();
    test_convention();
    test_colour_mapping();
    test_sizes();
    test_lines_every_pixel();
    test_edges_and_clipping();
    test_convention_dashes();
    test_dashes_round_corner();
    test_drawing_order();
    test_text_chunks();
    test_refused();
    printf("output in %s\n", scratch_dir);
    return check_summary();
}
