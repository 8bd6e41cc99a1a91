#include "core/columns.h"

#include "core/reference_math.h"

#include <math.h>
#include <string.h>

static const struct config_setup *config(const struct result *r, int i)
{
    return &r->setup->configs[i];
}

static double ix(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->index % r->run->plane.width;
}

static double iy(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->index / r->run->plane.width;
}

static double x_param(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->params[r->run->estimator->x_param];
}

static double y_param(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->params[r->run->estimator->y_param];
}

static double samples(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return (double)m->count;
}

static double mean(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return result_mean(m);
}

static double variance(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return result_variance(m);
}

static double log10_variance(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return log10(result_variance(m));
}

static double cost(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return result_cost(m);
}

static double crossings(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return result_crossings(m);
}

static double crossings_variance(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return result_crossings_variance(m);
}

static double ref_crossings(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->reference.crossings;
}

static double ref_crossings_variance(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->reference.crossings_variance;
}

static double efficiency(const struct result *r, int i, const struct moments *m)
{
    return result_efficiency(r, i, m);
}

static double relsd_variance(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return result_relsd_variance(m);
}

static double skewness(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return result_skewness(m);
}

static double zscore(const struct result *r, int i, const struct moments *m)
{
    return result_zscore(r, i, m);
}

static double bias(const struct result *r, int i, const struct moments *m)
{
    return result_mean(m) - config(r, i)->context.transmittance;
}

static double bias_zscore(const struct result *r, int i, const struct moments *m)
{
    return result_bias_zscore(r, i, m);
}

#define REFERENCE_COLUMN(function, field)                                                          \
    static double function(const struct result *r, int i, const struct moments *m)                 \
    {                                                                                              \
        (void)m;                                                                                   \
        return config(r, i)->reference.field;                                                      \
    }
REFERENCE_COLUMN(ref_mean, mean)
REFERENCE_COLUMN(ref_variance, variance)
REFERENCE_COLUMN(ref_log10_variance, log10_variance)
/* For the samples of this row (a snapshot has fewer than the run). */
static double ref_relsd_variance(const struct result *r, int i, const struct moments *m)
{
    double samples = (double)(m->count + m->nonfinite + m->truncated);
    return relsd_from_log_kurtosis(config(r, i)->reference.log_kurtosis,
                                   samples > 0 ? samples : (double)r->run->samples);
}
REFERENCE_COLUMN(ref_cost, cost)
REFERENCE_COLUMN(ref_cost_variance, cost_variance)

static double ref_log10_relsd_variance(const struct result *r, int i, const struct moments *m)
{
    return log10(ref_relsd_variance(r, i, m));
}

static double ref_efficiency(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return result_ref_efficiency(r, i);
}

static double bounding(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return (config(r, i)->flags & FLAG_BOUNDING) != 0;
}

static double nonnegative(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return (config(r, i)->flags & FLAG_NONNEGATIVE) != 0;
}

static double precision(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->use_double ? 64 : 32;
}

static double rounding(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->rounding_bias;
}

static double nonfinite(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return (double)m->nonfinite;
}

static double truncated(const struct result *r, int i, const struct moments *m)
{
    (void)r, (void)i;
    return (double)m->truncated;
}

static double view_u(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return plane_x(&r->run->plane, config(r, i)->index % r->run->plane.width);
}

static double view_v(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return plane_y(&r->run->plane, config(r, i)->index / r->run->plane.width);
}

static double exact_transmittance(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->context.transmittance;
}

static double depth(const struct result *r, int i, const struct moments *m)
{
    (void)m;
    return config(r, i)->context.profile->depth;
}

static int is_image(const struct result *r)
{
    return r->run->rays != NULL;
}

static int walks_segments(const struct result *r)
{
    return run_walks_segments(r->run);
}

static int has_y(const struct result *r)
{
    return r->run->estimator->y_param >= 0;
}

static int has_bounding(const struct result *r)
{
    return (r->run->estimator->flag_set & FLAG_BOUNDING) != 0;
}

static int has_nonnegative(const struct result *r)
{
    return (r->run->estimator->flag_set & FLAG_NONNEGATIVE) != 0;
}

