/* The tentative collisions of a Poisson process of rate mubar on [0, 1), lane by lane: by
 * exponential steps (TL_SAMPLING_TRACKING, the paper's algorithm) or as a Poisson count of
 * independent uniform points (TL_SAMPLING_POISSON: no step depends on the one before). The
 * two are the same process, so an estimator that is a product over its collisions has the
 * same distribution either way. */
#ifndef TL_PROCESS_H
#define TL_PROCESS_H

#include "tl_profile.h"

/* With majorant segments (tl_profile.h) the rate is piecewise constant: a point is where
 * the majorant's optical depth from 0 reaches that of a unit-rate process, found by walking
 * the segments as pbrt-v4's SampleT_maj walks its DDA, one uniform per point, so that the
 * draws of a sample do not depend on how many segments its flights cross.
 *
 * Estimators see such a ray as the homogeneous problem it maps to (tl_segment_view): the
 * coordinate y = (majorant depth to x) / Lambda, Lambda the majorant's whole depth, turns the
 * collisions into a process of constant rate Lambda on [0, 1], and int (mu - mu_c,i) dx into
 * int mu' dy with mu' = Lambda (mu - mu_c,i) / mubar_i. Every estimator then runs on segments
 * unchanged, with mubar Lambda and control 0 (the host scales by exp(-sum_i mu_c,i |i|)); an
 * estimator's own points are taken as values of y and placed on the ray by the same walk.
 * An estimator whose own points walk the support (TL_WALK_SUPPORT) sees the same map with
 * rate 1 on every segment of positive majorant and 0 on the others. */
typedef struct {
    tl_u32 sampling;    /* TL_SAMPLING_TRACKING or TL_SAMPLING_POISSON */
    tl_vuint remaining; /* Poisson: points still to come */
    tl_vreal x;         /* tracking: the last collision */
    tl_real step_scale; /* 1 / mubar */
    const tl_profile *profile;
    tl_u32 walk;         /* TL_WALK_MAJORANT, or TL_WALK_SUPPORT for own points */
    tl_vuint segment;    /* with segments: the last point's */
    tl_vreal depth;      /* with segments: the walk's depth from 0 to it (the majorant's) */
    tl_real total_depth; /* with segments: the walk's depth over [0, 1] */
    tl_vuint crossings;  /* with segments: the ends the sample's walk crossed (the driver
                            counts them into the chunk and clears them per sample) */
} tl_process;

/* Segment s's rate in the walk: its majorant, or 1 on the support. */
TL_FUNC tl_real tl_segment_rate(const tl_process *p, tl_u32 s)
{
    tl_real rate = p->profile->segment_rate[s];
    return p->walk == TL_WALK_SUPPORT ? (rate > (tl_real)0 ? (tl_real)1 : (tl_real)0) : rate;
}

/* Poisson(mean / pieces) by inversion of one 32-bit word w: the least k with w <= t_k, where
 * the host tabulated t_k = 2^32 (1 - P(K > k)) - 1 in double (host/core/poisson.c). Integer
 * comparisons only, so every device and the host draw the same counts. */
