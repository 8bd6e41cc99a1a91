#include "cli/advise.h"
#include "cli/volume_request.h"

#include "core/fail.h"
#include "core/text.h"
#include "io/json.h"
#include "io/output_files.h"

#include <math.h>
#include <string.h>

/* A predicted relsd of the sample variance above this: the sample variance of the budget's
 * samples says little, the prediction cannot be checked (figure 3's contour). */
static const double TRUST_RELSD = 0.1;

const char *advice_trust(const struct advice *a)
{
    const struct prediction *p = &a->prediction;
    if (a->exact)
        return "exact";
    if (isnan(p->relsd_variance))
        return "unknown";
    return p->relsd_variance < TRUST_RELSD ? "trustworthy" : "heavy tails";
}

const char *advice_control(const struct advice *a)
{
    if (estimator_param_index(a->estimator, "mu_c") < 0)
        return "-";
    return a->choice.control >= 0 ? control_kind_name((enum control_kind)a->choice.control)
                                  : "constant";
}

const char *advice_parameters(const struct advice *a)
{
    static char text[256];
    text[0] = '\0';
    const struct estimator *e = a->estimator;
    if (a->on_grid && a->choice.segments) /* the segments set mubar and mu_c */
        snprintf(text, sizeof text, "grid %d, control %s, scale %.4g: ", a->choice.cells,
                 advice_control(a), a->choice.scale);
    else if (a->on_grid)
        snprintf(text, sizeof text, "grid 1: ");
    for (int i = 0; i < e->param_count; i++) {
        char value[32];
        snprintf(value, sizeof value, "%.6g", a->prediction.params[i]);
        snprintf(text + strlen(text), sizeof text - strlen(text), "%s%s=%s", i ? " " : "",
                 e->params[i].name, value);
    }
    return text;
}

static const char *budget_text(const struct budget *b)
{
    static char text[64];
    if (b->in_seconds)
        snprintf(text, sizeof text, "%g s", b->amount);
    else
        snprintf(text, sizeof text, "%.0f samples", b->amount);
    return text;
}

void advise_print_table(FILE *out, const struct advise_report *r)
{
    fprintf(out, "advice for %s at T = %g, budget %s per estimator%s%s\n", r->profile,
            r->transmittance, budget_text(r->budget), r->device ? ", on " : "",
            r->device ? r->device : "");
    int width = 34, grids = 0;
    for (int i = 0; i < r->count; i++) {
        width = (int)fmax(width, (double)strlen(advice_parameters(&r->advice[i])));
        grids |= r->advice[i].on_grid;
    }
    fprintf(out, "%-4s %-21s %-*s %10s %10s %10s %8s %9s %10s %9s %10s %8s %10s %-11s %s\n", "rank",
            "estimator", width, "parameters", "variance", "bias", "MSE", "lookups", "crossings",
            "placements", "ns/sample", "efficiency", "relative", "relsd(s2)", "trust", "source");
    for (int i = 0; i < r->count; i++) {
        const struct advice *a = &r->advice[i];
        const struct prediction *p = &a->prediction;
        fprintf(out,
                "%-4d %-21s %-*s %10.3g %10.3g %10.3g %8.3g %9.3g %10.3g %9.3g %10.3g %8.3g %10.3g "
                "%-11s %s%s\n",
                i + 1, a->estimator->name, width, advice_parameters(a), p->variance, p->bias,
                p->mse, p->lookups, p->steps.crossings, p->steps.placements,
                1e9 * p->seconds_per_sample, p->efficiency, a->relative, p->relsd_variance,
                advice_trust(a), a->source, a->at_bound ? ", at the search's edge" : "");
    }
    fputs("efficiency = 1 / ((variance + N bias^2) x seconds per sample), N the budget's samples; "
          "MSE = that error / N;\ncrossings, placements: of the walk through majorant segments, "
          "segment ends crossed and points placed; "
          "relsd(s2): predicted relative sd of the sample variance at the budget (trustworthy "
          "below 0.1)\n",
          out);
    if (grids)
        fputs("grid N, control, scale S: majorant grid of N^3 cells, each segment's control and "
              "majorant S times its cell's bound\n(mubar and mu_c then the rays' mean optical "
              "depths of them); grid 1: one global majorant, mubar and mu_c the constants\n",
              out);
    if (r->ranking_holds < 0)
        return;
    fprintf(out,
            "\nverification, rendered at the budget (measured +- standard error, predicted):\n");
    fprintf(out, "%-21s %9s %22s %10s %6s %18s %8s %6s %13s %9s %6s %6s %22s %10s\n", "estimator",
            "samples", "variance", "predicted", "z", "lookups", "pred.", "z", "ns/sample", "pred.",
            "ratio", "wall", "efficiency", "predicted");
    for (int i = 0; i < r->count; i++) {
        const struct advice *a = &r->advice[i];
        const struct verification *v = &a->check;
        const struct prediction *p = &a->prediction;
        if (!a->verified)
            continue;
        fprintf(out,
                "%-21s %9.0f %10.4g +- %-8.2g %10.4g %6.2f %8.4g +- %-6.2g %8.4g %6.2f %6.3g +- "
                "%-4.2g %9.3g %6.3g %6.3g %10.4g +- %-8.2g %10.4g%s\n",
                a->estimator->name, v->samples, v->error, v->error_se, p->error, v->error_z,
                v->lookups, v->lookups_se, p->lookups, v->lookups_z, 1e9 * v->seconds_per_sample,
                1e9 * v->seconds_per_sample_se, 1e9 * p->seconds_per_sample, v->seconds_ratio,
                v->wall_ratio, v->efficiency, v->efficiency_se, p->efficiency,
                v->statistical ? "" : "  (trust not established: z not a test)");
    }
    fprintf(out,
            "(variance column: variance + N bias^2 for the biased estimators, whose N bias^2 one "
            "render measures only to about the variance;\n ns/sample and ratio: the device's busy "
            "time (its launches) per sample, measured over predicted, the clock's figure, not a "
            "statistical test;\n wall: the wall clock's over predicted, the host's time between "
            "launches included)\nranking %s: %s\n",
            r->ranking_holds ? "holds within the errors" : "does NOT hold", r->ranking_note);
}

