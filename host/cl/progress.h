/* Progress on stderr: one rewritten line on a terminal, a line every few seconds otherwise. */
#ifndef TL_PROGRESS_H
#define TL_PROGRESS_H

#include "core/clock.h"

struct progress {
    const char *label;
    double start, last_report;
    int on_terminal, quiet, shown;
};

void progress_start(struct progress *progress, const char *label, int quiet);

/* fraction in [0, 1]; rate is printed as "RATE samples/s". */
void progress_update(struct progress *progress, double fraction, double samples_done);

/* Ends the rewritten line, if any. */
void progress_finish(struct progress *progress);

/* The closing line users grep out of cluster logs: real time since start_seconds
 * (monotonic_seconds), CPU time and peak memory of the process, and the files written
 * ("a.csv, b.exr"; NULL or "" for none). */
void report_resources(double start_seconds, const char *files);

#endif
