#define _POSIX_C_SOURCE 200809L
#include "core/profile.h"

#include "core/fail.h"
#include "core/fnv.h"
#include "core/segments.h"
#include "core/text.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Built-ins with where their minimum and maximum lie, so the extrema are exact, and their
 * shape g(z) as the outputs' metadata states it (kernels/tl_profile.h computes it). */
static const struct {
    const char *name;
    tl_u32 kind;
    double z_of_min, z_of_max;
    const char *shape;
} builtins[] = {
    {"const", TL_PROFILE_CONST, 0.0, 0.0, "1"},
    {"ramp_up", TL_PROFILE_RAMP_UP, 0.0, 1.0, "z"},
    {"ramp_down", TL_PROFILE_RAMP_DOWN, 1.0, 0.0, "1 - z"},
    {"step", TL_PROFILE_STEP, 0.0, 0.5, "0.25 for z < 0.5, else 1"},
    {"bump", TL_PROFILE_BUMP, 0.0, 0.5, "0.1 + exp(-0.5 ((z - 0.5) / 0.1)^2)"},
    {"spike", TL_PROFILE_SPIKE, 1.0, 0.32, "0.05 + exp(-0.5 ((z - 0.32) / 0.02)^2)"},
    {"hole", TL_PROFILE_HOLE, 0.5, 0.0, "1 - 0.9 exp(-0.5 ((z - 0.5) / 0.1)^2)"},
    {"cos", TL_PROFILE_COS, 0.1, 0.0, "1 + 0.9 cos(10 pi z)"},
    {"expfall", TL_PROFILE_EXPFALL, 1.0, 0.0, "exp(-5 z)"},
};

enum { BUILTIN_COUNT = sizeof builtins / sizeof builtins[0] };

/* A profile file larger than this is not a table anyone writes by hand or script. */
enum { MAX_PROFILE_BYTES = 64 << 20 };

int profile_builtin_count(void)
{
    return BUILTIN_COUNT;
}

const char *profile_builtin_name(int index)
{
    return builtins[index].name;
}

const char *profile_shape_formula(const struct profile *p)
{
    for (int i = 0; i < BUILTIN_COUNT; i++)
        if (!profile_is_table(p) && builtins[i].kind == p->kind)
            return builtins[i].shape;
    return NULL;
}

const char *profile_builtin_names(void)
{
    static char names[256];
    if (!names[0])
        for (int i = 0; i < BUILTIN_COUNT; i++)
            snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "",
                     builtins[i].name);
    return names;
}

int profile_is_table(const struct profile *p)
{
    return p->kind == TL_PROFILE_TABLE || p->kind == TL_PROFILE_CUBIC;
}

/* A cubic's piece of knot interval k: the piece's first knot. */
static int piece_start(int interval)
{
    return interval - interval % 3;
}

double profile_table_value(const struct profile *p, int interval, double z)
{
    if (p->kind != TL_PROFILE_CUBIC) {
        double t = (z - p->knot_z[interval]) / (p->knot_z[interval + 1] - p->knot_z[interval]);
        return p->knot_g[interval] + t * (p->knot_g[interval + 1] - p->knot_g[interval]);
    }
    int first = piece_start(interval);
    const double *b = p->knot_g + first;
    double z0 = p->knot_z[first], w = (z - z0) / (p->knot_z[first + 3] - z0), v = 1.0 - w;
    return v * v * (v * b[0] + 3.0 * w * b[1]) + w * w * (3.0 * v * b[2] + w * b[3]);
}

double profile_shape(const struct profile *p, double z)
{
    if (!profile_is_table(p))
        return tl_shape_double(p->kind, z);
    /* The interval (a cubic's piece) with knot_z[lo] <= z, the last one up to 1. */
    int stride = p->kind == TL_PROFILE_CUBIC ? 3 : 1;
    int lo = 0, hi = (p->knot_count - 1) / stride;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (p->knot_z[stride * mid] <= z)
            lo = mid;
        else
            hi = mid;
    }
    return profile_table_value(p, stride * lo, z);
}

