#include "render.h"

#include "csv_writer.h"
#include "exr_output.h"
#include "fail.h"
#include "output_files.h"
#include "plane_result.h"
#include "previews.h"
#include "runner.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int plane_request_lanes(const struct plane_request *r, const struct cl_target *target)
{
    if (r->lanes != LANES_AUTO)
        return r->lanes;
    return target->type & CL_DEVICE_TYPE_GPU ? 1 : 16;
}

void plane_request_defaults(struct plane_request *r)
{
    memset(r, 0, sizeof *r);
    r->lanes = LANES_AUTO;
    r->transmittance = 0.25;
    r->width = r->height = 256;
    r->samples = 4096;
    r->seed = 1;
}

void plane_request_check_outputs(const struct plane_request *r)
{
    if (r->csv_path)
        output_path_check("--csv", r->csv_path);
    if (r->exr_path)
        output_path_check("--exr", r->exr_path);
    if (r->png_path) {
        char mean[4096], variance[4096];
        preview_paths(r->png_path, mean, variance, sizeof mean);
        output_path_check("--png", mean);
    }
}

static void load_profile(const struct plane_request *r, struct profile *profile)
{
    profile_load(profile, r->profile_spec);
    if (r->transmittance > 0.0)
        profile_scale_to_transmittance(profile, r->transmittance);
    else if (profile->kind != TL_PROFILE_TABLE)
        tl_usage_error("--transmittance none keeps a CSV profile's values; the built-in '%s' "
                       "needs a transmittance between 0 and 1",
                       profile->name);
}

static const double MU_C_LIMIT = 700.0;

/* Axes default to 0:mu_max; every pixel-centre mubar must be positive. */
static struct plane make_plane(const struct plane_request *r, const struct profile *profile)
{
    struct axis_range standard = {0.0, profile->mu_max};
    struct plane plane = {r->width, r->height, r->has_mubar_range ? r->mubar : standard,
                          r->has_mu_c_range ? r->mu_c : standard};
    if (!(plane.mubar.lo < plane.mubar.hi) || !(plane.mu_c.lo < plane.mu_c.hi))
        tl_usage_error("profile %s has mu_max = 0, so the default axes 0:0 are empty; give "
                       "--mubar LO:HI and --mu-c LO:HI",
                       profile->name);
    if (!(plane_mubar(&plane, 0) > 0.0))
        tl_usage_error("--mubar %g:%g puts the first pixel at mubar = %g, but mubar must be > 0; "
                       "raise LO",
                       plane.mubar.lo, plane.mubar.hi, plane_mubar(&plane, 0));
    /* Each sample carries exp(-mu_c) in double: it must neither overflow nor vanish. */
    if (plane.mu_c.lo < -MU_C_LIMIT || plane.mu_c.hi > MU_C_LIMIT)
        tl_usage_error("--mu-c %g:%g leaves the range -%g:%g, where exp(-mu_c) is a double; "
                       "narrow the axis",
                       plane.mu_c.lo, plane.mu_c.hi, MU_C_LIMIT, MU_C_LIMIT);
    return plane;
}

static void write_outputs(const struct plane_request *r, const struct plane_result *result)
{
    if (r->csv_path)
        csv_write_plane(output_file_begin(r->csv_path), result);
    if (r->exr_path)
        exr_write_plane_result(output_file_begin(r->exr_path), result);
    if (r->png_path) {
        char mean[4096], variance[4096];
        preview_paths(r->png_path, mean, variance, sizeof mean);
        const char *mean_temp = output_file_begin(mean);
        previews_write(mean_temp, output_file_begin(variance), result);
    }
    output_files_commit();
}

void plane_job_prepare(struct plane_job *job, const struct plane_request *request)
{
    job->request = request;
    load_profile(request, &job->profile);
    job->plane = make_plane(request, &job->profile);
}

void plane_job_render(struct plane_job *job, const struct cl_target *target)
{
    const struct plane_request *r = job->request;
    struct plane_result result;
    plane_result_init(&result, &job->plane, &job->profile, r->samples);
    result.transmittance = exp(-job->profile.depth);
    result.scaled = r->transmittance > 0.0;
    result.seed = r->seed;
    /* The kernel variant changes the last bits of a result: record it with the estimator. */
    int lanes = plane_request_lanes(r, target);
    char estimator[64];
    snprintf(estimator, sizeof estimator, "rrt, %s sampling, %s kernel (%d lanes)",
             r->sampling == TL_SAMPLING_POISSON ? "poisson" : "tracking",
             lanes > 0 ? "lanes" : "simple", lanes > 0 ? lanes : 1);
    result.estimator_name = estimator;
    result.device_name = target->name;

    char label[300];
    snprintf(label, sizeof label, "tracklab: %s T=%.4g", job->profile.name, result.transmittance);
    struct run_spec spec = {.profile = &job->profile,
                            .configs = result.configs,
                            .config_count = plane_size(&job->plane),
                            .samples = r->samples,
                            .seed = r->seed,
                            .estimator = TL_ESTIMATOR_RRT,
                            .sampling = r->sampling,
                            .lanes = lanes,
                            .shift = result.reference[0].mean,
                            .batch_chunks = r->batch_chunks,
                            .local_size = r->local_size,
                            .quiet = r->quiet,
                            .label = label};
    run_on_device(target, &spec, result.stats, &result.totals);
    write_outputs(r, &result);
    plane_result_report(&result, r->quiet);
    plane_result_free(&result);
    profile_free(&job->profile);
}
