/* tracklab: Monte Carlo transmittance estimators over planes of configurations. */
#include "commands.h"
#include "fail.h"

#include <stdio.h>
#include <string.h>

static const char USAGE[] =
    "usage: tracklab COMMAND [OPTIONS]\n"
    "\n"
    "Measures the residual ratio tracking transmittance estimator over a plane of\n"
    "configurations (mubar left to right, mu_c growing upwards) on an OpenCL device.\n"
    "\n"
    "commands:\n"
    "  render    one plane into EXR/CSV files\n"
    "  figure    every built-in profile at T = 0.25 and 0.05 into a directory\n"
    "  devices   list OpenCL platforms and devices\n"
    "  bench     time the kernel against the scalar C reference on the host's cores\n"
    "\n"
    "'tracklab COMMAND --help' describes each command's options.\n";

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(USAGE, stderr);
        return TL_EXIT_USAGE;
    }
    const char *command = argv[1];
    if (strcmp(command, "--help") == 0 || strcmp(command, "-h") == 0 ||
        strcmp(command, "help") == 0) {
        fputs(USAGE, stdout);
        return TL_EXIT_OK;
    }
    if (strcmp(command, "--version") == 0) {
        printf("tracklab %s\n", TRACKLAB_VERSION);
        return TL_EXIT_OK;
    }
    if (strcmp(command, "render") == 0)
        return command_render(argc - 1, argv + 1);
    if (strcmp(command, "figure") == 0)
        return command_figure(argc - 1, argv + 1);
    if (strcmp(command, "devices") == 0)
        return command_devices(argc - 1, argv + 1);
    if (strcmp(command, "bench") == 0)
        return command_bench(argc - 1, argv + 1);
    tl_usage_error("unknown command '%s': use render, figure, devices or bench (see 'tracklab "
                   "--help')",
                   command);
}
