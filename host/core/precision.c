#include "core/precision.h"

#include <math.h>
#include <stdio.h>

struct limits {
    const char *name;
    double unit;      /* unit roundoff */
    double log2_span; /* values must satisfy |log2 |v|| <= this */
};

static const struct limits FLOAT_LIMITS = {"float", 5.9604644775390625e-08, 100.0};
static const struct limits DOUBLE_LIMITS = {"double", 1.1102230246251565e-16, 1000.0};

/* Per thread: configurations are checked in parallel (core/run.c). */
static _Thread_local char message[512], combined[1100];

static int in_range(double v, const struct limits *l)
{
    return v == 0.0 || (isfinite(v) && fabs(log2(fabs(v))) <= l->log2_span);
}

/* Profile values only need to stay below the range's top: a tiny one is as good as 0. */
static int below_top(double v, const struct limits *l)
{
    return isfinite(v) && (v == 0.0 || log2(fabs(v)) <= l->log2_span);
}

static double stored(double value, int use_double)
{
    return use_double ? value : (double)(float)value;
}

/* The optical depth of the table with its knots rounded as the kernel stores them: the
 * trapezoids of a linear table, a cubic piece's integral (its span times the mean of its four
 * control points). */
static double rounded_table_depth(const struct profile *p, int use_double)
{
    int stride = p->kind == TL_PROFILE_CUBIC ? 3 : 1;
    double depth = 0.0;
    for (int i = 0; i + stride < p->knot_count; i += stride) {
        double span = stored(p->knot_z[i + stride], use_double) - stored(p->knot_z[i], use_double);
        double sum = 0.0;
        for (int k = 0; k <= stride; k++)
            sum += stored(p->knot_g[i + k], use_double);
        depth += span * sum / (stride + 1);
    }
    return p->scale * depth;
}

/* The bias of int mu from sampling mu on a grid of spacing h = u in z: for mu piecewise
 * linear through points (z_i, mu_i), h/2 |mu(1) - mu(0)| + h^2/8 sum |slope changes|
 * (midpoint-rule errors at the kinks), and h/2 |J| for each jump J of a table (two knots at
 * one z), which moves by up to h/2. A feature narrower than h has slopes of height / width
 * on both sides, which this counts in full. Built-ins are taken through the grid's nodes, a
 * cubic table through its control polygon (whose slopes bound the cubic's). */
static double resolution_bias(const struct profile *p, double h)
{
    const double *z = p->knot_z, *g = p->knot_g;
    int n = p->knot_count;
    if (!profile_is_table(p)) {
        z = p->grid.z;
        g = p->grid.g;
        n = p->grid.node_count;
    }
    double kinks = 0.0, jumps = 0.0, last_slope = 0.0;
    for (int i = 0, sloped = 0; i + 1 < n; i++) {
        if (z[i + 1] == z[i]) { /* a jump: the slopes on either side meet across it */
            jumps += fabs(g[i + 1] - g[i]);
            continue;
        }
        double slope = (g[i + 1] - g[i]) / (z[i + 1] - z[i]);
        if (sloped++)
            kinks += fabs(slope - last_slope);
        last_slope = slope;
    }
    return p->scale * (0.5 * h * (fabs(profile_shape(p, 1.0) - profile_shape(p, 0.0)) + jumps) +
                       0.125 * h * h * kinks);
}

