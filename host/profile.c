#define _POSIX_C_SOURCE 200809L
#include "profile.h"

#include "fail.h"
#include "quadrature.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Built-ins with where their minimum and maximum lie, so the extrema are exact. */
static const struct {
    const char *name;
    tl_u32 kind;
    double z_of_min, z_of_max;
} builtins[] = {
    {"const", TL_PROFILE_CONST, 0.0, 0.0},         {"ramp_up", TL_PROFILE_RAMP_UP, 0.0, 1.0},
    {"ramp_down", TL_PROFILE_RAMP_DOWN, 1.0, 0.0}, {"step", TL_PROFILE_STEP, 0.0, 0.5},
    {"bump", TL_PROFILE_BUMP, 0.0, 0.5},           {"spike", TL_PROFILE_SPIKE, 1.0, 0.32},
    {"hole", TL_PROFILE_HOLE, 0.5, 0.0},           {"cos", TL_PROFILE_COS, 0.1, 0.0},
    {"expfall", TL_PROFILE_EXPFALL, 1.0, 0.0},
};

enum { BUILTIN_COUNT = sizeof builtins / sizeof builtins[0] };

/* Panels for built-in shapes: narrow enough for the spike (width 0.02) to be integrated to
 * double precision, with an edge at z = 0.5 where the step jumps. */
enum { SHAPE_PANELS = 4096, SHAPE_POINTS = 8, TABLE_POINTS = 4 };

int profile_builtin_count(void)
{
    return BUILTIN_COUNT;
}

const char *profile_builtin_name(int index)
{
    return builtins[index].name;
}

static double shape_eval(const struct profile *p, double z)
{
    if (p->kind != TL_PROFILE_TABLE)
        return tl_shape_double(p->kind, z);
    int lo = 0, hi = p->knot_count - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (p->knot_z[mid] <= z)
            lo = mid;
        else
            hi = mid;
    }
    double t = (z - p->knot_z[lo]) / (p->knot_z[lo + 1] - p->knot_z[lo]);
    return p->knot_g[lo] + t * (p->knot_g[lo + 1] - p->knot_g[lo]);
}

double profile_eval(const struct profile *profile, double z)
{
    return profile->scale * shape_eval(profile, z);
}

/* int_a^b (g(z) - centre)^power dz with the given rule. */
static double integrate_panel(const struct profile *p, const struct gauss_rule *rule, double a,
                              double b, double centre, int power)
{
    double half = 0.5 * (b - a), mid = 0.5 * (a + b), sum = 0.0;
    for (int i = 0; i < rule->points; i++) {
        double g = shape_eval(p, mid + half * rule->node[i]) - centre;
        double term = 1.0;
        for (int k = 0; k < power; k++)
            term *= g;
        sum += rule->weight[i] * term;
    }
    return half * sum;
}

/* int_0^1 (g - centre)^power: per knot interval for tables (exact: the integrand is a
 * polynomial of degree <= 4 there), over fine panels for built-ins. */
static double integrate_shape(const struct profile *p, double centre, int power)
{
    struct gauss_rule rule;
    double sum = 0.0;
    if (p->kind == TL_PROFILE_TABLE) {
        gauss_rule_init(&rule, TABLE_POINTS);
        for (int i = 0; i + 1 < p->knot_count; i++)
            sum += integrate_panel(p, &rule, p->knot_z[i], p->knot_z[i + 1], centre, power);
    } else {
        gauss_rule_init(&rule, SHAPE_POINTS);
        for (int i = 0; i < SHAPE_PANELS; i++)
            sum += integrate_panel(p, &rule, (double)i / SHAPE_PANELS,
                                   (double)(i + 1) / SHAPE_PANELS, centre, power);
    }
    return sum;
}

