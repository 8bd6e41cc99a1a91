#include "volume/majorant_grid.h"

#include "core/fail.h"

#include <math.h>
#include <stdlib.h>

int majorant_grid_finest(const struct volume *v)
{
    int finest = v->n[0];
    for (int a = 1; a < 3; a++)
        finest = v->n[a] < finest ? v->n[a] : finest;
    return finest + 1; /* the support spans n + 1 voxel widths */
}

/* The integral over [a, b] of the hat max(0, 1 - |x - i|), the weight of voxel i in the
 * interpolation along one axis. */
static double hat_integral(double a, double b, double i)
{
    double lo = fmax(a - i, -1), hi = fmin(b - i, 1);
    if (!(hi > lo))
        return 0;
    /* Antiderivative of the hat: (x + 1)^2 / 2 on [-1, 0], 1 - (1 - x)^2 / 2 on [0, 1]. */
    double F_lo = lo <= 0 ? 0.5 * (lo + 1) * (lo + 1) : 1 - 0.5 * (1 - lo) * (1 - lo);
    double F_hi = hi <= 0 ? 0.5 * (hi + 1) * (hi + 1) : 1 - 0.5 * (1 - hi) * (1 - hi);
    return F_hi - F_lo;
}

/* The integral over [a, b] of the box of voxel i, [i - 1/2, i + 1/2]: its weight along one
 * axis with the nearest-voxel filter. */
static double box_integral(double a, double b, double i)
{
    double lo = fmax(a, i - 0.5), hi = fmin(b, i + 0.5);
    return hi > lo ? hi - lo : 0;
}

/* A voxel's weight along one axis over [a, b], by the volume's filter. */
static double footprint_integral(const struct volume *v, double a, double b, double i)
{
    return v->filter == VOLUME_NEAREST ? box_integral(a, b, i) : hat_integral(a, b, i);
}

/* One cell's statistics over the voxels whose footprints (hats, or boxes for the nearest
 * voxel) overlap its box [a, b]. */
static void cell_statistics(const struct volume *v, const double a[3], const double b[3],
                            double *max, double *min, double *mean)
{
    long first[3], last[3];
    for (int axis = 0; axis < 3; axis++) {
        if (v->filter == VOLUME_NEAREST) { /* x in [a, b] takes voxel floor(x + 1/2) */
            first[axis] = (long)floor(a[axis] + 0.5);
            last[axis] = (long)floor(b[axis] + 0.5);
        } else { /* x in [a, b] interpolates voxels floor(x) and floor(x) + 1 */
            first[axis] = (long)floor(a[axis]);
            last[axis] = (long)floor(b[axis]) + 1;
        }
    }
    double hi = 0, lo = INFINITY, integral = 0;
    for (long k = first[2]; k <= last[2]; k++) {
        double wz = footprint_integral(v, a[2], b[2], (double)k);
        for (long j = first[1]; j <= last[1]; j++) {
            double wyz = wz * footprint_integral(v, a[1], b[1], (double)j);
            for (long i = first[0]; i <= last[0]; i++) {
                double value = volume_voxel(v, i, j, k);
                hi = fmax(hi, value);
                lo = fmin(lo, value);
                integral += value * wyz * footprint_integral(v, a[0], b[0], (double)i);
            }
        }
    }
    double size = (b[0] - a[0]) * (b[1] - a[1]) * (b[2] - a[2]);
    *max = v->density_scale * hi;
    *min = v->density_scale * lo;
    *mean = v->density_scale * integral / size;
}

