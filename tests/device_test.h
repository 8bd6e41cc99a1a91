/* Building the kernels on the test device (TRACKLAB_TEST_DEVICE, else the default) for the
 * device-side unit tests. */
#ifndef TL_TEST_DEVICE_TEST_H
#define TL_TEST_DEVICE_TEST_H

#include "cl/cl_device.h"

#include <stdio.h>
#include <stdlib.h>

static inline void test_device(struct cl_target *target)
{
    cl_choose_device(getenv("TRACKLAB_TEST_DEVICE"), target);
}

/* The tests' kernels for these -D switches (kernels/tracklab.cl: no estimator in it). */
static inline cl_program test_program(const struct cl_session *session,
                                      const struct cl_target *target, int use_double,
                                      int accumulate, int lanes)
{
    char options[256];
    snprintf(options, sizeof options,
             "-cl-std=CL1.2 -DTL_TEST_KERNELS -DTL_DOUBLE=%d -DTL_ACCUMULATE=%d -DTL_LANES=%d",
             use_double, accumulate, lanes);
    return cl_build(session, target, options, NULL);
}

#endif
