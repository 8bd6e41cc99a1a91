#include "plane.h"

double plane_mubar(const struct plane *plane, int ix)
{
    return plane->mubar.lo + (ix + 0.5) / plane->width * (plane->mubar.hi - plane->mubar.lo);
}

double plane_mu_c(const struct plane *plane, int iy)
{
    return plane->mu_c.hi - (iy + 0.5) / plane->height * (plane->mu_c.hi - plane->mu_c.lo);
}
