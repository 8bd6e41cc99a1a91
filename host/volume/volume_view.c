#include "volume/volume_view.h"

#include "core/fail.h"
#include "core/text.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The support's world box: the box of its index box's eight corners. */
static void support_box(struct volume_view *view, const struct volume *v)
{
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
    memset(view, 0, sizeof *view);
    view->axis = found / 2;
    view->sign = found % 2 ? -1 : 1;
    support_box(view, v);
}

/* Reads "x,y,z" from text up to end (exclusive) into p; 0 where it is not three numbers. */
static int parse_point(const char *text, const char *end, double p[3])
{
    char part[128];
    size_t length = (size_t)(end - text);
    if (length >= sizeof part)
        return 0;
    memcpy(part, text, length);
    part[length] = '\0';
    char *cursor = part;
    for (int a = 0; a < 3; a++) {
        char *stop;
        p[a] = strtod(cursor, &stop);
        if (stop == cursor || !isfinite(p[a]) || *stop != (a < 2 ? ',' : '\0'))
            return 0;
        cursor = stop + 1;
    }
    return 1;
}

static void normalise(double v[3])
{
    double length = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; a++)
        v[a] /= length;
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

void volume_view_init_camera(struct volume_view *view, const struct volume *v, const char *option,
                             const char *text)
{
    memset(view, 0, sizeof *view);
    const char *first = strchr(text, ':'), *second = first ? strchr(first + 1, ':') : NULL;
    double target[3], fov = NAN;
    char *stop = NULL;
    if (second)
        fov = strtod(second + 1, &stop);
    if (!second || !parse_point(text, first, view->eye) ||
        !parse_point(first + 1, second, target) || stop == second + 1 || *stop != '\0')
        tl_usage_error("%s '%s' must be EYE:TARGET:FOV: the eye and the point it looks at as "
                       "world x,y,z, and the view's angle in degrees (as 2,0.5,0.5:0.5,0.5,0.5:40)",
                       option, text_quoted(text));
    if (!(fov > 0.0 && fov < 180.0))
        tl_usage_error("%s '%s': the angle %s must lie between 0 and 180 degrees", option,
                       text_quoted(text), text_number(fov));
    for (int a = 0; a < 3; a++)
        view->forward[a] = target[a] - view->eye[a];
    if (!(fabs(view->forward[0]) + fabs(view->forward[1]) + fabs(view->forward[2]) > 0.0))
        tl_usage_error("%s '%s': the eye is the point it looks at; give two different points",
                       option, text_quoted(text));
    normalise(view->forward);
    /* World +y is up, unless the camera looks (almost) along y. */
    double up[3] = {0.0, 1.0, 0.0};
    if (fabs(view->forward[1]) > 0.999) {
        up[1] = 0.0;
        up[2] = 1.0;
    }
    cross(view->forward, up, view->right);
    normalise(view->right);
    cross(view->right, view->forward, view->up);
    double spread = tan(0.5 * fov * acos(-1.0) / 180.0);
    for (int a = 0; a < 3; a++) {
        view->right[a] *= spread;
        view->up[a] *= spread;
    }
    view->camera = 1;
    view->axis = -1;
    support_box(view, v);
    view->volume = v;
}

/* The camera's ray through (u, v), cut to its part in the support: t 0 where it enters, 1
 * where it leaves (a ray that misses the support keeps t 0 to 1 from the eye, where it
 * meets no density). */
static struct volume_ray camera_ray(const struct volume_view *view, double u, double v)
{
    struct volume_ray ray = {{0, 0, 0}, {0, 0, 0}, 0, INFINITY};
    for (int a = 0; a < 3; a++) {
        ray.origin[a] = view->eye[a];
        ray.direction[a] =
            view->forward[a] + (2.0 * u - 1.0) * view->right[a] + (1.0 - 2.0 * v) * view->up[a];
    }
    double enter, exit;
    int meets = volume_ray_clip(view->volume, &ray, &enter, &exit);
    for (int a = 0; a < 3 && meets; a++) {
        ray.origin[a] += enter * ray.direction[a];
        ray.direction[a] *= exit - enter;
    }
    ray.t1 = 1;
    return ray;
}

