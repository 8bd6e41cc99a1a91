/* The subcommands; each takes its own argv (argv[0] is the command's name). */
#ifndef TL_COMMANDS_H
#define TL_COMMANDS_H

int command_render(int argc, char **argv);
int command_figure(int argc, char **argv);
int command_devices(int argc, char **argv);
int command_bench(int argc, char **argv);

#endif
