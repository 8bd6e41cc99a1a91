#define _POSIX_C_SOURCE 200809L
#include "core/fail.h"
#include "core/places.h"
#include "volume/volume_file.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Where the module is: TRACKLAB_OPENVDB_MODULE, else beside the program (the build tree),
 * else where an install puts it relative to the program (TRACKLAB_MODULE_DIR_FROM_BIN, from
 * the build). */
#ifndef TRACKLAB_MODULE_DIR_FROM_BIN
#define TRACKLAB_MODULE_DIR_FROM_BIN "../lib/tracklab"
#endif
static const char MODULE_NAME[] = "tracklab_openvdb.so";

static struct openvdb_module module;

static void *open_module(char *tried, size_t size)
{
    const char *chosen = getenv("TRACKLAB_OPENVDB_MODULE");
    if (chosen && chosen[0]) {
        void *handle = dlopen(chosen, RTLD_NOW | RTLD_LOCAL);
        if (!handle)
            snprintf(tried, size, "%s", dlerror());
        return handle;
    }
    char program[PATH_MAX];
    if (program_directory(program, sizeof program) != 0) {
        snprintf(tried, size, "no path of the program (/proc/self/exe)");
        return NULL;
    }
    const char *dirs[] = {"", "/" TRACKLAB_MODULE_DIR_FROM_BIN};
    tried[0] = '\0';
    for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        char path[PATH_MAX + 64];
        snprintf(path, sizeof path, "%s%s/%s", program, dirs[i], MODULE_NAME);
        void *handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (handle)
            return handle;
        size_t used = strlen(tried);
        snprintf(tried + used, size - used, "%s%s", used ? "; " : "", dlerror());
    }
    return NULL;
}

/* The module's calls, loaded on first use; a program without its module is an install
 * that is not whole: a runtime failure (exit 1). */
static const struct openvdb_module *calls(void)
{
    if (module.list)
        return &module;
    char tried[2048];
    void *handle = open_module(tried, sizeof tried);
    void (*entry)(struct openvdb_module *) = NULL;
    if (handle)
        *(void **)&entry = dlsym(handle, OPENVDB_MODULE_ENTRY);
    if (!entry)
        tl_runtime_error("cannot load the OpenVDB reader %s: %s; reinstall tracklab, or name the "
                         "module with TRACKLAB_OPENVDB_MODULE",
                         MODULE_NAME, handle ? dlerror() : tried);
    module.allocate_grid = volume_allocate_grid;
    entry(&module);
    return &module;
}

int openvdb_list(const char *path, struct volume_grid_info **grids, int *count, char *error)
{
    return calls()->list(path, grids, count, error);
}

int openvdb_load(const char *path, const char *name, struct volume_grid_info *info,
                 struct volume *v, char *note, char *error)
{
    return calls()->load(path, name, info, v, note, error);
}

int openvdb_write(const char *path, const struct volume *v, const char *grid, char *error)
{
    return calls()->write(path, v, grid, error);
}
