/* Counter-based random numbers: Random123's Philox4x32-10.
 *
 * The counter is (configuration, sample low word, sample high word, block) and the key is
 * (seed, stream), so every uniform is a pure function of the seed, the stream, the
 * configuration, the sample and the draw index. Each Philox call yields four uniforms. */
#ifndef TL_RNG_H
#define TL_RNG_H

#include "tl_common.h"
#include <Random123/philox.h>

typedef struct {
    philox4x32_ctr_t counter;
    philox4x32_key_t key;
    philox4x32_ctr_t block;
    tl_u32 next; /* index of the next unused word of block; 4 means empty */
} tl_rng;

TL_FUNC void tl_rng_init(tl_rng *rng, tl_u32 seed, tl_u32 stream, tl_u32 config, tl_u64 sample)
{
    rng->counter.v[0] = config;
    rng->counter.v[1] = (tl_u32)sample;
    rng->counter.v[2] = (tl_u32)(sample >> 32);
    rng->counter.v[3] = 0;
    rng->key.v[0] = seed;
    rng->key.v[1] = stream;
    rng->next = 4;
}

TL_FUNC tl_u32 tl_rng_bits(tl_rng *rng)
{
    if (rng->next == 4) {
        rng->block = philox4x32(rng->counter, rng->key);
        rng->counter.v[3]++;
        rng->next = 0;
    }
    return rng->block.v[rng->next++];
}

/* A float uniform on (0, 1]: never 0, so -log(u) is always finite. */
TL_FUNC float tl_rng_uniform_open0(tl_rng *rng)
{
    return (float)((tl_rng_bits(rng) >> 8) + 1u) * (1.0f / 16777216.0f);
}

#endif
