/* A chunk's sums, lane by lane: counts, and the sums of d^k, k = 1..4, d = weight - shift.
 * The host turns them into central moments and merges chunks in double (host/core).
 *
 * With TL_ACCUMULATE_DOUBLE the sums are doubles. With TL_ACCUMULATE_FLOAT_FLOAT (devices
 * without fp64) every sum is an unevaluated pair hi + lo of floats: d is formed exactly by
 * two-sum, its powers by two-product (fma), and each addition by two-sum, so a chunk's sum
 * of n terms carries a relative error of about n * 2^-46 of sum |d^k| (README, "Devices")
 * instead of the n * 2^-24 of plain float, whatever the shift. */
#ifndef TL_ACCUMULATE_H
#define TL_ACCUMULATE_H

#include "tl_lanes.h"

#if TL_ACCUMULATE == TL_ACCUMULATE_DOUBLE
typedef tl_chunk_f64 tl_chunk;
#if TL_LANES == 1
typedef double tl_vacc;
#define TL_TO_ACC(v) ((double)(v))
#define TL_ACC_MASK(mask) (mask)
#else
typedef TL_CAT(double, TL_LANES) tl_vacc;
#define TL_TO_ACC(v) TL_CAT(convert_double, TL_LANES)(v)
#define TL_ACC_MASK(mask) TL_CAT(convert_long, TL_LANES)(mask)
#endif
typedef struct {
    tl_vacc sum[4];
} tl_lane_sums;
#else
#if TL_DOUBLE
#error "double per-sample arithmetic needs double accumulation"
#endif
typedef tl_chunk_ff tl_chunk;
typedef struct {
    tl_vreal hi[4], lo[4];
} tl_lane_sums;
#endif

#if TL_LANES == 1
typedef tl_u64 tl_vulong;
#define TL_TO_ULONG(v) ((tl_u64)(v))
#else
typedef TL_CAT(ulong, TL_LANES) tl_vulong;
#define TL_TO_ULONG(v) TL_CAT(convert_ulong, TL_LANES)(v)
#endif

typedef struct {
    tl_lane_sums sums;
    tl_vuint count, nonfinite, truncated;
    tl_vulong lookups, crossings, crossings_squared;
} tl_lane_totals;

#if TL_ACCUMULATE == TL_ACCUMULATE_FLOAT_FLOAT
/* Error-free transformations: s + e == a + b and p + e == a * b exactly. */
TL_FUNC void tl_two_sum(tl_vreal a, tl_vreal b, tl_vreal *s, tl_vreal *e)
{
    *s = a + b;
    tl_vreal bb = *s - a;
    *e = (a - (*s - bb)) + (b - bb);
}

TL_FUNC void tl_two_product(tl_vreal a, tl_vreal b, tl_vreal *p, tl_vreal *e)
{
    *p = a * b;
    *e = fma(a, b, -*p);
}

/* (hi, lo) += (x_hi, x_lo), renormalised so that |lo| <= ulp(hi) / 2. */
TL_FUNC void tl_ff_add(tl_vreal *hi, tl_vreal *lo, tl_vreal x_hi, tl_vreal x_lo)
{
    tl_vreal s, e;
    tl_two_sum(*hi, x_hi, &s, &e);
    e += *lo + x_lo;
    *hi = s + e;
    *lo = e - (*hi - s);
}

/* (a_hi, a_lo) * (b_hi, b_lo), to about 2^-46 relative. */
TL_FUNC void tl_ff_multiply(tl_vreal a_hi, tl_vreal a_lo, tl_vreal b_hi, tl_vreal b_lo,
                            tl_vreal *hi, tl_vreal *lo)
{
    tl_vreal p, e;
    tl_two_product(a_hi, b_hi, &p, &e);
    e += a_hi * b_lo + a_lo * b_hi;
    *hi = p + e;
    *lo = e - (*hi - p);
}
#endif

TL_FUNC void tl_lane_totals_clear(tl_lane_totals *t)
{
    for (int k = 0; k < 4; k++) {
#if TL_ACCUMULATE == TL_ACCUMULATE_DOUBLE
        t->sums.sum[k] = 0.0;
#else
        t->sums.hi[k] = 0.0f;
        t->sums.lo[k] = 0.0f;
#endif
    }
    t->count = t->nonfinite = t->truncated = 0u;
    t->lookups = t->crossings = t->crossings_squared = 0u;
}

/* Adds the samples that ended on the lanes of `ended`: their weights, the points they
 * looked up, and whether they ran into the point cap. */
