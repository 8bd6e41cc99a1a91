/* The EXR and the CSV of one render hold the same numbers: every channel equals its CSV
 * column rounded to float, rows map to scanlines (row 0 = largest mu_c), and the metadata
 * describe the run. usage: test_exr_matches_csv PLANE.exr PLANE.csv SAMPLES SEED PROFILE */
#include "check.h"
#include "csv_table.h"
#include "exr_writer.h"

#include <stdlib.h>
#include <string.h>

static const struct {
    const char *channel, *column;
} pairs[] = {{"mc.mean", "mean"},
             {"mc.variance", "variance"},
             {"mc.cost", "cost"},
             {"ref.mean", "ref_mean"},
             {"ref.variance", "ref_variance"},
             {"ref.relsd_variance", "ref_relsd_variance"},
             {"zscore", "zscore"},
             {"bounding", "bounding"},
             {"nonnegative", "nonnegative"}};

static const float *find_channel(const struct exr_image *image, const char *name)
{
    for (int c = 0; c < image->channel_count; c++)
        if (strcmp(image->names[c], name) == 0)
            return image->pixels[c];
    return NULL;
}

static void check_channels(const struct exr_image *image, const struct csv_table *csv)
{
    int ix = csv_table_column(csv, "ix"), iy = csv_table_column(csv, "iy");
    for (size_t p = 0; p < sizeof pairs / sizeof pairs[0]; p++) {
        const float *pixels = find_channel(image, pairs[p].channel);
        int column = csv_table_column(csv, pairs[p].column);
        CHECK(pixels && column >= 0, "channel %s / column %s present", pairs[p].channel,
              pairs[p].column);
        if (!pixels || column < 0)
            continue;
        int mismatches = 0;
        for (int row = 0; row < csv->rows; row++) {
            int x = (int)csv_value(csv, row, ix), y = (int)csv_value(csv, row, iy);
            float want = (float)csv_value(csv, row, column);
            float got = pixels[y * image->width + x];
            mismatches += !(got == want || (got != got && want != want));
        }
        CHECK(mismatches == 0, "%s: %d pixels differ from the CSV", pairs[p].channel, mismatches);
    }
    const float *log_variance = find_channel(image, "ref.log10_variance");
    const float *variance = find_channel(image, "ref.variance");
    CHECK(log_variance && variance, "ref.log10_variance present");
    for (int i = 0; log_variance && variance && i < image->width * image->height; i++)
        if (isfinite(variance[i]) && variance[i] > 0)
            CHECK(fabsf(log_variance[i] - log10f(variance[i])) < 1e-4f, "log10 pixel %d", i);
}

static void check_attributes(const char *path, double samples, double seed, const char *profile)
{
    char text[512], error[512];
    struct exr_attribute a = {.kind = EXR_ATTRIBUTE_DOUBLE};
    CHECK(exr_read_attribute(path, "tracklab.samples", &a, text, sizeof text, error,
                             sizeof error) == 0 &&
              a.double_value == samples,
          "samples attribute");
    CHECK(exr_read_attribute(path, "tracklab.seed", &a, text, sizeof text, error, sizeof error) ==
                  0 &&
              a.double_value == seed,
          "seed attribute");
    a.kind = EXR_ATTRIBUTE_STRING;
    CHECK(exr_read_attribute(path, "tracklab.profile", &a, text, sizeof text, error,
                             sizeof error) == 0 &&
              strcmp(a.string_value, profile) == 0,
          "profile attribute");
    static const char *strings[] = {"tracklab.estimator", "tracklab.device", "tracklab.version"};
    for (int i = 0; i < 3; i++)
        CHECK(exr_read_attribute(path, strings[i], &a, text, sizeof text, error, sizeof error) ==
                      0 &&
                  a.string_value[0] != '\0',
              "%s attribute: %s", strings[i], error);
    static const char *reals[] = {"tracklab.transmittance", "tracklab.mubar_lo",
                                  "tracklab.mubar_hi",      "tracklab.mu_c_lo",
                                  "tracklab.mu_c_hi",       "tracklab.nonfinite"};
    a.kind = EXR_ATTRIBUTE_DOUBLE;
    for (int i = 0; i < 6; i++)
        CHECK(exr_read_attribute(path, reals[i], &a, text, sizeof text, error, sizeof error) == 0,
              "%s attribute: %s", reals[i], error);
}

int main(int argc, char **argv)
{
    if (argc != 6) {
        fprintf(stderr, "usage: test_exr_matches_csv PLANE.exr PLANE.csv SAMPLES SEED PROFILE\n");
        return 2;
    }
    struct exr_image image;
    struct csv_table csv;
    char error[512];
    if (exr_read_planes(argv[1], &image, error, sizeof error) != 0) {
        fprintf(stderr, "%s\n", error);
        return 1;
    }
    if (csv_table_read(argv[2], &csv) != 0)
        return 1;
    CHECK(image.width * image.height == csv.rows, "%dx%d pixels for %d rows", image.width,
          image.height, csv.rows);
    if (image.width * image.height == csv.rows)
        check_channels(&image, &csv);
    check_attributes(argv[1], atof(argv[3]), atof(argv[4]), argv[5]);
    exr_image_free(&image);
    csv_table_free(&csv);
    return check_summary();
}
