/* Built programs kept between processes as the device's binaries. A program built from
 * source costs its driver a preprocessing and hashing of the whole source even where the
 * driver's own cache has it (PoCL: some 0.1 s, half of a small render), a binary does not.
 *
 * A binary is kept per source, build options and device (name, platform and its version,
 * device and driver versions), in $TRACKLAB_PROGRAM_CACHE if set (set and empty: nothing
 * is kept), else in the user's cache directory's programs/ (core/places.h). The file
 * holds a second digest of the same key and a digest of the binary, both checked before
 * the driver sees it; one that does not match or load (a truncated or damaged file, another
 * driver's binary) is removed and the program is built from source. Like the driver's own
 * cache, the directory is trusted: a binary made to match runs as the user's code.
 * Writing is best effort, by rename, so that processes building at once never see half a
 * file: a cache that cannot be written costs time, never a result. */
#ifndef TL_CL_PROGRAM_CACHE_H
#define TL_CL_PROGRAM_CACHE_H

#include "cl/cl_device.h"

/* The program kept for this source, options and device, built for the device; NULL where
 * none is kept or it did not load. */
cl_program program_cache_load(cl_context context, const struct cl_target *target,
                              const char *source, const char *options);

/* Keeps the program's binary (built from this source and options for the target). */
void program_cache_store(cl_program program, const struct cl_target *target, const char *source,
                         const char *options);

#endif