static void measure_shape(struct profile *p)
{
    p->shape_depth = integrate_shape(p, 0.0, 1);
    p->shape_central[0] = 1.0;
    p->shape_central[1] = 0.0;
    for (int j = 2; j <= 4; j++)
        p->shape_central[j] = integrate_shape(p, p->shape_depth, j);
}

void profile_set_scale(struct profile *p, double scale)
{
    p->scale = scale;
    p->depth = scale * p->shape_depth;
    double power = 1.0;
    for (int j = 0; j <= 4; j++, power *= scale)
        p->central[j] = power * p->shape_central[j];
    p->mu_min = scale * p->shape_min;
    p->mu_max = scale * p->shape_max;
}

void profile_scale_to_transmittance(struct profile *p, double transmittance)
{
    if (!(p->shape_depth > 0.0))
        tl_usage_error("profile %s has zero optical depth, so no scale gives transmittance %g; "
                       "use --transmittance none or a profile with some extinction",
                       p->name, transmittance);
    profile_set_scale(p, -log(transmittance) / p->shape_depth);
}

/* ---- CSV tables ---- */

static char *trim(char *text)
{
    while (isspace((unsigned char)*text))
        text++;
    char *end = text + strlen(text);
    while (end > text && isspace((unsigned char)end[-1]))
        *--end = '\0';
    return text;
}

static int parse_number(const char *text, double *value)
{
    char *end;
    errno = 0;
    *value = strtod(text, &end);
    return end != text && *end == '\0' && errno != ERANGE;
}

static void add_knot(struct profile *p, int *capacity, double z, double g)
{
    if (p->knot_count == *capacity) {
        *capacity = *capacity ? 2 * *capacity : 64;
        p->knot_z = realloc(p->knot_z, (size_t)*capacity * sizeof *p->knot_z);
        p->knot_g = realloc(p->knot_g, (size_t)*capacity * sizeof *p->knot_g);
        if (!p->knot_z || !p->knot_g)
            tl_runtime_error("out of memory reading %s", p->name);
    }
    p->knot_z[p->knot_count] = z;
    p->knot_g[p->knot_count] = g;
    p->knot_count++;
}

static void parse_knot_line(struct profile *p, int *capacity, char *line, int line_number)
{
    const char *path = p->name;
    char *comma = strchr(line, ',');
    if (!comma || strchr(comma + 1, ','))
        tl_usage_error("%s:%d: expected two numbers 'z,mu', got '%s'", path, line_number, line);
    *comma = '\0';
    double z, mu;
    if (!parse_number(trim(line), &z) || !parse_number(trim(comma + 1), &mu))
        tl_usage_error("%s:%d: 'z,mu' must be two numbers, got '%s,%s'", path, line_number,
                       trim(line), trim(comma + 1));
    if (!isfinite(z) || z < 0.0 || z > 1.0)
        tl_usage_error("%s:%d: z = %s lies outside [0, 1]", path, line_number, trim(line));
    if (!isfinite(mu) || mu < 0.0)
        tl_usage_error("%s:%d: mu = %g must be finite and >= 0", path, line_number, mu);
    if (p->knot_count > 0 && !(z > p->knot_z[p->knot_count - 1]))
        tl_usage_error("%s:%d: z = %g does not increase (previous knot z = %g)", path, line_number,
                       z, p->knot_z[p->knot_count - 1]);
    add_knot(p, capacity, z, mu);
}

static void check_knot_span(const struct profile *p)
{
    if (p->knot_count < 2)
        tl_usage_error("%s: needs at least two knots 'z,mu' after the header, found %d", p->name,
                       p->knot_count);
    if (p->knot_z[0] != 0.0 || p->knot_z[p->knot_count - 1] != 1.0)
        tl_usage_error("%s: knots must run from z = 0 to z = 1, found %g to %g", p->name,
                       p->knot_z[0], p->knot_z[p->knot_count - 1]);
}