int profile_piece_turns(const struct profile *p, int piece, double turns[2])
{
    /* B'(w) is proportional to d0 (1 - w)^2 + 2 d1 (1 - w) w + d2 w^2, d_i the control
     * polygon's steps: a w^2 + 2 b w + c with a = d0 - 2 d1 + d2, b = d1 - d0, c = d0. */
    const double *g = p->knot_g + 3 * piece;
    double d0 = g[1] - g[0], d1 = g[2] - g[1], d2 = g[3] - g[2];
    double a = d0 - 2.0 * d1 + d2, b = d1 - d0, c = d0, w[2];
    int roots = 0;
    if (a == 0.0) {
        if (b != 0.0)
            w[roots++] = -c / (2.0 * b);
    } else {
        double discriminant = b * b - a * c;
        if (discriminant > 0.0) {
            /* The stable pair: q = -(b + sign(b) sqrt), roots q / a and c / q. */
            double q = -(b + copysign(sqrt(discriminant), b));
            w[roots++] = q / a;
            if (q != 0.0)
                w[roots++] = c / q;
        }
    }
    double z0 = p->knot_z[3 * piece], span = p->knot_z[3 * piece + 3] - z0;
    int inside = 0;
    for (int i = 0; i < roots; i++)
        if (w[i] > 0.0 && w[i] < 1.0)
            turns[inside++] = z0 + w[i] * span;
    if (inside == 2 && turns[1] < turns[0]) {
        double swap = turns[0];
        turns[0] = turns[1];
        turns[1] = swap;
    }
    return inside;
}

void profile_piece_range(const struct profile *p, int piece, double *lo, double *hi)
{
    const double *g = p->knot_g + 3 * piece;
    *lo = fmin(g[0], g[3]);
    *hi = fmax(g[0], g[3]);
    double turns[2];
    int count = profile_piece_turns(p, piece, turns);
    for (int i = 0; i < count; i++) {
        double value = profile_table_value(p, 3 * piece, turns[i]);
        *lo = fmin(*lo, value);
        *hi = fmax(*hi, value);
    }
    /* The cubic lies in its control points' hull: rounding never takes it outside. */
    *lo = fmax(*lo, fmin(fmin(g[0], g[1]), fmin(g[2], g[3])));
    *hi = fmin(*hi, fmax(fmax(g[0], g[1]), fmax(g[2], g[3])));
}

double profile_eval(const struct profile *profile, double z)
{
    return profile->scale * profile_shape(profile, z);
}

/* A power of two within a factor 2 of the shape's maximum (1 for maxima in [1, 2), as every
 * built-in has): dividing by it is exact, so the moments of g / unit are those of g scaled
 * exactly, wherever those are in range. */
static double shape_unit(double shape_max)
{
    int exponent;
    frexp(shape_max, &exponent);
    return shape_max > 0.0 && isfinite(shape_max) ? ldexp(1.0, exponent - 1) : 1.0;
}

/* The shape's depth and central moments (those of g / shape_unit), from the quadrature grid:
 * exact per knot interval for tables (the integrands are polynomials of degree <= 4 there,
 * <= 12 for cubic ones, and the grid's rule is exact to degree 15). */
static void measure_shape(struct profile *p)
{
    const struct profile_grid *grid = profile_grid_of(p);
    double unit = p->shape_unit, depth = 0.0;
    for (int k = 0; k < grid->node_count; k++)
        depth += grid->weight[k] * (grid->g[k] / unit);
    double central[5] = {1.0, 0.0, 0.0, 0.0, 0.0};
    for (int k = 0; k < grid->node_count; k++) {
        double d = grid->g[k] / unit - depth, power = d * d;
        for (int j = 2; j <= 4; j++, power *= d)
            central[j] += grid->weight[k] * power;
    }
    p->shape_depth = depth * unit;
    memcpy(p->shape_central, central, sizeof central);
}

