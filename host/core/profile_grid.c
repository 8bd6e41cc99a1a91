#include "core/profile_grid.h"

#include "core/fail.h"
#include "core/profile.h"
#include "core/quadrature.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { PANELS_PER_UNIT = 512, MAX_BREAK_SPLITS = 64 };

static struct gauss_rule rule(void)
{
    static struct gauss_rule r;
    if (r.points == 0)
        gauss_rule_init(&r, GRID_POINTS);
    return r;
}

static void add_panels(double *edges, int *count, double a, double b)
{
    if (!(b > a))
        return; /* a table's jump: two knots at one z */
    int pieces = (int)ceil((b - a) * PANELS_PER_UNIT);
    if (pieces < 1)
        pieces = 1;
    for (int i = 1; i <= pieces; i++)
        edges[(*count)++] = i == pieces ? b : a + (b - a) * i / pieces;
}

static double running_on_grid(const struct profile_grid *grid, const double *values,
                              double *running);

static void allocate_nodes(struct profile_grid *grid)
{
    grid->node_count = grid->panel_count * GRID_POINTS;
    size_t n = (size_t)grid->node_count;
    grid->z = malloc(n * sizeof *grid->z);
    grid->weight = malloc(n * sizeof *grid->weight);
    grid->g = malloc(n * sizeof *grid->g);
    if (!grid->z || !grid->weight || !grid->g)
        tl_runtime_error("out of memory for the profile's quadrature");
}

/* g at z of a table inside its knot interval [z_k, z_k+1], as profile_shape computes it
 * there without its search; at either end (or outside, or unknown: k < 0) profile_shape. */
static double shape_in(const struct profile *p, int k, double z)
{
    if (k < 0 || !(z > p->knot_z[k] && z < p->knot_z[k + 1]))
        return profile_shape(p, z);
    return profile_table_value(p, k, z);
}

/* The Gauss-Legendre nodes of one panel between the grid's edges, with g at each; knot: a
 * table's interval that holds the panel, or -1. */
static void fill_panel(const struct profile *p, struct profile_grid *grid, int panel, int knot)
{
    struct gauss_rule r = rule();
    double a = grid->edges[panel], b = grid->edges[panel + 1];
    double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    for (int i = 0; i < GRID_POINTS; i++) {
        int k = panel * GRID_POINTS + i;
        grid->z[k] = mid + half * r.node[i];
        grid->weight[k] = half * r.weight[i];
        grid->g[k] = shape_in(p, knot, grid->z[k]);
    }
}

/* Every panel's nodes; a table's panels in order through its knot intervals (each panel
 * lies in one: their edges hold every knot), past a jump's empty interval. */
static void fill_nodes(const struct profile *p, struct profile_grid *grid)
{
    allocate_nodes(grid);
    int table = profile_is_table(p), knot = table ? 0 : -1;
    for (int panel = 0; panel < grid->panel_count; panel++) {
        while (table && knot + 2 < p->knot_count && p->knot_z[knot + 1] <= grid->edges[panel])
            knot++;
        fill_panel(p, grid, panel, knot);
    }
}

/* g just before z: at a table's jump (two knots at z) the first knot's value, elsewhere
 * g(z) itself, which profile_shape gives from the right. */
static double shape_before(const struct profile *p, double z, double g)
{
    if (p->kind != TL_PROFILE_TABLE)
        return g;
    int lo = 0, hi = p->knot_count - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (p->knot_z[mid] < z)
            lo = mid;
        else
            hi = mid;
    }
    /* lo: the last knot below z; a jump at z has knots hi and hi + 1 there. */
    return hi + 1 < p->knot_count && p->knot_z[hi] == z && p->knot_z[hi + 1] == z ? p->knot_g[hi]
                                                                                  : g;
}

/* A table's panels: every knot interval, and for a cubic table cut again where its piece
 * turns, so that mu is monotone on every panel (a level crosses it at most once, which the
 * closed forms' search for break crossings relies on, as it does for linear tables). */
static void add_table_panels(const struct profile *p, double *edges, int *count)
{
    double turns[2];
    int turning = 0; /* the turns of the cubic piece that holds interval i */
    for (int i = 0; i + 1 < p->knot_count; i++) {
        double a = p->knot_z[i], b = p->knot_z[i + 1];
        if (p->kind == TL_PROFILE_CUBIC && i % 3 == 0)
            turning = profile_piece_turns(p, i / 3, turns);
        for (int t = 0; t < turning; t++)
            if (turns[t] > a && turns[t] < b) {
                add_panels(edges, count, a, turns[t]);
                a = turns[t];
            }
        add_panels(edges, count, a, b);
    }
}