static const struct column table[] = {
    {"ix", NULL, "pixel column, left to right", COLUMN_INTEGER, ix, NULL},
    {"iy", NULL, "pixel row, 0 at the top (the largest y parameter)", COLUMN_INTEGER, iy, NULL},
    {"y_param", NULL, "the y axis parameter at the pixel centre (named after it)", COLUMN_REAL,
     y_param, has_y},
    {"x_param", NULL, "the x axis parameter at the pixel centre (named after it)", COLUMN_REAL,
     x_param, NULL},
    {"u", NULL, "image runs: the view's point left to right, 0 to 1", COLUMN_REAL, view_u,
     is_image},
    {"v", NULL, "image runs: the view's point top to bottom, 0 to 1", COLUMN_REAL, view_v,
     is_image},
    {"T", "ref.T", "image runs: the ray's exact transmittance exp(-int mu)", COLUMN_REAL,
     exact_transmittance, is_image},
    {"depth", "ref.depth", "image runs: the ray's optical depth int mu", COLUMN_REAL, depth,
     is_image},
    {"samples", NULL, "samples in the statistics", COLUMN_INTEGER, samples, NULL},
    {"mean", "mc.mean", "measured mean", COLUMN_REAL, mean, NULL},
    {"variance", "mc.variance", "measured variance (unbiased sample variance)", COLUMN_REAL,
     variance, NULL},
    {"cost", "mc.cost", "measured lookups (evaluations of mu) per sample", COLUMN_REAL, cost, NULL},
    {"ref_mean", "ref.mean", "expected value (closed form)", COLUMN_REAL, ref_mean, NULL},
    {"ref_variance", "ref.variance", "variance (closed form; inf beyond the double range)",
     COLUMN_REAL, ref_variance, NULL},
    {"ref_relsd_variance", "ref.relsd_variance",
     "predicted relative sd of the sample variance of this many samples", COLUMN_REAL,
     ref_relsd_variance, NULL},
    {"zscore", "zscore", "(mean - ref_mean) / standard error", COLUMN_REAL, zscore, NULL},
    {"bounding", "bounding", "1 where mubar bounds the (residual) extinction", COLUMN_FLAG,
     bounding, has_bounding},
    {"nonnegative", "nonnegative", "1 where every weight factor is >= 0", COLUMN_FLAG, nonnegative,
     has_nonnegative},
    {"log10_variance", "mc.log10_variance", "log10 of the measured variance", COLUMN_REAL,
     log10_variance, NULL},
    {"ref_log10_variance", "ref.log10_variance",
     "log10 of the variance (finite where it "
     "overflows)",
     COLUMN_REAL, ref_log10_variance, NULL},
    {"ref_log10_relsd_variance", "ref.log10_relsd_variance", "log10 of ref_relsd_variance",
     COLUMN_REAL, ref_log10_relsd_variance, NULL},
    {"ref_cost", "ref.cost", "expected lookups per sample", COLUMN_REAL, ref_cost, NULL},
    {"ref_cost_variance", "ref.cost_variance",
     "variance of a sample's lookups (a bound on it for walks that stop early)", COLUMN_REAL,
     ref_cost_variance, NULL},
    {"crossings", "mc.crossings",
     "image runs on majorant segments: segment ends crossed per sample (DDA steps)", COLUMN_REAL,
     crossings, walks_segments},
    {"crossings_variance", "mc.crossings_variance",
     "image runs on majorant segments: sample variance of a sample's crossings", COLUMN_REAL,
     crossings_variance, walks_segments},
    {"ref_crossings", "ref.crossings",
     "image runs on majorant segments: expected crossings per sample (core/segments.h)",
     COLUMN_REAL, ref_crossings, walks_segments},
    {"ref_crossings_variance", "ref.crossings_variance",
     "image runs on majorant segments: their variance (nan where not derived: uniform own points)",
     COLUMN_REAL, ref_crossings_variance, walks_segments},
    {"efficiency", "mc.efficiency",
     "1 / (variance x cost); for biased estimators the variance is max(variance, N bias^2)",
     COLUMN_REAL, efficiency, NULL},
    {"ref_efficiency", "ref.efficiency", "efficiency from the closed forms", COLUMN_REAL,
     ref_efficiency, NULL},
    {"bias", "mc.bias", "mean - T (T the exact transmittance)", COLUMN_REAL, bias, NULL},
    {"bias_zscore", "bias_zscore", "(mean - T) / standard error", COLUMN_REAL, bias_zscore, NULL},
    {"precision", "precision", "bits of the per-sample arithmetic: 32 or 64", COLUMN_INTEGER,
     precision, NULL},
    {"rounding", "rounding",
     "bound on the mean's relative error from rounding (in the zscore's standard error)",
     COLUMN_REAL, rounding, NULL},
    {"relsd_variance", "mc.relsd_variance",
     "relative sd of the sample variance, from the measured fourth moment", COLUMN_REAL,
     relsd_variance, NULL},
    {"skewness", "mc.skewness", "measured skewness of Y", COLUMN_REAL, skewness, NULL},
    {"nonfinite", NULL, "samples whose weight was not finite (then nothing is measured)",
     COLUMN_INTEGER, nonfinite, NULL},
    {"truncated", NULL, "samples stopped at the point cap (then nothing is measured)",
     COLUMN_INTEGER, truncated, NULL},
};

enum { TABLE_SIZE = sizeof table / sizeof table[0] };

int columns_for(const struct result *r, struct column out[COLUMN_MAX])
{
    const struct estimator *e = r->run->estimator;
    int n = 0;
    for (int c = 0; c < TABLE_SIZE; c++) {
        if (table[c].applies && !table[c].applies(r))
            continue;
        out[n] = table[c];
        if (table[c].value == x_param)
            out[n].csv = e->params[e->x_param].name;
        else if (table[c].value == y_param)
            out[n].csv = e->params[e->y_param].name;
        n++;
    }
    return n;
}

int columns_all(struct column out[COLUMN_MAX])
{
    memcpy(out, table, sizeof table);
    return TABLE_SIZE;
}
