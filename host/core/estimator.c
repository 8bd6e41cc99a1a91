/* The registry: every estimator file's host part, in the order of kernels/estimators/list.h. */
#define TL_HOST_ONLY
#include "core/estimator.h"
#include "core/segments.h"

#include "../kernels/tl_estimators.h"

#include <math.h>
#include <ctype.h>
#include <stdio.h>
#include <string.h>

static const struct {
    const struct estimator *estimator;
    unsigned id;
    const char *ident;
} registry[] = {
#define TL_ESTIMATOR(id, name) {&tl_##name##_estimator, id, #name},
#include "../kernels/estimators/list.h"
#undef TL_ESTIMATOR
};

enum { REGISTRY_COUNT = sizeof registry / sizeof registry[0] };

int estimator_count(void)
{
    return REGISTRY_COUNT;
}

const struct estimator *estimator_at(int index)
{
    return registry[index].estimator;
}

const struct estimator *estimator_find(const char *name)
{
    for (int i = 0; i < REGISTRY_COUNT; i++)
        if (strcmp(registry[i].estimator->name, name) == 0)
            return registry[i].estimator;
    return NULL;
}

double estimator_cost_variance(const struct estimator *e, const struct estimator_context *ctx,
                               const double *params, unsigned sampling)
{
    return e->cost_variance ? e->cost_variance(ctx, params, sampling)
                            : e->expected_points(ctx, params, sampling);
}

struct segment_steps estimator_segment_steps(const struct estimator *e,
                                             const struct estimator_context *ctx,
                                             const double *params, unsigned sampling)
{
    if (!ctx->profile->segment_count || !e->segment_steps)
        return (struct segment_steps){0.0, 0.0, 0.0};
    return e->segment_steps(ctx, params, sampling);
}

void estimator_segment_params(const struct estimator *e, const struct profile *ray,
                              double params[ESTIMATOR_MAX_PARAMS])
{
    if (!ray->segment_count)
        return;
    int rate = estimator_param_index(e, "mubar"), control = estimator_param_index(e, "mu_c");
    if (rate >= 0) /* the process's rate (core/estimator.h); own points' estimators have none */
        params[rate] = segment_rate_depth(ray);
    if (control >= 0)
        params[control] = segment_control_depth(ray);
}

static int registry_index(const struct estimator *e)
{
    for (int i = 0; i < REGISTRY_COUNT; i++)
        if (registry[i].estimator == e)
            return i;
    return 0;
}

const char *estimator_ident(const struct estimator *e)
{
    return registry[registry_index(e)].ident;
}

unsigned estimator_id(const struct estimator *e)
{
    return registry[registry_index(e)].id;
}

const char *estimator_names(void)
{
    static char names[512];
    if (!names[0])
        for (int i = 0; i < REGISTRY_COUNT; i++)
            snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "",
                     registry[i].estimator->name);
    return names;
}

const char *estimator_segment_names(void)
{
    static char names[256];
    if (!names[0])
        for (int i = 0; i < REGISTRY_COUNT; i++)
            if (registry[i].estimator->segments)
                snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s",
                         names[0] ? ", " : "", registry[i].estimator->name);
    return names;
}

const char *estimator_sampling_name(const struct estimator *e, unsigned sampling)
{
    switch (sampling) {
    case TL_SAMPLING_TRACKING:
        return "tracking";
    case TL_SAMPLING_POISSON:
        return "poisson";
    default:
        return e->own_sampling ? e->own_sampling : "own";
    }
}

int estimator_param_admits(const struct estimator_param *p, double v)
{
    return (p->min_excluded ? v > p->min : v >= p->min) && v <= p->max &&
           (!p->integer || v == floor(v));
}

int estimator_param_index(const struct estimator *e, const char *name)
{
    for (int i = 0; i < e->param_count; i++)
        if (strcmp(e->params[i].name, name) == 0)
            return i;
    return -1;
}

const char *estimator_short_label(const struct estimator *e)
{
    if (e->short_label)
        return e->short_label;
    static char labels[REGISTRY_COUNT][16];
    char *label = labels[registry_index(e)];
    if (!label[0]) {
        const char *name = e->name;
        size_t n = 0;
        if (!strchr(name, '-') && strlen(name) > 4) /* one long word: its first two letters */
            snprintf(label, 16, "%c%c", toupper((unsigned char)name[0]),
                     toupper((unsigned char)name[1]));
        else if (!strchr(name, '-'))
            for (; name[n] && n < 15; n++)
                label[n] = (char)toupper((unsigned char)name[n]);
        else
            for (const char *c = name; *c && n < 15; c++)
                if (c == name || c[-1] == '-')
                    label[n++] = (char)toupper((unsigned char)*c);
    }
    return label;
}

/* matplotlib's tab10 and filled markers, in list order. */
static const char *const colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                      "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
static const char *const markers[] = {"o", "s", "^", "v", "D", "P", "X", "*", "h", "<", ">", "p"};

const char *estimator_colour(const struct estimator *e)
{
    return e->colour ? e->colour : colours[registry_index(e) % (sizeof colours / sizeof *colours)];
}

const char *estimator_marker(const struct estimator *e)
{
    return e->marker ? e->marker : markers[registry_index(e) % (sizeof markers / sizeof *markers)];
}

const char *overlay_style_name(enum overlay_style style)
{
    static const char *const names[OVERLAY_STYLE_COUNT] = {"bounding", "nonnegative", "optimum"};
    return names[style];
}