double volume_view_ray_length(const struct volume_view *view, const struct volume_ray *ray)
{
    if (!view->camera)
        return fabs(ray->direction[view->axis]);
    const double *d = ray->direction;
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

struct volume_ray volume_view_ray(const struct volume_view *view, double u, double v)
{
    if (view->camera)
        return camera_ray(view, u, v);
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
        /* The value from here on: the piece's, or 0 past the last one (none where it ends
         * at 1, or there are no pieces). */
        double at = i < count ? pieces[i].t0 : count ? pieces[count - 1].t1 : 1;
        double next = i < count ? length * pieces[i].c[0] : 0;
        if (next != value && at > 0 && at < 1) {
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

/* The control polygon of a ray's cubic pieces over z in [0, 1] (kernels/tl_profile.h's
 * cubic tables): three knots per piece, its first control point at its start and the next two
 * at its thirds, and the last piece's end. mu is 0 before the first piece and after the last
 * (pieces of zeros there). A piece shorter than MIN_PIECE (a ray through a plane crossing of
 * another axis, within rounding) is left out, its neighbour stretched over it, so that every
 * piece's thirds are distinct doubles; consecutive pieces share the later one's first value
 * (they meet there, to rounding). */
#define MIN_PIECE 1e-12

static void push_knot(double *z, double *mu, int *count, double at, double value)
{
    z[*count] = at;
    mu[(*count)++] = value;
}

static void push_piece(double *z, double *mu, int *count, double from, double to, const double b[4],
                       double length)
{
    for (int k = 0; k < 3; k++)
        push_knot(z, mu, count, k == 0 ? from : from + (to - from) * k / 3.0, length * b[k]);
}

static int cubic_knots(const struct cubic_piece *pieces, int count, double length, double *z,
                       double *mu)
{
    static const double zeros[4] = {0, 0, 0, 0};
    int knots = 0, first = 1;
    double end = 0; /* where the pieces pushed so far end */
    const double *last = zeros;
    for (int i = 0; i < count; i++) {
        const struct cubic_piece *piece = &pieces[i];
        if (!(piece->t1 - piece->t0 >= MIN_PIECE))
            continue;
        if (first && piece->t0 >= MIN_PIECE)
            push_piece(z, mu, &knots, 0, piece->t0, zeros, length);
        double from = first ? (piece->t0 >= MIN_PIECE ? piece->t0 : 0) : end;
        end = piece->t1;
        if (i + 1 < count && pieces[i + 1].t0 > end)
            end = pieces[i + 1].t0; /* none: the pieces tile the cut ray */
        push_piece(z, mu, &knots, from, end, piece->bezier, length);
        last = piece->bezier;
        first = 0;
    }
    if (first) /* no piece: zeros all along */
        push_piece(z, mu, &knots, 0, 1, zeros, length);
    else if (1 - end >= MIN_PIECE) {
        push_piece(z, mu, &knots, end, 1, zeros, length);
        last = zeros;
    }
    push_knot(z, mu, &knots, 1, length * last[3]);
    return knots;
}

/* The knots of a linear table: the ends of the pieces, each linear (one coordinate moves). */
static int linear_knots(const struct cubic_piece *pieces, int count, double length, double *z,
                        double *mu)
{
    int knots = 0;
    push_knot(z, mu, &knots, 0, count && pieces[0].t0 <= 0 ? length * pieces[0].c[0] : 0);
    for (int i = 0; i < count; i++) {
        if (pieces[i].t0 > z[knots - 1])
            push_knot(z, mu, &knots, pieces[i].t0, length * pieces[i].c[0]);
        if (i + 1 == count && pieces[i].t1 < 1)
            push_knot(z, mu, &knots, pieces[i].t1,
                      length * cubic_piece_value(&pieces[i], pieces[i].t1));
    }
    if (z[knots - 1] < 1)
        push_knot(z, mu, &knots, 1,
                  count && pieces[count - 1].t1 >= 1
                      ? length * cubic_piece_value(&pieces[count - 1], 1)
                      : 0);
    return knots;
}

int volume_view_profile(const struct volume *v, const struct volume_view *view, double u, double vv,
                        double **z, double **mu, int *cubic)
{
    struct volume_ray ray = volume_view_ray(view, u, vv);
    double o[3], d[3];
    volume_ray_to_index(v, &ray, o, d);
    /* The kind is the view's, the same for every ray of an image (its partial file has one):
     * a camera's rays are cubic tables even where one runs along an axis, whose cubic is
     * then linear; an ortho view's rays share one direction. */
    int moving = (d[0] != 0) + (d[1] != 0) + (d[2] != 0);
    *cubic = (view->camera || moving != 1) && v->filter != VOLUME_NEAREST;
    struct cubic_piece *pieces;
    int count = volume_ray_pieces(v, &ray, &pieces);
    double length = volume_view_ray_length(view, &ray);
    size_t capacity = 3 * (size_t)count + 8;
    *z = malloc(capacity * sizeof **z);
    *mu = malloc(capacity * sizeof **mu);
    if (!*z || !*mu)
        tl_runtime_error("out of memory for a ray's profile");
    int knots = v->filter == VOLUME_NEAREST ? step_knots(pieces, count, length, *z, *mu)
                : *cubic                    ? cubic_knots(pieces, count, length, *z, *mu)
                                            : linear_knots(pieces, count, length, *z, *mu);
    free(pieces);
    return knots;
}
