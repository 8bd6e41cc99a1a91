#include "run_options.h"

#include <stdint.h>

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
    else if (take_flag(args, "--quiet"))
        request->quiet = 1;
    else
        return 0;
    return 1;
}