void profile_grid_build(struct profile *p)
{
    struct profile_grid *grid = &p->grid;
    int table = profile_is_table(p);
    int capacity = 1 + PANELS_PER_UNIT + (table ? 3 * p->knot_count : 0);
    grid->edges = malloc((size_t)capacity * sizeof *grid->edges);
    if (!grid->edges)
        tl_runtime_error("out of memory for the profile's quadrature");
    int count = 0;
    grid->edges[count++] = 0.0;
    if (table)
        add_table_panels(p, grid->edges, &count);
    else
        add_panels(grid->edges, &count, 0.0, 1.0);
    grid->panel_count = count - 1;
    fill_nodes(p, grid);
    /* The closed forms look for break crossings panel by panel, once per configuration. */
    grid->g_edge = malloc((size_t)(4 * count) * sizeof *grid->g_edge);
    if (!grid->g_edge)
        tl_runtime_error("out of memory for the profile's quadrature");
    grid->g_before = grid->g_edge + count;
    grid->g_low = grid->g_before + count;
    grid->g_high = grid->g_low + count;
    for (int i = 0; i < count; i++) {
        grid->g_edge[i] = profile_shape(p, grid->edges[i]);
        grid->g_before[i] = shape_before(p, grid->edges[i], grid->g_edge[i]);
    }
    for (int panel = 0; panel < grid->panel_count; panel++) {
        double low = fmin(grid->g_edge[panel], grid->g_before[panel + 1]);
        double high = fmax(grid->g_edge[panel], grid->g_before[panel + 1]);
        for (int i = 0; i < GRID_POINTS; i++) {
            low = fmin(low, grid->g[panel * GRID_POINTS + i]);
            high = fmax(high, grid->g[panel * GRID_POINTS + i]);
        }
        grid->g_low[panel] = low;
        grid->g_high[panel] = high;
    }
    size_t n = (size_t)grid->node_count;
    grid->running_g = malloc(2 * n * sizeof *grid->running_g);
    double *squares = malloc(n * sizeof *squares);
    if (!grid->running_g || !squares)
        tl_runtime_error("out of memory for the profile's quadrature");
    grid->running_g2 = grid->running_g + n;
    for (size_t k = 0; k < n; k++)
        squares[k] = (grid->g[k] / p->shape_unit) * (grid->g[k] / p->shape_unit);
    running_on_grid(grid, grid->g, grid->running_g);
    running_on_grid(grid, squares, grid->running_g2);
    free(squares);
}

const struct profile_grid *profile_grid_of(const struct profile *p)
{
    if (!p->grid.edges) /* dropped: a ray is one configuration's, worked on by one thread */
        profile_grid_build((struct profile *)p);
    return &p->grid;
}

void profile_grid_drop(const struct profile *p)
{
    if (p->grid_on_demand)
        profile_grid_free(&((struct profile *)p)->grid);
}

void profile_grid_free(struct profile_grid *grid)
{
    free(grid->edges);
    free(grid->g_edge);
    free(grid->z);
    free(grid->weight);
    free(grid->g);
    free(grid->running_g);
    memset(grid, 0, sizeof *grid);
}

