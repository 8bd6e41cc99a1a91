#include "volume/volume.h"

#include "core/fail.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int volume_set_transform(struct volume *v, const double m[3][4])
{
    /* The inverse of A by cofactors; b' = -A^-1 b. */
    double a = m[0][0], b = m[0][1], c = m[0][2], d = m[1][0], e = m[1][1], f = m[1][2];
    double g = m[2][0], h = m[2][1], i = m[2][2];
    double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    if (!(fabs(det) > 0) || !isfinite(det))
        return -1;
    double inv[3][3] = {{(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det},
                        {(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det},
                        {(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det}};
    for (int r = 0; r < 3; r++) {
        for (int col = 0; col < 4; col++)
            v->index_to_world[r][col] = m[r][col];
        v->world_to_index[r][3] = 0;
        for (int col = 0; col < 3; col++) {
            v->world_to_index[r][col] = inv[r][col];
            v->world_to_index[r][3] -= inv[r][col] * m[col][3];
        }
    }
    return 0;
}

void volume_allocate(struct volume *v, const char *name, const int lo[3], const int n[3])
{
    memset(v, 0, sizeof *v);
    snprintf(v->name, sizeof v->name, "%s", name);
    size_t count = 1;
    for (int a = 0; a < 3; a++) {
        v->lo[a] = lo[a];
        v->n[a] = n[a];
        count *= (size_t)n[a];
    }
    v->data = calloc(count, sizeof *v->data);
    if (!v->data)
        tl_runtime_error("out of memory for a volume of %dx%dx%d voxels", n[0], n[1], n[2]);
    v->density_scale = 1;
}

void volume_free(struct volume *v)
{
    free(v->data);
    v->data = NULL;
}

float volume_voxel(const struct volume *v, long i, long j, long k)
{
    i -= v->lo[0];
    j -= v->lo[1];
    k -= v->lo[2];
    if (i < 0 || j < 0 || k < 0 || i >= v->n[0] || j >= v->n[1] || k >= v->n[2])
        return 0.0f;
    return v->data[((size_t)k * (size_t)v->n[1] + (size_t)j) * (size_t)v->n[0] + (size_t)i];
}

/* The nearest voxel: floor(p + 1/2) per axis, 0 outside the box. */
static double nearest_voxel(const struct volume *v, const double p[3])
{
    long at[3];
    for (int a = 0; a < 3; a++) {
        double voxel = floor(p[a] + 0.5);
        if (!(voxel >= v->lo[a] && voxel < v->lo[a] + (double)v->n[a]))
            return 0.0; /* outside the box (or NaN); keeps the casts in range */
        at[a] = (long)voxel;
    }
    return volume_voxel(v, at[0], at[1], at[2]);
}

double volume_mu_index(const struct volume *v, const double p[3])
{
    if (v->filter == VOLUME_NEAREST)
        return v->density_scale * nearest_voxel(v, p);
    double base[3], f[3];
    for (int a = 0; a < 3; a++) {
        base[a] = floor(p[a]);
        f[a] = p[a] - base[a];
        /* Far outside the box (or NaN) mu is 0; this also keeps the casts below in range. */
        if (!(base[a] >= v->lo[a] - 1.0 && base[a] <= v->lo[a] + (double)v->n[a]))
            return 0.0;
    }
    long i = (long)base[0], j = (long)base[1], k = (long)base[2];
    double sum = 0;
    for (int corner = 0; corner < 8; corner++) {
        int dx = corner & 1, dy = corner >> 1 & 1, dz = corner >> 2 & 1;
        double w = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
        sum += w * volume_voxel(v, i + dx, j + dy, k + dz);
    }
    return v->density_scale * sum;
}

static void affine(const double m[3][4], const double in[3], double out[3])
{
    for (int r = 0; r < 3; r++)
        out[r] = m[r][0] * in[0] + m[r][1] * in[1] + m[r][2] * in[2] + m[r][3];
}

void volume_world_to_index(const struct volume *v, const double world[3], double index[3])
{
    affine(v->world_to_index, world, index);
}

void volume_index_to_world(const struct volume *v, const double index[3], double world[3])
{
    affine(v->index_to_world, index, world);
}

double volume_mu_world(const struct volume *v, const double world[3])
{
    double p[3];
    volume_world_to_index(v, world, p);
    return volume_mu_index(v, p);
}

void volume_support(const struct volume *v, double lo[3], double hi[3])
{
    for (int a = 0; a < 3; a++) {
        lo[a] = v->lo[a] - 1.0;
        hi[a] = (double)v->lo[a] + v->n[a];
    }
}

size_t volume_voxel_count(const struct volume *v)
{
    return (size_t)v->n[0] * (size_t)v->n[1] * (size_t)v->n[2];
}

void volume_value_range(const struct volume *v, double *min, double *max)
{
    size_t count = volume_voxel_count(v);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < count; i++) {
        lo = fmin(lo, v->data[i]);
        hi = fmax(hi, v->data[i]);
    }
    *min = lo;
    *max = hi;
}
