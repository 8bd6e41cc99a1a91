/* One CSV row per configuration, for scripts and the test suite. */
#ifndef TL_CSV_WRITER_H
#define TL_CSV_WRITER_H

#include "plane_result.h"

/* Writes to path exactly (the caller renames); I/O errors are runtime errors. */
void csv_write_plane(const char *path, const struct plane_result *result);

#endif
