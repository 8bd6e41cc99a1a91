/* What render, figure and bench share: the run definition built from the options (every
 * check on estimator, parameters, profile, axes, size, tile, samples), the device choice
 * and the kernel requests. */
#ifndef TL_CLI_RUN_REQUEST_H
#define TL_CLI_RUN_REQUEST_H

#include "cl/cl_device.h"
#include "cli/arguments.h"
#include "cli/volume_request.h"
#include "core/run.h"

struct partial;

struct run_request {
    struct run_definition run;
    struct image_medium image; /* an image run's rays (run.rays) */
    float *grid;               /* --lookup grid's voxels (run.grid) */
    const char *device_spec;
    struct variant_request variant;
    int fixed_chunks; /* --batch */
    int quiet, verbose;
    struct partial *resumed; /* run_request_resume's file, read once: render continues it */
};

/* Defaults of a command: samples, transmittance, and for bench the workload. */
struct run_defaults {
    const char *estimator;
    const char *profile; /* NULL: --profile is required */
    double transmittance;
    uint64_t samples;
    int width, height; /* 0: the estimator's default */
};

/* Builds the request from the options; usage errors for anything wrong. The profile is
 * loaded and scaled; free with run_request_free. */
void run_request_build(struct run_request *r, const struct parsed_args *args,
                       const struct run_defaults *defaults);

/* For render --resume FILE without --profile: the run the partial file holds, with the
 * execution options (device, kernel requests, --samples to go further) from args; an option
 * that defines the run is a usage error. The file stays in r->resumed (freed with r, unless
 * taken). */
void run_request_resume(struct run_request *r, const struct parsed_args *args, const char *path);

/* The same for another profile and transmittance (figure), the rest as in r. */
void run_request_reprofile(struct run_request *r, const struct parsed_args *args,
                           const char *profile, double transmittance);

void run_request_free(struct run_request *r);

#endif
