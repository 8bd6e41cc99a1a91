/* The one table of command-line options: the parser, every command's --help and the man
 * page (tracklab(1)) are generated from it. Estimator parameters (--mubar, --mu-c, --steps,
 * ...) join it from the estimator registry. */
#ifndef TL_CLI_OPTION_TABLE_H
#define TL_CLI_OPTION_TABLE_H

#include <stdio.h>

enum command_id {
    CMD_RENDER,
    CMD_FIGURE,
    CMD_BENCH,
    CMD_MERGE,
    CMD_PLOT,
    CMD_DEVICES,
    CMD_ESTIMATORS,
    CMD_COLUMNS,
    CMD_ADVISE,
    CMD_VOLUMES,
    CMD_PROFILE,
    CMD_SWEEP,
    CMD_HELP,
    CMD_VERSION,
    COMMAND_COUNT
};

#define ON(command) (1u << (command))
#define RUNS (ON(CMD_RENDER) | ON(CMD_FIGURE) | ON(CMD_BENCH))

enum option_id {
    OPT_HELP,
    OPT_QUIET,
    OPT_VERBOSE,
    OPT_ESTIMATOR,
    OPT_ESTIMATORS,
    OPT_PROFILE,
    OPT_TRANSMITTANCE,
    OPT_SIZE,
    OPT_SAMPLES,
    OPT_SEED,
    OPT_STREAM,
    OPT_SAMPLING,
    OPT_PRECISION,
    OPT_MAX_LOOKUPS,
    OPT_DEVICE,
    OPT_LANES,
    OPT_LOCAL_SIZE,
    OPT_ACCUMULATE,
    OPT_BATCH,
    OPT_TILE,
    OPT_SAMPLE_RANGE,
    OPT_SNAPSHOTS,
    OPT_CHECKPOINT,
    OPT_CHECKPOINT_EVERY,
    OPT_RESUME,
    OPT_EXR,
    OPT_CSV,
    OPT_PNG,
    OPT_PARTIAL,
    OPT_JSON,
    OPT_OUT,
    OPT_PLOTS,
    OPT_ALLOW_GAPS,
    OPT_REPEAT,
    OPT_HOST_THREADS,
    OPT_MAN,
    OPT_DRY_RUN,
    OPT_COMPOSE_ONLY,
    OPT_PREVIEW,
    OPT_CEILING,
    OPT_BUDGET,
    OPT_VERIFY,
    OPT_RECALIBRATE,
    OPT_COST_MODEL,
    OPT_VOLUME,
    OPT_VIEW,
    OPT_RAY,
    OPT_DENSITY_SCALE,
    OPT_MAJORANT_GRID,
    OPT_MAJORANT_SCALE,
    OPT_CONTROL,
    OPT_LOOKUP,
    OPT_FILTER,
    OPT_CAMERA,
    OPT_FIXED_COUNT,
    /* then one per estimator parameter name, in registry order of first use */
};

#define OPTION_MAX 96

struct option_spec {
    int id;
    const char *name;  /* "--samples" */
    char short_name;   /* 'q', or 0 */
    const char *value; /* metavar, "N"; NULL for a flag */
    const char *help;  /* lines separated by '\n' */
    unsigned commands; /* ON(CMD_...) bits */
    const char *param; /* estimator parameter name, for parameter options */
};

struct command_spec {
    const char *name;
    const char *usage;   /* after "tracklab NAME " */
    const char *summary; /* one line */
    const char *about;   /* a paragraph */
};

const struct command_spec *command_spec(enum command_id command);
/* The command called name, or -1. */
int command_find(const char *name);

/* Every option, parameter options included; returns how many. */
int option_table(const struct option_spec **table);

/* The option id of an estimator parameter, or -1. */
int option_for_param(const char *param);

void print_command_help(FILE *out, enum command_id command);
void print_usage(FILE *out);
void print_man_page(FILE *out);

#endif
