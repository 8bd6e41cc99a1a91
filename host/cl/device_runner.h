/* One OpenCL device running chunks of a run: its kernels (one build per precision class),
 * buffers, and launches whose chunk records come back as moments. */
#ifndef TL_CL_DEVICE_RUNNER_H
#define TL_CL_DEVICE_RUNNER_H

#include "cl/cl_device.h"
#include "cl/kernel_data.h"

struct device_kernel {
    cl_program program;
    cl_kernel kernel;
    cl_mem configs, profile;
    struct kernel_variant variant;
    char options[256];
    int kept_binary; /* the program came from the program cache */
};

struct device_runner {
    struct cl_target target;
    struct cl_session session;
    const struct run_setup *setup;
    const struct config_class *classes; /* [2] */
    struct device_kernel kernels[2];    /* by use_double; built where the class has members */
    tl_u32 loop_cap;                    /* loop iterations a work-item may run; 0: no cap */
    tl_u64 loop_budget;                 /* the driver-loop rounds that leaves (tl_launch) */
    int pieces[2];                      /* work-items per chunk, by use_double */
    cl_mem thresholds;
    cl_mem grid; /* grid lookups' voxels (a dummy value for table lookups) */
    cl_mem chunks;
    size_t chunk_capacity; /* records the chunk buffer holds */
    void *host_chunks;
    double busy_seconds; /* launches and transfers since it was opened */
    uint64_t launches;
};

/* Opens the device and builds the kernels the setup's classes need. */
void device_runner_open(struct device_runner *r, const struct cl_target *target,
                        const struct run_setup *setup, const struct config_class classes[2],
                        const struct variant_request *request);
void device_runner_close(struct device_runner *r);

/* Whether a run's voxel grid (grid lookups) goes to the device as bricks: 1 where its dense
 * layout is beyond the device's largest allocation; beyond it as bricks too, a usage error
 * naming the sizes and the limit (device_runner_open checks it too; render checks it before
 * anything is printed or written). */
int device_runner_check_grid(const struct cl_target *target, const struct run_definition *run);

/* Runs chunks [0, chunk_count) from sample_begin for class members [first, first + count)
 * and writes their moments (member-major). Splits into several launches where the chunk
 * buffer would be too large. */
void device_runner_run(struct device_runner *r, int use_double, int first, int count,
                       uint64_t sample_begin, int chunk_count, struct moments *out);

/* The most chunk records one launch may return (bounds the round's size). */
size_t device_runner_chunk_limit(const struct cl_target *target);

/* "rrt, tracking sampling, float, 16 lanes, double sums" for the outputs' metadata. */
void device_kernel_describe(const struct device_kernel *k, const struct run_setup *setup,
                            int use_double, char *out, size_t size);

#endif
