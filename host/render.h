/* Rendering one plane: profile -> plane -> device run -> references -> output files. */
#ifndef TL_RENDER_H
#define TL_RENDER_H

#include "cl_device.h"
#include "plane.h"
#include "profile.h"

#include <stdint.h>

struct plane_request {
    const char *profile_spec;
    double transmittance; /* 0 < T < 1; 0 keeps a CSV profile's own values */
    int has_mubar_range, has_mu_c_range;
    struct axis_range mubar, mu_c; /* default 0:mu_max each */
    int width, height;
    uint64_t samples;
    uint32_t seed;
    unsigned sampling; /* TL_SAMPLING_TRACKING or TL_SAMPLING_POISSON */
    int lanes;         /* 0: the simple kernel; 1, 4, 8, 16: the lanes kernel; LANES_AUTO */
    int batch_chunks;  /* 0 adapts */
    int local_size;    /* 0 chooses */
    int quiet;
    const char *csv_path, *exr_path, *png_path;
};

/* Lanes by default: 16 on CPU devices (SIMD units), 1 on GPUs (work-items are lanes). */
#define LANES_AUTO (-1)
int plane_request_lanes(const struct plane_request *request, const struct cl_target *target);

void plane_request_defaults(struct plane_request *request);

/* Usage errors for output paths that cannot be written, before any work is done. */
void plane_request_check_outputs(const struct plane_request *request);

/* A request checked and resolved: its profile loaded and scaled, its axes known. */
struct plane_job {
    const struct plane_request *request;
    struct profile profile;
    struct plane plane;
};

/* Loads the profile and lays out the plane; bad input is a usage error. Nothing touches a
 * device, so a command can check all its input before it opens one. */
void plane_job_prepare(struct plane_job *job, const struct plane_request *request);

/* Renders the plane, writes its outputs (all of them or none) and frees the job. */
void plane_job_render(struct plane_job *job, const struct cl_target *target);

#endif
