#include "cl/ceiling.h"

#include "cl/progress.h"
#include "core/fail.h"
#include "core/run.h"

#include <stdio.h>

/* One run of `blocks` blocks on every work-item; returns its wall time. */
static double run_once(struct device_runner *r, cl_kernel kernel, size_t items, tl_u32 blocks)
{
    CL_CHECK(clSetKernelArg(kernel, 4, sizeof blocks, &blocks));
    double start = monotonic_seconds();
    CL_CHECK(
        clEnqueueNDRangeKernel(r->session.queue, kernel, 1, NULL, &items, NULL, 0, NULL, NULL));
    CL_CHECK(clFinish(r->session.queue));
    return monotonic_seconds() - start;
}

void ceiling_measure(struct device_runner *r, int use_double, int repeat, double target,
                     double *seconds, struct ceiling *out)
{
    const struct device_kernel *k = &r->kernels[use_double];
    const struct config_class *c = &r->classes[use_double];
    const struct run_definition *run = r->setup->run;
    /* The ceiling alone, in the estimator's lanes, precision and sums: nothing in it depends
     * on the estimator or its sampling (the flights are an argument), so that one program
     * per variant serves the bench of every estimator and a cold cache compiles it once. */
    char options[160];
    snprintf(options, sizeof options,
             "-cl-std=CL1.2 -DTL_CEILING_ONLY -DTL_DOUBLE=%d -DTL_ACCUMULATE=%d -DTL_LANES=%d",
             use_double, k->variant.accumulate, k->variant.lanes);
    cl_program program = cl_build(&r->session, &r->target, options, NULL);
    cl_int status;
    cl_kernel kernel = clCreateKernel(program, "tl_ceiling", &status);
    CL_CHECK(status);
    /* Enough work-items to fill every compute unit many times over. */
    size_t items = (size_t)r->target.compute_units * 256u;
    size_t value = use_double ? sizeof(double) : sizeof(float);
    cl_mem sums =
        clCreateBuffer(r->session.context, CL_MEM_WRITE_ONLY, items * value, NULL, &status);
    CL_CHECK(status);
    /* A majorant of twice the profile's largest mu and its mean as the control: the
     * values change no operation, only the numbers. */
    double step = 0.5 / (run->profile.mu_max > 0.0 ? run->profile.mu_max : 1.0);
    double mu_c = run->profile.depth;
    tl_u32 kind = run->grid ? TL_PROFILE_GRID : run->profile.kind, knots = (tl_u32)c->knot_count;
    tl_u32 flights = run->sampling == TL_SAMPLING_TRACKING, seed = run->seed;
    float step_f = (float)step, mu_c_f = (float)mu_c;
    CL_CHECK(clSetKernelArg(kernel, 0, sizeof sums, &sums));
    CL_CHECK(clSetKernelArg(kernel, 1, sizeof k->profile, &k->profile));
    CL_CHECK(clSetKernelArg(kernel, 2, sizeof kind, &kind));
    CL_CHECK(clSetKernelArg(kernel, 3, sizeof knots, &knots));
    CL_CHECK(clSetKernelArg(kernel, 5, value, use_double ? (void *)&step : (void *)&step_f));
    CL_CHECK(clSetKernelArg(kernel, 6, value, use_double ? (void *)&mu_c : (void *)&mu_c_f));
    CL_CHECK(clSetKernelArg(kernel, 7, sizeof flights, &flights));
    CL_CHECK(clSetKernelArg(kernel, 8, sizeof seed, &seed));
    CL_CHECK(clSetKernelArg(kernel, 9, sizeof r->grid, &r->grid));

    /* A first run pays for any lazy compilation; the next ones size the timed runs. */
    tl_u32 blocks = 64;
    run_once(r, kernel, items, blocks);
    double first = run_once(r, kernel, items, blocks);
    while (first < 0.05 && blocks < (1u << 24)) {
        blocks *= 4u;
        first = run_once(r, kernel, items, blocks);
    }
    double wanted = (double)blocks * target / first;
    blocks = wanted < 16.0 ? 16u : wanted > (double)(1u << 28) ? (1u << 28) : (tl_u32)wanted;
    for (int i = 0; i < repeat; i++)
        seconds[i] = run_once(r, kernel, items, blocks);
    out->lookups = 4.0 * (double)k->variant.lanes * (double)blocks * (double)items;
    out->flights = (int)flights;
    clReleaseMemObject(sums);
    clReleaseKernel(kernel);
    clReleaseProgram(program);
}
