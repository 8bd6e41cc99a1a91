#include "exr_output.h"

#include "exr_writer.h"
#include "fail.h"

#include <stdlib.h>

enum {
    CH_MEAN,
    CH_VARIANCE,
    CH_COST,
    CH_REF_MEAN,
    CH_REF_VARIANCE,
    CH_REF_LOG10_VARIANCE,
    CH_REF_RELSD,
    CH_ZSCORE,
    CH_BOUNDING,
    CH_NONNEGATIVE,
    CHANNEL_COUNT
};

static const char *const channel_names[CHANNEL_COUNT] = {"mc.mean",
                                                         "mc.variance",
                                                         "mc.cost",
                                                         "ref.mean",
                                                         "ref.variance",
                                                         "ref.log10_variance",
                                                         "ref.relsd_variance",
                                                         "zscore",
                                                         "bounding",
                                                         "nonnegative"};

static float channel_value(const struct plane_result *r, int channel, int i)
{
    const struct rrt_reference *ref = &r->reference[i];
    switch (channel) {
    case CH_MEAN:
        return (float)r->stats[i].mean;
    case CH_VARIANCE:
        return (float)result_variance(r, i);
    case CH_COST:
        return (float)result_cost(r, i);
    case CH_REF_MEAN:
        return (float)ref->mean;
    case CH_REF_VARIANCE:
        return (float)ref->variance;
    case CH_REF_LOG10_VARIANCE:
        return (float)ref->log10_variance;
    case CH_REF_RELSD:
        return (float)ref->relsd_variance;
    case CH_ZSCORE:
        return (float)result_zscore(r, i);
    case CH_BOUNDING:
        return (float)ref->bounding;
    default:
        return (float)ref->nonnegative;
    }
}

static struct exr_attribute text_attribute(const char *name, const char *value)
{
    struct exr_attribute a = {name, EXR_ATTRIBUTE_STRING, value, 0.0, 0};
    return a;
}

static struct exr_attribute real_attribute(const char *name, double value)
{
    struct exr_attribute a = {name, EXR_ATTRIBUTE_DOUBLE, NULL, value, 0};
    return a;
}

void exr_write_plane_result(const char *path, const struct plane_result *r)
{
    int count = plane_size(&r->plane);
    float *pixels = malloc((size_t)count * CHANNEL_COUNT * sizeof *pixels);
    if (!pixels)
        tl_runtime_error("out of memory writing %s", path);
    struct exr_channel channels[CHANNEL_COUNT];
    for (int c = 0; c < CHANNEL_COUNT; c++) {
        float *plane = pixels + (size_t)c * (size_t)count;
        for (int i = 0; i < count; i++)
            plane[i] = channel_value(r, c, i);
        channels[c].name = channel_names[c];
        channels[c].pixels = plane;
    }
    const struct profile *p = r->profile;
    struct exr_attribute attributes[] = {
        text_attribute("tracklab.profile", p->name),
        real_attribute("tracklab.transmittance", r->transmittance),
        text_attribute("tracklab.scaled", r->scaled ? "to transmittance" : "file values"),
        real_attribute("tracklab.depth", p->depth),
        real_attribute("tracklab.mu_min", p->mu_min),
        real_attribute("tracklab.mu_max", p->mu_max),
        real_attribute("tracklab.mubar_lo", r->plane.mubar.lo),
        real_attribute("tracklab.mubar_hi", r->plane.mubar.hi),
        real_attribute("tracklab.mu_c_lo", r->plane.mu_c.lo),
        real_attribute("tracklab.mu_c_hi", r->plane.mu_c.hi),
        real_attribute("tracklab.samples", (double)r->samples),
        real_attribute("tracklab.seed", (double)r->seed),
        real_attribute("tracklab.nonfinite", (double)r->totals.nonfinite),
        text_attribute("tracklab.estimator", r->estimator_name),
        text_attribute("tracklab.device", r->device_name),
        text_attribute("tracklab.version", TRACKLAB_VERSION),
    };
    char error[512];
    int status =
        exr_write_planes(path, r->plane.width, r->plane.height, channels, CHANNEL_COUNT, attributes,
                         (int)(sizeof attributes / sizeof attributes[0]), error, sizeof error);
    free(pixels);
    if (status != 0)
        tl_runtime_error("%s", error);
}
