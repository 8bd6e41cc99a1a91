/* Majorant grids and their DDA, for both filters (trilinear and the nearest voxel): at
 * millions of random points along random rays no mu lies above its segment's majorant or
 * below its minorant; the segments tile the ray's part in the support in order; each cell's
 * mean is the exact mean of mu over the cell; bad grid sizes are refused. */
#include "check.h"
#include "volume_test_support.h"

#include "core/fail.h"
#include "core/quadrature.h"
#include "volume/builtin_volumes.h"
#include "volume/majorant_grid.h"

#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RAYS 1000
#define POINTS_PER_SEGMENT 16

static long points_checked;

static void check_rays(const struct volume *v, const struct majorant_grid *grid)
{
    long above = 0, below = 0;
    double worst = 0;
    for (int r = 0; r < RAYS; r++) {
        struct volume_ray ray = test_random_ray(v);
        double enter, exit;
        int inside = volume_ray_clip(v, &ray, &enter, &exit);
        struct majorant_segment *s;
        int count = majorant_grid_segments(grid, v, &ray, &s);
        CHECK(inside ? count > 0 : count == 0, "%s N=%d ray %d: %d segments, inside %d", v->name,
              grid->n, r, count, inside);
        if (!count)
            continue;
        CHECK(s[0].t0 == enter && s[count - 1].t1 == exit,
              "%s N=%d ray %d: segments span [%.17g, %.17g], the support [%.17g, %.17g]", v->name,
              grid->n, r, s[0].t0, s[count - 1].t1, enter, exit);
        CHECK(count <= 3 * grid->n + 1, "%s N=%d ray %d: %d segments", v->name, grid->n, r, count);
        for (int i = 0; i < count; i++) {
            CHECK(s[i].t0 < s[i].t1, "%s N=%d ray %d: segment %d is empty or reversed", v->name,
                  grid->n, r, i);
            if (i + 1 < count)
                CHECK(s[i].t1 == s[i + 1].t0, "%s N=%d ray %d: gap or overlap after segment %d",
                      v->name, grid->n, r, i);
            double order_slack = 1e-12 * s[i].max; /* the mean is a sum of weighted values */
            CHECK(s[i].min - order_slack <= s[i].mean && s[i].mean <= s[i].max + order_slack,
                  "%s N=%d: min %g, mean %g, max %g out of order", v->name, grid->n, s[i].min,
                  s[i].mean, s[i].max);
            for (int p = 0; p < POINTS_PER_SEGMENT; p++) {
                double t = s[i].t0 + (s[i].t1 - s[i].t0) * test_uniform(), w[3];
                test_ray_point(&ray, t, w);
                double mu = volume_mu_world(v, w);
                /* A convex combination of values <= max, computed in double: a few ulps. */
                double slack = 1e-13 * s[i].max;
                above += mu > s[i].max + slack;
                below += mu < s[i].min - slack;
                worst = fmax(worst, s[i].max > 0 ? mu / s[i].max : 0);
                points_checked++;
            }
        }
        free(s);
    }
    CHECK(above == 0, "%s N=%d: %ld points above their majorant (largest mu / majorant %.9g)",
          v->name, grid->n, above, worst);
    CHECK(below == 0, "%s N=%d: %ld points below their minorant", v->name, grid->n, below);
}

/* The mean of mu over cell (x, y, z) by tensor Gauss-Legendre, 2 points between the
 * voxel-centre planes in each axis (exact: trilinear is linear per axis between them), or
 * between the voxels' faces for the nearest voxel (constant between them). */
