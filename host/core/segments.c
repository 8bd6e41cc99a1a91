#include "core/segments.h"

#include "core/fail.h"

#include <math.h>
#include <stdlib.h>

static double *stats_of(const struct profile *p, int i)
{
    return p->segment_stats + (long)SEGMENT_STATS * i;
}

static double segment_length(const struct profile *p, int i)
{
    return p->segment_z[i + 1] - p->segment_z[i];
}

int segment_at(const struct profile *p, double z, int s)
{
    while (s + 1 < p->segment_count && z >= p->segment_z[s + 1])
        s++;
    return s;
}

/* The mean of mu and the survival integral of each segment, then its central moments. */
static void measure_moments(struct profile *p)
{
    const struct profile_grid *g = profile_grid_of(p);
    for (int k = 0, s = 0; k < g->node_count; k++) {
        s = segment_at(p, g->z[k], s);
        double *st = stats_of(p, s);
        st[SEGMENT_MEAN] += g->weight[k] * p->scale * g->g[k];
        st[SEGMENT_SURVIVAL] += g->weight[k] * exp(-p->scale * g->running_g[k]);
    }
    double depth = 0.0;
    for (int i = 0; i < p->segment_count; i++) {
        double *st = stats_of(p, i), length = segment_length(p, i);
        depth += st[SEGMENT_MEAN];
        st[SEGMENT_END_T] = exp(-depth);
        st[SEGMENT_MEAN] = length > 0.0 ? st[SEGMENT_MEAN] / length : 0.0;
    }
    for (int k = 0, s = 0; k < g->node_count; k++) {
        s = segment_at(p, g->z[k], s);
        double *st = stats_of(p, s), d = p->scale * g->g[k] - st[SEGMENT_MEAN];
        double w = g->weight[k] * d * d;
        st[SEGMENT_C2] += w;
        st[SEGMENT_C3] += w * d;
        st[SEGMENT_C4] += w * d * d;
    }
}

static void widen(double *st, double mu)
{
    st[SEGMENT_LO] = fmin(st[SEGMENT_LO], mu);
    st[SEGMENT_HI] = fmax(st[SEGMENT_HI], mu);
}

/* A cubic table's boundaries are ends of its pieces: each piece lies in one segment, its
 * extremes in the piece's range. */
static void measure_cubic_range(struct profile *p)
{
    for (int piece = 0, s = 0; 3 * piece + 1 < p->knot_count; piece++) {
        double lo, hi, start = p->knot_z[3 * piece];
        while (s + 1 < p->segment_count && start >= p->segment_z[s + 1])
            s++;
        profile_piece_range(p, piece, &lo, &hi);
        widen(stats_of(p, s), p->scale * lo);
        widen(stats_of(p, s), p->scale * hi);
    }
}

/* mu is linear between knots and the boundaries are knots: a segment's extremes are at the
 * knots from its start to its end, a boundary knot belonging to both of its segments. */
static void measure_range(struct profile *p)
{
    if (p->kind == TL_PROFILE_CUBIC) {
        measure_cubic_range(p);
        return;
    }
    int m = p->segment_count;
    for (int k = 0, s = 0; k < p->knot_count; k++) {
        double z = p->knot_z[k], mu = p->scale * p->knot_g[k];
        while (s + 1 < m && z > p->segment_z[s + 1])
            s++;
        if (z < p->segment_z[s] || z > p->segment_z[s + 1])
            continue;
        widen(stats_of(p, s), mu);
        if (s + 1 < m && z == p->segment_z[s + 1])
            widen(stats_of(p, s + 1), mu);
    }
}

void segments_measure(struct profile *p)
{
    for (int i = 0; i < p->segment_count; i++) {
        double *st = stats_of(p, i);
        for (int j = 0; j < SEGMENT_STATS; j++)
            st[j] = 0.0;
        st[SEGMENT_LO] = INFINITY;
        st[SEGMENT_HI] = -INFINITY;
    }
    measure_moments(p);
    measure_range(p);
}

/* From the central moments C_j about the segment's mean m, with d = m - centre:
 * sum_j binom(power, j) C_j d^(power - j), C_0 the length and C_1 = 0. */
