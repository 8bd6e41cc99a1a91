/* Tests for the PNG preview writer: colours, decoded sizes, exact overlay geometry, non-finite
   cells, text chunks and failure behaviour. Usage: test_png_preview [output-dir]; without a
   directory one is made with mkdtemp. The PNGs are left there for inspection. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "colormap.h"
#include "png_preview.h"

static int passed_count, failed_count;
static char output_dir[4096];

static void check(int ok, const char *format, ...)
{
    if (ok) {
        passed_count++;
        return;
    }
    failed_count++;
    va_list args;
    va_start(args, format);
    fprintf(stdout, "FAIL: ");
    vfprintf(stdout, format, args);
    fprintf(stdout, "\n");
    va_end(args);
}

static void output_path(char *path, size_t size, const char *name)
{
    snprintf(path, size, "%s/%s", output_dir, name);
}

static int same_colour(const unsigned char *pixel, struct rgb8 colour)
{
    return pixel[0] == colour.r && pixel[1] == colour.g && pixel[2] == colour.b;
}

static int colours_equal(struct rgb8 a, struct rgb8 b)
{
    return a.r == b.r && a.g == b.g && a.b == b.b;
}

/* ---- the standard plane: 64x48, mubar 0:5, mu_c 0:5, profile mu in [1, 5] ---- */

enum { PLANE_WIDTH = 64, PLANE_HEIGHT = 48 };
#define MU_MIN 1.0
#define MU_MAX 5.0

/* Horizontal gradient: column 0 is exactly value_lo, the last column exactly value_hi. */
static float gradient_values[PLANE_WIDTH * PLANE_HEIGHT];

static void fill_gradient(float *values)
{
    for (int iy = 0; iy < PLANE_HEIGHT; iy++)
        for (int ix = 0; ix < PLANE_WIDTH; ix++)
            values[iy * PLANE_WIDTH + ix] = (float)ix / (PLANE_WIDTH - 1);
}

static struct preview_request standard_request(const float *values, int scale)
{
    struct preview_request request = {0};
    request.values = values;
    request.axes.width = PLANE_WIDTH;
    request.axes.height = PLANE_HEIGHT;
    request.axes.mubar_lo = 0.0;
    request.axes.mubar_hi = 5.0;
    request.axes.mu_c_lo = 0.0;
    request.axes.mu_c_hi = 5.0;
    request.value_lo = 0.0;
    request.value_hi = 1.0;
    request.mu_min = MU_MIN;
    request.mu_max = MU_MAX;
    request.scale = scale;
    return request;
}

struct decoded {
    int width, height;
    unsigned char *rgb;
};

static const unsigned char *pixel_at(const struct decoded *image, int x, int y)
{
    return image->rgb + ((size_t)y * (size_t)image->width + (size_t)x) * 3;
}

/* Writes the request to name and decodes it; returns 0 on success. */
static int write_and_read(const char *name, const struct preview_request *request,
                          struct decoded *image)
{
    char path[4200], error[256] = "";
    output_path(path, sizeof path, name);
    image->rgb = NULL;
    if (png_preview_write(path, request, error, sizeof error) != 0) {
        check(0, "%s: png_preview_write failed: %s", name, error);
        return -1;
    }
    if (png_read_rgb(path, &image->width, &image->height, &image->rgb, error, sizeof error) != 0) {
        check(0, "%s: png_read_rgb failed: %s", name, error);
        return -1;
    }
    return 0;
}

/* ---- independent geometry, in continuous coordinates of the upscaled image ---- */

struct point {
    double x, y;
};

static double x_of_mubar(double mubar, int scale)
{
    return mubar / 5.0 * PLANE_WIDTH * scale;
}

static double y_of_mu_c(double mu_c, int scale)
{
    return (5.0 - mu_c) / 5.0 * PLANE_HEIGHT * scale;
}

static double mu_c_of_row_centre(int row, int scale)
{
    return 5.0 - (row + 0.5) / (PLANE_HEIGHT * scale) * 5.0;
}

static double bound_mubar(double mu_c)
{
    return fmax(MU_MAX - mu_c, mu_c - MU_MIN);
}

