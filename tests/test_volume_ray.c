/* The exact extinction along rays: the pieces tile the ray's part in the support, each
 * cubic equals trilinear lookups at points along it, voxel values are interpolated exactly,
 * and the optical depth equals dense numerical quadrature within the quadrature's own
 * error estimate. Built-in volumes and a small volume under a sheared affine map. */
#include "check.h"
#include "volume_test_support.h"

#include "core/quadrature.h"
#include "volume/builtin_volumes.h"
#include "volume/volume_ray.h"

#include <math.h>
#include <stdlib.h>

#define RAYS 400

/* Composite Gauss-Legendre, 4 points on each of panels equal panels of [a, b]. */
static double dense_quadrature(const struct volume *v, const struct volume_ray *ray, double a,
                               double b, int panels)
{
    struct gauss_rule rule;
    gauss_rule_init(&rule, 4);
    double h = (b - a) / panels, sum = 0;
    for (int p = 0; p < panels; p++) {
        double middle = a + (p + 0.5) * h;
        for (int q = 0; q < rule.points; q++) {
            double world[3];
            test_ray_point(ray, middle + 0.5 * h * rule.node[q], world);
            sum += 0.5 * h * rule.weight[q] * volume_mu_world(v, world);
        }
    }
    return sum;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Gauss-Legendre with 4 points between consecutive crossings of the voxel-centre planes,
 * found here on their own: exact for the cubics between them, through lookups only. */
static double aligned_quadrature(const struct volume *v, const struct volume_ray *ray, double a,
                                 double b)
{
    double o[3], d[3];
    volume_ray_to_index(v, ray, o, d);
    size_t count = 0, capacity = 2 + (size_t)(v->n[0] + v->n[1] + v->n[2]) + 9;
    double *t = malloc(capacity * sizeof *t);
    t[count++] = a;
    t[count++] = b;
    for (int axis = 0; axis < 3; axis++)
        for (long plane = v->lo[axis] - 1; plane <= v->lo[axis] + v->n[axis]; plane++) {
            double crossing = d[axis] != 0 ? (plane - o[axis]) / d[axis] : -INFINITY;
            if (crossing > a && crossing < b)
                t[count++] = crossing;
        }
    qsort(t, count, sizeof *t, compare_doubles);
    double sum = 0;
    for (size_t i = 0; i + 1 < count; i++)
        sum += dense_quadrature(v, ray, t[i], t[i + 1], 1);
    free(t);
    return sum;
}

/* sum_k b[k] binom(3, k) w^k (1 - w)^(3 - k). */
static double bernstein(const double b[4], double w)
{
    double v = 1 - w;
    return v * v * v * b[0] + 3 * v * v * w * b[1] + 3 * v * w * w * b[2] + w * w * w * b[3];
}

/* A bound on the dense quadrature's error: it integrates each piece's cubic exactly except
 * in the panels where pieces join. There f = left + H(t - t_k) (jump polynomial), and the
 * 4-point rule's error on a ramp (t - t_k)_+ over a panel of width h is at most 0.00914 h^2
 * wherever t_k lies; the jumps in f'' and f''' add at most 2 h^3 |jump| / 2 and
 * 2 h^4 |jump| / 6. */
static double dense_error_bound(const struct cubic_piece *pieces, int count, double h)
{
    double bound = 0;
    for (int i = 0; i + 1 < count; i++) {
        const double *l = pieces[i].c, *r = pieces[i + 1].c;
        double s = pieces[i].t1 - pieces[i].t0;
        double d1 = r[1] - (l[1] + 2 * l[2] * s + 3 * l[3] * s * s);
        double d2 = 2 * r[2] - (2 * l[2] + 6 * l[3] * s), d3 = 6 * (r[3] - l[3]);
        bound += 0.00914 * h * h * fabs(d1) + h * h * h * fabs(d2) + h * h * h * h * fabs(d3) / 3;
    }
    return bound;
}

static void check_voxels_interpolate(const struct volume *v, double scale)
{
    for (int s = 0; s < 200; s++) {
        double index[3], world[3];
        for (int a = 0; a < 3; a++)
            index[a] = v->lo[a] + (int)(v->n[a] * test_uniform());
        volume_index_to_world(v, index, world);
        double want =
            v->density_scale * volume_voxel(v, (long)index[0], (long)index[1], (long)index[2]);
        double got = volume_mu_world(v, world);
        CHECK(fabs(got - want) <= 1e-12 * scale, "%s: mu at voxel (%g, %g, %g) = %.17g, want %.17g",
              v->name, index[0], index[1], index[2], got, want);
    }
}

static void check_volume(const struct volume *v)
{
    double vmin, vmax;
    volume_value_range(v, &vmin, &vmax);
    check_voxels_interpolate(v, vmax);
    int hits = 0;
    double worst_ratio = 0;
    for (int r = 0; r < RAYS; r++) {
        struct volume_ray ray = test_random_ray(v);
        double enter, exit;
        int inside = volume_ray_clip(v, &ray, &enter, &exit);
        struct cubic_piece *pieces;
        int count = volume_ray_pieces(v, &ray, &pieces);
        /* Outside the clipped part mu is 0: the clip loses nothing. */
        for (int s = 0; s < 8; s++) {
            double t = test_uniform(), w[3];
            if (inside && t >= enter && t <= exit)
                continue;
            test_ray_point(&ray, t, w);
            CHECK(volume_mu_world(v, w) == 0, "%s ray %d: mu %.17g at t %.17g outside the clip",
                  v->name, r, volume_mu_world(v, w), t);
        }
        if (!inside) {
            CHECK(count == 0, "%s ray %d misses the support but has %d pieces", v->name, r, count);
            CHECK(volume_ray_optical_depth(v, &ray) == 0, "%s ray %d: a miss has depth", v->name,
                  r);
            continue;
        }
        hits++;
        CHECK(count > 0, "%s ray %d enters the support and has no piece", v->name, r);
        if (count == 0)
            continue;
        CHECK(pieces[0].t0 == enter && pieces[count - 1].t1 == exit,
              "%s ray %d: pieces span [%.17g, %.17g], the support [%.17g, %.17g]", v->name, r,
              pieces[0].t0, pieces[count - 1].t1, enter, exit);
        double exact = 0;
        for (int i = 0; i < count; i++) {
            CHECK(pieces[i].t0 < pieces[i].t1, "%s ray %d piece %d is empty", v->name, r, i);
            if (i + 1 < count)
                CHECK(pieces[i].t1 == pieces[i + 1].t0, "%s ray %d: gap after piece %d", v->name, r,
                      i);
            exact += cubic_piece_integral(&pieces[i]);
            for (int s = 0; s < 4; s++) {
                double t = pieces[i].t0 + (pieces[i].t1 - pieces[i].t0) * test_uniform(), w[3];
                test_ray_point(&ray, t, w);
                double lookup = volume_mu_world(v, w), cubic = cubic_piece_value(&pieces[i], t);
                /* The same trilinear function three ways; they differ by rounding only. */
                CHECK(fabs(cubic - lookup) <= 1e-11 * vmax,
                      "%s ray %d piece %d t %.17g: cubic %.17g, lookup %.17g", v->name, r, i, t,
                      cubic, lookup);
                double bezier =
                    bernstein(pieces[i].bezier, (t - pieces[i].t0) / (pieces[i].t1 - pieces[i].t0));
                CHECK(fabs(bezier - lookup) <= 1e-11 * vmax,
                      "%s ray %d piece %d t %.17g: Bernstein form %.17g, lookup %.17g", v->name, r,
                      i, t, bezier, lookup);
            }
            for (int k = 0; k < 4; k++)
                CHECK(pieces[i].bezier[k] >= 0,
                      "%s ray %d piece %d: Bernstein coefficient %d is "
                      "%.17g",
                      v->name, r, i, k, pieces[i].bezier[k]);
        }
        const double *dir = ray.direction;
        double norm = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        CHECK(exact * norm == volume_ray_optical_depth(v, &ray),
              "%s ray %d: the optical depth is not |direction| x the pieces' integrals", v->name,
              r);
        /* Rounding: a few ulps of the largest possible depth per piece. */
        double rounding = 1e-14 * v->density_scale * vmax * (exit - enter) * (count + 10);
        double aligned = aligned_quadrature(v, &ray, enter, exit);
        CHECK(fabs(exact - aligned) <= rounding,
              "%s ray %d: exact depth %.17g, Gauss-Legendre between the planes %.17g", v->name, r,
              exact, aligned);
        int panels = 4096;
        double dense = dense_quadrature(v, &ray, enter, exit, panels);
        double bound = dense_error_bound(pieces, count, (exit - enter) / panels) + rounding;
        CHECK(fabs(exact - dense) <= bound,
              "%s ray %d: exact depth %.17g, dense quadrature %.17g (error bound %.3g)", v->name, r,
              exact, dense, bound);
        if (bound > 0)
            worst_ratio = fmax(worst_ratio, fabs(exact - dense) / bound);
        free(pieces);
    }
    printf("%s: %d of %d rays hit; largest |exact - dense quadrature| / its bound %.3g\n", v->name,
           hits, RAYS, worst_ratio);
    CHECK(hits > RAYS / 4, "%s: only %d rays hit", v->name, hits);
}

int main(void)
{
    test_every_volume(check_volume, 3.5);
    return check_summary();
}
