#define _POSIX_C_SOURCE 200809L
#include "cl_device.h"

#include "fail.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

extern const char tl_kernel_source[]; /* generated at build time from kernels/ */

#define MAX_PLATFORMS 16
#define MAX_DEVICES 64

const char *cl_status_name(cl_int status)
{
    switch (status) {
#define NAME(code)                                                                                 \
    case code:                                                                                     \
        return #code
        NAME(CL_SUCCESS);
        NAME(CL_DEVICE_NOT_FOUND);
        NAME(CL_DEVICE_NOT_AVAILABLE);
        NAME(CL_COMPILER_NOT_AVAILABLE);
        NAME(CL_MEM_OBJECT_ALLOCATION_FAILURE);
        NAME(CL_OUT_OF_RESOURCES);
        NAME(CL_OUT_OF_HOST_MEMORY);
        NAME(CL_PROFILING_INFO_NOT_AVAILABLE);
        NAME(CL_MEM_COPY_OVERLAP);
        NAME(CL_IMAGE_FORMAT_MISMATCH);
        NAME(CL_IMAGE_FORMAT_NOT_SUPPORTED);
        NAME(CL_BUILD_PROGRAM_FAILURE);
        NAME(CL_MAP_FAILURE);
        NAME(CL_MISALIGNED_SUB_BUFFER_OFFSET);
        NAME(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST);
        NAME(CL_COMPILE_PROGRAM_FAILURE);
        NAME(CL_LINKER_NOT_AVAILABLE);
        NAME(CL_LINK_PROGRAM_FAILURE);
        NAME(CL_DEVICE_PARTITION_FAILED);
        NAME(CL_KERNEL_ARG_INFO_NOT_AVAILABLE);
        NAME(CL_INVALID_VALUE);
        NAME(CL_INVALID_DEVICE_TYPE);
        NAME(CL_INVALID_PLATFORM);
        NAME(CL_INVALID_DEVICE);
        NAME(CL_INVALID_CONTEXT);
        NAME(CL_INVALID_QUEUE_PROPERTIES);
        NAME(CL_INVALID_COMMAND_QUEUE);
        NAME(CL_INVALID_HOST_PTR);
        NAME(CL_INVALID_MEM_OBJECT);
        NAME(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR);
        NAME(CL_INVALID_IMAGE_SIZE);
        NAME(CL_INVALID_SAMPLER);
        NAME(CL_INVALID_BINARY);
        NAME(CL_INVALID_BUILD_OPTIONS);
        NAME(CL_INVALID_PROGRAM);
        NAME(CL_INVALID_PROGRAM_EXECUTABLE);
        NAME(CL_INVALID_KERNEL_NAME);
        NAME(CL_INVALID_KERNEL_DEFINITION);
        NAME(CL_INVALID_KERNEL);
        NAME(CL_INVALID_ARG_INDEX);
        NAME(CL_INVALID_ARG_VALUE);
        NAME(CL_INVALID_ARG_SIZE);
        NAME(CL_INVALID_KERNEL_ARGS);
        NAME(CL_INVALID_WORK_DIMENSION);
        NAME(CL_INVALID_WORK_GROUP_SIZE);
        NAME(CL_INVALID_WORK_ITEM_SIZE);
        NAME(CL_INVALID_GLOBAL_OFFSET);
        NAME(CL_INVALID_EVENT_WAIT_LIST);
        NAME(CL_INVALID_EVENT);
        NAME(CL_INVALID_OPERATION);
        NAME(CL_INVALID_GL_OBJECT);
        NAME(CL_INVALID_BUFFER_SIZE);
        NAME(CL_INVALID_MIP_LEVEL);
        NAME(CL_INVALID_GLOBAL_WORK_SIZE);
        NAME(CL_INVALID_PROPERTY);
        NAME(CL_INVALID_IMAGE_DESCRIPTOR);
        NAME(CL_INVALID_COMPILER_OPTIONS);
        NAME(CL_INVALID_LINKER_OPTIONS);
        NAME(CL_INVALID_DEVICE_PARTITION_COUNT);
#undef NAME
    case -1001:
        return "CL_PLATFORM_NOT_FOUND_KHR";
    default:
        return "unknown OpenCL status";
    }
}

void cl_check_status(cl_int status, const char *call, const char *file, int line)
{
    if (status != CL_SUCCESS)
        tl_runtime_error("%s:%d: %s failed: %s (%d)", file, line, call, cl_status_name(status),
                         (int)status);
}

static cl_uint find_platforms(cl_platform_id *platforms)
{
    cl_uint count = 0;
    cl_int status = clGetPlatformIDs(MAX_PLATFORMS, platforms, &count);
    if (status == -1001 || (status == CL_SUCCESS && count == 0))
        tl_runtime_error("no OpenCL platform found: install an OpenCL driver (for the CPU: the "
                         "pocl-opencl-icd package)");
    CL_CHECK(status);
    return count;
}

static void describe_device(struct cl_target *t)
{
    char extensions[8192] = "";
    CL_CHECK(clGetPlatformInfo(t->platform, CL_PLATFORM_NAME, sizeof t->platform_name,
                               t->platform_name, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_NAME, sizeof t->name, t->name, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_VERSION, sizeof t->version, t->version, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_TYPE, sizeof t->type, &t->type, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof t->compute_units,
                             &t->compute_units, NULL));
    clGetDeviceInfo(t->device, CL_DEVICE_EXTENSIONS, sizeof extensions - 1, extensions, NULL);
    t->has_fp64 = strstr(extensions, "cl_khr_fp64") != NULL;
}