const char *precision_profile_limit(const struct profile *p, int use_double)
{
    const struct limits *l = use_double ? &DOUBLE_LIMITS : &FLOAT_LIMITS;
    static _Thread_local char messages[2][512];
    char *message = messages[use_double];
    size_t size = sizeof messages[0];
    if (!in_range(p->scale, l) || !below_top(p->mu_max, l) || !below_top(p->shape_max, l))
        return snprintf(message, size,
                        "the profile's values (mu_max %g, scale %g) leave the range of %s",
                        p->mu_max, p->scale, l->name),
               message;
    double blur = resolution_bias(p, l->unit);
    if (!(blur <= PRECISION_TOLERANCE))
        return snprintf(message, size,
                        "the profile has features too narrow for the z resolution of %s (a bias "
                        "of up to %.3g in the optical depth)",
                        l->name, blur),
               message;
    if (!profile_is_table(p))
        return NULL;
    for (int i = 0; i < p->knot_count; i++) {
        double z = p->knot_z[i], next = i + 1 < p->knot_count ? p->knot_z[i + 1] : 2.0;
        if (!below_top(p->knot_g[i], l))
            return snprintf(message, size, "knot %d (z %g, mu %g) leaves the range of %s", i + 1, z,
                            p->knot_g[i], l->name),
                   message;
        if (!use_double && i + 1 < p->knot_count && z != next && (float)z >= (float)next)
            return snprintf(message, size,
                            "knots %d and %d (z %.9g and %.9g) round to the same float", i + 1,
                            i + 2, z, next),
                   message;
    }
    double change = fabs(rounded_table_depth(p, use_double) - p->depth);
    if (change > PRECISION_TOLERANCE)
        return snprintf(message, size,
                        "the knots rounded to %s change the optical depth by %.3g (more than "
                        "%.3g)",
                        l->name, change, PRECISION_TOLERANCE),
               message;
    return NULL;
}

const char *precision_check(const struct precision_input *in, int use_double)
{
    const struct limits *l = use_double ? &DOUBLE_LIMITS : &FLOAT_LIMITS;
    for (int i = 0; i < ESTIMATOR_MAX_PARAMS; i++)
        if (!in_range(in->kernel_params[i], l))
            return snprintf(message, sizeof message,
                            "a kernel parameter (%g) leaves the range of %s", in->kernel_params[i],
                            l->name),
                   message;
    if (in->profile_limit[use_double])
        return in->profile_limit[use_double];
    double log_span = l->log2_span * log(2.0);
    if (fabs(in->log_shift) > log_span)
        return snprintf(message, sizeof message,
                        "the expected weight exp(%.4g) leaves the range of %s (mu_c too far from "
                        "the optical depth)",
                        in->log_shift, l->name),
               message;
    if (!(in->log_weight_bound <= log_span))
        return snprintf(message, sizeof message,
                        "weights can reach exp(%.4g), beyond the range of %s", in->log_weight_bound,
                        l->name),
               message;
    double drift = in->expected_points * in->rounding_gain * l->unit;
    if (!(drift <= PRECISION_TOLERANCE))
        return snprintf(message, sizeof message,
                        "%.4g lookups per sample (each rounding by up to %.3g u) round the weight "
                        "by up to %.3g in %s (more than %.3g)",
                        in->expected_points, in->rounding_gain, drift, l->name,
                        PRECISION_TOLERANCE),
               message;
    if (!(in->points_quantile < 4294967295.0))
        return snprintf(message, sizeof message,
                        "a sample can need %.4g lookups, more than the 2^32 the kernel counts",
                        in->points_quantile),
               message;
    return NULL;
}

int precision_choose(const struct precision_input *in, enum precision_policy policy,
                     int device_has_fp64, const char **why)
{
    *why = NULL;
    if (policy != PRECISION_DOUBLE) {
        const char *float_limit = precision_check(in, 0);
        if (!float_limit)
            return 0;
        if (policy == PRECISION_FLOAT) {
            *why = float_limit;
            return -1;
        }
    }
    const char *double_limit = precision_check(in, 1);
    if (double_limit) {
        *why = double_limit;
        return -1;
    }
    if (!device_has_fp64) {
        if (policy == PRECISION_DOUBLE)
            *why = "the device has no fp64 (cl_khr_fp64)";
        else {
            snprintf(combined, sizeof combined,
                     "float is not enough (%s) and the device has no fp64 (cl_khr_fp64)",
                     precision_check(in, 0));
            *why = combined;
        }
        return -2;
    }
    return 1;
}

const char *precision_policy_name(enum precision_policy policy)
{
    return policy == PRECISION_FLOAT ? "float" : policy == PRECISION_DOUBLE ? "double" : "auto";
}

double precision_rounding_bias(double expected_points, double rounding_gain, int use_double)
{
    return (expected_points * rounding_gain + 1.0) *
               (use_double ? DOUBLE_LIMITS.unit : FLOAT_LIMITS.unit) +
           4.0 * DOUBLE_LIMITS.unit;
}
