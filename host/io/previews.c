#include "io/previews.h"

#include "core/fail.h"
#include "core/text.h"
#include "io/output_files.h"
#include "io/png_map.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void preview_paths(const char *option, const char *base, char *mean_path, char *variance_path,
                   size_t size)
{
    size_t length = strlen(base);
    struct stat info;
    /* Not a file named "-.mean.png", nor "/dev/stdout.mean.png" beside a device. */
    if (strcmp(base, "-") == 0 ||
        (stat(base, &info) == 0 && !S_ISREG(info.st_mode) && !S_ISDIR(info.st_mode)))
        tl_usage_error("%s %s: the maps are two PNG files, which cannot go to standard "
                       "output, a device or a FIFO; give a file name base such as DIR/plane",
                       option, text_quoted(base));
    if (length == 0 || base[length - 1] == '/' || (stat(base, &info) == 0 && S_ISDIR(info.st_mode)))
        tl_usage_error("%s %s names a directory; give a file name base such as DIR/plane (it "
                       "writes DIR/plane.mean.png and DIR/plane.log10_variance.png)",
                       option, text_quoted(base));
    int stem = (int)(length > 4 && strcmp(base + length - 4, ".png") == 0 ? length - 4 : length);
    snprintf(mean_path, size, "%.*s.mean.png", stem, base);
    snprintf(variance_path, size, "%.*s.log10_variance.png", stem, base);
}

/* An integer axis covers lo - 1/2 .. hi + 1/2, so that whole numbers sit on pixel centres. */
static void plotted_range(struct axis_range a, int integer, double *lo, double *hi)
{
    *lo = integer ? a.lo - 0.5 : a.lo;
    *hi = integer ? a.hi + 0.5 : a.hi;
}

/* The result's overlays in the convention's drawing order (later ones on top); the
 * optimum only where with_optimum. Returns the count. */
static int map_lines(const struct result *r, int with_optimum,
                     struct map_line lines[ESTIMATOR_MAX_OVERLAYS])
{
    int count = 0;
    for (int s = 0; s < map_line_style_count; s++) {
        for (int k = 0; k < r->overlay_count; k++) {
            const struct overlay *o = &r->overlays[k];
            if (strcmp(overlay_style_name(o->style), map_line_styles[s].style) != 0 ||
                (o->style == OVERLAY_OPTIMUM && !with_optimum))
                continue;
            struct map_line *l = &lines[count++];
            memset(l, 0, sizeof *l);
            l->style = &map_line_styles[s];
            l->point_count = o->point_count;
            memcpy(l->x, o->x, sizeof l->x);
            memcpy(l->y, o->y, sizeof l->y);
        }
    }
    return count;
}

static void write_map(const char *path, const struct result *r, const double *values,
                      const char *quantity, double lo, double hi, int with_optimum)
{
    const struct run_definition *run = r->run;
    const struct tile *t = &run->tile;
    /* The tile's own range: pixel x0 starts at x0 / W of the plane's axis. */
    double x_lo, x_hi, y_lo = 0.0, y_hi = 1.0;
    plotted_range(run->plane.x, run->plane.x_integer, &x_lo, &x_hi);
    double x_span = x_hi - x_lo;
    x_hi = x_lo + x_span * t->x1 / run->plane.width;
    x_lo = x_lo + x_span * t->x0 / run->plane.width;
    if (run->plane.has_y) {
        plotted_range(run->plane.y, run->plane.y_integer, &y_lo, &y_hi);
        double y_span = y_hi - y_lo;
        double top = y_hi - y_span * t->y0 / run->plane.height;
        y_lo = y_hi - y_span * t->y1 / run->plane.height;
        y_hi = top;
    }
    if (run->rays) { /* an image's v runs downwards, and no line is drawn over it */
        double v_top = y_hi;
        y_hi = y_lo;
        y_lo = v_top;
    }
    struct map_line lines[ESTIMATOR_MAX_OVERLAYS];
    char range[64], transmittance[32], samples[32];
    snprintf(range, sizeof range, "%.6g:%.6g", lo, hi);
    snprintf(transmittance, sizeof transmittance, "%.6g", r->setup->context.transmittance);
    snprintf(samples, sizeof samples, "%llu", (unsigned long long)run->samples);
    const char *keys[] = {"quantity",      "range",   "estimator", "profile",
                          "transmittance", "samples", "Software"};
    const char *texts[] = {quantity,      range,   run->estimator->name,        run->profile.name,
                           transmittance, samples, "tracklab " TRACKLAB_VERSION};
    struct map_request request = {
        .values = values,
        .width = t->x1 - t->x0,
        .height = t->y1 - t->y0,
        .x_lo = x_lo,
        .x_hi = x_hi,
        .y_lo = y_lo,
        .y_hi = y_hi,
        .value_lo = lo,
        .value_hi = hi,
        .lines = lines,
        .line_count = map_lines(r, with_optimum, lines),
        .text_keys = keys,
        .text_values = texts,
        .text_count = (int)(sizeof keys / sizeof keys[0]),
    };
    char error[512];
    if (png_map_write(path, &request, error, sizeof error) != 0)
        tl_runtime_error("%s", output_named(error));
}

void previews_write(const char *mean_path, const char *variance_path, const struct result *r)
{
    int count = r->setup->count;
    double *values = calloc((size_t)count, sizeof *values);
    if (!values)
        tl_runtime_error("out of memory for a PNG map");
    for (int i = 0; i < count; i++)
        values[i] = result_mean(&r->stats[i]);
    /* A plane's means around its T; an image's, transmittances of its rays, from 0 to 1. */
    double mean_hi = r->run->rays ? 1.0 : 2.0 * r->setup->context.transmittance;
    write_map(mean_path, r, values, "mean", 0.0, mean_hi, 0);
    for (int i = 0; i < count; i++) {
        double variance = result_variance(&r->stats[i]);
        values[i] = variance > 0.0    ? log10(variance)
                    : variance == 0.0 ? PREVIEW_LOG10_VARIANCE_LO
                                      : NAN;
    }
    write_map(variance_path, r, values, "log10 variance", PREVIEW_LOG10_VARIANCE_LO,
              PREVIEW_LOG10_VARIANCE_HI, 1);
    free(values);
}
