/* The structs shared by host and device must have one layout on both sides: the device
 * reports sizes and offsets through the tl_layout kernel and they must equal the host's. */
#include "check.h"
#include "cl_device.h"
#include "runner.h"

#include "../kernels/tl_common.h"

#include <stddef.h>

_Static_assert(sizeof(tl_config) == 16, "tl_config is 16 bytes");
_Static_assert(sizeof(tl_stats) == 48, "tl_stats is 48 bytes");
_Static_assert(offsetof(tl_stats, mean) % 8 == 0, "doubles are aligned");

int main(void)
{
    struct cl_target target;
    cl_choose_device(NULL, &target);
    char options[256];
    kernel_build_options(options, sizeof options, TL_ESTIMATOR_RRT, TL_PROFILE_CONST,
                         TL_SAMPLING_TRACKING, 16);
    struct cl_session session;
    cl_session_open(&session, &target, options);
    cl_int status;
    cl_kernel kernel = clCreateKernel(session.program, "tl_layout", &status);
    CL_CHECK(status);
    tl_u32 device[10] = {0};
    cl_mem out = clCreateBuffer(session.context, CL_MEM_WRITE_ONLY, sizeof device, NULL, &status);
    CL_CHECK(status);
    CL_CHECK(clSetKernelArg(kernel, 0, sizeof out, &out));
    size_t one = 1;
    CL_CHECK(clEnqueueNDRangeKernel(session.queue, kernel, 1, NULL, &one, &one, 0, NULL, NULL));
    CL_CHECK(
        clEnqueueReadBuffer(session.queue, out, CL_TRUE, 0, sizeof device, device, 0, NULL, NULL));
    const tl_u32 host[10] = {sizeof(tl_config),
                             offsetof(tl_config, weight_scale),
                             offsetof(tl_config, mubar),
                             offsetof(tl_config, mu_c),
                             sizeof(tl_stats),
                             offsetof(tl_stats, count),
                             offsetof(tl_stats, lookups),
                             offsetof(tl_stats, nonfinite),
                             offsetof(tl_stats, mean),
                             offsetof(tl_stats, m2)};
    static const char *what[10] = {
        "sizeof tl_config", "weight_scale", "mubar", "mu_c", "sizeof tl_stats", "count",
        "lookups",          "nonfinite",    "mean",  "m2"};
    for (int i = 0; i < 10; i++)
        CHECK(device[i] == host[i], "%s: device %u, host %u on %s", what[i], device[i], host[i],
              target.name);
    clReleaseMemObject(out);
    clReleaseKernel(kernel);
    cl_session_close(&session);
    return check_summary();
}
