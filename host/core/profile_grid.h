/* A profile's shape tabulated for quadrature: composite Gauss-Legendre nodes over [0, 1]
 * with g(z) at each (mu = scale * g). The profile's moments and the estimators' closed forms
 * integrate functions of mu on it, and running integrals int_0^z (the cost of delta tracking
 * depends on where along the ray a walk ends). */
#ifndef TL_CORE_PROFILE_GRID_H
#define TL_CORE_PROFILE_GRID_H

#define GRID_POINTS 8 /* Gauss-Legendre points per panel */

struct profile;

struct profile_grid {
    int panel_count;
    double *edges; /* panel_count + 1 */
    /* The profile's own grid only (NULL in split grids): g at each edge and just before it
     * (they differ at a table's jump), and per panel the least and largest g among its
     * edges and nodes. */
    double *g_edge, *g_before, *g_low, *g_high;
    int node_count; /* panel_count * GRID_POINTS, panel by panel */
    double *z, *weight, *g;
    double *running_g, *running_g2; /* int_0^z g and int_0^z (g / shape_unit)^2 at every node */
};

/* Panels: 512 across [0, 1] for built-ins (their edges hold z = 0.5, where the step jumps);
 * for tables every knot interval, split into pieces of at most 1/512. */
void profile_grid_build(struct profile *profile);
void profile_grid_free(struct profile_grid *grid);

/* The profile's grid, which the closed forms read through this: built again, the same to the
 * bit, where profile_grid_drop freed it. An image's rays keep theirs only while a
 * configuration is worked on (some 190 KB each: a 64x64 image's took 800 MB); a ray is one
 * configuration's, so one thread builds it. */
const struct profile_grid *profile_grid_of(const struct profile *profile);
/* Frees the grid of a profile marked grid_on_demand (an image's ray, once measured). */
void profile_grid_drop(const struct profile *profile);

/* int_0^1 f(mu(z)) dz of the scaled profile. f may have kinks where mu crosses one of the
 * break values (min(mu, b), |mu - b|): panels that cross one are split there, so the rule
 * stays exact to rounding. */
typedef double (*mu_function)(double mu, const void *data);
double profile_integrate(const struct profile *profile, mu_function f, const void *data,
                         const double *breaks, int break_count);

/* Running integrals: given values[k] = f at every node, fills running[k] = int_0^{z_k} f
 * (exact for polynomials of degree 7 on each panel) and returns int_0^1 f. */
double profile_running_integral(const struct profile *profile, const double *values,
                                double *running);

/* The profile's grid with every panel that mu crosses a break value in split there, for
 * running integrals of functions with kinks at the breaks (min(mu, mubar)); free with
 * profile_grid_free. Its running_g are not filled. */
void profile_grid_split(const struct profile *profile, const double *breaks, int break_count,
                        struct profile_grid *out);

/* profile_grid_split with breaks of their own in each majorant segment (core/profile.h):
 * breaks[per_segment * i .. per_segment * (i + 1) - 1] split the panels of segment i. */
void profile_grid_split_segments(const struct profile *profile, const double *breaks,
                                 int per_segment, struct profile_grid *out);

/* The running integrals of profile_running_integral on another grid. */
double profile_grid_running_integral(const struct profile_grid *grid, const double *values,
                                     double *running);

/* Quadrature nodes of [a, b] at the grid's resolution: every grid panel that overlaps it,
 * clipped, with its Gauss-Legendre points (so a knot or the step's jump is never inside a
 * piece). Fills mu[] and weight[] (capacity entries) and returns how many; call with
 * capacity 0 to learn the count. */
int profile_range_nodes(const struct profile *profile, double a, double b, double *mu,
                        double *weight, int capacity);

#endif