/* Every device of every platform, in listing order; returns how many. */
static int enumerate_devices(struct cl_target *targets)
{
    cl_platform_id platforms[MAX_PLATFORMS];
    cl_uint platform_count = find_platforms(platforms);
    int count = 0;
    for (cl_uint p = 0; p < platform_count; p++) {
        cl_device_id devices[MAX_DEVICES];
        cl_uint device_count = 0;
        cl_int status =
            clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, MAX_DEVICES, devices, &device_count);
        if (status == CL_DEVICE_NOT_FOUND)
            continue;
        CL_CHECK(status);
        for (cl_uint d = 0; d < device_count && count < MAX_DEVICES; d++) {
            struct cl_target *t = &targets[count];
            t->platform = platforms[p];
            t->device = devices[d];
            t->index = count++;
            describe_device(t);
        }
    }
    return count;
}

static const char *type_name(cl_device_type type)
{
    return type & CL_DEVICE_TYPE_GPU ? "GPU" : type & CL_DEVICE_TYPE_CPU ? "CPU" : "other";
}

void cl_print_devices(FILE *out)
{
    static struct cl_target targets[MAX_DEVICES];
    int count = enumerate_devices(targets);
    const char *platform = "";
    for (int i = 0; i < count; i++) {
        if (strcmp(platform, targets[i].platform_name) != 0) {
            platform = targets[i].platform_name;
            fprintf(out, "platform: %s\n", platform);
        }
        fprintf(out, "  [%d] %s: %s, %s, %u compute units, fp64 %s\n", targets[i].index,
                type_name(targets[i].type), targets[i].name, targets[i].version,
                targets[i].compute_units, targets[i].has_fp64 ? "yes" : "no");
    }
    if (count == 0)
        fprintf(out, "no OpenCL devices\n");
}

static int contains_ignoring_case(const char *text, const char *part)
{
    size_t n = strlen(part);
    for (; *text; text++)
        if (strncasecmp(text, part, n) == 0)
            return 1;
    return n == 0;
}

static int parse_index(const char *spec)
{
    char *end;
    long value = strtol(spec, &end, 10);
    return *spec && *end == '\0' && value >= 0 && value < MAX_DEVICES ? (int)value : -1;
}

static int pick(const struct cl_target *targets, int count, const char *spec)
{
    if (!spec) {
        for (int i = 0; i < count; i++)
            if (targets[i].type & CL_DEVICE_TYPE_GPU)
                return i;
        for (int i = 0; i < count; i++)
            if (targets[i].type & CL_DEVICE_TYPE_CPU)
                return i;
        return count > 0 ? 0 : -1;
    }
    int index = parse_index(spec);
    if (index >= 0)
        return index < count ? index : -1;
    for (int i = 0; i < count; i++)
        if (contains_ignoring_case(targets[i].name, spec))
            return i;
    return -1;
}

void cl_choose_device(const char *spec, struct cl_target *target)
{
    static struct cl_target targets[MAX_DEVICES];
    int count = enumerate_devices(targets);
    int chosen = pick(targets, count, spec);
    if (chosen < 0 && spec)
        tl_usage_error("no OpenCL device matches --device '%s': run 'tracklab devices' to list "
                       "them and give an index or part of a name",
                       spec);
    if (chosen < 0)
        tl_runtime_error("no OpenCL device found: install an OpenCL driver (for the CPU: the "
                         "pocl-opencl-icd package)");
    *target = targets[chosen];
    if (!target->has_fp64)
        tl_runtime_error("device '%s' has no double precision (cl_khr_fp64), which tracklab "
                         "needs to accumulate statistics; choose another with --device",
                         target->name);
}

static void report_build_failure(cl_program program, cl_device_id device, const char *options)
{
    size_t size = 0;
    clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, NULL, &size);
    char *log = malloc(size + 1);
    if (log &&
        clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log, NULL) == CL_SUCCESS)
        log[size] = '\0';
    fprintf(stderr, "tracklab: OpenCL build log:\n%s\n", log ? log : "(unavailable)");
    free(log);
    tl_runtime_error("the kernel failed to build with options '%s' (log above)", options);
}

void cl_session_open(struct cl_session *session, const struct cl_target *target,
                     const char *build_options)
{
    cl_int status;
    session->context = clCreateContext(NULL, 1, &target->device, NULL, NULL, &status);
    CL_CHECK(status);
    session->queue = clCreateCommandQueue(session->context, target->device, 0, &status);
    CL_CHECK(status);
    const char *sources[] = {tl_kernel_source};
    session->program = clCreateProgramWithSource(session->context, 1, sources, NULL, &status);
    CL_CHECK(status);
    status = clBuildProgram(session->program, 1, &target->device, build_options, NULL, NULL);
    if (status == CL_BUILD_PROGRAM_FAILURE || status == CL_INVALID_BUILD_OPTIONS)
        report_build_failure(session->program, target->device, build_options);
    CL_CHECK(status);
}

void cl_session_close(struct cl_session *session)
{
    clReleaseProgram(session->program);
    clReleaseCommandQueue(session->queue);
    clReleaseContext(session->context);
}