/* Distance from p to the ray starting at origin in direction d. */
static double distance_to_ray(struct point p, struct point origin, struct point d)
{
    double t = ((p.x - origin.x) * d.x + (p.y - origin.y) * d.y) / (d.x * d.x + d.y * d.y);
    if (t < 0.0)
        t = 0.0;
    return hypot(p.x - origin.x - t * d.x, p.y - origin.y - t * d.y);
}

/* The exact V is two rays from its vertex: up (mu_c grows, mubar = mu_c - mu_min) and down
   (mu_c falls, mubar = mu_max - mu_c); both move right. */
static double distance_to_v(struct point p, int scale)
{
    double mu_c_vertex = 0.5 * (MU_MIN + MU_MAX);
    struct point vertex = {x_of_mubar(0.5 * (MU_MAX - MU_MIN), scale),
                           y_of_mu_c(mu_c_vertex, scale)};
    struct point up = {x_of_mubar(1.0, scale) - x_of_mubar(0.0, scale),
                       y_of_mu_c(1.0, scale) - y_of_mu_c(0.0, scale)};
    struct point down = {up.x, -up.y};
    return fmin(distance_to_ray(p, vertex, up), distance_to_ray(p, vertex, down));
}

/* The non-negative line mubar = mu_max - mu_c, as the implicit line a x + b y + c = 0. */
static double distance_to_nonnegative(struct point p, int scale)
{
    struct point p0 = {x_of_mubar(MU_MAX - 5.0, scale), y_of_mu_c(5.0, scale)};
    struct point p1 = {x_of_mubar(MU_MAX - 0.0, scale), y_of_mu_c(0.0, scale)};
    double a = p1.y - p0.y, b = p0.x - p1.x;
    return fabs(a * (p.x - p0.x) + b * (p.y - p0.y)) / hypot(a, b);
}

/* Pixels this close to 0.5 px from a line are left unchecked: the writer documents a hair
   over 0.5, and the two computations round differently. */
#define BORDER_BAND 1e-4

static int surely_on(double distance)
{
    return distance <= 0.5 - BORDER_BAND;
}

static int surely_off(double distance)
{
    return distance > 0.5 + BORDER_BAND;
}

/* ---- tests ---- */

static void test_viridis_reference_colours(void)
{
    struct rgb8 at0 = {0x44, 0x01, 0x54}, at_half = {0x21, 0x91, 0x8c}, at1 = {0xfd, 0xe7, 0x25};
    check(colours_equal(colormap_viridis(0.0), at0), "viridis(0) is not #440154");
    check(colours_equal(colormap_viridis(0.5), at_half), "viridis(0.5) is not #21918c");
    check(colours_equal(colormap_viridis(1.0), at1), "viridis(1) is not #fde725");
    check(colours_equal(colormap_viridis(-3.0), at0), "viridis(-3) is not clamped to viridis(0)");
    check(colours_equal(colormap_viridis(7.0), at1), "viridis(7) is not clamped to viridis(1)");
    check(colours_equal(colormap_viridis(NAN), at0), "viridis(NaN) is not viridis(0)");
}

static void test_dimensions(int scale)
{
    struct preview_request request = standard_request(gradient_values, scale);
    char name[64];
    snprintf(name, sizeof name, "dimensions_scale%d.png", scale);
    struct decoded image;
    if (write_and_read(name, &request, &image) != 0)
        return;
    check(image.width == PLANE_WIDTH * scale && image.height == PLANE_HEIGHT * scale,
          "scale %d: decoded %dx%d, expected %dx%d", scale, image.width, image.height,
          PLANE_WIDTH * scale, PLANE_HEIGHT * scale);
    free(image.rgb);
}

/* Column 0 at the bottom-left and the last column at the top-right are far from every line. */
static void test_gradient_end_colours(void)
{
    struct preview_request request = standard_request(gradient_values, 1);
    struct decoded image;
    if (write_and_read("gradient_ends.png", &request, &image) != 0)
        return;
    struct point low = {0.5, PLANE_HEIGHT - 0.5}, high = {PLANE_WIDTH - 0.5, 0.5};
    check(surely_off(distance_to_v(low, 1)) && surely_off(distance_to_nonnegative(low, 1)) &&
              surely_off(distance_to_v(high, 1)) && surely_off(distance_to_nonnegative(high, 1)),
          "gradient test pixels are not away from the lines");
    check(same_colour(pixel_at(&image, 0, PLANE_HEIGHT - 1), colormap_viridis(0.0)),
          "bottom-left pixel is not viridis(0)");
    check(same_colour(pixel_at(&image, PLANE_WIDTH - 1, 0), colormap_viridis(1.0)),
          "top-right pixel is not viridis(1)");
    free(image.rgb);
}

