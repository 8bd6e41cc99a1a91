#include "core/result.h"

#include "core/text.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int result_measured(const struct moments *m)
{
    return m->count > 0 && m->nonfinite == 0 && m->truncated == 0;
}

double result_mean(const struct moments *m)
{
    return result_measured(m) ? m->mean : NAN;
}

double result_variance(const struct moments *m)
{
    return result_measured(m) ? moments_variance(m) : NAN;
}

double result_cost(const struct moments *m)
{
    uint64_t total = m->count + m->nonfinite + m->truncated;
    return total > 0 ? (double)m->lookups / (double)total : NAN;
}

double result_crossings(const struct moments *m)
{
    uint64_t total = m->count + m->nonfinite + m->truncated;
    return total > 0 ? (double)m->crossings / (double)total : NAN;
}

double result_crossings_variance(const struct moments *m)
{
    double n = (double)(m->count + m->nonfinite + m->truncated), c = (double)m->crossings;
    if (!(n > 1.0))
        return NAN;
    return fmax((double)m->crossings_squared - c * c / n, 0.0) / (n - 1.0);
}

double result_relsd_variance(const struct moments *m)
{
    double n = (double)m->count, s2 = result_variance(m);
    if (!(n > 3.0) || !(s2 > 0.0))
        return NAN;
    double var_s2 = (m->m4 / n - s2 * s2 * (n - 3.0) / (n - 1.0)) / n;
    return sqrt(fmax(var_s2, 0.0)) / s2;
}

double result_skewness(const struct moments *m)
{
    double n = (double)m->count;
    if (!result_measured(m) || !(m->m2 > 0.0))
        return NAN;
    return (m->m3 / n) / pow(m->m2 / n, 1.5);
}

static double transmittance(const struct result *r, int i)
{
    return r->setup->configs[i].context.transmittance;
}

/* 1 / (error x cost), the error per sample at this run's budget of N samples: the variance,
 * and for a biased estimator N times the squared error of the N-sample mean, Var + N bias^2,
 * estimated as max(s^2, N (mean - T)^2): N (mean - T)^2 estimates it without bias (its own
 * noise is the Var), and the max keeps the variance where the bias is below that noise. A
 * bias does not average away, so counting it per sample (Var + bias^2) would make a walk
 * that never collides and always scores 1 look efficient. */
double result_efficiency(const struct result *r, int i, const struct moments *m)
{
    double variance = result_variance(m), cost = result_cost(m);
    double error = variance;
    if (!r->run->estimator->unbiased) {
        double bias = result_mean(m) - transmittance(r, i);
        error = fmax(variance, (double)m->count * bias * bias);
    }
    return 1.0 / (error * cost);
}

double result_ref_efficiency(const struct result *r, int i)
{
    const struct estimator_reference *ref = &r->setup->configs[i].reference;
    double bias = ref->mean - transmittance(r, i);
    return 1.0 / ((ref->variance + bias * bias) * ref->cost);
}

/* (mean - expected) / se in units relative to expected, so that a tiny T cannot underflow:
 * se^2 / expected^2 = V / (n expected^2) + rounding^2. */
static double zscore_against(const struct result *r, int i, const struct moments *m,
                             double expected)
{
    const struct config_setup *c = &r->setup->configs[i];
    if (!result_measured(m) || !(expected > 0.0))
        return NAN;
    double relative_variance; /* V / expected^2 */
    const struct estimator_reference *ref = &c->reference;
    if (!isnan(ref->log10_variance)) /* a variance beyond the doubles' range makes z 0 */
        relative_variance = exp(ref->log10_variance * log(10.0) - 2.0 * log(expected));
    else
        relative_variance = moments_variance(m) / (expected * expected);
    double n = (double)m->count, rounding = c->rounding_bias;
    double se = sqrt(relative_variance / n + rounding * rounding);
    return (m->mean / expected - 1.0) / se;
}

double result_zscore(const struct result *r, int i, const struct moments *m)
{
    return zscore_against(r, i, m, r->setup->configs[i].reference.mean);
}

double result_bias_zscore(const struct result *r, int i, const struct moments *m)
{
    return zscore_against(r, i, m, transmittance(r, i));
}

int result_unmeasured(const struct result *r)
{
    int count = 0;
    for (int i = 0; i < r->setup->count; i++)
        count += !result_measured(&r->stats[i]);
    return count;
}

/* An image run's pixels are the view's points (u, v), every parameter fixed. */
static void add_image(struct metadata *md, const struct run_definition *run)
{
    const struct plane *p = &run->plane;
    metadata_text(md, "medium", "image");
    metadata_text(md, "x_param", "u");
    metadata_real(md, "x_lo", p->x.lo);
    metadata_real(md, "x_hi", p->x.hi);
    metadata_integer(md, "x_integer", 0);
    metadata_text(md, "y_param", "v");
    metadata_real(md, "y_lo", p->y.lo);
    metadata_real(md, "y_hi", p->y.hi);
    metadata_integer(md, "y_integer", 0);
    metadata_integer(md, "empty_rays", run->image.empty_rays); /* of the whole image */
    metadata_text(md, "image_choice", "%s", run->image_choice);
}

