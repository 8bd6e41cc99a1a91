#include "cl/device_runner.h"

#include "cl/grid_bricks.h"
#include "cl/progress.h"
#include "core/fail.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static cl_mem make_buffer(cl_context context, cl_mem_flags flags, size_t size, const void *data)
{
    cl_int status;
    cl_mem buffer = clCreateBuffer(context, flags | (data ? CL_MEM_COPY_HOST_PTR : 0), size,
                                   (void *)data, &status);
    CL_CHECK(status);
    return buffer;
}

size_t device_runner_chunk_limit(const struct cl_target *target)
{
    /* A quarter of the device's memory, and never above 256 MB of records. */
    size_t limit = (size_t)(target->global_memory / 4) / sizeof(tl_chunk_f64);
    size_t cap = ((size_t)256 << 20) / sizeof(tl_chunk_f64);
    return limit < cap ? limit : cap;
}

static size_t preferred_local_size(const struct device_runner *r, const struct device_kernel *k)
{
    size_t limit = 0, multiple = 1;
    CL_CHECK(clGetKernelWorkGroupInfo(k->kernel, r->target.device, CL_KERNEL_WORK_GROUP_SIZE,
                                      sizeof limit, &limit, NULL));
    CL_CHECK(clGetKernelWorkGroupInfo(k->kernel, r->target.device,
                                      CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE, sizeof multiple,
                                      &multiple, NULL));
    size_t local = k->variant.local_size ? k->variant.local_size : 4 * multiple;
    return local > limit ? limit : local < 1 ? 1 : local;
}

static void build_kernel(struct device_runner *r, int use_double,
                         const struct variant_request *request)
{
    const struct config_class *c = &r->classes[use_double];
    struct device_kernel *k = &r->kernels[use_double];
    const struct run_definition *run = r->setup->run;
    cl_choose_variant(&r->target, use_double, request, &k->variant);
    snprintf(k->options, sizeof k->options,
             "-cl-std=CL1.2 -DTL_ESTIMATOR_NAME=%s -DTL_DOUBLE=%d -DTL_ACCUMULATE=%d "
             "-DTL_LANES=%d -DTL_SAMPLING=%u",
             estimator_ident(run->estimator), use_double, k->variant.accumulate, k->variant.lanes,
             run->sampling);
    k->program = cl_build(&r->session, &r->target, k->options, &k->kept_binary);
    cl_int status;
    k->kernel = clCreateKernel(k->program, "tl_estimate", &status);
    CL_CHECK(status);
    k->variant.local_size = preferred_local_size(r, k);
    k->configs = make_buffer(r->session.context, CL_MEM_READ_ONLY,
                             (size_t)c->count * c->record_size, c->records);
    size_t value = use_double ? sizeof(double) : sizeof(float);
    k->profile = make_buffer(r->session.context, CL_MEM_READ_ONLY,
                             (size_t)c->profile_values * value, c->profile);
}

/* Measures whether the driver caps a work-item's loop iterations (llvmpipe does, at 65535,
 * counting every loop of the work-item): no device query says so. The probe is a program of
 * its own, with the same options on every run, so compiled once into the driver's cache
 * (float-float sums: its types then need no fp64, which llvmpipe lacks). */
static tl_u32 measure_loop_cap(const struct device_runner *r)
{
    enum { TRIPS = 1 << 20 };
    cl_program program = cl_build(
        &r->session, &r->target,
        "-cl-std=CL1.2 -DTL_LOOP_PROBE_ONLY -DTL_ACCUMULATE=TL_ACCUMULATE_FLOAT_FLOAT", NULL);
    cl_int status;
    cl_kernel kernel = clCreateKernel(program, "tl_loop_probe", &status);
    CL_CHECK(status);
    tl_u32 trips = TRIPS, rounds = 0;
    cl_mem io = make_buffer(r->session.context, CL_MEM_READ_WRITE, sizeof trips, &trips);
    CL_CHECK(clSetKernelArg(kernel, 0, sizeof io, &io));
    size_t one = 1;
    CL_CHECK(clEnqueueNDRangeKernel(r->session.queue, kernel, 1, NULL, &one, &one, 0, NULL, NULL));
    CL_CHECK(clEnqueueReadBuffer(r->session.queue, io, CL_TRUE, 0, sizeof rounds, &rounds, 0, NULL,
                                 NULL));
    clReleaseMemObject(io);
    clReleaseKernel(kernel);
    clReleaseProgram(program);
    return rounds < trips ? rounds : 0u;
}