static void test_value_clamping(void)
{
    static float values[PLANE_WIDTH * PLANE_HEIGHT];
    for (int i = 0; i < PLANE_WIDTH * PLANE_HEIGHT; i++)
        values[i] = (i % PLANE_WIDTH) < PLANE_WIDTH / 2 ? -10.0f : 10.0f;
    struct preview_request request = standard_request(values, 1);
    struct decoded image;
    if (write_and_read("clamping.png", &request, &image) != 0)
        return;
    check(same_colour(pixel_at(&image, 0, PLANE_HEIGHT - 1), colormap_viridis(0.0)),
          "value below value_lo is not clamped to viridis(0)");
    check(same_colour(pixel_at(&image, PLANE_WIDTH - 1, 0), colormap_viridis(1.0)),
          "value above value_hi is not clamped to viridis(1)");
    free(image.rgb);
}

/* For a row, solve for the x of a line, and check the pixels whose centres are within 0.5 px
   horizontally (hence within 0.5 px of the line) and those 3 px left and right. */
static void check_line_in_row(const struct decoded *image, int row, double line_x,
                              struct rgb8 colour, const char *what)
{
    int on_count = 0, on_wrong = 0;
    for (int x = (int)ceil(line_x - 1.0); x <= (int)floor(line_x); x++) {
        if (x < 0 || x >= image->width)
            continue;
        on_count++;
        on_wrong += !same_colour(pixel_at(image, x, row), colour);
    }
    check(on_count > 0 && on_wrong == 0, "%s row %d (line x %.3f): %d of %d pixels on it wrong",
          what, row, line_x, on_wrong, on_count);
    int nearest = (int)floor(line_x);
    int sides[2] = {nearest - 3, nearest + 3};
    for (int i = 0; i < 2; i++) {
        if (sides[i] < 0 || sides[i] >= image->width)
            continue;
        check(!same_colour(pixel_at(image, sides[i], row), colour),
              "%s row %d: pixel %d, 3 px from the line, has the line colour", what, row, sides[i]);
    }
}

/* Rows (in cells) well away from the vertex at mu_c = 3 (cell row 19.2). */
static const int v_rows[] = {1, 5, 10, 30, 38, 46};
static const int upper_rows[] = {1, 5, 10}; /* above the vertex: the two lines differ */

static void test_lines_by_rows(int scale)
{
    struct preview_request request = standard_request(gradient_values, scale);
    char name[64];
    snprintf(name, sizeof name, "lines_scale%d.png", scale);
    struct decoded image;
    if (write_and_read(name, &request, &image) != 0)
        return;
    for (size_t i = 0; i < sizeof v_rows / sizeof v_rows[0]; i++) {
        int row = v_rows[i] * scale + scale / 2;
        double x = x_of_mubar(bound_mubar(mu_c_of_row_centre(row, scale)), scale);
        check_line_in_row(&image, row, x, png_preview_bounding_colour, "bounding");
    }
    for (size_t i = 0; i < sizeof upper_rows / sizeof upper_rows[0]; i++) {
        int row = upper_rows[i] * scale + scale / 2;
        double x = x_of_mubar(MU_MAX - mu_c_of_row_centre(row, scale), scale);
        check_line_in_row(&image, row, x, png_preview_nonnegative_colour, "non-negative");
    }
    free(image.rgb);
}

struct pixel_tally {
    int wrong;
    int first_x, first_y;
};

static void tally(struct pixel_tally *t, int ok, int x, int y)
{
    if (!ok && t->wrong++ == 0) {
        t->first_x = x;
        t->first_y = y;
    }
}

/* Whole image: yellow exactly where the exact V is within 0.5 px, white exactly where only the
   non-negative line is, and the cell's viridis colour everywhere else. */
