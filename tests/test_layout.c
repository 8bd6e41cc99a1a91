/* The structs shared by host and device have one layout on both sides: the device reports
 * sizes and offsets through the tl_layout kernel, for float and double configurations and
 * for double and float-float chunk sums, and they must equal the host's. */
#include "check.h"
#include "device_test.h"

#include "../kernels/tl_common.h"

#include <stddef.h>

_Static_assert(sizeof(tl_config_f32) == 64, "tl_config_f32 is 64 bytes");
_Static_assert(sizeof(tl_config_f64) == 96, "tl_config_f64 is 96 bytes");
_Static_assert(sizeof(tl_chunk_f64) == 72 && sizeof(tl_chunk_ff) == 72, "chunks are 72 bytes");
_Static_assert(sizeof(tl_launch) == 64, "tl_launch is 64 bytes");

enum { FIELDS = 19 }; /* what tl_layout reports */

#define HOST_LAYOUT(config, chunk, sums)                                                           \
    {                                                                                              \
        sizeof(config), offsetof(config, index), offsetof(config, max_points),                     \
            offsetof(config, param), offsetof(config, shift), sizeof(chunk),                       \
            offsetof(chunk, counts.count), offsetof(chunk, counts.truncated),                      \
            offsetof(chunk, counts.lookups), offsetof(chunk, sums), sizeof(tl_launch),             \
            offsetof(tl_launch, sample_end), offsetof(tl_launch, config_count),                    \
            offsetof(tl_launch, profile_kind), offsetof(tl_launch, loop_budget),                   \
            offsetof(tl_launch, loop_check), offsetof(chunk, counts.complete),                     \
            offsetof(config, profile_first), offsetof(chunk, counts.crossings_squared)             \
    }

static void check_variant(const struct cl_target *target, int use_double, int accumulate)
{
    struct cl_session session;
    cl_session_open(&session, target);
    cl_program program = test_program(&session, target, use_double, accumulate, 1);
    cl_int status;
    cl_kernel kernel = clCreateKernel(program, "tl_layout", &status);
    CL_CHECK(status);
    tl_u32 device[FIELDS] = {0};
    cl_mem out = clCreateBuffer(session.context, CL_MEM_WRITE_ONLY, sizeof device, NULL, &status);
    CL_CHECK(status);
    CL_CHECK(clSetKernelArg(kernel, 0, sizeof out, &out));
    size_t one = 1;
    CL_CHECK(clEnqueueNDRangeKernel(session.queue, kernel, 1, NULL, &one, &one, 0, NULL, NULL));
    CL_CHECK(
        clEnqueueReadBuffer(session.queue, out, CL_TRUE, 0, sizeof device, device, 0, NULL, NULL));
    const tl_u32 f32_f64[FIELDS] = HOST_LAYOUT(tl_config_f32, tl_chunk_f64, sum);
    const tl_u32 f64_f64[FIELDS] = HOST_LAYOUT(tl_config_f64, tl_chunk_f64, sum);
    const tl_u32 f32_ff[FIELDS] = HOST_LAYOUT(tl_config_f32, tl_chunk_ff, hi);
    const tl_u32 *host = use_double ? f64_f64 : accumulate ? f32_ff : f32_f64;
    for (int i = 0; i < FIELDS; i++)
        CHECK(device[i] == host[i], "double %d, float-float %d, field %d: device %u, host %u",
              use_double, accumulate, i, device[i], host[i]);
    clReleaseMemObject(out);
    clReleaseKernel(kernel);
    clReleaseProgram(program);
    cl_session_close(&session);
}

int main(void)
{
    struct cl_target target;
    test_device(&target);
    check_variant(&target, 0, TL_ACCUMULATE_FLOAT_FLOAT);
    if (target.has_fp64) {
        check_variant(&target, 0, TL_ACCUMULATE_DOUBLE);
        check_variant(&target, 1, TL_ACCUMULATE_DOUBLE);
    } else {
        printf("no fp64 on %s: the double layouts are not checked\n", target.name);
    }
    return check_summary();
}