void profile_set_scale(struct profile *p, double scale)
{
    p->scale = scale;
    p->unit_scale = scale * p->shape_unit;
    p->depth = scale * p->shape_depth;
    double power = 1.0;
    for (int j = 0; j <= 4; j++, power *= p->unit_scale)
        p->central[j] = power * p->shape_central[j];
    p->mu_min = scale * p->shape_min;
    p->mu_max = scale * p->shape_max;
    if (p->segment_count)
        segments_measure(p);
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

/* Little-endian bytes of a double, so the hash is the same on every machine. */
static uint64_t hash_double(uint64_t hash, double value)
{
    uint64_t bits;
    memcpy(&bits, &value, sizeof bits);
    unsigned char bytes[8];
    for (int i = 0; i < 8; i++)
        bytes[i] = (unsigned char)(bits >> (8 * i));
    return fnv1a(hash, bytes, sizeof bytes);
}

static char *trim(char *text)
{
    while (*text == ' ' || *text == '\t' || *text == '\r')
        text++;
    char *end = text + strlen(text);
    while (end > text && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r'))
        *--end = '\0';
    return text;
}

/* A number, or a message saying what is wrong with it. Values too small for a double read
 * as the nearest one (a denormal or 0); values too large are refused. */
static const char *parse_number(const char *text, double *value)
{
    char *end;
    errno = 0;
    *value = strtod(text, &end);
    if (end == text || *end != '\0')
        return "is not a number";
    if (errno == ERANGE && fabs(*value) > 1.0)
        return "is beyond the double range";
    if (!isfinite(*value))
        return "is not finite";
    return NULL;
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

/* Why a knot at z cannot follow the table's knots so far, or NULL: z never decreases, and a
 * z given twice is a jump (mu takes the second value from there on), once per z. */
static const char *knot_order_problem(const double *knots, int n, double z)
{
    if (n == 0 || z > knots[n - 1])
        return NULL;
    if (z < knots[n - 1])
        return "does not increase";
    return n >= 2 && knots[n - 2] == z ? "comes a third time (a jump is two knots at one z)" : NULL;
}

int profile_knots_in_order(const double *z, int count)
{
    for (int i = 1; i < count; i++)
        if (knot_order_problem(z, i, z[i]))
            return 0;
    return count >= 2 && z[0] == 0.0 && z[count - 1] == 1.0 && z[1] > 0.0 && z[count - 2] < 1.0;
}

static void parse_knot_line(struct profile *p, int *capacity, char *line, int line_number)
{
    char where[300];
    snprintf(where, sizeof where, "%s:%d", text_quoted(p->name), line_number);
    char *comma = strchr(line, ',');
    if (!comma || strchr(comma + 1, ','))
        tl_usage_error("%s: expected two numbers 'z,mu', got '%s'", where, text_quoted(line));
    *comma = '\0';
    char *z_text = trim(line), *mu_text = trim(comma + 1);
    double z, mu;
    const char *problem = parse_number(z_text, &z);
    if (problem)
        tl_usage_error("%s: z '%s' %s", where, text_quoted(z_text), problem);
    problem = parse_number(mu_text, &mu);
    if (problem)
        tl_usage_error("%s: mu '%s' %s", where, text_quoted(mu_text), problem);
    if (z < 0.0 || z > 1.0)
        tl_usage_error("%s: z = %s lies outside [0, 1]", where, text_quoted(z_text));
    if (mu < 0.0)
        tl_usage_error("%s: mu = %s must be >= 0", where, text_quoted(mu_text));
    const char *order = knot_order_problem(p->knot_z, p->knot_count, z);
    if (order)
        tl_usage_error("%s: z = %s %s (previous knot z = %.17g)", where, text_quoted(z_text), order,
                       p->knot_z[p->knot_count - 1]);
    add_knot(p, capacity, z, mu);
}

static void check_knot_span(const struct profile *p)
{
    const char *name = text_quoted(p->name);
    if (p->knot_count < 2)
        tl_usage_error("%s: needs at least two knots 'z,mu' after the header, found %d", name,
                       p->knot_count);
    if (p->knot_z[0] != 0.0 || p->knot_z[p->knot_count - 1] != 1.0)
        tl_usage_error("%s: knots must run from z = 0 to z = 1, found %s to %s", name,
                       text_number(p->knot_z[0]), text_number(p->knot_z[p->knot_count - 1]));
    if (p->knot_z[1] == 0.0 || p->knot_z[p->knot_count - 2] == 1.0)
        tl_usage_error("%s: a jump (two knots at one z) at z = %s: jumps must lie inside (0, 1)",
                       name, p->knot_z[1] == 0.0 ? "0" : "1");
}

/* The whole file, NUL-terminated. Only regular files: a FIFO or a device could block or
 * never end. */
static char *read_profile_file(const char *path, size_t *size)
{
    const char *name = text_quoted(path);
    int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0)
        tl_usage_error("cannot read profile %s: %s", name, strerror(errno));
    struct stat info;
    if (fstat(fd, &info) != 0)
        tl_runtime_error("cannot read profile %s: %s", name, strerror(errno));
    if (!S_ISREG(info.st_mode)) {
        close(fd);
        tl_usage_error("cannot read profile %s: it is %s, not a regular file; give a CSV file",
                       name, S_ISDIR(info.st_mode) ? "a directory" : "a special file");
    }
    if (info.st_size > MAX_PROFILE_BYTES) {
        close(fd);
        tl_usage_error("profile %s has %lld bytes, more than the %d a knot table may have", name,
                       (long long)info.st_size, MAX_PROFILE_BYTES);
    }
    char *text = malloc((size_t)info.st_size + 1);
    if (!text)
        tl_runtime_error("out of memory reading %s", name);
    size_t done = 0;
    while (done < (size_t)info.st_size) {
        ssize_t got = read(fd, text + done, (size_t)info.st_size - done);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            break;
        done += (size_t)got;
    }
    close(fd);
    text[done] = '\0';
    *size = done;
    return text;
}

static void finish_table(struct profile *p);

static void read_table(struct profile *p, const char *path)
{
    snprintf(p->name, sizeof p->name, "%s", path);
    p->kind = TL_PROFILE_TABLE;
    size_t size;
    char *text = read_profile_file(path, &size);
    const char *name = text_quoted(path);
    if (memchr(text, '\0', size))
        tl_usage_error("%s: contains a NUL byte, so it is not a text file; give a CSV file", name);
    char *line = text;
    if (strncmp(line, "\xEF\xBB\xBF", 3) == 0)
        line += 3; /* a UTF-8 byte order mark, as some spreadsheets write */
    int line_number = 0, capacity = 0, seen_header = 0;
    while (*line) {
        char *next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        else
            next = line + strlen(line);
        line_number++;
        char *content = trim(line);
        if (content[0] == '\0' || content[0] == '#') {
            line = next;
            continue;
        }
        if (!seen_header) {
            if (strcmp(content, "z,mu") != 0)
                tl_usage_error("%s:%d: the first line must be the header 'z,mu', got '%s'", name,
                               line_number, text_quoted(content));
            seen_header = 1;
        } else {
            parse_knot_line(p, &capacity, content, line_number);
        }
        line = next;
    }
    free(text);
    if (!seen_header)
        tl_usage_error("%s: empty file; expected the header 'z,mu' and knots", name);
    finish_table(p);
}

/* Span, extrema and hash of a table's knots: a linear table's extremes are knots, a cubic
 * one's are its pieces' (the kind joins a cubic table's hash, so that the same knots read as
 * a control polygon tell apart). */
static void finish_table(struct profile *p)
{
    check_knot_span(p);
    p->shape_min = p->shape_max = p->knot_g[0];
    p->hash = p->kind == TL_PROFILE_CUBIC ? fnv1a(FNV1A_OFFSET, "cubic", 5) : FNV1A_OFFSET;
    for (int i = 0; i < p->knot_count; i++) {
        if (p->kind != TL_PROFILE_CUBIC) {
            p->shape_min = fmin(p->shape_min, p->knot_g[i]);
            p->shape_max = fmax(p->shape_max, p->knot_g[i]);
        }
        p->hash = hash_double(hash_double(p->hash, p->knot_z[i]), p->knot_g[i]);
    }
    for (int piece = 0; p->kind == TL_PROFILE_CUBIC && 3 * piece + 1 < p->knot_count; piece++) {
        double lo, hi;
        profile_piece_range(p, piece, &lo, &hi);
        p->shape_min = fmin(p->shape_min, lo);
        p->shape_max = fmax(p->shape_max, hi);
    }
    p->shape_unit = shape_unit(p->shape_max);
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
        p->hash = fnv1a(FNV1A_OFFSET, spec, strlen(spec));
        p->shape_unit = shape_unit(p->shape_max);
    } else if (looks_like_path(spec)) {
        read_table(p, spec);
    } else {
        enum { COUNT = sizeof builtins / sizeof builtins[0] };
        const char *names[COUNT];
        for (int i = 0; i < COUNT; i++)
            names[i] = builtins[i].name;
        const char *near = closest_word(spec, names, COUNT);
        char hint[64] = "";
        if (near)
            snprintf(hint, sizeof hint, " (did you mean '%s'?)", near);
        tl_usage_error("unknown profile '%s'%s: use %s or a CSV file with header 'z,mu'",
                       text_quoted(spec), hint, profile_builtin_names());
    }
    profile_grid_build(p);
    measure_shape(p);
    profile_set_scale(p, 1.0);
}

void profile_from_table(struct profile *p, tl_u32 kind, const char *name, const double *z,
                        const double *g, int count)
{
    memset(p, 0, sizeof *p);
    snprintf(p->name, sizeof p->name, "%s", name);
    p->kind = kind;
    int cubic = kind == TL_PROFILE_CUBIC;
    if (cubic && (count < 4 || (count - 1) % 3 != 0))
        tl_usage_error("%s: a cubic table's %d knots are no pieces' control points (3m + 1 of "
                       "them)",
                       text_quoted(name), count);
    int capacity = 0;
    for (int i = 0; i < count; i++) {
        if (!(z[i] >= 0.0 && z[i] <= 1.0 && g[i] >= 0.0 && isfinite(g[i])) ||
            knot_order_problem(p->knot_z, p->knot_count, z[i]) ||
            (cubic && i > 0 && !(z[i] > z[i - 1])))
            tl_usage_error("%s: knot %d (z %g, mu %g) is not valid", text_quoted(name), i + 1, z[i],
                           g[i]);
        add_knot(p, &capacity, z[i], g[i]);
    }
    finish_table(p);
    profile_grid_build(p);
    measure_shape(p);
    profile_set_scale(p, 1.0);
}

void profile_from_knots(struct profile *p, const char *name, const double *z, const double *g,
                        int count)
{
    profile_from_table(p, TL_PROFILE_TABLE, name, z, g, count);
}

void *profile_kernel_data(const struct profile *p, int double_precision, int grid_lookup,
                          int *values, int *knots)
{
    static const double dummy_z[2] = {0.0, 1.0}, dummy_g[2] = {1.0, 1.0};
    int table = profile_is_table(p);
    int count = grid_lookup ? 3 : table ? p->knot_count : 2, m = p->segment_count;
    const double *z = grid_lookup ? p->line.origin : table ? p->knot_z : dummy_z;
    const double *g = grid_lookup ? p->line.direction : table ? p->knot_g : dummy_g;
    double scale = grid_lookup ? p->scale * p->line.unit : p->scale;
    size_t element = double_precision ? sizeof(double) : sizeof(float);
    int total = 1 + 2 * count + (m ? 3 * m + 1 : 0);
    unsigned char *buffer = malloc((size_t)total * element);
    if (!buffer)
        tl_runtime_error("out of memory for the profile's %d knots", count);
    /* tl_profile.h's layout: scale, knots' z, knots' g, then the segments' boundaries,
     * majorants and controls. */
    const struct {
        const double *values;
        int count;
    } runs[] = {{&scale, 1},          {z, count},
                {g, count},           {p->segment_z, m ? m + 1 : 0},
                {p->segment_rate, m}, {p->segment_control, m}};
    int at = 0;
    for (size_t r = 0; r < sizeof runs / sizeof runs[0]; r++)
        for (int i = 0; i < runs[r].count; i++, at++) {
            if (double_precision)
                ((double *)buffer)[at] = runs[r].values[i];
            else
                ((float *)buffer)[at] = (float)runs[r].values[i];
        }
    *values = total;
    *knots = count;
    return buffer;
}

void profile_set_segments(struct profile *p, int count, const double *z, const double *rate,
                          const double *control)
{
    p->segment_z = malloc((size_t)((3 + SEGMENT_STATS) * count + 1) * sizeof *p->segment_z);
    if (!p->segment_z)
        tl_runtime_error("out of memory for %d majorant segments", count);
    p->segment_rate = p->segment_z + count + 1;
    p->segment_control = p->segment_rate + count;
    p->segment_stats = p->segment_control + count;
    memcpy(p->segment_z, z, (size_t)(count + 1) * sizeof *z);
    memcpy(p->segment_rate, rate, (size_t)count * sizeof *rate);
    memcpy(p->segment_control, control, (size_t)count * sizeof *control);
    p->segment_count = count;
    segments_measure(p);
}

void profile_free(struct profile *p)
{
    free(p->knot_z);
    free(p->knot_g);
    free(p->segment_z);
    p->knot_z = p->knot_g = p->segment_z = p->segment_rate = p->segment_control = NULL;
    p->segment_stats = NULL;
    p->segment_count = 0;
    profile_grid_free(&p->grid);
}