TL_FUNC tl_u32 tl_poisson_invert(TL_GLOBAL const tl_u32 *thresholds, tl_u32 word)
{
    tl_u32 lo = 0, hi = thresholds[0]; /* entry 0 holds the table's length */
    TL_GLOBAL const tl_u32 *t = thresholds + 1;
    while (lo < hi) { /* the last entry is 2^32 - 1, so some k always qualifies */
        tl_u32 mid = lo + (hi - lo) / 2;
        if (word <= t[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* The count of each lane in `lanes`, a sum over the configuration's pieces; piece p reads
 * word p % 4 of block p / 4 of the count stream. */
TL_FUNC tl_vuint tl_poisson_count(const TL_GLOBAL tl_config *config,
                                  TL_GLOBAL const tl_u32 *thresholds, tl_vmask lanes,
                                  tl_vuint sample_low, tl_u32 sample_high, tl_u32 seed,
                                  tl_u32 stream)
{
    TL_GLOBAL const tl_u32 *table = thresholds + config->poisson_first;
    tl_u32 total[TL_LANES], wanted[TL_LANES];
    for (int i = 0; i < TL_LANES; i++)
        total[i] = 0u;
    TL_VSTORE(TL_ONES(TL_IMASK(lanes)), wanted);
    tl_vuint words[4];
    for (tl_u32 piece = 0; piece < config->poisson_pieces; piece++) {
        if (piece % 4u == 0u) {
            words[0] = config->index;
            words[1] = sample_low;
            words[2] = sample_high;
            words[3] = piece / 4u;
            tl_philox_lanes(words, seed, stream | TL_PURPOSE_COUNT);
        }
        tl_u32 word[TL_LANES];
        TL_VSTORE(words[piece % 4u], word);
        for (int i = 0; i < TL_LANES; i++)
            if (wanted[i])
                total[i] += tl_poisson_invert(table, word[i]);
    }
    return TL_VLOAD(total);
}

/* The kernel passes its compile-time sampling, so the branches on it fold away there. */
TL_FUNC void tl_process_init(tl_process *p, tl_u32 sampling, tl_real step_scale,
                             const tl_profile *profile, tl_u32 walk)
{
    p->sampling = sampling;
    p->step_scale = step_scale;
    p->remaining = 0u;
    p->x = (tl_real)0;
    p->profile = profile;
    p->walk = walk;
    p->segment = 0u;
    p->depth = (tl_real)0;
    p->total_depth = (tl_real)0;
    p->crossings = 0u;
    for (tl_u32 i = 0; i < profile->segment_count; i++)
        p->total_depth +=
            tl_segment_rate(p, i) * (profile->segment_z[i + 1u] - profile->segment_z[i]);
}

/* A test counts the iterations of the segment walk through these, its crossings and its
 * placements (tests/test_segment_steps.c); the kernels leave them empty. */
#ifndef TL_SEGMENT_CROSSING
#define TL_SEGMENT_CROSSING()
#endif
#ifndef TL_SEGMENT_PLACEMENT
#define TL_SEGMENT_PLACEMENT()
#endif

/* From point x in segment s, the point a depth of the walk (the majorant's, or the
 * support's) of `depth` further, and its segment; past the last segment, 2 (outside) and
 * segment_count. Segments of rate 0 are crossed at no depth. Each iteration either places the point
 * or crosses a segment: the walk's time per sample, which the host predicts, the two kinds
 * apart (core/segments.h). Each crossing adds 1 to *s, so the callers count the crossings
 * as the segments *s moved on (not in this loop, where a counter would slow every step). */
TL_FUNC tl_real tl_segment_advance(const tl_process *walk, tl_real x, tl_u32 *s, tl_real depth)
{
    const tl_profile *p = walk->profile;
    while (*s < p->segment_count) {
        tl_real end = p->segment_z[*s + 1u], rate = tl_segment_rate(walk, *s);
        tl_real room = (end - x) * rate;
        if (depth < room) {
            TL_SEGMENT_PLACEMENT();
            return TL_FMIN(x + depth / rate, end);
        }
        TL_SEGMENT_CROSSING();
        depth -= room;
        x = end;
        *s += 1u;
    }
    return (tl_real)2;
}

/* The next point of every lane in `live`, with segments: tracking steps on from the last
 * point, Poisson points fall uniformly in the majorant's optical depth. The other lanes
 * keep their point and walk nothing: their sample has ended (a delta walk absorbed, a
 * Poisson count used up) and the rest of the block's draws are not theirs to walk. */
/* The walk's state lane by lane, for the walks' scalar loops: each lane's point, depth and
 * segment, and whether it walks (its sample goes on). */
typedef struct {
    tl_real at[TL_LANES], depth[TL_LANES];
    tl_u32 segment[TL_LANES], walks[TL_LANES];
} tl_lane_walk;

TL_FUNC void tl_lane_walk_load(const tl_process *p, tl_vmask live, tl_lane_walk *w)
{
    TL_VSTORE(p->x, w->at);
    TL_VSTORE(p->depth, w->depth);
    TL_VSTORE(p->segment, w->segment);
    TL_VSTORE(TL_ONES(TL_IMASK(live)), w->walks);
}

TL_FUNC tl_vreal tl_segment_points(tl_process *p, tl_vmask live, tl_vreal u)
{
    tl_lane_walk w;
    tl_real draw[TL_LANES];
    tl_lane_walk_load(p, live, &w);
    TL_VSTORE(u, draw);
    for (int i = 0; i < TL_LANES; i++) {
        if (!w.walks[i])
            continue;
        if (p->sampling == TL_SAMPLING_POISSON) {
            w.segment[i] = 0u;
            w.depth[i] = draw[i] * p->total_depth;
            w.at[i] = tl_segment_advance(p, (tl_real)0, &w.segment[i], w.depth[i]);
        } else {
            tl_real step = -TL_LOG(draw[i]);
            w.depth[i] += step;
            w.at[i] = tl_segment_advance(p, w.at[i], &w.segment[i], step);
        }
    }
    /* A Poisson point walks from segment 0, a flight from the last point's segment. */
    tl_vuint from = p->sampling == TL_SAMPLING_POISSON ? 0u : p->segment;
    p->segment = TL_VLOAD(w.segment);
    p->depth = TL_VLOAD(w.depth);
    p->crossings += TL_IMASK(live) ? p->segment - from : 0u;
    return TL_VLOAD(w.at);
}

/* The end of the last segment with a majorant, and that segment in *s: where an own point
 * at y = 1 lies (the walk crosses a segment whose depth it reaches, and so runs past the
 * ray's end there, as it may by rounding just below). */
TL_FUNC tl_real tl_segment_last_point(const tl_profile *p, tl_u32 *s)
{
    *s = p->segment_count - 1u;
    while (*s > 0u && !(p->segment_rate[*s] > (tl_real)0))
        *s -= 1u;
    return p->segment_z[*s + 1u];
}

/* An estimator's own points y (fractions of the walk's depth) placed on the ray, lane
 * by lane for the lanes in `live`: the walk goes on from the lane's last point where y lies
 * beyond it (a comb's points come in order) and starts from 0 otherwise. */
TL_FUNC tl_vreal tl_segment_place(tl_process *p, tl_vmask live, tl_vreal y)
{
    tl_lane_walk w;
    tl_real target[TL_LANES];
    tl_u32 crossed[TL_LANES];
    tl_lane_walk_load(p, live, &w);
    TL_VSTORE(y * p->total_depth, target);
    for (int i = 0; i < TL_LANES; i++) {
        crossed[i] = 0u;
        if (!w.walks[i])
            continue;
        if (!(target[i] >= w.depth[i])) {
            w.at[i] = w.depth[i] = (tl_real)0;
            w.segment[i] = 0u;
        }
        tl_u32 from = w.segment[i];
        w.at[i] = tl_segment_advance(p, w.at[i], &w.segment[i], target[i] - w.depth[i]);
        crossed[i] = w.segment[i] - from;
        if (w.segment[i] >= p->profile->segment_count)
            w.at[i] = tl_segment_last_point(p->profile, &w.segment[i]);
        w.depth[i] = target[i];
    }
    p->x = TL_VLOAD(w.at);
    p->segment = TL_VLOAD(w.segment);
    p->depth = TL_VLOAD(w.depth);
    p->crossings += TL_VLOAD(crossed);
    return p->x;
}

/* The lanes' last points as the estimator sees them with segments (the homogeneous problem
 * above): y = depth / Lambda in *x and mu' = Lambda (mu - mu_c,i) / mubar_i in *mu, i the
 * point's segment. Lanes past the last segment get mu' = 0. */
TL_FUNC void tl_segment_view(const tl_process *p, tl_vreal *x, tl_vreal *mu)
{
    tl_real value[TL_LANES];
    tl_u32 segment[TL_LANES];
    TL_VSTORE(*mu, value);
    TL_VSTORE(p->segment, segment);
    for (int i = 0; i < TL_LANES; i++) {
        tl_u32 s = segment[i];
        value[i] = s < p->profile->segment_count ? (value[i] - p->profile->segment_control[s]) /
                                                       tl_segment_rate(p, s) * p->total_depth
                                                 : (tl_real)0;
    }
    *mu = TL_VLOAD(value);
    *x = p->depth / p->total_depth;
}

/* Puts the walk of the lanes in `lanes` back to the start of the ray (a fresh sample). */
TL_FUNC void tl_segment_restart(tl_process *p, tl_vmask lanes)
{
    p->x = lanes ? (tl_real)0 : p->x;
    p->depth = lanes ? (tl_real)0 : p->depth;
    p->segment = TL_IMASK(lanes) ? 0u : p->segment;
}

/* Starts a fresh sample on the lanes in `lanes`. */
TL_FUNC void tl_process_start(tl_process *p, tl_vmask lanes, const TL_GLOBAL tl_config *config,
                              TL_GLOBAL const tl_u32 *thresholds, tl_vuint sample_low,
                              tl_u32 sample_high, tl_u32 seed, tl_u32 stream)
{
    if (p->sampling == TL_SAMPLING_POISSON) {
        tl_vuint fresh =
            tl_poisson_count(config, thresholds, lanes, sample_low, sample_high, seed, stream);
        p->remaining = TL_IMASK(lanes) ? fresh : p->remaining;
    } else {
        tl_segment_restart(p, lanes);
    }
}

/* The next collision from the uniform u on the lanes in `live` (those whose sample goes
 * on): its position in *x, and the lanes where it lies inside the segment (the others'
 * samples have no more collisions). A NaN position never counts as inside, so no loop can
 * run on NaN. */
TL_FUNC tl_vmask tl_process_next(tl_process *p, tl_vmask live, tl_vreal u, tl_vreal *x)
{
    if (p->profile->segment_count) {
        tl_vimask more = TL_MASK(p->remaining > 0u);
        p->remaining -= TL_ONES(more);
        /* A Poisson lane with no point left walks nothing either. */
        tl_vmask walking = p->sampling == TL_SAMPLING_POISSON ? live & TL_RMASK(more) : live;
        tl_vreal next = tl_segment_points(p, walking, u);
        p->x = p->sampling == TL_SAMPLING_POISSON ? p->x : next;
        *x = next;
        return p->sampling == TL_SAMPLING_POISSON ? TL_RMASK(more) : TL_MASK(next < (tl_real)1);
    }
    if (p->sampling == TL_SAMPLING_POISSON) {
        tl_vimask inside = TL_MASK(p->remaining > 0u);
        p->remaining -= TL_ONES(inside);
        *x = u;
        return TL_RMASK(inside);
    }
    p->x -= TL_LOG(u) * p->step_scale;
    *x = p->x;
    return TL_MASK(p->x < (tl_real)1);
}

#endif