double segment_moment(const struct profile *p, int i, double centre, int power)
{
    static const double binomial[5][5] = {{1}, {1, 1}, {1, 2, 1}, {1, 3, 3, 1}, {1, 4, 6, 4, 1}};
    const double *st = stats_of(p, i);
    double central[5] = {segment_length(p, i), 0.0, st[SEGMENT_C2], st[SEGMENT_C3], st[SEGMENT_C4]};
    double d = st[SEGMENT_MEAN] - centre, sum = 0.0, d_power = 1.0;
    /* From the highest central moment down, so that d's powers come by multiplication (the
     * advice evaluates this for every segment of every ray at each candidate). */
    for (int j = power; j >= 0; j--, d_power *= d)
        sum += binomial[power][j] * central[j] * d_power;
    return sum;
}

void segment_mu_range(const struct profile *p, int i, double *lo, double *hi)
{
    *lo = stats_of(p, i)[SEGMENT_LO];
    *hi = stats_of(p, i)[SEGMENT_HI];
}

static double weighted_depth(const struct profile *p, const double *values)
{
    double sum = 0.0;
    for (int i = 0; i < p->segment_count; i++)
        sum += values[i] * segment_length(p, i);
    return sum;
}

double segment_rate_depth(const struct profile *p)
{
    return weighted_depth(p, p->segment_rate);
}

double segment_control_depth(const struct profile *p)
{
    return weighted_depth(p, p->segment_control);
}

double segment_walk_cost(const struct profile *p)
{
    double cost = 0.0;
    for (int i = 0; i < p->segment_count; i++)
        cost += p->segment_rate[i] * stats_of(p, i)[SEGMENT_SURVIVAL];
    return cost;
}

int segments_bound(const struct profile *p)
{
    for (int i = 0; i < p->segment_count; i++)
        if (stats_of(p, i)[SEGMENT_HI] > p->segment_rate[i])
            return 0;
    return 1;
}

double segment_steps_total(struct segment_steps s)
{
    return s.crossings + s.placements;
}

struct segment_steps segment_steps_through(const struct profile *p)
{
    return (struct segment_steps){p->segment_count, segment_rate_depth(p), 0.0};
}

struct segment_steps segment_steps_uniform(const struct profile *p)
{
    double crossings = 0.0, squares = 0.0;
    for (int i = 0; i < p->segment_count; i++) {
        double points = p->segment_rate[i] * segment_length(p, i); /* expected, in segment i */
        crossings += i * points;
        squares += (double)i * i * points;
    }
    return (struct segment_steps){crossings, segment_rate_depth(p), squares};
}

void segment_stopping_crossings(const double *reach, int m, struct segment_steps *out)
{
    double mean = 0.0, second = 0.0;
    for (int k = 0; k < m; k++) {
        mean += reach[k];
        second += (2.0 * k + 1.0) * reach[k];
    }
    out->crossings = mean;
    out->crossings_variance = fmax(second - mean * mean, 0.0);
}

double segment_walk_rate(const struct profile *p, int i, unsigned walk)
{
    double rate = p->segment_rate[i];
    return walk == TL_WALK_SUPPORT ? (rate > 0.0 ? 1.0 : 0.0) : rate;
}

double segment_walk_depth(const struct profile *p, unsigned walk)
{
    double depth = 0.0;
    for (int i = 0; i < p->segment_count; i++)
        depth += segment_walk_rate(p, i, walk) * segment_length(p, i);
    return depth;
}

/* The walk's depth fraction at the end of each segment, b_i, into b (segment_count of them). */
static void segment_ends(const struct profile *p, unsigned walk, double *b)
{
    double total = segment_walk_depth(p, walk), depth = 0.0;
    for (int i = 0; i < p->segment_count; i++) {
        depth += segment_walk_rate(p, i, walk) * segment_length(p, i);
        b[i] = depth / total;
    }
}

/* Own points independent and uniform in the walk's depth, `points` of them (at least 1). */
static struct segment_steps own_uniform_steps(const struct profile *p, unsigned walk, double points)
{
    double *b = malloc((size_t)p->segment_count * sizeof *b), crossings = 0.0;
    if (!b)
        tl_runtime_error("out of memory for the segments' steps");
    segment_ends(p, walk, b);
    for (int i = 0; i < p->segment_count; i++)
        crossings += (1.0 - b[i]) + (points - 1.0) * 0.5 * (1.0 - b[i] * b[i]);
    free(b);
    return (struct segment_steps){crossings, points, NAN};
}