/* Where on [a, b] mu - level changes sign (it does at a's and b's values), by bisection. */
static double find_crossing(const struct profile *p, double a, double b, double level)
{
    double fa = profile_eval(p, a) - level;
    for (int i = 0; i < 200 && b - a > 1e-17 * fmax(1.0, fabs(a)); i++) {
        double m = 0.5 * (a + b), fm = profile_eval(p, m) - level;
        if ((fm < 0) == (fa < 0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

static double integrate_piece(const struct profile *p, double a, double b, mu_function f,
                              const void *data)
{
    struct gauss_rule r = rule();
    double half = 0.5 * (b - a), mid = 0.5 * (a + b), sum = 0.0;
    for (int i = 0; i < GRID_POINTS; i++)
        sum += r.weight[i] * f(profile_eval(p, mid + half * r.node[i]), data);
    return half * sum;
}

static int compare_doubles(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* The points of (a, b) where mu crosses a break, sorted: mu is sampled at the panel's ends
 * and nodes, which resolves every crossing of a table (monotone on each panel) and of the
 * smooth built-ins at 1/512 panels. */
static int panel_crossings(const struct profile *p, int panel, const double *breaks,
                           int break_count, double *at)
{
    const struct profile_grid *grid = profile_grid_of(p);
    int inside = 0; /* a break within the panel's range of mu: most panels have none */
    for (int b = 0; b < break_count; b++)
        inside |= breaks[b] >= p->scale * grid->g_low[panel] &&
                  breaks[b] <= p->scale * grid->g_high[panel];
    if (!inside)
        return 0;
    double pos[GRID_POINTS + 2], mu[GRID_POINTS + 2];
    pos[0] = grid->edges[panel];
    pos[GRID_POINTS + 1] = grid->edges[panel + 1];
    for (int i = 0; i < GRID_POINTS; i++)
        pos[i + 1] = grid->z[panel * GRID_POINTS + i];
    mu[0] = p->scale * grid->g_edge[panel];
    mu[GRID_POINTS + 1] = p->scale * grid->g_before[panel + 1];
    for (int i = 0; i < GRID_POINTS; i++)
        mu[i + 1] = p->scale * grid->g[panel * GRID_POINTS + i];
    int count = 0;
    for (int b = 0; b < break_count; b++)
        for (int i = 0; i + 1 < GRID_POINTS + 2 && count < MAX_BREAK_SPLITS; i++)
            if ((mu[i] < breaks[b]) != (mu[i + 1] < breaks[b]))
                at[count++] = find_crossing(p, pos[i], pos[i + 1], breaks[b]);
    qsort(at, (size_t)count, sizeof *at, compare_doubles);
    return count;
}

double profile_integrate(const struct profile *p, mu_function f, const void *data,
                         const double *breaks, int break_count)
{
    const struct profile_grid *grid = profile_grid_of(p);
    double total = 0.0;
    for (int panel = 0; panel < grid->panel_count; panel++) {
        double at[MAX_BREAK_SPLITS];
        int crossings = break_count ? panel_crossings(p, panel, breaks, break_count, at) : 0;
        if (crossings == 0) {
            double sum = 0.0;
            for (int i = panel * GRID_POINTS; i < (panel + 1) * GRID_POINTS; i++)
                sum += grid->weight[i] * f(p->scale * grid->g[i], data);
            total += sum;
            continue;
        }
        double a = grid->edges[panel];
        for (int c = 0; c <= crossings; c++) {
            double b = c < crossings ? at[c] : grid->edges[panel + 1];
            if (b > a)
                total += integrate_piece(p, a, b, f, data);
            a = b;
        }
    }
    return total;
}

/* The split of profile_grid_split; with per_segment set, panel by panel the break_count
 * breaks of the panel's majorant segment (panels never straddle a segment boundary). */
static void split_grid(const struct profile *p, const double *breaks, int break_count,
                       int per_segment, struct profile_grid *out)
{
    const struct profile_grid *grid = profile_grid_of(p);
    memset(out, 0, sizeof *out);
    /* Room for a few crossings, grown where there are more: an allocation for the most a
     * grid could have would be mapped and unmapped afresh for every configuration. */
    size_t capacity = (size_t)grid->panel_count + 1 + 2 * MAX_BREAK_SPLITS;
    out->edges = malloc(capacity * sizeof *out->edges);
    int *source = malloc(capacity * sizeof *source); /* the unsplit panel it copies, or -1 */
    if (!out->edges || !source)
        tl_runtime_error("out of memory for the profile's quadrature");
    int count = 0;
    out->edges[count++] = 0.0;
    for (int panel = 0, segment = 0; panel < grid->panel_count; panel++) {
        while (per_segment && segment + 1 < p->segment_count &&
               grid->edges[panel] >= p->segment_z[segment + 1])
            segment++;
        const double *own = per_segment ? breaks + (size_t)segment * break_count : breaks;
        double at[MAX_BREAK_SPLITS];
        int crossings = panel_crossings(p, panel, own, break_count, at), pieces = 0;
        if ((size_t)(count + crossings + 1) > capacity) {
            capacity = 2 * capacity + (size_t)crossings;
            out->edges = realloc(out->edges, capacity * sizeof *out->edges);
            source = realloc(source, capacity * sizeof *source);
            if (!out->edges || !source)
                tl_runtime_error("out of memory for the profile's quadrature");
        }
        for (int c = 0; c < crossings; c++)
            if (at[c] > out->edges[count - 1] && at[c] < grid->edges[panel + 1]) {
                source[count - 1] = -1;
                out->edges[count++] = at[c];
                pieces++;
            }
        source[count - 1] = pieces ? -1 : panel;
        out->edges[count++] = grid->edges[panel + 1];
    }
    out->panel_count = count - 1;
    allocate_nodes(out);
    for (int panel = 0; panel < out->panel_count; panel++) {
        if (source[panel] < 0) {
            fill_panel(p, out, panel, -1);
            continue;
        }
        /* An unsplit panel: the grid's own nodes. */
        size_t to = (size_t)panel * GRID_POINTS, from = (size_t)source[panel] * GRID_POINTS;
        memcpy(out->z + to, grid->z + from, GRID_POINTS * sizeof *out->z);
        memcpy(out->weight + to, grid->weight + from, GRID_POINTS * sizeof *out->weight);
        memcpy(out->g + to, grid->g + from, GRID_POINTS * sizeof *out->g);
    }
    free(source);
}

void profile_grid_split(const struct profile *p, const double *breaks, int break_count,
                        struct profile_grid *out)
{
    split_grid(p, breaks, break_count, 0, out);
}

void profile_grid_split_segments(const struct profile *p, const double *breaks, int per_segment,
                                 struct profile_grid *out)
{
    split_grid(p, breaks, per_segment, 1, out);
}

double profile_grid_running_integral(const struct profile_grid *grid, const double *values,
                                     double *running)
{
    return running_on_grid(grid, values, running);
}

/* S[i][j] = int_{-1}^{t_i} L_j(t) dt for the Lagrange basis L_j on the rule's nodes t. */
static const double (*integration_matrix(void))[GRID_POINTS]
{
    static double s[GRID_POINTS][GRID_POINTS];
    static int ready;
    if (ready)
        return (const double(*)[GRID_POINTS])s;
    struct gauss_rule r = rule(), fine;
    gauss_rule_init(&fine, 16);
    for (int i = 0; i < GRID_POINTS; i++) {
        double half = 0.5 * (r.node[i] + 1.0);
        for (int j = 0; j < GRID_POINTS; j++) {
            double sum = 0.0;
            for (int q = 0; q < fine.points; q++) {
                double t = -1.0 + half * (fine.node[q] + 1.0), basis = 1.0;
                for (int m = 0; m < GRID_POINTS; m++)
                    if (m != j)
                        basis *= (t - r.node[m]) / (r.node[j] - r.node[m]);
                sum += fine.weight[q] * basis;
            }
            s[i][j] = half * sum;
        }
    }
    ready = 1;
    return (const double(*)[GRID_POINTS])s;
}

double profile_running_integral(const struct profile *p, const double *values, double *running)
{
    return running_on_grid(profile_grid_of(p), values, running);
}

static double running_on_grid(const struct profile_grid *grid, const double *values,
                              double *running)
{
    const double(*s)[GRID_POINTS] = integration_matrix();
    double before = 0.0;
    for (int panel = 0; panel < grid->panel_count; panel++) {
        const double *v = values + panel * GRID_POINTS;
        double half = 0.5 * (grid->edges[panel + 1] - grid->edges[panel]), panel_sum = 0.0;
        for (int i = 0; i < GRID_POINTS; i++) {
            double partial = 0.0;
            for (int j = 0; j < GRID_POINTS; j++)
                partial += s[i][j] * v[j];
            running[panel * GRID_POINTS + i] = before + half * partial;
            panel_sum += grid->weight[panel * GRID_POINTS + i] * v[i];
        }
        before += panel_sum;
    }
    return before;
}

int profile_range_nodes(const struct profile *p, double a, double b, double *mu, double *weight,
                        int capacity)
{
    const struct profile_grid *grid = profile_grid_of(p);
    struct gauss_rule r = rule();
    /* The first panel whose right edge lies past a. */
    int lo = 0, hi = grid->panel_count - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (grid->edges[mid + 1] <= a)
            lo = mid + 1;
        else
            hi = mid;
    }
    int count = 0;
    for (int panel = lo; panel < grid->panel_count && grid->edges[panel] < b; panel++) {
        double left = fmax(a, grid->edges[panel]), right = fmin(b, grid->edges[panel + 1]);
        if (!(right > left))
            continue;
        double half = 0.5 * (right - left), mid = 0.5 * (left + right);
        for (int i = 0; i < GRID_POINTS; i++, count++) {
            if (count >= capacity)
                continue;
            mu[count] = profile_eval(p, mid + half * r.node[i]);
            weight[count] = half * r.weight[i];
        }
    }
    return count;
}