static void add_axes(struct metadata *md, const struct run_definition *run)
{
    const struct estimator *e = run->estimator;
    const struct plane *p = &run->plane;
    if (run->rays) {
        add_image(md, run);
    } else {
        metadata_text(md, "x_param", "%s", e->params[e->x_param].name);
        metadata_real(md, "x_lo", p->x.lo);
        metadata_real(md, "x_hi", p->x.hi);
        metadata_integer(md, "x_integer", e->params[e->x_param].integer);
        if (p->has_y) {
            metadata_text(md, "y_param", "%s", e->params[e->y_param].name);
            metadata_real(md, "y_lo", p->y.lo);
            metadata_real(md, "y_hi", p->y.hi);
            metadata_integer(md, "y_integer", e->params[e->y_param].integer);
        }
    }
    metadata_integer(md, "width", p->width);
    metadata_integer(md, "height", p->height);
    const struct tile *t = &run->tile;
    if (t->x0 != 0 || t->y0 != 0 || t->x1 != p->width || t->y1 != p->height)
        metadata_text(md, "tile", "%d:%d,%d:%d", t->x0, t->x1, t->y0, t->y1);
    for (int i = 0; i < e->param_count; i++)
        if (run->rays || (i != e->x_param && i != e->y_param)) {
            char key[METADATA_KEY_LENGTH + 1];
            snprintf(key, sizeof key, "%.16s", e->params[i].name);
            metadata_real(md, key, run->fixed[i]);
        }
}

static void add_profile(struct metadata *md, const struct run_definition *run)
{
    const struct profile *p = &run->profile;
    metadata_text(md, "profile", "%s", p->name);
    metadata_text(md, "profile_hash", "%016llx", (unsigned long long)p->hash);
    if (p->kind == TL_PROFILE_TABLE && p->knot_count <= PROFILE_SMALL_TABLE) {
        char knots[PROFILE_SMALL_TABLE * 64] = "";
        for (int k = 0; k < p->knot_count; k++) {
            char z[32], g[32];
            format_shortest(z, p->knot_z[k]);
            format_shortest(g, p->knot_g[k]);
            snprintf(knots + strlen(knots), sizeof knots - strlen(knots), "%s%s:%s", k ? " " : "",
                     z, g);
        }
        metadata_text(md, "profile_knots", "%s", knots);
    }
    if (profile_shape_formula(p))
        metadata_text(md, "profile_shape", "%s", profile_shape_formula(p));
    metadata_real(md, "profile_scale", p->scale);
    metadata_real(md, "transmittance", exp(-p->depth));
    metadata_text(md, "scaled", "%s",
                  run->target_transmittance > 0.0 ? "to transmittance" : "file values");
    metadata_real(md, "depth", p->depth);
    metadata_real(md, "mu_min", p->mu_min);
    metadata_real(md, "mu_max", p->mu_max);
}

static void add_overlays(struct metadata *md, const struct result *r)
{
    for (int i = 0; i < r->overlay_count; i++) {
        const struct overlay *o = &r->overlays[i];
        char key[METADATA_KEY_LENGTH + 1], points[OVERLAY_MAX_POINTS * 64] = "";
        snprintf(key, sizeof key, "line.%.16s", o->name);
        for (int k = 0; k < o->point_count; k++) {
            char x[32], y[32];
            format_shortest(x, o->x[k]);
            format_shortest(y, o->y[k]);
            snprintf(points + strlen(points), sizeof points - strlen(points), "%s%s:%s",
                     k ? " " : "", x, y);
        }
        metadata_text(md, key, "%s %s", overlay_style_name(o->style), points);
    }
}

void result_init(struct result *r, const struct run_definition *run, const struct run_setup *setup,
                 const struct moments *stats)
{
    memset(r, 0, sizeof *r);
    r->run = run;
    r->setup = setup;
    r->stats = stats;
    const struct estimator *e = run->estimator;
    const struct plane *p = &run->plane;
    double axes[4] = {p->x.lo, p->x.hi, p->has_y ? p->y.lo : 0.0, p->has_y ? p->y.hi : 1.0};
    /* An image's pixels are rays, not parameters: nothing to draw over them. */
    r->overlay_count =
        e->overlays && !run->rays ? e->overlays(&setup->context, axes, r->overlays) : 0;

    struct metadata *md = &r->metadata;
    metadata_init(md);
    metadata_text(md, "estimator", "%s", e->name);
    metadata_integer(md, "unbiased", e->unbiased);
    metadata_text(md, "sampling", "%s", estimator_sampling_name(e, run->sampling));
    if (run->grid_lookup) /* only then: table lookups' outputs stay as they were */
        metadata_text(md, "lookup", "grid");
    add_profile(md, run);
    add_axes(md, run);
    metadata_integer(md, "samples", (int64_t)run->samples);
    if (run->sample_begin != 0 || run->sample_end != run->samples)
        metadata_text(md, "sample_range", "%llu:%llu", (unsigned long long)run->sample_begin,
                      (unsigned long long)run->sample_end);
    metadata_integer(md, "seed", run->seed);
    metadata_integer(md, "stream", run->stream);
    metadata_text(md, "precision", "%s", precision_policy_name(run->precision));
    metadata_integer(md, "double_configs", setup->double_count);
    add_overlays(md, r);
    metadata_add_invocation(md);
}

void result_free(struct result *r)
{
    metadata_free(&r->metadata);
}