void advise_write_json(const char *path, const struct advise_report *r)
{
    FILE *file = fopen(output_temp(path), "w");
    if (!file)
        tl_runtime_error("cannot write %s", path);
    struct json_writer json;
    json_begin(&json, file);
    json_string(&json, "profile", r->profile);
    json_real(&json, "transmittance", r->transmittance);
    json_object(&json, "budget");
    json_real(&json, r->budget->in_seconds ? "seconds" : "samples", r->budget->amount);
    json_close(&json);
    if (r->device)
        json_string(&json, "device", r->device);
    json_array(&json, "estimators");
    for (int i = 0; i < r->count; i++) {
        const struct advice *a = &r->advice[i];
        const struct prediction *p = &a->prediction;
        json_object(&json, NULL);
        json_string(&json, "estimator", a->estimator->name);
        json_object(&json, "parameters");
        for (int k = 0; k < a->estimator->param_count; k++)
            json_real(&json, a->estimator->params[k].name, p->params[k]);
        if (a->on_grid) {
            json_integer(&json, "majorant_grid", a->choice.cells);
            json_string(&json, "control", advice_control(a));
            json_real(&json, "majorant_scale", a->choice.scale);
        }
        json_close(&json);
        json_integer(&json, "rank", i + 1);
        json_string(&json, "source", a->source);
        json_string(&json, "source_detail", a->source_detail);
        json_boolean(&json, "at_search_edge", a->at_bound);
        json_real(&json, "variance", p->variance);
        json_real(&json, "bias", p->bias);
        json_real(&json, "error", p->error);
        json_real(&json, "mse", p->mse);
        json_real(&json, "lookups", p->lookups);
        json_real(&json, "segment_steps", segment_steps_total(p->steps));
        json_real(&json, "crossings", p->steps.crossings);
        json_real(&json, "placements", p->steps.placements);
        json_real(&json, "seconds_per_sample", p->seconds_per_sample);
        json_real(&json, "samples", p->samples);
        json_real(&json, "efficiency", p->efficiency);
        json_real(&json, "relative_efficiency", a->relative);
        json_real(&json, "relsd_variance", p->relsd_variance);
        json_string(&json, "trust", advice_trust(a));
        json_object(&json, "cost_model");
        json_real(&json, "seconds_per_sample", a->cost.per_sample);
        json_real(&json, "seconds_per_lookup", a->cost.per_lookup);
        json_real(&json, "seconds_per_crossing", a->cost.per_crossing);
        json_real(&json, "seconds_per_placement", a->cost.per_placement);
        json_string(&json, "source", a->cost_source);
        if (a->cost_medium)
            json_string(&json, "medium", a->cost_medium);
        json_close(&json);
        if (a->verified) {
            const struct verification *v = &a->check;
            json_object(&json, "verify");
            json_real(&json, "samples", v->samples);
            json_real(&json, "seconds", v->seconds);
            json_real(&json, "mean", v->mean);
            json_real(&json, "variance", v->variance);
            json_real(&json, "variance_se", v->variance_se);
            json_real(&json, "bias", v->bias);
            json_real(&json, "bias_se", v->bias_se);
            json_real(&json, "error", v->error);
            json_real(&json, "error_se", v->error_se);
            json_real(&json, "error_z", v->error_z);
            json_real(&json, "variance_z", v->variance_z);
            json_real(&json, "bias_z", v->bias_z);
            json_real(&json, "lookups", v->lookups);
            json_real(&json, "lookups_se", v->lookups_se);
            json_real(&json, "lookups_z", v->lookups_z);
            json_real(&json, "seconds_per_sample", v->seconds_per_sample);
            json_real(&json, "seconds_per_sample_se", v->seconds_per_sample_se);
            json_real(&json, "seconds_ratio", v->seconds_ratio);
            json_real(&json, "wall_seconds", v->wall_seconds);
            json_real(&json, "wall_seconds_ratio", v->wall_ratio);
            json_real(&json, "efficiency", v->efficiency);
            json_real(&json, "efficiency_se", v->efficiency_se);
            json_real(&json, "lookup_efficiency_z", v->lookup_efficiency_z);
            json_boolean(&json, "statistical", v->statistical);
            json_close(&json);
        }
        json_close(&json);
    }
    json_close(&json);
    if (r->ranking_holds >= 0) {
        json_boolean(&json, "ranking_holds", r->ranking_holds);
        json_string(&json, "ranking_note", r->ranking_note);
    }
    json_end(&json);
    output_close_checked(file, path);
}