static void test_every_pixel(int scale)
{
    struct preview_request request = standard_request(gradient_values, scale);
    char name[64];
    snprintf(name, sizeof name, "every_pixel_scale%d.png", scale);
    struct decoded image;
    if (write_and_read(name, &request, &image) != 0)
        return;
    struct pixel_tally bounding = {0}, nonnegative = {0}, data = {0};
    for (int y = 0; y < image.height; y++) {
        for (int x = 0; x < image.width; x++) {
            struct point centre = {x + 0.5, y + 0.5};
            double dv = distance_to_v(centre, scale), dn = distance_to_nonnegative(centre, scale);
            const unsigned char *pixel = pixel_at(&image, x, y);
            int yellow = same_colour(pixel, png_preview_bounding_colour);
            int white = same_colour(pixel, png_preview_nonnegative_colour);
            if (surely_on(dv) || surely_off(dv))
                tally(&bounding, yellow == surely_on(dv), x, y);
            if (surely_off(dv) && (surely_on(dn) || surely_off(dn)))
                tally(&nonnegative, white == surely_on(dn), x, y);
            if (surely_off(dv) && surely_off(dn)) {
                float value = gradient_values[(y / scale) * PLANE_WIDTH + x / scale];
                tally(&data, same_colour(pixel, colormap_viridis(value)), x, y);
            }
        }
    }
    check(bounding.wrong == 0, "scale %d: %d pixels disagree with the exact V, first (%d, %d)",
          scale, bounding.wrong, bounding.first_x, bounding.first_y);
    check(nonnegative.wrong == 0,
          "scale %d: %d pixels disagree with the non-negative line, first (%d, %d)", scale,
          nonnegative.wrong, nonnegative.first_x, nonnegative.first_y);
    check(data.wrong == 0, "scale %d: %d data pixels are not their cell's colour, first (%d, %d)",
          scale, data.wrong, data.first_x, data.first_y);
    free(image.rgb);
}

/* Marker at mu_c = 2.6: y = 23.04, so only row 23 (centre 0.46 px away) carries it. */
static void test_control_marker(void)
{
    struct preview_request request = standard_request(gradient_values, 1);
    request.mark_control = 1;
    request.control_mu_c = 2.6;
    struct decoded image;
    if (write_and_read("control_marker.png", &request, &image) != 0)
        return;
    double marker_y = y_of_mu_c(2.6, 1);
    int stray = 0, in_row = 0, gaps = 0;
    for (int y = 0; y < image.height; y++) {
        int on_marker_row = fabs(y + 0.5 - marker_y) <= 0.5;
        for (int x = 0; x < image.width; x++) {
            struct point centre = {x + 0.5, y + 0.5};
            if (!surely_off(distance_to_v(centre, 1)) ||
                !surely_off(distance_to_nonnegative(centre, 1)))
                continue;
            int red = same_colour(pixel_at(&image, x, y), png_preview_control_colour);
            if (!on_marker_row)
                stray += red;
            else if (red)
                in_row++;
            else
                gaps++;
        }
    }
    check(stray == 0, "control marker: %d marker pixels off its row", stray);
    check(in_row > PLANE_WIDTH / 3, "control marker: only %d pixels in its row", in_row);
    check(gaps > 0, "control marker: row is not dashed");
    free(image.rgb);

    request.mark_control = 0;
    if (write_and_read("control_marker_off.png", &request, &image) != 0)
        return;
    int found = 0;
    for (int x = 0; x < image.width; x++)
        found += same_colour(pixel_at(&image, x, 23), png_preview_control_colour);
    check(found == 0, "control marker drawn although mark_control is 0");
    free(image.rgb);
}

/* Cells in the bottom-left corner, far from the lines. */
static void test_nonfinite_cells(void)
{
    static float values[PLANE_WIDTH * PLANE_HEIGHT];
    memcpy(values, gradient_values, sizeof values);
    int row = PLANE_HEIGHT - 2;
    values[row * PLANE_WIDTH + 1] = NAN;
    values[row * PLANE_WIDTH + 2] = INFINITY;
    values[row * PLANE_WIDTH + 3] = -INFINITY;
    struct preview_request request = standard_request(values, 2);
    struct decoded image;
    if (write_and_read("nonfinite.png", &request, &image) != 0)
        return;
    const char *names[3] = {"NaN", "+inf", "-inf"};
    for (int i = 0; i < 3; i++) {
        int bad = 0;
        for (int dy = 0; dy < 2; dy++)
            for (int dx = 0; dx < 2; dx++)
                bad += !same_colour(pixel_at(&image, (i + 1) * 2 + dx, row * 2 + dy),
                                    png_preview_nonfinite_colour);
        check(bad == 0, "%s cell: %d of 4 pixels not the non-finite colour", names[i], bad);
    }
    check(same_colour(pixel_at(&image, 0, row * 2), colormap_viridis(0.0)),
          "finite neighbour of the non-finite cells is not its viridis colour");
    free(image.rgb);
}

