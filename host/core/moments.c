#include "core/moments.h"

#include "core/fail.h"

#include <math.h>
#include <string.h>

void moments_merge(struct moments *a, const struct moments *b)
{
    a->lookups += b->lookups;
    a->crossings += b->crossings;
    a->crossings_squared += b->crossings_squared;
    a->nonfinite += b->nonfinite;
    a->truncated += b->truncated;
    if (b->count == 0)
        return;
    if (a->count == 0) {
        a->count = b->count;
        a->mean = b->mean;
        a->m2 = b->m2;
        a->m3 = b->m3;
        a->m4 = b->m4;
        return;
    }
    /* Pebay 2008, eq. 3.1 and following. */
    double na = (double)a->count, nb = (double)b->count, n = na + nb;
    double delta = b->mean - a->mean, d_n = delta / n;
    double d2 = delta * d_n * na * nb; /* delta^2 na nb / n */
    double m4 = a->m4 + b->m4 + d2 * d_n * d_n * (na * na - na * nb + nb * nb) +
                6.0 * d_n * d_n * (na * na * b->m2 + nb * nb * a->m2) +
                4.0 * d_n * (na * b->m3 - nb * a->m3);
    double m3 = a->m3 + b->m3 + d2 * d_n * (na - nb) + 3.0 * d_n * (na * b->m2 - nb * a->m2);
    a->m2 = a->m2 + b->m2 + d2;
    a->m3 = m3;
    a->m4 = m4;
    a->mean += d_n * nb;
    a->count += b->count;
}

void moments_from_sums(struct moments *out, const tl_chunk_counts *counts, const double sums[4],
                       double shift, double scale)
{
    memset(out, 0, sizeof *out);
    out->count = counts->count;
    out->nonfinite = counts->nonfinite;
    out->truncated = counts->truncated;
    out->lookups = counts->lookups;
    out->crossings = counts->crossings;
    out->crossings_squared = counts->crossings_squared;
    if (counts->count == 0)
        return;
    double n = counts->count, m = sums[0] / n, m2 = m * m;
    double c2 = sums[1] - sums[0] * m;
    double c3 = sums[2] - 3.0 * m * sums[1] + 2.0 * n * m2 * m;
    double c4 = sums[3] - 4.0 * m * sums[2] + 6.0 * m2 * sums[1] - 3.0 * n * m2 * m2;
    double s2 = scale * scale;
    out->mean = scale * (shift + m);
    out->m2 = s2 * fmax(c2, 0.0);
    out->m3 = s2 * scale * c3;
    out->m4 = s2 * s2 * fmax(c4, 0.0);
}

double moments_variance(const struct moments *m)
{
    return m->count > 1 ? m->m2 / (double)(m->count - 1) : NAN;
}

double moments_paired_ratio(const struct moments *a, const struct moments *b,
                            double sample_rounding, double flips)
{
    if (a->count == 0 || b->count == 0)
        return NAN;
    double rms_a = sqrt(a->mean * a->mean + a->m2 / (double)a->count);
    double rms_b = sqrt(b->mean * b->mean + b->m2 / (double)b->count);
    double allowed = 2.0 * sample_rounding * fmax(rms_a, rms_b);
    if (flips > 0.0) {
        double largest_a = fabs(a->mean) + sqrt(a->m2), largest_b = fabs(b->mean) + sqrt(b->m2);
        double samples = (double)(a->count < b->count ? a->count : b->count);
        allowed += flips * (largest_a + largest_b) / samples;
    }
    double difference = fabs(a->mean - b->mean);
    return allowed > 0.0 ? difference / allowed : difference == 0.0 ? 0.0 : INFINITY;
}

int block_shape_merges(const struct block_shape *s, int level, uint64_t index)
{
    int merges = 0, top = s->count - 1;
    while (top >= 0 && s->level[top] == level && s->index[top] % 2 == 0 &&
           s->index[top] + 1 == index) {
        merges++;
        top--;
        level++;
        index /= 2;
    }
    return merges;
}

void block_shape_push(struct block_shape *s, int level, uint64_t index)
{
    int merges = block_shape_merges(s, level, index);
    s->count -= merges;
    if (s->count >= MAX_BLOCKS)
        tl_runtime_error("internal error: more than %d blocks of statistics", MAX_BLOCKS);
    s->level[s->count] = level + merges;
    s->index[s->count] = index >> merges;
    s->count++;
}

void block_stats_push(struct moments *stats, const struct block_shape *s, int level, uint64_t index,
                      const struct moments *block)
{
    int top = s->count;
    stats[top] = *block;
    for (int merges = block_shape_merges(s, level, index); merges > 0; merges--, top--)
        moments_merge(&stats[top - 1], &stats[top]);
}

void block_stats_fold(const struct moments *stats, const struct block_shape *s,
                      const struct moments *tail, struct moments *out)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < s->count; i++)
        moments_merge(out, &stats[i]);
    if (s->has_tail)
        moments_merge(out, tail);
}

int block_capacity(uint64_t first_chunk, uint64_t chunk_end)
{
    uint64_t span = chunk_end > first_chunk ? chunk_end - first_chunk : 1;
    int bits = 0;
    while (span >> bits)
        bits++;
    return 2 * bits + 2;
}