/* The driver-loop rounds a work-item may run under a loop cap: each round counts its own
 * iteration, the Philox rounds of its two blocks of uniforms (10 each) and, for each of its
 * four points, the profile's search of its knots; half the cap is left for the estimator's
 * own loops and the Poisson counts. The finish of each piece's work-item checks that no
 * loop was cut (tl_estimate), so a budget that was too large fails, never returns wrong
 * statistics. */
static tl_u64 loop_budget(tl_u32 cap, int knot_count)
{
    /* A test hook: no budget, as if the cap were not known, so that a test can show that a
     * cut loop is detected. */
    if (!cap || getenv("TRACKLAB_TEST_IGNORE_LOOP_CAP"))
        return UINT64_MAX;
    int search = 0;
    while ((1 << search) < knot_count + 1)
        search++;
    tl_u64 per_round = 1u + 2u * 10u + 4u * (tl_u64)(search + 2);
    return cap / 2u / per_round;
}

/* A test hook's number where the variable is set and not empty, else fallback. */
static unsigned long long test_limit(const char *variable, unsigned long long fallback)
{
    const char *hook = getenv(variable);
    return hook && *hook ? strtoull(hook, NULL, 10) : fallback;
}

/* The largest buffer the device allocates; TRACKLAB_TEST_MAX_ALLOC (bytes), a test hook,
 * stands in for it so that a test can brick or refuse a small grid. */
static cl_ulong largest_allocation(const struct cl_target *target)
{
    cl_ulong largest = 0;
    CL_CHECK(clGetDeviceInfo(target->device, CL_DEVICE_MAX_MEM_ALLOC_SIZE, sizeof largest, &largest,
                             NULL));
    return (cl_ulong)test_limit("TRACKLAB_TEST_MAX_ALLOC", largest);
}

int device_runner_check_grid(const struct cl_target *target, const struct run_definition *run)
{
    if (!run->grid)
        return 0;
    size_t dense = run->grid_values * sizeof *run->grid;
    cl_ulong largest = largest_allocation(target);
    if ((cl_ulong)dense <= largest)
        return 0;
    size_t bricks = run->grid_brick_values * sizeof *run->grid;
    if ((cl_ulong)bricks > largest)
        tl_usage_error("--lookup grid: the volume's %.0fx%.0fx%.0f voxels need %zu bytes on the "
                       "device dense and %zu as 8^3 bricks, beyond the largest allocation of "
                       "device [%d] %s (%llu bytes): give --lookup table",
                       (double)run->grid[0], (double)run->grid[1], (double)run->grid[2], dense,
                       bricks, target->index, target->name, (unsigned long long)largest);
    /* TRACKLAB_TEST_MAX_BRICKS, a test hook, lowers the index's limit. */
    size_t most = (size_t)test_limit("TRACKLAB_TEST_MAX_BRICKS", GRID_MAX_BRICKS);
    if (run->grid_brick_count > most)
        tl_usage_error("--lookup grid: the volume's %.0fx%.0fx%.0f voxels fill %zu bricks of "
                       "8^3, beyond the largest allocation of device [%d] %s dense, and more "
                       "than the %zu the bricks' index numbers: give --lookup table",
                       (double)run->grid[0], (double)run->grid[1], (double)run->grid[2],
                       run->grid_brick_count, target->index, target->name, most);
    return 1;
}

/* The run's voxel grid on the device, dense or as bricks where dense is beyond the device's
 * largest allocation, or one dummy value for table lookups (OpenCL buffers cannot be
 * empty). */
static cl_mem grid_buffer(const struct device_runner *r)
{
    static const float dummy = 0.0f;
    const struct run_definition *run = r->setup->run;
    if (!run->grid)
        return make_buffer(r->session.context, CL_MEM_READ_ONLY, sizeof dummy, &dummy);
    if (!device_runner_check_grid(&r->target, run))
        return make_buffer(r->session.context, CL_MEM_READ_ONLY,
                           run->grid_values * sizeof *run->grid, run->grid);
    float *bricks = grid_bricks(run->grid, run->grid_brick_values);
    cl_mem buffer = make_buffer(r->session.context, CL_MEM_READ_ONLY,
                                run->grid_brick_values * sizeof *bricks, bricks);
    free(bricks);
    return buffer;
}

