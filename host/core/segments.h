/* A profile's majorant segments (core/profile.h) on the host: the integrals the closed forms
 * of the estimators that track them need, segment by segment. */
#ifndef TL_CORE_SEGMENTS_H
#define TL_CORE_SEGMENTS_H

#include "core/profile.h"

/* int over segment i of (mu - centre)^power. */
double segment_moment(const struct profile *p, int i, double centre, int power);

/* The least and largest mu over segment i (at its knots: mu is linear between them). */
void segment_mu_range(const struct profile *p, int i, double *lo, double *hi);

/* The majorant's optical depth sum_i rate_i (z_i+1 - z_i), and the control's. */
double segment_rate_depth(const struct profile *p);
double segment_control_depth(const struct profile *p);

/* The expected tentative collisions of a walk at the segments' rates that stops at the
 * first real collision: int rate(z) exp(-int_0^z mu) dz (the majorants bound mu). */
double segment_walk_cost(const struct profile *p);

/* Whether every segment's majorant bounds mu in it. */
int segments_bound(const struct profile *p);

#endif