static void read_table(struct profile *p, const char *path)
{
    struct stat info;
    if (stat(path, &info) == 0 && S_ISDIR(info.st_mode))
        tl_usage_error("cannot read profile %s: it is a directory; give a CSV file", path);
    FILE *file = fopen(path, "r");
    if (!file)
        tl_usage_error("cannot read profile %s: %s", path, strerror(errno));
    snprintf(p->name, sizeof p->name, "%s", path);
    p->kind = TL_PROFILE_TABLE;

    char line[1024];
    int line_number = 0, capacity = 0, seen_header = 0;
    while (fgets(line, sizeof line, file)) {
        line_number++;
        if (!strchr(line, '\n') && !feof(file))
            tl_usage_error("%s:%d: line longer than %zu characters", path, line_number,
                           sizeof line - 2);
        char *text = trim(line);
        if (text[0] == '\0' || text[0] == '#')
            continue;
        if (!seen_header) {
            if (strcmp(text, "z,mu") != 0)
                tl_usage_error("%s:%d: the first line must be the header 'z,mu', got '%s'", path,
                               line_number, text);
            seen_header = 1;
            continue;
        }
        parse_knot_line(p, &capacity, text, line_number);
    }
    int read_error = ferror(file);
    fclose(file);
    if (read_error)
        tl_usage_error("cannot read profile %s: read error", path);
    if (!seen_header)
        tl_usage_error("%s: empty file; expected the header 'z,mu' and knots", path);
    check_knot_span(p);

    p->shape_min = p->shape_max = p->knot_g[0];
    for (int i = 1; i < p->knot_count; i++) {
        p->shape_min = fmin(p->shape_min, p->knot_g[i]);
        p->shape_max = fmax(p->shape_max, p->knot_g[i]);
    }
}

static int find_builtin(const char *name)
{
    for (int i = 0; i < BUILTIN_COUNT; i++)
        if (strcmp(builtins[i].name, name) == 0)
            return i;
    return -1;
}

static int looks_like_path(const char *spec)
{
    return strchr(spec, '/') || strchr(spec, '.');
}

void profile_load(struct profile *p, const char *spec)
{
    memset(p, 0, sizeof *p);
    int index = find_builtin(spec);
    if (index >= 0) {
        snprintf(p->name, sizeof p->name, "%s", spec);
        p->kind = builtins[index].kind;
        p->shape_min = tl_shape_double(p->kind, builtins[index].z_of_min);
        p->shape_max = tl_shape_double(p->kind, builtins[index].z_of_max);
    } else if (looks_like_path(spec)) {
        read_table(p, spec);
    } else {
        tl_usage_error("unknown profile '%s': use const, ramp_up, ramp_down, step, bump, "
                       "spike, hole, cos, expfall or a CSV file with header 'z,mu'",
                       spec);
    }
    measure_shape(p);
    profile_set_scale(p, 1.0);
}

struct knot_table profile_knot_table(const struct profile *profile)
{
    struct knot_table t;
    t.count = profile->kind == TL_PROFILE_TABLE ? profile->knot_count : 2;
    t.z = calloc((size_t)t.count, sizeof *t.z);
    t.g = calloc((size_t)t.count, sizeof *t.g);
    if (!t.z || !t.g)
        tl_runtime_error("out of memory");
    for (int i = 0; profile->kind == TL_PROFILE_TABLE && i < t.count; i++) {
        t.z[i] = (float)profile->knot_z[i];
        t.g[i] = (float)profile->knot_g[i];
    }
    return t;
}

void knot_table_free(struct knot_table *table)
{
    free(table->z);
    free(table->g);
    table->z = table->g = NULL;
}

tl_profile profile_sampler(const struct profile *profile, const struct knot_table *table)
{
    tl_profile sampler = {profile->kind, (tl_u32)table->count, (float)profile->scale, table->z,
                          table->g};
    return sampler;
}

void profile_free(struct profile *p)
{
    free(p->knot_z);
    free(p->knot_g);
    p->knot_z = p->knot_g = NULL;
}
