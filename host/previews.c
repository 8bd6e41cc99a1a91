#include "previews.h"

#include "fail.h"
#include "png_preview.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Small planes are upscaled so that a preview is at least this many pixels across. */
enum { PREVIEW_MIN_SIDE = 256 };

void preview_paths(const char *base, char *mean_path, char *variance_path, size_t size)
{
    size_t length = strlen(base);
    int stem = (int)(length > 4 && strcmp(base + length - 4, ".png") == 0 ? length - 4 : length);
    snprintf(mean_path, size, "%.*s.mean.png", stem, base);
    snprintf(variance_path, size, "%.*s.log10_variance.png", stem, base);
}

static void write_map(const char *path, const struct plane_result *r, const float *values,
                      const char *quantity, double lo, double hi, int mark_control)
{
    const struct plane *plane = &r->plane;
    int side = plane->width > plane->height ? plane->width : plane->height;
    char range[64], transmittance[32], samples[32];
    snprintf(range, sizeof range, "%.6g:%.6g", lo, hi);
    snprintf(transmittance, sizeof transmittance, "%.6g", r->transmittance);
    snprintf(samples, sizeof samples, "%llu", (unsigned long long)r->samples);
    const char *keys[] = {"quantity", "range", "profile", "transmittance", "samples", "Software"};
    const char *texts[] = {quantity,      range,   r->profile->name,
                           transmittance, samples, "tracklab " TRACKLAB_VERSION};
    struct preview_request request = {
        .values = values,
        .axes = {plane->width, plane->height, plane->mubar.lo, plane->mubar.hi, plane->mu_c.lo,
                 plane->mu_c.hi},
        .value_lo = lo,
        .value_hi = hi,
        .mu_min = r->profile->mu_min,
        .mu_max = r->profile->mu_max,
        .mark_control = mark_control,
        .control_mu_c = r->profile->depth, /* the mean of mu over the unit segment */
        .scale = side < PREVIEW_MIN_SIDE ? (PREVIEW_MIN_SIDE + side - 1) / side : 1,
        .text_keys = keys,
        .text_values = texts,
        .text_count = (int)(sizeof keys / sizeof keys[0]),
    };
    char error[512];
    if (png_preview_write(path, &request, error, sizeof error) != 0)
        tl_runtime_error("%s", error);
}

void previews_write(const char *mean_path, const char *variance_path, const struct plane_result *r)
{
    int count = plane_size(&r->plane);
    float *values = calloc((size_t)count, sizeof *values);
    if (!values)
        tl_runtime_error("out of memory for a preview");
    for (int i = 0; i < count; i++)
        values[i] = (float)r->stats[i].mean;
    write_map(mean_path, r, values, "mean", 0.0, 2.0 * r->transmittance, 0);

    for (int i = 0; i < count; i++) {
        double variance = result_variance(r, i);
        values[i] = variance > 0.0    ? (float)log10(variance)
                    : variance == 0.0 ? (float)PREVIEW_LOG10_VARIANCE_LO
                                      : NAN;
    }
    write_map(variance_path, r, values, "log10 variance", PREVIEW_LOG10_VARIANCE_LO,
              PREVIEW_LOG10_VARIANCE_HI, 1);
    free(values);
}
