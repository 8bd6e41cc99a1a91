/* tracklab advise: one recommendation per estimator, and how its output is written
 * (cli/advise_output.c). */
#ifndef TL_CLI_ADVISE_H
#define TL_CLI_ADVISE_H

#include "cli/arguments.h"
#include "cli/volume_request.h"
#include "core/optimise.h"

#include <stdio.h>

/* A render of the recommendation at the budget, against the prediction. Its seconds are the
 * device's busy time (launches and their transfers), as the cost model's calibration counts
 * them: the host's time between launches (0.003 to 0.3 s a run measured on 2 shared cores)
 * does not grow with the samples, so that a short render (a small image, a ray) measured up
 * to twice its prediction on the wall clock; wall_seconds keeps the wall clock's. */
struct verification {
    double samples, seconds; /* of the render (seconds: the median of the timed runs) */
    double seconds_spread;   /* half the range of the timed runs */
    double wall_seconds;     /* the median of the timed runs' wall time */
    double wall_ratio;       /* wall seconds per sample over the model's */
    double mean, variance, variance_se, bias, bias_se, lookups, lookups_se;
    double seconds_per_sample, seconds_per_sample_se;
    /* Measured (device) seconds per sample over the model's: the clock is no statistical quantity
     * (other work on the device moves it), so this is a figure, not a test. */
    double seconds_ratio;
    double error, error_se, efficiency, efficiency_se;
    /* |measured - predicted| in standard errors: of the variance (error), the lookups, and
     * of the efficiency counted in lookups (the statistical part, without the clock). */
    double error_z, lookups_z, lookup_efficiency_z;
    /* The sharper parts of error_z: s^2 against Var, and the mean's bias against the
     * predicted bias (the error's N bias^2 is known from one render only to about Var). */
    double variance_z, bias_z;
    int statistical; /* the prediction is trustworthy, so the z's mean something */
};

/* On a volume, for an estimator that runs on majorant segments: the majorant grid, control
 * and majorant scale of the recommendation (cli/advise_grid.c). */
struct grid_choice {
    int cells;    /* cells per axis; 1: one global majorant, its mubar and mu_c constants */
    int control;  /* enum control_kind; -1: mu_c searched as a constant (one cell) or none */
    double scale; /* mubar over the grid's bound (one cell: the searched mubar's) */
    int segments; /* the rays take mubar and mu_c from the cells' segments: on a grid above
                     one cell, or on one cell for a camera's rays, which differ in length */
};

struct advice {
    const struct estimator *estimator;
    unsigned sampling;
    struct prediction prediction;
    const char *source; /* "closed forms" or "pilot" */
    char source_detail[160];
    struct cost_model cost;
    const char *cost_source; /* "cache", "calibrated", "--cost-model" */
    const char *cost_medium; /* what it was calibrated on: "profile", "volume"; NULL: given */
    int at_bound;            /* the best lies on the search's edge */
    int exact;               /* no error up to rounding (core/optimise.h) */
    double relative;         /* efficiency / the best one's */
    int verified;
    struct verification check;
    int on_grid; /* a volume's medium and an estimator on segments: `choice` was searched */
    struct grid_choice choice;
};

/* "trustworthy", "heavy tails", "exact", "unknown": from the predicted relsd of s^2. */
const char *advice_trust(const struct advice *a);

/* The parameters as "mubar=12.5 mu_c=3.1", after the grid's choice where it has one
 * ("majorant grid 32, control mean, scale 1: "). */
const char *advice_parameters(const struct advice *a);
/* The choice's control: "none", "mean", "mid", "min", "constant" (one cell, mu_c searched)
 * or "-" (the estimator takes none). */
const char *advice_control(const struct advice *a);

/* One majorant grid's rays, and the medium the closed forms sum over: its contexts. */
struct grid_medium {
    struct grid_rays rays;
    struct estimator_context *contexts;
    struct advise_medium medium;
};

/* What the search over majorant grids works on: a volume's medium (an image's rays, or one
 * ray) through each grid above one cell, built once for every estimator and every budget
 * round, and what the options fix. */
struct grid_search {
    struct grid_medium grids[24]; /* of 2, 4, ... cells per axis, or --majorant-grid's */
    int grid_count;
    int control;  /* --control's kind, or -1: every kind is searched */
    double scale; /* --majorant-scale, or NaN: searched */
    double bound; /* one cell's majorant at scale 1, in the rays' units */
};

/* Adds the rays through the next grid (the search keeps and frees them). */
void grid_search_add(struct grid_search *g, const struct grid_rays *rays);
/* The rays through the grid of `cells` per axis, or NULL where it is not searched. */
struct grid_rays *grid_search_rays(struct grid_search *g, int cells);
void grid_search_free(struct grid_search *g);

/* Each advice with on_grid set that the grids' closed forms predict more efficient than its
 * own takes that grid, control and scale; the prediction's mubar and mu_c become the rays'
 * mean majorant and control optical depths. */
void advise_grids(struct grid_search *g, struct advice **advice, int count, const struct budget *b);

struct advise_report {
    const char *profile;
    double transmittance;
    const struct budget *budget;
    const char *device;    /* NULL without one */
    struct advice *advice; /* ranked, best first */
    int count;
    int ranking_holds; /* with --verify: -1 not checked */
    char ranking_note[256];
};

void advise_print_table(FILE *out, const struct advise_report *r);
void advise_write_json(const char *path, const struct advise_report *r);
void advise_write_csv(const char *path, const struct advise_report *r);

#endif
