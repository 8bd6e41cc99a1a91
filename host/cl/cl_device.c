#define _POSIX_C_SOURCE 200809L
#include "cl/cl_device.h"

#include "cl/program_cache.h"

#include "core/fail.h"
#include "core/text.h"

#include "../kernels/tl_common.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

extern const char tl_kernel_source[]; /* generated at build time from kernels/ */

#define MAX_PLATFORMS 16

static void device_text(cl_device_id device, cl_device_info what, char *out, size_t size)
{
    out[0] = '\0';
    if (clGetDeviceInfo(device, what, size - 1, out, NULL) != CL_SUCCESS)
        out[0] = '\0';
    out[size - 1] = '\0';
}

/* OpenCL C major.minor from "OpenCL C 1.2 ..." */
static int c_version_at_least_1_2(const char *text)
{
    int major = 0, minor = 0;
    if (sscanf(text, "OpenCL C %d.%d", &major, &minor) != 2)
        return 0;
    return major > 1 || (major == 1 && minor >= 2);
}

static void describe_device(struct cl_target *t)
{
    char extensions[8192];
    clGetPlatformInfo(t->platform, CL_PLATFORM_NAME, sizeof t->platform_name, t->platform_name,
                      NULL);
    clGetPlatformInfo(t->platform, CL_PLATFORM_VERSION, sizeof t->platform_version,
                      t->platform_version, NULL);
    device_text(t->device, CL_DEVICE_NAME, t->name, sizeof t->name);
    device_text(t->device, CL_DEVICE_VERSION, t->version, sizeof t->version);
    device_text(t->device, CL_DRIVER_VERSION, t->driver_version, sizeof t->driver_version);
    device_text(t->device, CL_DEVICE_OPENCL_C_VERSION, t->c_version, sizeof t->c_version);
    device_text(t->device, CL_DEVICE_EXTENSIONS, extensions, sizeof extensions);
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_TYPE, sizeof t->type, &t->type, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof t->compute_units,
                             &t->compute_units, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT, sizeof t->float_width,
                             &t->float_width, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_NATIVE_VECTOR_WIDTH_DOUBLE,
                             sizeof t->double_width, &t->double_width, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_MAX_WORK_GROUP_SIZE, sizeof t->max_work_group,
                             &t->max_work_group, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_LOCAL_MEM_SIZE, sizeof t->local_memory,
                             &t->local_memory, NULL));
    CL_CHECK(clGetDeviceInfo(t->device, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof t->global_memory,
                             &t->global_memory, NULL));
    t->has_fp64 = strstr(extensions, "cl_khr_fp64") != NULL;
    t->c_version_ok = c_version_at_least_1_2(t->c_version);
}

