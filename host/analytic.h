/* Closed forms of residual ratio tracking on [0, 1] (estimators.md in the project notes;
 * Novak et al. 2014, Galtier et al. 2013): exact for the profile the kernel samples. */
#ifndef TL_ANALYTIC_H
#define TL_ANALYTIC_H

#include "profile.h"

struct rrt_reference {
    double mean;           /* T, for every mubar > 0 and mu_c */
    double variance;       /* T^2 expm1(S / mubar), S = int (mu - mu_c)^2 */
    double log10_variance; /* finite even where the variance overflows a double */
    double relsd_variance; /* predicted relative sd of the N-sample variance */
    double cost;           /* expected lookups per sample: mubar */
    int bounding;          /* mubar >= max |mu - mu_c| (the yellow polyline) */
    int nonnegative;       /* mubar >= max (mu - mu_c): every multiplicand >= 0 */
};

void rrt_reference_compute(const struct profile *profile, double mubar, double mu_c, double samples,
                           struct rrt_reference *out);

/* The bounding line: the smallest mubar with all multiplicands in [0, 2]. */
double rrt_bounding_mubar(const struct profile *profile, double mu_c);

#endif
