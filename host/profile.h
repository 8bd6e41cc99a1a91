/* The extinction profile of a plane: which function mu(z) the kernel samples, and the
 * integrals the analytic references need. */
#ifndef TL_HOST_PROFILE_H
#define TL_HOST_PROFILE_H

#include "../kernels/tl_profile.h"

struct profile {
    char name[256]; /* built-in name, or the CSV file's path */
    tl_u32 kind;    /* TL_PROFILE_* */
    int knot_count; /* tables: knots of the unscaled shape g */
    double *knot_z, *knot_g;
    double scale; /* mu(z) = scale * g(z) */

    /* Of the scaled profile mu on [0, 1]: */
    double depth;      /* optical depth, int mu = mean of mu */
    double central[5]; /* central moments int (mu - depth)^j dz, j = 0..4 */
    double mu_min, mu_max;

    /* Of the unscaled shape g, from which the above follow for any scale: */
    double shape_depth, shape_central[5], shape_min, shape_max;
};

int profile_builtin_count(void);
const char *profile_builtin_name(int index);

/* Loads a built-in by name or a CSV file (header "z,mu", knots from z = 0 to z = 1) with
 * scale 1. Bad names and malformed files are usage errors. */
void profile_load(struct profile *profile, const char *spec);

/* Scales mu so that exp(-int mu) = transmittance; a profile of zero depth is a usage error. */
void profile_scale_to_transmittance(struct profile *profile, double transmittance);

void profile_set_scale(struct profile *profile, double scale);

/* mu(z) of the scaled profile, in double precision. */
double profile_eval(const struct profile *profile, double z);

/* The knots in float, as the kernel reads them (a dummy pair for built-ins, since OpenCL
 * buffers cannot be empty), and the tl_profile that samples this profile over them. */
struct knot_table {
    float *z, *g;
    int count;
};
struct knot_table profile_knot_table(const struct profile *profile);
void knot_table_free(struct knot_table *table);
tl_profile profile_sampler(const struct profile *profile, const struct knot_table *table);

void profile_free(struct profile *profile);

#endif
