/* Options shared by the commands that run planes: samples, size, seed, device, batching. */
#ifndef TL_RUN_OPTIONS_H
#define TL_RUN_OPTIONS_H

#include "options.h"
#include "render.h"

#define RUN_OPTIONS_HELP                                                                           \
    "  --size WxH               configurations per plane (default 256x256)\n"                      \
    "  --samples N              samples per configuration (default 4096; figure 2048)\n"           \
    "  --seed S                 random seed, 0 to 4294967295 (default 1)\n"                        \
    "  --device SPEC            index from 'tracklab devices' or part of a device name\n"          \
    "                           (default: the first GPU, else the first CPU device)\n"             \
    "  --batch CHUNKS           chunks of 1024 samples per kernel launch (default: adapt);\n"      \
    "                           results do not depend on it\n"                                     \
    "  --sampling tracking|poisson  exponential steps (default) or a Poisson count of\n"           \
    "                           uniform points: the same distribution\n"                           \
    "  --lanes auto|0|1|4|8|16  samples in flight per work-item (default auto: 16 on CPU\n"        \
    "                           devices, 1 on GPUs); 0 runs the simple one-sample kernel\n"        \
    "  --local-size N           work-group size (default: CPU 64 simple, 1 lanes; GPU 128)\n"      \
    "  --quiet                  no progress or summary lines\n"

struct run_options {
    const char *device_spec;
};

/* Consumes one of the options above into request / run; returns 0 if argument `next` is
 * none of them. */
int take_run_option(struct arguments *args, struct plane_request *request, struct run_options *run);

#endif
