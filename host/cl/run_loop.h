/* Runs a setup's samples on one or more devices, round by round: each round runs the next
 * chunks of every configuration, split into groups that the devices take as they finish
 * (so faster devices take more), and adds them to the run's state in order. Launches adapt
 * their length to about TARGET_ROUND_SECONDS (GPU watchdogs, progress, checkpoints). */
#ifndef TL_CL_RUN_LOOP_H
#define TL_CL_RUN_LOOP_H

#include "cl/device_runner.h"
#include "core/run_state.h"

struct run_loop_options {
    int quiet;
    int verbose;       /* a line per round: its samples, seconds, and each device's share */
    const char *label; /* names the run in progress lines */
    int fixed_chunks;  /* chunks per round, or 0 to adapt */
    /* Called after every round; a nonzero return stops the loop (the state stays whole). */
    int (*after_round)(void *data, const struct run_state *state);
    void *data;
};

struct run_totals {
    double seconds; /* wall time of the rounds */
    uint64_t samples, lookups, nonfinite, truncated;
    uint64_t crossings; /* segment ends crossed by the samples' walks (DDA steps) */
    int rounds;
};

/* Returns 1 if it ran to the end, 0 if after_round stopped it. */
int run_loop(struct run_state *state, const struct run_setup *setup, struct device_runner *runners,
             int runner_count, const struct run_loop_options *options, struct run_totals *totals);

/* The same samples with the host's C reference (OpenMP), for the benchmark. */
void run_loop_host(struct run_state *state, const struct run_setup *setup,
                   const struct config_class classes[2], struct run_totals *totals);

void run_totals_of_state(const struct run_state *state, struct run_totals *totals);

#endif
