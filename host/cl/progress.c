#define _POSIX_C_SOURCE 200809L
#include "progress.h"

#include <stdio.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

enum { LOG_INTERVAL_SECONDS = 5 };

void progress_start(struct progress *p, const char *label, int quiet)
{
    p->label = label;
    p->start = p->last_report = monotonic_seconds();
    p->on_terminal = isatty(STDERR_FILENO);
    p->quiet = quiet;
    p->shown = 0;
}

void progress_update(struct progress *p, double fraction, double samples_done)
{
    double now = monotonic_seconds();
    double interval = p->on_terminal ? 0.2 : LOG_INTERVAL_SECONDS;
    if (p->quiet || now - p->last_report < interval)
        return;
    p->last_report = now;
    double elapsed = now - p->start;
    double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    fprintf(stderr, "%s%s: %5.1f%%  %.3g samples/s  elapsed %.0f s  ETA %.0f s%s",
            p->on_terminal ? "\r" : "", p->label, 100.0 * fraction, samples_done / elapsed, elapsed,
            eta, p->on_terminal ? "\033[K" : "\n");
    fflush(stderr);
    p->shown = 1;
}

void report_resources(double start_seconds, const char *files)
{
    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    double cpu = (double)usage.ru_utime.tv_sec + 1e-6 * (double)usage.ru_utime.tv_usec +
                 (double)usage.ru_stime.tv_sec + 1e-6 * (double)usage.ru_stime.tv_usec;
    fprintf(stderr, "tracklab: real %.2f s, CPU %.2f s, peak RSS %.1f MB%s%s\n",
            monotonic_seconds() - start_seconds, cpu, (double)usage.ru_maxrss / 1024.0,
            files && *files ? "; wrote " : "", files && *files ? files : "");
}

void progress_finish(struct progress *p)
{
    if (p->shown && p->on_terminal)
        fputc('\n', stderr);
}
