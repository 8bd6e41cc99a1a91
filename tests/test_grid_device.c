/* Grid lookups (kernels/tl_profile.h, tl_grid_value) in both layouts, dense and 8^3 bricks,
 * and both filters, trilinear and nearest, against the host's lookup of the same voxels
 * (volume_mu_index, in double): on the device, in float and (where it has fp64) double
 * kernels, and in the host's C build of the kernels' code, at random points in and around
 * every built-in volume and every volume named on the command line (a .nvdb, by
 * tests/grid_lookup.sh). The points are of the kernel's precision, so both sides look up
 * the same point: the only difference is rounding, bounded below (none for the nearest
 * voxel, which is read, not computed).
 *   test_grid_device [FILE[:GRID] ...] */
#include "check.h"
#include "device_test.h"

#include "../kernels/tl_profile.h"
#include "cl/grid_bricks.h"
#include "volume/builtin_volumes.h"
#include "volume/device_grid.h"
#include "volume/volume_source.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum { POINTS = 4096 };

static uint64_t rng_state = 0x243f6a8885a308d3u;

/* splitmix64, uniform on [0, 1). */
static double uniform(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* Box coordinates over the support [-1, n] widened by half a voxel each side (points outside
 * must give 0); one in eight on a voxel centre, where interpolation is the voxel itself, and
 * one in eight on a voxel's face, where the nearest voxel is the one above. Each is a
 * float, so that float and double kernels and the host see the same point. */
static void random_points(const struct volume *v, double *points)
{
    for (int i = 0; i < POINTS; i++)
        for (int a = 0; a < 3; a++) {
            double x = -1.5 + uniform() * (v->n[a] + 2.0);
            points[3 * i + a] = (float)(i % 8 == 0 ? floor(x) : i % 8 == 4 ? floor(x) + 0.5 : x);
        }
}

/* The host's value at box point p and the bound on a kernel's rounding there: each of the
 * eight terms w v is a product of four values rounded at most four times, and the sum adds
 * seven roundings, so the error is below 12 unit roundoffs of the largest corner value. */
static double reference(const struct volume *v, const double p[3], double unit, double *bound)
{
    double index[3], largest = 0.0;
    for (int a = 0; a < 3; a++)
        index[a] = p[a] + v->lo[a];
    for (int corner = 0; corner < 8; corner++) {
        long c[3];
        for (int a = 0; a < 3; a++)
            c[a] = (long)floor(index[a]) + (corner >> a & 1);
        double value = fabs(volume_voxel(v, c[0], c[1], c[2]));
        largest = value > largest ? value : largest;
    }
    *bound = v->filter == VOLUME_NEAREST ? 0.0 : 12.0 * unit * largest;
    return volume_mu_index(v, index) / v->density_scale;
}

/* The device's values at the points, in its float or double kernel. */
static void device_values(const struct cl_target *target, int use_double, const float *grid,
                          size_t grid_values, const double *points, double *out)
{
    struct cl_session session;
    cl_session_open(&session, target);
    int sums = target->has_fp64 ? TL_ACCUMULATE_DOUBLE : TL_ACCUMULATE_FLOAT_FLOAT;
    cl_program program = test_program(&session, target, use_double, sums, 1);
    cl_int status;
    cl_kernel kernel = clCreateKernel(program, "tl_grid_check", &status);
    CL_CHECK(status);
    size_t real = use_double ? sizeof(double) : sizeof(float);
    void *in = malloc(3 * POINTS * real), *values = malloc(POINTS * real);
    for (int i = 0; i < 3 * POINTS; i++) {
        if (use_double)
            ((double *)in)[i] = points[i];
        else
            ((float *)in)[i] = (float)points[i];
    }
    cl_mem g = clCreateBuffer(session.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                              grid_values * sizeof *grid, (void *)grid, &status);
    CL_CHECK(status);
    cl_mem p = clCreateBuffer(session.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                              3 * POINTS * real, in, &status);
    CL_CHECK(status);
    cl_mem o = clCreateBuffer(session.context, CL_MEM_WRITE_ONLY, POINTS * real, NULL, &status);
    CL_CHECK(status);
    CL_CHECK(clSetKernelArg(kernel, 0, sizeof g, &g));
    CL_CHECK(clSetKernelArg(kernel, 1, sizeof p, &p));
    CL_CHECK(clSetKernelArg(kernel, 2, sizeof o, &o));
    size_t global = POINTS;
    CL_CHECK(clEnqueueNDRangeKernel(session.queue, kernel, 1, NULL, &global, NULL, 0, NULL, NULL));
    CL_CHECK(
        clEnqueueReadBuffer(session.queue, o, CL_TRUE, 0, POINTS * real, values, 0, NULL, NULL));
    for (int i = 0; i < POINTS; i++)
        out[i] = use_double ? ((double *)values)[i] : (double)((float *)values)[i];
    free(in);
    free(values);
    clReleaseMemObject(g);
    clReleaseMemObject(p);
    clReleaseMemObject(o);
    clReleaseKernel(kernel);
    clReleaseProgram(program);
    cl_session_close(&session);
}

/* Compares a kernel's values at the points with the host's. */
static void compare(const char *what, const struct volume *v, const double *points,
                    const double *values, int use_double)
{
    double unit = use_double ? 0x1p-53 : 0x1p-24;
    int wrong = 0, nonzero = 0;
    double worst = 0.0;
    for (int i = 0; i < POINTS; i++) {
        double bound, want = reference(v, &points[3 * i], unit, &bound);
        double error = fabs(values[i] - want);
        nonzero += want != 0.0;
        wrong += !(error <= bound);
        worst = error > worst ? error : worst;
    }
    CHECK(wrong == 0, "%s, %s: %d of %d lookups beyond the rounding bound (largest error %g)",
          v->name, what, wrong, POINTS, worst);
    CHECK(nonzero > POINTS / 8, "%s, %s: only %d of %d points meet density", v->name, what, nonzero,
          POINTS);
}

/* The host's C build of the same code, in its tl_real (float: TL_DOUBLE is 0 here). */
static void host_values(const float *grid, const double *points, double *out)
{
    for (int i = 0; i < POINTS; i++) {
        tl_real p[3] = {(tl_real)points[3 * i], (tl_real)points[3 * i + 1],
                        (tl_real)points[3 * i + 2]};
        out[i] = (double)tl_grid_value(grid, p);
    }
}

/* One layout's values against the host's, in the host's C build and on the device. */
static void check_layout(const struct cl_target *target, const struct volume *v, const char *layout,
                         const float *grid, size_t grid_values, const double *points,
                         double *values)
{
    char what[64];
    snprintf(what, sizeof what, "%s, host C build", layout);
    host_values(grid, points, values);
    compare(what, v, points, values, sizeof(tl_real) == sizeof(double));
    snprintf(what, sizeof what, "%s, device, float", layout);
    device_values(target, 0, grid, grid_values, points, values);
    compare(what, v, points, values, 0);
    if (target->has_fp64) {
        snprintf(what, sizeof what, "%s, device, double", layout);
        device_values(target, 1, grid, grid_values, points, values);
        compare(what, v, points, values, 1);
    }
}

/* The count grid_brick_values gives: the layout's length, the zero brick first and every
 * other brick with a non-zero value, each named once by the index. */
static void check_brick_count(const struct volume *v, const float *bricks, size_t values,
                              size_t count)
{
    enum { BRICK_VALUES = TL_GRID_BRICK * TL_GRID_BRICK * TL_GRID_BRICK };
    size_t index_count = (size_t)bricks[4] * (size_t)bricks[5] * (size_t)bricks[6];
    CHECK(values == TL_GRID_HEADER + index_count + count * BRICK_VALUES,
          "%s: %zu brick values for %zu bricks", v->name, values, count);
    size_t *named = calloc(count, sizeof *named);
    for (size_t i = 0; i < index_count; i++) {
        size_t number = (size_t)bricks[TL_GRID_HEADER + i];
        CHECK(number < count, "%s: index %zu names brick %zu of %zu", v->name, i, number, count);
        if (number < count)
            named[number]++;
    }
    const float *brick = bricks + TL_GRID_HEADER + index_count;
    for (size_t b = 0; b < count; b++, brick += BRICK_VALUES) {
        int any = 0;
        for (int k = 0; k < BRICK_VALUES; k++)
            any |= brick[k] != 0.0f;
        CHECK(b == 0 ? !any : any && named[b] == 1, "%s: brick %zu (non-zero %d, named %zu)",
              v->name, b, any, named[b]);
    }
    free(named);
}

static void check_volume(const struct cl_target *target, struct volume *v)
{
    size_t grid_values, brick_count;
    float *grid = device_grid_build(v, &grid_values);
    size_t padded = (size_t)(v->n[0] + 3) * (size_t)(v->n[1] + 3) * (size_t)(v->n[2] + 3);
    CHECK(grid_values == TL_GRID_HEADER + padded, "%s: %zu grid values", v->name, grid_values);
    size_t brick_values = grid_brick_values(grid, &brick_count);
    float *bricks = grid_bricks(grid, brick_values);
    check_brick_count(v, bricks, brick_values, brick_count);
    double *points = malloc(3 * POINTS * sizeof *points), *values = malloc(POINTS * sizeof *values);
    random_points(v, points);
    check_layout(target, v, "dense", grid, grid_values, points, values);
    check_layout(target, v, "bricks", bricks, brick_values, points, values);
    free(points);
    free(values);
    free(bricks);
    free(grid);
}

int main(int argc, char **argv)
{
    struct cl_target target;
    test_device(&target);
    for (int i = 0; i < builtin_volume_count(); i++) {
        struct volume v;
        builtin_volume_make(&v, i);
        check_volume(&target, &v);
        v.filter = VOLUME_NEAREST;
        snprintf(v.name + strlen(v.name), sizeof v.name - strlen(v.name), " (nearest)");
        check_volume(&target, &v);
        volume_free(&v);
    }
    for (int i = 1; i < argc; i++) {
        struct volume v;
        volume_open(&v, argv[i], NULL);
        check_volume(&target, &v);
        volume_free(&v);
    }
    return check_summary();
}
