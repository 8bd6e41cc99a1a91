/* Where tracklab keeps and finds its files: the user's cache directory, the running
 * program's directory (an install's files lie relative to it), and directories made. */
#ifndef TL_CORE_PLACES_H
#define TL_CORE_PLACES_H

#include <stddef.h>

/* $XDG_CACHE_HOME/tracklab, else ~/.cache/tracklab (the XDG rule: a relative
 * XDG_CACHE_HOME is ignored), not created, into dir; -1 where neither is set or it does
 * not fit. What is kept there (cost models, built programs) is only ever a saving: losing
 * it costs time. */
int cache_directory(char *dir, size_t size);

/* The directory of the running program's file (/proc/self/exe) into dir; -1 where it
 * cannot be read or does not fit. */
int program_directory(char *dir, size_t size);

/* mkdir -p of path; 0 when it exists afterwards, else -1 with errno. */
int make_directories(const char *path);

#endif
