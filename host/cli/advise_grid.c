/* tracklab advise on a volume: the search over majorant grids, controls and majorant scales
 * for the estimators that run on segments. On a grid of N > 1 cells per axis each ray's
 * segments set mubar and mu_c, so what is left to search is the control's kind and the
 * majorant scale S (every cell's majorant S times its bound); each candidate's error and
 * cost are the closed forms summed over the rays, the cost model charging the walk through
 * the segments (core/segments.h). */
#include "cli/advise.h"
#include "cli/volume_request.h"

#include "core/fail.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One estimator's line search over S on one grid and control. */
struct scale_line {
    const struct advice *advice;
    struct grid_rays *rays;
    const struct advise_medium *medium;
    enum control_kind kind;
    const struct budget *budget;
    double params[ESTIMATOR_MAX_PARAMS];
};

static void evaluate_scale(double scale, void *data, struct prediction *out)
{
    struct scale_line *line = data;
    const struct advice *a = line->advice;
    grid_rays_set(line->rays, line->kind, scale);
    predict(a->estimator, a->sampling, line->medium, line->params, &a->cost, line->budget, out);
}

/* S's box. An unbiased estimator (RRT) takes any S, in the span one cell's mubar is searched
 * in (core/optimise.h: mu_max / 16 to 16 mu_max), so that one cell and finer grids compete
 * on the same terms; its efficiency rises with S on every grid and control (Var x cost =
 * T^2 expm1(B / S) (a + b S) falls for every a, b >= 0, as for mubar on a profile), so its
 * best is the box's top, which the advice says. A biased one (delta) needs bounding
 * majorants on segments, S >= 1; there its error does not depend on S and its cost grows
 * with it, so its best is S = 1. An estimator without a majorant of its own (ray
 * marching's and the jackknife's strata, unbiased ray marching's combs, all in the
 * majorant's depth) sees the same problem at every S (S scales every cell's majorant and
 * their sum alike): S = 1 alone. */
static void scale_box(const struct grid_search *g, const struct estimator *e, double *lo,
                      double *hi)
{
    double span = SEARCH_DEFAULTS.rate_span;
    int scaled = estimator_param_index(e, "mubar") >= 0;
    *lo = !isnan(g->scale) ? g->scale : !scaled ? 1.0 : e->unbiased ? 1.0 / span : 1.0;
    *hi = !isnan(g->scale) ? g->scale : !scaled ? 1.0 : span;
}

/* The at-edge flag of a scale: the box's top, or its bottom where that is not the bound
 * the estimator needs. */
static int scale_at_edge(const struct grid_search *g, const struct estimator *e, double scale)
{
    double lo, hi;
    scale_box(g, e, &lo, &hi);
    if (!(hi > lo))
        return 0;
    double width = log(hi / lo);
    return fabs(log(scale / hi)) <= 1e-6 * width ||
           (e->unbiased && fabs(log(scale / lo)) <= 1e-6 * width);
}

/* The controls searched: --control's, or every kind; one (none) for an estimator without. */
static int controls_of(const struct grid_search *g, const struct estimator *e,
                       enum control_kind kinds[CONTROL_KINDS])
{
    if (estimator_param_index(e, "mu_c") < 0) {
        kinds[0] = CONTROL_NONE;
        return 1;
    }
    if (g->control >= 0) {
        kinds[0] = (enum control_kind)g->control;
        return 1;
    }
    for (int k = 0; k < CONTROL_KINDS; k++)
        kinds[k] = (enum control_kind)k;
    return CONTROL_KINDS;
}

/* Every control and S of one estimator on one grid; returns the evaluations. */
static int search_grid(const struct grid_search *g, struct advice *a, struct grid_medium *grid,
                       const struct budget *b)
{
    const struct estimator *e = a->estimator;
    enum control_kind kinds[CONTROL_KINDS];
    int count = controls_of(g, e, kinds), evaluations = 0;
    double lo, hi;
    scale_box(g, e, &lo, &hi);
    for (int k = 0; k < count; k++) {
        struct scale_line line = {a, &grid->rays, &grid->medium, kinds[k], b, {0.0}};
        default_params(e, &grid->medium, NULL, line.params);
        struct prediction best;
        double scale;
        evaluations += optimise_line(lo, hi, 1, evaluate_scale, &line, &best, &scale);
        if (!prediction_better(&best, &a->prediction))
            continue;
        /* The segments set mubar and mu_c: the prediction gives the rays' mean of them. */
        memcpy(best.params, best.ray_params, sizeof best.params);
        a->prediction = best;
        int control = estimator_param_index(e, "mu_c") >= 0 ? (int)kinds[k] : -1;
        a->choice = (struct grid_choice){grid->rays.cells, control, scale, 1};
        a->at_bound = scale_at_edge(g, e, scale);
    }
    return evaluations;
}

void advise_grids(struct grid_search *g, struct advice **advice, int count, const struct budget *b)
{
    for (int k = 0; k < count; k++) {
        struct advice *a = advice[k];
        if (!a->on_grid || !g->grid_count)
            continue;
        int evaluations = 0;
        for (int c = 0; c < g->grid_count; c++)
            evaluations += search_grid(g, a, &g->grids[c], b);
        size_t used = strlen(a->source_detail);
        snprintf(a->source_detail + used, sizeof a->source_detail - used,
                 "; majorant grids %d to %d cells per axis, controls and scales: %d evaluations",
                 g->grids[0].rays.cells, g->grids[g->grid_count - 1].rays.cells, evaluations);
    }
}

void grid_search_add(struct grid_search *g, const struct grid_rays *rays)
{
    if (g->grid_count == (int)(sizeof g->grids / sizeof g->grids[0]))
        tl_runtime_error("more than %d majorant grids to search", g->grid_count);
    struct grid_medium *grid = &g->grids[g->grid_count++];
    grid->rays = *rays;
    grid->contexts = malloc((size_t)rays->count * sizeof *grid->contexts);
    if (!grid->contexts)
        tl_runtime_error("out of memory for %d rays", rays->count);
    /* A segment's majorant and control change no ray's transmittance. */
    for (int r = 0; r < rays->count; r++)
        grid->contexts[r] = (struct estimator_context){&rays->rays[r], exp(-rays->rays[r].depth)};
    grid->medium = (struct advise_medium){rays->count, grid->contexts};
}

struct grid_rays *grid_search_rays(struct grid_search *g, int cells)
{
    for (int c = 0; c < g->grid_count; c++)
        if (g->grids[c].rays.cells == cells)
            return &g->grids[c].rays;
    return NULL;
}

void grid_search_free(struct grid_search *g)
{
    for (int c = 0; c < g->grid_count; c++) {
        grid_rays_free(&g->grids[c].rays);
        free(g->grids[c].contexts);
    }
    g->grid_count = 0;
}
