#include "core/segments.h"

#include "core/fail.h"

#include <math.h>
#include <stdlib.h>

double segment_moment(const struct profile *p, int i, double centre, int power)
{
    double a = p->segment_z[i], b = p->segment_z[i + 1];
    int count = profile_range_nodes(p, a, b, NULL, NULL, 0);
    double *mu = malloc((size_t)(2 * count + 1) * sizeof *mu);
    if (!mu)
        tl_runtime_error("out of memory for the closed forms");
    double *weight = mu + count, sum = 0.0;
    profile_range_nodes(p, a, b, mu, weight, count);
    for (int k = 0; k < count; k++)
        sum += weight[k] * pow(mu[k] - centre, power);
    free(mu);
    return sum;
}

void segment_mu_range(const struct profile *p, int i, double *lo, double *hi)
{
    double a = p->segment_z[i], b = p->segment_z[i + 1];
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int k = 0; k < p->knot_count; k++)
        if (p->knot_z[k] >= a && p->knot_z[k] <= b) {
            double mu = p->scale * p->knot_g[k];
            *lo = fmin(*lo, mu);
            *hi = fmax(*hi, mu);
        }
}

static double weighted_depth(const struct profile *p, const double *values)
{
    double sum = 0.0;
    for (int i = 0; i < p->segment_count; i++)
        sum += values[i] * (p->segment_z[i + 1] - p->segment_z[i]);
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

/* The grid's nodes are in order and no panel straddles a boundary (boundaries are knots). */
double segment_walk_cost(const struct profile *p)
{
    const struct profile_grid *g = &p->grid;
    double cost = 0.0;
    int s = 0;
    for (int k = 0; k < g->node_count; k++) {
        while (s + 1 < p->segment_count && g->z[k] >= p->segment_z[s + 1])
            s++;
        cost += g->weight[k] * p->segment_rate[s] * exp(-p->scale * g->running_g[k]);
    }
    return cost;
}

int segments_bound(const struct profile *p)
{
    for (int i = 0; i < p->segment_count; i++) {
        double lo, hi;
        segment_mu_range(p, i, &lo, &hi);
        if (hi > p->segment_rate[i])
            return 0;
    }
    return 1;
}
