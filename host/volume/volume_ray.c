#include "volume/volume_ray.h"

#include "core/fail.h"

#include <math.h>
#include <stdlib.h>

void volume_ray_to_index(const struct volume *v, const struct volume_ray *ray, double o[3],
                         double d[3])
{
    volume_world_to_index(v, ray->origin, o);
    for (int r = 0; r < 3; r++) {
        const double *m = v->world_to_index[r];
        d[r] = m[0] * ray->direction[0] + m[1] * ray->direction[1] + m[2] * ray->direction[2];
    }
}

/* Slab test against the index box [lo, hi]. */
static int clip_box(const double o[3], const double d[3], const double lo[3], const double hi[3],
                    double *t0, double *t1)
{
    for (int a = 0; a < 3; a++) {
        if (d[a] == 0) {
            if (o[a] < lo[a] || o[a] > hi[a])
                return 0;
            continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) {
            double swap = ta;
            ta = tb;
            tb = swap;
        }
        *t0 = fmax(*t0, ta);
        *t1 = fmin(*t1, tb);
    }
    return *t0 < *t1;
}

int volume_ray_clip(const struct volume *v, const struct volume_ray *ray, double *enter,
                    double *exit)
{
    double o[3], d[3], lo[3], hi[3];
    volume_ray_to_index(v, ray, o, d);
    volume_support(v, lo, hi);
    *enter = ray->t0;
    *exit = ray->t1;
    return clip_box(o, d, lo, hi, enter, exit);
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The cubic of one interpolation cell: the product over axes of linear weights
 * (1 - u_a(s)) or u_a(s), u_a(s) = u0[a] + d[a] s, summed over the cell's 8 corners; and its
 * Bernstein coefficients over the piece, from each weight's values at the piece's ends (u0
 * and u1, clamped into the cell: they lie in it but for rounding), the product of three
 * linear factors e0 (1 - w) + e1 w having coefficients e0 e0 e0, (e1 e0 e0 + e0 e1 e0 + e0 e0
 * e1) / 3, ... in each factor's order. */
static void cell_cubic(const struct volume *v, const long base[3], const double u0[3],
                       const double u1[3], const double d[3], double c[4], double bezier[4])
{
    c[0] = c[1] = c[2] = c[3] = 0;
    bezier[0] = bezier[1] = bezier[2] = bezier[3] = 0;
    for (int corner = 0; corner < 8; corner++) {
        double value = volume_voxel(v, base[0] + (corner & 1), base[1] + (corner >> 1 & 1),
                                    base[2] + (corner >> 2 & 1));
        if (value == 0)
            continue;
        double p[4] = {value, 0, 0, 0}; /* running product, degree grows to 3 */
        double b[4] = {value, 0, 0, 0}; /* its Bernstein coefficients, degree by degree */
        for (int a = 0; a < 3; a++) {
            int high = corner >> a & 1;
            double alpha = high ? u0[a] : 1 - u0[a], beta = high ? d[a] : -d[a];
            for (int k = a + 1; k > 0; k--)
                p[k] = p[k] * alpha + p[k - 1] * beta;
            p[0] *= alpha;
            double start = fmin(fmax(alpha, 0.0), 1.0);
            double end = fmin(fmax(high ? u1[a] : 1 - u1[a], 0.0), 1.0);
            /* Degree a to a + 1: b'_k = (k b_k-1 e1 + (a + 1 - k) b_k e0) / (a + 1). */
            for (int k = a + 1; k >= 0; k--)
                b[k] = ((k > 0 ? k * b[k - 1] * end : 0.0) +
                        (k <= a ? (a + 1 - k) * b[k] * start : 0.0)) /
                       (a + 1);
        }
        for (int k = 0; k < 4; k++) {
            c[k] += p[k];
            bezier[k] += b[k];
        }
    }
    for (int k = 0; k < 4; k++) {
        c[k] *= v->density_scale;
        bezier[k] *= v->density_scale;
    }
}

int volume_ray_pieces(const struct volume *v, const struct volume_ray *ray,
                      struct cubic_piece **pieces)
{
    *pieces = NULL;
    double enter, exit;
    if (!volume_ray_clip(v, ray, &enter, &exit))
        return 0;
    double o[3], d[3];
    volume_ray_to_index(v, ray, o, d);
    /* Every crossing of a plane where the filter changes cell strictly inside (enter, exit),
     * and the ends: the voxel-centre planes (whole numbers) for trilinear interpolation,
     * the voxels' faces (halves) for the nearest voxel. */
    double offset = v->filter == VOLUME_NEAREST ? 0.5 : 0.0;
    size_t capacity = 2;
    for (int a = 0; a < 3; a++)
        capacity += (size_t)v->n[a] + 3;
    double *t = malloc(capacity * sizeof *t);
    if (!t)
        tl_runtime_error("out of memory for a ray's pieces");
    size_t count = 0;
    t[count++] = enter;
    for (int a = 0; a < 3; a++) {
        if (d[a] == 0)
            continue;
        double pa = o[a] + enter * d[a], pb = o[a] + exit * d[a];
        double lo = fmin(pa, pb), hi = fmax(pa, pb);
        for (double plane = floor(lo + offset) + 1 - offset; plane < hi && count + 1 < capacity;
             plane++) {
            double crossing = (plane - o[a]) / d[a];
            if (crossing > enter && crossing < exit)
                t[count++] = crossing;
        }
    }
    t[count++] = exit;
    qsort(t, count, sizeof *t, compare_doubles);
    struct cubic_piece *out = malloc(count * sizeof *out);
    if (!out)
        tl_runtime_error("out of memory for a ray's pieces");
    int made = 0;
    for (size_t i = 0; i + 1 < count; i++) {
        if (!(t[i + 1] > t[i]))
            continue; /* coincident crossings (a ray through an edge or a corner) */
        struct cubic_piece *piece = &out[made++];
        piece->t0 = t[i];
        piece->t1 = t[i + 1];
        /* The cell from the piece's midpoint, away from the planes that bound it. */
        double middle = 0.5 * (t[i] + t[i + 1]);
        if (v->filter == VOLUME_NEAREST) { /* one voxel: a constant */
            double p[3];
            for (int a = 0; a < 3; a++)
                p[a] = o[a] + middle * d[a];
            piece->c[0] = volume_mu_index(v, p);
            piece->c[1] = piece->c[2] = piece->c[3] = 0;
            for (int k = 0; k < 4; k++)
                piece->bezier[k] = piece->c[0];
            continue;
        }
        long base[3];
        double u0[3], u1[3];
        for (int a = 0; a < 3; a++) {
            double cell = floor(o[a] + middle * d[a]);
            base[a] = (long)cell;
            u0[a] = o[a] + t[i] * d[a] - cell;
            u1[a] = o[a] + t[i + 1] * d[a] - cell;
        }
        cell_cubic(v, base, u0, u1, d, piece->c, piece->bezier);
    }
    free(t);
    if (!made) {
        free(out);
        out = NULL;
    }
    *pieces = out;
    return made;
}

double cubic_piece_value(const struct cubic_piece *piece, double t)
{
    double s = t - piece->t0;
    return ((piece->c[3] * s + piece->c[2]) * s + piece->c[1]) * s + piece->c[0];
}

double cubic_piece_integral(const struct cubic_piece *piece)
{
    double s = piece->t1 - piece->t0;
    return (((piece->c[3] / 4 * s + piece->c[2] / 3) * s + piece->c[1] / 2) * s + piece->c[0]) * s;
}

double volume_ray_optical_depth(const struct volume *v, const struct volume_ray *ray)
{
    struct cubic_piece *pieces;
    int count = volume_ray_pieces(v, ray, &pieces);
    double depth = 0;
    for (int i = 0; i < count; i++)
        depth += cubic_piece_integral(&pieces[i]);
    free(pieces);
    const double *d = ray->direction;
    return depth * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}
