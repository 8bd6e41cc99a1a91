/* The lanes kernel computes Philox4x32-10 itself, on vectors (kernels/tl_lanes.h); it must
 * be Random123's philox4x32 exactly, word for word, or the two kernels would sample
 * different numbers. The same macro, instantiated here for one 32-bit lane, is checked
 * against Random123 over counters and keys that exercise every word; test_philox_device
 * checks what the device compiles, vector multiplies included. */
#include "check.h"

#include "../kernels/tl_lanes.h"

#include <stdint.h>

static uint32_t mul_hi_u32(uint32_t a, uint32_t b)
{
    return (uint32_t)(((uint64_t)a * b) >> 32);
}

TL_DEFINE_PHILOX(philox_one_lane, uint32_t, mul_hi_u32)

static uint32_t next_word(uint64_t *state) /* splitmix64, only to spread test inputs */
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return (uint32_t)(z ^ (z >> 31));
}

int main(void)
{
    uint64_t state = 2014;
    int mismatches = 0;
    for (int trial = 0; trial < 100000; trial++) {
        philox4x32_ctr_t counter;
        philox4x32_key_t key;
        for (int w = 0; w < 4; w++)
            counter.v[w] =
                trial < 16 ? (uint32_t)(trial & (1 << w) ? 0xFFFFFFFFu : 0u) : next_word(&state);
        key.v[0] = next_word(&state);
        key.v[1] = next_word(&state);
        philox4x32_ctr_t want = philox4x32(counter, key);
        uint32_t got[4] = {counter.v[0], counter.v[1], counter.v[2], counter.v[3]};
        philox_one_lane(got, key.v[0], key.v[1]);
        for (int w = 0; w < 4; w++)
            mismatches += got[w] != want.v[w];
    }
    CHECK(mismatches == 0, "%d words differ from Random123's philox4x32", mismatches);
    /* Random123's known answer for counter 0, key 0 (its kat_vectors). */
    uint32_t zero[4] = {0, 0, 0, 0};
    philox_one_lane(zero, 0, 0);
    CHECK(zero[0] == 0x6627e8d5u && zero[1] == 0xe169c58du && zero[2] == 0xbc57ac4cu &&
              zero[3] == 0x9b00dbd8u,
          "known answer: %08x %08x %08x %08x", zero[0], zero[1], zero[2], zero[3]);
    return check_summary();
}
