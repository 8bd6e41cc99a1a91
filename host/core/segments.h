/* A profile's majorant segments (core/profile.h) on the host: the integrals the closed forms
 * of the estimators that track them need, segment by segment, and what the kernel's walk
 * through them costs. */
#ifndef TL_CORE_SEGMENTS_H
#define TL_CORE_SEGMENTS_H

#include "core/profile.h"

/* What profile.segment_stats holds of each segment, from the profile's quadrature grid and
 * knots: they depend on mu alone, not on the segments' rates or controls. C2 to C4 are
 * int (mu - mean)^j over the segment; SURVIVAL is int exp(-int_0^z mu) dz over it and END_T
 * exp(-int_0^z mu) at its end; LO and HI the least and largest mu over it (at its knots,
 * since mu is linear between them). */
enum {
    SEGMENT_MEAN,
    SEGMENT_C2,
    SEGMENT_C3,
    SEGMENT_C4,
    SEGMENT_SURVIVAL,
    SEGMENT_END_T,
    SEGMENT_LO,
    SEGMENT_HI,
    SEGMENT_STATS
};

/* Measures segment_stats (profile_set_segments and profile_set_scale call it). */
void segments_measure(struct profile *p);

/* int over segment i of (mu - centre)^power, power 0 to 4. */
double segment_moment(const struct profile *p, int i, double centre, int power);

/* The least and largest mu over segment i. */
void segment_mu_range(const struct profile *p, int i, double *lo, double *hi);

/* The majorant's optical depth sum_i rate_i (z_i+1 - z_i), and the control's. */
double segment_rate_depth(const struct profile *p);
double segment_control_depth(const struct profile *p);

/* The expected tentative collisions of a walk at the segments' rates that stops at the
 * first real collision: int rate(z) exp(-int_0^z mu) dz (the majorants bound mu). */
double segment_walk_cost(const struct profile *p);

/* The segment holding z, walking on from segment s (for points in order; no quadrature
 * panel straddles a boundary, since boundaries are knots). */
int segment_at(const struct profile *p, double z, int s);

/* Whether every segment's majorant bounds mu in it. */
int segments_bound(const struct profile *p);

/* The expected iterations per sample of the kernel's walk through the segments
 * (tl_segment_advance in kernels/tl_process.h), by what each does: a crossing takes the walk
 * over a segment's end to the next, a placement puts a point in its segment and ends the
 * call. The two cost different time (a placement computes the point and its segment's
 * rate; the cost model prices them apart, core/optimise.h). */
struct segment_steps {
    double crossings, placements;
    double crossings_variance; /* of a sample's crossings; NaN where not derived */
};

/* crossings + placements: every iteration. */
double segment_steps_total(struct segment_steps s);

/* A walk at the segments' rates absorbed at rate absorption(mu - mu_c,i, mubar_i), with
 * kinks at most where (mu - mu_c,i) / mubar_i crosses 0 and 1 (weighted delta tracking): its
 * expected lookups int rate(z) exp(-int_0^z absorption) dz, and in *reached the segment
 * ends it reaches, their expected count sum_i exp(-int_0^{z_i+1} absorption) and its
 * variance (segment_stopping_crossings). */
double segment_absorbed_walk(const struct profile *p, double (*absorption)(double, double),
                             struct segment_steps *reached);

/* The crossings of a walk that stops (is absorbed): it crosses end k (from 0) of its m
 * segments with probability reach[k], falling in k, so ends j and k both with reach[max(j,
 * k)]: mean sum_k reach[k], second moment sum_k (2k + 1) reach[k]. Fills crossings and
 * crossings_variance. */
void segment_stopping_crossings(const double *reach, int m, struct segment_steps *out);

/* The walk of a sample whose samples have ended is not run (tl_segment_points), and the
 * per-chunk sum of the majorant's depth (tl_process_init) is S / 1024 iterations of a
 * lighter loop per sample, left out. Lambda = sum_i rate_i |i| below.
 * - Through: tracking whose every sample runs to the end (residual ratio tracking): its
 *   flights place its Poisson(Lambda) points, Lambda placements, and the last flight leaves
 *   the ray, so every one of the S segments is crossed once, S crossings.
 * - Uniform: Poisson sampling, whose Poisson(Lambda) points each walk from 0 to their own
 *   segment, uniform in the majorant's depth: a point in segment i (counted from 0), with
 *   probability rate_i |i| / Lambda, crosses i ends and is placed once: sum_i i rate_i |i|
 *   crossings and Lambda placements.
 * - Absorbed: tracking that stops at the first real collision (delta tracking, bounding
 *   majorants): the end of segment i is crossed when the walk survives to it, with
 *   probability T(z_i+1), sum_i T(z_i+1) crossings; the points placed are the tentative
 *   collisions up to the real one, segment_walk_cost = int rate T placements. */
struct segment_steps segment_steps_through(const struct profile *p);
struct segment_steps segment_steps_uniform(const struct profile *p);
struct segment_steps segment_steps_absorbed(const struct profile *p);

/* Their variances: none through (S every sample); a compound Poisson sum for uniform
 * points, sum_i i^2 rate_i |i|; absorbed, segment_stopping_crossings with the reach
 * T(z_i+1). Below, combs of M >= 2 points: each comb's count is a stopping walk's too (it
 * crosses the ends below its last point, at (M - 1 + u) / M), and the combs are
 * independent, combs_variance the variance of their count (0 where it is fixed); the
 * independent uniform points (and combs of one point) leave it NaN (not derived).
 *
 * The same for an estimator's own points (tl_segment_place), `points` of them a sample (at
 * least 1), each independent and uniform in the majorant's depth (the power series' orders):
 * each is placed once (its depth lies below the walk's whole depth), `points` placements; a
 * point walks on from the one before where it lies beyond it, else from 0, so the end of
 * segment i, at depth fraction b_i, is crossed with probability 1 - b_i by the first point
 * and (1 - b_i^2) / 2 by each later one (by the first of an independent pair, or from 0). */
struct segment_steps segment_steps_own_uniform(const struct profile *p, double points);

/* The same for `combs` stratified combs of M points each a sample (ray marching's, the
 * jackknife's two, unbiased ray marching's 1 + K), point j of a comb at y = (j + u) / M in
 * the walk's coordinate (TL_WALK_*, kernels/tl_common.h): each point is placed once, M
 * placements a comb; within a comb each point walks on from the one before, so a comb
 * crosses every segment end below its last point, that end at b_i with probability
 * 1 - clamp(M b_i - M + 1, 0, 1); from M = 2 on a comb's first point lies below the last
 * comb's last and walks from 0, and combs of one point are independent uniform points.
 * combs may be an expected count (unbiased ray marching's). */
struct segment_steps segment_steps_combs(const struct profile *p, unsigned walk, int strata,
                                         double combs, double combs_variance);

/* Segment i's rate in a walk of TL_WALK_* (its majorant, or 1 on the support), and the
 * walk's whole depth. */
double segment_walk_rate(const struct profile *p, int i, unsigned walk);
double segment_walk_depth(const struct profile *p, unsigned walk);

#endif
