#include "cl/grid_bricks.h"

#include "core/fail.h"

#include "../kernels/tl_profile.h"

#include <stdlib.h>
#include <string.h>

enum { BRICK = TL_GRID_BRICK, BRICK_VALUES = BRICK * BRICK * BRICK };

/* The bordered box's sizes m and brick counts b of a dense buffer. */
static void brick_shape(const float *dense, size_t m[3], size_t b[3])
{
    for (int a = 0; a < 3; a++) {
        m[a] = (size_t)dense[a] + 3u;
        b[a] = (m[a] + BRICK - 1) / BRICK;
    }
}

/* Copies brick (i, j, k) of the dense buffer into out (zeros past the bordered box); returns
 * whether any of its values is non-zero. */
static int copy_brick(const float *dense, const size_t m[3], size_t i, size_t j, size_t k,
                      float *out)
{
    int any = 0;
    for (size_t z = 0; z < BRICK; z++)
        for (size_t y = 0; y < BRICK; y++)
            for (size_t x = 0; x < BRICK; x++) {
                size_t q0 = i * BRICK + x, q1 = j * BRICK + y, q2 = k * BRICK + z;
                float value = q0 < m[0] && q1 < m[1] && q2 < m[2]
                                  ? dense[TL_GRID_HEADER + (q2 * m[1] + q1) * m[0] + q0]
                                  : 0.0f;
                out[(z * BRICK + y) * BRICK + x] = value;
                any |= value != 0.0f;
            }
    return any;
}

/* Fills the index (and, where bricks is not NULL, the bricks after the zero brick); returns
 * the number of bricks, the zero brick included. */
static size_t fill_bricks(const float *dense, float *index, float *bricks)
{
    size_t m[3], b[3], count = 1;
    float scratch[BRICK_VALUES];
    brick_shape(dense, m, b);
    for (size_t k = 0; k < b[2]; k++)
        for (size_t j = 0; j < b[1]; j++)
            for (size_t i = 0; i < b[0]; i++) {
                int any = copy_brick(dense, m, i, j, k, scratch);
                if (index)
                    index[(k * b[1] + j) * b[0] + i] = any ? (float)count : 0.0f;
                if (any && bricks)
                    memcpy(bricks + count * BRICK_VALUES, scratch, sizeof scratch);
                count += (size_t)any;
            }
    return count;
}

size_t grid_brick_values(const float *dense, size_t *bricks)
{
    size_t m[3], b[3];
    brick_shape(dense, m, b);
    *bricks = fill_bricks(dense, NULL, NULL);
    return TL_GRID_HEADER + b[0] * b[1] * b[2] + *bricks * BRICK_VALUES;
}

float *grid_bricks(const float *dense, size_t values)
{
    size_t m[3], b[3];
    brick_shape(dense, m, b);
    size_t index_count = b[0] * b[1] * b[2];
    float *grid = calloc(values, sizeof *grid);
    if (!grid)
        tl_runtime_error("out of memory for %zu values of bricks", values);
    for (int a = 0; a < 3; a++) {
        grid[a] = dense[a];
        grid[4 + a] = (float)b[a];
    }
    grid[3] = (float)TL_GRID_BRICKS;
    grid[7] = dense[7]; /* the filter */
    fill_bricks(dense, grid + TL_GRID_HEADER, grid + TL_GRID_HEADER + index_count);
    return grid;
}
