#include "runner.h"

#include "fail.h"
#include "progress.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A launch should take about this long: short enough for a GPU watchdog and for progress
 * lines, long enough that launch overhead does not count. */
static const double TARGET_LAUNCH_SECONDS = 0.3;
/* Work-group sizes. On a CPU: wide for the simple kernel, so PoCL can try to vectorise
 * across work-items; one work-item for the lanes kernel, whose work-items are heavy and
 * vary in cost with mubar, so that the driver's dynamic hand-out of groups to threads
 * balances the plane. On a GPU: enough work-items per group to fill a multiprocessor;
 * neighbours in a group are neighbours in a row of the plane and cost about the same. */
enum { CPU_SIMPLE_LOCAL_SIZE = 64, CPU_LANES_LOCAL_SIZE = 1, GPU_LOCAL_SIZE = 128 };

void kernel_build_options(char *options, size_t size, tl_u32 estimator, tl_u32 profile_kind,
                          tl_u32 sampling, int lanes)
{
    snprintf(options, size,
             "-cl-std=CL1.2 -DTL_ESTIMATOR=%u -DTL_PROFILE_KIND=%u -DTL_SAMPLING=%u -DTL_LANES=%d",
             estimator, profile_kind, sampling, lanes);
}

static cl_mem make_buffer(cl_context context, cl_mem_flags flags, size_t size, void *data)
{
    cl_int status;
    cl_mem buffer = clCreateBuffer(context, flags | CL_MEM_COPY_HOST_PTR, size, data, &status);
    CL_CHECK(status);
    return buffer;
}

static size_t choose_local_size(const struct cl_target *target, cl_kernel kernel, int requested,
                                int lanes)
{
    size_t limit = 0;
    CL_CHECK(clGetKernelWorkGroupInfo(kernel, target->device, CL_KERNEL_WORK_GROUP_SIZE,
                                      sizeof limit, &limit, NULL));
    size_t local = requested > 0                       ? (size_t)requested
                   : target->type & CL_DEVICE_TYPE_GPU ? GPU_LOCAL_SIZE
                   : lanes > 0                         ? CPU_LANES_LOCAL_SIZE
                                                       : CPU_SIMPLE_LOCAL_SIZE;
    if (local > limit)
        local = limit;
    return local;
}

static tl_u64 next_batch_chunks(tl_u64 chunks, double seconds)
{
    double scaled =
        seconds > 0.0 ? (double)chunks * TARGET_LAUNCH_SECONDS / seconds : 4.0 * (double)chunks;
    if (scaled > 4.0 * (double)chunks)
        scaled = 4.0 * (double)chunks;
    return scaled < 1.0 ? 1 : (tl_u64)scaled;
}

void run_on_device(const struct cl_target *target, const struct run_spec *spec, tl_stats *stats,
                   struct run_totals *totals)
{
    char options[256];
    kernel_build_options(options, sizeof options, spec->estimator, spec->profile->kind,
                         spec->sampling, spec->lanes);
    struct cl_session session;
    cl_session_open(&session, target, options);
    cl_int status;
    cl_kernel kernel = clCreateKernel(session.program, "tl_estimate", &status);
    CL_CHECK(status);

    size_t count = (size_t)spec->config_count;
    struct knot_table tables = profile_knot_table(spec->profile);
    memset(stats, 0, count * sizeof *stats);
    cl_mem configs = make_buffer(session.context, CL_MEM_READ_ONLY, count * sizeof *spec->configs,
                                 (void *)spec->configs);
    cl_mem stats_buffer =
        make_buffer(session.context, CL_MEM_READ_WRITE, count * sizeof *stats, stats);
    cl_mem knot_z = make_buffer(session.context, CL_MEM_READ_ONLY,
                                (size_t)tables.count * sizeof(float), tables.z);
    cl_mem knot_g = make_buffer(session.context, CL_MEM_READ_ONLY,
                                (size_t)tables.count * sizeof(float), tables.g);

    tl_u32 config_count = (tl_u32)count, knot_count = (tl_u32)tables.count;
    float scale = (float)spec->profile->scale;
    CL_CHECK(clSetKernelArg(kernel, 0, sizeof configs, &configs));
    CL_CHECK(clSetKernelArg(kernel, 1, sizeof stats_buffer, &stats_buffer));
    CL_CHECK(clSetKernelArg(kernel, 2, sizeof config_count, &config_count));
    CL_CHECK(clSetKernelArg(kernel, 3, sizeof scale, &scale));
    CL_CHECK(clSetKernelArg(kernel, 4, sizeof knot_count, &knot_count));
    CL_CHECK(clSetKernelArg(kernel, 5, sizeof knot_z, &knot_z));
    CL_CHECK(clSetKernelArg(kernel, 6, sizeof knot_g, &knot_g));
    CL_CHECK(clSetKernelArg(kernel, 9, sizeof spec->seed, &spec->seed));
    CL_CHECK(clSetKernelArg(kernel, 10, sizeof spec->shift, &spec->shift));

    size_t local = choose_local_size(target, kernel, spec->local_size, spec->lanes);
    size_t global = (count + local - 1) / local * local;
    struct progress progress;
    progress_start(&progress, spec->label ? spec->label : target->name, spec->quiet);
    double start = monotonic_seconds(); /* launches only: the build is a one-off cost */
    tl_u64 chunks = spec->batch_chunks > 0 ? (tl_u64)spec->batch_chunks : 1;
    int launches = 0;
    for (tl_u64 begin = 0; begin < spec->samples;) {
        tl_u64 end = begin + chunks * TL_CHUNK_SAMPLES;
        if (end > spec->samples)
            end = spec->samples;
        CL_CHECK(clSetKernelArg(kernel, 7, sizeof begin, &begin));
        CL_CHECK(clSetKernelArg(kernel, 8, sizeof end, &end));
        double launch_start = monotonic_seconds();
        CL_CHECK(
            clEnqueueNDRangeKernel(session.queue, kernel, 1, NULL, &global, &local, 0, NULL, NULL));
        CL_CHECK(clFinish(session.queue));
        launches++;
        if (spec->batch_chunks == 0)
            chunks = next_batch_chunks(chunks, monotonic_seconds() - launch_start);
        begin = end;
        progress_update(&progress, (double)begin / (double)spec->samples,
                        (double)begin * (double)count);
    }
    CL_CHECK(clEnqueueReadBuffer(session.queue, stats_buffer, CL_TRUE, 0, count * sizeof *stats,
                                 stats, 0, NULL, NULL));
    progress_finish(&progress);
    run_totals_sum(stats, spec->config_count, totals);
    totals->seconds = monotonic_seconds() - start;
    totals->launches = launches;

    clReleaseMemObject(configs);
    clReleaseMemObject(stats_buffer);
    clReleaseMemObject(knot_z);
    clReleaseMemObject(knot_g);
    clReleaseKernel(kernel);
    cl_session_close(&session);
    knot_table_free(&tables);
}

void run_totals_sum(const tl_stats *stats, int count, struct run_totals *totals)
{
    memset(totals, 0, sizeof *totals);
    for (int i = 0; i < count; i++) {
        totals->samples += stats[i].count + stats[i].nonfinite;
        totals->lookups += stats[i].lookups;
        totals->nonfinite += stats[i].nonfinite;
    }
}
