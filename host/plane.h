/* The plane of configurations: mubar (the free-path-sampling coefficient) left to right,
 * mu_c (the control extinction) growing upwards, one configuration per pixel centre. */
#ifndef TL_PLANE_H
#define TL_PLANE_H

struct axis_range {
    double lo, hi;
};

struct plane {
    int width, height;
    struct axis_range mubar, mu_c;
};

/* mubar = LO + (ix + 0.5) / W * (HI - LO) */
double plane_mubar(const struct plane *plane, int ix);

/* mu_c = HI - (iy + 0.5) / H * (HI - LO): row 0 is the top, the largest mu_c */
double plane_mu_c(const struct plane *plane, int iy);

static inline int plane_size(const struct plane *plane)
{
    return plane->width * plane->height;
}

#endif
