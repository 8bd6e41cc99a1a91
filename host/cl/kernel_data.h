/* What the kernels read and write, built from a run's setup: configurations grouped by
 * precision in the kernel's layout, the profile's buffer, and chunk records turned back
 * into moments. Shared by the OpenCL runner and the host's C reference. */
#ifndef TL_CL_KERNEL_DATA_H
#define TL_CL_KERNEL_DATA_H

#include "core/moments.h"
#include "core/run.h"

#include <stddef.h>

/* The configurations of one precision: their setup indices and kernel records. */
struct config_class {
    int use_double;
    int count;
    int *members;  /* indices into setup->configs */
    void *records; /* tl_config_f32 or tl_config_f64, count of them */
    size_t record_size;
    void *profile; /* the members' profiles in this precision (tl_profile.h's layout) */
    int profile_values;
    int knot_count; /* the most knots of any of them */
};

/* Both classes of a setup (either may be empty). */
void config_classes_build(struct config_class classes[2], const struct run_setup *setup);
void config_classes_free(struct config_class classes[2]);

/* The shift of member m as the kernel holds it (rounded to its precision). */
double config_class_shift(const struct config_class *c, int m);

/* Chunk records (tl_chunk_f64 or tl_chunk_ff; per member of [first, first + count),
 * chunk_count chunks of `pieces` records each) into one moments record per chunk (member-
 * major), each chunk's pieces merged in order. Returns how many records say that a loop
 * of their work-item was cut short (tl_chunk.complete 0). */
int chunks_to_moments(const struct config_class *c, const struct run_setup *setup, int first,
                      int count, int chunk_count, int pieces, int float_float, const void *chunks,
                      struct moments *out);

/* The most pieces any member's chunks take under a loop budget (tl_piece_samples). */
int config_class_pieces(const struct config_class *c, tl_u64 loop_budget);

/* The tl_launch of a run: everything but the chunk range and the count. */
tl_launch launch_template(const struct run_setup *setup);

#endif
