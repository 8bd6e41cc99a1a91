#include "run_options.h"

#include "fail.h"
#include "../kernels/tl_common.h"

#include <stdint.h>
#include <string.h>

static unsigned parse_sampling(const char *text)
{
    if (strcmp(text, "tracking") == 0)
        return TL_SAMPLING_TRACKING;
    if (strcmp(text, "poisson") == 0)
        return TL_SAMPLING_POISSON;
    tl_usage_error("--sampling '%s' must be 'tracking' or 'poisson'", text);
}

static int parse_lanes(const char *text)
{
    if (strcmp(text, "auto") == 0)
        return LANES_AUTO;
    int lanes = (int)parse_count("--lanes", text, 0, 16);
    if (lanes != 0 && lanes != 1 && lanes != 4 && lanes != 8 && lanes != 16)
        tl_usage_error("--lanes '%s' must be 0 (the simple kernel), 1, 4, 8, 16 or auto", text);
    return lanes;
}

int take_run_option(struct arguments *args, struct plane_request *request, struct run_options *run)
{
    const char *value;
    if (take_option(args, "--size", &value))
        parse_size("--size", value, &request->width, &request->height);
    else if (take_option(args, "--samples", &value))
        request->samples = parse_count("--samples", value, 2, UINT64_C(1) << 48);
    else if (take_option(args, "--seed", &value))
        request->seed = (uint32_t)parse_count("--seed", value, 0, UINT32_MAX);
    else if (take_option(args, "--device", &value))
        run->device_spec = value;
    else if (take_option(args, "--batch", &value))
        request->batch_chunks = (int)parse_count("--batch", value, 1, 1 << 20);
    else if (take_option(args, "--local-size", &value))
        request->local_size = (int)parse_count("--local-size", value, 1, 1024);
    else if (take_option(args, "--sampling", &value))
        request->sampling = parse_sampling(value);
    else if (take_option(args, "--lanes", &value))
        request->lanes = parse_lanes(value);
    else if (take_flag(args, "--quiet"))
        request->quiet = 1;
    else
        return 0;
    return 1;
}
