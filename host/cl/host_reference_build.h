/* The body of host_reference_f32.c and host_reference_f64.c, which set TL_DOUBLE and
 * HOST_REFERENCE_RUN first: every estimator's driver in that precision, and the loop over
 * (configuration, chunk) pairs. */
#include "cl/host_reference.h"

#include "../kernels/tl_estimators.h"

#include "tl_driver_instances.h" /* generated: tl_driver.h once per estimator */

typedef void (*chunk_function)(tl_chunk *out, const tl_config *config, const tl_profile *profile,
                               const tl_u32 *thresholds, tl_u32 seed, tl_u32 stream,
                               tl_u32 sampling, tl_u64 chunk_begin, tl_u32 chunk_size);

static const struct {
    unsigned id;
    chunk_function run;
} drivers[] = {
#define TL_ESTIMATOR(id, name) {id, tl_##name##_run_chunk},
#include "../kernels/estimators/list.h"
#undef TL_ESTIMATOR
};

void HOST_REFERENCE_RUN(const struct run_setup *setup, const struct config_class *c, int first,
                        int count, uint64_t sample_begin, int chunk_count, tl_chunk_f64 *chunks)
{
    unsigned id = estimator_id(setup->run->estimator);
    chunk_function run = NULL;
    for (size_t i = 0; i < sizeof drivers / sizeof drivers[0]; i++)
        if (drivers[i].id == id)
            run = drivers[i].run;
    const tl_real *data = c->profile;
    const tl_config *records = (const tl_config *)c->records + first;
    const struct run_definition *r = setup->run;
    long pairs = (long)count * chunk_count;
#pragma omp parallel for schedule(dynamic, 1)
    for (long p = 0; p < pairs; p++) {
        int m = (int)(p / chunk_count), k = (int)(p % chunk_count);
        uint64_t begin = sample_begin + (uint64_t)k * TL_CHUNK_SAMPLES;
        uint64_t rest = r->sample_end > begin ? r->sample_end - begin : 0;
        tl_u32 size = rest < TL_CHUNK_SAMPLES ? (tl_u32)rest : TL_CHUNK_SAMPLES;
        tl_u32 kind = r->grid ? TL_PROFILE_GRID : r->profile.kind;
        tl_profile profile = tl_profile_at(kind, records[m].knot_count, records[m].segment_count,
                                           data + records[m].profile_first, r->grid);
        run(&chunks[p], &records[m], &profile, setup->poisson.words, r->seed, r->stream,
            r->sampling, begin, size);
    }
}