void device_runner_open(struct device_runner *r, const struct cl_target *target,
                        const struct run_setup *setup, const struct config_class classes[2],
                        const struct variant_request *request)
{
    memset(r, 0, sizeof *r);
    r->target = *target;
    r->setup = setup;
    r->classes = classes;
    cl_session_open(&r->session, target);
    r->grid = grid_buffer(r);
    int measured = 0;
    for (int d = 0; d < 2; d++) {
        r->pieces[d] = 1;
        if (classes[d].count == 0)
            continue;
        build_kernel(r, d, request);
        if (!measured++)
            r->loop_cap = measure_loop_cap(r);
    }
    r->loop_budget = loop_budget(r->loop_cap, classes[0].knot_count > classes[1].knot_count
                                                  ? classes[0].knot_count
                                                  : classes[1].knot_count);
    for (int d = 0; d < 2; d++)
        if (classes[d].count > 0)
            r->pieces[d] = config_class_pieces(&classes[d], r->loop_budget);
    r->thresholds = make_buffer(r->session.context, CL_MEM_READ_ONLY,
                                (size_t)setup->poisson.count * sizeof *setup->poisson.words,
                                setup->poisson.words);
}

void device_runner_close(struct device_runner *r)
{
    for (int d = 0; d < 2; d++) {
        struct device_kernel *k = &r->kernels[d];
        if (!k->program)
            continue;
        clReleaseMemObject(k->configs);
        clReleaseMemObject(k->profile);
        clReleaseKernel(k->kernel);
        clReleaseProgram(k->program);
    }
    if (r->chunks)
        clReleaseMemObject(r->chunks);
    clReleaseMemObject(r->thresholds);
    clReleaseMemObject(r->grid);
    free(r->host_chunks);
    cl_session_close(&r->session);
    memset(r, 0, sizeof *r);
}

static void ensure_chunk_buffer(struct device_runner *r, size_t records)
{
    if (records <= r->chunk_capacity)
        return;
    if (r->chunks)
        clReleaseMemObject(r->chunks);
    free(r->host_chunks);
    r->chunk_capacity = records;
    r->chunks =
        make_buffer(r->session.context, CL_MEM_WRITE_ONLY, records * sizeof(tl_chunk_f64), NULL);
    r->host_chunks = malloc(records * sizeof(tl_chunk_f64));
    if (!r->host_chunks)
        tl_runtime_error("out of memory for %zu chunk records", records);
}

/* Every chunk record must hold its chunk's samples, and no loop of its work-items may have
 * been cut: a driver that caps a work-item's loop iterations (Mesa's llvmpipe) would
 * otherwise give statistics of fewer samples, or of a sample whose loop stopped early,
 * without a word. */
static void check_chunks(const struct device_runner *r, int count, uint64_t sample_begin,
                         int chunk_count, int incomplete, const struct moments *out)
{
    static const char *advice = "use another device, or configurations with fewer lookups per "
                                "sample";
    if (incomplete)
        tl_runtime_error("device [%d] %s cut the loops of %d work-item(s) short after %u "
                         "iterations (a driver's cap), under the budget tracklab set for it; %s",
                         r->target.index, r->target.name, incomplete, r->loop_cap, advice);
    uint64_t end = r->setup->run->sample_end;
    for (int k = 0; k < chunk_count; k++) {
        uint64_t begin = sample_begin + (uint64_t)k * TL_CHUNK_SAMPLES;
        uint64_t want = end - begin < TL_CHUNK_SAMPLES ? end - begin : TL_CHUNK_SAMPLES;
        for (int m = 0; m < count; m++) {
            const struct moments *got = &out[(size_t)m * (size_t)chunk_count + (size_t)k];
            uint64_t samples = got->count + got->nonfinite + got->truncated;
            if (samples != want)
                tl_runtime_error("device [%d] %s returned %llu of the %llu samples of a chunk: "
                                 "its driver stopped the kernel early; %s",
                                 r->target.index, r->target.name, (unsigned long long)samples,
                                 (unsigned long long)want, advice);
        }
    }
}

