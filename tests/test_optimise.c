#define _POSIX_C_SOURCE 200809L /* clock_gettime */
/* advise's optimiser (host/core/optimise.c) against dense planes of the same closed forms,
 * on every built-in profile at T = 25% and 5%, and the known optima of RRT. */
#include "check.h"
#include "core/optimise.h"
#include "core/profile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* A per-sample overhead of 5 lookups; profiles have no segments to walk. */
static const struct cost_model COST = {5e-9, 1e-9, 0.0, 0.0};
static const struct budget BUDGET = {0, 1048576.0};
/* advise's box but for fewer steps: a comb's closed form costs O(steps), a plane of every
 * step count O(steps^2). */
static const struct search_limits LIMITS = {16.0, 48};

static double seconds_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double coordinate(const struct search_axis *a, double v)
{
    return a->log_scale ? log(v / a->lo) / log(a->hi / a->lo) : (v - a->lo) / (a->hi - a->lo);
}

static double value(const struct search_axis *a, double u)
{
    return a->log_scale ? a->lo * pow(a->hi / a->lo, u) : a->lo + u * (a->hi - a->lo);
}

/* The plane's efficiency at cell (i, j) of side cells over the axes. */
static double plane_efficiency(const struct estimator *e, const struct advise_medium *m,
                               const struct search_axis *axes, int count, int cells, int i, int j,
                               double *params)
{
    default_params(e, m, NULL, params);
    int index[2] = {i, j};
    for (int k = 0; k < count; k++)
        params[axes[k].param] =
            axes[k].integer ? axes[k].lo + index[k] : value(&axes[k], (index[k] + 0.5) / cells);
    struct prediction p;
    predict(e, e->default_sampling, m, params, &COST, &BUDGET, &p);
    return isnan(p.efficiency) ? -INFINITY : p.efficiency;
}

/* 1 if no point of the 9x9 stencil of cells (plane spacing 1 / cells) around best is better. */
static int local_maximum(const struct estimator *e, const struct advise_medium *m,
                         const struct search_axis *axes, int count, int cells,
                         const struct prediction *best)
{
    double params[ESTIMATOR_MAX_PARAMS];
    for (int i = -4; i <= 4; i++)
        for (int j = count > 1 ? -4 : 0; j <= (count > 1 ? 4 : 0); j++) {
            default_params(e, m, NULL, params);
            int step[2] = {i, j};
            for (int k = 0; k < count; k++) {
                double u =
                    coordinate(&axes[k], best->params[axes[k].param]) + step[k] * 1.0 / cells;
                params[axes[k].param] = value(&axes[k], fmin(fmax(u, 0.0), 1.0));
            }
            struct prediction p;
            predict(e, e->default_sampling, m, params, &COST, &BUDGET, &p);
            if (p.efficiency > best->efficiency * (1.0 + 1e-9))
                return 0;
        }
    return 1;
}

/* The optimiser is not worse than any point of the plane, and its optimum lies within the
 * plane's resolution of the plane's best: within one cell of it, or no better than the
 * plane's best by more than the efficiency varies across one cell there, or else a local
 * maximum on a plane 8 times finer around it. */
static void check_against_plane(const struct estimator *e, const struct advise_medium *m,
                                const char *label, int cells)
{
    struct search_axis axes[2];
    int count = search_axes(e, m, NULL, &LIMITS, axes);
    struct prediction best;
    optimise(e, e->default_sampling, m, NULL, &LIMITS, &COST, &BUDGET, &best);
    int nx = axes[0].integer ? (int)(axes[0].hi - axes[0].lo + 1) : cells;
    int ny = count > 1 ? cells : 1;
    double *grid = malloc(sizeof *grid * nx * ny), params[ESTIMATOR_MAX_PARAMS];
    int bi = 0, bj = 0;
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++) {
            grid[i * ny + j] = plane_efficiency(e, m, axes, count, cells, i, j, params);
            if (grid[i * ny + j] > grid[bi * ny + bj])
                bi = i, bj = j;
        }
    double top = grid[bi * ny + bj], variation = 0.0;
    for (int i = bi - 1; i <= bi + 1; i++)
        for (int j = bj - 1; j <= bj + 1; j++)
            if (i >= 0 && i < nx && j >= 0 && j < ny && isfinite(top))
                variation = fmax(variation, fabs(grid[i * ny + j] / top - 1.0));
    CHECK(best.efficiency >= top * (1.0 - 1e-9),
          "%s %s: optimiser %.6g below the plane's best %.6g", e->name, label, best.efficiency,
          top);
    double distance = 0.0;
    int index[2] = {bi, bj};
    for (int k = 0; k < count; k++) {
        double u = axes[k].integer ? best.params[axes[k].param] - axes[k].lo
                                   : coordinate(&axes[k], best.params[axes[k].param]) * cells - 0.5;
        distance = fmax(distance, fabs(u - index[k]));
    }
    /* No error up to rounding: found by the optimiser's special controls (mu_c = mu), which a
     * plane's cells miss, where the plane's efficiencies measure rounding. */
    int exact = prediction_exact(&best, m);
    int resolved = exact || distance <= 1.0 || best.efficiency <= top * (1.0 + variation);
    /* Better than the plane by more than it resolves (a valley narrower than a cell, such as
     * next flight's at mu_c = -mubar): then no point of a plane 8 times finer around it may
     * be better. */
    if (!resolved && !axes[0].integer)
        resolved = local_maximum(e, m, axes, count, cells * 8, &best);
    CHECK(resolved, "%s %s: optimum %.6g at %.3g cells from the plane's best %.6g (variation %.3g)",
          e->name, label, best.efficiency, distance, top, variation);
    free(grid);
}