static double cell_mean_by_quadrature(const struct volume *v, const struct majorant_grid *g,
                                      const int c[3])
{
    double knots[3][300];
    int count[3];
    for (int a = 0; a < 3; a++) {
        double width = (g->hi[a] - g->lo[a]) / g->n;
        double lo = g->lo[a] + width * c[a], hi = c[a] + 1 == g->n ? g->hi[a] : lo + width;
        count[a] = 0;
        double offset = v->filter == VOLUME_NEAREST ? 0.5 : 0.0;
        knots[a][count[a]++] = lo;
        for (double plane = floor(lo + offset) + 1 - offset; plane < hi; plane++)
            knots[a][count[a]++] = plane;
        knots[a][count[a]++] = hi;
    }
    struct gauss_rule rule;
    gauss_rule_init(&rule, 2);
    double sum = 0, volume = 1;
    for (int a = 0; a < 3; a++)
        volume *= knots[a][count[a] - 1] - knots[a][0];
    for (int i = 0; i + 1 < count[0]; i++)
        for (int j = 0; j + 1 < count[1]; j++)
            for (int k = 0; k + 1 < count[2]; k++)
                for (int q = 0; q < 8; q++) {
                    int span[3] = {i, j, k}, node[3] = {q & 1, q >> 1 & 1, q >> 2 & 1};
                    double p[3], weight = 1;
                    for (int a = 0; a < 3; a++) {
                        double lo = knots[a][span[a]], hi = knots[a][span[a] + 1];
                        p[a] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * rule.node[node[a]];
                        weight *= 0.5 * (hi - lo) * rule.weight[node[a]];
                    }
                    sum += weight * volume_mu_index(v, p);
                }
    return sum / volume;
}

static void check_means(const struct volume *v, const struct majorant_grid *g)
{
    int samples = g->n < 4 ? g->n : 40; /* coarse cells hold many voxels: few of them */
    for (int s = 0; s < samples; s++) {
        int c[3] = {(int)(g->n * test_uniform()), (int)(g->n * test_uniform()),
                    (int)(g->n * test_uniform())};
        size_t at = ((size_t)c[2] * g->n + c[1]) * g->n + c[0];
        double want = cell_mean_by_quadrature(v, g, c);
        CHECK(fabs(g->mean[at] - want) <= 1e-12 * (g->max[at] + 1e-300),
              "%s N=%d cell (%d, %d, %d): mean %.17g, quadrature %.17g", v->name, g->n, c[0], c[1],
              c[2], g->mean[at], want);
    }
}

/* The exit status majorant_grid_build stops with for cells (0 where it builds). */
static int build_status(const struct volume *v, int cells)
{
    static jmp_buf caught;
    static struct majorant_grid grid;
    int status = setjmp(caught);
    if (status == 0) {
        tl_fail_catch(&caught);
        majorant_grid_build(&grid, v, cells);
        majorant_grid_free(&grid);
    }
    tl_fail_catch(NULL);
    return status;
}

static void check_filter(const struct volume *v)
{
    int finest = majorant_grid_finest(v);
    CHECK(build_status(v, 0) == TL_EXIT_USAGE, "%s: 0 cells not refused", v->name);
    CHECK(build_status(v, finest + 1) == TL_EXIT_USAGE,
          "%s: %d cells (finer than the voxels) "
          "not refused",
          v->name, finest + 1);
    CHECK(build_status(v, finest) == 0, "%s: %d cells refused", v->name, finest);
    const int sizes[] = {1, 2, 3, 7, 16, 64};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        if (sizes[s] > majorant_grid_finest(v))
            continue;
        struct majorant_grid grid;
        majorant_grid_build(&grid, v, sizes[s]);
        check_rays(v, &grid);
        check_means(v, &grid);
        majorant_grid_free(&grid);
    }
}

static void check_volume(const struct volume *v)
{
    check_filter(v);
    struct volume nearest = *v;
    nearest.filter = VOLUME_NEAREST;
    snprintf(nearest.name + strlen(nearest.name), sizeof nearest.name - strlen(nearest.name),
             " (nearest)");
    check_filter(&nearest);
}

int main(void)
{
    test_every_volume(check_volume, 0.7);
    printf("%ld points checked against their cells' majorants and minorants\n", points_checked);
    return check_summary();
}
