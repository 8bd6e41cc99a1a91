/* tracklab: Monte Carlo transmittance estimators over planes of configurations. */
#include "cli/commands.h"
#include "cli/option_table.h"
#include "core/fail.h"
#include "core/metadata.h"
#include "core/text.h"

#include <stdio.h>
#include <string.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

typedef int (*command_function)(int argc, char **argv);

static const command_function functions[COMMAND_COUNT] = {
    [CMD_RENDER] = command_render,
    [CMD_FIGURE] = command_figure,
    [CMD_BENCH] = command_bench,
    [CMD_MERGE] = command_merge,
    [CMD_PLOT] = command_plot,
    [CMD_DEVICES] = command_devices,
    [CMD_ESTIMATORS] = command_estimators,
    [CMD_COLUMNS] = command_columns,
    [CMD_ADVISE] = command_advise,
    [CMD_VOLUMES] = command_volumes,
    [CMD_PROFILE] = command_profile,
    [CMD_SWEEP] = command_sweep,
    [CMD_HELP] = command_help,
};

/* The closed forms allocate and free a few hundred KB of quadrature nodes per configuration
 * on every thread. glibc gives the free top of a heap back to the system beyond 128 KB and
 * page-faults it in again for the next configuration: 14% of weighted delta's set-up. Keep
 * up to 64 MB per heap instead, and take blocks of up to 4 MB from the heap, not from mmap. */
static void keep_freed_memory(void)
{
#ifdef __GLIBC__
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_MMAP_THRESHOLD, 4 << 20);
#endif
}

int main(int argc, char **argv)
{
    keep_freed_memory();
    metadata_set_invocation(argc, argv);
    if (argc < 2) {
        print_usage(stderr);
        return TL_EXIT_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
        print_usage(stdout);
        return TL_EXIT_OK;
    }
    if (strcmp(name, "--version") == 0 || strcmp(name, "-V") == 0 || strcmp(name, "version") == 0) {
        if (argc > 2 && (strcmp(argv[2], "--help") == 0 || strcmp(argv[2], "-h") == 0)) {
            print_command_help(stdout, CMD_VERSION);
            return TL_EXIT_OK;
        }
        if (argc > 2)
            tl_usage_error("'tracklab %s' takes no arguments: drop '%s'", name,
                           text_quoted(argv[2]));
        printf("tracklab %s\n", TRACKLAB_VERSION);
        return TL_EXIT_OK;
    }
    int command = command_find(name);
    if (command < 0 || !functions[command]) {
        const char *names[COMMAND_COUNT];
        for (int c = 0; c < COMMAND_COUNT; c++)
            names[c] = command_spec(c)->name;
        const char *close = closest_word(name, names, COMMAND_COUNT);
        if (close)
            tl_usage_error("unknown command '%s': did you mean '%s'? (see 'tracklab --help')",
                           text_quoted(name), close);
        tl_usage_error("unknown command '%s': see 'tracklab --help' for the commands",
                       text_quoted(name));
    }
    return functions[command](argc - 1, argv + 1);
}
