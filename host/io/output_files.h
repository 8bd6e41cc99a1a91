/* Output files that appear whole or not at all, and never damage what is at their path.
 *
 * A command plans every output before any work (output_plan): bad paths, two outputs on the
 * same file, a format on another format's extension are usage errors, and nothing has been
 * written. Each output is then written to a temporary file beside its target (a name within
 * NAME_MAX, ".NAME.tracklab-PID.tmp") and outputs_commit puts them in place at the end:
 *  - a regular file or a new name: renamed over it, atomically;
 *  - a symbolic link: followed, and its target replaced (the link stays);
 *  - a device or a FIFO by name (/dev/full, a mkfifo): opened and written in place;
 *  - "-", or a path naming one of this process's open descriptors (/dev/stdout, /dev/fd/N,
 *    /proc/self/fd/N, whatever it is: a pipe, a terminal, a socket, a file under ">>"):
 *    written to that descriptor as it is open, never reopened, truncated or replaced.
 * Outputs are compared as files, not names (device and inode; a new file by its directory's
 * device and inode and its name): two outputs on one file, or an output on an input of the
 * run, are refused.
 * Until then an error exit or SIGINT, SIGTERM, SIGHUP or SIGPIPE removes the temporaries;
 * a killed run's temporaries are removed by the next run that writes beside them. */
#ifndef TL_IO_OUTPUT_FILES_H
#define TL_IO_OUTPUT_FILES_H

#include <stdio.h>

enum output_format {
    FORMAT_CSV,
    FORMAT_EXR,
    FORMAT_PNG,
    FORMAT_JSON,
    FORMAT_PARTIAL,
    FORMAT_PDF,
    FORMAT_MARKDOWN,
    FORMAT_COUNT
};

/* Registers an output of the given format for option ("--csv") at path; usage errors for
 * anything that could not be written or would collide with an output planned before. */
void output_plan(const char *option, const char *path, enum output_format format);

/* Registers an input file of the run (a CSV profile, a partial to resume or merge): no
 * output, planned before or after, may be the same file. A missing input is left to its
 * reader to report. */
void output_plan_input(const char *option, const char *path);

/* Plans --checkpoint path: a new file, or the file of --resume (resume may be NULL); a
 * directory, device, FIFO or descriptor, or another existing file, is a usage error. */
void output_plan_checkpoint(const char *path, const char *resume);

/* The temporary file to write the planned output at path to (owned here). */
const char *output_temp(const char *path);

/* Puts every planned output in place (see above); I/O errors are runtime errors. Returns
 * the paths written, "a.csv, b.exr", for the closing line. */
const char *outputs_commit(void);

/* Removes every temporary (also run at exit and on the signals above). */
void outputs_discard(void);

/* Writes a file atomically now (a checkpoint): the content goes to a temporary beside path,
 * is flushed to disk and renamed over path, so that path always holds a whole file, old or
 * new. write_content returns 0 on success. Returns 0, or -1 with errno set. */
int output_replace_now(const char *path, int (*write_content)(const char *temp, void *data),
                       void *data);

/* message with every planned output's temporary path replaced by the output's own, so that a
 * writer's error ("cannot write .x.exr.tracklab-PID.tmp: ...") names what the user asked
 * for. Returns a static buffer. */
const char *output_named(const char *message);

/* Closes a stream written with stdio and reports a runtime error naming path (the output's
 * own where path is its temporary) if anything failed on the way (a full disk shows up at
 * the latest here). */
void output_close_checked(FILE *file, const char *path);

#endif
