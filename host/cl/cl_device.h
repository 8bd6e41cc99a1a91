/* OpenCL platforms and devices: listing, choosing, the kernel variant a device gets, and
 * building the kernels. */
#ifndef TL_CL_DEVICE_H
#define TL_CL_DEVICE_H

#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <stdio.h>

#define MAX_DEVICES 64

struct cl_target {
    cl_platform_id platform;
    cl_device_id device;
    int index; /* as listed by 'tracklab devices' */
    char name[256];
    char platform_name[256];
    char platform_version[256];
    char version[128];        /* CL_DEVICE_VERSION */
    char driver_version[128]; /* CL_DRIVER_VERSION */
    char c_version[128];      /* CL_DEVICE_OPENCL_C_VERSION */
    cl_device_type type;
    int has_fp64;
    int c_version_ok; /* OpenCL C 1.2 or later, which the kernels are written in */
    cl_uint compute_units;
    cl_uint float_width, double_width; /* native vector widths */
    size_t max_work_group;
    cl_ulong local_memory, global_memory;
};

/* The kernel a device gets, and why. */
struct kernel_variant {
    int lanes;      /* 1, 4, 8 or 16 samples in flight per work-item */
    int accumulate; /* TL_ACCUMULATE_DOUBLE or TL_ACCUMULATE_FLOAT_FLOAT */
    size_t local_size;
    char reason[256];
};

/* Requests from the command line; 0 (or -1 for accumulate) leaves the choice to the
 * device. */
struct variant_request {
    int lanes;
    int accumulate;
    int local_size;
};

/* The name of an OpenCL status code ("CL_OUT_OF_RESOURCES"). */
const char *cl_status_name(cl_int status);

/* Exits with a runtime error naming the call, file and line unless status is CL_SUCCESS. */
void cl_check_status(cl_int status, const char *call, const char *file, int line);
#define CL_CHECK(call) cl_check_status((call), #call, __FILE__, __LINE__)

/* Every device of every platform, in listing order; returns how many (0 with no driver:
 * then *no_platform is set). */
int cl_list_devices(struct cl_target *targets, int *no_platform);

/* Prints every platform and device with its versions, fp64 support and the variant
 * tracklab would choose, with the reason. */
void cl_print_devices(FILE *out);

/* spec: NULL (the first GPU, else the first CPU device, skipping devices tracklab cannot
 * use with a warning), an index from cl_print_devices, or a case-insensitive part of a
 * device name. A spec that matches nothing, or a chosen device tracklab cannot use, is a
 * usage error naming the devices that would do; no platform at all is a runtime error. */
void cl_choose_device(const char *spec, struct cl_target *target);

/* "all" or a comma-separated list of specs: fills targets, returns how many. */
int cl_choose_devices(const char *spec, struct cl_target *targets, int capacity);

/* Refuses (exit 2) what a device cannot do of what was asked: double sums without fp64, a
 * work-group larger than its largest. */
void cl_check_variant_request(const struct cl_target *target,
                              const struct variant_request *request);

/* The variant for a device: lanes from its native vector width for the per-sample type,
 * float-float accumulation without fp64, the local size from the device (a work-item per
 * group for lanes > 1, so the driver hands out configurations dynamically; else a multiple
 * of its preferred group size). */
void cl_choose_variant(const struct cl_target *target, int use_double,
                       const struct variant_request *request, struct kernel_variant *variant);

struct cl_session {
    cl_context context;
    cl_command_queue queue;
};

/* A queue on the device's context, which the process keeps (one per device) from the
 * first session on, with the programs built in it. */
void cl_session_open(struct cl_session *session, const struct cl_target *target);
void cl_session_close(struct cl_session *session);

/* The embedded kernel source built with options, once per context and options in a process
 * (later calls get the same program, retained: release it as one built), from the binary
 * kept by an earlier process where there is one (cl/program_cache.h; *kept_binary, unless
 * NULL, says whether it was); a build failure exits with the device's name, the options and
 * the compiler's log (status 1). */
cl_program cl_build(const struct cl_session *session, const struct cl_target *target,
                    const char *options, int *kept_binary);

#endif