TL_FUNC void tl_lane_totals_add(tl_lane_totals *t, tl_vmask ended, tl_vreal weight, tl_real shift,
                                tl_vuint lookups, tl_vmask capped)
{
    tl_vmask finite = TL_MASK(isfinite(weight)) & ~capped;
    tl_vmask taken = ended & finite;
    t->count += TL_ONES(TL_IMASK(taken));
    t->nonfinite += TL_ONES(TL_IMASK(ended & ~finite & ~capped));
    t->truncated += TL_ONES(TL_IMASK(ended & capped));
    t->lookups += TL_TO_ULONG(TL_IMASK(ended) ? lookups : 0u);
#if TL_ACCUMULATE == TL_ACCUMULATE_DOUBLE
    tl_vacc d = TL_ACC_MASK(taken) ? TL_TO_ACC(weight) - (double)shift : 0.0;
    tl_vacc d2 = d * d;
    t->sums.sum[0] += d;
    t->sums.sum[1] += d2;
    t->sums.sum[2] += d2 * d;
    t->sums.sum[3] += d2 * d2;
#else
    tl_vreal d_hi, d_lo, p_hi[4], p_lo[4];
    tl_two_sum(taken ? weight : shift, -shift, &d_hi, &d_lo);
    p_hi[0] = d_hi;
    p_lo[0] = d_lo;
    tl_ff_multiply(d_hi, d_lo, d_hi, d_lo, &p_hi[1], &p_lo[1]);
    tl_ff_multiply(p_hi[1], p_lo[1], d_hi, d_lo, &p_hi[2], &p_lo[2]);
    tl_ff_multiply(p_hi[1], p_lo[1], p_hi[1], p_lo[1], &p_hi[3], &p_lo[3]);
    for (int k = 0; k < 4; k++)
        tl_ff_add(&t->sums.hi[k], &t->sums.lo[k], p_hi[k], p_lo[k]);
#endif
}

/* Adds the segment ends crossed by the samples that ended on the lanes of `ended` (their
 * walks through majorant segments; nothing to add on a ray without segments). */
TL_FUNC void tl_lane_totals_add_crossings(tl_lane_totals *t, tl_vmask ended, tl_vuint crossings)
{
    tl_vulong c = TL_TO_ULONG(TL_IMASK(ended) ? crossings : 0u);
    t->crossings += c;
    t->crossings_squared += c * c;
}

/* Reduces the lanes in a fixed order into one chunk record. */
TL_FUNC void tl_lane_totals_write(const tl_lane_totals *t, TL_GLOBAL tl_chunk *out)
{
    tl_u32 count[TL_LANES], nonfinite[TL_LANES], truncated[TL_LANES];
    tl_u64 lookups[TL_LANES], crossings[TL_LANES], crossings_squared[TL_LANES];
    TL_VSTORE(t->count, count);
    TL_VSTORE(t->nonfinite, nonfinite);
    TL_VSTORE(t->truncated, truncated);
    TL_VSTORE(t->lookups, lookups);
    TL_VSTORE(t->crossings, crossings);
    TL_VSTORE(t->crossings_squared, crossings_squared);
    tl_chunk chunk;
    tl_chunk_counts *n = &chunk.counts;
    n->count = n->nonfinite = n->truncated = 0u;
    n->complete = 1u;
    n->lookups = n->crossings = n->crossings_squared = 0u;
    for (int i = 0; i < TL_LANES; i++) {
        n->count += count[i];
        n->nonfinite += nonfinite[i];
        n->truncated += truncated[i];
        n->lookups += lookups[i];
        n->crossings += crossings[i];
        n->crossings_squared += crossings_squared[i];
    }
    for (int k = 0; k < 4; k++) {
#if TL_ACCUMULATE == TL_ACCUMULATE_DOUBLE
        double lanes[TL_LANES];
        TL_VSTORE(t->sums.sum[k], lanes);
        double total = 0.0;
        for (int i = 0; i < TL_LANES; i++)
            total += lanes[i];
        chunk.sum[k] = total;
#else
        float hi[TL_LANES], lo[TL_LANES];
        TL_VSTORE(t->sums.hi[k], hi);
        TL_VSTORE(t->sums.lo[k], lo);
        float total_hi = 0.0f, total_lo = 0.0f;
        for (int i = 0; i < TL_LANES; i++) {
            float s, e, bb;
            s = total_hi + hi[i]; /* two-sum, scalar */
            bb = s - total_hi;
            e = (total_hi - (s - bb)) + (hi[i] - bb) + total_lo + lo[i];
            total_hi = s + e;
            total_lo = e - (total_hi - s);
        }
        chunk.hi[k] = total_hi;
        chunk.lo[k] = total_lo;
#endif
    }
    *out = chunk;
}

#endif
