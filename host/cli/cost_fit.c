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

/* One setup's timed runs, so that several setups can take turns on the device. */
struct timed_setup {
    const struct run_setup *setup;
    struct config_class classes[2];
    struct device_runner runner;
    double seconds[MAX_REPEAT], busy[MAX_REPEAT];
    struct run_totals totals;
};

static void timed_open(struct timed_setup *t, const struct run_setup *setup,
                       const struct cl_target *target, const struct variant_request *variant)
{
    t->setup = setup;
    config_classes_build(t->classes, setup);
    device_runner_open(&t->runner, target, setup, t->classes, variant);
}

/* Run i of the setup's samples; stats, where not NULL, gets every configuration's. */
static void timed_run(struct timed_setup *t, int i, struct moments *stats)
{
    const struct run_setup *setup = t->setup;
    struct run_state state;
    run_state_init(&state, setup->count, 0, setup->run->samples, NULL, 0);
    struct run_loop_options options = {.quiet = 1};
    double busy = t->runner.busy_seconds;
    run_loop(&state, setup, &t->runner, 1, &options, &t->totals);
    t->busy[i] = t->runner.busy_seconds - busy;
    for (int c = 0; stats && c < setup->count; c++)
        run_state_result(&state, c, &stats[c]);
    run_state_free(&state);
    t->seconds[i] = t->totals.seconds;
}

static struct plane_timing timed_close(struct timed_setup *t, int repeat)
{
    struct plane_timing timing = {median(t->seconds, repeat), 0.0,
                                  (double)t->totals.samples,  (double)t->totals.lookups,
                                  median(t->busy, repeat),    0.0};
    timing.spread = 0.5 * (t->seconds[repeat - 1] - t->seconds[0]); /* sorted by median() */
    timing.device_spread = 0.5 * (t->busy[repeat - 1] - t->busy[0]);
    device_runner_close(&t->runner);
    config_classes_free(t->classes);
    return timing;
}

void time_setups(const struct run_setup *const setups[], int count, const struct cl_target *target,
                 const struct variant_request *variant, int repeat, struct moments *const stats[],
                 struct plane_timing out[])
{
    if (repeat < 1 || repeat > MAX_REPEAT)
        repeat = repeat < 1 ? 1 : MAX_REPEAT;
    struct timed_setup *timed = calloc((size_t)count, sizeof *timed);
    if (!timed)
        tl_runtime_error("out of memory for %d timings", count);
    for (int k = 0; k < count; k++)
        timed_open(&timed[k], setups[k], target, variant);
    for (int i = 0; i < repeat; i++)
        for (int k = 0; k < count; k++)
            timed_run(&timed[k], i, stats ? stats[k] : NULL);
    for (int k = 0; k < count; k++)
        out[k] = timed_close(&timed[k], repeat);
    free(timed);
}

struct plane_timing time_setup(const struct run_setup *setup, const struct cl_target *target,
                               const struct variant_request *variant, int repeat,
                               struct moments *stats)
{
    struct plane_timing t;
    time_setups(&setup, 1, target, variant, repeat, &stats, &t);
    return t;
}

struct plane_timing timing_on_device(struct plane_timing t)
{
    t.seconds = t.device_seconds;
    t.spread = t.device_spread;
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
        NAN,
    };
    return c;
}
