/* Exact per-configuration statistics and the one merge tree they are built by.
 *
 * The device returns sums per chunk of TL_CHUNK_SAMPLES samples. Each chunk becomes a
 * `moments` record (count, mean and central sums M2..M4 in double), and chunks are merged
 * with the pairwise formulas of Chan, Golub, LeVeque and Pebay in one fixed tree: aligned
 * dyadic blocks (block (L, i) holds chunks [i 2^L, (i + 1) 2^L)), merged as soon as both
 * halves are there, and the remaining blocks folded left to right. Any split of a run into
 * chunk-aligned sample ranges, rendered apart and merged, builds the same blocks and so the
 * same bytes as the run done in one piece. */
#ifndef TL_CORE_MOMENTS_H
#define TL_CORE_MOMENTS_H

#include "../kernels/tl_common.h"

#include <stdint.h>

/* One record of the partial-result format (64 bytes, little-endian on disk; 80 with the
 * crossings, for runs whose rays have majorant segments). */
struct moments {
    uint64_t count;     /* samples in the statistics: finite weights */
    uint64_t lookups;   /* extinction evaluations of all samples, counted or not */
    uint64_t nonfinite; /* samples whose weight was NaN or infinite */
    uint64_t truncated; /* samples stopped at the point cap */
    double mean;        /* of the estimator's values Y (scaled, not weights) */
    double m2, m3, m4;  /* sums of (Y - mean)^k; inf or NaN where they exceed the double range */
    uint64_t crossings; /* segment ends crossed by all samples' walks (DDA steps) */
    uint64_t crossings_squared; /* the sum of each sample's crossings squared */
};

/* left = left merged with right (right's samples come after left's). */
void moments_merge(struct moments *left, const struct moments *right);

/* A chunk's record from its counts and its sums of d^k, d = weight - shift (the shift the
 * kernel used, in weight units), and the factor Y = scale * weight. */
void moments_from_sums(struct moments *out, const tl_chunk_counts *counts, const double sums[4],
                       double shift, double scale);

/* The sample variance m2 / (count - 1), NaN below two samples. */
double moments_variance(const struct moments *m);

/* Two runs of the same random numbers (the kernel and the host's C build): how far apart
 * their means are, over what they may differ by, so that <= 1 is agreement. Each sample's
 * value is within sample_rounding (relative to the values' root mean square) of the exact
 * one on either side, and `flips` samples may have taken another path (a rounding moved a
 * step across a segment's end, or a uniform across a decision's threshold): such a sample's
 * value may differ by anything one sample of each side can be, at most |mean| + sqrt(m2).
 * NaN where either side has no samples. */
double moments_paired_ratio(const struct moments *a, const struct moments *b,
                            double sample_rounding, double flips);

#define MAX_BLOCKS 130 /* 2 per level of a 64-bit chunk index, and a spare */

/* Which aligned blocks a set of statistics holds, in sample order, and the run's last,
 * partial chunk if it has one (merged after every block). */
struct block_shape {
    int count;
    int level[MAX_BLOCKS];
    uint64_t index[MAX_BLOCKS];
    int has_tail;
    uint64_t tail_chunk;
};

/* How many merges pushing block (level, index) onto shape makes: it merges with the top
 * block while the two are the halves of one block. */
int block_shape_merges(const struct block_shape *shape, int level, uint64_t index);

/* Pushes block (level, index) onto the shape: the merges above, then the shape changes. */
void block_shape_push(struct block_shape *shape, int level, uint64_t index);

/* The same push on one configuration's records: stats[shape->count] = block, then the
 * merges. Call before block_shape_push, with the shape as it was. */
void block_stats_push(struct moments *stats, const struct block_shape *shape, int level,
                      uint64_t index, const struct moments *block);

/* The fold: blocks left to right, then the tail. */
void block_stats_fold(const struct moments *stats, const struct block_shape *shape,
                      const struct moments *tail, struct moments *out);

/* The blocks a run over chunks [0, chunks) ends with at most: bounds a stats array. */
int block_capacity(uint64_t first_chunk, uint64_t chunk_end);

#endif
