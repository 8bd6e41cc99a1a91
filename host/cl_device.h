/* OpenCL platforms and devices: listing, choosing, and building the tracklab kernel. */
#ifndef TL_CL_DEVICE_H
#define TL_CL_DEVICE_H

#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <stdio.h>

struct cl_target {
    cl_platform_id platform;
    cl_device_id device;
    int index; /* as listed by 'tracklab devices' */
    char name[256];
    char platform_name[256];
    char version[128];
    cl_device_type type;
    int has_fp64;
    cl_uint compute_units;
};

/* The name of an OpenCL status code ("CL_OUT_OF_RESOURCES"). */
const char *cl_status_name(cl_int status);

/* Exits with a runtime error naming the call, file and line unless status is CL_SUCCESS. */
void cl_check_status(cl_int status, const char *call, const char *file, int line);
#define CL_CHECK(call) cl_check_status((call), #call, __FILE__, __LINE__)

/* Prints every platform and device with OpenCL versions and fp64 support. */
void cl_print_devices(FILE *out);

/* spec: NULL (the first GPU, else the first CPU device), an index from cl_print_devices, or a
 * case-insensitive substring of the device name. A spec that matches nothing is a usage
 * error; no platform at all is a runtime error. */
void cl_choose_device(const char *spec, struct cl_target *target);

struct cl_session {
    cl_context context;
    cl_command_queue queue;
    cl_program program;
};

/* Creates a context and queue on the device and builds the embedded kernel source with
 * options; a build failure exits with the options and the compiler's log. */
void cl_session_open(struct cl_session *session, const struct cl_target *target,
                     const char *build_options);
void cl_session_close(struct cl_session *session);

#endif