struct segment_steps segment_steps_own_uniform(const struct profile *p, double points)
{
    return own_uniform_steps(p, TL_WALK_MAJORANT, points);
}

struct segment_steps segment_steps_combs(const struct profile *p, unsigned walk, int strata,
                                         double combs, double combs_variance)
{
    if (strata == 1)
        return own_uniform_steps(p, walk, combs);
    double *reach = malloc((size_t)p->segment_count * sizeof *reach);
    if (!reach)
        tl_runtime_error("out of memory for the segments' steps");
    segment_ends(p, walk, reach);
    /* A comb with offset u crosses end i where u > t_i = clamp(M b_i - M + 1, 0, 1): with
     * probability 1 - t_i, falling in i as b_i rises, so its count is a stopping walk's. */
    for (int i = 0; i < p->segment_count; i++)
        reach[i] = 1.0 - fmin(fmax(strata * reach[i] - strata + 1.0, 0.0), 1.0);
    struct segment_steps comb;
    segment_stopping_crossings(reach, p->segment_count, &comb);
    free(reach);
    /* Independent combs, N of them: E[N] Var[X] + Var[N] E[X]^2. */
    return (struct segment_steps){combs * comb.crossings, combs * strata,
                                  combs * comb.crossings_variance +
                                      combs_variance * comb.crossings * comb.crossings};
}

struct segment_steps segment_steps_absorbed(const struct profile *p)
{
    double *reach = malloc((size_t)p->segment_count * sizeof *reach);
    if (!reach)
        tl_runtime_error("out of memory for the segments' steps");
    for (int i = 0; i < p->segment_count; i++)
        reach[i] = stats_of(p, i)[SEGMENT_END_T];
    struct segment_steps steps = {.placements = segment_walk_cost(p)};
    segment_stopping_crossings(reach, p->segment_count, &steps);
    free(reach);
    return steps;
}

/* The absorption rate at every node of a grid split where a crosses 0 and 1 in each segment,
 * its running integral, and from them the lookups and the ends reached. */
double segment_absorbed_walk(const struct profile *p, double (*absorption)(double, double),
                             struct segment_steps *reached)
{
    int m = p->segment_count;
    double *breaks = malloc((size_t)3 * m * sizeof *breaks);
    if (!breaks)
        tl_runtime_error("out of memory for the closed forms");
    double *depth_to_end = breaks + 2 * m;
    for (int i = 0; i < m; i++) {
        breaks[2 * i] = p->segment_control[i];
        breaks[2 * i + 1] = p->segment_control[i] + p->segment_rate[i];
        depth_to_end[i] = 0.0;
    }
    struct profile_grid grid;
    profile_grid_split_segments(p, breaks, 2, &grid);
    double *rate_at = malloc((size_t)grid.node_count * 2 * sizeof *rate_at);
    if (!rate_at)
        tl_runtime_error("out of memory for the closed forms");
    double *running = rate_at + grid.node_count;
    for (int k = 0, s = 0; k < grid.node_count; k++) {
        s = segment_at(p, grid.z[k], s);
        double rate = p->segment_rate[s], residual = p->scale * grid.g[k] - p->segment_control[s];
        rate_at[k] = rate > 0.0 ? absorption(residual, rate) : 0.0; /* none at rate 0 */
        depth_to_end[s] += grid.weight[k] * rate_at[k];
    }
    profile_grid_running_integral(&grid, rate_at, running);
    double cost = 0.0, depth = 0.0;
    for (int k = 0, s = 0; k < grid.node_count; k++) {
        s = segment_at(p, grid.z[k], s);
        cost += grid.weight[k] * p->segment_rate[s] * exp(-running[k]);
    }
    for (int i = 0; i < m; i++) { /* depth_to_end becomes the reach of each end */
        depth += depth_to_end[i];
        depth_to_end[i] = exp(-depth);
    }
    segment_stopping_crossings(depth_to_end, m, reached);
    free(rate_at);
    free(breaks);
    profile_grid_free(&grid);
    return cost;
}
