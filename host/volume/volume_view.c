#include "volume/volume_view.h"

#include "core/fail.h"
#include "core/text.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void volume_view_init(struct volume_view *view, const struct volume *v, const char *option,
                      const char *text)
{
    static const char *const names[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    int found = -1;
    for (int i = 0; i < 6; i++)
        if (strcmp(text, names[i]) == 0)
            found = i;
    if (found < 0)
        tl_usage_error("%s '%s': give +x, -x, +y, -y, +z or -z (the world axis looked along)",
                       option, text_quoted(text));
    view->axis = found / 2;
    view->sign = found % 2 ? -1 : 1;
    double lo[3], hi[3];
    volume_support(v, lo, hi);
    for (int a = 0; a < 3; a++) {
        view->lo[a] = INFINITY;
        view->hi[a] = -INFINITY;
    }
    for (int corner = 0; corner < 8; corner++) {
        double index[3], world[3];
        for (int a = 0; a < 3; a++)
            index[a] = corner >> a & 1 ? hi[a] : lo[a];
        volume_index_to_world(v, index, world);
        for (int a = 0; a < 3; a++) {
            view->lo[a] = fmin(view->lo[a], world[a]);
            view->hi[a] = fmax(view->hi[a], world[a]);
        }
    }
}

struct volume_ray volume_view_ray(const struct volume_view *view, double u, double v)
{
    int a = view->axis, h = (a + 1) % 3, w = (a + 2) % 3;
    struct volume_ray ray = {{0, 0, 0}, {0, 0, 0}, 0, 1};
    ray.origin[h] = view->lo[h] + u * (view->hi[h] - view->lo[h]);
    ray.origin[w] = view->hi[w] - v * (view->hi[w] - view->lo[w]);
    ray.origin[a] = view->sign > 0 ? view->lo[a] : view->hi[a];
    ray.direction[a] = view->sign * (view->hi[a] - view->lo[a]);
    return ray;
}

/* The knots of a step function of constant pieces (nearest voxels): two at each change of
 * value, the one before and the one after, at the same z (a jump), and the ends. */
static int step_knots(const struct cubic_piece *pieces, int count, double length, double *z,
                      double *mu)
{
    int knots = 0;
    double value = count && pieces[0].t0 <= 0 ? length * pieces[0].c[0] : 0;
    z[knots] = 0;
    mu[knots++] = value;
    for (int i = 0; i <= count; i++) {
        /* The value from here on: the piece's, or 0 past the last one and in gaps. */
        double at = i < count ? pieces[i].t0 : pieces[count - 1].t1;
        double next = i < count ? length * pieces[i].c[0] : 0;
        if (i == count && !(at < 1))
            break;
        if (next != value && at > 0) {
            z[knots] = at;
            mu[knots++] = value;
            z[knots] = at;
            mu[knots++] = next;
            value = next;
        }
    }
    z[knots] = 1;
    mu[knots++] = value;
    return knots;
}

int volume_view_profile(const struct volume *v, const struct volume_view *view, double u, double vv,
                        const char *option, double **z, double **mu)
{
    struct volume_ray ray = volume_view_ray(view, u, vv);
    double o[3], d[3];
    volume_ray_to_index(v, &ray, o, d);
    int moving = (d[0] != 0) + (d[1] != 0) + (d[2] != 0);
    if (moving != 1)
        tl_usage_error("%s: the view's rays do not run along an index axis of the grid (its "
                       "transform rotates or shears them), so mu along them is cubic between "
                       "voxel planes and no z,mu profile is exact",
                       option);
    struct cubic_piece *pieces;
    int count = volume_ray_pieces(v, &ray, &pieces);
    double length = fabs(ray.direction[view->axis]);
    *z = malloc((2 * (size_t)count + 3) * sizeof **z);
    *mu = malloc((2 * (size_t)count + 3) * sizeof **mu);
    if (!*z || !*mu)
        tl_runtime_error("out of memory for a ray's profile");
    if (v->filter == VOLUME_NEAREST) {
        int knots = step_knots(pieces, count, length, *z, *mu);
        free(pieces);
        return knots;
    }
    int knots = 0;
    (*z)[knots] = 0;
    (*mu)[knots++] = count && pieces[0].t0 <= 0 ? length * pieces[0].c[0] : 0;
    for (int i = 0; i < count; i++) {
        /* Each piece is linear here (one coordinate moves): its ends are knots. */
        if (pieces[i].t0 > (*z)[knots - 1]) {
            (*z)[knots] = pieces[i].t0;
            (*mu)[knots++] = length * pieces[i].c[0];
        }
        if (i + 1 == count && pieces[i].t1 < 1) {
            (*z)[knots] = pieces[i].t1;
            (*mu)[knots++] = length * cubic_piece_value(&pieces[i], pieces[i].t1);
        }
    }
    if ((*z)[knots - 1] < 1) {
        (*z)[knots] = 1;
        (*mu)[knots++] = count && pieces[count - 1].t1 >= 1
                             ? length * cubic_piece_value(&pieces[count - 1], 1)
                             : 0;
    }
    free(pieces);
    return knots;
}