static void csv_number(FILE *f, double v)
{
    char text[32];
    format_shortest(text, v);
    fprintf(f, ",%s", text);
}

/* Every parameter name of the registry is a column (empty where the estimator has none). */
static int parameter_columns(const char *names[], int capacity)
{
    int n = 0;
    for (int e = 0; e < estimator_count(); e++)
        for (int k = 0; k < estimator_at(e)->param_count; k++) {
            const char *name = estimator_at(e)->params[k].name;
            int seen = 0;
            for (int i = 0; i < n; i++)
                seen |= strcmp(names[i], name) == 0;
            if (!seen && n < capacity)
                names[n++] = name;
        }
    return n;
}

void advise_write_csv(const char *path, const struct advise_report *r)
{
    FILE *f = fopen(output_temp(path), "w");
    if (!f)
        tl_runtime_error("cannot write %s", path);
    const char *names[32];
    int columns = parameter_columns(names, 32);
    fprintf(f, "# profile: %s\n# transmittance: %.17g\n# budget: %s\n", r->profile,
            r->transmittance, budget_text(r->budget));
    fputs("rank,estimator,source", f);
    for (int i = 0; i < columns; i++)
        fprintf(f, ",%s", names[i]);
    fputs(",variance,bias,error,mse,lookups,seconds_per_sample,samples,efficiency,"
          "relative_efficiency,relsd_variance,trust,majorant_grid,control,majorant_scale,"
          "segment_steps,crossings,placements,cost_per_sample,cost_per_lookup,cost_per_crossing,"
          "cost_per_placement",
          f);
    if (r->ranking_holds >= 0)
        fputs(",verify_samples,verify_error,verify_error_se,verify_lookups,verify_lookups_se,"
              "verify_seconds_per_sample,verify_efficiency,verify_efficiency_se",
              f);
    fputc('\n', f);
    for (int i = 0; i < r->count; i++) {
        const struct advice *a = &r->advice[i];
        const struct prediction *p = &a->prediction;
        fprintf(f, "%d,%s,%s", i + 1, a->estimator->name, a->source);
        for (int k = 0; k < columns; k++) {
            int index = estimator_param_index(a->estimator, names[k]);
            if (index < 0)
                fputc(',', f);
            else
                csv_number(f, p->params[index]);
        }
        double values[] = {
            p->variance,           p->bias,    p->error,      p->mse,      p->lookups,
            p->seconds_per_sample, p->samples, p->efficiency, a->relative, p->relsd_variance};
        for (size_t k = 0; k < sizeof values / sizeof values[0]; k++)
            csv_number(f, values[k]);
        fprintf(f, ",%s", advice_trust(a));
        if (a->on_grid) {
            fprintf(f, ",%d,%s", a->choice.cells, advice_control(a));
            csv_number(f, a->choice.scale);
        } else {
            fputs(",,,", f);
        }
        double costs[] = {segment_steps_total(p->steps),
                          p->steps.crossings,
                          p->steps.placements,
                          a->cost.per_sample,
                          a->cost.per_lookup,
                          a->cost.per_crossing,
                          a->cost.per_placement};
        for (size_t k = 0; k < sizeof costs / sizeof costs[0]; k++)
            csv_number(f, costs[k]);
        if (r->ranking_holds >= 0) {
            const struct verification *v = &a->check;
            double checked[] = {v->samples,    v->error,        v->error_se,
                                v->lookups,    v->lookups_se,   v->seconds_per_sample,
                                v->efficiency, v->efficiency_se};
            for (size_t k = 0; k < sizeof checked / sizeof checked[0]; k++)
                csv_number(f, checked[k]);
        }
        fputc('\n', f);
    }
    output_close_checked(f, path);
}
