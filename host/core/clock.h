/* Wall-clock time for the time splits of -v and the benchmarks. */
#ifndef TL_CORE_CLOCK_H
#define TL_CORE_CLOCK_H

/* Seconds on the monotonic clock, from an arbitrary origin. */
double monotonic_seconds(void);

#endif
