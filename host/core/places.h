/* The user's cache directory for tracklab: $XDG_CACHE_HOME/tracklab, else
 * ~/.cache/tracklab (the XDG rule: a relative XDG_CACHE_HOME is ignored). What is kept
 * there (cost models, built programs) is only ever a saving: losing it costs time. */
#ifndef TL_CORE_CACHE_DIR_H
#define TL_CORE_CACHE_DIR_H

#include <stddef.h>

/* The directory (not created) into dir; -1 where neither XDG_CACHE_HOME nor HOME is set
 * or it does not fit. */
int cache_directory(char *dir, size_t size);

/* mkdir -p of path; 0 when it exists afterwards, else -1 with errno. */
int make_directories(const char *path);

#endif
