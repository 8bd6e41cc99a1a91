/* The kernel's table lookup (kernels/tl_profile.h, tl_table_eval) finds the knot interval by
 * a guess from even spacing, checked, else by binary search. Either way it must be the
 * interval a plain scan finds (the largest lo below the last knot with z_lo <= z), so that
 * the value is the same bit for bit: on even, nearly even and uneven knots, at random points
 * and exactly at every knot and at both ends. */
#include "check.h"

#include "core/profile.h"

#include <stdint.h>
#include <stdlib.h>

static uint64_t state = 0x2545f4914f6cdd1du;

static double uniform(void)
{
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return (double)(state >> 11) * 0x1p-53;
}

static tl_real scanned(const tl_profile *p, tl_real z)
{
    tl_u32 lo = 0;
    while (lo + 2u < p->knot_count && p->knot_z[lo + 1u] <= z)
        lo++;
    tl_real z0 = p->knot_z[lo], z1 = p->knot_z[lo + 1];
    tl_real t = (z - z0) / (z1 - z0);
    return p->knot_g[lo] + t * (p->knot_g[lo + 1] - p->knot_g[lo]);
}

/* Knots from 0 to 1: even ones moved by up to jitter / 2 of their spacing, or (jitter < 0)
 * at cumulative random gaps. */
static void check_table(tl_u32 count, double jitter, const char *what)
{
    tl_real *z = malloc(2 * count * sizeof *z), *g = z + count;
    double *gap = malloc(count * sizeof *gap), total = 0.0, sum = 0.0;
    for (tl_u32 i = 0; i < count; i++)
        total += gap[i] = i ? 0.05 + uniform() * uniform() * 10.0 : 0.0;
    for (tl_u32 i = 0; i < count; i++) {
        double even = (double)i / (double)(count - 1);
        double offset = i > 0 && i + 1 < count ? jitter * (uniform() - 0.5) / (count - 1) : 0.0;
        sum += gap[i];
        z[i] = (tl_real)(i + 1 == count ? 1.0 : jitter < 0.0 ? sum / total : even + offset);
        g[i] = (tl_real)uniform();
    }
    free(gap);
    tl_profile p = {.kind = TL_PROFILE_TABLE,
                    .knot_count = count,
                    .scale = (tl_real)1,
                    .knot_z = z,
                    .knot_g = g};
    int wrong = 0;
    for (int k = 0; k < 20000; k++) {
        tl_real at = (tl_real)uniform();
        wrong += tl_table_eval(&p, at) != scanned(&p, at);
    }
    for (tl_u32 i = 0; i < count; i++)
        wrong += tl_table_eval(&p, z[i]) != scanned(&p, z[i]);
    CHECK(wrong == 0, "%s (%u knots): %d lookups differ from the scan", what, count, wrong);
    free(z);
}

int main(void)
{
    tl_u32 counts[] = {2, 3, 66, 1001, 20001};
    for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++) {
        check_table(counts[c], 0.0, "even");
        check_table(counts[c], 1e-3, "nearly even");
        check_table(counts[c], 0.9, "jittered");
        check_table(counts[c], -1.0, "uneven");
    }
    return check_summary();
}