/* One launch: members [first, first + count), chunks [0, chunk_count) from sample_begin. */
static void launch(struct device_runner *r, int use_double, int first, int count,
                   uint64_t sample_begin, int chunk_count, struct moments *out)
{
    const struct config_class *c = &r->classes[use_double];
    struct device_kernel *k = &r->kernels[use_double];
    int pieces = r->pieces[use_double];
    size_t records = (size_t)count * (size_t)chunk_count * (size_t)pieces;
    ensure_chunk_buffer(r, records);
    tl_launch args = launch_template(r->setup);
    args.sample_begin = sample_begin;
    args.config_first = (tl_u32)first;
    args.config_count = (tl_u32)count;
    args.chunk_count = (tl_u32)chunk_count;
    args.pieces = (tl_u32)pieces;
    args.loop_budget = r->loop_budget;
    CL_CHECK(clSetKernelArg(k->kernel, TL_ARG_CONFIGS, sizeof k->configs, &k->configs));
    CL_CHECK(clSetKernelArg(k->kernel, TL_ARG_PROFILE, sizeof k->profile, &k->profile));
    CL_CHECK(clSetKernelArg(k->kernel, TL_ARG_THRESHOLDS, sizeof r->thresholds, &r->thresholds));
    CL_CHECK(clSetKernelArg(k->kernel, TL_ARG_CHUNKS, sizeof r->chunks, &r->chunks));
    CL_CHECK(clSetKernelArg(k->kernel, TL_ARG_LAUNCH, sizeof args, &args));
    CL_CHECK(clSetKernelArg(k->kernel, TL_ARG_GRID, sizeof r->grid, &r->grid));
    /* Dimension 0: configurations, each work-group's `pieces` times over (tl_estimate). */
    size_t local[2] = {k->variant.local_size, 1};
    size_t global[2] = {((size_t)count + local[0] - 1) / local[0] * local[0] * (size_t)pieces,
                        (size_t)chunk_count};
    double start = monotonic_seconds();
    CL_CHECK(
        clEnqueueNDRangeKernel(r->session.queue, k->kernel, 2, NULL, global, local, 0, NULL, NULL));
    CL_CHECK(clEnqueueReadBuffer(r->session.queue, r->chunks, CL_TRUE, 0,
                                 records * sizeof(tl_chunk_f64), r->host_chunks, 0, NULL, NULL));
    r->busy_seconds += monotonic_seconds() - start;
    r->launches++;
    int incomplete =
        chunks_to_moments(c, r->setup, first, count, chunk_count, pieces,
                          k->variant.accumulate == TL_ACCUMULATE_FLOAT_FLOAT, r->host_chunks, out);
    check_chunks(r, count, sample_begin, chunk_count, incomplete, out);
}

/* Members [first, first + count) over chunks [chunk_first, chunk_first + chunk_n) of rows
 * of row_chunks chunks in out, in launches that fit the record buffer. */
static void run_chunks(struct device_runner *r, int use_double, int first, int count,
                       uint64_t sample_begin, int chunk_first, int chunk_n, int row_chunks,
                       struct moments *out)
{
    size_t limit = device_runner_chunk_limit(&r->target);
    int per_launch = (int)(limit / ((size_t)chunk_n * (size_t)r->pieces[use_double]));
    uint64_t begin = sample_begin + (uint64_t)chunk_first * TL_CHUNK_SAMPLES;
    if (chunk_n == row_chunks) { /* whole rows: straight into out */
        for (int done = 0; done < count; done += per_launch) {
            int n = count - done < per_launch ? count - done : per_launch;
            launch(r, use_double, first + done, n, begin, chunk_n,
                   out + (size_t)done * (size_t)chunk_n);
        }
        return;
    }
    struct moments *part = malloc((size_t)chunk_n * sizeof *part);
    if (!part)
        tl_runtime_error("out of memory for %d chunks", chunk_n);
    for (int m = 0; m < count; m++) { /* one member at a time, its row's slice */
        launch(r, use_double, first + m, 1, begin, chunk_n, part);
        memcpy(out + (size_t)m * (size_t)row_chunks + (size_t)chunk_first, part,
               (size_t)chunk_n * sizeof *part);
    }
    free(part);
}

void device_runner_run(struct device_runner *r, int use_double, int first, int count,
                       uint64_t sample_begin, int chunk_count, struct moments *out)
{
    /* A configuration's chunks in pieces may exceed one launch's records: then slices. */
    size_t limit = device_runner_chunk_limit(&r->target);
    int slice = (int)(limit / (size_t)r->pieces[use_double]);
    if (slice >= chunk_count)
        slice = chunk_count;
    for (int k = 0; k < chunk_count; k += slice) {
        int n = chunk_count - k < slice ? chunk_count - k : slice;
        run_chunks(r, use_double, first, count, sample_begin, k, n, chunk_count, out);
    }
}

void device_kernel_describe(const struct device_kernel *k, const struct run_setup *setup,
                            int use_double, char *out, size_t size)
{
    const struct run_definition *run = setup->run;
    snprintf(out, size, "%s, %s sampling, %s per sample, %d lane%s, %s sums", run->estimator->name,
             estimator_sampling_name(run->estimator, run->sampling),
             use_double ? "double" : "float", k->variant.lanes, k->variant.lanes == 1 ? "" : "s",
             k->variant.accumulate == TL_ACCUMULATE_DOUBLE ? "double" : "float-float");
}
