/* The subcommands; each takes its own argv (argv[0] is the command's name) and returns the
 * exit status. */
#ifndef TL_CLI_COMMANDS_H
#define TL_CLI_COMMANDS_H

int command_render(int argc, char **argv);
int command_figure(int argc, char **argv);
int command_bench(int argc, char **argv);
int command_merge(int argc, char **argv);
int command_plot(int argc, char **argv);
int command_devices(int argc, char **argv);
int command_estimators(int argc, char **argv);
int command_columns(int argc, char **argv);
int command_advise(int argc, char **argv);
int command_volumes(int argc, char **argv);
int command_profile(int argc, char **argv);
int command_sweep(int argc, char **argv);
int command_help(int argc, char **argv);

/* The Python of the plotting module (configured at build time, or TRACKLAB_PYTHON), and
 * the directory holding the module; NULL where none is found. */
const char *plotting_python(void);
const char *plotting_module_dir(void);

/* Runs PYTHON -m module ARGUMENTS... (NULL-terminated) with the module's directory on
 * PYTHONPATH; returns its exit status, or -1 where no Python or module is set up. */
int run_plotting_module(const char *module, const char *const *arguments);
/* Every estimator's descriptor as JSON (tracklab estimators --json PATH, '-': stdout);
 * tracklab figure leaves it in the run directory for the figures. */
void write_estimators_json(const char *path);

#endif
