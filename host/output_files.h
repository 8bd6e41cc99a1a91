/* Output files that appear whole or not at all.
 *
 * Each output is written to a temporary file beside its final path; output_files_commit
 * renames them all once everything was written. Until then an error exit or a SIGINT /
 * SIGTERM removes the temporaries, so a failed or interrupted run leaves no partial file. */
#ifndef TL_OUTPUT_FILES_H
#define TL_OUTPUT_FILES_H

/* Checks that path can be created (its directory exists and is writable, the path is not a
 * directory); on failure exits with a usage error naming option and path. */
void output_path_check(const char *option, const char *path);

/* Registers an output and returns the temporary path to write it to (owned here). */
const char *output_file_begin(const char *final_path);

/* Renames every registered temporary to its final path. */
void output_files_commit(void);

/* Removes every registered temporary (also run at exit and on SIGINT/SIGTERM). */
void output_files_discard(void);

#endif