void majorant_grid_build(struct majorant_grid *grid, const struct volume *v, int cells)
{
    int finest = majorant_grid_finest(v);
    if (cells < 1 || cells > finest)
        tl_usage_error("--majorant-grid %d: give 1 to %d cells per axis (one voxel per cell "
                       "at most along the volume's shortest axis)",
                       cells, finest);
    grid->n = cells;
    volume_support(v, grid->lo, grid->hi);
    size_t count = (size_t)cells * (size_t)cells * (size_t)cells;
    grid->max = malloc(count * sizeof *grid->max);
    grid->min = malloc(count * sizeof *grid->min);
    grid->mean = malloc(count * sizeof *grid->mean);
    if (!grid->max || !grid->min || !grid->mean)
        tl_runtime_error("out of memory for a majorant grid of %d^3 cells", cells);
    for (int z = 0; z < cells; z++)
        for (int y = 0; y < cells; y++)
            for (int x = 0; x < cells; x++) {
                int c[3] = {x, y, z};
                double a[3], b[3];
                for (int axis = 0; axis < 3; axis++) {
                    double width = grid->hi[axis] - grid->lo[axis];
                    a[axis] = grid->lo[axis] + width * c[axis] / cells;
                    b[axis] = c[axis] + 1 == cells ? grid->hi[axis]
                                                   : grid->lo[axis] + width * (c[axis] + 1) / cells;
                }
                size_t at = ((size_t)z * cells + y) * cells + x;
                cell_statistics(v, a, b, &grid->max[at], &grid->min[at], &grid->mean[at]);
            }
}

void majorant_grid_free(struct majorant_grid *grid)
{
    free(grid->max);
    free(grid->min);
    free(grid->mean);
    grid->max = grid->min = grid->mean = NULL;
}

/* The cell holding coordinate p along one axis, clamped into the grid. */
static int cell_of(const struct majorant_grid *grid, int axis, double p)
{
    double width = grid->hi[axis] - grid->lo[axis];
    double cell = floor((p - grid->lo[axis]) / width * grid->n);
    return cell < 0 ? 0 : cell >= grid->n ? grid->n - 1 : (int)cell;
}

/* The boundary between cells c and c + 1 along an axis, as the build computes it. */
static double cell_plane(const struct majorant_grid *grid, int axis, int c)
{
    return grid->lo[axis] + (grid->hi[axis] - grid->lo[axis]) * c / grid->n;
}

int majorant_grid_segments(const struct majorant_grid *grid, const struct volume *v,
                           const struct volume_ray *ray, struct majorant_segment **segments)
{
    *segments = NULL;
    double enter, exit;
    if (!volume_ray_clip(v, ray, &enter, &exit))
        return 0;
    double o[3], d[3];
    volume_ray_to_index(v, ray, o, d);
    /* Amanatides-Woo: the current cell, the step per axis and the t of its next plane;
     * each segment ends at the nearest next plane (or the exit) and the next starts there,
     * so that the segments tile [enter, exit] with no gap or overlap. */
    int cell[3], step[3];
    double next[3];
    for (int a = 0; a < 3; a++) {
        /* Entering on a plane behind the cell's far side gives an empty first step, which
         * the walk skips. */
        cell[a] = cell_of(grid, a, o[a] + enter * d[a]);
        step[a] = d[a] > 0 ? 1 : d[a] < 0 ? -1 : 0;
        next[a] =
            step[a] == 0 ? INFINITY : (cell_plane(grid, a, cell[a] + (step[a] > 0)) - o[a]) / d[a];
    }
    size_t capacity = 3 * (size_t)grid->n + 3;
    struct majorant_segment *out = malloc(capacity * sizeof *out);
    if (!out)
        tl_runtime_error("out of memory for a ray's majorant segments");
    int count = 0;
    double t = enter;
    while (t < exit && (size_t)count < capacity) {
        int axis = next[0] <= next[1] && next[0] <= next[2] ? 0 : next[1] <= next[2] ? 1 : 2;
        double end = fmin(fmax(next[axis], t), exit);
        if (end > t) {
            size_t at = ((size_t)cell[2] * grid->n + cell[1]) * grid->n + cell[0];
            out[count++] =
                (struct majorant_segment){t, end, grid->max[at], grid->min[at], grid->mean[at]};
            t = end;
        }
        if (end >= exit)
            break;
        cell[axis] += step[axis];
        if (cell[axis] < 0 || cell[axis] >= grid->n)
            break; /* left the grid by rounding before exit: the last segment takes the rest */
        next[axis] = (cell_plane(grid, axis, cell[axis] + (step[axis] > 0)) - o[axis]) / d[axis];
    }
    if (count > 0 && out[count - 1].t1 < exit) {
        /* Rounding left a sliver before exit; the cell it lies in is the last one entered. */
        out[count - 1].t1 = exit;
    }
    if (!count) {
        free(out);
        out = NULL;
    }
    *segments = out;
    return count;
}
