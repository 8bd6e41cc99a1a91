/* A plane as an EXR image: one FLOAT channel per quantity and the run's metadata. */
#ifndef TL_EXR_OUTPUT_H
#define TL_EXR_OUTPUT_H

#include "plane_result.h"

void exr_write_plane_result(const char *path, const struct plane_result *result);

#endif
