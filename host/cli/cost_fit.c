#include "cli/cost_fit.h"

#include "cl/device_runner.h"
#include "cl/run_loop.h"
#include "core/fail.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_REPEAT = 64 };

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *values, int count)
{
    qsort(values, (size_t)count, sizeof *values, compare_doubles);
    return count % 2 ? values[count / 2] : 0.5 * (values[count / 2 - 1] + values[count / 2]);
}

struct plane_timing time_plane(const struct run_definition *run, const struct cl_target *target,
                               const struct variant_request *variant, int repeat,
                               struct moments *stats)
{
    struct run_setup setup;
    run_setup_build(&setup, run, target->has_fp64);
    struct plane_timing t = time_setup(&setup, target, variant, repeat, stats);
    run_setup_free(&setup);
    return t;
}

struct plane_timing time_setup(const struct run_setup *setup, const struct cl_target *target,
                               const struct variant_request *variant, int repeat,
                               struct moments *stats)
{
    if (repeat < 1 || repeat > MAX_REPEAT)
        repeat = repeat < 1 ? 1 : MAX_REPEAT;
    const struct run_definition *run = setup->run;
    struct config_class classes[2];
    config_classes_build(classes, setup);
    struct device_runner runner;
    device_runner_open(&runner, target, setup, classes, variant);
    double seconds[MAX_REPEAT];
    struct run_totals totals = {0};
    for (int i = 0; i < repeat; i++) {
        struct run_state state;
        run_state_init(&state, setup->count, 0, run->samples, NULL, 0);
        struct run_loop_options options = {.quiet = 1};
        run_loop(&state, setup, &runner, 1, &options, &totals);
        for (int c = 0; stats && c < setup->count; c++)
            run_state_result(&state, c, &stats[c]);
        run_state_free(&state);
        seconds[i] = totals.seconds;
    }
    struct plane_timing t = {median(seconds, repeat), 0.0, (double)totals.samples,
                             (double)totals.lookups};
    t.spread = 0.5 * (seconds[repeat - 1] - seconds[0]); /* sorted by median() */
    device_runner_close(&runner);
    config_classes_free(classes);
    return t;
}

struct run_definition half_x_plane(const struct run_definition *run)
{
    struct run_definition half = *run;
    half.plane.x.hi = half.plane.x.lo + 0.5 * (half.plane.x.hi - half.plane.x.lo);
    if (half.plane.x_integer)
        half.plane.x.hi = floor(half.plane.x.hi);
    if (half.plane.x_integer && half.plane.width > half.plane.x.hi - half.plane.x.lo + 1)
        half.plane.width = (int)(half.plane.x.hi - half.plane.x.lo + 1);
    half.tile = (struct tile){0, half.plane.width, 0, half.plane.height};
    return half;
}

struct cost_model cost_model_fit(const struct plane_timing *full, const struct plane_timing *half)
{
    double det = full->samples * half->lookups - half->samples * full->lookups;
    struct cost_model c = {
        (full->seconds * half->lookups - half->seconds * full->lookups) / det,
        (full->samples * half->seconds - half->samples * full->seconds) / det,
        NAN, /* a plane of a profile walks no segments */
    };
    return c;
}