static void test_every_profile(void)
{
    double seconds[16] = {0};
    for (int pi = 0; pi < profile_builtin_count(); pi++)
        for (int t = 0; t < 2; t++) {
            struct profile p;
            profile_load(&p, profile_builtin_name(pi));
            double transmittance = t ? 0.05 : 0.25;
            profile_scale_to_transmittance(&p, transmittance);
            struct estimator_context ctx = {&p, transmittance};
            struct advise_medium m = {1, &ctx};
            char label[300];
            snprintf(label, sizeof label, "%s T=%g", p.name, transmittance);
            for (int k = 0; k < estimator_count(); k++) {
                const struct estimator *e = estimator_at(k);
                if (!has_closed_form_variance(e, e->default_sampling, &m))
                    continue;
                double start = seconds_now();
                /* The power series' closed form sums O(mubar^2) terms: a coarser plane. */
                check_against_plane(e, &m, label, strcmp(e->name, "power-series") ? 32 : 16);
                seconds[k] += seconds_now() - start;
                printf("%s %s: %.2f s\n", e->name, label, seconds_now() - start);
                fflush(stdout);
            }
            profile_free(&p);
        }
    for (int k = 0; k < estimator_count(); k++)
        printf("%s: %.2f s\n", estimator_at(k)->name, seconds[k]);
}

/* RRT: at fixed mubar the best control is the mean of mu, whatever the profile. */
static void test_rrt_control(void)
{
    const struct estimator *rrt = estimator_find("rrt");
    for (int pi = 0; pi < profile_builtin_count(); pi++) {
        struct profile p;
        profile_load(&p, profile_builtin_name(pi));
        profile_scale_to_transmittance(&p, 0.05);
        struct estimator_context ctx = {&p, 0.05};
        struct advise_medium m = {1, &ctx};
        struct search_axis axes[2];
        double fixed[ESTIMATOR_MAX_PARAMS] = {NAN, NAN, NAN, NAN};
        for (double scale = 0.5; scale <= 8.0; scale *= 4.0) {
            fixed[0] = scale * p.mu_max;
            search_axes(rrt, &m, fixed, NULL, axes);
            struct prediction best;
            optimise(rrt, rrt->default_sampling, &m, fixed, NULL, &COST, &BUDGET, &best);
            CHECK(fabs(best.params[1] - p.depth) <= 1e-5 * (axes[0].hi - axes[0].lo),
                  "rrt %s mubar %g: mu_c %.9g, the mean of mu is %.9g", p.name, fixed[0],
                  best.params[1], p.depth);
        }
        profile_free(&p);
    }
}

/* RRT at mu_c = mean: Var x lookups falls towards T^2 S as mubar grows, S = int (mu -
 * mean)^2; so does Var x (c0 + c1 lookups) for any per-sample overhead c0, whose limit is
 * T^2 S c1: the wall-time optimum in mubar is not finite, and the optimiser's lies on the
 * edge of its search. */
static void test_rrt_mubar(void)
{
    const struct estimator *rrt = estimator_find("rrt");
    struct profile p;
    profile_load(&p, "bump");
    profile_scale_to_transmittance(&p, 0.25);
    struct estimator_context ctx = {&p, 0.25};
    struct advise_medium m = {1, &ctx};
    double limit = 0.25 * 0.25 * p.central[2], previous = INFINITY, previous_time = INFINITY;
    for (int k = 0; k <= 24; k++) {
        double params[ESTIMATOR_MAX_PARAMS] = {p.mu_max * pow(2.0, k - 4), p.depth};
        struct prediction q;
        predict(rrt, rrt->default_sampling, &m, params, &COST, &BUDGET, &q);
        double product = q.variance * q.lookups, time = q.variance * q.seconds_per_sample;
        CHECK(product < previous && product > limit, "rrt mubar %g: Var x lookups %.9g", params[0],
              product);
        CHECK(time < previous_time, "rrt mubar %g: Var x seconds %.9g", params[0], time);
        previous = product, previous_time = time;
    }
    CHECK_CLOSE(previous, limit, 1e-5);
    struct search_axis axes[2];
    search_axes(rrt, &m, NULL, NULL, axes);
    struct prediction best;
    optimise(rrt, rrt->default_sampling, &m, NULL, NULL, &COST, &BUDGET, &best);
    CHECK_CLOSE(best.params[0], axes[0].hi, 1e-9);
    CHECK_CLOSE(best.params[1], p.depth, 1e-6);
    profile_free(&p);
}

int main(void)
{
    test_rrt_mubar();
    test_rrt_control();
    test_every_profile();
    return check_summary();
}
