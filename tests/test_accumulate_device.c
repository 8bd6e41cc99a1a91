/* The float-float chunk sums of devices without fp64 (kernels/tl_accumulate.h) hold the
 * moments that plain float sums lose: a chunk of weights 1 + 1e-3 x noise summed about 0
 * (no shift to help) gives M2 to 1e-6 relative where plain float sums are off by tens of
 * percent, which this test also shows on the host so that it is known to be able to fail.
 * Run on the test device (TRACKLAB_TEST_DEVICE), for every lane width. */
#include "check.h"
#include "core/moments.h"
#include "device_test.h"

#include <math.h>
#include <stdlib.h>

enum { COUNT = 1024 };

static void make_weights(float *w)
{
    uint64_t state = 11;
    for (int i = 0; i < COUNT; i++) {
        state = state * 6364136223846793005u + 1442695040888963407u;
        double noise = (double)(state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
        w[i] = (float)(1.0 + 1e-3 * noise);
    }
}

/* The exact central moments of the float weights, in long double two-pass. */
static void exact_moments(const float *w, double *m2, double *m4)
{
    long double mean = 0;
    for (int i = 0; i < COUNT; i++)
        mean += w[i];
    mean /= COUNT;
    long double s2 = 0, s4 = 0;
    for (int i = 0; i < COUNT; i++) {
        long double d = w[i] - mean;
        s2 += d * d;
        s4 += d * d * d * d;
    }
    *m2 = (double)s2;
    *m4 = (double)s4;
}

/* What uncompensated float sums about 0 give for M2. */
static double plain_float_m2(const float *w)
{
    float s1 = 0.0f, s2 = 0.0f;
    for (int i = 0; i < COUNT; i++) {
        s1 += w[i];
        s2 += w[i] * w[i];
    }
    return (double)s2 - (double)s1 * (double)s1 / COUNT;
}

static void device_moments(const struct cl_target *target, int lanes, const float *w, float shift,
                           struct moments *out)
{
    struct cl_session session;
    cl_session_open(&session, target);
    cl_program program = test_program(&session, target, 0, TL_ACCUMULATE_FLOAT_FLOAT, lanes);
    cl_int status;
    cl_kernel kernel = clCreateKernel(program, "tl_accumulate_check", &status);
    CL_CHECK(status);
    cl_mem weights = clCreateBuffer(session.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                    COUNT * sizeof *w, (void *)w, &status);
    CL_CHECK(status);
    cl_mem chunk =
        clCreateBuffer(session.context, CL_MEM_WRITE_ONLY, sizeof(tl_chunk_ff), NULL, &status);
    CL_CHECK(status);
    tl_u32 count = COUNT;
    CL_CHECK(clSetKernelArg(kernel, 0, sizeof weights, &weights));
    CL_CHECK(clSetKernelArg(kernel, 1, sizeof count, &count));
    CL_CHECK(clSetKernelArg(kernel, 2, sizeof shift, &shift));
    CL_CHECK(clSetKernelArg(kernel, 3, sizeof chunk, &chunk));
    size_t one = 1;
    CL_CHECK(clEnqueueNDRangeKernel(session.queue, kernel, 1, NULL, &one, &one, 0, NULL, NULL));
    tl_chunk_ff result;
    CL_CHECK(clEnqueueReadBuffer(session.queue, chunk, CL_TRUE, 0, sizeof result, &result, 0, NULL,
                                 NULL));
    double sums[4];
    for (int k = 0; k < 4; k++)
        sums[k] = (double)result.hi[k] + (double)result.lo[k];
    moments_from_sums(out, &result.counts, sums, shift, 1.0);
    clReleaseMemObject(weights);
    clReleaseMemObject(chunk);
    clReleaseKernel(kernel);
    clReleaseProgram(program);
    cl_session_close(&session);
}

int main(void)
{
    struct cl_target target;
    test_device(&target);
    static float w[COUNT];
    make_weights(w);
    double m2, m4;
    exact_moments(w, &m2, &m4);
    const double tolerance = 1e-6;
    double plain = fabs(plain_float_m2(w) - m2) / m2;
    CHECK(plain > 1000 * tolerance,
          "plain float sums lose M2 only by %.3g: the test data must "
          "be harder",
          plain);
    static const int widths[] = {1, 4, 8, 16};
    for (int i = 0; i < 4; i++) {
        for (int shifted = 0; shifted < 2; shifted++) {
            struct moments m;
            device_moments(&target, widths[i], w, shifted ? 1.0f : 0.0f, &m);
            CHECK(m.count == COUNT, "%d lanes: %llu samples counted", widths[i],
                  (unsigned long long)m.count);
            double error = fabs(m.m2 - m2) / m2, error4 = fabs(m.m4 - m4) / m4;
            CHECK(error < tolerance,
                  "%d lanes, shift %d: float-float M2 off by %.3g (plain float "
                  "%.3g)",
                  widths[i], shifted, error, plain);
            /* About 0, M4 cancels to 1e-12 of the sums: no arithmetic keeps it; shifted, the
             * sums are the moments and must hold it. */
            if (shifted)
                CHECK(error4 < tolerance, "%d lanes, shift 1: M4 off by %.3g", widths[i], error4);
        }
    }
    printf("M2 relative error: plain float %.3g; float-float below %.1g on %s\n", plain, tolerance,
           target.name);
    return check_summary();
}