static void test_text_chunks(void)
{
    const char *keys[3] = {"quantity", "range", "profile"};
    const char *values[3] = {"log10 variance", "-4:2", "bump"};
    struct preview_request request = standard_request(gradient_values, 1);
    request.text_keys = keys;
    request.text_values = values;
    request.text_count = 3;
    char path[4200], error[256] = "", value[64];
    output_path(path, sizeof path, "text.png");
    check(png_preview_write(path, &request, error, sizeof error) == 0, "text write: %s", error);
    for (int i = 0; i < 3; i++) {
        int status = png_read_text(path, keys[i], value, sizeof value, error, sizeof error);
        check(status == 0 && strcmp(value, values[i]) == 0, "tEXt %s: got \"%s\" (%s)", keys[i],
              status == 0 ? value : "", status == 0 ? "ok" : error);
    }
    check(png_read_text(path, "missing", value, sizeof value, error, sizeof error) == -1,
          "png_read_text found a key that was not written");

    const char *bad_keys[1] = {""};
    request.text_keys = bad_keys;
    request.text_count = 1;
    output_path(path, sizeof path, "bad_text.png");
    check(png_preview_write(path, &request, error, sizeof error) == -1 && access(path, F_OK) != 0,
          "empty tEXt key accepted or left a file");
}

static void test_failures_leave_no_file(void)
{
    struct preview_request request = standard_request(gradient_values, 1);
    char path[4200], error[256] = "";
    output_path(path, sizeof path, "no_such_dir/out.png");
    int status = png_preview_write(path, &request, error, sizeof error);
    check(status == -1, "unwritable path returned %d", status);
    check(error[0] != '\0' && strchr(error, '\n') == NULL,
          "unwritable path: error is not one line: \"%s\"", error);
    check(access(path, F_OK) != 0, "unwritable path left a file");

    request.scale = 0;
    error[0] = '\0';
    output_path(path, sizeof path, "invalid_request.png");
    status = png_preview_write(path, &request, error, sizeof error);
    check(status == -1 && error[0] != '\0', "scale 0 accepted");
    check(access(path, F_OK) != 0, "invalid request left a file");

    int width, height;
    unsigned char *rgb = NULL;
    check(png_read_rgb(path, &width, &height, &rgb, error, sizeof error) == -1 && rgb == NULL,
          "png_read_rgb of a missing file did not fail");
}

static int prepare_output_dir(int argc, char **argv)
{
    if (argc > 1) {
        snprintf(output_dir, sizeof output_dir, "%s", argv[1]);
        if (mkdir(output_dir, 0700) != 0 && errno != EEXIST) {
            fprintf(stdout, "cannot create %s: %s\n", output_dir, strerror(errno));
            return -1;
        }
        return 0;
    }
    snprintf(output_dir, sizeof output_dir, "/tmp/test_png_preview.XXXXXX");
    if (mkdtemp(output_dir) == NULL) {
        fprintf(stdout, "mkdtemp failed: %s\n", strerror(errno));
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (prepare_output_dir(argc, argv) != 0)
        return 1;
    fill_gradient(gradient_values);
    test_viridis_reference_colours();
    test_dimensions(1);
    test_dimensions(3);
    test_gradient_end_colours();
    test_value_clamping();
    test_lines_by_rows(1);
    test_lines_by_rows(3);
    test_every_pixel(1);
    test_every_pixel(3);
    test_control_marker();
    test_nonfinite_cells();
    test_text_chunks();
    test_failures_leave_no_file();
    printf("output in %s\n", output_dir);
    printf("%d passed, %d failed\n", passed_count, failed_count);
    return failed_count == 0 ? 0 : 1;
}