int cl_list_devices(struct cl_target *targets, int *no_platform)
{
    cl_platform_id platforms[MAX_PLATFORMS];
    cl_uint platform_count = 0;
    cl_int status = clGetPlatformIDs(MAX_PLATFORMS, platforms, &platform_count);
    *no_platform = status == -1001 || (status == CL_SUCCESS && platform_count == 0);
    if (*no_platform)
        return 0;
    CL_CHECK(status);
    int count = 0;
    for (cl_uint p = 0; p < platform_count && p < MAX_PLATFORMS; p++) {
        cl_device_id devices[MAX_DEVICES];
        cl_uint device_count = 0;
        status =
            clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, MAX_DEVICES, devices, &device_count);
        if (status == CL_DEVICE_NOT_FOUND)
            continue;
        CL_CHECK(status);
        for (cl_uint d = 0; d < device_count && count < MAX_DEVICES; d++) {
            struct cl_target *t = &targets[count];
            memset(t, 0, sizeof *t);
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

static int nearest_lanes(cl_uint width)
{
    return width >= 16 ? 16 : width >= 8 ? 8 : width >= 4 ? 4 : 1;
}

void cl_check_variant_request(const struct cl_target *t, const struct variant_request *request)
{
    if (request->accumulate == TL_ACCUMULATE_DOUBLE && !t->has_fp64)
        tl_usage_error("--accumulate double needs fp64, which device [%d] %s lacks: use "
                       "--accumulate auto (float-float there)",
                       t->index, t->name);
    if (request->local_size > 0 && (size_t)request->local_size > t->max_work_group)
        tl_usage_error("--local-size %d exceeds the largest work-group of device [%d] %s (%zu): "
                       "give at most that",
                       request->local_size, t->index, t->name, t->max_work_group);
}

void cl_choose_variant(const struct cl_target *t, int use_double,
                       const struct variant_request *request, struct kernel_variant *v)
{
    if (request)
        cl_check_variant_request(t, request);
    cl_uint width = use_double ? t->double_width : t->float_width;
    char lanes_why[96], local_why[96];
    if (request && request->lanes > 0) {
        v->lanes = request->lanes;
        snprintf(lanes_why, sizeof lanes_why, "%d lane%s as asked", v->lanes,
                 v->lanes == 1 ? "" : "s");
    } else {
        v->lanes = nearest_lanes(width);
        snprintf(lanes_why, sizeof lanes_why, "%d lane%s (native %s vector width %u)", v->lanes,
                 v->lanes == 1 ? "" : "s", use_double ? "double" : "float", width);
    }
    const char *accumulate_why = t->has_fp64 ? "(fp64)" : "(no fp64)";
    if (use_double) {
        /* double per-sample arithmetic has fp64, and float-float sums would lose its digits */
        v->accumulate = TL_ACCUMULATE_DOUBLE;
        accumulate_why = "(double per sample)";
    } else if (request && request->accumulate >= 0) {
        v->accumulate = request->accumulate;
        accumulate_why = "(as asked)";
    } else {
        v->accumulate = t->has_fp64 ? TL_ACCUMULATE_DOUBLE : TL_ACCUMULATE_FLOAT_FLOAT;
    }
    /* The preferred multiple is a kernel's property; 32 covers the warps and wavefronts of
     * GPUs and llvmpipe's SIMD width alike until the built kernel is asked. */
    if (request && request->local_size > 0) {
        v->local_size = (size_t)request->local_size;
        snprintf(local_why, sizeof local_why, "local size %zu as asked", v->local_size);
    } else if (v->lanes > 1) {
        v->local_size = 1;
        snprintf(local_why, sizeof local_why,
                 "local size 1 (heavy work-items, handed out dynamically)");
    } else {
        v->local_size = 0; /* 4x the kernel's preferred multiple, once it is built */
        snprintf(local_why, sizeof local_why, "local size 4x the kernel's preferred multiple");
    }
    if (v->local_size > t->max_work_group)
        v->local_size = t->max_work_group;
    snprintf(v->reason, sizeof v->reason, "%s; %s sums %s; %s", lanes_why,
             v->accumulate == TL_ACCUMULATE_DOUBLE ? "double" : "float-float", accumulate_why,
             local_why);
}

void cl_print_devices(FILE *out)
{
    static struct cl_target targets[MAX_DEVICES];
    int no_platform;
    int count = cl_list_devices(targets, &no_platform);
    const char *platform = "";
    for (int i = 0; i < count; i++) {
        const struct cl_target *t = &targets[i];
        if (strcmp(platform, t->platform_name) != 0) {
            platform = t->platform_name;
            fprintf(out, "platform: %s (%s)\n", platform, t->platform_version);
        }
        fprintf(out, "  [%d] %s: %s, %s, driver %s, %u compute units, fp64 %s\n", t->index,
                type_name(t->type), t->name, t->version, t->driver_version, t->compute_units,
                t->has_fp64 ? "yes" : "no");
        if (!t->c_version_ok) {
            fprintf(out, "      not usable: %s; tracklab's kernels need OpenCL C 1.2\n",
                    t->c_version);
            continue;
        }
        struct kernel_variant v;
        cl_choose_variant(t, 0, NULL, &v);
        fprintf(out, "      variant: %s\n", v.reason);
    }
    if (count == 0)
        fprintf(out, "no OpenCL devices%s\n",
                no_platform ? " (no OpenCL platform: install a driver, for the CPU the "
                              "pocl-opencl-icd package)"
                            : "");
}

static int contains_ignoring_case(const char *text, const char *part)
{
    size_t n = strlen(part);
    for (; *text; text++)
        if (strncasecmp(text, part, n) == 0)
            return 1;
    return 0;
}

static int parse_index(const char *spec)
{
    char *end;
    long value = strtol(spec, &end, 10);
    return *spec && *end == '\0' && value >= 0 && value < MAX_DEVICES ? (int)value : -1;
}

/* "[0] pthread-..., [1] llvmpipe ..." of the usable devices. */
static const char *usable_devices(const struct cl_target *targets, int count)
{
    static char text[1024];
    text[0] = '\0';
    for (int i = 0; i < count; i++)
        if (targets[i].c_version_ok)
            snprintf(text + strlen(text), sizeof text - strlen(text), "%s[%d] %s",
                     text[0] ? ", " : "", targets[i].index, targets[i].name);
    return text[0] ? text : "none";
}

static int pick_default(const struct cl_target *targets, int count)
{
    for (cl_device_type type = CL_DEVICE_TYPE_GPU;; type = CL_DEVICE_TYPE_CPU) {
        for (int i = 0; i < count; i++) {
            if (!(targets[i].type & type))
                continue;
            if (targets[i].c_version_ok)
                return i;
            fprintf(stderr, "tracklab: warning: skipping device [%d] %s: %s, not OpenCL C 1.2\n",
                    targets[i].index, targets[i].name, targets[i].c_version);
        }
        if (type == CL_DEVICE_TYPE_CPU)
            break;
    }
    for (int i = 0; i < count; i++)
        if (targets[i].c_version_ok)
            return i;
    return -1;
}

static int pick(const struct cl_target *targets, int count, const char *spec)
{
    if (!spec)
        return pick_default(targets, count);
    if (!*spec)
        tl_usage_error("--device needs an index or part of a device name; devices: %s",
                       usable_devices(targets, count));
    int index = parse_index(spec);
    if (index >= 0)
        return index < count ? index : -1;
    /* "gpu" or "cpu": the first usable device of that type, never a fallback to another (a
     * job meant for a GPU node must not crawl along on a CPU). */
    int gpu = strcasecmp(spec, "gpu") == 0, cpu = strcasecmp(spec, "cpu") == 0;
    if (gpu || cpu) {
        for (int i = 0; i < count; i++)
            if (targets[i].type & (gpu ? CL_DEVICE_TYPE_GPU : CL_DEVICE_TYPE_CPU) &&
                targets[i].c_version_ok)
                return i;
        tl_runtime_error("--device %s: no usable %s among the OpenCL devices (%s); check the "
                         "node's driver or the job's GPU request",
                         spec, gpu ? "GPU" : "CPU device", usable_devices(targets, count));
    }
    for (int i = 0; i < count; i++)
        if (contains_ignoring_case(targets[i].name, spec))
            return i;
    return -1;
}

static void choose_from(const struct cl_target *targets, int count, int no_platform,
                        const char *spec, struct cl_target *target)
{
    if (no_platform)
        tl_runtime_error("no OpenCL platform found: install an OpenCL driver (for the CPU: the "
                         "pocl-opencl-icd package)");
    int chosen = pick(targets, count, spec);
    if (chosen < 0 && spec)
        tl_usage_error("no OpenCL device matches --device '%s': devices that would do: %s "
                       "('tracklab devices' lists them)",
                       text_quoted(spec), usable_devices(targets, count));
    if (chosen < 0)
        tl_runtime_error("no usable OpenCL device found: install an OpenCL driver (for the CPU: "
                         "the pocl-opencl-icd package)");
    if (!targets[chosen].c_version_ok)
        tl_usage_error("device [%d] %s supports %s, but tracklab's kernels need OpenCL C 1.2; "
                       "devices that would do: %s",
                       targets[chosen].index, targets[chosen].name, targets[chosen].c_version,
                       usable_devices(targets, count));
    *target = targets[chosen];
}

void cl_choose_device(const char *spec, struct cl_target *target)
{
    static struct cl_target targets[MAX_DEVICES];
    int no_platform;
    int count = cl_list_devices(targets, &no_platform);
    choose_from(targets, count, no_platform, spec, target);
}

int cl_choose_devices(const char *spec, struct cl_target *out, int capacity)
{
    static struct cl_target targets[MAX_DEVICES];
    int no_platform;
    int count = cl_list_devices(targets, &no_platform);
    if (!spec || !strchr(spec, ',')) {
        if (spec && strcmp(spec, "all") == 0) {
            int n = 0;
            for (int i = 0; i < count && n < capacity; i++)
                if (targets[i].c_version_ok)
                    out[n++] = targets[i];
            if (n == 0)
                choose_from(targets, count, no_platform, NULL, out); /* reports why */
            return n;
        }
        choose_from(targets, count, no_platform, spec, out);
        return 1;
    }
    char *copy = strdup(spec), *save = NULL;
    if (!copy)
        tl_runtime_error("out of memory");
    int n = 0;
    for (char *part = strtok_r(copy, ",", &save); part; part = strtok_r(NULL, ",", &save)) {
        if (n == capacity)
            tl_usage_error("--device lists more than %d devices", capacity);
        choose_from(targets, count, no_platform, part, &out[n]);
        for (int i = 0; i < n; i++)
            if (out[i].device == out[n].device)
                tl_usage_error("--device names device [%d] %s twice", out[n].index, out[n].name);
        n++;
    }
    free(copy);
    if (n == 0)
        tl_usage_error("--device '%s' names no device", text_quoted(spec));
    return n;
}

/* A process renders many planes on the same kernels (a figure set, a sweep, advise's
 * candidates): each device keeps one context, and each context the programs built in it,
 * for the whole process, since building a program again, even out of the driver's cache,
 * took 0.08 s a plane, most of a small plane's time. Runners are opened and closed on the
 * main thread; the lock keeps the tables right should that change. */
enum { MAX_KEPT_CONTEXTS = 16, MAX_KEPT_PROGRAMS = 64 };

struct kept_program {
    cl_context context;
    char options[1024];
    cl_program program;
    int from_cache; /* loaded from the program cache's binary */
};

static struct {
    pthread_mutex_t lock;
    int contexts, programs;
    cl_device_id device[MAX_KEPT_CONTEXTS];
    cl_context context[MAX_KEPT_CONTEXTS];
    struct kept_program program[MAX_KEPT_PROGRAMS];
} kept = {.lock = PTHREAD_MUTEX_INITIALIZER};

static cl_context context_of_device(cl_device_id device)
{
    for (int i = 0; i < kept.contexts; i++)
        if (kept.device[i] == device) {
            clRetainContext(kept.context[i]); /* the session's reference */
            return kept.context[i];
        }
    cl_int status;
    cl_context context = clCreateContext(NULL, 1, &device, NULL, NULL, &status);
    CL_CHECK(status);
    if (kept.contexts < MAX_KEPT_CONTEXTS) {
        kept.device[kept.contexts] = device;
        kept.context[kept.contexts++] = context;
        clRetainContext(context); /* the table's reference */
    }
    return context;
}

void cl_session_open(struct cl_session *session, const struct cl_target *target)
{
    pthread_mutex_lock(&kept.lock);
    session->context = context_of_device(target->device);
    pthread_mutex_unlock(&kept.lock);
    cl_int status;
    session->queue = clCreateCommandQueue(session->context, target->device, 0, &status);
    CL_CHECK(status);
}

void cl_session_close(struct cl_session *session)
{
    clReleaseCommandQueue(session->queue);
    clReleaseContext(session->context);
}

static void report_build_failure(cl_program program, const struct cl_target *target,
                                 const char *options, cl_int status)
{
    size_t size = 0;
    clGetProgramBuildInfo(program, target->device, CL_PROGRAM_BUILD_LOG, 0, NULL, &size);
    char *log = malloc(size + 1);
    if (log && clGetProgramBuildInfo(program, target->device, CL_PROGRAM_BUILD_LOG, size, log,
                                     NULL) == CL_SUCCESS)
        log[size] = '\0';
    fprintf(stderr, "tracklab: OpenCL build log of device [%d] %s:\n%s\n", target->index,
            target->name, log && log[0] ? log : "(empty)");
    free(log);
    tl_runtime_error("the kernel failed to build on device [%d] %s (%s) with options '%s' (log "
                     "above)",
                     target->index, target->name, cl_status_name(status), options);
}

static cl_program build_from_source(const struct cl_session *session,
                                    const struct cl_target *target, const char *options)
{
    cl_int status;
    const char *sources[] = {tl_kernel_source};
    cl_program program = clCreateProgramWithSource(session->context, 1, sources, NULL, &status);
    CL_CHECK(status);
    status = clBuildProgram(program, 1, &target->device, options, NULL, NULL);
    if (status != CL_SUCCESS)
        report_build_failure(program, target, options, status);
    program_cache_store(program, target, tl_kernel_source, options);
    return program;
}

cl_program cl_build(const struct cl_session *session, const struct cl_target *target,
                    const char *options, int *kept_binary)
{
    /* A test hook (tests/cli_errors.sh): a kernel that does not compile. */
    char broken[1024];
    if (getenv("TRACKLAB_TEST_BROKEN_KERNEL")) {
        snprintf(broken, sizeof broken, "%s -DTL_TEST_BROKEN_KERNEL", options);
        options = broken;
    }
    pthread_mutex_lock(&kept.lock);
    cl_program program = NULL;
    int from_cache = 0;
    for (int i = 0; i < kept.programs && !program; i++)
        if (kept.program[i].context == session->context &&
            strcmp(kept.program[i].options, options) == 0) {
            program = kept.program[i].program;
            from_cache = kept.program[i].from_cache;
        }
    if (program) {
        clRetainProgram(program); /* the caller's reference */
    } else {
        program = program_cache_load(session->context, target, tl_kernel_source, options);
        from_cache = program != NULL;
        if (!program)
            program = build_from_source(session, target, options);
        if (kept.programs < MAX_KEPT_PROGRAMS && strlen(options) < sizeof kept.program[0].options) {
            struct kept_program *k = &kept.program[kept.programs];
            k->context = session->context;
            strcpy(k->options, options);
            k->program = program;
            k->from_cache = from_cache;
            kept.programs++;
            clRetainProgram(program); /* the table's reference */
        }
    }
    pthread_mutex_unlock(&kept.lock);
    if (kept_binary)
        *kept_binary = from_cache;
    return program;
}
